"""What the work-precision sections share: the static cantilever in both codes, medians, tables, ratios, plots.

Every timed measurement is an item of ``Runner.timed`` (module-level functions, picklable items): one item
is one repeat of every model at one point, so that ancfgen and Exudyn alternate within a repeat and the
load of a shared machine falls on both. Ratios are ancfgen / Exudyn of the medians measured in this run.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ancfgen.bench import pendulum as pe
from ancfgen.bench.common import DOCS, eii, exu
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models
from ancfgen.study.elastica import cantilever_tip

# the spine's static cantilever (scenes/cantilever.toml)
L, SIDE, E, NU, RHO = 2.0, 0.1, 2.07e11, 0.3, 7850.0
AREA, INERTIA = SIDE**2, SIDE**4 / 12
EI, EA = E * INERTIA, E * AREA
STATIC_TOL = 1e-10  # Newton tolerance of the static runs (ancfgen's default; Exudyn: 1e-10 L on the increment)


@dataclass(frozen=True)
class StaticModel:
    """One static cantilever model. code "ancfgen": kind = variant; code "Exudyn": kind = the Exudyn object.
    ``tol``: ancfgen rtol_residual = rtol_increment = tol; Exudyn newton.residualMode = 1 (L2 norm of the
    coordinate increment) with absoluteTolerance = tol L."""

    code: str
    label: str
    kind: str
    options: tuple = ()  # (key, value) pairs
    quadrature: tuple = ()  # (term, order) pairs; order an int or a tuple
    tol: float = STATIC_TOL
    reduced: int = 0  # Exudyn useReducedOrderIntegration
    nu: float = NU  # Poisson's ratio (only the continuum elements use it)


@dataclass(frozen=True)
class StaticPoint:
    """The cantilever along x (angle = 0: in the x-y plane; else a spatial beam) with the tip load
    load L^2/EI in the plane turned about x by ``angle``: force P (0, -cos angle, -sin angle)."""

    load: float
    n_el: int
    models: tuple[StaticModel, ...]
    angle: float = 0.0
    dim: int = 2


def tip_load(p: StaticPoint) -> np.ndarray:
    """The tip force P = load EI / L^2, downwards (2D) or at ``angle`` in the y-z plane (3D)."""
    P = p.load * EI / L**2
    if p.dim == 2:
        return np.array([0.0, -P])
    return P * np.array([0.0, -math.cos(p.angle), -math.sin(p.angle)])


def shear_stiffness(nu: float) -> float:
    """GAs = k_s G A with Cowper's k_s of the square section."""
    return models.cowper(nu) * E / (2 * (1 + nu)) * AREA


def elastica_tip(load: float, shear: bool = False, angle: float = 0.0, dim: int = 2, nu: float = NU) -> np.ndarray:
    """Tip of the extensible (shear: Reissner's shearable, GAs = k_s G A of nu) elastica by solve_bvp
    (ancfgen.study.elastica) under P = load EI/L^2; in 3D the planar solution (x, y) turned about x by
    ``angle``: (x, y cos angle, y sin angle), the exact solution of the rotated problem for an isotropic
    section (the load stays in the turned plane, so the deformed line does)."""
    x, y = cantilever_tip(L, EI, EA, 0.0, -load * EI / L**2, GAs=shear_stiffness(nu) if shear else math.inf)
    if dim == 2:
        return np.array([x, y])
    return np.array([x, y * math.cos(angle), y * math.sin(angle)])


def _quadrature(q: tuple) -> dict | None:
    return {k: list(v) if isinstance(v, tuple) else v for k, v in q} or None


def ancfgen_static(m: StaticModel, p: StaticPoint) -> Callable[[], tuple]:
    """A solver closure (model built outside the timing) returning (converged, tip, message)."""
    el = ElementType(m.kind, dict(m.options), _quadrature(m.quadrature))
    mesh, asm = models.cantilever(el, p.n_el, L, Material(E, m.nu, RHO), Section("rectangle", SIDE, SIDE),
                                  axial_slope=False)
    loads = LoadSet(mesh)
    loads.add_force(mesh.end_node, tip_load(p))
    settings = StaticSettings(rtol_residual=m.tol, rtol_increment=m.tol)

    def solve():
        r = solve_static(asm, loads, settings, length_scale=L)
        return r.converged, mesh.node_values(r.e)[mesh.end_node, 0, : p.dim].copy(), r.message

    return solve


def exudyn_static(m: StaticModel, p: StaticPoint) -> Callable[[], tuple]:
    """The same cantilever in Exudyn: ObjectANCFCable2D, ObjectBeamGeometricallyExact2D or (3D)
    ObjectANCFCable on NodePointSlope1; clamp by CoordinateConstraints (the axial slope free)."""
    n_el = p.n_el
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    if m.kind == "ObjectANCFCable2D":
        nodes = [mbs.AddNode(eii.NodePoint2DSlope1(referenceCoordinates=[L * i / n_el, 0.0, 1.0, 0.0]))
                 for i in range(n_el + 1)]
        for i in range(n_el):
            mbs.AddObject(eii.ObjectANCFCable2D(nodeNumbers=[nodes[i], nodes[i + 1]], length=L / n_el,
                                                massPerLength=RHO * AREA, axialStiffness=EA,
                                                bendingStiffness=EI, useReducedOrderIntegration=m.reduced))
        clamp: tuple[int, ...] = (0, 1, 3)  # the node's coordinates held
    elif m.kind == "ObjectANCFCable":
        nodes = [mbs.AddNode(eii.NodePointSlope1(referenceCoordinates=[L * i / n_el, 0.0, 0.0, 1.0, 0.0, 0.0]))
                 for i in range(n_el + 1)]
        for i in range(n_el):
            mbs.AddObject(eii.ObjectANCFCable(nodeNumbers=[nodes[i], nodes[i + 1]], length=L / n_el,
                                              massPerLength=RHO * AREA, axialStiffness=EA, bendingStiffness=EI,
                                              useReducedOrderIntegration=m.reduced))
        clamp = (0, 1, 2, 4, 5)
    elif m.kind == "ObjectBeamGeometricallyExact2D":
        nodes = [mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[L * i / n_el, 0.0, 0.0]))
                 for i in range(n_el + 1)]
        for i in range(n_el):
            mbs.AddObject(eii.ObjectBeamGeometricallyExact2D(
                nodeNumbers=[nodes[i], nodes[i + 1]], length=L / n_el, massPerLength=RHO * AREA,
                crossSectionInertia=RHO * INERTIA, bendingStiffness=EI, axialStiffness=EA,
                shearStiffness=shear_stiffness(NU)))
        clamp = (0, 1, 2)
    else:
        raise ValueError(f"exudyn_static: unknown Exudyn object {m.kind!r}")
    m_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for c in clamp:
        mk = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[m_ground, mk]))
    tip_marker = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=tip_marker, loadVector=[*tip_load(p), 0.0][:3]))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.sensors.active = False
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.parallel.numberOfThreads = 1
    st = ss.staticSolver
    st.numberOfLoadSteps = 10
    st.adaptiveStep = True
    st.verboseMode = 0
    # criterion on the coordinate increment (residualMode = 1, tol L absolute), comparable to ancfgen's; with
    # Exudyn's default residual criterion the cantilever fails from 64 elements on (its round-off floor)
    st.newton.residualMode = 1
    st.newton.absoluteTolerance = m.tol * L
    st.newton.relativeTolerance = 1e-14

    def solve():
        mbs.systemData.SetODE2Coordinates(mbs.systemData.GetODE2Coordinates(exu.ConfigurationType.Reference) * 0,
                                          exu.ConfigurationType.Initial)
        try:
            ok, note = bool(exu.SolveStatic(mbs, ss)), ""
        except exu.SolverError as err:
            ok, note = False, f"SolverError: {err}"
        tip = np.array(mbs.GetNodeOutput(nodes[-1], exu.OutputVariableType.Position)[: p.dim])
        return ok, tip, note

    return solve


def static_repeat(p: StaticPoint) -> list[tuple]:
    """One repeat of every model of the point, in order: (label, seconds, converged, tip, message)."""
    out = []
    for m in p.models:
        solve = (ancfgen_static if m.code == "ancfgen" else exudyn_static)(m, p)
        t0 = time.perf_counter()
        ok, tip, msg = solve()
        out.append((m.label, time.perf_counter() - t0, ok, tip, msg))
    return out


def static_solution(item: tuple[StaticModel, StaticPoint]) -> np.ndarray:
    """Untimed: the tip of one model (references: converged runs); NaN where Newton failed."""
    ok, tip, _ = (ancfgen_static if item[0].code == "ancfgen" else exudyn_static)(*item)()
    return tip if ok else np.full(item[1].dim, math.nan)


def repeated(items: list, repeats: int) -> list:
    """The timed items of ``repeats`` repeats: every point once per repeat, repeat after repeat."""
    return [item for _ in range(repeats) for item in items]


def median_samples(results: list[list[tuple]], keys: list) -> dict:
    """{(key, label): (median seconds, sample of the median run)} from the outputs of ``repeated`` items
    (``keys[i]`` is the key of result i)."""
    groups: dict = {}
    for key, samples in zip(keys, results):
        for s in samples:
            groups.setdefault((key, s[0]), []).append(s)
    out = {}
    for k, ss in groups.items():
        order = sorted(ss, key=lambda s: s[1])
        out[k] = (statistics.median(s[1] for s in ss), order[len(order) // 2])
    return out


@dataclass
class Point:
    """One point of a work-precision plot: code, model, swept value, seconds and error (and further errors)."""

    code: str  # "ancfgen" or "Exudyn"
    model: str  # e.g. "cable2d 5/4"
    key: float  # the swept value: elements, h, tolerance
    seconds: float
    error: float
    note: str = ""
    other: dict = field(default_factory=dict)  # further errors, by column name


def code_of(label: str) -> str:
    """"Exudyn" for Exudyn's object names, else "ancfgen"."""
    return "Exudyn" if label.startswith("Object") else "ancfgen"


def fmt_key(key: float) -> str:
    """A swept value as the tables print it."""
    return f"{key:d}" if isinstance(key, int) else f"{key:g}"


def fmt_err(x: float) -> str:
    """An error as the tables print it ("fails" when not finite)."""
    return "fails" if not np.isfinite(x) else f"{x:.2e}"


def table(points: list[Point], key_name: str, unit: str, error_name: str = "error") -> list[str]:
    """The Markdown table of the points, model by model in order of the swept value."""
    others = list(dict.fromkeys(k for p in points for k in p.other))
    head = f"| code | model | {key_name} | time [s] | {error_name} [{unit}] |" + "".join(f" {o} [{unit}] |"
                                                                                     for o in others)
    lines = [head + " note |", "| --- | --- | ---: | ---: | ---: |" + " ---: |" * len(others) + " --- |"]
    for m in dict.fromkeys(p.model for p in points):
        for p in sorted((p for p in points if p.model == m), key=lambda p: p.key):
            extra = "".join(f" {fmt_err(p.other[o]) if o in p.other else ''} |" for o in others)
            lines.append(f"| {p.code} | {m} | {fmt_key(p.key)} | {p.seconds:.4f} | {fmt_err(p.error)} |{extra} "
                         f"{p.note} |")
    return lines + [""]


def ratio_rows(points: list[Point], pairs) -> list[tuple]:
    """(ancfgen model, Exudyn model, key, time ratio, error ancfgen, error Exudyn) of every matched pair."""
    rows = []
    for mine, peer in pairs:
        for key in sorted({p.key for p in points}):
            a = [p for p in points if p.model == mine and p.key == key]
            b = [p for p in points if p.model == peer and p.key == key]
            if a and b:
                rows.append((mine, peer, key, a[0].seconds / b[0].seconds, a[0].error, b[0].error))
    return rows


def ratios(points: list[Point], pairs, key_name: str) -> list[str]:
    """The table of time ratios ancfgen / Exudyn of the model pairs at equal swept values."""
    rows = ratio_rows(points, pairs)
    if not rows:
        return []
    lines = [(f"| ancfgen model | Exudyn model | {key_name} | time ratio ancfgen/Exudyn | error ancfgen | "
             "error Exudyn |"), "| --- | --- | ---: | ---: | ---: | ---: |"]
    lines += [f"| {a} | {b} | {fmt_key(k)} | {r:.2f} | {fmt_err(ea)} | {fmt_err(eb)} |"
              for a, b, k, r, ea, eb in rows]
    return lines + ["", verdict(rows, key_name), ""]


def verdict(rows: list[tuple], key_name: str) -> str:
    """Where ancfgen is slower (ratio >= 1.005, i.e. above 1.00 as printed) or less accurate (error > 1.05 x Exudyn's), in words."""
    slower = [f"{a} at {key_name} {fmt_key(k)} ({r:.2f}x)" for a, b, k, r, ea, eb in rows if r >= 1.005]
    worse = [f"{a} at {key_name} {fmt_key(k)} ({fmt_err(ea)} against {fmt_err(eb)})"
             for a, b, k, r, ea, eb in rows
             if not np.isfinite(ea) and np.isfinite(eb) or np.isfinite(ea) and np.isfinite(eb) and ea > 1.05 * eb]
    parts = [f"**ancfgen is slower** than Exudyn here: {'; '.join(slower)}." if slower
             else "ancfgen is faster than Exudyn at every point of this table."]
    parts.append(f"**ancfgen is less accurate** here: {'; '.join(worse)}." if worse
                 else "Its error is nowhere more than 5 % above Exudyn's.")
    return " ".join(parts)


def plot(points: list[Point], title: str, unit: str, path: Path, error_name: str = "error") -> None:
    """Log-log error against wall time, one line per model (ordered by the swept value)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    for m in dict.fromkeys(p.model for p in points):
        ps = sorted((p for p in points if p.model == m and np.isfinite(p.error) and p.error > 0),
                    key=lambda p: p.key)
        if ps:
            code = ps[0].code
            ax.loglog([p.seconds for p in ps], [p.error for p in ps], marker="o" if code == "ancfgen" else "s",
                      ls="-" if code == "ancfgen" else "--", label=f"{code}: {m}")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"{error_name} [{unit}]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def section(title: str, text: str, points: list[Point], key_name: str, unit: str, png: str | None,
            pairs=(), error_name: str = "error", plotted=None) -> list[str]:
    """A report section: heading, text (the references), plot (of the models ``plotted`` accepts; default
    all), table, ratios and verdict."""
    lines = [f"## {title}", "", text, ""]
    if png:
        plot([p for p in points if plotted is None or plotted(p.model)], title, unit, DOCS / png, error_name)
        lines += [f"![work-precision]({png})", ""]
    return lines + table(points, key_name, unit, error_name) + ratios(points, pairs, key_name)


# ---- flexible pendulum (ancfgen.bench.pendulum) --------------------------------------------------------
PENDULUM_KEYS = {"modified": "cable2d, modified Newton", "full": "cable2d, full Newton",
                 "Exudyn": "ObjectANCFCable2D, modified Newton"}


@dataclass(frozen=True)
class PendulumPoint:
    """``tol``: ancfgen tol_increment (|dq_i| <= tol, m: L = 1 m; slopes 1), Exudyn newton.residualMode = 1
    with absoluteTolerance = tol (L2 norm of the coordinate increment)."""

    n_el: int
    h: float
    t_end: float
    tol: float = 1e-10
    runs: tuple[str, ...] = ("modified", "full", "Exudyn")


def pendulum_repeat(p: PendulumPoint) -> list[tuple]:
    """One repeat of each run of the point, alternating the codes: (label, seconds, completed, tip, note)."""
    out = []
    for key in p.runs:
        if key == "Exudyn":
            if exu is None:
                continue
            r = pe.exudyn_run(pe.SOFT, p.n_el, p.t_end, h=p.h, tol=p.tol)
        else:
            r = pe.ancfgen_run(pe.SOFT, p.n_el, p.t_end, h=p.h, newton=key, tol=p.tol)
        out.append((PENDULUM_KEYS[key], r.seconds, r.ok and r.t >= p.t_end * (1 - 1e-9), r.tip, r.note))
    return out


def pendulum_reference(item: tuple[int, float, float]) -> np.ndarray:
    """Untimed: the tip at t_end of an ancfgen run (n_el, h, t_end), modified Newton (a converged run)."""
    n, h, t_end = item
    r = pe.ancfgen_run(pe.SOFT, n, t_end, h=h)
    if not r.ok:
        raise RuntimeError(f"pendulum reference run {item} failed: {r.note}")
    return r.tip


def to_points(med: dict, error: Callable) -> list[Point]:
    """Points from ``median_samples`` output; error(key, label, sample) -> (error, {other errors})."""
    out = []
    for (key, label), (seconds, s) in med.items():
        err, other = error(key, label, s) if s[2] else (math.nan, {})
        out.append(Point(code_of(label), label, key, seconds, err, s[4], other))
    return out
