"""The energy-momentum discrete gradient of a term's density, in quadratic invariants of its point vectors.

A term's density depends on the configuration through the vectors v_0 .. v_{S-1} at a point (its quantities:
r_x, r_xx, r_y, ...; in the kernels' parametric scaling, all of the unit of a length). An elastic density is
invariant under rigid motions, so it is a function psi(q) = psi~(I(q)) of invariants that are quadratic in q
(Gonzalez, J. Nonlinear Sci. 6 (1996) 449; Simo & Tarnow, ZAMP 43 (1992) 757 for St. Venant-Kirchhoff):

    planar:   I = (v_0.v_0, v_0.v_j, v_0 x v_j for j >= 1)                      (2 S - 1 invariants)
    spatial:  I = (the Gram entries v_a.v_b, a <= b <= 2, and v_a.v_j for a <= 2 < j)  (3 S - 3, S >= 3)

psi~ is the density evaluated at the canonical vectors of I (v_0 along e_1, v_1 in the e_1 e_2 plane, ...:
``canonical``), so it is derived from the element's own density, never retyped; that psi~(I(q)) = psi(q) is
checked numerically at random configurations, rotated and reflected (``_check``): a density that is not a
function of these invariants (one that reads the orientation of three spatial vectors, e.g. a thin plate's
curvature along r_x x r_y, or a variant with rotation coordinates) gets no discrete gradient, with the reason.

The discrete gradient between configurations q_0 and q_1 (q_m, I_m their midpoints, dI = I(q_1) - I(q_0)):

    S~ = dpsi~/dI (I_m) + (psi~(I_1) - psi~(I_0) - dpsi~/dI (I_m) . dI) dI / (dI . dI)      (Gonzalez 1996)
    g  = sum_j S~_j dI_j/dq (q_m)

and its derivative by q_1 for Newton (the correction's from its parts, templates/kernels.c.j2):

    dg/dq_1 = sum_jk dI_j/dq (q_m) dS~_j/dI_k dI_k/dq (q_1) + 1/2 sum_j S~_j d2I_j/dq2

Because I is quadratic, dI/dq (q_m) (q_1 - q_0) = dI exactly, so g . (q_1 - q_0) = psi(q_1) - psi(q_0) to
round-off; and each dI_j/dq (q_m) is the gradient of a rigid-motion invariant, so g exerts no net force or moment
(linear and angular momentum are kept by the midpoint rule, ancfgen.solvers.energy_momentum). For a density
quadratic in I (St. Venant-Kirchhoff in the Green strain) the correction vanishes and S~ is the stress at the
mean strain, Simo & Tarnow's formula. The correction term and the assembly are generic (templates/kernels.c.j2);
what is derived here are I(q), psi~ with its gradient and Hessian in I, the map S -> g and its derivative.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

import sympy as sp


def invariants(vectors: list[sp.Matrix], dim: int) -> list[sp.Expr]:
    """The quadratic invariants of the point vectors (module docstring), in order."""
    v = vectors
    if dim == 2:
        out = [v[0].dot(v[0])]
        for w in v[1:]:
            out += [v[0].dot(w), v[0][0] * w[1] - v[0][1] * w[0]]
        return out
    out = [v[0].dot(v[0])]
    if len(v) > 1:
        out += [v[0].dot(v[1]), v[1].dot(v[1])]
    if len(v) > 2:
        out += [v[0].dot(v[2]), v[1].dot(v[2]), v[2].dot(v[2])]
    for w in v[3:]:
        out += [v[0].dot(w), v[1].dot(w), v[2].dot(w)]
    return out


def canonical(I: list[sp.Symbol], n_vectors: int, dim: int) -> list[list[sp.Expr]]:
    """Vectors whose invariants are I: v_0 = |v_0| e_1, v_1 in the (e_1, e_2) half plane of positive e_2, v_2 with
    a positive e_3 component (spatial), the others by their products with v_0, v_1 (and v_2)."""
    if dim == 2:
        n0 = sp.sqrt(I[0])
        return [[n0, sp.Integer(0)]] + [[I[2 * j - 1] / n0, I[2 * j] / n0] for j in range(1, n_vectors)]
    n0 = sp.sqrt(I[0])
    out = [[n0, sp.Integer(0), sp.Integer(0)]]
    if n_vectors > 1:
        x1 = I[1] / n0
        y1 = sp.sqrt(I[2] - x1**2)
        out.append([x1, y1, sp.Integer(0)])
    if n_vectors > 2:
        x2 = I[3] / n0
        y2 = (I[4] - x1 * x2) / y1
        z2 = sp.sqrt(I[5] - x2**2 - y2**2)
        out.append([x2, y2, z2])
        for j in range(3, n_vectors):
            a, b, c = I[6 + 3 * (j - 3): 9 + 3 * (j - 3)]
            xj = a / n0
            yj = (b - x1 * xj) / y1
            out.append([xj, yj, (c - x2 * xj - y2 * yj) / z2])
    return out


def _value(expr: sp.Expr, inter: list[tuple[sp.Symbol, sp.Expr]], values: dict) -> float:
    """``expr`` at numeric ``values`` of its inputs, through the intermediates in their order."""
    known = dict(values)
    for u, g in inter:
        known[u] = sp.N(g.xreplace(known), 30)
    return complex(sp.N(expr.xreplace(known), 30))


def _rotation(dim: int, rng: random.Random, reflect: bool) -> sp.Matrix:
    """A random rotation (with ``reflect``: times a reflection) of exact rationals-free floats."""
    if dim == 2:
        a = rng.uniform(0, 6.2)
        R = sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])
    else:
        a, b, c = (rng.uniform(0, 6.2) for _ in range(3))
        Rz = sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])
        Ry = sp.Matrix([[sp.cos(b), 0, sp.sin(b)], [0, 1, 0], [-sp.sin(b), 0, sp.cos(b)]])
        Rx = sp.Matrix([[1, 0, 0], [0, sp.cos(c), -sp.sin(c)], [0, sp.sin(c), sp.cos(c)]])
        R = Rz * Ry * Rx
    if reflect:
        R = R * sp.diag(*([1] * (dim - 1) + [-1]))
    return R.evalf(30)


def _check(ctx, psi: sp.Expr, psi_t: sp.Expr, inter, inter_t, inv: list[sp.Expr], I: list[sp.Symbol]) -> str:
    """'' when psi~(I(q)) = psi(q) at random configurations: a random reference (and its mirror image, a
    left-handed one), each moved by a random rigid rotation plus a strain of 5 %; else the reason."""
    rng = random.Random(20261224)
    D, S = ctx.spec.dim, len(ctx.q_symbols) // ctx.spec.dim
    c = {s: sp.Float(rng.uniform(0.5, 1.5), 30) for s in ctx.c.values()}
    for mirrored in (False, True):
        qb = [sp.Matrix([rng.uniform(-1, 1) for _ in range(D)]) + sp.Matrix([(1 if i == k % D else 0)
                                                                           for i in range(D)]) for k in range(S)]
        if mirrored:
            qb = [sp.diag(*([1] * (D - 1) + [-1])) * v for v in qb]
        R = _rotation(D, rng, reflect=False)
        q = [R * (v + sp.Matrix([rng.uniform(-0.05, 0.05) for _ in range(D)])) for v in qb]
        values = {**c, **{s: sp.Float(rng.uniform(0.1, 0.9), 30) for s in ctx.xi_symbols}}
        values.update({s: x for s, x in zip(ctx.qb_symbols, [x for v in qb for x in v])})
        p = {}
        for k, e in enumerate(ctx.ref_exprs):
            p[sp.Symbol(f"p[{k}]", real=True)] = sp.N(e.xreplace(values), 30)
        values.update(p)
        at_q = {**values, **{s: x for s, x in zip(ctx.q_symbols, [x for v in q for x in v])}}
        at_I = {**values, **{s: sp.N(e.xreplace(at_q), 30) for s, e in zip(I, inv)}}
        exact, through = _value(psi, inter, at_q), _value(psi_t, inter_t, at_I)
        if abs(exact - through) > 1e-20 + 1e-15 * abs(exact):
            return (f"the density is not a function of the invariants of its vectors: it reads their orientation "
                    f"({'a left-handed' if mirrored else 'a right-handed'} reference, {exact:.6g} against {through:.6g})")
    return ""


@dataclass(frozen=True)
class InvariantForm:
    """A density in the invariants: I(q) (``invariants``, in the symbols ``I``), psi~ with its ``intermediates``,
    the map S -> g_k = sum_j S[j] dI_j/dq_k (``apply``) and its nonzero derivatives (k, l, d g_k / dq_l)."""

    invariants: list[sp.Expr]
    I: list[sp.Symbol]
    psi: sp.Expr
    intermediates: list[tuple[sp.Symbol, sp.Expr]]
    apply: list[sp.Expr]
    curvature: tuple[tuple[int, int, sp.Expr], ...]


def in_invariants(ctx, psi: sp.Expr, inter: list[tuple[sp.Symbol, sp.Expr]]) -> tuple[InvariantForm | None, str]:
    """(the form, '') for a term whose density ``psi`` (times the measure, with its intermediates ``inter``) is a
    function of the invariants, or (None, reason); derive turns the form into code (DiscreteGradientIR)."""
    spec, D = ctx.spec, ctx.spec.n_components
    if D != spec.dim:
        return None, f"its nodal vectors carry components other than the position ({', '.join(spec.components)})"
    slots = [*ctx.term.quantities, *(m for m, _ in ctx.term.fixed)]
    if any(not any(m) for m in slots):
        return None, "the term reads positions, not only gradients"
    S = len(slots)
    vectors = [sp.Matrix(ctx.q_symbols[k * D:(k + 1) * D]) for k in range(S)]
    inv = invariants(vectors, D)
    I = [sp.Symbol(f"I[{k}]", real=True) for k in range(len(inv))]
    components = [e for cv in canonical(I, S, D) for e in cv]
    if inter:  # the canonical vectors as the first intermediates w_k: reverse mode then differentiates psi by them
        # once (its gradient in q, at the canonical vectors) and chains to I through their definitions
        # (the zero components of the canonical frame are substituted, not named)
        to_w = {s: (sp.Symbol(f"w{k}", real=True) if e != 0 else e)
                for k, (s, e) in enumerate(zip(ctx.q_symbols, components))}
        psi_t = psi.xreplace(to_w)
        inter_t = [*((to_w[s], e) for s, e in zip(ctx.q_symbols, components) if e != 0),
                   *((u, g.xreplace(to_w)) for u, g in inter)]
    else:  # substituted: SymPy's automatic simplification (sqrt(I_0)^2 = I_0) keeps psi~ as short as psi
        psi_t, inter_t = psi.xreplace(dict(zip(ctx.q_symbols, components))), []
    reason = _check(ctx, psi, psi_t, inter, inter_t, inv, I)
    if reason:
        return None, reason
    stress = [sp.Symbol(f"S[{j}]", real=True) for j in range(len(I))]
    apply = [sp.Add(*[stress[j] * sp.diff(e, s) for j, e in enumerate(inv)]) for s in ctx.q_symbols]
    curvature = tuple((k, m, e) for k, g in enumerate(apply) for m, s in enumerate(ctx.q_symbols)
                      if (e := sp.diff(g, s)) != 0)
    return InvariantForm(inv, I, psi_t, inter_t, apply, curvature), ""
