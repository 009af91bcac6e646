"""J2 plasticity in the Green strain with the consistent (radial-return) tangent: the additive split E = E^e + E^p,
S = D : (E - E^p) of St. Venant-Kirchhoff, the Huber-von Mises yield condition sqrt(3 J_2) <= sigma_y + H alpha
and associative flow (thesis eq. 2.34-2.39; H = 0: its perfect plasticity). Over a step the plastic strain is
the radial return from the committed state, written as the incremental potential of symbolic/plasticity.py,
whose Hessian is the consistent tangent; the plastic cells (Publication II) integrate all of it (an elastic part
by Gauss quadrature would leave modes of negative stiffness: symbolic/plasticity.py), so the law's Gauss-point
energy is zero."""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..plasticity import HISTORY, plastic_part, returned
from . import MaterialLaw, same

OWN = (("sigma_y", "yield stress (J2 plasticity)"),
       ("H_iso", "linear isotropic hardening modulus (J2 plasticity; 0: perfectly plastic)"))


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    """0: the whole incremental potential is integrated over the plastic cells (symbolic/plasticity.py)."""
    return sp.Integer(0)


def plastic(E: sp.Matrix, c: dict[str, sp.Expr], h: dict[str, sp.Expr],
            name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    return plastic_part(E, c, h, name=name, consistent=True)


LAW = MaterialLaw("j2", "J2 plasticity, radial return with the consistent tangent",
                  "Matikainen (2009) thesis eq. 2.34-2.41; Simo & Hughes, Computational Inelasticity (1998) 3.3",
                  "green", ("E", "nu", "sigma_y", "H_iso"), energy, own_params=OWN, history=HISTORY,
                  plastic=plastic, update=returned)
