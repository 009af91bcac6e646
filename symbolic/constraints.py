"""Constraints, derived like the elements: residual g(q; c), Jacobian G = dg/dq and the tangent term
d(G^T lambda)/dq = sum_k lambda_k d2 g_k / dq2, for each constraint type of the library.

A constraint type acts on a few "slots" -- vectors of coordinates gathered from the global vector (a node's
position, one of its gradients, a rigid body's coordinates, or a single coordinate) -- and has per-instance
parameters c (prescribed positions, angles); a rheonomic constraint is one whose parameters the runtime
updates with time, so no time symbol reaches the kernels.

Library:
  coordinate     g = a - c                      fix or prescribe one coordinate (1 slot of size 1)
  pin_ground     g = a - c                      a vector (position, or gradient for a clamp) held at c
  pin_nodes      g = a - b                      two vectors joined (pin between nodes, clamp between gradients)
  slope_angle2d  g = a x (cos c, sin c)         a planar gradient kept at angle c (rheonomic clamp)
  unit_length    g = |a| - 1                    the transverse fibre constraint |r_y| - 1 = 0 (thesis eq. 3.13)
  rigid_point_ground2d   g = x + R(theta) s - c   a point s of a planar rigid body (x, y, theta) pinned to ground
  rigid_point_node2d     g = x + R(theta) s - r   ... pinned to an ANCF node's position (revolute joint)
  rigid_slope2d          g = v x R(theta) u(c)    an ANCF gradient v kept at angle c in the body frame (clamp)
  orthogonal3d           g = a . b                two vectors kept orthogonal (rigidity of natural coordinates)
  natural_point_ground3d g = r + s_i u_i - c      a point s of a spatial rigid body in natural coordinates
  natural_point_node3d   g = r + s_i u_i - r_n    (r, u_1, u_2, u_3) pinned to ground or to an ANCF node
  slide_cable2d          g = S(sigma - k) e - p   a point p sliding along a cable2d element (sigma: a sliding
                                                  coordinate, element k = floor(sigma), frictionless)
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from .derive import cse_block
from .ir import CseBlock
from .mechanics import cross2


@dataclass(frozen=True)
class ConstraintSpec:
    name: str
    description: str
    slots: tuple[tuple[str, int], ...]  # (name, number of coordinates)
    params: tuple[str, ...]
    equations: Callable[[dict[str, sp.Matrix], dict[str, sp.Symbol]], list[sp.Expr]]


@dataclass(frozen=True)
class ConstraintIR:
    name: str
    description: str
    slots: tuple[tuple[str, int], ...]
    params: tuple[str, ...]
    n_q: int
    n_g: int
    residual: CseBlock  # g[0..n_g-1]
    jacobian: CseBlock  # g, then G row-major (n_g x n_q)
    hessian: CseBlock  # H = sum_k lambda_k d2 g_k / dq2, upper triangle row-major
    g_exprs: tuple[sp.Expr, ...]


def _cross_angle(s, c):
    return [cross2(s["a"], sp.Matrix([sp.cos(c["angle"]), sp.sin(c["angle"])]))]


def library() -> list[ConstraintSpec]:
    specs = [ConstraintSpec("coordinate", "fix or prescribe one coordinate: a - c", (("a", 1),), ("c0",),
                            lambda s, c: [s["a"][0] - c["c0"]])]
    for dim in (2, 3):
        held = tuple(f"c{i}" for i in range(dim))
        specs += [
            ConstraintSpec(f"pin_ground{dim}d", "vector held at a prescribed value: a - c", (("a", dim),), held,
                           lambda s, c, held=held: [s["a"][i] - c[h] for i, h in enumerate(held)]),
            ConstraintSpec(f"pin_nodes{dim}d", "two vectors joined: a - b", (("a", dim), ("b", dim)), (),
                           lambda s, c: list(s["a"] - s["b"])),
            ConstraintSpec(f"unit_length{dim}d", "transverse fibre: |a| - 1 (Matikainen 2009, eq. 3.13)",
                           (("a", dim),), (), lambda s, c: [sp.sqrt(s["a"].dot(s["a"])) - 1]),
        ]
    specs.append(ConstraintSpec("slope_angle2d", "gradient kept at angle c: a x (cos c, sin c)", (("a", 2),),
                                ("angle",), _cross_angle))
    specs += [
        ConstraintSpec("rigid_point_ground2d", "body point to ground: x + R(theta) s - c", (("body", 3),),
                       ("s0", "s1", "c0", "c1"),
                       lambda s, c: list(_body_point(s["body"], c) - sp.Matrix([c["c0"], c["c1"]]))),
        ConstraintSpec("rigid_point_node2d", "body point to an ANCF node: x + R(theta) s - r",
                       (("body", 3), ("r", 2)), ("s0", "s1"),
                       lambda s, c: list(_body_point(s["body"], c) - s["r"])),
        ConstraintSpec("rigid_slope2d", "ANCF gradient at angle c in the body frame: v x R(theta)(cos c, sin c)",
                       (("body", 3), ("v", 2)), ("angle",),
                       lambda s, c: [cross2(s["v"], sp.Matrix([sp.cos(s["body"][2] + c["angle"]),
                                                               sp.sin(s["body"][2] + c["angle"])]))]),
    ]
    specs += [
        ConstraintSpec("orthogonal3d", "two vectors orthogonal: a . b", (("a", 3), ("b", 3)), (),
                       lambda s, c: [s["a"].dot(s["b"])]),
        ConstraintSpec("natural_point_ground3d", "body point to ground: r + s_i u_i - c", (("body", 12),),
                       ("s0", "s1", "s2", "c0", "c1", "c2"),
                       lambda s, c: list(_natural_point(s["body"], c) - sp.Matrix([c["c0"], c["c1"], c["c2"]]))),
        ConstraintSpec("natural_point_node3d", "body point to an ANCF node: r + s_i u_i - r_n",
                       (("body", 12), ("r", 3)), ("s0", "s1", "s2"),
                       lambda s, c: list(_natural_point(s["body"], c) - s["r"])),
    ]
    specs.append(_slide("cable2d"))
    return specs


def _slide(variant: str) -> ConstraintSpec:
    """r(xi) = sum_a N_a(xi) s_a e_a of the element (its own shape functions, scales s_a = L^k_a) at
    xi = sigma - k, minus the sliding point p."""
    from .derive import parametric_coordinates, shape_functions
    from .elements import get_spec

    spec = get_spec(variant)
    if len(spec.directions) != 1:
        raise ValueError(f"slide: {variant} is not a line element")
    shapes = shape_functions(spec)
    (xi,) = parametric_coordinates(spec)
    dim, n = spec.dim, spec.n_vectors

    def equations(s, c):
        x = s["sigma"][0] - c["k"]
        scale = [sc.subs(sp.Symbol("L", positive=True), c["L"]) for sc in shapes.scale]
        r = sum((N.subs(xi, x) * sc * sp.Matrix(s["e"][a * dim:(a + 1) * dim])
                 for a, (N, sc) in enumerate(zip(shapes.parametric, scale))), sp.zeros(dim, 1))
        return list(r - s["p"])

    return ConstraintSpec(f"slide_{variant}", f"point sliding along a {variant} element: S(sigma - k) e - p",
                          (("e", n * dim), ("sigma", 1), ("p", dim)), ("L", "k"), equations)


def _natural_point(body: sp.Matrix, c: dict) -> sp.Matrix:
    """r + s_1 u_1 + s_2 u_2 + s_3 u_3 for natural coordinates (r, u_1, u_2, u_3) and a body point s."""
    return sp.Matrix(body[0:3]) + sum((c[f"s{i}"] * sp.Matrix(body[3 + 3 * i:6 + 3 * i]) for i in range(3)),
                                      sp.zeros(3, 1))


def _rotation(theta: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[sp.cos(theta), -sp.sin(theta)], [sp.sin(theta), sp.cos(theta)]])


def _body_point(body: sp.Matrix, c: dict) -> sp.Matrix:
    """x + R(theta) s for a planar rigid body (x, y, theta) and a body-fixed point s = (s0, s1)."""
    return sp.Matrix(body[:2]) + _rotation(body[2]) * sp.Matrix([c["s0"], c["s1"]])


def derive_constraint(spec: ConstraintSpec) -> ConstraintIR:
    n_q = sum(n for _, n in spec.slots)
    q = [sp.Symbol(f"q[{k}]", real=True) for k in range(n_q)]
    slots, k = {}, 0
    for name, n in spec.slots:
        slots[name] = sp.Matrix(q[k:k + n])
        k += n
    c = {name: sp.Symbol(f"c[{i}]", real=True) for i, name in enumerate(spec.params)}
    g = [sp.sympify(e) for e in spec.equations(slots, c)]
    lam = [sp.Symbol(f"lam[{i}]", real=True) for i in range(len(g))]
    G = [sp.diff(gi, qj) for gi in g for qj in q]
    H = [sp.simplify(sum(lk * sp.diff(gk, q[i], q[j]) for lk, gk in zip(lam, g)))
         for i in range(n_q) for j in range(i, n_q)]
    return ConstraintIR(spec.name, spec.description, spec.slots, spec.params, n_q, len(g),
                        cse_block(g), cse_block([*g, *G]), cse_block(H), tuple(g))


def library_hash() -> str:
    return hashlib.sha256(inspect.getsource(inspect.getmodule(library)).encode()).hexdigest()[:16]
