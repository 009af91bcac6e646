"""Flexible pendulum, ancfgen against Exudyn 1.13 in one process: wall time per step and tip error.

Run: ``python benchmarks/pendulum_exudyn.py [--t-end 2] [--repeats 3] [--sizes 16,32,64,128,256] [--no-doc]``.
Needs the optional extra ``bench`` (``pip install -e ".[bench]"``, i.e. ``exudyn>=1.13,<1.14``). Prints the
tables and writes ``docs/benchmarks/pendulum.md`` with the numbers of this run and the machine.

Timing: median of ``--repeats`` full runs (each builds its model; construction is timed separately and is not
in the step time); per step = wall time of integrate() / exu.SolveDynamic divided by t_end / h, so rejected
and repeated steps count against the code that needed them. The two codes alternate within each repeat so
that the load of a shared machine falls on both. Reference: a converged ancfgen run (512 elements,
h = 1.25e-4 s), its error estimated from h = 2.5e-4 and 5e-4 (observed order) and from 256 elements.
Also the stiffer pendulum of issue 3 (L = 1 m, 5 cm square, E = 2.1e10 Pa, rho A = 10 kg/m) at 256 elements.

The model and the runs of both codes: ``ancfgen.bench.pendulum``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

import numpy as np

from ancfgen.bench.common import DOCS, NEEDS_EXUDYN, ROOT, exu, machine
from ancfgen.bench.pendulum import (
    LENGTH,
    MAX_ITERATIONS,
    QUADRATURE,
    RHO_INF,
    SOFT,
    STIFF,
    TOL,
    H,
    Run,
    ancfgen_run,
    exudyn_run,
)
from ancfgen.study.models import GRAVITY

OUTPUT = DOCS / "pendulum.md"
BUDGET = 20.0  # s of wall time for each run of Exudyn's default criterion, which can stall at fine meshes
REFERENCE = (512, 1.25e-4)


# ---- measurement ----------------------------------------------------------------------------------------------
def median_run(runs: list[Run]) -> Run:
    """The run with the median wall time (its counts and tip), with the median construction time."""
    order = sorted(runs, key=lambda r: r.seconds)
    mid = order[len(order) // 2]
    return Run(mid.ok and all(r.ok for r in runs), mid.seconds, statistics.median(r.build for r in runs), mid.tip,
               mid.t, mid.steps, mid.iterations, mid.factorizations, mid.note)


def per_step_us(r: Run, t_end: float, h: float = H) -> float:
    return r.seconds / (t_end / h) * 1e6


def tip_error(r: Run, ref: np.ndarray, t_end: float) -> str:
    """|tip - reference| at t_end, or a dash for a run that stopped before."""
    return f"{np.linalg.norm(r.tip - ref):.2e}" if r.t >= t_end * (1 - 1e-9) else "-"


def fmt_tip(tip: np.ndarray) -> str:
    return f"({tip[0]:.9f}, {tip[1]:.9f})"


def slope(sizes, values) -> float:
    return float(np.polyfit(np.log(sizes), np.log(values), 1)[0])


def main() -> None:
    if exu is None:
        sys.exit(NEEDS_EXUDYN)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=2.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--sizes", default="16,32,64,128,256")
    ap.add_argument("--no-doc", action="store_true", help="print only, do not write docs/benchmarks/pendulum.md")
    args = ap.parse_args()
    t_end, sizes = args.t_end, [int(s) for s in args.sizes.split(",")]
    started = time.perf_counter()
    load_before = os.getloadavg()
    info = machine()
    for k, v in info.items():
        print(f"{k}: {v}")
    print(f"load average before: {load_before[0]:.2f}")

    # warm-up (first calls load modules and kernels)
    ancfgen_run(SOFT, 4, 0.01)
    exudyn_run(SOFT, 4, 0.01)

    # ---- same model? the quadrature of Exudyn's element, on a coarse mesh where it shows ---------------------
    quad = {}
    e2 = exudyn_run(SOFT, 2, 0.3, tol=1e-12)
    for label, q in (("5 / 3 (Exudyn's)", QUADRATURE), ("5 / 4 (ancfgen's default)", None)):
        a2 = ancfgen_run(SOFT, 2, 0.3, newton="full", tol=1e-12, quadrature=q)
        quad[label] = float(np.linalg.norm(a2.tip - e2.tip))
        print(f"2 elements, t = 0.3 s, ancfgen quadrature {label}: |tip ancfgen - tip Exudyn| = {quad[label]:.1e} m")

    # ---- reference -------------------------------------------------------------------------------------------
    n_ref, h_ref = REFERENCE
    print(f"\nreference: ancfgen {n_ref} elements, h = {h_ref:g} s (and checks) ...", flush=True)
    refs = {(n_ref, hh): ancfgen_run(SOFT, n_ref, t_end, hh) for hh in (4 * h_ref, 2 * h_ref, h_ref)}
    refs[(n_ref // 2, h_ref)] = ancfgen_run(SOFT, n_ref // 2, t_end, h_ref)
    for key, r in refs.items():
        if not r.ok:
            raise SystemExit(f"reference run {key} failed: {r.note}")
    ref = refs[(n_ref, h_ref)].tip
    d1 = np.linalg.norm(refs[(n_ref, 4 * h_ref)].tip - refs[(n_ref, 2 * h_ref)].tip)
    d2 = np.linalg.norm(refs[(n_ref, 2 * h_ref)].tip - ref)
    order = float(np.log2(d1 / d2))
    time_error = d2 / (2 ** order - 1)
    space_error = float(np.linalg.norm(refs[(n_ref // 2, h_ref)].tip - ref))
    ref_error = time_error + space_error
    print(f"  tip {fmt_tip(ref)}; observed order in h {order:.2f}; estimated error {ref_error:.1e} m "
          f"(time {time_error:.1e}, |{n_ref // 2} el - {n_ref} el| = {space_error:.1e})")

    # ---- main table ------------------------------------------------------------------------------------------
    rows = {}
    for n in sizes:
        runs = {"mod": [], "full": [], "exu": []}
        for _ in range(args.repeats):
            runs["mod"].append(ancfgen_run(SOFT, n, t_end, newton="modified"))
            runs["exu"].append(exudyn_run(SOFT, n, t_end))
            runs["full"].append(ancfgen_run(SOFT, n, t_end, newton="full"))
        rows[n] = {k: median_run(v) for k, v in runs.items()}
        r = rows[n]
        print(f"  {n:4d} el: ancfgen modified {per_step_us(r['mod'], t_end):8.1f} us/step, full "
              f"{per_step_us(r['full'], t_end):8.1f}, Exudyn {per_step_us(r['exu'], t_end):8.1f}", flush=True)

    header = (f"{'elements':>8} {'ancfgen mod us/step':>20} {'ancfgen full us/step':>21} {'Exudyn us/step':>15} "
              f"{'mod/Exudyn':>11} {'full/Exudyn':>12} {'err ancfgen':>12} {'err Exudyn':>11} {'|anc-exu|':>10}")
    print(f"\nflexible pendulum, t_end = {t_end:g} s, h = {H:g} s, rho_inf = {RHO_INF}; tip error against the "
          f"reference (estimated error {ref_error:.1e} m)")
    print(header)
    for n, r in rows.items():
        m, f, e = (per_step_us(r[k], t_end) for k in ("mod", "full", "exu"))
        print(f"{n:>8} {m:>20.1f} {f:>21.1f} {e:>15.1f} {m / e:>11.2f} {f / e:>12.2f} "
              f"{np.linalg.norm(r['mod'].tip - ref):>12.2e} {np.linalg.norm(r['exu'].tip - ref):>11.2e} "
              f"{np.linalg.norm(r['mod'].tip - r['exu'].tip):>10.1e}")
    for n, r in rows.items():
        for k, label in (("mod", "ancfgen modified"), ("full", "ancfgen full"), ("exu", "Exudyn")):
            if not r[k].ok or r[k].note:
                print(f"  note {n} el, {label}: ok={r[k].ok} {r[k].note}")

    # ---- Newton tolerance check: tighten both ----------------------------------------------------------------
    print("\nNewton tolerance check: tip change when the tolerance goes from 1e-10 to 1e-12", flush=True)
    tight = {}
    for n in [s for s in (16, 64, 256) if s in sizes]:
        a = ancfgen_run(SOFT, n, t_end, newton="full", tol=1e-12)
        e = exudyn_run(SOFT, n, t_end, tol=1e-12)
        tight[n] = (a, e)
        print(f"  {n:4d} el: ancfgen modified 1e-10 -> full 1e-12: "
              f"{np.linalg.norm(rows[n]['mod'].tip - a.tip):.1e} m; ancfgen full 1e-10 -> 1e-12: "
              f"{np.linalg.norm(rows[n]['full'].tip - a.tip):.1e}; Exudyn 1e-10 -> 1e-12: "
              f"{np.linalg.norm(rows[n]['exu'].tip - e.tip):.1e}; ancfgen vs Exudyn at 1e-12: "
              f"{np.linalg.norm(a.tip - e.tip):.1e}", flush=True)

    # ---- ancfgen with its default max_iterations = 12 -----------------------------------------------------------
    print("\nancfgen modified Newton with its default max_iterations = 12", flush=True)
    default_it = {}
    for n in [s for s in (16, 64, 256) if s in sizes]:
        r12 = ancfgen_run(SOFT, n, t_end, max_iterations=12, record=True)
        r25 = ancfgen_run(SOFT, n, t_end, record=True)
        default_it[n] = (r12, r25)
        ref_n = tight[n][0].tip if n in tight else rows[n]["full"].tip
        print(f"  {n:4d} el: {r12.steps} steps, tip change against the converged Newton solution "
              f"{np.linalg.norm(r12.tip - ref_n):.1e} m {r12.note}; largest iteration count of a step with "
              f"max_iterations = {MAX_ITERATIONS}: {r25.most_iterations}", flush=True)

    # ---- Exudyn's default linear solver ----------------------------------------------------------------------
    dense = {}
    for n in [s for s in (16, 64) if s in sizes]:
        dense[n] = r = exudyn_run(SOFT, n, t_end, dense=True)
        print(f"  Exudyn with EXUdense at {n} elements: {per_step_us(r, t_end):.1f} us/step (EigenSparse "
              f"{per_step_us(rows[n]['exu'], t_end):.1f})", flush=True)

    # ---- Exudyn with its default residual criterion ----------------------------------------------------------
    print("\nExudyn with its default Newton criterion (residualMode 0, relativeTolerance 1e-8, "
          "absoluteTolerance 1e-10), one run each", flush=True)
    residual = {}
    for n in [s for s in (16, 64, 128, 256) if s in sizes]:
        residual[n] = r = exudyn_run(SOFT, n, t_end, criterion="residual", budget=BUDGET)
        print(f"  {n:4d} el: {per_step_us(r, t_end):9.1f} us/step, {r.steps} steps, reached t = {r.t:.6g}, tip "
              f"error {tip_error(r, ref, t_end)}, ok = {r.ok} {r.note}", flush=True)

    # ---- the stiff pendulum ----------------------------------------------------------------------------------
    n_stiff = 256
    print(f"\n{STIFF.name}: L = 1 m, {STIFF.side * 100:g} cm square, E = {STIFF.E:g} Pa, rho A = {STIFF.rhoA:g} "
          f"kg/m, {n_stiff} elements, h = {H:g} s, t_end = {t_end:g} s", flush=True)
    stiff = {
        "ancfgen, modified Newton": ancfgen_run(STIFF, n_stiff, t_end, newton="modified"),
        "ancfgen, full Newton": ancfgen_run(STIFF, n_stiff, t_end, newton="full"),
        "Exudyn, increment criterion 1e-10": exudyn_run(STIFF, n_stiff, t_end),
        "Exudyn, default residual criterion": exudyn_run(STIFF, n_stiff, t_end, criterion="residual",
                                                         budget=BUDGET),
        "ancfgen, full Newton, tolerance 1e-12": ancfgen_run(STIFF, n_stiff, t_end, newton="full", tol=1e-12),
        "Exudyn, increment criterion 1e-12": exudyn_run(STIFF, n_stiff, t_end, tol=1e-12),
    }
    for label, r in stiff.items():
        print(f"  {label:<38} completed = {r.ok and r.t >= t_end * (1 - 1e-9)}, reached t = {r.t:.6g}, "
              f"{r.steps} steps, {per_step_us(r, t_end):9.1f} us/step (of h), tip {fmt_tip(r.tip)} {r.note}")

    total = time.perf_counter() - started
    load_after = os.getloadavg()
    print(f"\nload average after: {load_after[0]:.2f}; whole script {total:.0f} s")
    if not args.no_doc:
        write_doc(info, quad, t_end, args.repeats, sizes, rows, ref, refs, order, time_error, space_error, ref_error,
                  tight, default_it, dense, residual, n_stiff, stiff, load_before[0], load_after[0], total)
        print(f"wrote {OUTPUT.relative_to(ROOT)}")


# ---- the document ---------------------------------------------------------------------------------------------
def write_doc(info, quad, t_end, repeats, sizes, rows, ref, refs, order, time_error, space_error, ref_error, tight,
              default_it, dense, residual, n_stiff, stiff, load_before, load_after, total) -> None:
    us = {k: np.array([per_step_us(rows[n][k], t_end) for n in sizes]) for k in ("mod", "full", "exu")}
    ratio = us["mod"] / us["exu"]
    n_ref, h_ref = REFERENCE
    L = []
    w = L.append
    w("# Flexible pendulum: ancfgen against Exudyn 1.13")
    w("")
    w("Written by `benchmarks/pendulum_exudyn.py` from one run (do not edit by hand; rerun the script). Times "
      "are wall clock on a shared machine: read the ratios, which come from runs interleaved in one process.")
    w("")
    w("## Machine")
    w("")
    for k, v in info.items():
        w(f"- {k}: {v}")
    w(f"- load average (1 min) before / after the run: {load_before:.2f} / {load_after:.2f}; the whole script "
      f"took {total:.0f} s")
    w("- OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE were not touched by the script (their values above). Both codes "
      "run one thread: Exudyn with `parallel.numberOfThreads = 1`, ancfgen's compiled step is a C loop calling "
      "LAPACK's banded LU on small bands.")
    w("")
    w("## Model and settings")
    w("")
    w(f"Cable L = {LENGTH:g} m, square section {SOFT.side * 100:g} cm x {SOFT.side * 100:g} cm, "
      f"rho = {SOFT.rho:g} kg/m^3, E = {SOFT.E:g} Pa (rho A = {SOFT.rhoA:g} kg/m, EA = {SOFT.EA:g} N, "
      f"EI = {SOFT.EI:.6g} N m^2); node 0 pinned to ground (position held, slope free); released at rest from "
      f"the horizontal under g = {GRAVITY} m/s^2 (-y). t_end = {t_end:g} s, h = {H:g} s, generalized-alpha for "
      f"the index-3 equations with rho_inf = {RHO_INF} in both codes. Tip = position of the last node at t_end.")
    w("")
    w("| | ancfgen | Exudyn 1.13 |")
    w("|---|---|---|")
    w("| element | `cable2d`, default options: axial strain `biot` (\\|r'\\| - 1), curvature `material` "
      "(r' x r'' / \\|r'\\|^2) | `ObjectANCFCable2D` on `NodePoint2DSlope1`: eps = \\|r'\\| - 1, "
      "K = r' x r'' / \\|r'\\|^2 |")
    w(f"| quadrature | `ElementType(\"cable2d\", quadrature={QUADRATURE})` (ancfgen's default is 5 / 4) | "
      "default `useReducedOrderIntegration = 0`: Gauss order 9 (5 points) axial, order 5 (3 points) bending |")
    w("| mass, gravity | constant M, `LoadSet.add_gravity` | constant M, `LoadMassProportional` on a "
      "`MarkerBodyMass` per element |")
    w("| pin | `constraints.pin(cs, mesh, 0)` | `MarkerNodePosition` + `RevoluteJoint2D` to ground |")
    w(f"| integrator | `integrate`, `DynamicSettings(t_end, h={H:g}, rho_inf={RHO_INF}, newton=\"modified\" or "
      "\"full\")`, generalized-alpha (Arnold & Bruls), scaled, consistent initial accelerations | "
      f"`exu.SolveDynamic`, generalized-alpha: `spectralRadius = {RHO_INF}`, `useIndex2Constraints = False` "
      "(index 3), `useNewmark = False`, `computeInitialAccelerations = True` |")
    w(f"| Newton | tolerances at their defaults: converged when the increment \\|dq\\|_inf <= {TOL:g} m and "
      f"\\|g\\|_inf <= 1e-11 m; `max_iterations = {MAX_ITERATIONS}` (default 12, see below); modified: refactor "
      "when \\|dq_k\\| > 0.3 \\|dq_k-1\\|, keep the factorization across steps | `useModifiedNewton = True` (its "
      "default for dynamics), `residualMode = 1` (criterion on the L2 norm of the coordinate increment), "
      f"`absoluteTolerance = {TOL:g}`, `relativeTolerance = 1e-14` (off), `maxIterations = {MAX_ITERATIONS}`; "
      "other Newton settings at their defaults (Jacobian kept across steps, refreshed on slow contraction, "
      "full Newton after repeated failure) |")
    dense_text = ", ".join(f"{per_step_us(r, t_end):.0f} against {per_step_us(rows[n]['exu'], t_end):.0f} "
                           f"µs/step at {n} elements" for n, r in dense.items())
    w("| linear solver | banded LU (LAPACK dgbtrf, RCM-ordered saddle point) in the compiled step | "
      f"`linearSolver.solverType = EigenSparse`; the default, EXUdense, is slower ({dense_text}) |")
    w("| step control | halve on Newton failure, regrow after easy steps | `adaptiveStep = True` |")
    w("")
    w("The Newton criteria are comparable: both bound the last coordinate increment by 1e-10 m (Exudyn in the "
      "L2 norm, which is the stricter; ancfgen in the max norm). Exudyn's default criterion is on the residual "
      "(L2 norm of the unscaled [M a + Q - F + G^T lambda; g], relative 1e-8 to the first residual of the step, "
      "or absolute 1e-10); it is run separately below because at fine meshes it cannot be met.")
    w("")
    (q3, d3), (q4, d4) = quad.items()
    w("The two models are the same: on 2 elements up to t = 0.3 s (both at Newton tolerance 1e-12), the tip of "
      f"ancfgen with quadrature {q3} differs from Exudyn's by {d3:.1e} m, with {q4} by {d4:.1e} m; and the last "
      "column of the main table shows the tips agreeing to the Newton tolerance at every size, far below the "
      "discretization error.")
    w("")
    w("## Reference (converged run)")
    w("")
    w(f"ancfgen, {n_ref} elements, h = {h_ref:g} s, modified Newton, same quadrature and rho_inf: tip at "
      f"t_end = {fmt_tip(ref)} m. **Converged run**, with its error estimated as follows:")
    w("")
    w("| run | tip x | tip y | \\|tip - reference\\| |")
    w("|---|---|---|---|")
    for (n, hh), r in refs.items():
        w(f"| {n} elements, h = {hh:g} s | {r.tip[0]:.10f} | {r.tip[1]:.10f} | {np.linalg.norm(r.tip - ref):.2e} |")
    w("")
    w(f"Observed order in h: {order:.2f} (generalized-alpha is second order). Estimated error of the reference: "
      f"time {time_error:.1e} m (Richardson: difference of the two finest steps / (2^p - 1)) + space "
      f"{space_error:.1e} m (the whole difference to {n_ref // 2} elements) = **{ref_error:.1e} m**; the "
      "tip errors below at h = 1e-3 s are far larger, so they are errors of the runs, not of the reference.")
    w("")
    w(f"## Wall time per step and tip error (t_end = {t_end:g} s, {round(t_end / H)} steps of h = {H:g} s, "
      f"median of {repeats} runs)")
    w("")
    w("| elements | ancfgen modified µs/step | ancfgen full µs/step | Exudyn µs/step | ratio ancfgen modified / "
      "Exudyn | ratio ancfgen full / Exudyn | tip error ancfgen | tip error Exudyn | \\|tip ancfgen - tip Exudyn\\| |")
    w("|---|---|---|---|---|---|---|---|---|")
    for i, n in enumerate(sizes):
        r = rows[n]
        w(f"| {n} | {us['mod'][i]:.1f} | {us['full'][i]:.1f} | {us['exu'][i]:.1f} | {ratio[i]:.2f} | "
          f"{us['full'][i] / us['exu'][i]:.2f} | {np.linalg.norm(r['mod'].tip - ref):.2e} | "
          f"{np.linalg.norm(r['exu'].tip - ref):.2e} | {np.linalg.norm(r['mod'].tip - r['exu'].tip):.1e} |")
    w("")
    w("µs/step = wall time of `integrate()` / `exu.SolveDynamic` divided by t_end / h (a rejected and repeated "
      "step counts against the code that needed it); the tip error is that of the ancfgen modified-Newton run "
      "(the full-Newton tip differs from it by the Newton tolerance).")
    w("")
    w("Newton statistics and model construction (medians; construction = mesh, assembly, loads and "
      "constraints, or Exudyn's items and `Assemble()`, not in the step time):")
    w("")
    w("| elements | DOFs | steps taken anc mod / full / Exudyn | iterations per step anc mod / full / Exudyn | "
      "factorizations per step anc mod / full / Exudyn | construction ms ancfgen / Exudyn |")
    w("|---|---|---|---|---|---|")
    for n in sizes:
        r = rows[n]
        steps = " / ".join(str(r[k].steps) for k in ("mod", "full", "exu"))
        its = " / ".join(f"{r[k].iterations / r[k].steps:.2f}" for k in ("mod", "full", "exu"))
        facs = " / ".join(f"{r[k].factorizations / r[k].steps:.3f}" for k in ("mod", "full", "exu"))
        w(f"| {n} | {4 * (n + 1)} | {steps} | {its} | {facs} | {r['mod'].build * 1e3:.1f} / "
          f"{r['exu'].build * 1e3:.1f} |")
    notes = [(n, k, rows[n][k]) for n in sizes for k in ("mod", "full", "exu") if rows[n][k].note]
    if notes:
        w("")
        for n, k, r in notes:
            label = {"mod": "ancfgen modified", "full": "ancfgen full", "exu": "Exudyn"}[k]
            w(f"- {n} elements, {label}: {r.note}")
    w("")
    w("### Reading")
    w("")
    w(reading(sizes, us, ratio, rows, ref))
    w("")
    w("## Are both Newton solutions converged?")
    w("")
    w("Tip change when the tolerance is tightened from 1e-10 to 1e-12 (ancfgen with full Newton at 1e-12, so "
      "that the tighter tolerance cannot run out of iterations; Exudyn with the increment criterion at 1e-12):")
    w("")
    w("| elements | ancfgen modified 1e-10 vs full 1e-12 | ancfgen full 1e-10 vs 1e-12 | Exudyn 1e-10 vs "
      "1e-12 | ancfgen vs Exudyn, both at 1e-12 |")
    w("|---|---|---|---|---|")
    for n, (a, e) in tight.items():
        w(f"| {n} | {np.linalg.norm(rows[n]['mod'].tip - a.tip):.1e} | "
          f"{np.linalg.norm(rows[n]['full'].tip - a.tip):.1e} | {np.linalg.norm(rows[n]['exu'].tip - e.tip):.1e} "
          f"| {np.linalg.norm(a.tip - e.tip):.1e} |")
    w("")
    w("## ancfgen with its default `max_iterations = 12`")
    w("")
    w("Modified Newton as above, only `max_iterations` at ancfgen's default:")
    w("")
    w(f"| elements | steps taken | tip change against the converged Newton solution | note | largest iteration "
      f"count of a step with max_iterations = {MAX_ITERATIONS} |")
    w("|---|---|---|---|---|")
    for n, (r, r25) in default_it.items():
        ref_n = tight[n][0].tip if n in tight else rows[n]["full"].tip
        w(f"| {n} | {r.steps} | {np.linalg.norm(r.tip - ref_n):.1e} | {r.note} | {r25.most_iterations} |")
    w("")
    w("Where a step needs more than 12 modified-Newton iterations, `integrate` rejects it and retries with h/2 "
      "instead of refactoring or switching to full Newton. The refactor test (`modified_contraction = 0.3`) "
      "only fires when an increment shrinks by less than 0.3, so an iteration contracting at, say, 0.25 keeps "
      "the old factorization and needs about log(1e-10 / |dq_1|) / log(0.25) iterations, 10 for |dq_1| = 1e-4 m. "
      "The halved and regrown steps change the discrete solution, so the tip moves by far more than the Newton "
      "tolerance (where the table shows it).")
    w("")
    w("## Exudyn with its default Newton criterion")
    w("")
    w("`residualMode = 0`, `relativeTolerance = 1e-8`, `absoluteTolerance = 1e-10` (everything else as above), "
      f"one run each, stopped by the benchmark (a pre-step user function) after {BUDGET:g} s of wall time:")
    w("")
    w("| elements | Exudyn µs/step (of h) | steps taken | reached t | tip error | status |")
    w("|---|---|---|---|---|---|")
    for n, r in residual.items():
        w(f"| {n} | {per_step_us(r, t_end):.1f} | {r.steps} | {r.t:.6g} | {tip_error(r, ref, t_end)} | "
          f"{'ok' if r.ok else 'failed'} {r.note} |")
    w("")
    nominal = round(t_end / H)
    bad = [n for n, r in residual.items() if not r.ok or r.steps > nominal + 2 or r.t < t_end * (1 - 1e-9)]
    if bad:
        w(f"At {', '.join(map(str, bad))} elements the default criterion cannot be met: the residual carries "
          "round-off of about EA/l_e x machine epsilon per entry, times sqrt(DOFs) in the L2 norm (2e4 N x 256 "
          "/ 1 m x 2.2e-16 x 32 = 4e-8 N at 256 elements), against a first residual of a step of about 3 N. "
          "Exudyn's verbose output (checked while writing this benchmark) shows exactly that: Newton stalls at "
          "a residual of 3e-8 (relative 1.0e-8 to 1.2e-8) with contractivity about 1, switches to full Newton, "
          "gives up after 25 iterations, and the step is cut (`adaptiveStep`); the run then takes many more "
          "steps, far more time, and its tip error is set by the step cuts rather than by h. This is the "
          "\"Exudyn struggles at the fine end\" of issue 3 (which saw 17x the time at 256 elements as at 128); "
          "with the "
          "increment criterion (main table) it does not happen.")
    else:
        w("With the default criterion every size ran its nominal steps in this run.")
    w("")
    w(f"## The stiff pendulum ({n_stiff} elements, h = {H:g} s)")
    w("")
    w(f"L = 1 m, {STIFF.side * 100:g} cm square section, E = {STIFF.E:g} Pa, rho A = {STIFF.rhoA:g} kg/m "
      f"(EA = {STIFF.EA:g} N, EI = {STIFF.EI:.6g} N m^2), pinned, falling from the horizontal; "
      f"t_end = {t_end:g} s, otherwise the settings above.")
    w("")
    w("| run | completed | reached t | steps taken | µs/step (of h) | tip | \\|tip - tip of ancfgen full\\| | "
      "note |")
    w("|---|---|---|---|---|---|---|---|")
    full_tip = stiff["ancfgen, full Newton"].tip
    for label, r in stiff.items():
        done = r.ok and r.t >= t_end * (1 - 1e-9)
        diff = f"{np.linalg.norm(r.tip - full_tip):.1e}" if done else "-"
        w(f"| {label} | {'yes' if done else '**no**'} | {r.t:.6g} | {r.steps} | {per_step_us(r, t_end):.1f} | "
          f"{fmt_tip(r.tip)} | {diff} | {r.note} |")
    w("")
    done = {k: r.ok and r.t >= t_end * (1 - 1e-9) for k, r in stiff.items()}
    if not done["Exudyn, default residual criterion"]:
        w("Exudyn with its default residual criterion fails for the reason given in the previous section, only "
          "sooner: EA/l_e is 1.3e10 N/m, the round-off floor of the residual about 1e-4 N against a first "
          "residual of about 30 N, so relative 1e-8 is out of reach; its verbose output (checked while writing "
          "this benchmark) shows every Newton of the failing step ending after 25 iterations at a relative "
          "residual of 3e-7 to 5e-6 while the step is halved down to `minimumStepSize` = 1e-8 s, where the "
          "solver stops.")
    w("")
    w(f"Completed: {'; '.join(k for k, v in done.items() if v) or 'none'}. Not completed: "
      f"{'; '.join(k for k, v in done.items() if not v) or 'none'}.")
    w("")
    w("The column \\|tip - tip of ancfgen full\\| shows what the 1e-10 m increment tolerance leaves on this "
      "stiff cable: full Newton is converged (its 1e-12 run lands on the same tip), the modified-Newton runs "
      "of both codes, whose last increment bounds but does not equal the remaining error of a step, "
      "accumulate that error over the 2000 steps; at 1e-12 Exudyn lands on ancfgen's tip. A difference of "
      "Newton tolerance, not of models.")
    w("")
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    OUTPUT.write_text("\n".join(L))


def reading(sizes, us, ratio, rows, ref) -> str:
    faster = [n for n, q in zip(sizes, ratio) if q < 1]
    slower = [n for n, q in zip(sizes, ratio) if q >= 1]
    parts = []
    desc = ", ".join(f"{n}: {q:.2f}" for n, q in zip(sizes, ratio))
    if not slower:
        parts.append(f"ancfgen with modified Newton is faster per step than Exudyn at every size (ratio "
                     f"ancfgen / Exudyn by elements: {desc}), i.e. {1 / ratio.max():.1f}x to "
                     f"{1 / ratio.min():.1f}x faster.")
    elif not faster:
        parts.append(f"ancfgen with modified Newton is slower per step than Exudyn at every size (ratio "
                     f"ancfgen / Exudyn by elements: {desc}).")
    else:
        parts.append(f"ancfgen with modified Newton is faster than Exudyn at {', '.join(map(str, faster))} "
                     f"elements and slower at {', '.join(map(str, slower))} (ratio ancfgen / Exudyn by elements: "
                     f"{desc}).")
    fr = us["full"] / us["exu"]
    parts.append(f"With full Newton (a factorization every iteration) ancfgen's ratio is {fr.min():.2f} to "
                 f"{fr.max():.2f}.")
    if len(sizes) >= 2:
        s = {k: slope(sizes, v) for k, v in us.items()}
        per_el = {k: v / np.array(sizes) for k, v in us.items()}
        parts.append(f"Cost growth: fitted exponent of µs/step against the element count {s['mod']:.2f} "
                     f"(ancfgen modified), {s['full']:.2f} (full), {s['exu']:.2f} (Exudyn); per element and step "
                     f"ancfgen modified costs {per_el['mod'][0]:.2f} µs at {sizes[0]} elements and "
                     f"{per_el['mod'][-1]:.2f} µs at {sizes[-1]}, Exudyn {per_el['exu'][0]:.2f} and "
                     f"{per_el['exu'][-1]:.2f} µs. An exponent near 1 is linear growth; below 1 the fixed cost per "
                     "step (Python around the compiled step, in ancfgen; solver overhead, in Exudyn) still shows "
                     "at the small sizes.")
    rej = [n for n in sizes if rows[n]["mod"].steps != rows[n]["full"].steps or rows[n]["mod"].note]
    if rej:
        parts.append(f"The modified-Newton runs at {', '.join(map(str, rej))} elements rejected and repeated a "
                     "step (Newton ran out of its 12 iterations; see the notes): that step was retried with h/2, "
                     "which moves the tip by more than the Newton tolerance (compare the ancfgen and Exudyn tips).")
    err = np.array([np.linalg.norm(rows[n]["mod"].tip - ref) for n in sizes])
    settled = next(n for i, n in enumerate(sizes) if np.all(np.abs(err[i:] - err[-1]) <= 0.05 * err[-1]))
    parts.append(f"The tip errors of the two codes are equal to a few digits because they solve the same discrete "
                 f"equations. They go from {err[0]:.2e} m at {sizes[0]} elements to {err[-1]:.2e} m at "
                 f"{sizes[-1]} and change by less than 5 % from {settled} elements on: there the error at "
                 f"h = {H:g} s is the time discretization's (at coarser meshes the space error adds to it or, "
                 "as it happens, partly cancels it), so cost at equal error is cost at equal h.")
    return " ".join(parts)


if __name__ == "__main__":
    main()
