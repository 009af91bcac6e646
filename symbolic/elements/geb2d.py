"""geb2d: geometrically exact planar beam (Reissner 1972; Simo & Vu-Quoc 1986), linear, 2 nodes x (x, y, theta).

Not ANCF: each node carries its position r = (x, y) and the rotation angle theta of its cross-section, one nodal
vector with three components (ElementSpec.components = x, y, theta; the first two are spatial), interpolated by
the same scalar Lagrange shape functions, linear along x in [0, L] (x: the reference arc length). Total
Lagrangian, with t1 = (cos theta, sin theta) the section normal and t2 = (-sin theta, cos theta):

    axial strain   Gamma1 = t1 . r_x - 1
    shear strain   Gamma2 = t2 . r_x
    curvature      K      = theta_x
    W = 1/2 int (EA (Gamma1 - Gamma1_bar)^2 + GAs (Gamma2 - Gamma2_bar)^2 + EI (K - K_bar)^2) dx

with the bar values those of the interpolated reference (zero for a straight reference; non-zero for an arc,
whose interpolated chords and angles do not match exactly), so the reference is stress-free. GAs = k_s G A
is the shear stiffness. Invariant under rigid motions: a rotation by alpha turns r_x by alpha and adds alpha
to theta, leaving t1 . r_x and t2 . r_x unchanged.

Reduced integration: with linear interpolation theta (so t1, t2) varies along the element while r_x is
constant; pure bending (constant K) then forces a shear strain Gamma2 linear in x with its zero at
mid-element, and fully integrated it costs GAs L^2 / (12 EI) times the bending energy: shear locking of a
slender element. axial_shear is integrated with 1 Gauss point (p points for polynomial degree p), where that
parasitic strain vanishes, and gives the linear Timoshenko beam with reduced shear; bending with p points too,
which is exact for (K - K_bar)^2 (K of degree p - 1). Runtime quadrature {"axial_shear": 2} shows the locking.

Mass (constant): M = int S^T diag(rhoA, rhoA, rhoI) S dx: rhoA on x, y and the rotary inertia per length rhoI
on theta (ElementSpec.component_density), two scalar mass matrices. Gravity acts on x, y only; a nodal moment
is the generalized force on theta.

Two variants, one per file: this linear 2-node element and geb2d_quadratic (3 nodes at x/L = 0, 1/2, 1, the
same densities imported from here). The interpolation order is spec data (nodes and basis), the physics is
shared; separate variants keep one spec per file and let the meshes and kernels differ in nodes per element.
"""

from __future__ import annotations

import sympy as sp

from ..spec import ElementSpec, EnergyTerm


def strains(r: sp.Matrix, r_x: sp.Matrix) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(Gamma1, Gamma2, K) from the nodal-vector field (x, y, theta) and its x-derivative."""
    c, s = sp.cos(r[2]), sp.sin(r[2])
    return c * r_x[0] + s * r_x[1] - 1, -s * r_x[0] + c * r_x[1], r_x[2]


def axial_shear(ctx) -> sp.Expr:
    g1, g2, _ = strains(ctx.r("r"), ctx.r("r_x"))
    b1, b2, _ = strains(ctx.rbar("r"), ctx.rbar("r_x"))
    d1, d2 = g1 - ctx.ref(b1), g2 - ctx.ref(b2)
    return (ctx.c["EA"] * d1**2 + ctx.c["GAs"] * d2**2) / 2


def bending(ctx) -> sp.Expr:
    kappa = ctx.r("r_x")[2] - ctx.ref(ctx.rbar("r_x")[2])  # K = theta_x
    return ctx.c["EI"] * kappa**2 / 2


PARAMS = (("L", "element length (reference arc length)"), ("EA", "axial stiffness"),
          ("GAs", "shear stiffness k_s G A"), ("EI", "bending stiffness"), ("rhoA", "mass per unit length"),
          ("rhoI", "rotary inertia per unit length"))


def terms(points: int) -> tuple[EnergyTerm, ...]:
    """The two energy terms with ``points`` Gauss points each (the element's polynomial degree)."""
    return (EnergyTerm("axial_shear", ((0,), (1,)), (points,), axial_shear,
                       "(EA Gamma1^2 + GAs Gamma2^2) / 2, reduced"),
            EnergyTerm("bending", ((1,),), (points,), bending, "EI K^2 / 2"))


SPEC = ElementSpec(
    name="geb2d",
    title="Geometrically exact planar beam (Reissner), linear",
    reference="Reissner, ZAMP 23 (1972) 795-804; Simo & Vu-Quoc, J. Appl. Mech. 53 (1986) 849-854",
    dm_code=None,
    dim=2,
    directions=("x",),
    domain=((sp.Integer(0), sp.Integer(1)),),
    sizes=("L",),
    nodes=((sp.Integer(0),), (sp.Integer(1),)),
    node_vectors=(("r", (0,)),),
    basis=((0,), (1,)),
    params=PARAMS,
    density_param="rhoA",
    measure="L",
    terms=terms(1),
    components=("x", "y", "theta"),
    component_density=("rhoA", "rhoA", "rhoI"),
)
