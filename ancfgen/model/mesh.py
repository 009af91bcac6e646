"""Meshes: nodes with their reference nodal vectors, connectivity, element parameters and DOF numbering.

Global DOF of (node k, nodal vector v, component i) = (k * n_node_vectors + v) * dim + i.
Builders place nodes along a beam line; the reference nodal vectors come from the geometry:
r = position, r_x = unit tangent, r_y = unit normal (the tangent turned +90 degrees), so that x is the
arc length along the line and y the distance across it; spatial lines have r_z along ``up`` made normal to the
tangent (a plane arc: its plane's normal; a helix: the binormal of its Frenet frame) and r_y = r_z x r_x. Nodes are numbered along the line; 3-node elements
(parametric nodes at x/L = 0, 1/2, 1) get a mid node at each element's midpoint on the geometry: element k
has nodes [2k, 2k + 1, 2k + 2]. ``Mesh.end_node`` is the last node (the tip of a cantilever).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ancfgen.kernels.variants import VariantInfo
from ancfgen.model.element import ElementType


@dataclass(frozen=True)
class Material:
    """Isotropic material: Young's modulus E, Poisson's ratio nu, density rho, and the material law a continuum
    element models it with (ancfgen.symbolic.materials; None: the element's, whatever it is). The law is the
    element's (``ElementType(..., law=...)``); a mesh checks that the two agree."""

    E: float
    nu: float = 0.0
    rho: float = 0.0
    law: str | None = None
    c01: float = 0.0  # Mooney-Rivlin's second constant (law mooney_rivlin: c10 = mu/2 - c01), Pa
    sigma_y: float = 0.0  # yield stress (laws j2, j2_thesis), Pa
    H_iso: float = 0.0  # linear isotropic hardening modulus (laws j2, j2_thesis; 0: perfectly plastic), Pa


def material_problem(law: str | None, law_params: dict[str, tuple[str, ...]], material: Material
                     ) -> tuple[str, str] | None:
    """(key, reason) of the first material value the continuum law ``law`` cannot take, else None: E <= 0, nu
    outside (-1, 1/2) (every law here is compressible: its bulk modulus E / (3 (1 - 2 nu)) is finite only for
    nu < 1/2), rho < 0, a constant of another law set (``law_params``: law -> the parameters only it reads), or
    c01 outside [0, mu/2] (Mooney-Rivlin: mu = 2 (c10 + c01) with c10 >= 0)."""
    if law is None:
        return None
    if not material.E > 0:
        return "E", f"E = {material.E} must be > 0"
    if not -1.0 < material.nu < 0.5:
        return "nu", (f"nu = {material.nu} must be in (-1, 0.5): the law {law} is compressible (its bulk modulus "
                      f"E / (3 (1 - 2 nu)) is finite only for nu < 0.5)")
    if material.rho < 0:
        return "rho", f"rho = {material.rho} must be >= 0"
    own = law_params.get(law, ())
    for other, names in law_params.items():
        for name in names:  # a law's section parameters (timoshenko's ks, kt12, kt13) are not the material's
            if other != law and name not in own and getattr(material, name, 0) != 0:
                return name, f"{name} = {getattr(material, name)} is a constant of the law {other}, not of {law}"
    if "sigma_y" in own and not material.sigma_y > 0:
        return "sigma_y", f"sigma_y = {material.sigma_y} must be > 0: the law {law} needs a yield stress"
    if "H_iso" in own and material.H_iso < 0:
        return "H_iso", f"H_iso = {material.H_iso} must be >= 0 (a softening law has no unique return)"
    if "c01" in law_params.get(law, ()):
        mu = material.E / (2 * (1 + material.nu))
        if not 0 <= material.c01 <= mu / 2:
            return "c01", (f"c01 = {material.c01} must be in [0, mu/2] = [0, {mu / 2:.6g}] (mu = E / (2 (1 + nu)) "
                           f"= 2 (c10 + c01) with c10 >= 0)")
    return None


def check_material(element: ElementType, material: Material) -> None:
    """ValueError naming the material key that the element cannot take: a law other than the element's, or a
    value its law cannot (material_problem)."""
    if material.law is not None and material.law != element.law:
        raise ValueError(f"element {element.variant}: its material law is {element.law!r}, but the material says "
                         f"{material.law!r}; build it with ElementType(..., law={material.law!r})")
    problem = material_problem(element.law, element.info.law_params, material)
    if problem:
        raise ValueError(f"element {element.variant} with law {element.law}: material {problem[1]}")


@dataclass(frozen=True)
class Section:
    """Planar cross-section. rectangle: height (in the plane of bending) x width (out of plane);
    circle: diameter; stiffnesses: the section's stiffnesses and inertias themselves, for the variants whose
    energy is written in them (cables, geometrically exact beams: their parameters EA, EI, GAs, rhoA, rhoI)."""

    shape: str
    height: float = 0.0
    width: float = 0.0
    diameter: float = 0.0
    shear_factor: float | None = None  # k_s; None: Cowper's (J. Appl. Mech. 33, 1966) for the material's nu
    torsion_constant: float | None = None  # Saint-Venant's J (m^4); None: the rectangle's series, a circle's I_p
    EA: float | None = None  # shape "stiffnesses": axial stiffness (N)
    EI: float | None = None  # bending stiffness (N m^2)
    GA: float | None = None  # shear stiffness k_s G A (N)
    rhoA: float | None = None  # mass per length (kg/m)
    rhoI: float | None = None  # rotary inertia per length (kg m)

    @property
    def area(self) -> float:
        """A = height width (rectangle), pi d^2 / 4 (circle)."""
        return self.height * self.width if self.shape == "rectangle" else np.pi * self.diameter**2 / 4

    @property
    def inertia(self) -> float:
        """Second moment of area about the out-of-plane axis."""
        if self.shape == "rectangle":
            return self.width * self.height**3 / 12
        return np.pi * self.diameter**4 / 64

    @property
    def polar_moment(self) -> float:
        """I_p = int (y^2 + z^2) dA (second_moments)."""
        return sum(self.second_moments())

    @property
    def saint_venant_constant(self) -> float:
        """Saint-Venant's torsion constant J: the given torsion_constant, else I_p for a circle and for the
        rectangle of sides t <= w the series J = t^3 w / 3 (1 - 192 t / (pi^5 w) sum_{n odd} tanh(n pi w / (2 t))
        / n^5) (Timoshenko & Goodier, Theory of Elasticity, 3rd ed. 1970, sec. 109), summed until its terms
        fall below round-off (n^-5 tanh < 1e-17 by n = 2001)."""
        if self.torsion_constant is not None:
            return self.torsion_constant
        if self.shape != "rectangle":
            return self.polar_moment
        t, w = sorted((self.height, self.width))
        n = np.arange(1, 2002, 2, dtype=float)
        series = np.sum(np.tanh(n * np.pi * w / (2 * t)) / n**5)
        return t**3 * w / 3 * (1 - 192 * t / (np.pi**5 * w) * series)

    def second_moments(self) -> tuple[float, float]:
        """(int y^2 dA, int z^2 dA): ``inertia`` (y across the height, in the plane of bending) and the same
        about the other axis (z across the width)."""
        return self.inertia, (self.height * self.width**3 / 12 if self.shape == "rectangle" else self.inertia)

    def torsion_factors(self, dim: int) -> tuple[float, float]:
        """(k_12, k_13) = (J / (2 int z^2 dA), J / (2 int y^2 dA)) of the law timoshenko: the factors on the
        twist's two shear strains that give each half of G J (symbolic/materials/timoshenko.py); (1, 1) for a
        planar element (no twist)."""
        if dim != 3:
            return 1.0, 1.0
        yy, zz = self.second_moments()
        J = self.saint_venant_constant
        return J / (2 * zz), J / (2 * yy)

    def shear_correction(self, nu: float) -> float:
        """k_s: the given shear_factor, else Cowper's 10 (1 + nu) / (12 + 11 nu) (rectangle),
        6 (1 + nu) / (7 + 6 nu) (circle)."""
        if self.shear_factor is not None:
            return self.shear_factor
        if self.shape == "rectangle":
            return 10 * (1 + nu) / (12 + 11 * nu)
        return 6 * (1 + nu) / (7 + 6 * nu)


# the keys of a section of shape "stiffnesses" and the kernel parameter each gives
SECTION_STIFFNESSES = {"EA": "EA", "EI": "EI", "GA": "GAs", "rhoA": "rhoA", "rhoI": "rhoI"}


def element_parameter(name: str, length: float, material: Material | None, section: Section, variant: str,
                      section_rule: str = "rectangle", dim: int = 3) -> float:
    """The value of a kernel parameter, by its name in the spec. H and T: the rectangle's height and width,
    or the diameter of a circle for an element that integrates over the disk (``section_rule`` "circle"). A
    section of shape "stiffnesses" gives EA, EI, GAs (its GA), rhoA and rhoI itself (the masses 0 when not
    given: a static model), and ``material`` is not read (None)."""
    if section.shape == "stiffnesses":
        if name == "L":
            return length
        key = next((k for k, param in SECTION_STIFFNESSES.items() if param == name), None)
        value = None if key is None else getattr(section, key)
        if value is None and key in ("rhoA", "rhoI"):
            value = 0.0  # a static model's masses
        if value is None:
            raise ValueError(f"element {variant}: the section of stiffnesses gives no {name!r}")
        return value
    assert material is not None, f"element {variant}: a section of {section.shape} needs the material"
    values = {
        "L": lambda: length,
        "EA": lambda: material.E * section.area,
        "EI": lambda: material.E * section.inertia,
        "rhoA": lambda: material.rho * section.area,
        "E": lambda: material.E,
        "nu": lambda: material.nu,
        "rho": lambda: material.rho,
        "c01": lambda: material.c01,
        "sigma_y": lambda: material.sigma_y,
        "H_iso": lambda: material.H_iso,
        # geometrically exact beam: shear stiffness k_s G A (k_s: Section.shear_correction, Cowper's by
        # default) and rotary inertia per length rho I
        "GAs": lambda: section.shear_correction(material.nu) * material.E / (2 * (1 + material.nu)) * section.area,
        "rhoI": lambda: material.rho * section.inertia,
        "ks": lambda: section.shear_correction(material.nu),
        "kt12": lambda: section.torsion_factors(dim)[0],  # law timoshenko
        "kt13": lambda: section.torsion_factors(dim)[1],
    }
    if name in ("H", "T"):
        if section.shape == "circle" and section_rule == "circle":
            return section.diameter
        if section.shape != "rectangle":
            raise ValueError(f"element {variant} needs a rectangular section (height and width), "
                             f"got {section.shape!r}")
        return section.height if name == "H" else section.width
    if name not in values:
        raise KeyError(f"element {variant}: no rule for the parameter {name!r}")
    return values[name]()


@dataclass
class Mesh:
    """Elements of one type on shared nodes: reference nodal vectors, connectivity and per-element parameters."""

    element: ElementType
    nodes: np.ndarray  # (n_nodes, n_node_vectors, n_components): reference nodal vectors
    connectivity: np.ndarray  # (n_el, nodes per element)
    params: np.ndarray  # (n_el, n_params)

    @classmethod
    def empty(cls, element: ElementType) -> Mesh:
        """No nodes and no elements: a model of rigid bodies only."""
        nv = len(element.node_vectors)
        return cls(element, np.zeros((0, nv, element.n_components)), np.zeros((0, element.n_nodes), dtype=np.int64),
                   np.zeros((0, len(element.params))))

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.nodes)

    @property
    def n_elements(self) -> int:
        """Number of elements."""
        return len(self.connectivity)

    @property
    def end_node(self) -> int:
        """The last node of the last element (the tip of a line mesh; n_el for 2-node, 2 n_el for 3-node)."""
        return int(self.connectivity[-1, -1]) if self.n_elements else self.n_nodes - 1

    @property
    def n_dof(self) -> int:
        """Coordinates of the mesh: nodes x nodal vectors x components."""
        return self.nodes.size

    @property
    def e_ref(self) -> np.ndarray:
        """Reference coordinates (a copy), node-major."""
        return self.nodes.reshape(-1).copy()

    def dof(self, node: int, vector: str, component: int) -> int:
        """The global DOF of ``component`` of nodal vector ``vector`` at ``node``."""
        nv, dim = self.nodes.shape[1:]
        return (node * nv + self.element.vector_index(vector)) * dim + component

    def dof_name(self, dof: int) -> tuple[int, str]:
        """(node, "vector.component") of a global DOF of the mesh, e.g. (0, "r_x.y"): the inverse of ``dof``."""
        nv, dim = self.nodes.shape[1:]
        node, rest = divmod(int(dof), nv * dim)
        v, i = divmod(rest, dim)
        return node, f"{self.element.node_vectors[v]}.{self.element.components[i]}"

    @property
    def dofs(self) -> np.ndarray:
        """(n_el, n_dof per element) global DOFs, node-major as in the element's coordinate vector."""
        per_node = self.nodes.shape[1] * self.nodes.shape[2]
        local = np.arange(per_node)
        return np.ascontiguousarray(
            (self.connectivity[:, :, None] * per_node + local[None, None, :]).reshape(
                self.n_elements, self.connectivity.shape[1] * per_node),
            dtype=np.int32)

    def element_mass(self) -> np.ndarray:
        """(n_el, n_dof, n_dof) element mass matrices: the element's closed form (ElementType.element_mass)."""
        return self.element.element_mass(self.params)

    def element_gravity(self) -> np.ndarray:
        """(n_el, n_vectors): rho int S_a dV per element, the element's closed form (ElementType.gravity)."""
        return self.element.gravity(self.params)

    def node_values(self, e: np.ndarray) -> np.ndarray:
        """(n_nodes, n_node_vectors, dim) view of a global coordinate vector."""
        return e.reshape(self.nodes.shape)

    def scales(self, elements: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(sizes (n_el, n_directions), s (n_el, n_vectors)) of the ``elements`` (default all): each element's
        size parameters along its directions and s_a = prod(size^order_a), with which S_a = s_a N_a."""
        el = self.element
        rows = slice(None) if elements is None else np.asarray(elements)
        size = self.params[rows][:, [el.params.index(s) for s in el.info.sizes]]
        return size, np.prod(size[:, None, :] ** np.array(el.info.vector_orders())[None], axis=2)

    def interpolate(self, e: np.ndarray, points: np.ndarray, multi: tuple[int, ...] | None = None,
                    elements: np.ndarray | None = None) -> np.ndarray:
        """(n_el, n_points, n_components): the physical derivative d^multi r / dx^multi (default r itself) at the
        parametric ``points`` (n, n_directions) of the ``elements`` (default all), sum_a d^multi N_a s_a e_a /
        prod(size^multi), as the kernels."""
        el = self.element
        multi = tuple(multi) if multi is not None else (0,) * len(el.info.directions)
        rows = np.arange(self.n_elements) if elements is None else np.asarray(elements)
        size, s = self.scales(rows)
        e_el = np.asarray(e, float)[self.dofs[rows]].reshape(len(rows), el.n_vectors, el.n_components)
        points = np.ascontiguousarray(points, float)
        N = _basis(el, points.tobytes(), points.shape[1], multi)  # (n_points, n_vectors)
        return np.einsum("pa,ea,eai->epi", N, s, e_el) / np.prod(size ** np.array(multi), axis=1)[:, None, None]


@lru_cache(maxsize=64)
def _basis(el: ElementType, points: bytes, n_directions: int, multi: tuple[int, ...]) -> np.ndarray:
    """The element's basis derivatives at the points (their float64 bytes): the same for every frame of a run."""
    return el.basis_derivatives(np.frombuffer(points).reshape(-1, n_directions), multi)


def _frame_vectors(element: ElementType, position, tangent, up) -> np.ndarray:
    """r, r_x = t; planar: r_y = t turned +90 degrees; spatial: r_z along ``up`` made normal to t, r_y = r_z x t."""
    if element.dim == 2:
        normal = np.array([-tangent[1], tangent[0]])
        known = {"r": position, "r_x": tangent, "r_y": normal}
    else:
        z = np.asarray(up, float) - np.dot(up, tangent) * tangent
        if np.linalg.norm(z) < 1e-12:
            raise ValueError("mesh: the 'up' direction is parallel to the beam axis; give another one")
        z /= np.linalg.norm(z)
        known = {"r": position, "r_x": tangent, "r_y": np.cross(z, tangent), "r_z": z}
    missing = [v for v in element.node_vectors if v not in known]
    if missing:
        raise ValueError(f"element {element.variant}: no reference rule for nodal vectors {missing}")
    extra = list(element.components)[element.dim:]  # non-spatial ones, e.g. a rotation angle
    if not extra:
        return np.array([known[v] for v in element.node_vectors])
    if extra != ["theta"] or element.dim != 2 or element.node_vectors != ["r"]:
        raise ValueError(f"element {element.variant}: no reference rule for components {extra}")
    return np.array([[*position, np.arctan2(tangent[1], tangent[0])]])  # theta: the tangent's angle


def section_rule(params, dim: int, section: Section) -> str:
    """The element's rule across the section for this cross-section: "circle" (the disk rule, with mass and
    gravity over the disk) for a circle on a spatial continuum element (parameters H and T), else
    "rectangle" (the Gauss grid over the square; a cable's section enters through its parameters alone)."""
    return "circle" if section.shape == "circle" and {"H", "T"} <= set(params) and dim == 3 else "rectangle"


def element_parameters(variant: str, params, lengths, material: Material | None, section: Section,
                       rule: str, dim: int = 3) -> np.ndarray:
    """(n_el, n_params): every element's kernel parameters, by name (element_parameter), one row per length."""
    return np.ascontiguousarray([[element_parameter(n, L, material, section, variant, rule, dim) for n in params]
                                 for L in lengths], dtype=float)


@dataclass(frozen=True)
class BeamLine:
    """Where the nodes of a line mesh go: every node's position and unit tangent in order (n_el + 1 of them
    for 2-node elements; 2 n_el + 1 for 3-node ones, node 2k + 1 the mid node of element k), each element's
    length, and the direction of r_z for spatial elements (one ``up`` for all, or one per node)."""

    positions: np.ndarray
    tangents: np.ndarray
    lengths: np.ndarray
    up: tuple[float, ...] = (0.0, 0.0, 1.0)
    binormals: np.ndarray | None = None  # spatial: r_z at every node (a curve's frame), instead of ``up``

    @property
    def n_elements(self) -> int:
        """Number of elements along the line."""
        return len(self.lengths)


def line_mesh(element: ElementType, line: BeamLine, material: Material | None, section: Section) -> Mesh:
    """The mesh of ``element`` along ``line``. The element's section rule must be the one of ``section``
    (section_rule): build the element with ``ElementType(..., section=...)``. ``material`` None: the section
    gives the stiffnesses (shape "stiffnesses")."""
    per, n_el = element.n_nodes - 1, line.n_elements  # nodes added per element
    if per not in (1, 2):
        raise ValueError(f"element {element.variant}: line builders handle 2- and 3-node elements")
    if line.positions.shape[1] != element.dim:
        raise ValueError(f"element {element.variant} is {element.dim}D; the geometry has {line.positions.shape[1]} "
                         f"coordinates")
    if len(line.positions) != per * n_el + 1:
        raise ValueError(f"line mesh: {len(line.positions)} node positions for {n_el} {element.n_nodes}-node "
                         f"elements")
    if material is not None:
        check_material(element, material)
    elif section.shape != "stiffnesses":
        raise ValueError(f"element {element.variant}: a section of {section.shape} needs the material")
    rule = section_rule(element.params, element.dim, section)
    if element.section != rule:
        raise ValueError(f"element {element.variant}: its section rule is {element.section!r}, but a "
                         f"{section.shape} section needs {rule!r}; build it with ElementType(..., section={rule!r})")
    ups = [line.up] * len(line.positions) if line.binormals is None else line.binormals
    nodes = np.array([_frame_vectors(element, p, t, u) for p, t, u in zip(line.positions, line.tangents, ups)])
    for i in range(element.dim, nodes.shape[2]):  # angles continuous along the line (arcs past +-pi)
        nodes[:, :, i] = np.unwrap(nodes[:, :, i], axis=0)
    conn = per * np.arange(n_el)[:, None] + np.arange(per + 1)[None, :]
    params = element_parameters(element.variant, element.params, line.lengths, material, section, rule, element.dim)
    return Mesh(element, nodes, conn, params)


def _line_stations(n_nodes: int, n_el: int) -> np.ndarray:
    """Parameters s in [0, 1] of the nodes along a line of n_el equal elements (mid nodes at element midpoints)."""
    return np.linspace(0.0, 1.0, (n_nodes - 1) * n_el + 1)


def straight_stations(n_nodes: int, start, end, n_el: int, up=(0.0, 0.0, 1.0)) -> BeamLine:
    """n_el equal elements of n_nodes nodes from start to end (2 or 3 coordinates)."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(end - start))
    if n_el < 1 or length <= 0:
        raise ValueError(f"straight line needs n_el >= 1 and distinct end points (got {n_el}, L = {length})")
    t = (end - start) / length
    s = _line_stations(n_nodes, n_el)
    return BeamLine(start + s[:, None] * (end - start), np.array([t] * len(s)), np.full(n_el, length / n_el),
                    tuple(float(u) for u in up))


def placement(axes, what: str) -> np.ndarray:
    """The rotation R whose columns are the local x, y, z axes of a geometry (None: the identity); a ValueError
    naming ``what`` unless R is a proper rotation."""
    R = np.eye(3) if axes is None else np.asarray(axes, float)
    if R.shape != (3, 3) or not np.allclose(R.T @ R, np.eye(3), atol=1e-12) or np.linalg.det(R) < 0:
        raise ValueError(f"{what} placement: axes must be a proper rotation (3 x 3, orthonormal, det +1), got {R}")
    return R


def arc_stations(n_nodes: int, dim: int, center, radius: float, start_angle: float, end_angle: float,
                 n_el: int, axes=None) -> BeamLine:
    """n_el equal elements of n_nodes nodes along the arc r(phi) = center + radius (cos phi, sin phi), phi from
    start_angle to end_angle (radians; counter-clockwise if end > start). Spatial (dim 3): in the plane of the
    local x and y axes (the columns of ``axes``, default the global ones) through ``center`` (3 coordinates, or
    2 with z = 0), phi from local x towards local y, r_z along local z (the plane's normal)."""
    if n_el < 1 or radius <= 0 or end_angle == start_angle:
        raise ValueError("circular arc needs n_el >= 1, radius > 0 and distinct angles")
    center = np.asarray(center, float)
    if center.shape not in ((dim,), (2,)):
        raise ValueError(f"circular arc: a {dim}D centre needs {dim} coordinates, got {center.tolist()}")
    if dim == 2 and axes is not None:
        raise ValueError("circular arc: a planar arc lies in the x-y plane (no axes)")
    phi = start_angle + (end_angle - start_angle) * _line_stations(n_nodes, n_el)
    sign = 1.0 if end_angle > start_angle else -1.0
    pos = radius * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    tan = sign * np.stack([-np.sin(phi), np.cos(phi)], axis=1)
    lengths = np.full(n_el, radius * abs(end_angle - start_angle) / n_el)
    if dim == 2:
        return BeamLine(center + pos, tan, lengths)
    R = placement(axes, "circular arc")
    pos, tan = np.pad(pos, ((0, 0), (0, 1))) @ R.T, np.pad(tan, ((0, 0), (0, 1))) @ R.T
    return BeamLine(np.pad(center, (0, 3 - len(center))) + pos, tan, lengths, tuple(float(u) for u in R[:, 2]))


def helix_stations(n_nodes: int, center, radius: float, pitch: float, turns: float, n_el: int,
                   axes=None) -> BeamLine:
    """n_el equal elements of n_nodes nodes along the helix r(phi) = center + A (R cos phi, R sin phi,
    pitch phi / (2 pi)), phi from 0 to 2 pi turns (A: the columns of ``axes``, default the identity; pitch < 0:
    a left-handed coil). The speed |dr/dphi| = c = sqrt(R^2 + (pitch / 2 pi)^2) is constant, so equal steps in
    phi are equal arc lengths (2 pi turns c in all). The frame is Frenet's: r_x the unit tangent t, r_y the
    principal normal n = -(cos phi, sin phi, 0) (towards the axis), r_z the binormal b = t x n."""
    if n_el < 1 or not radius > 0 or pitch == 0 or not turns > 0:
        raise ValueError(f"helix needs n_el >= 1, radius > 0, pitch != 0 and turns > 0 (got {n_el}, {radius}, "
                         f"{pitch}, {turns})")
    R, center = placement(axes, "helix"), np.asarray(center, float)
    if center.shape != (3,):
        raise ValueError(f"helix: the centre needs 3 coordinates, got {center.tolist()}")
    a = pitch / (2 * np.pi)
    c = np.hypot(radius, a)
    phi = 2 * np.pi * turns * _line_stations(n_nodes, n_el)
    cos, sin, one = np.cos(phi), np.sin(phi), np.ones_like(phi)
    pos = np.stack([radius * cos, radius * sin, a * phi], axis=1)
    tan = np.stack([-radius * sin, radius * cos, a * one], axis=1) / c
    binormal = np.stack([a * sin, -a * cos, radius * one], axis=1) / c  # t x n with n = -(cos, sin, 0)
    return BeamLine(center + pos @ R.T, tan @ R.T, np.full(n_el, 2 * np.pi * turns * c / n_el),
                    binormals=binormal @ R.T)


def straight_line(element: ElementType, start, end, n_el: int, material: Material, section: Section,
                  up=(0.0, 0.0, 1.0)) -> Mesh:
    """n_el equal elements from start to end (2 or 3 coordinates, as the element); ``up``: spatial elements'
    r_z direction (made normal to the axis)."""
    return line_mesh(element, straight_stations(element.n_nodes, start, end, n_el, up), material, section)


def circular_arc(element: ElementType, center, radius: float, start_angle: float, end_angle: float, n_el: int,
                 material: Material, section: Section, axes=None) -> Mesh:
    """n_el equal elements along the arc r(phi) = center + radius (cos phi, sin phi), phi from start_angle
    to end_angle (radians; counter-clockwise if end > start). x runs along the arc length. Spatial elements
    get the arc in the plane of the local x and y ``axes`` (default: z = 0), with r_z along local z
    (arc_stations)."""
    return line_mesh(element, arc_stations(element.n_nodes, element.dim, center, radius, start_angle, end_angle,
                                           n_el, axes), material, section)


def helix(element: ElementType, center, radius: float, pitch: float, turns: float, n_el: int, material: Material,
          section: Section, axes=None) -> Mesh:
    """n_el equal elements along a helix about the local z axis (helix_stations: x the arc length, the Frenet
    frame for r_y and r_z)."""
    if element.dim != 3:
        raise ValueError(f"element {element.variant} is {element.dim}D; a helix is spatial")
    return line_mesh(element, helix_stations(element.n_nodes, center, radius, pitch, turns, n_el, axes), material,
                     section)


# ---- supports of a line mesh's node ---------------------------------------------------------------------------
LINE_SUPPORTS = ("clamp", "pin", "simple")


def node_tangent(info: VariantInfo, vectors: np.ndarray) -> np.ndarray:
    """The unit tangent of the beam line at a node, read back from its reference nodal vectors (``vectors``:
    n_node_vectors x n_components, as ``_frame_vectors`` placed them): r_x; without r_x the angle theta of a
    geometrically exact beam, the fibre r_y turned -90 degrees (planar) or r_y x r_z (spatial)."""
    names = info.vector_names
    if "r_x" in names:
        t = vectors[names.index("r_x"), :info.dim]
    elif "theta" in info.components:
        theta = vectors[0, info.components.index("theta")]
        t = np.array([np.cos(theta), np.sin(theta)])
    elif info.dim == 2:
        ry = vectors[names.index("r_y"), :2]
        t = np.array([ry[1], -ry[0]])
    else:
        t = np.cross(vectors[names.index("r_y"), :3], vectors[names.index("r_z"), :3])
    return np.asarray(t, float) / np.linalg.norm(t)


def frame_along_x(info: VariantInfo) -> np.ndarray:
    """The reference nodal vectors of a node on a beam line along global x (r = 0, r_x = e_x, r_y = e_y,
    r_z = e_z, theta = 0): what the docs' table of the supports is computed at."""
    return np.array([[float(v == f"r_{c}") for c in info.components] for v in info.vector_names])


def _along_axis(vector: np.ndarray) -> int | None:
    """The global axis a unit vector lies along (to 1e-12), or None."""
    k = int(np.argmax(np.abs(vector)))
    return k if abs(abs(vector[k]) - 1.0) <= 1e-12 else None


def support_coordinates(info: VariantInfo, vectors: np.ndarray, kind: str) -> list[tuple[str, int]]:
    """The (nodal vector, component) pairs a support of ``kind`` holds at a line mesh's node.

    ``info``: the variant, ``vectors``: the node's reference nodal vectors. One rule for every line variant, read
    from its nodal-vector layout (r: order 0; the axial gradient r_x: order 1 along the line's direction x; the
    fibres r_y, r_z: order 1 across it):

    clamp   built into a rigid wall: every component of r (with a rotation angle such as geb2d's theta) and of the
            fibres r_y, r_z (the cross-section neither turns nor contracts at the wall, as a bonded face of a
            solid: u = 0 over the section), and of r_x all but its axial component: the direction of the beam
            line is held, its stretch (the axial strain at the wall) stays free. Where the line is not along a
            global axis, r_x is held entirely (a coordinate cannot hold its direction alone).
    pin     a hinge (planar) or a ball joint (spatial): the spatial components of r; gradients and angles free.
    simple  a roller: the components of r normal to the beam line (which must lie along a global axis), free
            to slide along it and to turn; spatial elements with two fibres (r_y, r_z) also hold the twist, r_y's
            component along r_z (a fork support: otherwise a beam on pins and rollers turns freely about its axis).

    ValueError for an unknown kind, or a simple support where the line (or, spatial, r_z) is off the axes."""
    if kind not in LINE_SUPPORTS:
        raise ValueError(f"unknown support kind {kind!r}; known: {list(LINE_SUPPORTS)}")
    layout = info.node_vectors  # (name, derivative multi-index) per nodal vector
    position = next(v for v, m in layout if not any(m))
    axial = next((v for v, m in layout if tuple(m) == (1,) + (0,) * (len(m) - 1)), None)
    fibres = [v for v, m in layout if sum(m) == 1 and m[0] == 0]
    t = node_tangent(info, vectors)
    axis = _along_axis(t)
    if kind == "clamp":
        return [(v, i) for v, _ in layout for i in range(info.n_components) if not (v == axial and i == axis)]
    if kind == "pin":
        return [(position, i) for i in range(info.dim)]
    if axis is None:
        raise ValueError(f"a simple support (roller) holds the components of r normal to the beam line, which "
                         f"must lie along a global axis; here it runs along {np.round(t, 6).tolist()}: hold "
                         f"coordinates instead")
    held = [(position, i) for i in range(info.dim) if i != axis]
    if info.dim == 3 and len(fibres) == 2:
        second = vectors[info.vector_names.index(fibres[1]), :3]
        across = _along_axis(second / np.linalg.norm(second))
        if across is None:
            raise ValueError(f"a simple support of {info.name} holds the twist as {fibres[0]}'s component along "
                             f"{fibres[1]}, which must lie along a global axis; here {fibres[1]} = "
                             f"{np.round(second, 6).tolist()}: hold coordinates instead")
        held.append((fibres[0], across))
    return held


def support_dofs(mesh: Mesh, node: int, kind: str) -> list[int]:
    """The global DOFs a support of ``kind`` (support_coordinates) holds at ``node`` of a line mesh (negative:
    from the end)."""
    k = node % mesh.n_nodes
    return [mesh.dof(k, v, i) for v, i in support_coordinates(mesh.element.info, mesh.nodes[k], kind)]
