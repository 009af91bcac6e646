"""Planar rigid bodies: coordinates (x, y, theta) of the centre of mass and the orientation.

With these coordinates the kinetic energy T = m/2 (xd^2 + yd^2) + J/2 thetad^2 has the constant mass matrix
diag(m, m, J) and no quadratic velocity forces. Mass properties are derived here for the shapes the scenes
offer -- a rectangle a x b (thickness t, density rho) -- as m = rho t int dA, J = rho t int (x^2 + y^2) dA
about the centre of mass, and emitted with the loads into generated/loads.py.
"""

from __future__ import annotations

import sympy as sp

from .derive import cse_block
from .loads import LoadFunction


def rectangle_mass_properties() -> LoadFunction:
    a, b, t, rho, x, y = sp.symbols("a b t rho x y", positive=True)
    area = (x, -a / 2, a / 2), (y, -b / 2, b / 2)
    m = rho * t * sp.integrate(1, *area)
    J = sp.factor(rho * t * sp.integrate(x**2 + y**2, *area))
    return LoadFunction("rectangle_mass_properties", "mass and polar inertia about the centre of a rectangle",
                        ("a", "b", "t", "rho"), ("m", "J"), cse_block([m, J]))
