"""Compressible Mooney-Rivlin with the isochoric-volumetric split (Holzapfel, Nonlinear Solid Mechanics, 2000,
ch. 6, the decoupled response; Abaqus' MOONEY-RIVLIN with 1/D1 = K/2), in C = 2 E + I and J = sqrt(det C).

    Psi = c10 (J^(-2/3) I_1 - 3) + c01 (J^(-4/3) I_2 - 3) + K/2 (J - 1)^2,  I_1 = tr C, I_2 = ((tr C)^2 - C:C)/2,

    S = 2 c10 J^(-2/3) (I - I_1/3 C^-1) + 2 c01 J^(-4/3) (I_1 I - C - 2/3 I_2 C^-1) + K J (J - 1) C^-1.

The two constants from the element parameters: the small-strain shear modulus mu = 2 (c10 + c01) and bulk
modulus K are those of E and nu (mu = E / (2 (1 + nu)), K = E / (3 (1 - 2 nu))), so the law linearizes to Hooke's
law with E and nu; the third constant c01 (the parameter "c01", Pa, 0 <= c01 <= mu/2) splits mu, c10 = mu/2 - c01
(c01 = 0: a neo-Hookean with this volumetric part). Not quadratic in E: no closed plane-stress form."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from . import MaterialLaw, det3, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    mu, K = c["E"] / (2 * (1 + c["nu"])), c["E"] / (3 * (1 - 2 * c["nu"]))
    c01 = c["c01"]
    c10 = mu / 2 - c01
    C = 2 * E + sp.eye(3)
    i1 = C.trace()
    i2 = name((i1**2 - sum(C[i, j] ** 2 for i in range(3) for j in range(3))) / 2)
    i1, i3 = name(i1), name(det3(C))
    J = sp.sqrt(i3)
    return c10 * (i3 ** sp.Rational(-1, 3) * i1 - 3) + c01 * (i3 ** sp.Rational(-2, 3) * i2 - 3) + K / 2 * (J - 1) ** 2


def volumetric(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """K/2 (J - 1)^2: the decoupled volumetric response."""
    K = c["E"] / (3 * (1 - 2 * c["nu"]))
    return K / 2 * (sp.sqrt(name(det3(2 * E + sp.eye(3)))) - 1) ** 2


LAW = MaterialLaw("mooney_rivlin", "compressible Mooney-Rivlin", "Holzapfel (2000) ch. 6; Abaqus MOONEY-RIVLIN", "green",
                  ("E", "nu", "c01"), energy, own_params=(("c01", "Mooney-Rivlin constant c01 (c10 = mu/2 - c01)"),),
                  volumetric=volumetric)
