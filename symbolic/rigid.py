"""Rigid bodies with constant mass matrices.

Spatial: natural coordinates (Garcia de Jalon): the centre of mass r and the body axes u_1, u_2, u_3 (12
coordinates) with the 6 rigidity constraints |u_i| = 1, u_i . u_j = 0. Singularity-free, and the mass matrix
diag(m, E_11, E_22, E_33) (x) I_3 is constant (E_ii = int x_i^2 dm), like ANCF's, so there are no quadratic
velocity forces.

Planar: coordinates (x, y, theta) of the centre of mass and the orientation.

With these coordinates the kinetic energy T = m/2 (xd^2 + yd^2) + J/2 thetad^2 has the constant mass matrix
diag(m, m, J) and no quadratic velocity forces. Mass properties are derived here for the shapes the scenes
offer -- a rectangle a x b (thickness t, density rho) -- as m = rho t int dA, J = rho t int (x^2 + y^2) dA
about the centre of mass, and emitted with the loads into generated/loads.py.
"""

from __future__ import annotations

import sympy as sp

from .derive import cse_block
from .ir import LoadFunction


def box_mass_properties() -> LoadFunction:
    """m and the second moments E_ii = int x_i^2 dm of a box a x b x c about its centre (principal axes):
    the mass matrix of a spatial body in natural coordinates (r, u_1, u_2, u_3) is
    diag(m, E_11, E_22, E_33) (x) I_3, constant."""
    a, b, c, rho, x, y, z = sp.symbols("a b c rho x y z", positive=True)
    box = (x, -a / 2, a / 2), (y, -b / 2, b / 2), (z, -c / 2, c / 2)
    moments = [rho * sp.integrate(f, *box) for f in (1, x**2, y**2, z**2)]
    return LoadFunction("box_mass_properties", "mass and second moments about the centre of a box",
                        ("a", "b", "c", "rho"), ("m", "E11", "E22", "E33"), cse_block(moments))


def rectangle_mass_properties() -> LoadFunction:
    """m = rho t a b and the polar inertia J = rho t int (x^2 + y^2) dA = m (a^2 + b^2) / 12 of a uniform
    rectangle a x b (thickness t) about its centre."""
    a, b, t, rho, x, y = sp.symbols("a b t rho x y", positive=True)
    area = (x, -a / 2, a / 2), (y, -b / 2, b / 2)
    m = rho * t * sp.integrate(1, *area)
    J = sp.factor(rho * t * sp.integrate(x**2 + y**2, *area))
    return LoadFunction("rectangle_mass_properties", "mass and polar inertia about the centre of a rectangle",
                        ("a", "b", "t", "rho"), ("m", "J"), cse_block([m, J]))
