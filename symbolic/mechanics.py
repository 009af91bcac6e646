"""Continuum and elastic-line mechanics used by the element variants (SymPy, dimension-generic).

Sources: Green strain E = (F^T F - I)/2 (thesis eq. 2.9); Lame constants lambda = E nu / ((1 + nu)(1 - 2 nu)),
mu = E / (2 (1 + nu)); the planar forms of a 3D law (plane strain, plane stress by condensing E_33); the material
laws themselves are in symbolic/materials/.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from .materials import same


def cross2(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    """Planar cross product a x b = a_1 b_2 - a_2 b_1."""
    return a[0] * b[1] - a[1] * b[0]


def norm(a: sp.Matrix) -> sp.Expr:
    return sp.sqrt(a.dot(a))


def green_strain(F: sp.Matrix) -> sp.Matrix:
    """E = (F^T F - I) / 2."""
    return (F.T * F - sp.eye(F.shape[0])) / 2


def lame(E: sp.Expr, nu: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(lambda, mu) of an isotropic material."""
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


HYPOTHESES = ("plane_stress", "plane_strain")


def embed(E2: sp.Matrix, e33: sp.Expr | int = 0) -> sp.Matrix:
    """The 3 x 3 strain of a planar one: E_13 = E_23 = 0, E_33 = e33."""
    return sp.Matrix([[E2[0, 0], E2[0, 1], 0], [E2[1, 0], E2[1, 1], 0], [0, 0, e33]])


def planar_energy(law, E2: sp.Matrix, c: dict[str, sp.Expr], hypothesis: str,
                  name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """Psi of a 3D law (symbolic.materials) for the in-plane strain E2 under ``hypothesis``: plane strain,
    Psi(E2 with E_i3 = 0); plane stress, S_33 = dPsi/dE_33 = 0 solved for E_33 (E_13 = E_23 = 0), exact for a law
    quadratic in E_33, with the result written as a polynomial in the in-plane strains with factored
    coefficients (no 1 / (1 - 2 nu) cancellation as nu -> 1/2). For St. Venant-Kirchhoff this is lambda* =
    2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2) in place of lambda (tests/test_materials.py). ``name``: the
    law's invariants (symbolic.materials), plane strain only."""
    if hypothesis == "plane_strain":
        return law.energy(embed(E2), c, name)
    if hypothesis != "plane_stress":
        raise ValueError(f"unknown planar hypothesis {hypothesis!r}; known: {HYPOTHESES}")
    e11, e22, e12, e33 = sp.symbols("E_11 E_22 E_12 E_33", real=True)
    psi = law.energy(embed(sp.Matrix([[e11, e12], [e12, e22]]), e33), c)
    if not psi.is_polynomial(e33) or sp.degree(sp.expand(psi), e33) > 2:
        raise ValueError(f"material law {law.name} is not quadratic in E_33: no closed plane-stress form "
                         f"(S_33 = 0 has no closed solution); use plane strain")
    (solution,) = sp.solve(sp.diff(psi, e33), e33)
    condensed = sp.Poly(sp.expand(psi.xreplace({e33: solution})), e11, e22, e12)
    canonical = sp.Add(*[sp.factor(k) * e11**i * e22**j * e12**m for (i, j, m), k in condensed.terms()])
    return canonical.xreplace({e11: E2[0, 0], e22: E2[1, 1], e12: E2[0, 1]})


def elastic_line_strain(ctx) -> tuple[sp.Expr, sp.Expr]:
    """(eps, |rbar_x|) of an elastic line: biot eps = |r_x| / |rbar_x| - 1 or green
    eps = (r_x.r_x / rbar_x.rbar_x - 1) / 2 (option axial_strain); |rbar_x| a point parameter."""
    r_x = ctx.r("r_x")
    g0 = ctx.ref(norm(ctx.rbar("r_x")))
    if ctx.options["axial_strain"] == "biot":
        return norm(r_x) / g0 - 1, g0
    return (r_x.dot(r_x) / g0**2 - 1) / 2, g0


def elastic_line_axial(ctx) -> sp.Expr:
    """Axial energy density of an elastic line (cables), per dx: EA eps^2 / 2 |rbar_x| (elastic_line_strain)."""
    eps, g0 = elastic_line_strain(ctx)
    return ctx.c["EA"] * eps**2 / 2 * g0


def deformation_gradient(ctx, gradients: tuple[str, ...], frame=None) -> tuple[sp.Matrix, sp.Expr]:
    """F = [r_a r_b ...] J0^-1 (thesis eq. 2.10), J0 = [rbar_a rbar_b ...]; with ``frame(J0)`` the strain is
    taken in that frame, F R. The entries of J0^-1 (R) and det J0 become point parameters; returns (F, det J0)."""
    J0 = sp.Matrix.hstack(*[ctx.rbar(g) for g in gradients])
    det0 = J0.det()
    G = J0.adjugate() / det0
    if frame is not None:
        G = G * frame(J0)
    n = len(gradients)
    p_G = sp.Matrix(n, n, [ctx.ref(G[i, j]) for i in range(n) for j in range(n)])
    p_det = ctx.ref(det0)
    return sp.Matrix.hstack(*[ctx.r(g) for g in gradients]) * p_G, p_det


def centreline_density(ctx, gradients: tuple[str, ...]) -> sp.Expr:
    """The density of a beam's term ``section`` (one point across: the centre line): the law's ``centreline``
    energy of the Green strain there times det J0 (materials, measure beam), 0 for a law without one."""
    centreline = getattr(ctx.law, "centreline", None)
    if centreline is None:
        return sp.Integer(0)
    F, p_det = deformation_gradient(ctx, gradients)
    return centreline(green_strain(F), ctx.c, ctx.intermediate) * p_det
