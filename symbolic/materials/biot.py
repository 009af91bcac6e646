"""The Biot-strain law: St. Venant-Kirchhoff's form in the Biot strain U - I, U = sqrt(C) the right stretch
tensor (C = 2 E + I), with the Lame constants of E and nu (mechanics.lame).

    Psi = lambda/2 (tr(U - I))^2 + mu (U - I):(U - I),   T = dPsi/dU = lambda tr(U - I) I + 2 mu (U - I),

T the Biot stress, T = (S U + U S) / 2 with S the second Piola-Kirchhoff stress (Ogden, Non-linear Elastic
Deformations, 1984, sec. 3.5). Psi needs only tr U: (U - I):(U - I) = tr C - 2 tr U + 3. For a planar strain
(E_13 = E_23 = 0) tr U has the closed form sqrt(C_11 + C_22 + 2 sqrt(det C_2)) + sqrt(C_33) (the 2 x 2 square
root: U_2 = (C_2 + sqrt(det C_2) I) / sqrt(tr C_2 + 2 sqrt(det C_2)), smooth through repeated eigenvalues, unlike
the spectral or Cardano forms of a 3 x 3 one), so it is offered on the measure "biot" that only the planar
continuum variants provide. In one dimension (nu = 0, a uniaxial stretch lambda) Psi = E/2 (lambda - 1)^2, the
cables' Biot axial strain energy."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..mechanics import lame
from . import MaterialLaw, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    if E[0, 2] != 0 or E[1, 2] != 0:
        raise ValueError("material law biot: U = sqrt(C) in closed form needs a planar strain (E_13 = E_23 = 0)")
    lam, mu = lame(c["E"], c["nu"])
    C = 2 * E + sp.eye(3)
    i1 = name(C.trace())
    det2 = name(C[0, 0] * C[1, 1] - C[0, 1] ** 2)
    tr_u = sp.sqrt(C[0, 0] + C[1, 1] + 2 * sp.sqrt(det2)) + sp.sqrt(C[2, 2])
    return lam / 2 * (tr_u - 3) ** 2 + mu * (i1 - 2 * tr_u + 3)


LAW = MaterialLaw("biot", "Biot strain (St. Venant-Kirchhoff form in U - I)", "Ogden (1984) sec. 3.5", "biot",
                  ("E", "nu"), energy)
