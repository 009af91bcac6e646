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
from .ir import CseBlock, LoadFunction, LoadKernelIR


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


def _spatial_moment(kind: str) -> tuple[list[sp.Symbol], list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr], list[sp.Expr]]:
    """(inputs, intermediates, Q, dQ/da) of a spatial moment M on a node's gradient vectors a_i
    (ancfgen.model.loads); Q and dQ/da use the intermediates (assigned in order before them).

    The virtual rotation of the node's frame is the least-squares fit of a rigid rotation to the frame's motion,
    the dphi minimising sum_i |da_i - dphi x a_i|^2:

        dphi = G^-1 sum_i a_i x da_i,   G = sum_i (|a_i|^2 I - a_i a_i^T)

    exact for a rigid rotation of any frame (da_i = dtheta x a_i gives G dtheta); on an orthonormal frame it is
    1/2 sum_i a_i x da_i (frame3: r_x, r_y, r_z) and (I - n n^T / 2) sum_i a_i x da_i (frame2: r_y, r_z, n their
    normal). The generalized forces Q_a = d(M . dphi)/d(da) = (G^-1 M) x a_a then carry exactly M as the
    moment of a rigid virtual rotation, sum_a a x Q_a = G G^-1 M, the section moment the sensors read
    (ancfgen.model.readouts). The tangent (r_x alone) takes no spin about itself: dphi = (t x dt) / |t|^2, G's
    inverse on the plane normal to t. Not conservative in general (an axis fixed in space); dQ/da row-major."""
    k = SPATIAL_FRAMES[kind]
    a = [sp.Matrix(sp.symbols(f"a{i}x a{i}y a{i}z", real=True)) for i in range(k)]
    M = sp.Matrix(sp.symbols("Mx My Mz", real=True))
    variables = [x for ai in a for x in ai]
    if kind == "tangent":
        w = M / (a[0].T * a[0])[0]  # the part along t does no work: t x Q = 0
        Q = [x for ai in a for x in _cross(w, ai)]
        return [*variables, *M], [], Q, [sp.diff(q, x) for q in Q for x in variables]
    # intermediates: G (symmetric), its inverse and w = G^-1 M, with dw/da = -G^-1 (dG/da) w
    G = sp.zeros(3)
    for ai in a:
        G += (ai.T * ai)[0] * sp.eye(3) - ai * ai.T
    g = sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"G{min(i, j)}{max(i, j)}", real=True))
    gi = sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"Gi{min(i, j)}{max(i, j)}", real=True))
    w = sp.Matrix(sp.symbols("w0 w1 w2", real=True))
    inverse = g.adjugate() / g.det()
    upper = [(i, j) for i in range(3) for j in range(i, 3)]
    intermediates = ([(g[i, j], G[i, j]) for i, j in upper] + [(gi[i, j], inverse[i, j]) for i, j in upper]
                     + [(w[i], (gi * M)[i]) for i in range(3)])
    Q = [x for ai in a for x in _cross(w, ai)]
    J = []
    for q in Q:
        for x in variables:
            dw = -gi * G.diff(x) * w
            J.append(sp.diff(q, x) + sum(sp.diff(q, w[m]) * dw[m] for m in range(3)))
    return [*variables, *M], intermediates, Q, J


def _after(intermediates: list[tuple[sp.Symbol, sp.Expr]], exprs: list[sp.Expr]) -> CseBlock:
    """The common subexpressions of ``exprs``, after the assignments of the intermediates they use."""
    code = cse_block(exprs)
    return CseBlock(tuple(intermediates) + code.temporaries, code.outputs)


def spatial_moment() -> list[LoadFunction]:
    """Q_a and dQ_a/da of the spatial moment on each kind of node frame (generated/loads.py)."""
    out = []
    for kind, k in SPATIAL_FRAMES.items():
        inputs, intermediates, Q, J = _spatial_moment(kind)
        names = tuple(str(x) for x in inputs)
        out += [LoadFunction(f"spatial_moment_{kind}_force", f"Q_a = d(M . dphi)/d(da) on {k} gradient vector(s)",
                             names, tuple(f"Q{i}" for i in range(3 * k)), _after(intermediates, Q)),
                LoadFunction(f"spatial_moment_{kind}_jacobian", f"dQ_a/da, row-major {3 * k} x {3 * k}", names,
                             tuple(f"J{i}" for i in range(9 * k * k)), _after(intermediates, J))]
    return out


def load_functions() -> list[LoadFunction]:
    """Every function of generated/loads.py: the planar and spatial moments and the rigid bodies' mass
    properties."""
    from .rigid import box_mass_properties, rectangle_mass_properties

    return [*planar_moment(), *spatial_moment(), rectangle_mass_properties(), box_mass_properties()]
