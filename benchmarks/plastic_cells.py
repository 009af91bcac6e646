"""Plastic cells: error and cost against the number of cells, for both J2 updates (issue 12 item 4).

Run as ``python benchmarks/plastic_cells.py [--repeats 3]``. The bending bar of tests/test_plasticity.py: 27-node
bricks (2 x 1 x 8 elements; L = 1, b = 0.05, h = 0.1; E = 200 GPa, nu = 0, sigma_y = 25 MPa), the end face loaded
by the linear stress of a moment M = 1.2 M_e, the root on a symmetry plane (uniform curvature). Per cell count
(3 x 3 x n_z cells per element) and law (j2: consistent return; j2_thesis: the thesis's per-iteration update):
the curvature's error against the elastic-perfectly plastic rectangle, kappa / kappa_e = 1 / sqrt(3 - 2 M / M_e),
the Newton iterations and the median wall time of ``--repeats`` static solves (load steps of 0.25, the model
built once, the runs interleaved per repeat). Writes ``docs/benchmarks/plastic_cells.md`` (``--no-doc``: print
only).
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
from ancfgen.model.mesh import Material
from ancfgen.solvers.static import StaticSettings, solve_static

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks" / "plastic_cells.md"
E_MOD, SIGMA_Y, L, B, H = 2.0e11, 2.5e7, 1.0, 0.05, 0.1
RATIO = 1.2
CELLS = (2, 4, 8, 16, 32)
LAWS = ("j2", "j2_thesis")


def model(law: str, n_z: int):
    """(assembly, loads, curvature(e)) of the bending bar with 3 x 3 x n_z cells per element."""
    el = ElementType("brick27", law=law, quadrature={"plastic": [3, 3, n_z]})
    m = volume.volume_mesh(el, volume.box(L, B, H), 2, 1, 8, Material(E_MOD, 0.0, 1.0, law=law, sigma_y=SIGMA_Y))
    fixed = np.zeros(m.n_dof, bool)
    fixed[volume.face_dofs(m, "x0", "symmetry")] = True
    n0, n1 = m.node_at(0.0, 0.0, 0.0), m.node_at(0.0, B, 0.0)
    fixed[[m.dof(n0, "r", 1), m.dof(n0, "r", 2), m.dof(n1, "r", 2)]] = True
    moment, inertia = RATIO * SIGMA_Y * B * H**2 / 6, B * H**3 / 12
    loads = LoadSet(m)
    loads.add_vector(volume.face_load(m, "x1", traction=lambda p: np.stack(
        [-moment * (p[:, 2] - H / 2) / inertia, 0 * p[:, 0], 0 * p[:, 0]], axis=1)))
    face = m.face_nodes("x1").ravel()

    def curvature(e: np.ndarray) -> float:
        return -np.polyfit(m.nodes[face, 0, 2], m.node_values(e)[face, 0, 0], 1)[0] / L

    return Assembly(m, fixed), loads, curvature


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-doc", action="store_true")
    args = parser.parse_args()
    exact = 2 * SIGMA_Y / (E_MOD * H) / np.sqrt(3 - 2 * RATIO)
    runs = {(law, n): model(law, n) for law in LAWS for n in CELLS}
    times: dict = {key: [] for key in runs}
    out: dict = {}
    for _ in range(args.repeats):
        for key, (asm, loads, curvature) in runs.items():
            asm.history.committed[:] = 0.0  # a virgin bar for every repeat
            asm.history.plastic_work = 0.0
            asm.history.restore()
            t0 = time.perf_counter()
            r = solve_static(asm, loads, StaticSettings(initial_step=0.25, max_step=0.25), length_scale=L)
            times[key].append(time.perf_counter() - t0)
            out[key] = (curvature(r.e) / exact - 1 if r.converged else float("nan"), r.newton_iterations,
                        r.converged)
    rows = [f"| {law} | 3 x 3 x {n} | {9 * n * 16} | {out[law, n][0]:+.2e} | {out[law, n][1]} | "
            f"{statistics.median(times[law, n]) * 1e3:.0f} |" for law in LAWS for n in CELLS]
    lines = ["# Plastic cells: error and cost against the number of cells", "",
             (f"Written by `benchmarks/plastic_cells.py` (its docstring is the set-up): M = {RATIO} M_e, the "
              f"curvature against the elastic-perfectly plastic rectangle's; median of {args.repeats} static solves "
              "on this machine, one run."), "",
             "| law | cells per element | cells | curvature error | Newton iterations | time [ms] |",
             "|---|---|---|---|---|---|", *rows, ""]
    print("\n".join(lines))
    if not args.no_doc:
        DOC.write_text("\n".join(lines))
        print(f"wrote {DOC.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
