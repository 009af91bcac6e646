"""One scene, end to end: scene -> model (ancfgen.scene.build) -> analysis (ancfgen.solvers) -> results
(ancfgen.post).

Static: ``results.json`` (scene echo, sensors, final nodal coordinates, solver statistics, largest stresses:
ancfgen.post.stresses) and ``shape.png``.
Dynamic: ``timeseries.csv``, ``timeseries.pvd`` + ``vtu/`` written as the run goes (ancfgen.post.timeseries),
then ``results.json``, ``shape.png``, ``trajectory.png`` and ``energy.png``. Eigen: ``results.json``
(frequencies, omega_max, spread, mode shapes) and ``modes.png``. Formats in docs/scenes.md.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from ancfgen.post.plots import plot_shapes
from ancfgen.scene.build import Model
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import DynamicResult, integrate
from ancfgen.solvers.eigen import EigenResult
from ancfgen.solvers.static import StaticResult, solve_static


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
    from ancfgen.post.stresses import stress_summary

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
    from ancfgen.post.timeseries import TimeSeries, default_vtu_every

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


def _run_eigen(model: Model, out_dir: Path, setup: float, log) -> EigenResult:
    from ancfgen.post.timeseries import plot_modes
    from ancfgen.solvers.eigen import natural_modes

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
