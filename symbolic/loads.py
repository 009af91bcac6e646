"""Configuration-dependent loads, derived like the elements and emitted as plain Python and as batch kernels.

planar_moment: a moment M acting on a node whose orientation is the angle of one of its gradient vectors v
(r_x for the cable; r_x or r_y for the fully-parameterized beam). With theta = atan2(v_2, v_1),
delta theta = (v x delta v) / |v|^2, so the virtual work M delta theta gives the generalized force
Q_v = M dtheta/dv = M (-v_2, v_1) / |v|^2 on the gradient's coordinates. It is conservative (potential
-M theta) and follows the node's rotation; its Jacobian dQ_v/dv enters the tangent. Emitted twice from one
derivation: as plain Python (generated/loads.py, the load sets of the Python solvers) and as a batch kernel of
the element ABI (generated/loads.c, the compiled time step).

spatial_moment_<frame>: a moment vector M on a spatial node, through the virtual rotation of its frame of
gradients (``_spatial_moment``); plain Python only (the Python step).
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


# the spatial moment's node frames: the gradient vectors it reads (rotation sensors read the same,
# ancfgen.model.rotation)
SPATIAL_FRAMES = {"tangent": 1, "frame2": 2, "frame3": 3}


def _cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """a x b."""
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _spatial_moment(kind: str) -> tuple[list[sp.Symbol], list[sp.Expr], list[sp.Expr]]:
    """(inputs, Q, dQ/da) of a spatial moment M on a node's gradient vectors a_i (ancfgen.model.loads).

    The virtual rotation of the node's frame, exact for rigid rotations of an orthonormal one, is

        tangent (r_x alone):  dphi = (t x dt) / |t|^2                       (no spin about t)
        frame3 (r_x, r_y, r_z): dphi = 1/2 sum_i (a_i x da_i) / |a_i|^2
        frame2 (r_y, r_z):    dphi = (I - n n^T / 2) sum_i (a_i x da_i) / |a_i|^2,  n = a_1 x a_2 / |a_1 x a_2|

    and Q_a = d(M . dphi)/d(da), its Jacobian dQ/da (row-major); not conservative in general (a fixed axis)."""
    k = SPATIAL_FRAMES[kind]
    a = [sp.Matrix(sp.symbols(f"a{i}x a{i}y a{i}z", real=True)) for i in range(k)]
    da = [sp.Matrix(sp.symbols(f"d{i}x d{i}y d{i}z", real=True)) for i in range(k)]
    M = sp.Matrix(sp.symbols("Mx My Mz", real=True))
    terms = [_cross(ai, di) / (ai.T * ai)[0] for ai, di in zip(a, da)]
    dphi = sum(terms[1:], terms[0])
    if kind == "frame3":
        dphi = dphi / 2
    elif kind == "frame2":
        n = _cross(a[0], a[1])
        dphi = dphi - n * (n.T * dphi)[0] / (2 * (n.T * n)[0])
    work = (M.T * dphi)[0]
    Q = [sp.diff(work, d) for di in da for d in di]
    variables = [x for ai in a for x in ai]
    J = [sp.diff(q, x) for q in Q for x in variables]
    return [*variables, *M], Q, J


def spatial_moment() -> list[LoadFunction]:
    """Q_a and dQ_a/da of the spatial moment on each kind of node frame (generated/loads.py)."""
    out = []
    for kind, k in SPATIAL_FRAMES.items():
        inputs, Q, J = _spatial_moment(kind)
        names = tuple(str(x) for x in inputs)
        out += [LoadFunction(f"spatial_moment_{kind}_force", f"Q_a = d(M . dphi)/d(da) on {k} gradient vector(s)",
                             names, tuple(f"Q{i}" for i in range(3 * k)), cse_block(Q)),
                LoadFunction(f"spatial_moment_{kind}_jacobian", f"dQ_a/da, row-major {3 * k} x {3 * k}", names,
                             tuple(f"J{i}" for i in range(9 * k * k)), cse_block(J))]
    return out


def load_functions() -> list[LoadFunction]:
    """Every function of generated/loads.py: the planar and spatial moments and the rigid bodies' mass
    properties."""
    from .rigid import box_mass_properties, rectangle_mass_properties

    return [*planar_moment(), *spatial_moment(), rectangle_mass_properties(), box_mass_properties()]
