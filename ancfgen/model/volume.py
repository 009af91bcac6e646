"""Volume meshes: structured hexahedral meshes of a parametrized reference solid, their faces, supports and loads.

A geometry is a map r(u, v, w) on [0, a] x [0, b] x [0, c] with its Jacobian [r_u r_v r_w]. The mesh divides
it into n_x x n_y x n_z equal parametric boxes and takes the element coordinates x = u, y = v, z = w (L = a / n_x,
W = b / n_y, H = c / n_z for every element). The nodes of a brick variant sit at parametric points of the unit
cube with coordinates in {0, 1/2, 1} (symbolic/solids.py): they fall on a lattice of p n + 1 points per direction
(p = 2 for the 27-node brick, else 1), all of whose points are nodes. The reference nodal vectors come from the
exact map: r, r_x = dr/du, r_y = dr/dv, r_z = dr/dw (the ANCF brick 3843), so a curved reference is its
interpolated map.

``grid[k, j, i]`` is the node at lattice point (u_i, v_j, w_k). Nodes are numbered with the direction of the
fewest lattice points fastest and that of the most slowest, which keeps the band of the band LU narrow on
beams of bricks. Mass and gravity are integrated over the interpolated reference, dV = det(drbar/dx) dx dy dz
(``volume_integrals``): on a box the closed forms of the variants come back.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ancfgen.kernels.variants import VariantInfo
from ancfgen.model.element import ElementType, gauss_rule
from ancfgen.model.mesh import Material, Mesh, check_material, placement

Map = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]  # (u, v, w) arrays -> (..., 3) or (..., 3, 3)

FACES = ("x0", "x1", "y0", "y1", "z0", "z1")  # u = 0, u = a, v = 0, v = b, w = 0, w = c
SUPPORTS = ("free", "clamp", "symmetry")
SIZES = ("L", "W", "H")


@dataclass(frozen=True)
class VolumeGeometry:
    """r(u, v, w) on [0, a] x [0, b] x [0, c] and its Jacobian (columns dr/du, dr/dv, dr/dw)."""

    kind: str
    sides: tuple[float, float, float]
    point: Map
    jacobian: Map


def box(a: float, b: float, c: float, origin=None, axes=None) -> VolumeGeometry:
    """The a x b x c box r = origin + R (u, v, w) (R = ``axes``, a rotation whose columns are the box's edges'
    directions; default the global axes)."""
    if not (a > 0 and b > 0 and c > 0):
        raise ValueError(f"box: sides must be positive (geometry.a = {a}, geometry.b = {b}, geometry.c = {c})")
    R = placement(axes, "box")
    o = np.zeros(3) if origin is None else np.asarray(origin, float)
    return VolumeGeometry("box", (a, b, c), lambda u, v, w: np.stack([u, v, w], -1) @ R.T + o,
                          lambda u, v, w: np.broadcast_to(R, np.shape(u) + (3, 3)).copy())


def ring_sector(inner: float, width: float, height: float, angle: float, origin=None, axes=None) -> VolumeGeometry:
    """A curved bar: the annular sector of radii ``inner`` to ``inner + width`` in the local x-y plane, swept over
    ``angle`` radians from the x axis and extruded by ``height`` along z. u = inner phi (the inner rim's arc
    length), v = z, w = rho - inner (right-handed: r_u x r_v is along r_w); faces z0, z1 are the inner and outer
    rims, y0, y1 the bottom and top."""
    if not (inner > 0 and width > 0 and height > 0 and 0 < angle < 2 * np.pi):
        raise ValueError(f"ring_sector: needs inner, width, height > 0 and 0 < angle < 2 pi (geometry.inner = "
                         f"{inner}, geometry.width = {width}, geometry.height = {height}, geometry.angle = {angle})")
    R = placement(axes, "ring_sector")
    o = np.zeros(3) if origin is None else np.asarray(origin, float)

    def point(u, v, w):
        phi, rho = u / inner, inner + w
        return np.stack([rho * np.cos(phi), rho * np.sin(phi), v], -1) @ R.T + o

    def jacobian(u, v, w):
        phi, rho = u / inner, inner + w
        z = 0 * u
        cols = [np.stack([-rho / inner * np.sin(phi), rho / inner * np.cos(phi), z], -1),
                np.stack([z, z, 1 + z], -1), np.stack([np.cos(phi), np.sin(phi), z], -1)]
        return R @ np.stack(cols, -1)

    return VolumeGeometry("ring_sector", (inner * angle, height, width), point, jacobian)


def is_solid(info: VariantInfo) -> bool:
    """Whether a variant (its VariantInfo or ElementType.info) is a solid brick: sizes L, W, H over x, y, z."""
    return tuple(info.sizes) == SIZES and tuple(info.directions) == ("x", "y", "z")


@dataclass
class VolumeMesh(Mesh):
    """A structured mesh of a solid: ``grid[k, j, i]`` the node at lattice point (u_i, v_j, w_k)."""

    grid: np.ndarray = None  # type: ignore[assignment]  # (p n_z + 1, p n_y + 1, p n_x + 1) node numbers
    geometry: VolumeGeometry = None  # type: ignore[assignment]
    divisions: tuple[int, int, int] = (1, 1, 1)  # n_x, n_y, n_z

    def face_nodes(self, face: str) -> np.ndarray:
        """The nodes of ``face`` (x0: u = 0, x1: u = a, y0, y1, z0, z1), as a 2D array of the lattice."""
        if face not in FACES:
            raise ValueError(f"volume mesh: unknown face {face!r}; known: {list(FACES)}")
        axis, end = "xyz".index(face[0]), 0 if face[1] == "0" else -1
        return np.take(self.grid, end, axis=2 - axis)

    def node_at(self, u: float, v: float, w: float) -> int:
        """The node nearest to the parameters (u, v, w)."""
        point = np.array([u, v, w], float)
        sides = np.array(self.geometry.sides)
        if (point < -1e-12 * sides).any() or (point > sides * (1 + 1e-12)).any():
            raise ValueError(f"volume mesh: (u, v, w) = ({u}, {v}, {w}) outside the box [0, a] x [0, b] x [0, c] "
                             f"= {list(sides)}")
        counts = np.array(self.grid.shape[::-1]) - 1  # lattice steps along u, v, w
        i, j, k = np.rint(point / sides * counts).astype(int)
        return int(self.grid[k, j, i])

    def element_mass(self) -> np.ndarray:
        """(n_el, n_dof, n_dof) element mass matrices over the interpolated reference (volume_integrals)."""
        M_s, _ = volume_integrals(self)
        D = self.element.n_components
        return np.einsum("eab,ij->eaibj", M_s, np.eye(D)).reshape(self.n_elements, *(2 * (M_s.shape[1] * D,)))

    def element_gravity(self) -> np.ndarray:
        """(n_el, n_vectors): rho int S_a dV over the interpolated reference."""
        return volume_integrals(self)[1]


def lattice_step(info: VariantInfo) -> int:
    """p: the lattice points per element side of the variant's nodes (their parametric coordinates are
    multiples of 1 / p); ValueError for nodes off the unit cube's lattice of halves."""
    coords = {Fraction(x).limit_denominator(64) for xi in info.node_positions for x in xi}
    p = max(c.denominator for c in coords)
    if p > 2 or not all(0 <= c <= 1 for c in coords):
        raise ValueError(f"element {info.name}: its nodes are not on the unit cube's lattice of halves")
    return p


def volume_mesh(element: ElementType, geometry: VolumeGeometry, n_x: int, n_y: int, n_z: int,
                material: Material) -> VolumeMesh:
    """n_x x n_y x n_z bricks of a solid variant (sizes L, W, H) on ``geometry`` (module docstring)."""
    if not is_solid(element.info):
        raise ValueError(f"element {element.variant} is not a solid (its sizes are {element.info.sizes}, a "
                         f"brick's are {SIZES})")
    if min(n_x, n_y, n_z) < 1:
        raise ValueError(f"volume mesh: needs n_x, n_y, n_z >= 1, got {n_x} x {n_y} x {n_z}")
    check_material(element, material)
    p = lattice_step(element.info)
    counts = (p * n_x + 1, p * n_y + 1, p * n_z + 1)
    u, v, w = (np.linspace(0.0, s, n) for s, n in zip(geometry.sides, counts))
    W_, V_, U_ = np.meshgrid(w, v, u, indexing="ij")  # lattice (k, j, i)
    J = geometry.jacobian(U_, V_, W_)
    known = {"r": geometry.point(U_, V_, W_), "r_x": J[..., 0], "r_y": J[..., 1], "r_z": J[..., 2]}
    missing = [name for name in element.node_vectors if name not in known]
    if missing or element.n_components != 3:
        raise ValueError(f"element {element.variant}: no volume reference rule for nodal vectors {missing}")
    # fewest lattice points fastest: the node number's order of the axes (k, j, i), slowest first
    slow_to_fast = sorted(range(3), key=lambda a: -counts[a])  # axes of u, v, w
    perm = [2 - a for a in slow_to_fast]  # as axes of the (k, j, i) lattice
    grid = np.empty(counts[::-1], dtype=np.int64)
    grid.transpose(perm)[...] = np.arange(grid.size).reshape([counts[a] for a in slow_to_fast])
    nodes = np.empty((grid.size, len(element.node_vectors), 3))
    nodes[grid.ravel()] = np.stack([known[name].reshape(-1, 3) for name in element.node_vectors], axis=1)
    local = np.rint(np.array(element.info.node_positions, float) * p).astype(int)  # (n_nodes, 3) lattice offsets
    k, j, i = np.meshgrid(np.arange(n_z), np.arange(n_y), np.arange(n_x), indexing="ij")
    base = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1) * p  # elements with x fastest
    at = base[:, None, :] + local[None]
    conn = grid[at[..., 2], at[..., 1], at[..., 0]]
    values = {"L": geometry.sides[0] / n_x, "W": geometry.sides[1] / n_y, "H": geometry.sides[2] / n_z,
              "E": material.E, "nu": material.nu, "rho": material.rho, "c01": material.c01,
              "sigma_y": material.sigma_y, "H_iso": material.H_iso}
    unknown = [q for q in element.params if q not in values]
    if unknown:
        raise ValueError(f"element {element.variant}: no volume rule for the parameters {unknown}")
    params = np.tile([values[q] for q in element.params], (len(conn), 1))
    mesh = VolumeMesh(element, nodes, conn, params, grid=grid, geometry=geometry, divisions=(n_x, n_y, n_z))
    _check_elements(mesh)
    return mesh


def _reference_jacobian(mesh: VolumeMesh, points: np.ndarray, elements: np.ndarray | None = None) -> np.ndarray:
    """(n_el, n_points, 3, 3): [rbar_x rbar_y rbar_z] of the interpolated reference at parametric ``points``."""
    cols = [mesh.interpolate(mesh.e_ref, points, m, elements) for m in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]
    return np.stack(cols, axis=-1)


def _check_elements(mesh: VolumeMesh) -> None:
    """ValueError for a brick turned inside out or degenerate: det(drbar/dx) > 0 at its corners and centre."""
    pts = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)] + [[0.5, 0.5, 0.5]])
    J = _reference_jacobian(mesh, pts)
    det = np.linalg.det(J)
    scale = np.prod(np.linalg.norm(J, axis=-2), axis=-1)
    bad = np.flatnonzero((det <= 1e-9 * scale).any(axis=1))
    if len(bad):
        k = int(bad[0])
        raise ValueError(f"volume mesh: element {k} (nodes {mesh.connectivity[k, :8].tolist()}) is degenerate or "
                         f"inverted (det(drbar/dx) down to {det[k].min():.3g}); check the geometry")


def _cube_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (n^3, 3) and weights of the n x n x n Gauss rule on the unit cube."""
    x, w = gauss_rule(n, 0.0, 1.0)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1), np.einsum("i,j,k->ijk", w, w, w).ravel()


def volume_integrals(mesh: VolumeMesh, n: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """(M_s, f): rho int S_a S_b dV and rho int S_a dV per element over the interpolated reference, dV =
    det(drbar/dx) L W H dxi (n^3 Gauss points: exact for the variants' polynomials on a box, up to degree 9 per
    direction, where they give the closed forms back)."""
    el = mesh.element
    points, w = _cube_rule(n)
    size, s = mesh.scales()
    S = el.basis_derivatives(points, (0, 0, 0))[None] * s[:, None, :]  # (n_el, n_p, n_vectors)
    dV = np.linalg.det(_reference_jacobian(mesh, points)) * (np.prod(size, axis=1)[:, None] * w[None])
    dm = dV * mesh.params[:, el.params.index("rho"), None]
    return np.einsum("ep,epa,epb->eab", dm, S, S), np.einsum("ep,epa->ea", dm, S)


def point_weights(mesh: VolumeMesh, u: float, v: float, w: float, multi: tuple[int, ...] = (0, 0, 0)
                  ) -> tuple[int, np.ndarray]:
    """(k, weights): the element k that holds the point (u, v, w) of the parameter box and the weights (n_vectors)
    with which d^multi r / dx^multi there is sum_a weights_a e_a over k's nodal vectors (node-major)."""
    point, sides = np.array([u, v, w], float), np.array(mesh.geometry.sides)
    if (point < -1e-12 * sides).any() or (point > sides * (1 + 1e-12)).any():
        raise ValueError(f"volume mesh: (u, v, w) = ({u}, {v}, {w}) outside [0, a] x [0, b] x [0, c] = {list(sides)}")
    n = np.array(mesh.divisions)
    ijk = np.minimum((point / sides * n).astype(int), n - 1)
    k = int(ijk[0] + n[0] * (ijk[1] + n[1] * ijk[2]))
    (size,), (s,) = mesh.scales(np.array([k]))
    xi = (point / size - ijk)[None]
    return k, mesh.element.basis_derivatives(xi, tuple(multi))[0] * s / np.prod(size ** np.array(multi))


def _face(mesh: VolumeMesh, face: str, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(elements on the face, S (n_el, n^2, n_vectors), dA (n_el, n^2), outward unit normal (n_el, n^2, 3)): an
    n x n Gauss rule on the face of each element that lies on ``face``, over the interpolated reference."""
    mesh.face_nodes(face)  # refuses an unknown face
    axis, at_end = "xyz".index(face[0]), face[1] == "1"
    n_x, n_y, n_z = mesh.divisions
    k, j, i = np.meshgrid(np.arange(n_z), np.arange(n_y), np.arange(n_x), indexing="ij")
    index = (i, j, k)[axis].ravel()
    elements = np.flatnonzero(index == ((n_x, n_y, n_z)[axis] - 1 if at_end else 0))
    t, wt = gauss_rule(n, 0.0, 1.0)
    A, B = np.meshgrid(t, t, indexing="ij")
    others = [d for d in range(3) if d != axis]
    points = np.zeros((n * n, 3))
    points[:, axis] = 1.0 if at_end else 0.0
    points[:, others[0]], points[:, others[1]] = A.ravel(), B.ravel()
    weights = np.outer(wt, wt).ravel()
    size, s = mesh.scales(elements)
    S = mesh.element.basis_derivatives(points, (0, 0, 0))[None] * s[:, None, :]
    J = _reference_jacobian(mesh, points, elements)
    area = np.cross(J[..., others[0]], J[..., others[1]])  # (n_el, n^2, 3), along +axis for a right-handed J
    dA = np.linalg.norm(area, axis=-1)
    normal = area / dA[..., None] * (1.0 if at_end else -1.0)
    dA = dA * (size[:, others[0]] * size[:, others[1]])[:, None] * weights[None]
    return elements, S, dA, normal


def face_load(mesh: VolumeMesh, face: str, traction: Sequence[float] | Callable[[np.ndarray], np.ndarray] | None = None,
              pressure: float = 0.0, n: int = 4) -> np.ndarray:
    """The global load vector of a dead load on ``face``: a traction (force per reference area, fixed direction;
    a vector, or a function of the reference positions (m, 3) -> (m, 3): a field, e.g. the linear stress of a
    bending moment) and/or a pressure p (force per reference area against the reference outward normal: p > 0
    pushes in), f_a = int S_a (t - p n) dA over the interpolated reference face (n x n Gauss points per element
    face)."""
    elements, S, dA, normal = _face(mesh, face, n)
    if callable(traction):
        # the reference positions at the points: r = sum_a S_a e_a over every nodal vector (the kernels' scaling)
        at = np.einsum("epa,eai->epi", S, mesh.e_ref[mesh.dofs[elements]].reshape(len(elements), -1, 3))
        t = np.asarray(traction(at.reshape(-1, 3)), float).reshape(at.shape)
    else:
        t = np.zeros(3) if traction is None else np.asarray(traction, float)
        if t.shape != (3,):
            raise ValueError(f"face load on {face}: a traction is [tx, ty, tz], got {traction!r}")
        t = np.broadcast_to(t, normal.shape)
    density = t - pressure * normal  # (n_el, n^2, 3)
    fe = np.einsum("ep,epa,epi->eai", dA, S, density)
    f = np.zeros(mesh.n_dof)
    np.add.at(f, mesh.dofs[elements].ravel(), fe.reshape(-1))
    return f


def _axis(vector: np.ndarray, what: str) -> int:
    """The global axis a unit vector lies along."""
    k = int(np.argmax(np.abs(vector)))
    if abs(abs(vector[k]) - 1.0) > 1e-12:
        raise ValueError(f"volume support: {what} {np.round(vector, 6).tolist()} is not along a global axis; a "
                         f"symmetry support holds coordinates component-wise (place the mesh with its faces normal to "
                         f"axes)")
    return k


def face_dofs(mesh: VolumeMesh, face: str, kind: str) -> np.ndarray:
    """The global coordinates a support of ``kind`` holds on ``face``, at their reference values.

    clamp     the face held in place: r of its nodes and, for the ANCF brick, the gradients along the face; the
              gradient across the face is free, as the material next to a clamped face is (holding it too
              would forbid the shear strain at the face: measured 11 % too stiff a thick cantilever at 4 x 1 x 1);
    symmetry  the face lies in a plane of symmetry: its reference normal m must be along a global axis; held are
              the component along m of r and of the in-face gradients (the face stays in the plane) and the
              other two components of the normal gradient (it stays normal to the plane);
    free      nothing."""
    if kind not in SUPPORTS:
        raise ValueError(f"volume support: unknown kind {kind!r} on face {face}; known: {list(SUPPORTS)}")
    nodes = mesh.face_nodes(face).ravel()
    el = mesh.element
    normal_vector = "r_" + face[0]
    out: list[int] = []
    if kind == "clamp":
        out = [mesh.dof(int(node), vector, i) for node in nodes for vector in el.node_vectors
               if vector != normal_vector for i in range(3)]
    elif kind == "symmetry":
        for node, m in zip(nodes, _face_normals(mesh, face).reshape(-1, 3)):
            im = _axis(m, f"the normal of face {face} (the symmetry plane's)")
            for vector in el.node_vectors:
                comps = [i for i in range(3) if i != im] if vector == normal_vector else [im]
                out.extend(mesh.dof(int(node), vector, i) for i in comps)
    return np.array(sorted(set(out)), dtype=np.int64)


def _face_normals(mesh: VolumeMesh, face: str) -> np.ndarray:
    """The unit normals of the geometry at the lattice points of ``face`` (as face_nodes), from the exact map."""
    axis = "xyz".index(face[0])
    ticks = [np.linspace(0.0, s, n) for s, n in zip(mesh.geometry.sides, mesh.grid.shape[::-1])]
    ticks[axis] = ticks[axis][-1:] if face[1] == "1" else ticks[axis][:1]
    W_, V_, U_ = np.meshgrid(ticks[2], ticks[1], ticks[0], indexing="ij")
    J = np.squeeze(mesh.geometry.jacobian(U_, V_, W_), axis=2 - axis)
    a, b = (J[..., d] for d in range(3) if d != axis)
    n = np.cross(a, b)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)
