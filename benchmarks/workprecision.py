"""Work-precision report: error against wall time, ancfgen and Exudyn side by side on the same models.

Run: ``ancfgen bench`` (or ``python benchmarks/workprecision.py [--repeats 3] [--quick] [--no-doc]``). Needs the
optional extra ``bench`` (``pip install -e ".[bench]"``: Exudyn 1.13) for the peer columns; without it the
ancfgen columns are still measured and the report says the peer is missing. Writes
``docs/benchmarks/workprecision.md`` and its PNG plots with the numbers of this run and the machine.

Benchmarks (every error names its reference):

1. Static cantilever (the spine's, scenes/cantilever.toml): L = 2 m, 0.1 m square steel section
   (E = 2.07e11 Pa), clamped, dead tip load P L^2/EI = 3 and 10. Reference: the extensible elastica solved by
   scipy's solve_bvp in tests/reference/elastica.py (analytic model, ~1e-14 L); for the shear-deformable
   variants Reissner's shearable elastica with GAs = k_s G A (nu = 0.3, Cowper's k_s). ancfgen: cable2d
   (quadrature 5/4, its default, and 5/3, Exudyn's), geb2d, geb2d_quadratic, beam2d_svq; Exudyn:
   ObjectANCFCable2D (against cable2d) and ObjectBeamGeometricallyExact2D (against geb2d). Both codes run
   load-stepped Newton to tight tolerances, so the error is the discretization's. Time: wall time of the
   solve (model construction excluded), median of ``--repeats``.
2. Flexible pendulum (the dynamics issue's, benchmarks/pendulum_exudyn.py): cable2d against
   ObjectANCFCable2D, generalized-alpha rho_inf = 0.8, h = 1e-3, t_end = 1 s, modified and full Newton.
   Reference: a converged ancfgen run (512 elements, h = 1.25e-4; flagged as such).

Exudyn runs with one thread; the two codes alternate within each repeat so that the load of a shared
machine falls on both. Ratios are ancfgen / Exudyn of the medians measured in this run.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from ancfgen.assembly import Assembly
from ancfgen.element import ElementType
from ancfgen.loads import LoadSet
from ancfgen.mesh import Material, Section, straight_line
from ancfgen.static import StaticSettings, solve_static
from benchmarks.common import report_parser
from benchmarks.locking import clamped_dofs
from tests.reference.elastica import cantilever_tip

try:
    import exudyn as exu
    import exudyn.itemInterface as eii
except ImportError:  # the peer is optional
    exu = None

OUTPUT = ROOT / "docs" / "benchmarks" / "workprecision.md"
L, SIDE, E, NU = 2.0, 0.1, 2.07e11, 0.3
AREA, INERTIA = SIDE**2, SIDE**4 / 12
EI, EA = E * INERTIA, E * AREA
KS = 10 * (1 + NU) / (12 + 11 * NU)
GAS = KS * E / (2 * (1 + NU)) * AREA
LOADS = (3.0, 10.0)


@dataclass
class Point:
    code: str  # "ancfgen" or "Exudyn"
    model: str  # e.g. "cable2d 5/4"
    n_el: int
    seconds: float
    error: float
    note: str = ""


def median_time(fn, repeats: int) -> tuple[float, object]:
    out, samples = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples), out


# ---- static cantilever ------------------------------------------------------------------------------------
ANCFGEN_STATIC = (
    ("cable2d 5/4", "cable2d", {}, {"axial": 5, "bending": 4}, False),
    ("cable2d 5/3", "cable2d", {}, {"axial": 5, "bending": 3}, False),
    ("geb2d", "geb2d", {}, None, True),
    ("geb2d_quadratic", "geb2d_quadratic", {}, None, True),
    ("beam2d_svq", "beam2d_svq", {}, None, True),
)


def ancfgen_static(variant, options, quadrature, n_el, P):
    """Returns a solver closure (model built outside the timing) and the tip reader."""
    el = ElementType(variant, options, quadrature)
    mesh = straight_line(el, [0.0, 0.0], [L, 0.0], n_el, Material(E, NU, 7850.0), Section("rectangle", SIDE, SIDE))
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[clamped_dofs(mesh)] = True
    asm = Assembly(mesh, fixed)
    loads = LoadSet(mesh)
    loads.add_force(mesh.end_node, [0.0, -P])
    settings = StaticSettings()

    def solve():
        r = solve_static(asm, loads, settings, length_scale=L)
        return r.converged, mesh.node_values(r.e)[mesh.end_node, 0, :2].copy(), r.message

    return solve


def exudyn_static(kind, n_el, P):
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    if kind == "ObjectANCFCable2D":
        nodes = [mbs.AddNode(eii.NodePoint2DSlope1(referenceCoordinates=[L * i / n_el, 0.0, 1.0, 0.0]))
                 for i in range(n_el + 1)]
        for i in range(n_el):
            mbs.AddObject(eii.ObjectANCFCable2D(nodeNumbers=[nodes[i], nodes[i + 1]], length=L / n_el,
                                                massPerLength=7850.0 * AREA, axialStiffness=EA,
                                                bendingStiffness=EI, useReducedOrderIntegration=0))
        clamp = (0, 1, 3)
    else:
        nodes = [mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[L * i / n_el, 0.0, 0.0]))
                 for i in range(n_el + 1)]
        for i in range(n_el):
            mbs.AddObject(eii.ObjectBeamGeometricallyExact2D(
                nodeNumbers=[nodes[i], nodes[i + 1]], physicsLength=L / n_el, physicsMassPerLength=7850.0 * AREA,
                physicsCrossSectionInertia=7850.0 * INERTIA, physicsBendingStiffness=EI,
                physicsAxialStiffness=EA, physicsShearStiffness=GAS))
        clamp = (0, 1, 2)
    m_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for c in clamp:
        m = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[m_ground, m]))
    tip_marker = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=tip_marker, loadVector=[0.0, -P, 0.0]))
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
    # criterion on the coordinate increment (residualMode = 1, 1e-10 m absolute), comparable to ancfgen's; with
    # Exudyn's default residual criterion the cantilever fails from 64 elements on (its round-off floor)
    st.newton.residualMode = 1
    st.newton.absoluteTolerance = 1e-10
    st.newton.relativeTolerance = 1e-14

    def solve():
        mbs.systemData.SetODE2Coordinates(mbs.systemData.GetODE2Coordinates(exu.ConfigurationType.Reference) * 0,
                                          exu.ConfigurationType.Initial)
        try:
            ok, note = bool(exu.SolveStatic(mbs, ss)), ""
        except exu.SolverError as err:
            ok, note = False, f"SolverError: {err}"
        tip = np.array(mbs.GetNodeOutput(nodes[-1], exu.OutputVariableType.Position)[:2])
        return ok, tip, note

    return solve


def static_benchmark(repeats: int, meshes) -> dict:
    results = {}
    for load in LOADS:
        P = load * EI / L**2
        refs = {False: np.array(cantilever_tip(L, EI, EA, 0.0, -P)),
                True: np.array(cantilever_tip(L, EI, EA, 0.0, -P, GAs=GAS))}
        points = []
        for n in meshes:
            for label, variant, options, quad, shear in ANCFGEN_STATIC:
                if variant == "beam2d_svq" and n > 64:
                    continue
                t, (ok, tip, msg) = median_time(ancfgen_static(variant, options, quad, n, P), repeats)
                points.append(Point("ancfgen", label, n, t, np.linalg.norm(tip - refs[shear]) / L if ok else math.nan,
                                    "" if ok else msg))
            if exu is not None:
                for kind, shear in (("ObjectANCFCable2D", False), ("ObjectBeamGeometricallyExact2D", True)):
                    t, (ok, tip, msg) = median_time(exudyn_static(kind, n, P), repeats)
                    points.append(Point("Exudyn", kind, n, t, np.linalg.norm(tip - refs[shear]) / L if ok
                                        else math.nan, msg))
            print(f"  static P L^2/EI = {load:g}, {n} el done", flush=True)
        results[load] = points
    return results


# ---- pendulum -----------------------------------------------------------------------------------------------
def pendulum_benchmark(repeats: int, sizes, t_end: float) -> tuple[list[Point], np.ndarray]:
    from benchmarks import pendulum_exudyn as pe

    ref = pe.ancfgen_run(pe.SOFT, pe.REFERENCE[0], t_end, h=pe.REFERENCE[1])
    points = []
    for n in sizes:
        runs: dict[str, list] = {"modified": [], "full": [], "Exudyn": []}
        for _ in range(repeats):
            runs["modified"].append(pe.ancfgen_run(pe.SOFT, n, t_end, newton="modified"))
            runs["full"].append(pe.ancfgen_run(pe.SOFT, n, t_end, newton="full"))
            if exu is not None:
                runs["Exudyn"].append(pe.exudyn_run(pe.SOFT, n, t_end))
        for key, rs in runs.items():
            if not rs:
                continue
            r = pe.median_run(rs)
            code = "Exudyn" if key == "Exudyn" else "ancfgen"
            model = "ObjectANCFCable2D, modified Newton" if key == "Exudyn" else f"cable2d, {key} Newton"
            err = np.linalg.norm(r.tip - ref.tip) if r.ok and r.t >= t_end * (1 - 1e-9) else math.nan
            points.append(Point(code, model, n, r.seconds, err, r.note))
        print(f"  pendulum {n} el done", flush=True)
    return points, ref.tip


# ---- report ---------------------------------------------------------------------------------------------------
def _table(points: list[Point], unit: str) -> list[str]:
    models = list(dict.fromkeys(p.model for p in points))
    sizes = sorted({p.n_el for p in points})
    lines = [f"| code | model | elements | time [s] | error [{unit}] | note |", "| --- | --- | ---: | ---: | ---: | --- |"]
    for m in models:
        for n in sizes:
            for p in points:
                if p.model == m and p.n_el == n:
                    err = "fails" if not np.isfinite(p.error) else f"{p.error:.2e}"
                    lines.append(f"| {p.code} | {m} | {n} | {p.seconds:.4f} | {err} | {p.note} |")
    return lines + [""]


def _ratios(points: list[Point], pairs) -> list[str]:
    lines = ["| ancfgen model | Exudyn model | elements | time ratio ancfgen/Exudyn | error ancfgen | error Exudyn |",
             "| --- | --- | ---: | ---: | ---: | ---: |"]
    for mine, peer in pairs:
        for n in sorted({p.n_el for p in points}):
            a = [p for p in points if p.model == mine and p.n_el == n]
            b = [p for p in points if p.model == peer and p.n_el == n]
            if a and b:
                lines.append(f"| {mine} | {peer} | {n} | {a[0].seconds / b[0].seconds:.2f} | {a[0].error:.2e} | "
                             f"{b[0].error:.2e} |")
    return lines + [""]


def _plot(points: list[Point], title: str, unit: str, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    for m in dict.fromkeys(p.model for p in points):
        ps = sorted((p for p in points if p.model == m and np.isfinite(p.error) and p.error > 0),
                    key=lambda p: p.n_el)
        if ps:
            code = ps[0].code
            ax.loglog([p.seconds for p in ps], [p.error for p in ps], marker="o" if code == "ancfgen" else "s",
                      ls="-" if code == "ancfgen" else "--", label=f"{code}: {m}")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"error [{unit}]")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def report(static: dict, pendulum: list[Point], pendulum_ref: np.ndarray, repeats: int, t_end: float,
           plots: bool = True) -> str:
    from benchmarks.pendulum_exudyn import machine

    info = machine()
    lines = ["# Work-precision: ancfgen and Exudyn side by side", "",
             "> written by `ancfgen bench` (benchmarks/workprecision.py) from the run's numbers — do not edit", "",
             "## Machine and versions", "", *[f"- {k}: {v}" for k, v in info.items()],
             f"- Exudyn: {exu.__version__ if exu is not None else 'not installed (peer columns missing)'}",
             f"- repeats per point: {repeats} (medians)", "", (__doc__ or "").split("\n\n", 1)[1], ""]
    for load, points in static.items():
        png = f"workprecision_static_{load:g}.png"
        if plots:
            _plot(points, f"static cantilever, P L^2/EI = {load:g}", "L", OUTPUT.parent / png)
        lines += [f"## Static cantilever, P L^2/EI = {load:g}", "",
                  ("Error: |tip - reference| / L; reference: the (shearable for geb2d, beam2d_svq and "
                   "ObjectBeamGeometricallyExact2D) elastica by solve_bvp."), "", f"![work-precision]({png})", "",
                  *_table(points, "L"),
                  *_ratios(points, (("cable2d 5/3", "ObjectANCFCable2D"), ("cable2d 5/4", "ObjectANCFCable2D"),
                                    ("geb2d", "ObjectBeamGeometricallyExact2D")))]
    png = "workprecision_pendulum.png"
    if plots:
        _plot(pendulum, f"flexible pendulum, t_end = {t_end:g} s, h = 1e-3", "m", OUTPUT.parent / png)
    lines += ["## Flexible pendulum", "",
              (f"Error: |tip - reference| at t = {t_end:g} s in m; reference: converged ancfgen run (512 el, "
               f"h = 1.25e-4), tip ({pendulum_ref[0]:.9f}, {pendulum_ref[1]:.9f}) m."), "", f"![work-precision]({png})",
              "", *_table(pendulum, "m"),
              *_ratios(pendulum, (("cable2d, modified Newton", "ObjectANCFCable2D, modified Newton"),
                                  ("cable2d, full Newton", "ObjectANCFCable2D, modified Newton")))]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = report_parser("work-precision report, ancfgen and Exudyn", repeats=3)
    args = parser.parse_args(argv)
    meshes = (8, 16) if args.quick else (8, 16, 32, 64, 128)
    sizes = (16,) if args.quick else (16, 32, 64)
    t_end = 0.1 if args.quick else 1.0
    static = static_benchmark(args.repeats, meshes)
    pendulum, pref = pendulum_benchmark(args.repeats, sizes, t_end)
    text = report(static, pendulum, pref, args.repeats, t_end, plots=not args.no_doc)
    print(text)
    if not args.no_doc:
        OUTPUT.write_text(text)
        print(f"wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
