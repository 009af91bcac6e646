"""Locking study of the plate variants: the simply supported square plate against the plate theories.

Run as ``python benchmarks/plate_locking.py``. Writes ``docs/studies/plate_locking.md`` and
``docs/studies/plate_locking.png`` from this run's numbers (nothing is timed: the same output on every machine).

Square plate a = 1 m, E = 1e6 Pa, thicknesses a/h = 10, 100, 1000, nu = 0 and 0.3, uniform pressure q small
enough for the linear regime, every edge simply supported, hard (``surface.edge_dofs`` kind "simple_hard": the edge's
positions, the gradient along it and the fibre's component along it held: Navier's and Mindlin's series are the
hard support's; the soft one lets the fibres of plate3443 tilt along the edge, a boundary layer that adds
deflection at a/h = 10). Entry: centre deflection / the reference, which is Navier's series of
Kirchhoff's plate, w = 16 q / (pi^6 D) sum_{m, n odd} (-1)^((m + n)/2 - 1) / (m n (m^2 + n^2)^2 / a^4), for
a/h = 100 and 1000, and Mindlin's (shear correction 5/6), the same series with each term times
1 + D alpha^2 / (k G h), alpha^2 = pi^2 (m^2 + n^2) / a^2, for a/h = 10 (Timoshenko & Woinowsky-Krieger, sec. 30;
Reddy, Theory and Analysis of Elastic Plates and Shells, 2007, sec. 10.1). A ratio far below 1 that refining
does not cure is locking.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ancfgen.model import surface
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.solvers.static import StaticSettings, solve_static

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "docs" / "studies" / "plate_locking.md"
SIDE, YOUNG, PRESSURE = 1.0, 1.0e6, 1e-9
SLENDERNESS = (10, 100, 1000)
POISSON = (0.0, 0.3)
MESHES = (2, 4, 8, 16)
CASES = (  # (label, variant, options, law, quadrature)
    ("plate3433 (Kirchhoff-Love), SVK", "plate3433", None, None, None),
    ("plate3443 (fully parameterized), SVK", "plate3443", None, None, None),
    ("plate3443, SVK, reduced 3 x 3 in the plane", "plate3443", None, None, {"continuum": [3, 3, 3]}),
    ("plate3443, diagonal D (no Poisson coupling)", "plate3443", None, "diagonal", None),
    ("plate3443_shear (Publication I), SVK", "plate3443_shear", None, None, None),
    ("plate3443_shear, r_x . r_z angles", "plate3443_shear", {"shear_angle": "linear"}, None, None),
    ("plate3443_shear, decoupled thickness", "plate3443_shear", {"thickness": "decoupled"}, None, None),
)


def reference(h: float, nu: float) -> tuple[str, float]:
    """(name, centre deflection): Kirchhoff's Navier series, or Mindlin's for a/h = 10."""
    D = YOUNG * h**3 / (12 * (1 - nu**2))
    m = np.arange(1, 400, 2)[:, None]
    n = np.arange(1, 400, 2)[None, :]
    alpha2 = np.pi**2 * (m**2 + n**2) / SIDE**2
    shear = 1.0
    name = "Kirchhoff"
    if SIDE / h < 50:
        shear = 1 + D * alpha2 / (5 / 6 * YOUNG / (2 * (1 + nu)) * h)
        name = "Mindlin (k = 5/6)"
    sign = (-1.0) ** ((m + n) // 2 - 1)
    return name, float(np.sum(16 * PRESSURE / (np.pi**2 * m * n) * sign * shear / (D * alpha2**2)))


def centre_deflection(variant: str, options, law: str | None, quadrature, n: int, h: float, nu: float) -> float:
    element = ElementType(variant, options, law=law, quadrature=quadrature)
    mesh = surface.surface_mesh(element, surface.rectangle(SIDE, SIDE), n, n, h, Material(YOUNG, nu, 1.0, law))
    fixed = np.zeros(mesh.n_dof, bool)
    for edge in surface.EDGES:
        fixed[surface.edge_dofs(mesh, edge, "simple_hard")] = True
    loads = LoadSet(mesh)
    loads.constant += surface.pressure_load(mesh, PRESSURE, direction=(0.0, 0.0, 1.0))
    result = solve_static(Assembly(mesh, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0))
    if not result.converged:
        raise RuntimeError(f"{variant} {n} x {n}, a/h = {SIDE / h}: {result.message}")
    centre = mesh.node_at(SIDE / 2, SIDE / 2)
    return float(result.e[mesh.dof(centre, "r", 2)] - mesh.e_ref[mesh.dof(centre, "r", 2)])


def main(argv: list[str] | None = None) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lines = ["# Locking study of the plate variants", "",
             "> written by `python benchmarks/plate_locking.py` from the run's numbers — do not edit", "",
             ("Simply supported square plate (hard support), a = 1 m, E = 1e6 Pa, uniform pressure in the linear "
              "regime. Entries: centre deflection / the reference (Navier's series of Kirchhoff's plate; Mindlin's "
              "with k = 5/6 for a/h = 10). Meshes n x n elements."), "", "![ratio vs mesh](plate_locking.png)", ""]
    fig, axes = plt.subplots(len(POISSON), len(SLENDERNESS), figsize=(13, 7), sharex=True)
    for row, nu in enumerate(POISSON):
        for col, slender in enumerate(SLENDERNESS):
            h = SIDE / slender
            name, w_ref = reference(h, nu)
            lines += [f"## a/h = {slender}, nu = {nu} (reference: {name}, w = {w_ref:.6e} m)", "",
                      "| variant | " + " | ".join(f"{n} x {n}" for n in MESHES) + " |",
                      "| --- |" + " ---: |" * len(MESHES)]
            ax = axes[row, col]
            for label, variant, options, law, quadrature in CASES:
                ratios = [centre_deflection(variant, options, law, quadrature, n, h, nu) / w_ref for n in MESHES]
                print(f"a/h = {slender}, nu = {nu}: {label}: " + " ".join(f"{r:.5f}" for r in ratios), flush=True)
                lines.append(f"| {label} | " + " | ".join(f"{r:.5f}" for r in ratios) + " |")
                ax.semilogx(MESHES, ratios, "o-", label=label, base=2)
            ax.axhline(1.0, color="k", lw=0.5)
            ax.set_title(f"a/h = {slender}, nu = {nu}")
            ax.set_ylim(0, 1.3)
            lines.append("")
    for ax in axes[-1]:
        ax.set_xlabel("elements per side")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUTPUT.with_suffix(".png"), dpi=110)
    OUTPUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
