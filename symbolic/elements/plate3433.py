"""plate3433: thin (Kirchhoff-Love) ANCF plate and shell (Dufva & Shabana 2005), 4 nodes x (r, r_x, r_y).

36 coordinates; the incomplete-cubic mid-surface basis {1, x, y, x^2, x y, y^2, x^3, x^2 y, x y^2, y^3, x^3 y,
x y^3} over x in [0, L], y in [0, W] (plate3443.MID_SURFACE). The thickness z in [-T/2, T/2] is a direction of
the quadrature only: r does not depend on it (the mass is the mid-surface's, rho T per area).

Kirchhoff-Love kinematics, the fibre normal to the mid-surface and inextensible, r(x, y, z) = r(x, y) + z n,
n = r_x x r_y / |r_x x r_y|, give the covariant strain at height z (thin-shell approximation: terms in z^2
and the shifter neglected; Koiter's shell)

    E_ab(z) = (a_ab - abar_ab) / 2 - z (b_ab - bbar_ab),   a_ab = r_a . r_b,   b_ab = n . r_ab,

(the metric a_ab and the curvatures b_ab are derive's intermediates: differentiated once each, then by the chain
rule), written in the orthonormal frame of the reference tangent plane (shells.surface_frame: e_1 along rbar_x),
E = A^-T E_cov A^-1, and the law's plane-stress energy (mechanics.planar_energy: S_33 = 0 condensed):

    W = int Psi_ps(E(z)) |rbar_x x rbar_y| dx dy dz.

The reference may be curved (bbar != 0): the stress-free state is the interpolated reference surface. With a
law quadratic in E the through-thickness integral is exact with 2 points: T Psi(E_m) + T^3/12 Psi(kappa)
(membrane D = E T / (1 - nu^2) and bending D = E T^3 / (12 (1 - nu^2)) for St. Venant-Kirchhoff).
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import planar_energy
from ..shells import surface_frame, unit_normal
from ..spec import ElementSpec, EnergyTerm
from .plate3443 import CORNERS, MID_SURFACE

_0, _h, _1 = sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)
_CURVATURES = ("r_xx", "r_xy", "r_yy")


def shell(ctx) -> sp.Expr:
    r_x, r_y = ctx.r("r_x"), ctx.r("r_y")
    rb_x, rb_y = ctx.rbar("r_x"), ctx.rbar("r_y")
    A_inv, p_area = surface_frame(ctx)
    n, nb = unit_normal(r_x, r_y), unit_normal(rb_x, rb_y)
    a11, a12, a22 = (ctx.intermediate(g.dot(h)) for g, h in ((r_x, r_x), (r_x, r_y), (r_y, r_y)))
    a = sp.Matrix([[a11, a12], [a12, a22]])
    abar = sp.Matrix(2, 2, [ctx.ref(g.dot(h)) for g in (rb_x, rb_y) for h in (rb_x, rb_y)])
    b = [ctx.intermediate(n.dot(ctx.r(k))) for k in _CURVATURES]
    bbar = [ctx.ref(nb.dot(ctx.rbar(k))) for k in _CURVATURES]
    kappa = sp.Matrix([[b[0] - bbar[0], b[1] - bbar[1]], [b[1] - bbar[1], b[2] - bbar[2]]])
    z = ctx.c["T"] * ctx.point("z")
    E_cov = (a - abar) / 2 - z * kappa
    E = A_inv.T * E_cov * A_inv
    return planar_energy(ctx.law, E, ctx.c, "plane_stress") * p_area


SPEC = ElementSpec(
    name="plate3433",
    title="Thin (Kirchhoff-Love) ANCF plate and shell, 4 nodes x (r, r_x, r_y)",
    reference="Dufva & Shabana, Proc. IMechE K 219 (2005) 345-355; Koiter's thin-shell strains",
    dm_code="3433",
    dim=3,
    directions=("x", "y", "z"),
    domain=((_0, _1), (_0, _1), (-_h, _h)),
    sizes=("L", "W", "T"),
    nodes=CORNERS,
    node_vectors=(("r", (0, 0, 0)), ("r_x", (1, 0, 0)), ("r_y", (0, 1, 0))),
    basis=tuple((i, j, 0) for i, j in MID_SURFACE),
    params=(("L", "element length (x)"), ("W", "element width (y)"), ("T", "plate thickness (z)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*W*T",
    terms=(EnergyTerm("shell", ((1, 0, 0), (0, 1, 0), (2, 0, 0), (1, 1, 0), (0, 2, 0)), (4, 4, 2), shell,
                      "Psi_ps(E_m - z kappa) |rbar_x x rbar_y|"),),
    measures=("green",),
    default_law="svk",
    quadratic_laws_only=({},),  # the plane-stress condensation S_33 = 0 in closed form
    prebuilt=({},),  # St. Venant-Kirchhoff; the other laws compile on demand
)
