"""Convergence study of beam2d_linear (Publication V's linear continuum beam, selective reduced integration).

Run as ``python benchmarks/beam2d_linear.py``. Prints the tables and writes ``docs/studies/beam2d_linear.md``.
Nothing here is timed or dated; numbers at roundoff level are written as bounds ("below 1e-7"), so the file
is the same on every machine.

Setup as benchmarks/locking_beam2d_full.py: cantilever L = 2 m along x, E = 2.07e11 Pa, width T = 0.1 m,
heights H = 0.02 m (L/H = 100) and 0.5 m (L/H = 4); every nodal vector of the root node clamped (r, r_y for
beam2d_linear; r, r_x, r_y for beam2d_full); a transverse tip force P on r of the tip node with
Euler-Bernoulli deflection 1e-6 L. Also: a uniform load (gravity) with the same deflection, a large deflection
against the elastica, and the bending frequencies.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models
from ancfgen.study.elastica import cantilever_tip

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = ROOT / "docs" / "studies" / "beam2d_linear.md"
LENGTH, YOUNG, WIDTH, RHO, GRAVITY = 2.0, 2.07e11, 0.1, 7850.0, 9.81
SECTIONS = (("slender", 0.02), ("thick", 0.5))
MESHES = (1, 2, 4, 8, 16, 32, 64)
FULL = {"axial": [2, 2], "transverse": [2, 2], "shear": [2, 2]}
QUADRATURES = (("selective (default)", None), ("all terms 2 x 2", FULL),
               ("transverse 2 x 2 (Poisson coupling over the section)", {"transverse": [2, 2]}),
               ("shear 2 x 2 (shear over the element)", {"shear": [2, 2]}))
BEAM2D_FULL = ("beam2d_full", {"poisson": "centerline"})  # its Poisson-locking remedy (plane stress only)
LINEAR = ("beam2d_linear", {})


def inertia(height: float) -> float:
    return WIDTH * height**3 / 12


def bending_modulus(nu: float, hypothesis: str) -> float:
    return YOUNG if hypothesis == "plane_stress" else YOUNG / (1 - nu**2)


def tip_load(height: float) -> float:
    return 1e-6 * LENGTH * 3 * YOUNG * inertia(height) / LENGTH**3


def cantilever(variant, options, height, nu, n_el, quadrature=None, rho=0.0):
    """The study's cantilever, every nodal vector of the root node clamped."""
    return models.cantilever(ElementType(variant, options, quadrature=quadrature), n_el, LENGTH,
                             Material(YOUNG, nu, rho), Section("rectangle", height=height, width=WIDTH))


def solve(mesh, asm, loads) -> np.ndarray:
    result = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
    if not result.converged:
        raise RuntimeError(result.message)
    return mesh.node_values(result.e)[-1, 0]


def tip_deflection(variant, options, height, nu, n_el, quadrature=None) -> float:
    mesh, asm = cantilever(variant, options, height, nu, n_el, quadrature)
    loads = LoadSet(mesh)
    loads.add_force(n_el, [0.0, -tip_load(height)])
    return -solve(mesh, asm, loads)[1]


def uniform_deflection(variant, options, height, nu, n_el) -> float:
    """Gravity with rho such that q L^4 / (8 E I) = 1e-6 L."""
    q = 1e-6 * LENGTH * 8 * YOUNG * inertia(height) / LENGTH**4
    mesh, asm = cantilever(variant, options, height, nu, n_el, rho=q / (WIDTH * height * GRAVITY))
    loads = LoadSet(mesh)
    loads.add_gravity([0.0, -GRAVITY])
    return -solve(mesh, asm, loads)[1]


def timoshenko(height, nu, hypothesis="plane_stress", load="tip") -> tuple[float, float]:
    """Bending and shear (kappa = 1) parts of the tip deflection, tip force or uniform load."""
    shear_stiffness = YOUNG / (2 * (1 + nu)) * WIDTH * height
    if load == "tip":
        P = tip_load(height)
        bending = P * LENGTH**3 / (3 * bending_modulus(nu, hypothesis) * inertia(height))
        return bending, P * LENGTH / shear_stiffness
    q = 1e-6 * LENGTH * 8 * YOUNG * inertia(height) / LENGTH**4
    return q * LENGTH**4 / (8 * YOUNG * inertia(height)), q * LENGTH**2 / (2 * shear_stiffness)


def free_dofs(variant: str, n_el: int) -> int:
    per_node = ElementType(variant).n_dof // 2
    return per_node * n_el


def bound(x: float) -> str:
    return f"below 1e{int(np.floor(np.log10(max(x, 1e-16)))) + 1}"


def order(meshes, errors) -> float:
    return -np.polyfit(np.log(meshes), np.log(np.abs(errors)), 1)[0]


def table(header, body) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in body])


# --- studies ----------------------------------------------------------------------------------------------

def convergence():
    """Selective element: ratio to Timoshenko (kappa = 1), fitted order, distance to the closed form."""
    rows, worst = [], 0.0
    for name, height in SECTIONS:
        for nu in (0.0, 0.3):
            for hypothesis in ("plane_stress", "plane_strain"):
                bending, shear = timoshenko(height, nu, hypothesis)
                d = np.array([tip_deflection("beam2d_linear", {"hypothesis": hypothesis}, height, nu, n)
                              for n in MESHES])
                closed = np.array([(1 - 1 / (4 * n**2)) * bending + shear for n in MESHES])
                worst = max(worst, float(np.max(np.abs(d / closed - 1))))
                ratios = d / (bending + shear)
                rows.append([f"{name} (L/H = {LENGTH / height:g})", f"{nu:g}", hypothesis.replace("_", " ")]
                            + [f"{x:.5f}" for x in ratios] + [f"{order(MESHES, 1 - ratios):.3f}"])
    header = ["section", "nu", "hypothesis"] + [f"{n} el" for n in MESHES] + ["order"]
    return table(header, rows), worst


def locking():
    """Plane stress: the same element with other quadratures, against Timoshenko (kappa = 1)."""
    rows = []
    for name, height in SECTIONS:
        for nu in (0.0, 0.3):
            bending, shear = timoshenko(height, nu)
            for label, quadrature in QUADRATURES:
                ratios = [tip_deflection("beam2d_linear", {}, height, nu, n, quadrature) / (bending + shear)
                          for n in MESHES]
                rows.append([f"{name} (L/H = {LENGTH / height:g})", f"{nu:g}", label]
                            + [f"{x:.4f}" for x in ratios])
    return table(["section", "nu", "quadrature"] + [f"{n} el" for n in MESHES], rows)


def per_dof():
    """beam2d_linear against beam2d_full with its Poisson remedy; plane stress, nu = 0.3; tip and uniform
    load, ratio to Timoshenko (kappa = 1), with the free DOFs of each mesh."""
    rows = []
    for name, height in SECTIONS:
        for load, run in (("tip force", tip_deflection), ("uniform load", uniform_deflection)):
            bending, shear = timoshenko(height, 0.3, load="tip" if load == "tip force" else "uniform")
            for variant, options in (LINEAR, BEAM2D_FULL):
                ratios = [run(variant, options, height, 0.3, n) / (bending + shear) for n in MESHES]
                label = "beam2d_linear" if variant == "beam2d_linear" else "beam2d_full, centerline"
                rows.append([f"{name} (L/H = {LENGTH / height:g})", load, label,
                             ", ".join(str(free_dofs(variant, n)) for n in (1, 64))]
                            + [f"{x:.5f}" for x in ratios])
    return table(["section", "load", "element", "free DOFs (1, 64 el)"] + [f"{n} el" for n in MESHES], rows)


def large_deflection():
    """Slender, nu = 0, tip force F = 3 EI / L^2: |tip - elastica| / L."""
    height = 0.02
    EI, EA = YOUNG * inertia(height), YOUNG * WIDTH * height
    force = 3 * EI / LENGTH**2
    reference = np.array(cantilever_tip(LENGTH, EI, EA, 0.0, -force))
    meshes = (4, 8, 16, 32, 64)
    rows = []
    for variant, options in (LINEAR, BEAM2D_FULL):
        errors = []
        for n in meshes:
            mesh, asm = cantilever(variant, options, height, 0.0, n)
            loads = LoadSet(mesh)
            loads.add_force(n, [0.0, -force])
            errors.append(np.linalg.norm(solve(mesh, asm, loads) - reference) / LENGTH)
        rows.append([variant if variant == "beam2d_linear" else "beam2d_full, centerline"]
                    + [f"{e:.2e}" for e in errors])
    return table(["element"] + [f"{n} el" for n in meshes], rows), reference


def frequencies():
    """Slender, nu = 0.3, rho = 7850: the three lowest bending frequencies over Euler-Bernoulli's, and the
    highest frequency of the mesh."""
    height = 0.02
    beta = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])
    omega_eb = beta**2 * np.sqrt(YOUNG * inertia(height) / (RHO * WIDTH * height * LENGTH**4))
    rows = []
    for n in (4, 8, 16, 32, 64):
        for variant, options in (LINEAR, BEAM2D_FULL):
            mesh, asm = cantilever(variant, options, height, 0.3, n, rho=RHO)
            modes = natural_modes(asm, k=5)
            r = np.array([mesh.dof(j, "r", 0) for j in range(mesh.n_nodes)])
            axial = (modes.shapes[:, r] ** 2).sum(axis=1) > (modes.shapes[:, r + 1] ** 2).sum(axis=1)
            ratios = modes.omegas[~axial][:3] / omega_eb
            label = "beam2d_linear" if variant == "beam2d_linear" else "beam2d_full, centerline"
            rows.append([str(n), label, str(free_dofs(variant, n))] + [f"{x:.4f}" for x in ratios]
                        + [f"{modes.omega_max:.3e}"])
    return table(["el", "element", "free DOFs", "mode 1", "mode 2", "mode 3", "omega_max (rad/s)"], rows)


def document() -> str:
    conv, worst = convergence()
    lock = locking()
    dof = per_dof()
    large, reference = large_deflection()
    freq = frequencies()
    text = f"""\
**Integration.** The St. Venant-Kirchhoff energy is split exactly into three terms, each with its own
Gauss rule (along x × across y): axial E*/2 E_11^2 (2 × 2), transverse C22/2 (E_22 + nu* E_11)^2 on the
centre line (2 × 1), shear 2 mu E_12^2 at mid-element (1 × 2); E* = E, nu* = nu in plane stress and E* =
E/(1-nu^2), nu* = nu/(1-nu) in plane strain (the reasons are in the module docstring of
`symbolic/elements/beam2d_linear.py` and on `docs/elements/beam2d_linear.md`).

**Convergence.** With this quadrature the element is the linear Timoshenko beam with reduced shear and
kappa = 1, and the tip deflection follows the closed form (1 - 1/(4n^2)) P L^3/(3 E* I) + P L/(G A) at n
elements in every row (largest relative difference {bound(worst)}): second order (fitted order 2.000), from
below. No Poisson locking at nu = 0.3, in plane stress or plane strain (plane strain converges to the
plate-like E/(1-nu^2) of beam theory; beam2d_full's centre-line remedy gives E there and is plane stress
only). The slender rows also converge to Euler-Bernoulli (Timoshenko's shear term is 5e-5 of it there). On
the thick beam the limit is Timoshenko with kappa = 1, not Cowper's 0.83 to 0.85 (plane sections, as in
beam2d_full).

**Locking.** Integrated fully (all terms 2 × 2) the element shear-locks badly on the slender beam (a ratio of
3e-3 on 4 elements, still below 1/2 on 64) and in addition Poisson-locks with nu = 0.3. Each reduction
removes one locking: with only the Poisson coupling integrated over the section the slender beam converges to
1 - nu^2 = 0.91 (beam2d_full's Poisson locking); with only the shear integrated over the element it locks like
the fully integrated element. Reducing further creates mechanisms: one point per term leaves a zero-energy
bending mode and the static solver stops with "singular tangent" (tests/test_beam2d_linear.py).

**Against beam2d_full, per DOF.** Not worse on these cantilevers: for the tip force the two elements give
the same 1 - 1/(4n^2) per element (beam2d_full's cubic mode is shear-locked, see its study), and beam2d_linear
has 4 DOFs per node instead of 6; under a uniform load the linear element's tip deflection is exact on every
mesh (ratio 1.00000: the element is an exact beam whose shear flexibility is lowered by l_e^2/(12 E I), and
under a uniform load this cancels the error of carrying the load at the nodes), while beam2d_full has
1 - 1/(3n^2). In large deflection (the elastica tip at ({reference[0]:.4f}, {reference[1]:.4f})
m) the linear element is also closer per element. Where it is worse: its curvature and stresses are constant
per element, and its higher bending frequencies converge more slowly per element than beam2d_full's (mode 3
on 16 elements: see the table) because its mass is interpolated linearly; per DOF the two are close there.
Its highest frequency is lower than beam2d_full's on fine slender meshes, which matters to explicit time
steps. beam2d_full's Poisson remedy is plane stress only, so the comparison is too."""
    paragraphs = [" ".join(p.split()) for p in text.split("\n\n")]
    reading = "\n\n".join(textwrap.fill(p, width=110, break_on_hyphens=False) for p in paragraphs)
    return f"""\
# beam2d_linear: convergence on small-deflection cantilevers (selective reduced integration)

Produced by `benchmarks/beam2d_linear.py` (do not edit by hand; rerun the script). Deterministic solves,
no dates or timings.

Cantilever L = {LENGTH:g} m, E = {YOUNG:.3g} Pa, width T = {WIDTH:g} m, H = 0.02 m (slender, L/H = 100) or
0.5 m (thick, L/H = 4); elements of equal length; all nodal vectors of the root node clamped (r, r_y for
beam2d_linear, 4 DOFs; r, r_x, r_y for beam2d_full, 6 DOFs). Load: a transverse force P on r of the tip node
with the Euler-Bernoulli deflection 1e-6 L. Entries: tip deflection over Timoshenko's with kappa = 1 and the
beam-theory bending modulus E* (E in plane stress, E/(1-nu^2) in plane strain), delta = P L^3/(3 E* I) +
P L/(G A).

## Convergence of the selective element

{conv}

## Quadrature and locking (plane stress)

{lock}

## Against beam2d_full (plane stress, nu = 0.3; beam2d_full with its centre-line Poisson remedy)

{dof}

Large deflection (slender, nu = 0, tip force F = 3 EI/L^2), |tip - elastica| / L:

{large}

Bending frequencies over Euler-Bernoulli (slender, nu = 0.3, rho = {RHO:g} kg/m^3), lowest three bending
modes, and the highest frequency of the mesh:

{freq}

## Reading the tables

{reading}
"""


def main() -> None:
    text = document()
    print(text)
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    OUTPUT.write_text(text)
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main()
