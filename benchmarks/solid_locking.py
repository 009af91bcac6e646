"""Volumetric locking of the solids near incompressibility, and selective reduced integration (issue 12 item 2).

Run as ``python benchmarks/solid_locking.py``. A thick cantilever (L / h = 10, square section), clamped, under a
small tip shear (linear range), compressible neo-Hookean at nu = 0.3 and 0.4999, each brick at full integration
and with the law's volumetric part lambda/2 (ln J)^2 on one Gauss point fewer per direction
(``[element] options = { volumetric = "reduced" }``). The table gives the tip deflection over the beam answer,
Timoshenko's w = P L^3 / (3 E I) + P L / (k G A) with Cowper's k = 10 (1 + nu) / (12 + 11 nu) (the solid's clamp
and shear are not the beam's, so even converged solids sit a little below 1), and the ratio of nu = 0.4999 to
nu = 0.3 on the same mesh and rule (what depends on nu alone). Writes ``docs/benchmarks/solid_locking.md``
(``--no-doc``: print only).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ancfgen.model import volume
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.solvers.static import StaticSettings, solve_static

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks" / "solid_locking.md"
L, H, E_MOD = 1.0, 0.1, 1.0e7
MESHES = [("brick8", (16, 2, 2)), ("brick8", (32, 4, 4)), ("brick27", (8, 1, 1)), ("brick27", (16, 2, 2)),
          ("brick3843", (8, 1, 1)), ("brick3843", (16, 2, 2))]


def tip_ratio(variant: str, n: tuple[int, int, int], nu: float, volumetric: str) -> float:
    """The tip deflection over Timoshenko's (module docstring)."""
    P = 1e-4 * 3 * E_MOD * H**4 / 12 / L**2
    G, k = E_MOD / (2 * (1 + nu)), 10 * (1 + nu) / (12 + 11 * nu)
    beam = P * L**3 / (3 * E_MOD * H**4 / 12) + P * L / (k * G * H * H)
    el = ElementType(variant, {"volumetric": volumetric}, law="neo_hookean")
    m = volume.volume_mesh(el, volume.box(L, H, H), *n, Material(E_MOD, nu, 1.0, law="neo_hookean"))
    fixed = np.zeros(m.n_dof, bool)
    fixed[volume.face_dofs(m, "x0", "clamp")] = True
    loads = LoadSet(m)
    loads.add_vector(volume.face_load(m, "x1", traction=[0.0, 0.0, P / H**2]))
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    if not r.converged:
        raise RuntimeError(r.message)
    k_tip, w = volume.point_weights(m, L, H / 2, H / 2)
    return float((r.e[m.dofs[k_tip]].reshape(-1, 3) * w[:, None]).sum(axis=0)[2] - H / 2) / beam


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-doc", action="store_true")
    args = parser.parse_args()
    rows = []
    for variant, n in MESHES:
        cells = []
        for rule in ("full", "reduced"):
            soft, stiff = tip_ratio(variant, n, 0.3, rule), tip_ratio(variant, n, 0.4999, rule)
            cells += [f"{soft:.4f}", f"{stiff:.4f}", f"{stiff / soft:.3f}"]
        rows.append(f"| {variant} | {'x'.join(map(str, n))} | " + " | ".join(cells) + " |")
    lines = ["# Volumetric locking of the solids near incompressibility", "",
             ("Written by `benchmarks/solid_locking.py` (its docstring is the set-up): tip deflection over "
              "Timoshenko's, compressible neo-Hookean, full integration and the volumetric part reduced."), "",
             "| element | mesh | full, nu = 0.3 | full, 0.4999 | ratio | reduced, 0.3 | reduced, 0.4999 | ratio |",
             "|---|---|---|---|---|---|---|---|", *rows, ""]
    print("\n".join(lines))
    if not args.no_doc:
        DOC.write_text("\n".join(lines))
        print(f"wrote {DOC.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
