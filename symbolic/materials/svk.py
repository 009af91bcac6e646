"""St. Venant-Kirchhoff: Psi = lambda/2 (tr E)^2 + mu E:E in the Green strain (thesis eq. 2.19), with the Lame
constants of E and nu (mechanics.lame). Linear S = lambda tr(E) I + 2 mu E; suited to large rotations with
small strains (it softens in compression)."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..mechanics import lame
from . import MaterialLaw, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    lam, mu = lame(c["E"], c["nu"])
    return lam / 2 * E.trace() ** 2 + mu * sum(E[i, j] ** 2 for i in range(E.shape[0]) for j in range(E.shape[1]))


def volumetric(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """lambda/2 (tr E)^2: the part that stiffens without bound as nu -> 1/2."""
    return lame(c["E"], c["nu"])[0] / 2 * E.trace() ** 2


LAW = MaterialLaw("svk", "St. Venant-Kirchhoff", "Matikainen (2009) thesis eq. 2.19", "green", ("E", "nu"), energy,
                  volumetric=volumetric)
