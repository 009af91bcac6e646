"""cable2d: planar gradient-deficient ANCF cable (Euler-Bernoulli), 2 nodes x (r, r_x), 8 coordinates.

Cubic Hermite interpolation along x in [0, L]. Elastic-line energy (Gerstmayr & Irschik 2008)

    W = 1/2 int (EA eps^2 + EI kappa^2) ds,   ds = |rbar_x| dx

axial strain   biot:  eps = |r_x| / |rbar_x| - 1        green: eps = (r_x.r_x / rbar_x.rbar_x - 1) / 2
curvature      material: K = (r_x x r_xx) / |r_x|^2 / |rbar_x|   (d theta / ds, consistent with the
                         geometrically exact beam)
               cubed:    K = (r_x x r_xx) / |r_x|^3          (curvature of the deformed line)
kappa = K(r) - K(rbar). For a straight reference rbar_x is a unit vector and K(rbar) = 0.
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import cross2, elastic_line_axial, elastic_line_strain, norm
from ..spec import ElementSpec, EnergyTerm, PointOutput


def _curvature(kind: str, r_x, r_xx, g0):
    if kind == "material":
        return cross2(r_x, r_xx) / r_x.dot(r_x) / g0
    return cross2(r_x, r_xx) / norm(r_x) ** 3


def bending(ctx) -> sp.Expr:
    kind = ctx.options["curvature"]
    rb_x, rb_xx = ctx.rbar("r_x"), ctx.rbar("r_xx")
    g0 = ctx.ref(norm(rb_x))
    k0 = ctx.ref(_curvature(kind, rb_x, rb_xx, norm(rb_x)))
    kappa = _curvature(kind, ctx.r("r_x"), ctx.r("r_xx"), g0) - k0
    return ctx.c["EI"] * kappa**2 / 2 * g0


def line_strains(ctx) -> dict[str, sp.Expr]:
    """eps and kappa at a point, by the definitions of the axial and bending terms (for stress recovery)."""
    eps, g0 = elastic_line_strain(ctx)
    kind = ctx.options["curvature"]
    rb_x, rb_xx = ctx.rbar("r_x"), ctx.rbar("r_xx")
    kappa = _curvature(kind, ctx.r("r_x"), ctx.r("r_xx"), g0) - ctx.ref(_curvature(kind, rb_x, rb_xx, norm(rb_x)))
    return {"eps": eps, "kappa": kappa}


SPEC = ElementSpec(
    name="cable2d",
    title="Planar ANCF cable (gradient deficient, Euler-Bernoulli)",
    reference="Gerstmayr & Irschik, J. Sound Vib. 318 (2008); Berzeri & Shabana, J. Sound Vib. 235 (2000)",
    dm_code="2222",
    dim=2,
    directions=("x",),
    domain=((sp.Integer(0), sp.Integer(1)),),
    sizes=("L",),
    nodes=((sp.Integer(0),), (sp.Integer(1),)),
    node_vectors=(("r", (0,)), ("r_x", (1,))),
    basis=((0,), (1,), (2,), (3,)),
    params=(("L", "element length"), ("EA", "axial stiffness"), ("EI", "bending stiffness"),
            ("rhoA", "mass per unit length")),
    density_param="rhoA",
    measure="L",
    terms=(
        EnergyTerm("axial", ((1,),), (5,), elastic_line_axial, "EA eps^2 / 2"),
        EnergyTerm("bending", ((1,), (2,)), (4,), bending, "EI kappa^2 / 2"),
    ),
    options={"axial_strain": ("biot", "green"), "curvature": ("material", "cubed")},
    outputs=(PointOutput("line_strains", ((1,), (2,)), line_strains, "axial strain eps, curvature change kappa"),),
)
