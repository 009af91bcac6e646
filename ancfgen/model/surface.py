"""Surface meshes: structured quadrilateral meshes of a parametrized reference surface, their edges and loads.

A geometry is a map r(u, v) on [0, a] x [0, b] with its partial derivatives. The mesh puts nodes on an
(n_x + 1) x (n_y + 1) grid of (u, v) and takes the element coordinates x = u, y = v (so L = a / n_x and
W = b / n_y for every element): the reference nodal vectors are r, r_x = dr/du, r_y = dr/dv and, for
fully-parameterized plates, r_z = the unit normal n = r_u x r_v / |r_u x r_v|. Gradients from the exact map
make a curved reference first class: the element interpolates them, and that interpolated surface is its
stress-free state. ``grid[j, i]`` is the node at (u_i, v_j); nodes are numbered across the shorter side first
(j (n_x + 1) + i, or i (n_y + 1) + j when n_y < n_x) and, on a surface closed in u (a full cylinder, an annulus
without slit: i = n_x is node i = 0), along u. Elements run counter-clockwise from (i, j), like the corner nodes
of the plate variants.

The maps need not be isometric (on the sphere |r_u| = sin(theta), on the annulus |r_v| grows with the radius):
the mass matrix and the distributed loads of a surface mesh are integrated with the reference area element
|rbar_x x rbar_y| of the interpolated reference (``surface_integrals``), which on a flat rectangle is 1 and
gives the variants' closed forms back.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ancfgen.kernels.variants import VariantInfo
from ancfgen.model.element import ElementType, gauss_rule
from ancfgen.model.mesh import Material, Mesh, check_material, placement

Map = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (u, v) arrays -> (..., 3)

EDGES = ("x0", "x1", "y0", "y1")  # u = 0, u = a, v = 0, v = b
GEOMETRIES = ("rectangle", "annulus", "cylinder", "sphere")


@dataclass(frozen=True)
class SurfaceGeometry:
    """r(u, v) on [0, a] x [0, b] with dr/du and dr/dv; ``closed_u``: u = 0 and u = a are the same points."""

    kind: str
    a: float
    b: float
    point: Map
    d_u: Map
    d_v: Map
    closed_u: bool = False

    def normal(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The unit normal r_u x r_v / |r_u x r_v|."""
        n = np.cross(self.d_u(u, v), self.d_v(u, v))
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _placed(local: Map, origin, axes) -> Map:
    """``local`` turned into the frame whose columns are ``axes`` (3 x 3, orthonormal) and moved to ``origin``."""
    R, o = np.asarray(axes, float), np.asarray(origin, float)
    return lambda u, v: local(u, v) @ R.T + o


def _frame(origin, axes) -> tuple[np.ndarray, np.ndarray]:
    """(origin, R): the placement of a geometry, checked (default: the origin and the identity)."""
    R = placement(axes, "surface")
    return (np.zeros(3) if origin is None else np.asarray(origin, float)), R


def rectangle(a: float, b: float, origin=None, axes=None) -> SurfaceGeometry:
    """The flat a x b rectangle r = origin + R (u, v, 0) (R = ``axes``, a rotation; default the x-y plane)."""
    if not (a > 0 and b > 0):
        raise ValueError(f"rectangle: sides must be positive (geometry.a = {a}, geometry.b = {b})")
    o, R = _frame(origin, axes)
    return SurfaceGeometry("rectangle", a, b, _placed(lambda u, v: np.stack([u, v, 0 * u], -1), o, R),
                           _placed(lambda u, v: np.stack([1 + 0 * u, 0 * u, 0 * u], -1), 0 * o, R),
                           _placed(lambda u, v: np.stack([0 * u, 1 + 0 * u, 0 * u], -1), 0 * o, R))


def cylinder(radius: float, angle: float, length: float, origin=None, axes=None) -> SurfaceGeometry:
    """A cylindrical patch of ``radius`` about the local z axis: u = radius phi (arc length, phi from 0 to
    ``angle`` radians), v = z from 0 to ``length``. Closed in u when angle = 2 pi."""
    if not (radius > 0 and length > 0 and 0 < angle <= 2 * np.pi):
        raise ValueError(f"cylinder: needs radius > 0, length > 0 and 0 < angle <= 2 pi "
                         f"(geometry.radius = {radius}, geometry.length = {length}, geometry.angle = {angle})")
    o, R = _frame(origin, axes)
    return SurfaceGeometry(
        "cylinder", radius * angle, length,
        _placed(lambda u, v: np.stack([radius * np.cos(u / radius), radius * np.sin(u / radius), v], -1), o, R),
        _placed(lambda u, v: np.stack([-np.sin(u / radius), np.cos(u / radius), 0 * v], -1), 0 * o, R),
        _placed(lambda u, v: np.stack([0 * u, 0 * u, 1 + 0 * v], -1), 0 * o, R),
        closed_u=bool(np.isclose(angle, 2 * np.pi)))


def sphere(radius: float, angle: float, polar_hole: float, end: float = np.pi / 2, origin=None,
           axes=None) -> SurfaceGeometry:
    """A spherical zone: longitude phi from 0 to ``angle``, colatitude theta from ``polar_hole`` to ``end``
    (radians; a hemisphere with a polar hole: end = pi/2). u = radius phi, v = radius (theta - polar_hole):
    r = radius (sin theta cos phi, sin theta sin phi, cos theta), |r_u| = sin theta."""
    if not (radius > 0 and 0 < polar_hole < end <= np.pi - 1e-9 and 0 < angle <= 2 * np.pi):
        raise ValueError(f"sphere: needs radius > 0, 0 < polar_hole < end < pi and 0 < angle <= 2 pi "
                         f"(geometry.radius = {radius}, geometry.polar_hole = {polar_hole}, geometry.end = {end}, "
                         f"geometry.angle = {angle})")
    o, R = _frame(origin, axes)

    def angles(u, v):
        return u / radius, polar_hole + v / radius

    def point(u, v):
        p, t = angles(u, v)
        return radius * np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1)

    def d_u(u, v):
        p, t = angles(u, v)
        return np.stack([-np.sin(t) * np.sin(p), np.sin(t) * np.cos(p), 0 * t], -1)

    def d_v(u, v):
        p, t = angles(u, v)
        return np.stack([np.cos(t) * np.cos(p), np.cos(t) * np.sin(p), -np.sin(t)], -1)

    return SurfaceGeometry("sphere", radius * angle, radius * (end - polar_hole), _placed(point, o, R),
                           _placed(d_u, 0 * o, R), _placed(d_v, 0 * o, R), closed_u=bool(np.isclose(angle, 2 * np.pi)))


def annulus(inner: float, outer: float, angle: float = 2 * np.pi, slit: bool = False, origin=None,
            axes=None) -> SurfaceGeometry:
    """A flat annular sector: angle phi from 0 to ``angle`` along u = inner phi (the inner rim's arc length),
    radius from ``inner`` to ``outer`` along v = rho - inner. A full annulus (angle = 2 pi) is closed in u unless
    ``slit``: then the rims of the slit at phi = 0 and 2 pi are distinct edges (x0 and x1)."""
    if not (0 < inner < outer and 0 < angle <= 2 * np.pi):
        raise ValueError(f"annulus: needs 0 < inner < outer and 0 < angle <= 2 pi (geometry.inner = {inner}, "
                         f"geometry.outer = {outer}, geometry.angle = {angle})")
    if slit and not np.isclose(angle, 2 * np.pi):
        raise ValueError(f"annulus: a slit needs the full annulus (geometry.slit with geometry.angle = {angle}: a "
                         f"sector already has two radial edges)")
    o, R = _frame(origin, axes)

    def polar(u, v):
        return u / inner, inner + v

    def point(u, v):
        p, rho = polar(u, v)
        return np.stack([rho * np.cos(p), rho * np.sin(p), 0 * p], -1)

    def d_u(u, v):
        p, rho = polar(u, v)
        return np.stack([-rho / inner * np.sin(p), rho / inner * np.cos(p), 0 * p], -1)

    def d_v(u, v):
        p, _ = polar(u, v)
        return np.stack([np.cos(p), np.sin(p), 0 * p], -1)

    return SurfaceGeometry("annulus", inner * angle, outer - inner, _placed(point, o, R), _placed(d_u, 0 * o, R),
                           _placed(d_v, 0 * o, R), closed_u=bool(np.isclose(angle, 2 * np.pi)) and not slit)


@dataclass
class SurfaceMesh(Mesh):
    """A structured mesh of a surface: ``grid[j, i]`` is the node at (u_i, v_j); ``geometry`` its reference map."""

    grid: np.ndarray = None  # type: ignore[assignment]  # (n_y + 1, n_x + 1) node numbers
    geometry: SurfaceGeometry = None  # type: ignore[assignment]

    def edge_nodes(self, edge: str) -> np.ndarray:
        """The nodes of ``edge`` ("x0": u = 0, "x1": u = a, "y0": v = 0, "y1": v = b) in order along it."""
        if edge not in EDGES:
            raise ValueError(f"surface mesh: unknown edge {edge!r}; known: {list(EDGES)}")
        if edge in ("x0", "x1") and self.geometry.closed_u:
            raise ValueError(f"surface mesh: the {self.geometry.kind} is closed in x: it has no edge {edge!r}")
        return {"x0": self.grid[:, 0], "x1": self.grid[:, -1], "y0": self.grid[0], "y1": self.grid[-1]}[edge]

    def node_at(self, u: float, v: float) -> int:
        """The node nearest to the parameters (u, v)."""
        ny, nx = self.grid.shape[0] - 1, self.grid.shape[1] - 1
        i = round(u / self.geometry.a * nx)
        j = round(v / self.geometry.b * ny)
        if not (0 <= i <= nx and 0 <= j <= ny):
            raise ValueError(f"surface mesh: (u, v) = ({u}, {v}) outside [0, {self.geometry.a}] x [0, {self.geometry.b}]")
        return int(self.grid[j, i])

    def element_mass(self) -> np.ndarray:
        """(n_el, n_dof, n_dof) element mass matrices over the reference surface (surface_integrals)."""
        M_s, _ = surface_integrals(self)
        D = self.element.n_components
        return np.einsum("eab,ij->eaibj", M_s, np.eye(D)).reshape(self.n_elements, *(2 * (M_s.shape[1] * D,)))

    def element_gravity(self) -> np.ndarray:
        """(n_el, n_vectors): rho T int S_a dA over the reference surface."""
        return surface_integrals(self)[1]


def surface_mesh(element: ElementType, geometry: SurfaceGeometry, n_x: int, n_y: int, thickness: float,
                 material: Material) -> SurfaceMesh:
    """n_x x n_y elements of a plate/shell variant (sizes L, W, T) on ``geometry`` (module docstring)."""
    if tuple(element.info.sizes) != ("L", "W", "T"):
        raise ValueError(f"element {element.variant} is not a surface element (its sizes are {element.info.sizes}, "
                         f"a plate's are L, W, T)")
    if n_x < 1 or n_y < 1 or (geometry.closed_u and n_x < 3):
        raise ValueError(f"surface mesh: needs n_x, n_y >= 1 (n_x >= 3 around a closed {geometry.kind}), "
                         f"got {n_x} x {n_y}")
    if not thickness > 0:
        raise ValueError(f"surface mesh: thickness must be positive, got {thickness}")
    check_material(element, material)
    nxu = n_x if geometry.closed_u else n_x + 1  # distinct node columns
    u = np.linspace(0.0, geometry.a, n_x + 1)[:nxu]
    v = np.linspace(0.0, geometry.b, n_y + 1)
    U, V = np.meshgrid(u, v)  # (n_y + 1, nxu)
    r_u, r_v = geometry.d_u(U, V), geometry.d_v(U, V)
    area = np.linalg.norm(np.cross(r_u, r_v), axis=-1)
    if area.min() <= 1e-12 * np.linalg.norm(r_u, axis=-1).max() * np.linalg.norm(r_v, axis=-1).max():
        at = np.unravel_index(np.argmin(area), area.shape)
        raise ValueError(f"surface mesh: the {geometry.kind} is degenerate at (u, v) = ({U[at]:.6g}, {V[at]:.6g}): "
                         f"r_u x r_v = 0 (zero area)")
    known = {"r": geometry.point(U, V), "r_x": r_u, "r_y": r_v, "r_z": geometry.normal(U, V)}
    missing = [name for name in element.node_vectors if name not in known]
    if missing or element.n_components != 3:
        raise ValueError(f"element {element.variant}: no surface reference rule for nodal vectors {missing}")
    # number the nodes across the shorter side first (a narrow band for the band LU); around a closed surface, along u
    ids = np.arange(nxu * (n_y + 1)).reshape(n_y + 1, nxu)
    if not geometry.closed_u and n_y < n_x:
        ids = ids.reshape(nxu, n_y + 1).T
    nodes = np.empty((ids.size, len(element.node_vectors), 3))
    nodes[ids.ravel()] = np.stack([known[name].reshape(-1, 3) for name in element.node_vectors], axis=1)
    grid = np.concatenate([ids, ids[:, :1]], axis=1) if geometry.closed_u else ids
    i, j = np.meshgrid(np.arange(n_x), np.arange(n_y))
    conn = np.stack([grid[j, i], grid[j, i + 1], grid[j + 1, i + 1], grid[j + 1, i]], axis=-1).reshape(-1, 4)
    values = {"L": geometry.a / n_x, "W": geometry.b / n_y, "T": thickness, "E": material.E, "nu": material.nu,
              "rho": material.rho, "c01": material.c01}
    unknown = [p for p in element.params if p not in values]
    if unknown:
        raise ValueError(f"element {element.variant}: no surface rule for the parameters {unknown}")
    params = np.tile([values[p] for p in element.params], (len(conn), 1))
    _check_elements(element, nodes, conn, params)
    return SurfaceMesh(element, nodes, conn, params, grid=grid, geometry=geometry)


def _reference_tangents(element: ElementType, nodes: np.ndarray, conn: np.ndarray, params: np.ndarray,
                        points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(S, rbar_x, rbar_y) at parametric ``points`` (n_p, 3) of every element: the physical shape functions
    (n_el, n_p, n_vectors) and the reference tangents of the interpolated reference (n_el, n_p, 3)."""
    size = np.stack([params[:, element.params.index(k)] for k in ("L", "W", "T")], axis=1)
    orders = np.array(element.info.vector_orders())  # (n_vectors, 3)
    s = np.prod(size[:, None, :] ** orders[None], axis=2)  # (n_el, n_vectors): S_a = s_a N_a
    e_el = nodes[conn].reshape(len(conn), -1, 3)  # (n_el, n_vectors, 3), node-major
    tangents = [np.einsum("pa,ea,eai->epi", element.basis_derivatives(points, m), s, e_el) / size[:, d, None, None]
                for d, m in enumerate(((1, 0, 0), (0, 1, 0)))]
    return element.basis_derivatives(points, (0, 0, 0))[None] * s[:, None, :], tangents[0], tangents[1]


def _check_elements(element: ElementType, nodes, conn, params) -> None:
    """ValueError for an element of zero area or folded over: rbar_x x rbar_y at the corners and midpoints
    must keep the direction it has at the element's centre."""
    pts = np.array([[x, y, 0.0] for x in (0.0, 0.5, 1.0) for y in (0.0, 0.5, 1.0)])
    _, rx, ry = _reference_tangents(element, nodes, conn, params, pts)
    n = np.cross(rx, ry)
    centre = n[:, 4] / np.maximum(np.linalg.norm(n[:, 4], axis=-1, keepdims=True), 1e-300)
    signed = np.einsum("epi,ei->ep", n, centre)
    scale = np.linalg.norm(rx, axis=-1) * np.linalg.norm(ry, axis=-1)
    bad = np.flatnonzero((signed <= 1e-9 * scale).any(axis=1))
    if len(bad):
        k = int(bad[0])
        raise ValueError(f"surface mesh: element {k} (nodes {conn[k].tolist()}) has zero area or is folded over "
                         f"(|r_x x r_y| along its centre normal: {signed[k].min():.3g}); check the geometry")


def _surface_rule(n: int, n_z: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (n n n_z, 3) and weights of the n x n x n_z Gauss rule on the unit square x [-1/2, 1/2]."""
    (x, wx), (z, wz) = gauss_rule(n, 0.0, 1.0), gauss_rule(n_z, -0.5, 0.5)
    X, Y, Z = np.meshgrid(x, x, z, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1), np.einsum("i,j,k->ijk", wx, wx, wz).ravel()


def _weighted(mesh: SurfaceMesh, points: np.ndarray, weights: np.ndarray):
    """(S, weights times L W |rbar_x x rbar_y|, unit reference normal) at ``points``; the area element and the
    normal are the mid-surface's (z = 0)."""
    el, p = mesh.element, mesh.params
    S, _, _ = _reference_tangents(el, mesh.nodes, mesh.connectivity, p, points)
    _, rx, ry = _reference_tangents(el, mesh.nodes, mesh.connectivity, p, points * [1.0, 1.0, 0.0])
    n = np.cross(rx, ry)
    area = np.linalg.norm(n, axis=-1)
    LW = p[:, el.params.index("L")] * p[:, el.params.index("W")]
    return S, LW[:, None] * weights[None] * area, n / area[..., None]


def surface_integrals(mesh: SurfaceMesh, n: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """(M_s, f): rho int S_a S_b dV and rho int S_a dV per element, dV = |rbar_x x rbar_y| dx dy dz over the
    interpolated reference mid-surface (n x n x 2 Gauss points: exact for the variants' polynomials on a flat
    rectangle, where they give the closed forms back; the shifter of a curved shell is neglected, as in the
    thin-shell strains)."""
    points, w = _surface_rule(n, 2)
    S, wa, _ = _weighted(mesh, points, w)
    p = mesh.params
    wa = wa * (p[:, mesh.element.params.index("rho")] * p[:, mesh.element.params.index("T")])[:, None]
    return np.einsum("ep,epa,epb->eab", wa, S, S), np.einsum("ep,epa->ea", wa, S)


def pressure_load(mesh: SurfaceMesh, pressure: float, direction=None, n: int = 5) -> np.ndarray:
    """The global load vector of a dead pressure on the mid-surface: f_a = int S_a p d dA over the reference,
    with d the fixed unit ``direction`` (None: the reference normal at each point, p > 0 along r_x x r_y),
    n x n Gauss points."""
    points, w = _surface_rule(n, 1)
    S, wa, normal = _weighted(mesh, points, w)
    if direction is None:
        d = normal
    else:
        d = np.broadcast_to(np.asarray(direction, float) / np.linalg.norm(direction), normal.shape)
    fe = np.einsum("ep,epa,epi->eai", pressure * wa, S, d)  # (n_el, n_vectors, 3)
    f = np.zeros(mesh.n_dof)
    np.add.at(f, mesh.dofs.ravel(), fe.reshape(-1))
    return f


SUPPORTS = ("free", "clamp", "simple", "simple_hard", "symmetry")


def _axis(vector: np.ndarray, what: str) -> int:
    """The global axis a unit vector lies along (support components are held per global coordinate)."""
    k = int(np.argmax(np.abs(vector)))
    if abs(abs(vector[k]) - 1.0) > 1e-12:
        raise ValueError(f"surface support: {what} {np.round(vector, 6).tolist()} is not along a global axis; "
                         f"this support holds coordinates component-wise (place the mesh with its edges along axes)")
    return k


def edge_dofs(mesh: SurfaceMesh, edge: str, kind: str) -> np.ndarray:
    """The global coordinates a support of ``kind`` holds on ``edge``, held at their reference values.

    clamp        every coordinate of the edge's nodes (r and all its gradients);
    simple       r and the gradient along the edge, all components: the edge stays in place and can turn
                 about itself (an immovable hinge line; transverse and in-plane displacement held);
    simple_hard  simple, and the component along the edge of the fibre r_z (plates with r_z): the fibre does not
                 tilt along the edge (Mindlin's hard support);
    symmetry     the edge lies in a plane of symmetry normal to the cross gradient m (r_y on edges x0, x1; r_x on
                 y0, y1), which must be along a global axis: the components along m of r, of the gradient along
                 the edge and of r_z, and the cross gradient's other two components (it stays normal to the plane);
    free         nothing.

    simple_hard needs the edge tangent along a global axis, symmetry the cross gradient (ValueError otherwise)."""
    if kind not in SUPPORTS:
        raise ValueError(f"surface support: unknown kind {kind!r} on edge {edge}; known: {list(SUPPORTS)}")
    nodes = mesh.edge_nodes(edge)
    along, across = ("r_y", "r_x") if edge in ("x0", "x1") else ("r_x", "r_y")
    el = mesh.element
    out: list[int] = []

    def hold(node: int, vector: str, components) -> None:
        if vector in el.node_vectors:
            out.extend(mesh.dof(int(node), vector, i) for i in components)

    for k in nodes:
        if kind == "clamp":
            for vector in el.node_vectors:
                hold(k, vector, range(3))
        elif kind in ("simple", "simple_hard"):
            hold(k, "r", range(3))
            hold(k, along, range(3))
            if kind == "simple_hard" and "r_z" in el.node_vectors:
                t = mesh.nodes[k, el.vector_index(along)]
                hold(k, "r_z", [_axis(t / np.linalg.norm(t), f"the tangent of edge {edge}")])
        elif kind == "symmetry":
            c = mesh.nodes[k, el.vector_index(across)]
            c = c / np.linalg.norm(c)
            im = _axis(c, f"the cross gradient {across} of edge {edge} (the symmetry plane's normal)")
            for vector in ("r", along, "r_z"):
                hold(k, vector, [im])
            hold(k, across, [i for i in range(3) if i != im])
    return np.array(sorted(set(out)), dtype=np.int64)


# ---- what scenes need: surface variants, points of the surface, edge loads ------------------------------------
def is_surface(info: VariantInfo) -> bool:
    """Whether a variant (its VariantInfo or ElementType.info) is a plate/shell: sizes L, W, T (surface_mesh)."""
    return tuple(info.sizes) == ("L", "W", "T")


def point_weights(mesh: SurfaceMesh, u: float, v: float, multi: tuple[int, ...] = (0, 0, 0)
                  ) -> tuple[int, np.ndarray]:
    """(k, w): the element k that holds the surface point (u, v) and the weights w (n_vectors) with which the
    physical derivative d^multi r / dx^multi there is sum_a w_a e_a over k's nodal vectors (node-major, as
    e[mesh.dofs[k]]): w_a = s_a d^multi N_a / prod(size^multi) at the point's parameters in k."""
    a, b = mesh.geometry.a, mesh.geometry.b
    if not (-1e-12 * a <= u <= a * (1 + 1e-12) and -1e-12 * b <= v <= b * (1 + 1e-12)):
        raise ValueError(f"surface mesh: (u, v) = ({u}, {v}) outside [0, {a}] x [0, {b}]")
    ny, nx = np.array(mesh.grid.shape) - 1
    i, j = min(int(u / a * nx), nx - 1), min(int(v / b * ny), ny - 1)
    k = j * nx + i
    el = mesh.element
    size = mesh.params[k, [el.params.index(s) for s in ("L", "W", "T")]]
    xi = np.array([[u / size[0] - i, v / size[1] - j, 0.0]])
    s = np.prod(size[None, :] ** np.array(el.info.vector_orders()), axis=1)
    return int(k), el.basis_derivatives(xi, tuple(multi))[0] * s / np.prod(size ** np.array(multi))


def edge_load(mesh: SurfaceMesh, edge: str, value: Sequence[float], n: int = 5) -> np.ndarray:
    """The global load vector of a dead line load ``value`` (force per reference length, fixed direction) along
    ``edge``: f_a = int S_a value ds over the interpolated reference edge, ds = |rbar_t| dt (n Gauss points per
    element side)."""
    mesh.edge_nodes(edge)  # refuses an unknown edge, and x0, x1 of a surface closed in x
    ny, nx = np.array(mesh.grid.shape) - 1
    t, w = gauss_rule(n, 0.0, 1.0)
    if edge in ("x0", "x1"):
        elements = np.arange(ny) * nx + (0 if edge == "x0" else nx - 1)
        points = np.stack([np.full(n, 0.0 if edge == "x0" else 1.0), t, 0 * t], axis=1)
    else:
        elements = (0 if edge == "y0" else ny - 1) * nx + np.arange(nx)
        points = np.stack([t, np.full(n, 0.0 if edge == "y0" else 1.0), 0 * t], axis=1)
    el, p = mesh.element, mesh.params[elements]
    S, rx, ry = _reference_tangents(el, mesh.nodes, mesh.connectivity[elements], p, points)
    along, size = (ry, "W") if edge in ("x0", "x1") else (rx, "L")
    ds = np.linalg.norm(along, axis=-1) * p[:, el.params.index(size), None] * w[None]  # (n_el, n)
    fe = np.einsum("ep,epa,i->eai", ds, S, np.asarray(value, float))
    f = np.zeros(mesh.n_dof)
    np.add.at(f, mesh.dofs[elements].ravel(), fe.reshape(-1))
    return f
