"""Timoshenko's section stiffnesses in the Green strain of a continuum beam (measure ``beam``): the
structural-mechanics split of the energy that the plane section of an ANCF beam needs to match beam theory.

    over the section:   Psi   = E/2 (E_11^2 + E_22^2 + E_33^2) + 2 mu E_23^2 + 2 mu (k_12 E_12^2 + k_13 E_13^2)
    on the centre line: Psi_0 = 2 mu ((k_s - k_12) E_12^2 + (k_s - k_13) E_13^2)

with mu = E / (2 (1 + nu)), x the beam axis, y (height) and z (width) across. Split the transverse shear
strains into their value on the centre line and the rest, E_1a = E_1a^0 + d_1a: d_1a is linear across the
section of the linear-section beams, so int d_1a dA = 0 on a symmetric section and the two terms sum to
2 mu int [k_s (E_1a^0)^2 + k_1a d_1a^2] dA -- the section's mean shear (the transverse shear of a rigid
section, gamma = r_x . r_y) with k_s G A, its variation over the section with k_1a G. A twist rate kappa turns
r_y and r_z (E_12 = -z kappa / 2, E_13 = y kappa / 2): with

    k_12 = J / (2 int z^2 dA),   k_13 = J / (2 int y^2 dA)

each of the two carries half of Saint-Venant's torque G J kappa, as the exact shear stresses of the section do
(int y S_13 dA = -int z S_12 dA = G J kappa / 2 for Prandtl's stress function, by parts), so a torque applied as
equal halves on r_y and r_z (a spatial nodal moment) twists the section without distorting it and the
stiffness is G J. A circle and a square give k_12 = k_13 = J / I_p; a planar beam k_12 = 1 (no twist: it then
weighs only the section's own shear variation, as the continuum does).

The axial strain carries E without Poisson's coupling (the uniaxial stress of beam theory: EA and EI, no
Poisson locking), the section's own strains E_22, E_33, E_23 the moduli E and mu. Green strains are
objective, so the energy is frame-indifferent; the mass matrix stays the continuum's.

k_s: Cowper's shear coefficient (J. Appl. Mech. 33 (1966) 335-340) by default, any value by key; J:
Saint-Venant's torsion constant (ancfgen.model.mesh.Section). The plain continuum laws (svk, diagonal) stay
the alternative: they twist with G I_p and shear with k_s = 1.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..mechanics import lame
from . import MaterialLaw, same


def energy(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    mu = lame(c["E"], c["nu"])[1]
    return (c["E"] / 2 * sum(E[i, i] ** 2 for i in range(3)) + 2 * mu * E[1, 2] ** 2
            + 2 * mu * (c["kt12"] * E[0, 1] ** 2 + c["kt13"] * E[0, 2] ** 2))


def centreline(E: sp.Matrix, c: dict[str, sp.Expr], name: Callable[[sp.Expr], sp.Expr] = same) -> sp.Expr:
    mu = lame(c["E"], c["nu"])[1]
    return 2 * mu * ((c["ks"] - c["kt12"]) * E[0, 1] ** 2 + (c["ks"] - c["kt13"]) * E[0, 2] ** 2)


LAW = MaterialLaw("timoshenko", "Timoshenko section stiffnesses (EA, EI, k_s GA, GJ)",
                  "Timoshenko (1921); Cowper, J. Appl. Mech. 33 (1966); Saint-Venant torsion", "beam",
                  ("E", "nu"), energy, centreline=centreline,
                  own_params=(("ks", "shear correction factor k_s (Cowper's by default)"),
                              ("kt12", "torsion factor of E_12, J / (2 int z^2 dA) (1 in the plane)"),
                              ("kt13", "torsion factor of E_13, J / (2 int y^2 dA) (1 in the plane)")))
