"""beam2d_full: planar fully-parameterized ANCF beam (Omar & Shabana 2001), 2 nodes x (r, r_x, r_y).

12 coordinates; basis {1, x, x^2, x^3, y, x y}: cubic along x in [0, L], linear across y in [-H/2, H/2].
Continuum mechanics: F = (dr/dx)(drbar/dx)^-1 (thesis eq. 2.10), Green strain E = (F^T F - I)/2 (2.9),
St. Venant-Kirchhoff energy (2.19) under plane stress or plane strain, thickness T out of plane:

    W = int Psi(E) T det(drbar/dx) dx dy
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import green_strain, planar_lame, svk_energy
from ..spec import ElementSpec, EnergyTerm


def continuum(ctx) -> sp.Expr:
    J0 = sp.Matrix.hstack(ctx.rbar("r_x"), ctx.rbar("r_y"))
    det0 = J0.det()
    inv = J0.adjugate() / det0
    p_inv = sp.Matrix(2, 2, [ctx.ref(inv[i, j]) for i in range(2) for j in range(2)])
    p_det = ctx.ref(det0)
    F = sp.Matrix.hstack(ctx.r("r_x"), ctx.r("r_y")) * p_inv
    lam, mu = planar_lame(ctx.c["E"], ctx.c["nu"], ctx.options["hypothesis"])
    return svk_energy(green_strain(F), lam, mu) * ctx.c["T"] * p_det


SPEC = ElementSpec(
    name="beam2d_full",
    title="Planar fully-parameterized ANCF beam (continuum mechanics)",
    reference="Omar & Shabana, J. Sound Vib. 243 (2001); Matikainen (2009) thesis sec. 2",
    dm_code="2232",
    dim=2,
    directions=("x", "y"),
    domain=((sp.Integer(0), sp.Integer(1)), (sp.Rational(-1, 2), sp.Rational(1, 2))),
    sizes=("L", "H"),
    nodes=((sp.Integer(0), sp.Integer(0)), (sp.Integer(1), sp.Integer(0))),
    node_vectors=(("r", (0, 0)), ("r_x", (1, 0)), ("r_y", (0, 1))),
    basis=((0, 0), (1, 0), (2, 0), (3, 0), (0, 1), (1, 1)),
    params=(("L", "element length"), ("H", "section height (in plane)"), ("T", "thickness (out of plane)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(EnergyTerm("continuum", ((1, 0), (0, 1)), (5, 3), continuum, "Psi(E) T det J0"),),
    options={"hypothesis": ("plane_stress", "plane_strain")},
)
