"""Surface kinematics of plates and shells (SymPy): the unit normal and the orthonormal frame of a reference
tangent plane, as the thin plate's strains need them (plate3433; Koiter's thin-shell strains in a local
Cartesian frame)."""

from __future__ import annotations

import sympy as sp

from .mechanics import norm


def unit_normal(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """n = a x b / |a x b| (the surface normal of the tangents a = r_x, b = r_y)."""
    n = a.cross(b)
    return n / norm(n)


def surface_frame(ctx) -> tuple[sp.Matrix, sp.Expr]:
    """(A^-1, |rbar_x x rbar_y|) of the reference tangent plane, as point parameters: [rbar_x rbar_y] = Q A with
    Q = [e_1 e_2] orthonormal, e_1 = rbar_x / |rbar_x|, A upper triangular (Gram-Schmidt), so that a covariant
    surface tensor T_cov becomes A^-T T_cov A^-1 in that frame; det A is the reference area element."""
    rb_x, rb_y = ctx.rbar("r_x"), ctx.rbar("r_y")
    a11 = norm(rb_x)
    a12 = rb_x.dot(rb_y) / a11
    a22 = sp.sqrt(rb_y.dot(rb_y) - a12**2)
    p11, p12, p22 = ctx.ref(1 / a11), ctx.ref(-a12 / (a11 * a22)), ctx.ref(1 / a22)
    return sp.Matrix([[p11, p12], [0, p22]]), ctx.ref(a11 * a22)


def along(build, fields: dict, k: int):
    """``build(values)`` (k = 0) or its derivative along direction k = 1, 2 of the surface, by the chain rule
    through the fields: ``fields[name] = (value, d value/dx, d value/dy)``, and d/dx build = d/de build(value +
    e value_x) at e = 0 -- so that derivatives of a frame or a director are SymPy's, not written out."""
    if k == 0:
        return build({name: f[0] for name, f in fields.items()})
    e = sp.Dummy("e", real=True)
    moved = build({name: f[0] + e * f[k] for name, f in fields.items()})
    return moved.diff(e).subs(e, 0)


def transverse_plane_stress(law, E: sp.Matrix, c: dict) -> sp.Expr:
    """Psi of a 3D law with S_33 = dPsi/dE_33 = 0 solved for E_33 (E_13, E_23 kept): exact for a law quadratic
    in E_33 (a ValueError names the law otherwise); the transverse plane stress of a shell with shear."""
    names = ("E_11", "E_22", "E_33", "E_12", "E_13", "E_23")
    e11, e22, e33, e12, e13, e23 = sp.symbols(" ".join(names), real=True)
    S = sp.Matrix([[e11, e12, e13], [e12, e22, e23], [e13, e23, e33]])
    psi = law.energy(S, c)
    if sp.degree(sp.expand(psi), e33) > 2:
        raise ValueError(f"material law {law.name} is not quadratic in E_33: no closed transverse plane stress")
    (solution,) = sp.solve(sp.diff(psi, e33), e33)
    condensed = sp.expand(psi.xreplace({e33: solution}))
    return condensed.xreplace({e11: E[0, 0], e22: E[1, 1], e12: E[0, 1], e13: E[0, 2], e23: E[1, 2]})
