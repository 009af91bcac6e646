"""cable3d: spatial gradient-deficient ANCF cable, 2 nodes x (r, r_x), 12 coordinates, no torsion.

Cubic Hermite interpolation along x in [0, L] (Gerstmayr & Shabana, Nonlinear Dyn. 45 (2006)). Energy

    W = 1/2 int (EA eps^2 + EI (kappa - kappa_bar)^2) ds,   ds = |rbar_x| dx

axial strain   biot:  eps = |r_x| / |rbar_x| - 1        green: eps = (r_x.r_x / rbar_x.rbar_x - 1) / 2
curvature      cubed:    kappa = |r_x x r_xx| / |r_x|^3            (curvature of the deformed line)
               material: kappa = |r_x x r_xx| / |r_x|^2 / |rbar_x|
with kappa_bar the same measure of the reference line. The cable has one bending stiffness (a round or
square section) and no torsion. Where the reference is straight (kappa_bar = 0) the bending density is the
smooth EI kappa^2 / 2 (kappa_bar L < 1e-9 counts as straight); elsewhere |kappa| appears, which is not
differentiable where a curved reference is straightened completely.
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import elastic_line_axial, elastic_line_strain, norm
from ..spec import ElementSpec, EnergyTerm, PointOutput


def _curvature_squared(kind: str, r_x, r_xx, g0):
    c = r_x.cross(r_xx)
    if kind == "cubed":
        return c.dot(c) / r_x.dot(r_x) ** 3
    return c.dot(c) / r_x.dot(r_x) ** 2 / g0**2


def bending(ctx) -> sp.Expr:
    kind = ctx.options["curvature"]
    rb_x, rb_xx = ctx.rbar("r_x"), ctx.rbar("r_xx")
    g0 = ctx.ref(norm(rb_x))
    kb = ctx.ref(sp.sqrt(_curvature_squared(kind, rb_x, rb_xx, norm(rb_x))))
    k2 = _curvature_squared(kind, ctx.r("r_x"), ctx.r("r_xx"), g0)
    straight = sp.StrictLessThan(kb * ctx.c["L"], sp.Float(1e-9))  # reference straight to roundoff
    density = sp.Piecewise((k2, straight), (k2 - 2 * kb * sp.sqrt(k2) + kb**2, True))
    return ctx.c["EI"] * density / 2 * g0


def line_strains(ctx) -> dict[str, sp.Expr]:
    """eps and kappa - kappa_bar at a point (kappa alone where the reference is straight), by the definitions
    of the axial and bending terms (for stress recovery)."""
    eps, g0 = elastic_line_strain(ctx)
    kind = ctx.options["curvature"]
    rb_x, rb_xx = ctx.rbar("r_x"), ctx.rbar("r_xx")
    kb = ctx.ref(sp.sqrt(_curvature_squared(kind, rb_x, rb_xx, norm(rb_x))))
    k = sp.sqrt(_curvature_squared(kind, ctx.r("r_x"), ctx.r("r_xx"), g0))
    kappa = sp.Piecewise((k, sp.StrictLessThan(kb * ctx.c["L"], sp.Float(1e-9))), (k - kb, True))
    return {"eps": eps, "kappa": kappa}


SPEC = ElementSpec(
    name="cable3d",
    title="Spatial ANCF cable (gradient deficient, no torsion)",
    reference="Gerstmayr & Shabana, Nonlinear Dyn. 45 (2006) 109-130",
    dm_code="3223",
    dim=3,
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
        EnergyTerm("bending", ((1,), (2,)), (4,), bending, "EI (kappa - kappa_bar)^2 / 2"),
    ),
    options={"axial_strain": ("biot", "green"), "curvature": ("cubed", "material")},
    outputs=(PointOutput("line_strains", ((1,), (2,)), line_strains,
                         "axial strain eps, curvature change kappa - kappa_bar"),),
)
