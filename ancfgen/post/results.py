"""results.json of a run and what ``ancfgen run`` prints, from the model and the solver's result (formats in
docs/scenes.md): ``write_static`` (with ``shape.png``; a surface also ``surface.vtu``), ``write_dynamic`` (after
the time series, with ``shape.png``, ``trajectory.png`` and ``energy.png``; also of a run stopped early, from the
rows it wrote), ``write_eigen`` (with ``modes.png``; a surface also ``modes.vtu``; each mode classified by
ancfgen.post.modes).

``Record`` is the results.json of one run, written whatever happens: its ``status`` is ``converged``,
``not_converged`` (the solver stopped: ``reason`` says where and why), ``interrupted`` (Ctrl-C or SIGTERM) or
``failed`` (an error; ``reason`` names it), with what the run was doing then; results.json is written first and
again after the plots (``files.plots``: the PNGs written), each time whole (a temporary file renamed).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ancfgen.model.mesh import Section
from ancfgen.model.rigid import RigidBody2D
from ancfgen.model.rotation import NodeRotation
from ancfgen.model.surface import SurfaceMesh
from ancfgen.model.volume import VolumeMesh
from ancfgen.post.modes import classify_modes
from ancfgen.post.plots import plot_shapes
from ancfgen.post.solids import vtu_arrays as solid_arrays
from ancfgen.post.surfaces import vtu_arrays
from ancfgen.post.timeseries import VTK_QUAD, TimeSeries, plot_modes, write_vtu
from ancfgen.scene.build import Model, SensorMap, SensorReading
from ancfgen.scene.schema import DynamicAnalysis, EigenAnalysis
from ancfgen.solvers.dynamics import DynamicResult
from ancfgen.solvers.eigen import EigenResult
from ancfgen.solvers.static import StaticResult

Log = Callable[..., object]

STATUSES = ("converged", "not_converged", "interrupted", "failed")  # results.json ``status``


class Record:
    """results.json of one run (``path``), written whatever happens: ``data`` gathers the keys as the run
    goes, ``phase`` says what the run is doing (the reason of an interruption or failure names it), ``stop``
    writes the record of a run that ended early."""

    def __init__(self, path: Path, scene: str, source: str, analysis: str):
        """A record that knows only the scene (a failure while the model is built writes this much)."""
        self.path, self.phase, self.t0 = path, "building the model", time.time()
        self.plots: list[str] = []  # the PNGs of this run written so far (results.json files.plots)
        self.data: dict[str, Any] = {"scene": scene, "source": source, "analysis": analysis, "status": "running",
                                     "reason": ""}

    def finish(self, converged: bool, reason: str) -> None:
        """The status of a run that reached its end (converged or not), written."""
        self.data |= {"status": "converged" if converged else "not_converged", "reason": reason}
        self.write()

    def stop(self, err: BaseException) -> None:
        """The status of a run that ended early (``interrupted`` for KeyboardInterrupt, else ``failed``) and
        the reason with the phase, written (keeps the status of a second call: the first says why)."""
        if self.data["status"] in ("interrupted", "failed"):
            return
        interrupted = isinstance(err, KeyboardInterrupt)
        why = (str(err) or "Ctrl-C") if interrupted else f"{type(err).__name__}: {err}"
        self.data |= {"status": "interrupted" if interrupted else "failed", "reason": f"{why} while {self.phase}"}
        self.plots = [p for p in PLOTS if (self.path.parent / p).is_file()
                      and (self.path.parent / p).stat().st_mtime >= self.t0]  # this run's, not an older run's
        self.write()

    def plotted(self, plots: list[str]) -> None:
        """Record the PNGs written after results.json, and write it again."""
        self.plots = plots
        self.write()

    def write(self) -> None:
        """results.json (with ``files.plots``), whole: written to a temporary file, renamed over the old one."""
        self.data.setdefault("files", {})["plots"] = self.plots
        tmp = self.path.with_name(self.path.name + ".tmp")
        tmp.write_text(json.dumps(self.data, indent=1) + "\n")
        tmp.replace(self.path)


PLOTS = ("shape.png", "trajectory.png", "energy.png", "modes.png")  # the PNGs a run may write


def common(model: Model) -> dict[str, Any]:
    """The keys every results.json starts with: scene, analysis, element, sizes."""
    scene, element = model.scene, model.element
    return {
        "scene": scene.name,
        "source": scene.source,
        "analysis": scene.kind,
        "element": {"variant": element.variant, "options": element.options, "law": element.law,
                    "quadrature": {t.name: len(t.weights) for t in element.terms},
                    "strategy": element.strategy,
                    "specialization": element.specialization.describe() if element.specialization else None},
        "elements": model.mesh.n_elements,
        "dofs": {"total": model.assembly.n_dof, "free": model.assembly.n_free,
                 "constraints": model.constraints.m if model.constraints is not None else 0},
    }


def plasticity(model: Model, out_dir: Path) -> dict[str, Any] | None:
    """results.json ``plasticity`` of a path-dependent law (ancfgen.model.history), with its committed state
    written to history.npz; None otherwise."""
    history = model.assembly.history
    if history is None:
        return None
    history.save(out_dir / "history.npz")
    plastic = history.plastic_points()
    return {"plastic_work": history.plastic_work, "plastic_points": int(plastic.sum()), "points": plastic.size,
            "plastic_elements": int(plastic.any(axis=1).sum()), "state": "history.npz",
            "state_names": list(history.names)}


def coordinates(model: Model, e: np.ndarray) -> dict[str, Any]:
    """Nodal values of a global vector, ``values[node][vector][component]``."""
    return {"layout": "(node, nodal vector, component)", "node_vectors": model.element.node_vectors,
            "values": model.mesh.node_values(model.mesh_part(e)).tolist()}


def bodies(model: Model, e: np.ndarray, v: np.ndarray) -> dict[str, Any]:
    """Per [[body]]: mass properties, and its coordinates and velocities at the last time."""
    out = {}
    for b, body in zip(model.scene.bodies, model.assembly.bodies):
        assert isinstance(body, RigidBody2D)  # a scene's [[body]]
        dofs = model.body_dofs(b.name)
        out[b.name] = {"mass": body.mass, "inertia": body.inertia, "coordinates": ["x", "y", "theta"],
                       "value": e[dofs].tolist(), "velocity": v[dofs].tolist()}
    return out


def log_sensors(log: Log, sensors: dict[str, SensorReading]) -> None:
    """One line per sensor: what it reads, its value and displacement."""
    for name, s in sensors.items():
        if "quantity" in s:  # a readout
            where = f"node {s['node']}" if "node" in s else f"at {s['at']}"
            log(f"  {name}: {s['quantity']} ({where}, {', '.join(s['components'])}) = "
                f"{np.array2string(np.array(s['value']), precision=9)}")
            continue
        if "body" in s:
            what = f"body {s['body']} (x, y, theta)"
        else:
            what = f"{s['vector']}(node {s['node']})" if "node" in s else f"{s['vector']}(u, v = {s['at']})"
        log(f"  {name}: {what} = {np.array2string(np.array(s['value']), precision=9)}"
            f"  displacement {np.array2string(np.array(s['displacement']), precision=9)}")


def stresses(model: Model, e: np.ndarray) -> dict[str, Any] | None:
    """results.json ``stresses``: the largest axial and shear stress and where (ancfgen.post.stresses); None
    for a variant without a recovery or a scene without elements."""
    from ancfgen.post.stresses import stress_summary

    if model.mesh.n_elements == 0 or isinstance(model.mesh, SurfaceMesh | VolumeMesh):  # strains in the .vtu
        return None
    if model.assembly.history is not None:  # the recovery's stresses are elastic; a plastic state has its own
        return None
    section, material = model.scene.section, model.scene.material
    assert isinstance(section, Section)  # a beam's
    if material is None:  # a section of stiffnesses: no depth, no modulus
        return None
    half_depth = (section.height if section.shape == "rectangle" else section.diameter) / 2
    try:
        return stress_summary(model.mesh, model.mesh_part(e), material.E, half_depth)
    except NotImplementedError:
        return None


def _summary(model: Model, message: str, seconds: float, extra: str = "") -> str:
    return (f"{model.scene.name}: {model.element.variant} x {model.mesh.n_elements}, {model.assembly.n_free} free "
            f"DOFs{extra}: {message} in {seconds:.3f} s")


def write_static(model: Model, result: StaticResult, record: Record, setup: float, log: Log) -> None:
    """results.json and shape.png of a static run, and its summary."""
    scene, out_dir = model.scene, record.path.parent
    sensors = model.sensors(result.e)
    data = common(model) | {
        "solver": result.statistics() | {"setup_seconds": setup},
        "load_factor": result.load_factor,
        "strain_energy": model.assembly.strain_energy(result.e),
        "sensors": sensors,
        "coordinates": coordinates(model, result.e),
    }
    largest = stresses(model, result.e)
    if largest is not None:
        data["stresses"] = largest
    plastic = plasticity(model, out_dir)
    if plastic is not None:
        data["plasticity"] = plastic
    if isinstance(model.mesh, SurfaceMesh):
        points, quads, arrays = vtu_arrays(model, result.e)
        write_vtu(out_dir / "surface.vtu", points, arrays, quads)
        data["files"] = {"paraview": "surface.vtu"}
    if isinstance(model.mesh, VolumeMesh):
        points, hexahedra, kind, arrays = solid_arrays(model, result.e)
        write_vtu(out_dir / "solid.vtu", points, arrays, hexahedra, kind)
        data["files"] = {"paraview": "solid.vtu"}
    record.data |= data
    record.finish(result.converged, result.message)
    log(_summary(model, result.message, result.seconds))
    log_sensors(log, sensors)
    if scene.output.plot:
        record.phase = "writing the plots"
        plot_shapes(model, result.e, out_dir / "shape.png",
                    f"{scene.name}: {model.element.variant}, {model.mesh.n_elements} elements, "
                    f"load factor {result.load_factor:.3g}")
        record.plotted(["shape.png"])


def write_dynamic(model: Model, result: DynamicResult | None, series: TimeSeries, record: Record, setup: float,
                  log: Log, stopped: BaseException | None = None) -> None:
    """After ``series.finish(result)``: results.json from its last state, and the plots. A run ``stopped``
    early (interrupted, or an error) is recorded from the rows it wrote, as ``stop`` says, with the solver's
    statistics when there is a ``result`` (the energy monitor's EnergyGrowthError carries one), else None."""
    scene, s, out_dir = model.scene, model.scene.solver, record.path.parent
    assert isinstance(s, DynamicAnalysis)  # a dynamic scene
    last = series.last
    if last is None:  # stopped before the state at t = 0 was recorded
        assert stopped is not None
        record.stop(stopped)
        return
    e, v = last.q, last.v
    sensors = model.sensors(e, last.t, last.qdd)
    labels = model.constraints.labels() if model.constraints is not None else []
    for name, read in model.sensor_maps.items():
        if isinstance(read, SensorMap):
            sensors[name]["velocity"] = read(v).tolist()
        elif isinstance(read, NodeRotation):
            sensors[name]["value"] = series.unwrapped(name, sensors[name]["value"])
            sensors[name]["velocity"] = read.rate(e, v).tolist()
    settings = {"setup_seconds": setup, "h": s.h, "rho_inf": s.rho_inf, "scheme": s.scheme, "newton": s.newton}
    statistics: dict[str, Any] = (dict(result.statistics()) if result is not None else
                                  {"converged": False, "t_end": last.t, "steps": series.steps})
    data = common(model) | {
        "solver": statistics | settings,
        "t": last.t,
        "energies": series.energies(),
        "max_violation": float(np.max(series.column("violation"))) if series.rows else 0.0,
        "sensors": sensors,
        "joints": [{"joint": i, "rows": [labels[r] for r in rows], "multipliers": last.lam[rows].tolist()}
                   for i, rows in enumerate(model.joint_rows)],
        "coordinates": coordinates(model, e),
        "velocities": coordinates(model, v),
        "bodies": bodies(model, e, v),
        "files": {"timeseries": "timeseries.csv", "rows": len(series.rows),
                  "paraview": "timeseries.pvd" if series.frames else None, "frames": len(series.frames)},
    }
    plastic = plasticity(model, out_dir)
    if plastic is not None:
        data["plasticity"] = plastic
    record.data |= data
    if stopped is not None:
        record.stop(stopped)
        log(f"{scene.name}: {record.data['status']} at t = {last.t:.6g} s ({record.data['reason']}); "
            f"{len(series.rows)} rows kept in {out_dir / 'timeseries.csv'}")
    else:
        assert result is not None
        record.finish(result.converged, result.message)
        energies = series.energies()
        log(_summary(model, result.message, result.seconds,
                     f", {model.constraints.m if model.constraints else 0} constraints"))
        log("  compiled step (C Newton loop)" if result.compiled_step
            else f"  Python step: {result.python_step_reason}")
        if energies:
            drift = energies["E_total"] - series.rows[0][series.columns.index("E_total")]
            log(f"  energies at t = {last.t:.6g} s: kinetic {energies['E_kin']:.6g} J, strain "
                f"{energies['E_strain']:.6g} J; total changed by {drift:.3g} J")
        log_sensors(log, sensors)
    if scene.output.plot:
        record.phase = "writing the plots"
        title = f"{scene.name}: {model.element.variant}, {model.mesh.n_elements} elements, t = {last.t:.4g} s"
        plot_shapes(model, e, out_dir / "shape.png", title)
        record.plotted(["shape.png", *series.plot(title)])


def write_eigen(model: Model, result: EigenResult, record: Record, setup: float, log: Log) -> None:
    """results.json and modes.png of an eigen analysis, and its summary."""
    scene, s, out_dir = model.scene, model.scene.solver, record.path.parent
    assert isinstance(s, EigenAnalysis)  # an eigen scene
    data = common(model) | {"solver": result.statistics() | {"setup_seconds": setup, "about": s.about,
                                                             "modes": s.modes}}
    if result.static is not None:
        data["static"] = result.static.statistics()
    m = result.modes
    # the classification measures a line's or a surface's deformations; a solid's modes go unlabelled
    solid = isinstance(model.mesh, VolumeMesh)
    classes = classify_modes(model.assembly, m, result.e) if m is not None and not solid else []
    if m is not None:
        data |= {
            "frequencies": m.frequencies.tolist(), "omegas": m.omegas.tolist(), "omega_max": m.omega_max,
            "frequency_max": m.omega_max / (2 * math.pi), "spread": m.spread,
            "shapes": {"layout": "(mode, node, nodal vector, component), mass-normalized",
                       "node_vectors": model.element.node_vectors,
                       "values": m.shapes.reshape(len(m.shapes), *model.mesh.nodes.shape).tolist()},
            "classification": [c.record() for c in classes],
        }
    data["coordinates"] = coordinates(model, result.e)
    if m is not None and isinstance(model.mesh, SurfaceMesh | VolumeMesh):  # the modes' positions at the nodes
        if solid:
            points, cells, kind, _ = solid_arrays(model, result.e)
        else:
            (points, cells, _), kind = vtu_arrays(model, result.e), VTK_QUAD
        position = model.element.vector_index("r")
        shapes = m.shapes[:, : model.mesh.n_dof].reshape(len(m.shapes), *model.mesh.nodes.shape)[:, :, position]
        write_vtu(out_dir / "modes.vtu", points, {f"mode_{j + 1}": phi for j, phi in enumerate(shapes)}, cells,
                  kind)
        data["files"] = {"paraview": "modes.vtu"}
    record.data |= data
    record.finish(result.converged, result.message)
    log(_summary(model, result.message, result.seconds))
    if m is not None:
        log("  mode  frequency [Hz]" + ("" if solid else "  label           dominant fraction  spurious"))
        for j, f in enumerate(m.frequencies):
            if solid:
                log(f"  {j + 1:4d}  {f:14.6g}")
                continue
            c = classes[j]
            log(f"  {j + 1:4d}  {f:14.6g}  {c.label:14s}  {max(c.fractions.values()):17.3f}  {c.spurious or ''}".rstrip())
        log(f"  omega_max = {m.omega_max:.6g} rad/s, spread omega_max / omega_1 = {m.spread:.6g}")
    if m is not None and scene.output.plot:
        record.phase = "writing the plots"
        plot_modes(model, m, result.e, out_dir / "modes.png", f"{scene.name}: {model.element.variant}, "
                   f"{model.mesh.n_elements} elements, about the {s.about}",
                   labels=[c.caption() for c in classes] if classes else None)
        record.plotted(["modes.png"])
