"""A thick cantilever of solids against the fully-parameterized beams (issue 12; the thesis's comparison of ANCF
beams with isoparametric solids).

Run as ``python benchmarks/thick_cantilever.py [--repeats 3]``. L = 1 m, square section h = 0.1 m (L / h = 10),
E = 1 GPa, nu = 0 (no Poisson locking in the beams: the comparison is of the kinematics), St. Venant-Kirchhoff,
clamped at x = 0, a dead shear force P = 3 E I / L^2 along z on the tip (Euler-Bernoulli's linear deflection
would be L; the tip turns by about 50 degrees). Solids (brick27, brick3843): the clamp holds the root face, the
force is a uniform traction on the tip face, and the tip is read at the face's centre (interpolated). Beams
(beam3243, beam3333): the root's r, r_y, r_z held, the force at the end node's r.

The reference is the finest brick3843 mesh; the table gives each run's tip error |tip - ref| / L, its
coordinates and the median wall time of ``--repeats`` static solves (load steps of 0.25, the model built once,
runs interleaved per repeat), and, independent of the finite elements, Reissner's shearable elastica (scipy's
solve_bvp, ancfgen.study.elastica) with k = 5/6 and with k = 1 (a plane section's shear). Prints the table;
writes ``docs/benchmarks/thick_cantilever.md`` (``--no-doc``: print only).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from ancfgen.model import volume
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks" / "thick_cantilever.md"
L, H, E_MOD = 1.0, 0.1, 1.0e9
EI = E_MOD * H**4 / 12
P = 3 * EI / L**2
SETTINGS = StaticSettings(initial_step=0.25)
RUNS = [("brick27", (8, 1, 1)), ("brick27", (16, 2, 2)), ("brick27", (32, 2, 2)),
        ("brick3843", (8, 1, 1)), ("brick3843", (16, 1, 1)), ("brick3843", (16, 2, 2)), ("brick3843", (32, 2, 2)),
        ("beam3243", 16), ("beam3243", 64), ("beam3243", 256), ("beam3333", 8), ("beam3333", 16),
        ("beam3333", 32)]
REFERENCE = ("brick3843", (32, 4, 4))


def problem(variant: str, n) -> tuple[Assembly, LoadSet, callable]:
    """The assembly, loads and tip reader (coordinates -> tip (x, z)) of one run."""
    material = Material(E_MOD, 0.0, 1.0)
    if isinstance(n, tuple):
        m = volume.volume_mesh(ElementType(variant), volume.box(L, H, H), *n, material)
        fixed = np.zeros(m.n_dof, bool)
        fixed[volume.face_dofs(m, "x0", "clamp")] = True
        loads = LoadSet(m)
        loads.add_vector(volume.face_load(m, "x1", traction=[0.0, 0.0, P / H**2]))
        k, w = volume.point_weights(m, L, H / 2, H / 2)

        def tip(e):
            r = (e[m.dofs[k]].reshape(-1, 3) * w[:, None]).sum(axis=0)
            return np.array([r[0], r[2] - H / 2])
    else:
        m = straight_line(ElementType(variant), [0.0] * 3, [L, 0.0, 0.0], n, material, Section("rectangle", H, H))
        fixed = np.zeros(m.n_dof, bool)
        fixed[[m.dof(0, v, i) for v in ("r", "r_y", "r_z") for i in range(3)]] = True
        loads = LoadSet(m)
        loads.add_force(m.end_node, [0.0, 0.0, P])

        def tip(e):
            return m.node_values(e)[m.end_node, 0][[0, 2]]
    return Assembly(m, fixed), loads, tip


def solve(asm: Assembly, loads: LoadSet) -> tuple[np.ndarray, float]:
    t0 = time.perf_counter()
    r = solve_static(asm, loads, SETTINGS, length_scale=L)
    seconds = time.perf_counter() - t0
    if not r.converged:
        raise RuntimeError(r.message)
    return r.e, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-doc", action="store_true")
    args = parser.parse_args()
    ref_asm, ref_loads, ref_tip = problem(*REFERENCE)
    ref = ref_tip(solve(ref_asm, ref_loads)[0])
    elastica = {k: np.array(cantilever_tip(L, EI, E_MOD * H * H, 0.0, P, GAs=k * E_MOD / 2 * H * H))
                for k in (5 / 6, 1.0)}
    models = [problem(v, n) for v, n in RUNS]
    times: list[list[float]] = [[] for _ in RUNS]
    tips: list[np.ndarray] = [np.zeros(2)] * len(RUNS)
    for _ in range(args.repeats):
        for j, (asm, loads, tip) in enumerate(models):
            e, seconds = solve(asm, loads)
            times[j].append(seconds)
            tips[j] = tip(e)
    rows = []
    for (variant, n), (asm, _, _), t, tp in zip(RUNS, models, times, tips):
        mesh = "x".join(map(str, n)) if isinstance(n, tuple) else str(n)
        rows.append(f"| {variant} | {mesh} | {asm.n_free} | {statistics.median(t) * 1e3:.1f} | "
                    f"{np.linalg.norm(tp - ref) / L:.2e} | {tp[0]:.6f} | {tp[1]:.6f} |")
    lines = [
        "# Thick cantilever: solids against the fully-parameterized beams",
        "",
        (f"Written by `benchmarks/thick_cantilever.py` (its docstring is the set-up): L / h = {L / H:g}, nu = 0, "
         f"P = 3 E I / L^2, St. Venant-Kirchhoff. Reference: {REFERENCE[0]} "
         f"{'x'.join(map(str, REFERENCE[1]))}, tip ({ref[0]:.7f}, {ref[1]:.7f}) m. Times: median of "
         f"{args.repeats} static solves on this machine, one run."),
        "",
        "| element | mesh | free DOFs | time [ms] | tip error / L | tip x [m] | tip z [m] |",
        "|---|---|---|---|---|---|---|",
        *rows,
        "",
        "Reissner's shearable elastica (solve_bvp, linear law in the beam strains): "
        + ", ".join(f"k = {k:.3g}: ({v[0]:.6f}, {v[1]:.6f}), |.. - ref| / L = {np.linalg.norm(v - ref) / L:.2e}"
                    for k, v in elastica.items()) + ".",
        "",
    ]
    print("\n".join(lines))
    if not args.no_doc:
        DOC.write_text("\n".join(lines))
        print(f"wrote {DOC.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
