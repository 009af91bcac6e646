"""The Poisson-neglected law: D = diag(E, E, E, mu, mu, mu) in Voigt form (thesis sec. 2.3.4),
Psi = E/2 (E_11^2 + E_22^2 + E_33^2) + 2 mu (E_12^2 + E_23^2 + E_13^2), mu = E / (2 (1 + nu)). Not generally
recommended: it removes Poisson locking by removing Poisson's effect altogether."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..mechanics import lame
from . import MaterialLaw, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    mu = lame(c["E"], c["nu"])[1]
    return c["E"] / 2 * sum(E[i, i] ** 2 for i in range(3)) + 2 * mu * (E[0, 1] ** 2 + E[1, 2] ** 2 + E[0, 2] ** 2)


LAW = MaterialLaw("diagonal", "Poisson-neglected diagonal D", "Matikainen (2009) thesis sec. 2.3.4", "green",
                  ("E", "nu"), energy)
