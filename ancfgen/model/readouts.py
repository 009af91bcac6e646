"""Sensors of a beam that are not linear in the coordinates: the section forces and moments at a node or a
station, and the strain or stress at a material point (``[[sensor]] quantity = "section" | "strain" |
"stress"``). With ancfgen.model.rotation.NodeRotation they are the *readouts*: ``components`` (the names of
the values), ``rate_components`` (of the rates; none here), ``__call__(q, t)`` the values at the global
coordinates q and time t.

Section forces are the force n and the moment m that the part beyond the section (larger s) exerts on the part
before it, about the centre line's point r_c there. Two readouts (docs/studies/section_forces.md compares
them on every line variant):

- at a node (``NodeSectionForces``, `node = k`, any line variant): from the generalized forces of the element
  that ends at the node (node 0: of the one that starts there, with the sign turned), f = Q_int - F_dist at the
  node's coordinates, F_dist the element's share of the distributed loads (gravity, line loads:
  LoadSet.element_share); in a dynamic run plus its inertia, M_el qdd (the consistent mass matrix).
  n = f_r, and m = sum_a a x f_a over the node's gradient vectors a (the moment conjugate to a rigid virtual
  rotation of the node, da = dtheta x a; the geometrically exact beams' f_theta).
  This is the equilibrium of the element -- the force through the node, exact to round-off whatever the
  element's stress field; the node's own point loads count beyond it (a spatial nodal moment's generalized
  forces carry exactly M as this m, on any frame of gradients: ancfgen.symbolic.loads).
- at a station (``SectionForces``, `at = [s]`, the variants with a stress recovery): s the distance along the
  reference centre line from node 0 (the element lengths L summed; arc lengths on arcs and helices), s in
  [0, sum L]; on the boundary of two elements the mean of the two. Continuum variants (beam2d_full,
  beam2d_linear, beam3243, beam3333): the stress resultants of the reference cross-section,
  n = int P N dA0 and m = int (r - r_c) x P N dA0, P = F S the first Piola-Kirchhoff stress of the recovery
  (ancfgen.model.recovery: each energy term's own stress, whatever the law), N dA0 = (rbar_y x rbar_z) dy dz in
  space, t (rbar_y,y, -rbar_y,x) dy in the plane (t the out-of-plane thickness) -- sampled as the kernels
  sample it: each term at its own Gauss stations along x, integrated over the section by its own rule there
  (a term with one point across, such as the law timoshenko's `section` or beam2d_linear's transverse term,
  on the centre line), and interpolated along x through its stations (Lagrange). Where the rule along x is
  reduced (beam3333) these are the superconvergent values; where the element's field itself is poor (the
  fully parameterized beams' shear force next to a clamp) the readout shows it. Elastic-line variants
  (cable2d, cable3d): N = EA eps and M = EI kappa as their kernels define them (kappa signed in the plane,
  the change of |curvature| in space).

Components, in the current section frame d_i = Lambda e_i (e_i: the reference beam frame, tangent, section
normal and, in space, t x n; Lambda: the node's rotation, ancfgen.model.rotation, or at a station the
rotation of the polar decomposition of F on the centre line): planar N = n.d_1 (tension positive),
Q = n.d_2, M = m_z (counter-clockwise); spatial N, Q_y, Q_z = n.d_i and M_t, M_y, M_z = m.d_i. A spatial
cable has no section frame: N = n.t, Q = |n - N t| and M = |m| at a node; N and M at a station.

Points (``PointStress``, `at = [s, y(, z)]`, quantity "strain" or "stress"; y, z lengths along the
reference section axes from the centre line):

- continuum: the Green strain in the reference beam frame, R^T E R (E_11 axial, E_12 the shear of x and y,
  ...), the element's strain field at the point; and the Cauchy stress in the frame that turns with the
  material at the point, Lambda_p^T sigma Lambda_p with Lambda_p = R_F R (R_F the rotation of F = R_F U
  there): S_11 the axial stress along the deformed fibre -- each term's second Piola-Kirchhoff stress sampled
  as for the section forces (at the centre line for a term with one point across), pushed forward with the
  point's F;
- planar cables: the fibre's axial strain eps - y kappa and stress E (eps - y kappa).

Path-dependent laws keep their stresses as the state at their integration points: stations and points are
refused for them, nodes are read.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Mesh
from ancfgen.model.recovery import LINE, ContinuumPoints, LinePoints, recover, recovery_kind
from ancfgen.model.rotation import nearest_rotation, node_rotation

READOUT_QUANTITIES = ("section", "strain", "stress")
# the components of a symmetric tensor reported, by dimension: the diagonal, then the upper off-diagonal
TENSOR_PAIRS = {2: ((0, 0), (1, 1), (0, 1)), 3: ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))}


class Readout(Protocol):
    """A sensor whose value is a function of the coordinates (module docstring)."""

    @property
    def components(self) -> tuple[str, ...]:
        """The names of the values."""
        ...

    @property
    def rate_components(self) -> tuple[str, ...]:
        """The names of the rates (none: the readout has no rate)."""
        ...

    def __call__(self, q: np.ndarray, t: float = 0.0, qdd: np.ndarray | None = None) -> np.ndarray:
        """The values at the global coordinates q, the time t and the accelerations qdd (None: at rest)."""
        ...

    def rate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The rates at the coordinates q and velocities v."""
        ...


def stations(mesh: Mesh, s: float) -> list[tuple[int, float]]:
    """The (element, x / L) pairs of the station s: one inside an element, two on a boundary between two
    (a ValueError outside [0, sum L])."""
    lengths = mesh.scales()[0][:, 0]
    ends = np.concatenate([[0.0], np.cumsum(lengths)])
    tol = 1e-12 * ends[-1]
    if not -tol <= s <= ends[-1] + tol:
        raise ValueError(f"station s = {s:g} is outside the beam line: s in [0, {ends[-1]:.6g}]")
    out = []
    for k in range(mesh.n_elements):
        if ends[k] - tol <= s <= ends[k + 1] + tol:
            out.append((k, float(np.clip((s - ends[k]) / lengths[k], 0.0, 1.0))))
    return out[:2]


def _components(dim: int, quantity: str, kind: str) -> tuple[str, ...]:
    if kind == LINE:
        return {"section": ("N", "M"), "strain": ("eps_xx",), "stress": ("sigma_xx",)}[quantity]
    if quantity == "section":
        return ("N", "Q", "M") if dim == 2 else ("N", "Q_y", "Q_z", "M_t", "M_y", "M_z")
    letter = "E" if quantity == "strain" else "S"
    return tuple(f"{letter}_{i + 1}{j + 1}" for i, j in TENSOR_PAIRS[dim])


def _tensor_components(T: np.ndarray) -> np.ndarray:
    return np.array([T[i, j] for i, j in TENSOR_PAIRS[T.shape[0]]])


class Unrated:
    """A readout without rates: its value alone is written."""

    @property
    def rate_components(self) -> tuple[str, ...]:
        """None: the value alone is written."""
        return ()

    def rate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """No rates (rate_components)."""
        return np.zeros(0)


class NodeSectionForces(Unrated):
    """The section forces and moments at ``node`` of a line mesh from the elements' generalized forces (module
    docstring): f = Q_int - F_distributed + M_el qdd of the element that ends at the node, at the node's
    coordinates (node 0: minus that of the element that starts there)."""

    def __init__(self, assembly: Assembly, loads: LoadSet, node: int, after: bool = False):
        """The element on the node's side (``after``: the one that starts at the node, as at node 0) and the
        node's place in it; a ValueError for a mid node. The two sides differ by the node's own loads."""
        mesh = assembly.mesh
        conn = mesh.connectivity
        ends, starts = np.flatnonzero(conn[:, -1] == node), np.flatnonzero(conn[:, 0] == node)
        if not len(ends) and not len(starts):
            raise ValueError(f"node {node} is an element's mid node; section forces are read at element ends")
        if len(ends) and not (after and len(starts)):
            k, place, self.sign = int(ends[0]), conn.shape[1] - 1, 1.0
        else:
            k, place, self.sign = int(starts[0]), 0, -1.0
        self.assembly, self.loads, self.node, self.element = assembly, loads, node, k
        el = mesh.element
        per_node = len(el.node_vectors) * el.n_components
        self.block = slice(place * per_node, (place + 1) * per_node)
        self.mass = el.element_mass(mesh.params[k:k + 1])[0]  # the element's consistent mass matrix
        self.rotation = node_rotation(mesh, node)
        self.frame = self.rotation.reference_frame()

    @property
    def components(self) -> tuple[str, ...]:
        """N, Q, M (planar, and a spatial cable's magnitudes); N, Q_y, Q_z, M_t, M_y, M_z (spatial)."""
        spatial = self.assembly.element.dim == 3 and self.rotation.kind != "tangent"
        return ("N", "Q_y", "Q_z", "M_t", "M_y", "M_z") if spatial else ("N", "Q", "M")

    def __call__(self, q: np.ndarray, t: float = 0.0, qdd: np.ndarray | None = None) -> np.ndarray:
        """The components at the global coordinates q, the time t (of the distributed loads' factors) and the
        accelerations qdd (None: at rest)."""
        asm, k = self.assembly, self.element
        el, dim = asm.element, asm.element.dim
        nd = asm.dofs.shape[1]
        Q = np.zeros(nd)
        el.evaluate(asm.dofs[k:k + 1], np.asarray(q, float), asm.mesh.params[k:k + 1],
                    tuple(p[k:k + 1] for p in asm.pp), np.arange(nd, dtype=np.int32)[None], Q)
        Q -= self.loads.element_share(k, t)
        if qdd is not None:  # the element's inertia: M_el qdd_el
            Q += self.mass @ np.asarray(qdd, float)[asm.dofs[k]]
        f = self.sign * Q[self.block].reshape(len(el.node_vectors), el.n_components)
        values = np.asarray(q, float)[asm.mesh.dofs[k, self.block]].reshape(f.shape)
        n = f[0, :dim]
        theta = el.rotation_component
        if theta is not None:  # the moment is the force on the angle
            m = f[0, theta]
        elif dim == 2:
            m = float(np.sum(values[1:, 0] * f[1:, 1] - values[1:, 1] * f[1:, 0]))
        else:
            m = np.cross(values[1:], f[1:]).sum(axis=0)
        if self.rotation.kind == "tangent":  # a spatial cable: no section frame, no torsion
            t = values[1] / np.linalg.norm(values[1])
            return np.array([n @ t, np.linalg.norm(n - (n @ t) * t), np.linalg.norm(m)])
        d = self.rotation.matrix(q) @ self.frame
        return np.concatenate([d.T @ n, np.atleast_1d(m) if dim == 2 else d.T @ m])


@dataclass(frozen=True)
class TermStation:
    """One station along x of an energy term's quadrature: x / L, and the term's points across the section
    there (section coordinates (m, n_directions - 1), their weights: the parametric area they share)."""

    term: str
    x: float
    section: np.ndarray
    weights: np.ndarray


def term_stations(mesh: Mesh) -> list[list[TermStation]]:
    """Per energy term of the element, its stations along x (in the order of x), as the kernels sample it."""
    out = []
    for term in mesh.element.terms:
        points, weights = term.points, term.weights  # weights sum to the section's parametric area (x: [0, 1])
        xs = np.unique(np.round(points[:, 0], 14))
        stations = []
        for x in xs:
            at = np.abs(points[:, 0] - x) < 1e-13
            stations.append(TermStation(term.name, float(x), points[at, 1:],
                                        weights[at] * (float(np.sum(weights)) / np.sum(weights[at]))))
        out.append(stations)
    return out


def _lagrange(stations: np.ndarray, x: float) -> np.ndarray:
    """The weights of the Lagrange interpolation through ``stations`` at x (degree len(stations) - 1)."""
    return np.array([np.prod([(x - b) / (a - b) for b in stations if b != a]) for a in stations])


@dataclass(frozen=True)
class StationReadout(Unrated):
    """A readout at station ``s`` of a line mesh: the mean of its value in the elements the station is in. A
    continuum stress is sampled as the kernels sample it (module docstring): ``_sampled``."""

    mesh: Mesh
    s: float

    @property
    def kind(self) -> str:
        """The variant's recovery (ancfgen.model.recovery.recovery_kind): CONTINUUM or LINE."""
        return recovery_kind(self.mesh.element.info)

    @cached_property
    def _elements(self) -> list[tuple[int, float]]:
        """(element, x / L) of the station (stations)."""
        return stations(self.mesh, self.s)

    @cached_property
    def _term_stations(self) -> list[list[TermStation]]:
        """The element's term stations (term_stations)."""
        return term_stations(self.mesh)

    def __call__(self, q: np.ndarray, t: float = 0.0, qdd: np.ndarray | None = None) -> np.ndarray:
        """The values at the global coordinates q (t, qdd: unused, the readouts' signature)."""
        return np.mean([self._at(q, k, x) for k, x in self._elements], axis=0)

    def _at(self, q: np.ndarray, k: int, x: float) -> np.ndarray:
        raise NotImplementedError

    def _sampled(self, value: Callable[[TermStation], np.ndarray], x: float) -> np.ndarray:
        """sum over the energy terms: the Lagrange interpolation at x of ``value(station)`` (linear in the
        term's stress) through the term's stations along x."""
        total = np.zeros(len(self.components))
        for stations in self._term_stations:
            weights = _lagrange(np.array([st.x for st in stations]), x)
            total += sum(w * value(st) for w, st in zip(weights, stations))
        return total

    @property
    def components(self) -> tuple[str, ...]:
        """The names of the values (the subclass's)."""
        raise NotImplementedError


@dataclass(frozen=True)
class SectionForces(StationReadout):
    """The section forces and moments at station ``s`` of a line mesh (module docstring)."""

    @property
    def components(self) -> tuple[str, ...]:
        """N, Q, M (planar), N, Q_y, Q_z, M_t, M_y, M_z (spatial); a cable's N, M."""
        return _components(self.mesh.element.dim, "section", self.kind)

    def _at(self, q: np.ndarray, k: int, x: float) -> np.ndarray:
        if self.kind == LINE:
            line = recover(self.mesh, q, k, [[x]])
            assert isinstance(line, LinePoints)
            return np.array([line.N[0], line.M[0]])
        return self._sampled(lambda station: self._resultants(q, k, station), x)

    def _resultants(self, q: np.ndarray, k: int, station: TermStation) -> np.ndarray:
        """The section-frame components of the stress of one term integrated over the section by the term's
        rule at one of its stations."""
        mesh = self.mesh
        yz, w = station.section, station.weights
        xi = np.concatenate([np.full((len(yz) + 1, 1), station.x), np.vstack([np.zeros(yz.shape[1]), yz])], axis=1)
        pts = recover(mesh, q, k, xi, terms={station.term})
        assert isinstance(pts, ContinuumPoints)
        sizes = mesh.scales(np.array([k]))[0][0]
        G0 = pts.G0[1:]
        if mesh.element.dim == 2:
            area = np.stack([G0[:, 1, 1], -G0[:, 0, 1]], axis=1) * (pts.thickness * sizes[1])
        else:
            area = np.cross(G0[:, :, 1], G0[:, :, 2]) * (pts.thickness * sizes[1] * sizes[2])
        traction = np.einsum("nij,njk,nk->ni", pts.F[1:], pts.S[1:], area) * w[:, None]  # P N dA0, P = F S
        arm = pts.r[1:] - pts.r[0]
        n = traction.sum(axis=0)
        frame = nearest_rotation(pts.F[0]) @ pts.frame[0]
        if mesh.element.dim == 2:
            m = np.sum(arm[:, 0] * traction[:, 1] - arm[:, 1] * traction[:, 0])
            return np.array([*(frame.T @ n), m])
        m = np.cross(arm, traction).sum(axis=0)
        return np.concatenate([frame.T @ n, frame.T @ m])


@dataclass(frozen=True)
class PointStress(StationReadout):
    """The strain (``quantity`` "strain") or stress ("stress") at station ``s`` and section point ``yz``
    (lengths) of a line mesh (module docstring); ``youngs_modulus`` for a cable's fibre stress."""

    yz: tuple[float, ...] = ()
    quantity: str = "stress"
    youngs_modulus: float | None = None

    @property
    def components(self) -> tuple[str, ...]:
        """The tensor's components in the frame (E_11, E_22, E_12, ... or S_11, ...); a cable's eps_xx or
        sigma_xx."""
        return _components(self.mesh.element.dim, self.quantity, self.kind)

    def _at(self, q: np.ndarray, k: int, x: float) -> np.ndarray:
        mesh = self.mesh
        if self.kind == LINE:
            line = recover(mesh, q, k, [[x]], fibre=[list(self.yz)], youngs_modulus=self.youngs_modulus)
            assert isinstance(line, LinePoints) and line.fibre is not None
            if self.quantity == "strain":
                return np.array([line.eps[0] - line.fibre[0, 0] * line.kappa[0]])
            if line.sigma_xx is None:
                raise ValueError("a cable's fibre stress needs Young's modulus (the scene's [material])")
            return np.array([line.sigma_xx[0]])
        if self.quantity == "strain":  # the element's strain field at the point
            pts = self._point(q, k, x)
            return _tensor_components(pts.local(pts.E)[0])
        return self._sampled(lambda station: self._cauchy(q, k, station), x)

    def _point(self, q: np.ndarray, k: int, x: float, terms: Collection[str] | None = None,
               centre: bool = False) -> ContinuumPoints:
        """The recovery at (x / L, yz), or (``centre``) at the centre line there."""
        sizes = self.mesh.scales(np.array([k]))[0][0]
        across = [0.0] * len(self.yz) if centre else [c / h for c, h in zip(self.yz, sizes[1:])]
        pts = recover(self.mesh, q, k, [[x, *across]], terms=terms)
        assert isinstance(pts, ContinuumPoints)
        return pts

    def _cauchy(self, q: np.ndarray, k: int, station: TermStation) -> np.ndarray:
        """The components of the Cauchy stress of one term at one of its stations, in the material frame at
        the section point (a term with one point across: its stress on the centre line, spread)."""
        pts = self._point(q, k, station.x, {station.term})
        S = (self._point(q, k, station.x, {station.term}, centre=True) if len(station.weights) == 1 else pts).S[0]
        F = pts.F[0]
        frame = nearest_rotation(F) @ pts.frame[0]
        return _tensor_components(frame.T @ (F @ S @ F.T / np.linalg.det(F)) @ frame)
