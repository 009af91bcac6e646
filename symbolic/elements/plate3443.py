"""plate3443: fully-parameterized ANCF plate (Mikkola & Shabana 2003), 4 nodes x (r, r_x, r_y, r_z).

48 coordinates; basis {1, x, y, x^2, x y, y^2, x^3, x^2 y, x y^2, y^3, x^3 y, x y^3} x {1} + {z, x z, y z, x y z}:
the mid-surface of the thin plate (incomplete cubic in x in [0, L], y in [0, W]) and a transverse gradient r_z
interpolated bilinearly, linear through the thickness z in [-T/2, T/2]:

    r(x, y, z) = r_0(x, y) + z r_z(x, y)

Continuum mechanics as the spatial beams: F = (dr/dx)(drbar/dx)^-1 (thesis eq. 2.10), Green strain
E = (F^T F - I)/2 (2.9) and the energy density Psi(E) of the material law (St. Venant-Kirchhoff by default;
any law of the Green strain, the large-strain ones too),

    W = int Psi(E) det(drbar/dx) dx dy dz.

The element is known to lock (thesis sec. 3.2, Publication I): transverse shear (r_z bilinear, the mid-surface
slopes cubic), curvature and Poisson/thickness locking (r linear in z: the thickness strain is constant through
the thickness, so bending with nu > 0 is stiffened by 1 / (1 - nu^2)-type factors that no mesh removes). It is
kept as the reference of that behaviour; the locking study measures it. Default quadrature: 4 x 4 in the plane
(exact for the mid-surface's metric), 3 through the thickness (Psi is quartic in z).
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import deformation_gradient, green_strain
from ..spec import ElementSpec, EnergyTerm

_0, _h, _1 = sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)

#: the incomplete-cubic mid-surface basis of the thin plate (Dufva & Shabana 2005; the ACM rectangle's)
MID_SURFACE = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (3, 0), (2, 1), (1, 2), (0, 3), (3, 1), (1, 3))
#: the corner nodes of the unit square, counter-clockwise from (0, 0)
CORNERS = ((_0, _0, _0), (_1, _0, _0), (_1, _1, _0), (_0, _1, _0))


def continuum(ctx) -> sp.Expr:
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y", "r_z"))
    return ctx.law.energy(green_strain(F), ctx.c, ctx.intermediate) * p_det


SPEC = ElementSpec(
    name="plate3443",
    title="Fully-parameterized ANCF plate, 4 nodes x (r, r_x, r_y, r_z) (continuum mechanics)",
    reference="Mikkola & Shabana, Multibody Syst. Dyn. 9 (2003) 283-309; Matikainen (2009) thesis sec. 3.2",
    dm_code="3443",
    dim=3,
    directions=("x", "y", "z"),
    domain=((_0, _1), (_0, _1), (-_h, _h)),
    sizes=("L", "W", "T"),
    nodes=CORNERS,
    node_vectors=(("r", (0, 0, 0)), ("r_x", (1, 0, 0)), ("r_y", (0, 1, 0)), ("r_z", (0, 0, 1))),
    basis=tuple((i, j, 0) for i, j in MID_SURFACE) + ((0, 0, 1), (1, 0, 1), (0, 1, 1), (1, 1, 1)),
    params=(("L", "element length (x)"), ("W", "element width (y)"), ("T", "plate thickness (z)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*W*T",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (4, 4, 3), continuum, "Psi(E) det J0"),),
    measures=("green",),
    default_law="svk",
    prebuilt=({},),  # St. Venant-Kirchhoff; the other laws compile on demand
)
