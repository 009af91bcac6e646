"""J2 plasticity in the Green strain with the thesis's update (Publication II, eq. 2.41): the same model as j2, but
within a step the plastic strains are held while Newton iterates with the elastic tangent, and re-evaluated
from the committed state and the current strain (the radial return of j2) at the end of every Newton
iteration, until both stop changing: a fixed-point iteration on the plastic strains."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..plasticity import HISTORY, elastic_energy, plastic_part, returned
from . import MaterialLaw, same
from .j2 import OWN


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    return elastic_energy(E, c)


def plastic(E: sp.Matrix, c: dict[str, sp.Expr], h: dict[str, sp.Expr],
            name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    return plastic_part(E, c, h, name=name, consistent=False)


LAW = MaterialLaw("j2_thesis", "J2 plasticity, the thesis's update of the plastic strains per Newton iteration",
                  "Matikainen (2009) thesis eq. 2.41; Vetyukov, Gerstmayr & Irschik, Mech. Res. Commun. 30 (2003)",
                  "green", ("E", "nu", "sigma_y", "H_iso"), energy, own_params=OWN, history=HISTORY,
                  plastic=plastic, update=returned, iterate=True)
