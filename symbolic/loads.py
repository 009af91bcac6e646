"""Configuration-dependent loads, derived like the elements and emitted as plain Python and as batch kernels.

planar_moment: a moment M acting on a node whose orientation is the angle of one of its gradient vectors v
(r_x for the cable; r_x or r_y for the fully-parameterized beam). With theta = atan2(v_2, v_1),
delta theta = (v x delta v) / |v|^2, so the virtual work M delta theta gives the generalized force
Q_v = M dtheta/dv = M (-v_2, v_1) / |v|^2 on the gradient's coordinates. It is conservative (potential
-M theta) and follows the node's rotation; its Jacobian dQ_v/dv enters the tangent. Emitted twice from one
derivation: as plain Python (generated/loads.py, the load sets of the Python solvers) and as a batch kernel of
the element ABI (generated/loads.c, the compiled time step).
"""

from __future__ import annotations

import sympy as sp

from .derive import cse_block
from .ir import LoadFunction, LoadKernelIR


def _planar_moment() -> tuple[tuple[sp.Symbol, ...], list[sp.Expr], list[sp.Expr]]:
    """(v1, v2, M), Q_v = M dtheta/dv and dQ_v/dv (row-major), theta = atan2(v2, v1)."""
    v1, v2, M = sp.symbols("v1 v2 M", real=True)
    theta = sp.atan2(v2, v1)
    Q = [sp.simplify(M * sp.diff(theta, v)) for v in (v1, v2)]
    J = [sp.simplify(sp.diff(q, v)) for q in Q for v in (v1, v2)]
    return (v1, v2, M), Q, J


def load_kernels() -> list[LoadKernelIR]:
    """The configuration-dependent loads as batch kernels (inputs renamed to the kernel's v[k], c[k])."""
    (v1, v2, M), Q, J = _planar_moment()
    names = {v1: sp.Symbol("v[0]", real=True), v2: sp.Symbol("v[1]", real=True), M: sp.Symbol("c[0]", real=True)}
    return [LoadKernelIR("planar_moment", "Q_v = M dtheta/dv on a gradient vector v, theta = atan2(v2, v1)", 2, ("M",),
                         cse_block([q.xreplace(names) for q in Q]), cse_block([j.xreplace(names) for j in J]))]


def planar_moment() -> list[LoadFunction]:
    """Q_v = M dtheta/dv and its Jacobian as plain Python functions (generated/loads.py)."""
    _, Q, J = _planar_moment()
    return [
        LoadFunction("planar_moment_force", "Q_v = M dtheta/dv, theta = atan2(v2, v1)", ("v1", "v2", "M"),
                     ("Q1", "Q2"), cse_block(Q)),
        LoadFunction("planar_moment_jacobian", "dQ_v/dv, row-major 2 x 2", ("v1", "v2", "M"),
                     ("J11", "J12", "J21", "J22"), cse_block(J)),
    ]


def load_functions() -> list[LoadFunction]:
    """Every function of generated/loads.py: the planar moment and the rigid bodies' mass properties."""
    from .rigid import box_mass_properties, rectangle_mass_properties

    return [*planar_moment(), rectangle_mass_properties(), box_mass_properties()]
