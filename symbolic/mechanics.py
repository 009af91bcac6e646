"""Continuum and elastic-line mechanics used by the element variants (SymPy, dimension-generic).

Sources: Green strain E = (F^T F - I)/2 and the St. Venant-Kirchhoff energy (thesis eqs. 2.9, 2.19);
Lame constants lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)); under plane stress the
in-plane law keeps mu and replaces lambda by 2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2).
"""

from __future__ import annotations

import sympy as sp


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


def svk_energy(Egreen: sp.Matrix, lam: sp.Expr, mu: sp.Expr) -> sp.Expr:
    """Psi = lambda/2 (tr E)^2 + mu E:E (thesis eq. 2.19)."""
    tr = Egreen.trace()
    return lam / 2 * tr**2 + mu * sum(Egreen[i, j] ** 2 for i in range(Egreen.shape[0])
                                      for j in range(Egreen.shape[1]))


def planar_lame(E: sp.Expr, nu: sp.Expr, hypothesis: str) -> tuple[sp.Expr, sp.Expr]:
    """In-plane (lambda, mu) for 'plane_stress' or 'plane_strain'."""
    lam, mu = lame(E, nu)
    if hypothesis == "plane_stress":
        return sp.simplify(2 * lam * mu / (lam + 2 * mu)), mu
    if hypothesis == "plane_strain":
        return lam, mu
    raise ValueError(f"unknown planar hypothesis {hypothesis!r}")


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
