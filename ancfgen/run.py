"""Scene -> model (element, mesh, rigid bodies, fixed coordinates, joints, loads, initial velocity) -> analysis
-> results. Rigid bodies ([[body]], ancfgen.rigid.RigidBody2D) follow the mesh's coordinates in the global
vector, (x, y, theta) each (Model.body_dofs); their joints are rigid_point_ground2d / rigid_point_node2d /
rigid_slope2d / coordinate constraints.

Static: ``results.json`` (scene echo, sensors, final nodal coordinates, solver statistics, largest stresses:
ancfgen.recovery) and ``shape.png``.
Dynamic: ``timeseries.csv``, ``timeseries.pvd`` + ``vtu/`` written as the run goes (ancfgen.results), then
``results.json``, ``shape.png``, ``trajectory.png`` and ``energy.png``. Eigen: ``results.json`` (frequencies,
omega_max, spread, mode shapes) and ``modes.png``. Formats in docs/scenes.md.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import constraints as joints
from .assembly import Assembly
from .constraints import ConstraintError, Constraints
from .dynamics import DynamicResult, integrate
from .element import ElementType
from .initial import rigid_velocity
from .loads import LoadSet
from .mesh import Mesh, circular_arc, straight_line
from .scene import (
    BODY_COORDINATES,
    Arc,
    BodyClamp,
    BodyDrive,
    BodyPin,
    Clamp,
    Force,
    Gravity,
    Moment,
    Pin,
    Prescribe,
    RheonomicClamp,
    Scene,
    SceneError,
    TransverseFibres,
)
from .static import StaticResult, solve_static


@dataclass(frozen=True)
class _Offset:
    """value + motion(t): the parameter of a prescribed coordinate."""

    value: float
    motion: object = None

    def __call__(self, t: float) -> float:
        return self.value + (self.motion(t) if self.motion is not None else 0.0)


@dataclass
class Model:
    scene: Scene
    element: ElementType
    mesh: Mesh
    assembly: Assembly
    loads: LoadSet
    constraints: Constraints | None = None  # the joints (None: no [[joint]])
    joint_rows: list[list[int]] = field(default_factory=list)  # constraint rows of each joint
    gravity: np.ndarray | None = None  # the gravity part of loads.constant (all DOFs)
    v0: np.ndarray | None = None  # initial velocity (all DOFs)

    @property
    def e_ref(self) -> np.ndarray:
        """The initial coordinates: the mesh's reference, then each rigid body's (x, y, theta)."""
        return self.assembly.e_ref

    def body_dofs(self, name: str) -> list[int]:
        """Global DOFs (x, y, theta) of the [[body]] called name."""
        return self.assembly.body_dofs(self.scene.body_index(name))

    def mesh_part(self, e: np.ndarray) -> np.ndarray:
        """The ANCF coordinates of a global vector (without the bodies')."""
        return np.asarray(e)[: self.mesh.n_dof]

    @classmethod
    def from_scene(cls, scene: Scene) -> Model:
        ch = scene.element
        element = ElementType(ch.variant, ch.options, ch.quadrature, strategy=ch.strategy)
        g = scene.geometry
        if isinstance(g, Arc):
            mesh = circular_arc(element, g.center, g.radius, math.radians(g.start_angle),
                                math.radians(g.end_angle), scene.elements, scene.material, scene.section)
        else:
            mesh = straight_line(element, g.start, g.end, scene.elements, scene.material, scene.section, g.up)
        if ch.specialize:  # the rule and/or the parameters of the (uniform) mesh compiled in
            fold = next((f for f in ("all", "section") if f in ch.specialize), "none")
            mesh.element = element = element.specialized(mesh.params[0], quadrature="quadrature" in ch.specialize,
                                                         fold=fold)
            try:  # the folded values must be every element's (e.g. lengths that differ by rounding under "all")
                element.specialization.check(element.variant, element.params, mesh.params)
            except ValueError as err:
                raise SceneError(f"{scene.source}: [element] specialize = {list(ch.specialize)}: {err}") from None
        bodies = tuple(b.rigid_body() for b in scene.bodies)
        fixed = np.zeros(mesh.n_dof + sum(b.n_coordinates for b in bodies), bool)
        for fx in scene.fixes:
            node = scene.node_index(fx.node)
            for c in fx.coordinates:
                name, _, comp = c.partition(".")
                comps = range(element.n_components) if not comp else [element.components.index(comp)]
                for i in comps:
                    fixed[mesh.dof(node, name, i)] = True
        asm = Assembly(mesh, fixed, bodies)
        loads, gravity = LoadSet(mesh, asm.n_dof), LoadSet(mesh, asm.n_dof)
        for ld in scene.loads:
            if isinstance(ld, Force):
                loads.add_force(scene.node_index(ld.node), ld.value, ld.vector)
            elif isinstance(ld, Moment):
                loads.add_moment(scene.node_index(ld.node), ld.value, ld.vector)
            elif isinstance(ld, Gravity):
                for ls in (loads, gravity):
                    ls.add_gravity(ld.g)
                    for k, body in enumerate(bodies):  # m g on the body's x and y
                        for dof, g in zip(asm.body_dofs(k), ld.g):
                            if g:
                                ls.add_dof_force(dof, body.mass * g)
        model = cls(scene, element, mesh, asm, loads, gravity=gravity.constant)
        model._add_joints()
        if scene.kind == "dynamic":
            model._initial_velocity()
        return model

    def _add_joints(self) -> None:
        """Build each [[joint]]; an impossible one (unknown vector, redundant with the joints before it or
        with [[fix]], violated in the reference configuration) is a SceneError naming it."""
        scene, mesh = self.scene, self.mesh
        if not scene.joints:
            return
        cs = Constraints(self.assembly.n_dof)
        e_ref = self.e_ref
        for i, jt in enumerate(scene.joints):
            key = f"joint[{i}]"
            first = cs.m
            try:
                if isinstance(jt, BodyPin | BodyClamp | BodyDrive) or isinstance(jt, Prescribe) and jt.body:
                    self._add_body_joint(cs, jt)
                elif isinstance(jt, Pin):
                    joints.pin(cs, mesh, scene.node_index(jt.node),
                               None if jt.to_node is None else scene.node_index(jt.to_node), jt.at)
                elif isinstance(jt, Clamp):
                    joints.clamp(cs, mesh, scene.node_index(jt.node))
                elif isinstance(jt, RheonomicClamp):
                    joints.rheonomic_clamp(cs, mesh, scene.node_index(jt.node), jt.angle)
                elif isinstance(jt, TransverseFibres):
                    nodes = None if jt.nodes is None else [scene.node_index(n) for n in jt.nodes]
                    joints.transverse_fibres(cs, mesh, nodes)
                elif isinstance(jt, Prescribe):
                    k, comp = scene.node_index(jt.node), self.element.components.index(jt.component)
                    value = mesh.nodes[k, self.element.vector_index(jt.vector), comp] if jt.value is None \
                        else jt.value
                    joints.prescribe(cs, mesh, k, jt.vector, comp, _Offset(float(value), jt.motion))
                cs.check(e_ref, self.assembly.free)
            except ConstraintError as err:
                raise SceneError(f"{scene.source}: [{key}] {err}") from None
            rows = list(range(first, cs.m))
            g = cs.evaluate(e_ref, 0.0, jacobian=False)[0][rows]
            if np.max(np.abs(g)) > 1e-10 * scene.geometry.length:
                raise SceneError(f"{scene.source}: [{key}] the reference configuration violates this joint "
                                 f"at t = 0 (|g| = {np.max(np.abs(g)):.3g}); the scene starts from the "
                                 f"reference")
            self.joint_rows.append(rows)
        self.constraints = cs

    def _add_body_joint(self, cs: Constraints, jt) -> None:
        """body_pin, body_clamp, body_drive, and prescribe on a body coordinate."""
        scene, mesh = self.scene, self.mesh
        k = scene.body_index(jt.body)
        body, dofs = self.assembly.bodies[k], self.assembly.body_dofs(k)
        name = f"body {jt.body}"
        if isinstance(jt, Prescribe):
            c = BODY_COORDINATES.index(jt.coordinate)
            value = body.coordinates[c] if jt.value is None else jt.value
            cs.add("coordinate", [dofs[c]], [_Offset(float(value), jt.motion)],
                   label=f"prescribe {name} {jt.coordinate}")
        elif isinstance(jt, BodyDrive):
            cs.add("coordinate", [dofs[2]], [_Offset(float(body.angle), jt.angle)], label=f"drive {name}")
        elif isinstance(jt, BodyPin) and jt.node is None:
            at = self._body_point(k, jt.point) if jt.at is None else jt.at
            cs.add("rigid_point_ground2d", dofs, [*jt.point, *at], label=f"pin {name} to ground")
        else:  # a pin or a clamp to an ANCF node
            node = scene.node_index(jt.node)
            r = [mesh.dof(node, "r", i) for i in range(2)]
            cs.add("rigid_point_node2d", dofs + r, list(jt.point), label=f"pin {name} to node {node}")
            if isinstance(jt, BodyClamp):
                if self.element.rotation_component is not None:
                    raise ConstraintError(f"body_clamp to a node of {self.element.variant} (a rotation angle "
                                          f"coordinate) is not implemented")
                for v, vector in enumerate(self.element.node_vectors[1:], start=1):
                    ref = mesh.nodes[node, v]
                    angle = float(np.arctan2(ref[1], ref[0])) - body.angle  # in the body frame
                    cs.add("rigid_slope2d", dofs + [mesh.dof(node, vector, i) for i in range(2)], [angle],
                           label=f"clamp {name} to node {node} {vector}")

    def _body_point(self, k: int, point) -> np.ndarray:
        """Where the body point (body frame) is in the initial configuration."""
        body = self.assembly.bodies[k]
        c, s = math.cos(body.angle), math.sin(body.angle)
        return np.array(body.position) + np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])

    def _initial_velocity(self) -> None:
        """v0 from [initial] (rigid motion; default at rest); it must leave [[fix]] coordinates at rest and
        satisfy the joints at velocity level, G v0 + dg/dt = 0 at t = 0."""
        scene, mesh = self.scene, self.mesh
        ini = scene.initial
        v0 = np.zeros(self.assembly.n_dof)
        if ini is not None:
            v0[: mesh.n_dof] = rigid_velocity(mesh, ini.angular_velocity, ini.center, ini.velocity)
            w = ini.angular_velocity
            for k, body in enumerate(self.assembly.bodies):  # v = v0 + w x (x - c), theta' = w
                rel = np.array(body.position) - ini.center
                v0[self.assembly.body_dofs(k)] = [ini.velocity[0] - w * rel[1], ini.velocity[1] + w * rel[0], w]
        scale = max(float(np.max(np.abs(v0))), 1e-300)
        moving = np.abs(v0[self.assembly.fixed]) > 1e-12 * scale
        if np.any(moving):
            dof = int(np.flatnonzero(self.assembly.fixed)[np.argmax(moving)])
            nv, dim = mesh.nodes.shape[1:]
            raise SceneError(f"{scene.source}: [initial] the rigid motion moves coordinates held by [[fix]] "
                             f"(node {dof // (nv * dim)}, {self.element.node_vectors[dof // dim % nv]}."
                             f"{'xyz'[dof % dim]}); fix fewer coordinates or move the center")
        cs = self.constraints
        if cs is not None:
            dt = 1e-5 * max(self.scene.solver.t_end, 1e-300)
            e_ref = self.e_ref
            _, G, _ = cs.evaluate(e_ref, 0.0)
            g_t = (cs.evaluate(e_ref, dt, jacobian=False)[0] - cs.evaluate(e_ref, -dt, jacobian=False)[0]) / (2 * dt)
            rate = G @ v0 + g_t
            size = max(float(np.max(np.abs(G @ v0))), float(np.max(np.abs(g_t))))
            if np.max(np.abs(rate)) > 1e-6 * size + 1e-12:
                row = int(np.argmax(np.abs(rate)))
                joint = next(i for i, rows in enumerate(self.joint_rows) if row in rows)
                raise SceneError(f"{scene.source}: [initial] the initial velocity does not fit "
                                 f"joint[{joint}] ({cs.labels()[row]}: G v0 + dg/dt = {rate[row]:.3g} at "
                                 f"t = 0); give the [initial] motion that the joint prescribes (e.g. "
                                 f"angular_velocity = the hub's rate, center = the hub)")
        self.v0 = v0

    def sensors(self, e: np.ndarray) -> dict[str, dict]:
        out = {}
        nodes, ref = self.mesh.node_values(self.mesh_part(e)), self.mesh.nodes
        e_ref = self.e_ref
        for sn in self.scene.sensors:
            if sn.body is not None:
                dofs = self.body_dofs(sn.body)
                out[sn.name] = {"body": sn.body, "coordinates": ["x", "y", "theta"], "value": e[dofs].tolist(),
                                "displacement": (e[dofs] - e_ref[dofs]).tolist()}
                continue
            k, v = self.scene.node_index(sn.node), self.element.vector_index(sn.vector)
            out[sn.name] = {"node": k, "vector": sn.vector, "value": nodes[k, v].tolist(),
                            "displacement": (nodes[k, v] - ref[k, v]).tolist()}
        return out

    def body_lines(self, e: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """Each body as drawn: the segment of its length along its x axis through the centre of mass (2 x 2),
        or its centre of mass alone (1 x 2) when it has no length."""
        out = []
        for b in self.scene.bodies:
            x, y, theta = e[self.body_dofs(b.name)]
            half = 0.5 * (b.length or 0.0) * np.array([math.cos(theta), math.sin(theta)])
            out.append((b.name, np.array([[x, y] - half, [x, y] + half]) if b.length else np.array([[x, y]])))
        return out

    def solve(self, progress=None) -> StaticResult:
        return solve_static(self.assembly, self.loads, self.scene.solver, length_scale=self.scene.geometry.length,
                            progress=progress)


def centre_line(model: Model, e: np.ndarray, per_element: int = 12) -> np.ndarray:
    """Points of the centre line r(x, y=0), interpolated with the element's own shape functions."""
    el, mesh = model.element, model.mesh
    ndir = len(el.meta["directions"])
    xi = np.zeros((per_element + 1, ndir))
    xi[:, 0] = np.linspace(0, 1, per_element + 1)
    N = el.basis_derivatives(xi, (0,) * ndir)  # (n_pts, n_vectors)
    sizes = [el.params.index(s) for s in ("L", "H")[:ndir]]
    pts = []
    for k, dofs in enumerate(mesh.dofs):
        vec = e[dofs].reshape(el.n_vectors, el.n_components)[:, : el.dim]  # spatial components
        node_vectors = [el.meta["node_vectors"][a % len(el.node_vectors)][1] for a in range(el.n_vectors)]
        scale = np.array([np.prod([mesh.params[k, s] ** m for s, m in zip(sizes, mv)]) for mv in node_vectors])
        pts.append(N @ (scale[:, None] * vec))
    return np.concatenate([p if i == 0 else p[1:] for i, p in enumerate(pts)])


def plot_shapes(model: Model, e: np.ndarray, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref, cur = centre_line(model, model.mesh.e_ref), centre_line(model, e)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(ref[:, 0], ref[:, 1], "--", color="0.6", label="reference")
    ax.plot(cur[:, 0], cur[:, 1], "-", color="C0", label="deformed")
    nodes = model.mesh.node_values(model.mesh_part(e))[:, 0]
    ax.plot(nodes[:, 0], nodes[:, 1], ".", color="C0", ms=4)
    draw_bodies(ax, model, e)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def draw_bodies(ax, model: Model, e: np.ndarray, initial: bool = True) -> None:
    """The rigid bodies as thick segments (or dots) at e, named, and (dashed, grey) where they start."""
    if initial:
        for _, pts in model.body_lines(model.e_ref):
            ax.plot(pts[:, 0], pts[:, 1], "--", marker="o" if len(pts) == 1 else None, color="0.6", lw=2)
    for name, pts in model.body_lines(e):
        ax.plot(pts[:, 0], pts[:, 1], "-", marker="o" if len(pts) == 1 else None, color="C3", lw=4,
                solid_capstyle="round")
        ax.annotate(name, pts.mean(axis=0), textcoords="offset points", xytext=(4, 4), fontsize=8, color="C3")


def _common(model: Model) -> dict:
    scene = model.scene
    return {
        "scene": scene.name,
        "source": scene.source,
        "analysis": scene.kind,
        "element": {"variant": model.element.variant, "options": model.element.options,
                    "quadrature": {t.name: len(t.weights) for t in model.element.terms},
                    "strategy": model.element.strategy,
                    "specialization": (model.element.specialization.describe() if model.element.specialization
                                       else None)},
        "elements": model.mesh.n_elements,
        "dofs": {"total": model.assembly.n_dof, "free": model.assembly.n_free,
                 "constraints": model.constraints.m if model.constraints is not None else 0},
    }


def _coordinates(model: Model, e: np.ndarray) -> dict:
    return {"layout": "(node, nodal vector, component)", "node_vectors": model.element.node_vectors,
            "values": model.mesh.node_values(model.mesh_part(e)).tolist()}


def _bodies(model: Model, e: np.ndarray, v: np.ndarray) -> dict:
    """Per [[body]]: mass properties, and its coordinates and velocities at the last time."""
    out = {}
    for b, body in zip(model.scene.bodies, model.assembly.bodies):
        dofs = model.body_dofs(b.name)
        out[b.name] = {"mass": body.mass, "inertia": body.inertia, "coordinates": ["x", "y", "theta"],
                       "value": e[dofs].tolist(), "velocity": v[dofs].tolist()}
    return out


def _log_sensors(log, sensors: dict) -> None:
    for name, s in sensors.items():
        what = f"body {s['body']} (x, y, theta)" if "body" in s else f"{s['vector']}(node {s['node']})"
        log(f"  {name}: {what} = {np.array2string(np.array(s['value']), precision=9)}"
            f"  displacement {np.array2string(np.array(s['displacement']), precision=9)}")


def run_scene(scene: Scene, out_dir: Path | None = None, log=print):
    """Run a scene's analysis and write its results folder; returns the model, the result (StaticResult,
    DynamicResult or EigenResult; each has ``converged`` and ``message``) and the folder."""
    t0 = time.perf_counter()
    model = Model.from_scene(scene)
    setup = time.perf_counter() - t0
    out_dir = Path(out_dir or scene.output.folder or Path("results") / scene.name)
    run = {"static": _run_static, "dynamic": _run_dynamic, "eigen": _run_eigen}[scene.kind]
    result = run(model, out_dir, setup, log)
    log(f"  results in {out_dir}/")
    return model, result, out_dir


def _stresses(model: Model, e: np.ndarray) -> dict | None:
    """results.json ``stresses``: the largest axial and shear stress and where (recovery.stress_summary);
    None for a variant without a recovery or a scene without elements."""
    from .recovery import stress_summary

    if model.mesh.n_elements == 0:
        return None
    section = model.scene.section
    half_depth = (section.height if section.shape == "rectangle" else section.diameter) / 2
    try:
        return stress_summary(model.mesh, model.mesh_part(e), model.scene.material.E, half_depth)
    except NotImplementedError:
        return None


def _run_static(model: Model, out_dir: Path, setup: float, log) -> StaticResult:
    scene = model.scene

    def progress(lam: float) -> None:
        log(f"\r  load factor {lam:6.3f} [{'#' * int(30 * lam):<30}]", end="")

    result = model.solve(progress=progress if sys.stdout.isatty() else None)
    if sys.stdout.isatty():
        log("")
    out_dir.mkdir(parents=True, exist_ok=True)
    sensors = model.sensors(result.e)
    data = _common(model) | {
        "solver": result.statistics() | {"setup_seconds": setup},
        "strain_energy": model.assembly.strain_energy(result.e),
        "sensors": sensors,
        "coordinates": _coordinates(model, result.e),
    }
    stresses = _stresses(model, result.e)
    if stresses is not None:
        data["stresses"] = stresses
    (out_dir / "results.json").write_text(json.dumps(data, indent=1) + "\n")
    if scene.output.plot:
        plot_shapes(model, result.e, out_dir / "shape.png",
                    f"{scene.name}: {model.element.variant}, {model.mesh.n_elements} elements, "
                    f"load factor {result.load_factor:.3g}")
    log(f"{scene.name}: {model.element.variant} x {model.mesh.n_elements}, {model.assembly.n_free} free DOFs: "
        f"{result.message} in {result.seconds:.3f} s")
    _log_sensors(log, sensors)
    return result


class _ProgressBar:
    """One line, redrawn when the percentage changes: simulated time, bar, wall time."""

    def __init__(self, log, t_end: float):
        self.log, self.t_end, self.last, self.t0 = log, t_end, -1, time.perf_counter()

    def __call__(self, fraction: float) -> None:
        pct = int(100 * fraction)
        if pct != self.last:
            self.last = pct
            self.log(f"\r  t = {fraction * self.t_end:9.4g} s [{'#' * (30 * pct // 100):<30}] {pct:3d} %  "
                     f"{time.perf_counter() - self.t0:7.1f} s", end="")


def _run_dynamic(model: Model, out_dir: Path, setup: float, log) -> DynamicResult:
    from .results import TimeSeries, default_vtu_every

    scene, s = model.scene, model.scene.solver
    vtu_every = scene.output.vtu_every
    if vtu_every is None:
        vtu_every = default_vtu_every(s.t_end, s.h, s.output_every)
    series = TimeSeries(model, out_dir, s.output_every, vtu_every,
                        (getattr(s, "rayleigh_mass", 0.0), getattr(s, "rayleigh_stiffness", 0.0)))
    tty = sys.stdout.isatty()
    try:
        result = integrate(model.assembly, model.loads, model.constraints, s, v0=model.v0,
                           length_scale=scene.geometry.length, record=series.record, every=1,
                           progress=_ProgressBar(log, s.t_end) if tty else None)
    except KeyboardInterrupt:
        series.finish()
        log(f"\n{scene.name}: interrupted at t = {series.last.t if series.last else 0.0:.6g} s; "
            f"{len(series.rows)} rows kept in {out_dir / 'timeseries.csv'}")
        raise
    finally:
        if tty:
            log("")
    series.finish(result)
    last = series.last
    e, v = last.q, last.v
    sensors = model.sensors(e)
    for name, dofs in series.sensor_dofs:
        sensors[name]["velocity"] = v[dofs].tolist()
    data = _common(model) | {
        "solver": result.statistics() | {"setup_seconds": setup, "h": s.h, "rho_inf": s.rho_inf,
                                         "scheme": s.scheme, "newton": s.newton},
        "t": last.t,
        "energies": series.energies(),
        "max_violation": float(np.max(series.column("violation"))) if series.rows else 0.0,
        "sensors": sensors,
        "joints": [{"joint": i, "rows": [model.constraints.labels()[r] for r in rows],
                    "multipliers": last.lam[rows].tolist()} for i, rows in enumerate(model.joint_rows)],
        "coordinates": _coordinates(model, e),
        "velocities": _coordinates(model, v),
        "bodies": _bodies(model, e, v),
        "files": {"timeseries": "timeseries.csv", "rows": len(series.rows),
                  "paraview": "timeseries.pvd" if series.frames else None, "frames": len(series.frames)},
    }
    (out_dir / "results.json").write_text(json.dumps(data, indent=1) + "\n")
    if scene.output.plot:
        title = f"{scene.name}: {model.element.variant}, {model.mesh.n_elements} elements, t = {last.t:.4g} s"
        plot_shapes(model, e, out_dir / "shape.png", title)
        series.plot(title)
    energies = series.energies()
    log(f"{scene.name}: {model.element.variant} x {model.mesh.n_elements}, {model.assembly.n_free} free "
        f"DOFs, {model.constraints.m if model.constraints else 0} constraints: {result.message} in "
        f"{result.seconds:.3f} s")
    if energies:
        drift = energies["E_total"] - series.rows[0][series.columns.index("E_total")]
        log(f"  energies at t = {last.t:.6g} s: kinetic {energies['E_kin']:.6g} J, strain "
            f"{energies['E_strain']:.6g} J; total changed by {drift:.3g} J")
    _log_sensors(log, sensors)
    return result


@dataclass
class EigenResult:
    converged: bool
    message: str
    e: np.ndarray  # the configuration linearized about
    modes: object = None  # ancfgen.eigen.Modes, or None when the analysis failed
    static: StaticResult | None = None  # the static solve of about = "static"
    seconds: float = 0.0

    def statistics(self) -> dict:
        return {"converged": self.converged, "message": self.message, "seconds": self.seconds}


def _run_eigen(model: Model, out_dir: Path, setup: float, log) -> EigenResult:
    from .eigen import natural_modes
    from .results import plot_modes

    scene, s = model.scene, model.scene.solver
    t0 = time.perf_counter()
    e, static = model.mesh.e_ref.copy(), None
    if s.about == "static":
        static = solve_static(model.assembly, model.loads, s.static, length_scale=scene.geometry.length)
        e = static.e
    result = EigenResult(False, "", e, static=static)
    if static is not None and not static.converged:
        result.message = f"the static solve failed: {static.message}"
    else:
        G = None
        if model.constraints is not None:
            G = model.constraints.evaluate(e, 0.0)[1][:, model.assembly.free]
        try:
            result.modes = natural_modes(model.assembly, s.modes, e=e, G=G)
            result.converged = True
            result.message = f"{len(result.modes.frequencies)} modes about the {s.about} configuration"
        except (RuntimeError, ValueError) as err:
            result.message = str(err)
    result.seconds = time.perf_counter() - t0
    out_dir.mkdir(parents=True, exist_ok=True)
    data = _common(model) | {"solver": result.statistics() | {"setup_seconds": setup, "about": s.about,
                                                              "modes": s.modes}}
    if static is not None:
        data["static"] = static.statistics()
    m = result.modes
    if m is not None:
        data |= {
            "frequencies": m.frequencies.tolist(), "omegas": m.omegas.tolist(), "omega_max": m.omega_max,
            "frequency_max": m.omega_max / (2 * math.pi), "spread": m.spread,
            "shapes": {"layout": "(mode, node, nodal vector, component), mass-normalized",
                       "node_vectors": model.element.node_vectors,
                       "values": m.shapes.reshape(len(m.shapes), *model.mesh.nodes.shape).tolist()},
        }
    data["coordinates"] = _coordinates(model, e)
    (out_dir / "results.json").write_text(json.dumps(data, indent=1) + "\n")
    if m is not None and scene.output.plot:
        plot_modes(model, m, e, out_dir / "modes.png", f"{scene.name}: {model.element.variant}, "
                   f"{model.mesh.n_elements} elements, about the {s.about}")
    log(f"{scene.name}: {model.element.variant} x {model.mesh.n_elements}, {model.assembly.n_free} free DOFs: "
        f"{result.message} in {result.seconds:.3f} s")
    if m is not None:
        log("  frequencies [Hz]: " + ", ".join(f"{f:.6g}" for f in m.frequencies))
        log(f"  omega_max = {m.omega_max:.6g} rad/s, spread omega_max / omega_1 = {m.spread:.6g}")
    return result
