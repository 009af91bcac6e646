"""One scene, end to end: scene -> model (ancfgen.scene.build, built once) -> analysis (ancfgen.solvers) ->
results (ancfgen.post.results; formats in docs/scenes.md).

Static: ``results.json`` and ``shape.png``. Dynamic: ``timeseries.csv``, ``timeseries.pvd`` + ``vtu/`` written
as the run goes (ancfgen.post.timeseries, energies from ancfgen.model.energy), then ``results.json``,
``shape.png``, ``trajectory.png`` and ``energy.png``. Eigen: ``results.json`` and ``modes.png``.

Whatever happens after the model is built, results.json is written with the run's ``status`` (converged,
not_converged, interrupted, failed) and ``reason``: an interrupted or failed dynamic run keeps its time series
and records its last state (``t``) with the plots of its rows; a static one the last load factor reached. A
dynamic run stopped by the energy monitor (EnergyGrowthError: the energy grew beyond ``energy_tolerance``) is
a failed one, recorded with the solver's statistics up to the last accepted state.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from pathlib import Path

from ancfgen.model.energy import EnergyAccount
from ancfgen.post import results
from ancfgen.post.results import Log, Record
from ancfgen.post.timeseries import TimeSeries, default_vtu_every
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import DynamicAnalysis, EigenAnalysis, Scene
from ancfgen.solvers.dynamics import DynamicResult, EnergyGrowthError, integrate
from ancfgen.solvers.eigen import EigenResult, natural_modes
from ancfgen.solvers.static import StaticResult, solve_static


class OutputError(ValueError):
    """The results folder cannot be made or written (``ancfgen run`` exits 2, before the model is built)."""


def results_folder(scene: Scene, out_dir: str | Path | None = None) -> Path:
    """The folder a run writes: ``out_dir`` as given (anywhere: the caller chose it), else the scene's
    [output] folder (inside the working directory: Scene.validate), else ``results/<name>`` (a name is one
    path component: Scene.validate). OutputError when it is a file, or its nearest existing parent is not a
    writable folder; nothing is made here (a scene found impossible while its model is built writes nothing)."""
    folder = Path(out_dir or scene.output.folder or Path("results") / scene.name)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: the results folder is a file")
    parent = next(p for p in (folder, *folder.absolute().parents) if p.exists())
    if not parent.is_dir():
        raise OutputError(f"{folder}: cannot make the results folder: {parent} is a file")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{folder}: cannot write the results folder: {parent} is not writable")
    return folder


def _make(folder: Path) -> None:
    """Make the results folder; OutputError (with the system's reason) when that fails."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputError(f"{folder}: cannot make the results folder: {err.strerror or err}") from None


def run_scene(scene: Scene, out_dir: str | Path | None = None,
              log: Log = print) -> tuple[Model, StaticResult | DynamicResult | EigenResult, Path]:
    """Run a scene's analysis and write its results folder (``results_folder``); returns the model, the result
    (StaticResult, DynamicResult or EigenResult; each has ``converged`` and ``message``) and the folder.

    results.json is written whatever happens (ancfgen.post.results.Record): a run interrupted (KeyboardInterrupt)
    or failed (an exception) records its status, the reason and what exists (a dynamic run: its last state and
    the plots of its rows), then the exception goes on to the caller. A SceneError found while the model is
    built (an impossible combination) writes nothing."""
    t0 = time.perf_counter()
    out = results_folder(scene, out_dir)
    record = Record(out / "results.json", scene.name, scene.source, scene.kind)
    try:
        model = Model.from_scene(scene)
    except SceneError:
        raise
    except BaseException as err:
        _stopped(record, err)
        raise
    setup = time.perf_counter() - t0
    _make(out)
    record.data |= results.common(model)
    record.phase = f"solving (the {scene.kind} analysis)"
    result: StaticResult | DynamicResult | EigenResult
    try:
        if scene.kind == "dynamic":
            result = _run_dynamic(model, record, setup, log)
        elif scene.kind == "eigen":
            result = _run_eigen(model, record, setup, log)
        else:
            result = _run_static(model, record, setup, log)
    except BaseException as err:
        _stopped(record, err)
        raise
    log(f"  results in {out}/")
    return model, result, out


def _stopped(record: Record, err: BaseException) -> None:
    """Write the record of a run that ended early, if its folder can be written (the exception that stopped the
    run says more than one about results.json)."""
    with contextlib.suppress(OSError):
        record.path.parent.mkdir(parents=True, exist_ok=True)
        record.stop(err)


def _run_static(model: Model, record: Record, setup: float, log: Log) -> StaticResult:
    tty = sys.stdout.isatty()

    def progress(lam: float) -> None:
        record.data["load_factor"] = lam  # the last converged load factor, recorded if the run stops
        if tty:
            log(f"\r  load factor {lam:6.3f} [{'#' * int(30 * lam):<30}]", end="")

    record.data["load_factor"] = 0.0
    result = model.solve(progress=progress)
    if tty:
        log("")
    record.phase = "writing the results"
    results.write_static(model, result, record, setup, log)
    return result


class _ProgressBar:
    """One line, redrawn when the percentage changes: simulated time, bar, wall time."""

    def __init__(self, log: Log, t_end: float):
        self.log, self.t_end, self.last, self.t0 = log, t_end, -1, time.perf_counter()

    def __call__(self, fraction: float) -> None:
        pct = int(100 * fraction)
        if pct != self.last:
            self.last = pct
            self.log(f"\r  t = {fraction * self.t_end:9.4g} s [{'#' * (30 * pct // 100):<30}] {pct:3d} %  "
                     f"{time.perf_counter() - self.t0:7.1f} s", end="")


def _run_dynamic(model: Model, record: Record, setup: float, log: Log) -> DynamicResult:
    scene, s, out_dir = model.scene, model.scene.solver, record.path.parent
    assert isinstance(s, DynamicAnalysis)  # run_scene dispatches by scene.kind
    vtu_every = scene.output.vtu_every
    if vtu_every is None:
        vtu_every = default_vtu_every(s.t_end, s.h, s.output_every)
    account = EnergyAccount(model.assembly, model.loads, model.constraints, (s.rayleigh_mass, s.rayleigh_stiffness))
    series = TimeSeries(model, account, out_dir, s.output_every, vtu_every, booked=True)
    tty = sys.stdout.isatty()
    try:
        result = integrate(model.assembly, model.loads, model.constraints, s, q0=model.q0, v0=model.v0,
                           length_scale=model.length_scale, record=series.record, every=1,
                           progress=_ProgressBar(log, s.t_end) if tty else None, account=account)
    except BaseException as err:  # interrupted or failed: the record of the rows written, then the exception
        if tty:
            log("")
        series.finish()
        try:
            stopped = err.result if isinstance(err, EnergyGrowthError) else None  # its statistics, energy's too
            results.write_dynamic(model, stopped, series, record, setup, log, stopped=err)
        except Exception as also:  # noqa: BLE001 -- the record without the last state; the first error goes on
            log(f"  writing the results of the stopped run failed too: {type(also).__name__}: {also}")
            record.data["t"] = series.last.t if series.last else None
            record.stop(err)
        raise
    if tty:
        log("")
    series.finish(result)
    record.phase = "writing the results"
    results.write_dynamic(model, result, series, record, setup, log)
    return result


def _run_eigen(model: Model, record: Record, setup: float, log: Log) -> EigenResult:
    s = model.scene.solver
    assert isinstance(s, EigenAnalysis)  # run_scene dispatches by scene.kind
    t0 = time.perf_counter()
    e, static = model.mesh.e_ref.copy(), None
    if s.about == "static":
        static = solve_static(model.assembly, model.loads, s.static, length_scale=model.length_scale)
        e = static.e
    result = EigenResult(False, "", e, static=static)
    if static is not None and not static.converged:
        result.message = f"the static solve failed: {static.message}"
    else:
        try:
            result.modes = natural_modes(model.assembly, s.modes, e=e, G=model.linearized_joints(e))
            result.converged = True
            result.message = f"{len(result.modes.frequencies)} modes about the {s.about} configuration"
        except (RuntimeError, ValueError) as err:
            result.message = str(err)
    result.seconds = time.perf_counter() - t0
    record.phase = "writing the results"
    results.write_eigen(model, result, record, setup, log)
    return result
