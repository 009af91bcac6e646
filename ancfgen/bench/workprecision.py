"""Work-precision report: error against wall time, ancfgen and Exudyn side by side on the same models.

Run: ``ancfgen bench workprecision [--repeats 5] [--quick] [--no-doc]``. Needs the optional extra ``bench`` (``pip install -e ".[bench]"``: Exudyn 1.13) for the peer
columns; without it the ancfgen columns are still measured and the report says the peer is missing. Writes
``docs/benchmarks/workprecision.md`` and its PNG plots with the numbers of this run and the machine. The
sections of the sweeps live in ``workprecision_sweeps``, the shared models and tables in
``workprecision_common``.

Benchmarks (every error names its reference: analytic, or a converged run -- flagged as such):

1. Static cantilever (the spine's, scenes/cantilever.toml): L = 2 m, 0.1 m square steel section
   (E = 2.07e11 Pa), clamped, dead tip load P L^2/EI = 3 and 10, over 8..128 elements. Reference: the
   extensible elastica solved by scipy's solve_bvp in ancfgen/study/elastica.py (analytic model, ~1e-14 L);
   for the shear-deformable variants Reissner's shearable elastica with GAs = k_s G A (nu = 0.3, Cowper's
   k_s). ancfgen: cable2d (quadrature 5/4, its default, and 5/3, Exudyn's), geb2d, geb2d_quadratic,
   beam2d_svq; Exudyn: ObjectANCFCable2D (against cable2d) and ObjectBeamGeometricallyExact2D (against
   geb2d). Both codes run load-stepped Newton to tight tolerances (1e-10), so the error is the
   discretization's. Time: wall time of the solve (model construction excluded).
2. Flexible pendulum (the dynamics issue's, ``ancfgen.bench.pendulum``): cable2d against
   ObjectANCFCable2D, generalized-alpha rho_inf = 0.8, h = 1e-3, t_end = 1 s, modified and full Newton,
   16..64 elements. Reference: a converged ancfgen run (512 elements, h = 1.25e-4; flagged as such).
3. The pendulum over h = 4e-3..5e-4 s at 32 elements (same reference).
4. Newton tolerances 1e-3..1e-10: the static cantilever (P L^2/EI = 10, 32 elements) and the pendulum
   (32 elements, h = 1e-3 s), in both codes (the mapping of the settings is given in the section).
5. Gauss points (axial/bending 5/4, 5/3, 4/3, 4/2, 3/3, 3/2) and strain options (axial strain biot/green x
   curvature material/cubed) of cable2d, and the continuum beam2d_full's quadratures, on the static
   cantilever P L^2/EI = 10 at 16, 32 and 64 elements; Exudyn's cable with full and reduced integration.
6. The spin-up of scenes/spin_up_cable2d.toml over elements and h (ancfgen only: why, in the section).
7. A spatial cantilever with an in-plane and an out-of-plane tip load: cable3d, beam3243, beam3333 and
   Exudyn's ObjectANCFCable against the rotated planar elastica (exact for the cables).

Timing: median of ``--repeats`` runs; one timed item (ancfgen.study.sweep.Runner.timed) is one repeat of every
model at a point, so the codes alternate within a repeat and the load of a shared machine falls on both;
references go through Runner.map. Exudyn runs with one thread. Ratios are ancfgen / Exudyn of the medians
measured in this run; under each ratio table the report says where ancfgen is slower or less accurate.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from ancfgen.bench import workprecision_sweeps as sweeps
from ancfgen.bench.common import DOCS, finish, machine, report_parser
from ancfgen.bench.workprecision_common import (
    L,
    PendulumPoint,
    StaticModel,
    StaticPoint,
    elastica_tip,
    exu,
    median_samples,
    pendulum_reference,
    pendulum_repeat,
    repeated,
    section,
    static_repeat,
    to_points,
)
from ancfgen.kernels.buildflags import compile_flags
from ancfgen.study.sweep import Runner

OUTPUT = DOCS / "workprecision.md"
LOADS = (3.0, 10.0)
PENDULUM_REFERENCE = (512, 1.25e-4)  # elements, h [s]: the converged ancfgen run
QUICK_PENDULUM_REFERENCE = (128, 2.5e-4)  # --quick only


# ---- static cantilever ------------------------------------------------------------------------------------
ANCFGEN_STATIC = (
    StaticModel("ancfgen", "cable2d 5/4", "cable2d", quadrature=(("axial", 5), ("bending", 4))),
    StaticModel("ancfgen", "cable2d 5/3", "cable2d", quadrature=(("axial", 5), ("bending", 3))),
    StaticModel("ancfgen", "geb2d", "geb2d"),
    StaticModel("ancfgen", "geb2d_quadratic", "geb2d_quadratic"),
    StaticModel("ancfgen", "beam2d_svq", "beam2d_svq"),
)
EXUDYN_STATIC = (StaticModel("Exudyn", "ObjectANCFCable2D", "ObjectANCFCable2D"),
                 StaticModel("Exudyn", "ObjectBeamGeometricallyExact2D", "ObjectBeamGeometricallyExact2D"))
SHEAR = {"geb2d", "geb2d_quadratic", "beam2d_svq", "ObjectBeamGeometricallyExact2D"}


def static_points(load: float, meshes) -> list[StaticPoint]:
    """The static cantilever points of one load: every mesh with ancfgen's models (beam2d_svq up to 64
    elements) and Exudyn's where installed."""
    peers = EXUDYN_STATIC if exu is not None else ()
    return [StaticPoint(load, n, tuple(m for m in ANCFGEN_STATIC if m.kind != "beam2d_svq" or n <= 64) + peers)
            for n in meshes]


def static_section(runner: Runner, repeats: int, meshes, plots: bool) -> list[str]:
    """The static cantilever sections, one per load: error against the elastica over wall time."""
    lines = []
    for load in LOADS:
        points = static_points(load, meshes)
        refs = dict(zip((False, True), runner.map(_elastica, [(load, False), (load, True)])))
        med = median_samples(runner.timed(static_repeat, repeated(points, repeats)),
                             [p.n_el for p in repeated(points, repeats)])
        pts = to_points(med, lambda n, label, s, refs=refs: (
            float(np.linalg.norm(s[3] - refs[label.split()[0] in SHEAR])) / L, {}))
        print(f"  static P L^2/EI = {load:g} done", flush=True)
        lines += section(
            f"Static cantilever, P L^2/EI = {load:g}",
            "Error: |tip - reference| / L; reference: **analytic** -- the extensible elastica by solve_bvp "
            "(ancfgen/study/elastica.py); for geb2d, geb2d_quadratic, beam2d_svq and "
            "ObjectBeamGeometricallyExact2D Reissner's shearable elastica (GAs = k_s G A).",
            pts, "elements", "L", f"workprecision_static_{load:g}.png" if plots else None,
            (("cable2d 5/3", "ObjectANCFCable2D"), ("cable2d 5/4", "ObjectANCFCable2D"),
             ("geb2d", "ObjectBeamGeometricallyExact2D")))
    return lines


def _elastica(item: tuple[float, bool]) -> np.ndarray:
    return elastica_tip(item[0], shear=item[1])


# ---- pendulum -----------------------------------------------------------------------------------------------
PENDULUM_PAIRS = (("cable2d, modified Newton", "ObjectANCFCable2D, modified Newton"),
                  ("cable2d, full Newton", "ObjectANCFCable2D, modified Newton"))


def pendulum_section(runner: Runner, repeats: int, sizes, t_end: float, ref: np.ndarray, ref_run: tuple,
                     plots: bool) -> list[str]:
    """The flexible pendulum section: tip error at t_end against the converged run, over wall time."""
    points = [PendulumPoint(n, 1e-3, t_end) for n in sizes]
    med = median_samples(runner.timed(pendulum_repeat, repeated(points, repeats)),
                         [p.n_el for p in repeated(points, repeats)])
    pts = to_points(med, lambda n, label, s: (float(np.linalg.norm(s[3] - ref)), {}))
    print("  pendulum done", flush=True)
    return section(
        "Flexible pendulum", f"Error: |tip - reference| at t = {t_end:g} s in m; reference: **converged ancfgen "
        f"run** ({ref_run[0]} el, h = {ref_run[1]:g} s, flagged as such), tip ({ref[0]:.9f}, {ref[1]:.9f}) m; "
        "h = 1e-3 s.", pts, "elements", "m", "workprecision_pendulum.png" if plots else None, PENDULUM_PAIRS)


# ---- report ---------------------------------------------------------------------------------------------------
def header(repeats: int) -> list[str]:
    """The report's title, machine and versions, build flags and the module docstring's method."""
    info = machine()
    info["build flags (ancfgen.kernels.buildflags.compile_flags())"] = " ".join(compile_flags())
    return ["# Work-precision: ancfgen and Exudyn side by side", "",
            "> written by `ancfgen bench` (ancfgen/bench/workprecision.py) from the run's numbers — do not edit",
            "",
            "## Machine and versions", "", *[f"- {k}: {v}" for k, v in info.items()],
            f"- repeats per point: {repeats} (medians)", "", (__doc__ or "").split("\n\n", 1)[1], ""]


def main(argv: list[str] | None = None) -> int:
    """``ancfgen bench workprecision``: writes docs/benchmarks/workprecision.md (and its plots)."""
    parser = report_parser("work-precision report, ancfgen and Exudyn", repeats=5)
    args = parser.parse_args(argv)
    quick, plots = args.quick, not args.no_doc
    meshes = (8, 16) if quick else (8, 16, 32, 64, 128)
    sizes = (16,) if quick else (16, 32, 64)
    t_end = 0.1 if quick else 1.0
    ref_run = QUICK_PENDULUM_REFERENCE if quick else PENDULUM_REFERENCE
    started = time.perf_counter()
    with Runner(args.scheduler) as runner:
        (pref,) = runner.map(pendulum_reference, [(*ref_run, t_end)])
        lines = header(args.repeats)
        lines += static_section(runner, args.repeats, meshes, plots)
        lines += pendulum_section(runner, args.repeats, sizes, t_end, pref, ref_run, plots)
        lines += sweeps.sections(runner, args.repeats, quick, plots, pref, ref_run, t_end)
    lines += [f"Total wall time of this run: {time.perf_counter() - started:.0f} s.", ""]
    return finish("\n".join(lines) + "\n", OUTPUT, args.no_doc)


if __name__ == "__main__":
    sys.exit(main())
