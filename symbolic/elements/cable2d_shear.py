"""cable2d_shear: Timoshenko shear in the Bernoulli-Euler ANCF beam (Publication IV; thesis eq. 3.12).

Nodal coordinates of cable2d, 2 nodes x (r, r_x), 8 coordinates, cubic Hermite along x in [0, L]; here the
nodal gradient is the Bernoulli-Euler one, r_x^EB: its direction is the normal of the cross-section. The
centre line carries in addition a shear angle gamma, constant along the element: its nodal tangents are the
nodal gradients turned by gamma (linearized: d_k = r_x^(k) + gamma R90 r_x^(k), R90 = turn by +90 degrees),

    r(x) = S_1 r^(1) + S_2 d_1 + S_3 r^(2) + S_4 d_2 = r^EB(x) + gamma R90 (S_2 r_x^(1) + S_4 r_x^(2)),

and gamma follows from the linearized moment equilibrium EI dkappa/dx + k_s G A gamma = 0 (3.12) with
dkappa/dx = n . r_xxx (r_xxx is constant on a cubic; n the element's unit normal, along
R90 (r_x^(1) + r_x^(2))). r_xxx = r_xxx^EB + 6 gamma R90 (r_x^(1) + r_x^(2)) / L^2, so in closed form

    gamma = -beta n . r_xxx^EB / (1 + 6 beta |r_x^(1) + r_x^(2)| / L^2),   beta = EI / (k_s G A)

(for small deformation 1 + 12 beta / L^2 = 1 + Phi: the interdependent-interpolation Timoshenko element,
exact for a tip-loaded cantilever with one element). Strain energy of the sheared centre line r(x):

    W = int (EA eps^2 + EI kappa^2) / 2 dx + k_s G A gamma^2 L / 2,
    eps = |r_x| - 1,  kappa = (r_x x r_xx) / |r_x|^2,

minus the reference values (eps, kappa, gamma of the reference configuration). Geometrical approximations
(the linearized equilibrium, the linearized turn by gamma) make it a moderate-deformation element, as the
thesis says.

Mass: the consistent kinetic energy of r(x) would depend on gamma(e), so the mass matrix would not be
constant. ancfgen keeps the constant mass matrix of the Bernoulli-Euler field r^EB (the nodal coordinates'
Hermite interpolation) -- an inconsistent kinematic description in kinetic and strain energies, the remedy
the thesis mentions for its plate (its influence falls with mesh refinement); rotary inertia is absent as in
cable2d.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ..mechanics import cross2, norm
from ..spec import ElementSpec, EnergyTerm

_ENDS = ((sp.Integer(0),), (sp.Integer(1),))


def _turn(v: sp.Matrix) -> sp.Matrix:
    """R90 v: v turned by +90 degrees."""
    return sp.Matrix([-v[1], v[0]])


@cache
def _slope_shapes() -> tuple[sp.Expr, sp.Expr]:
    """Parametric shape functions of the two nodal gradients, from the derivation (S_a = L N_a(x / L))."""
    from ..derive import parametric_coordinates, shape_functions

    sf = shape_functions(SPEC)
    xi = parametric_coordinates(SPEC)[0]
    N = [n for n, label in zip(sf.parametric, sf.labels) if label.startswith("r_x")]
    return xi, tuple(N)


def _measures(r, xi_point, c, named=lambda e: e) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(eps, kappa, gamma) of the sheared centre line; ``r(name, at=None)`` gives the (current or reference)
    gradients at the point or at the nodes. ``named`` (ctx.intermediate for the current configuration) names
    |r_x^(1) + r_x^(2)|, R90 (r_x^(1) + r_x^(2)) . r_xxx^EB, gamma, the sheared r_x and r_xx, r_x . r_x and
    r_x x r_xx, so that the derivation differentiates each once, by the chain rule (derive.derivative_blocks:
    derived in 1.5-2.5 s instead of 100-380 s, 1705 instead of 2630 operations for the gradient and Hessian)."""
    L = c["L"]
    beta = c["EI"] / c["GAs"]
    d1, d2 = r("r_x", _ENDS[0]), r("r_x", _ENDS[1])
    mean = d1 + d2
    length = named(norm(mean))
    gamma = named(-beta * named(_turn(mean).dot(r("r_xxx"))) / length / (1 + 6 * beta * length / L**2))
    xi, (N1, N2) = _slope_shapes()
    at = {xi: xi_point}
    dN = [sp.diff(N, xi).subs(at) for N in (N1, N2)]
    ddN = [sp.diff(N, xi, 2).subs(at) / L for N in (N1, N2)]
    r_x = (r("r_x") + gamma * _turn(dN[0] * d1 + dN[1] * d2)).applyfunc(named)
    r_xx = (r("r_xx") + gamma * _turn(ddN[0] * d1 + ddN[1] * d2)).applyfunc(named)
    stretch2 = named(r_x.dot(r_x))
    return sp.sqrt(stretch2) - 1, named(cross2(r_x, r_xx)) / stretch2, gamma


def elastic(ctx) -> sp.Expr:
    c = ctx.c
    xi = ctx.point("x")
    eps, kappa, gamma = _measures(ctx.r, xi, c, ctx.intermediate)
    eps0, kappa0, gamma0 = (ctx.ref(m) for m in _measures(ctx.rbar, xi, c))
    return (c["EA"] * (eps - eps0) ** 2 + c["EI"] * (kappa - kappa0) ** 2 + c["GAs"] * (gamma - gamma0) ** 2) / 2


SPEC = ElementSpec(
    name="cable2d_shear",
    title="Planar ANCF cable with Timoshenko shear (Bernoulli-Euler gradients, linearized moment equilibrium)",
    reference="Matikainen (2009) thesis eq. 3.12 and Publication IV; interdependent interpolation as in "
              "Reddy, Int. J. Numer. Meth. Eng. 40 (1997)",
    dm_code="2222",
    dim=2,
    directions=("x",),
    domain=((sp.Integer(0), sp.Integer(1)),),
    sizes=("L",),
    nodes=((sp.Integer(0),), (sp.Integer(1),)),
    node_vectors=(("r", (0,)), ("r_x", (1,))),
    basis=((0,), (1,), (2,), (3,)),
    params=(("L", "element length"), ("EA", "axial stiffness"), ("EI", "bending stiffness"),
            ("GAs", "shear stiffness k_s G A"), ("rhoA", "mass per unit length")),
    density_param="rhoA",
    measure="L",
    terms=(
        EnergyTerm("elastic", ((1,), (2,), (3,)), (5,), elastic,
                   "(EA eps^2 + EI kappa^2 + k_s G A gamma^2) / 2 of the sheared centre line",
                   fixed=tuple(((1,), at) for at in _ENDS)),
    ),
)
