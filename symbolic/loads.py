"""Configuration-dependent loads, derived like the elements and emitted as plain Python functions.

planar_moment: a moment M acting on a node whose orientation is the angle of one of its gradient vectors v
(r_x for the cable; r_x or r_y for the fully-parameterized beam). With theta = atan2(v_2, v_1),
delta theta = (v x delta v) / |v|^2, so the virtual work M delta theta gives the generalized force
Q_v = M dtheta/dv = M (-v_2, v_1) / |v|^2 on the gradient's coordinates. It is conservative (potential
-M theta) and follows the node's rotation; its Jacobian dQ_v/dv enters the tangent.
"""

from __future__ import annotations

import sympy as sp

from .derive import cse_block
from .ir import LoadFunction


def planar_moment() -> list[LoadFunction]:
    v1, v2, M = sp.symbols("v1 v2 M", real=True)
    theta = sp.atan2(v2, v1)
    Q = [sp.simplify(M * sp.diff(theta, v)) for v in (v1, v2)]
    J = [sp.simplify(sp.diff(q, v)) for q in Q for v in (v1, v2)]
    return [
        LoadFunction("planar_moment_force", "Q_v = M dtheta/dv, theta = atan2(v2, v1)", ("v1", "v2", "M"),
                     ("Q1", "Q2"), cse_block(Q)),
        LoadFunction("planar_moment_jacobian", "dQ_v/dv, row-major 2 x 2", ("v1", "v2", "M"),
                     ("J11", "J12", "J21", "J22"), cse_block(J)),
    ]


def load_functions() -> list[LoadFunction]:
    from .rigid import box_mass_properties, rectangle_mass_properties

    return [*planar_moment(), rectangle_mass_properties(), box_mass_properties()]
