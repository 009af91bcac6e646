"""Compressible neo-Hookean (Bonet & Wood, Nonlinear Continuum Mechanics for Finite Element Analysis, 2nd ed.
2008, sec. 6.4.3), in the right Cauchy-Green tensor C = 2 E + I.

    Psi = mu/2 (I_1 - 3) - mu ln J + lambda/2 (ln J)^2,   I_1 = tr C,  J = sqrt(det C),

    S = 2 dPsi/dC = mu (I - C^-1) + lambda ln J C^-1,

with the Lame constants of E and nu (mechanics.lame): it linearizes to Hooke's law (S -> lambda tr(E) I + 2 mu E
as E -> 0), so E and nu keep their small-strain meaning, and unlike St. Venant-Kirchhoff it stiffens without
bound as J -> 0. Not quadratic in E: no closed plane-stress form (mechanics.planar_energy refuses it)."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..mechanics import lame
from . import MaterialLaw, det3, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    lam, mu = lame(c["E"], c["nu"])
    C = 2 * E + sp.eye(3)
    i1, i3 = name(C.trace()), name(det3(C))
    log_j = sp.log(i3) / 2
    return mu / 2 * (i1 - 3) - mu * log_j + lam / 2 * log_j**2


def volumetric(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """lambda/2 (ln J)^2: the part that stiffens without bound as nu -> 1/2."""
    return lame(c["E"], c["nu"])[0] / 2 * (sp.log(name(det3(2 * E + sp.eye(3)))) / 2) ** 2


LAW = MaterialLaw("neo_hookean", "compressible neo-Hookean", "Bonet & Wood (2008) sec. 6.4.3", "green",
                  ("E", "nu"), energy, volumetric=volumetric)
