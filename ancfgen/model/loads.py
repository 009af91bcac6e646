"""External loads on the global coordinates: nodal forces, gravity (closed form), nodal moments, line loads.

Nodal force F on nodal vector v of node k: virtual work F . delta v, so F adds to v's coordinates (on "r" it
is a point force; on a gradient it is a generalized force). Gravity: f = sum_el (rho int S_a dV) g (x) on each
nodal vector a, from the element's closed-form gravity kernel, and m g on the position of each point mass (a
rigid body's x and y); it is part of the constant load and kept apart too (``gravity``: its potential is
-gravity . (e - e_0), ancfgen.model.energy). A moment M on a node does virtual work
M delta theta, with theta the angle of the node's gradient vector (generated/loads.py, derived in
ancfgen.symbolic.loads): it depends on the configuration and contributes to the tangent. A spatial moment (a
vector fixed in space) does virtual work M . delta phi through the virtual rotation of the node's frame of
gradients (add_spatial_moment; Python step only). On an element whose
nodes carry their rotation angle as a coordinate (component 'theta' of the geometrically exact beam) theta is
that coordinate: the moment is the constant generalized force M on it. Forces and gravity act on the spatial
components (the first dim) of a nodal vector.

Any force or moment may carry a time factor f(t) (default 1): F_ext(e, t) = sum_k f_k(t) F_k(e). In a
static analysis t is unused and the solver's load factor scales everything.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sps

from ancfgen.generated import loads as generated_loads
from ancfgen.model.element import gauss_rule
from ancfgen.model.mesh import Mesh

TimeFactor = Callable[[float], float] | None


def element_line_load(mesh: Mesh, value: Sequence[float], elements: Sequence[int] | None = None, n: int = 5
                      ) -> np.ndarray:
    """(n_el, n_dof per element): each element's load vector of a dead distributed load ``value`` (force per
    reference length, fixed direction) along the centre line of a line mesh, on ``elements`` (None: all; the
    others' rows are zero): f_a = int S_a q ds over the interpolated reference line, ds = |d rbar / d xi| d xi,
    S_a the element's shape functions on the centre line (the derivation's exact coefficients,
    ElementType.basis_derivatives), n Gauss points per element."""
    el = mesh.element
    q = np.asarray(value, float)
    if q.shape != (el.dim,):
        raise ValueError(f"line load: expected {el.dim} components, got {list(q)}")
    chosen = np.arange(mesh.n_elements) if elements is None else np.asarray(elements, dtype=np.int64)
    if len(chosen) and (chosen.min() < -mesh.n_elements or chosen.max() >= mesh.n_elements):
        raise ValueError(f"line load: element indices must lie in [0, {mesh.n_elements}), got {list(chosen)}")
    chosen = np.unique(chosen % max(mesh.n_elements, 1))
    xi, w = gauss_rule(n, *el.info.domain[0])
    points = np.zeros((n, len(el.info.domain)))
    points[:, 0] = xi  # the centre line: the section coordinates at 0
    p = mesh.params[chosen]
    sizes = [p[:, el.params.index(k)] if k in el.params else np.ones(len(chosen))
             for k in ("L", "H", "T")[:len(el.info.domain)]]
    orders = np.array(el.info.vector_orders())  # (n_vectors, directions)
    s = np.prod([sz[:, None] ** orders[None, :, d] for d, sz in enumerate(sizes)], axis=0)  # (n_el, n_vectors)
    e_el = mesh.nodes[mesh.connectivity[chosen]].reshape(len(chosen), -1, el.n_components)[..., :el.dim]
    N = el.basis_derivatives(points, (0,) * len(el.info.domain))  # (n, n_vectors)
    dN = el.basis_derivatives(points, (1,) + (0,) * (len(el.info.domain) - 1))
    tangent = np.einsum("pa,ea,eai->epi", dN, s, e_el)  # d rbar / d xi (n_el, n, dim)
    ds = np.linalg.norm(tangent, axis=-1) * w[None]  # (n_el, n)
    fe = np.einsum("ep,pa,ea,i->eai", ds, N, s, q)  # (n_el, n_vectors, dim)
    out = np.zeros((mesh.n_elements, fe.shape[1], el.n_components))
    out[chosen, :, :el.dim] = fe  # none on non-spatial components (a rotation angle)
    return out.reshape(mesh.n_elements, -1)


def line_load(mesh: Mesh, value: Sequence[float], elements: Sequence[int] | None = None, n: int = 5
              ) -> np.ndarray:
    """The load vector (mesh DOFs) of a dead distributed load along the centre line: element_line_load's
    element vectors assembled."""
    f = np.zeros(mesh.n_dof)
    np.add.at(f, mesh.dofs.ravel(), element_line_load(mesh, value, elements, n).ravel())
    return f


@dataclass
class LoadSet:
    """The external loads of a mesh: F_ext(e, t) = constant + sum_k f_k(t) F_k + the nodal moments (each with
    its time factor); ``gravity`` is the part of ``constant`` that gravity contributes (its potential is
    booked apart, ancfgen.model.energy)."""

    mesh: Mesh
    n_dof: int | None = None  # all DOFs (default: the mesh's; more with rigid bodies, Assembly.n_dof)
    constant: np.ndarray = field(init=False)  # loads without a time factor (gravity included)
    gravity: np.ndarray = field(init=False)  # the gravity part of constant
    timed: list[tuple[np.ndarray, Callable[[float], float]]] = field(default_factory=list)
    moments: list[tuple[np.ndarray, float, TimeFactor]] = field(default_factory=list)
    # spatial moments: (the node frame's kind, its vectors' DOFs (k, 3), M (3,), time factor)
    spatial_moments: list[tuple[str, np.ndarray, np.ndarray, TimeFactor]] = field(default_factory=list)
    # the distributed loads (gravity, line loads) element by element: ((n_el, n_dof per element), time factor)
    element_loads: list[tuple[np.ndarray, TimeFactor]] = field(default_factory=list)

    def __post_init__(self) -> None:
        """Zero constant and gravity loads on all DOFs."""
        self.n_dof = n_dof = self.n_dof or self.mesh.n_dof
        self.constant = np.zeros(n_dof)
        self.gravity = np.zeros(n_dof)

    def _add(self, dofs, values, factor: TimeFactor, gravity: bool = False) -> None:
        if gravity:
            np.add.at(self.gravity, dofs, values)
        if factor is None:
            np.add.at(self.constant, dofs, values)
        else:
            F = np.zeros(len(self.constant))
            np.add.at(F, dofs, values)
            self.timed.append((F, factor))

    def add_dof_force(self, dof: int, value: float, factor: TimeFactor = None) -> None:
        """A generalized force on one global coordinate (e.g. m g on a rigid body's y)."""
        self._add([dof], [value], factor)

    def add_force(self, node: int, value, vector: str = "r", factor: TimeFactor = None) -> None:
        """A force ``value`` (dim components) on the nodal vector ``vector`` ("r": the position) of ``node``, times
        ``factor(t)`` when given."""
        value = np.asarray(value, float)
        if value.shape != (self.mesh.element.dim,):
            raise ValueError(f"force on node {node}: expected {self.mesh.element.dim} components, got {value}")
        self._add([self.mesh.dof(node, vector, i) for i in range(len(value))], value, factor)

    def add_vector(self, values: np.ndarray, factor: TimeFactor = None) -> None:
        """A load vector on the mesh's DOFs (the first mesh.n_dof; e.g. a pressure's element vectors assembled),
        times ``factor(t)`` when given."""
        values = np.asarray(values, float)
        if values.shape != (self.mesh.n_dof,):
            raise ValueError(f"load vector: expected {self.mesh.n_dof} values (the mesh's DOFs), got {values.shape}")
        self._add(np.arange(self.mesh.n_dof), values, factor)

    def add_element_vectors(self, values: np.ndarray, factor: TimeFactor = None, gravity: bool = False) -> None:
        """A distributed load given element by element (n_el, n_dof per element, on mesh.dofs), times
        ``factor(t)`` when given; kept per element too (``element_share``)."""
        values = np.asarray(values, float)
        if values.shape != self.mesh.dofs.shape:
            raise ValueError(f"element load vectors: expected {self.mesh.dofs.shape}, got {values.shape}")
        self._add(self.mesh.dofs.ravel(), values.ravel(), factor, gravity)
        self.element_loads.append((values, factor))

    def element_share(self, element: int, t: float = 0.0) -> np.ndarray:
        """(n_dof per element): the distributed loads' vector of one element at time t (its share of them at
        its nodes)."""
        out = np.zeros(self.mesh.dofs.shape[1])
        for values, f in self.element_loads:
            out += (1.0 if f is None else f(t)) * values[element]
        return out

    def add_gravity(self, g, point_masses: Sequence[tuple[Sequence[int], float]] = (),
                    factor: TimeFactor = None) -> None:
        """Gravity g on the mesh and on each point mass: (the global DOFs of its position, from x; its mass);
        with ``factor(t)`` it is a timed load (its work is booked with the loads', not as a potential)."""
        g = np.asarray(g, float)
        el = self.mesh.element
        if g.shape != (el.dim,):
            raise ValueError(f"gravity: expected {el.dim} components, got {g}")
        fa = self.mesh.element_gravity()  # (n_el, n_vectors)
        full = np.concatenate([g, np.zeros(el.n_components - el.dim)])  # none on non-spatial components
        potential = factor is None  # a timed gravity does work; a constant one has a potential
        if self.mesh.n_elements:
            self.add_element_vectors((fa[:, :, None] * full[None, None, :]).reshape(self.mesh.dofs.shape), factor,
                                     gravity=potential)
        for body_dofs, mass in point_masses:
            dofs = [dof for dof, gi in zip(body_dofs, g) if gi]
            if dofs:
                self._add(dofs, [mass * gi for gi in g if gi], factor, gravity=potential)

    def add_spatial_moment(self, node: int, value, factor: TimeFactor = None) -> None:
        """A spatial nodal moment M (3 components, fixed in space) at ``node``, times ``factor(t)`` when given:
        M . delta phi with delta phi the virtual rotation of the node's frame of gradients (ancfgen.symbolic.loads:
        r_x, r_y, r_z; r_y, r_z; or the tangent r_x alone, which takes no torque about itself: ValueError for a
        moment with a part along the reference tangent)."""
        from ancfgen.model.rotation import rotation_kind

        el = self.mesh.element
        M = np.asarray(value, float)
        if el.dim != 3 or M.shape != (3,):
            raise ValueError(f"spatial moment on node {node}: needs a spatial element and 3 components, got "
                             f"{el.variant} and {M.tolist()}")
        kind, vectors = rotation_kind(el.info)
        dofs = np.array([[self.mesh.dof(node, v, i) for i in range(3)] for v in vectors])
        if kind == "tangent":
            t = self.mesh.e_ref[dofs[0]]
            along = M @ t / np.linalg.norm(t)
            if abs(along) > 1e-12 * np.linalg.norm(M):
                raise ValueError(f"spatial moment on node {node}: {el.variant} has no torsion, so it takes no "
                                 f"moment about its tangent (here {along:.6g} N m of {M.tolist()})")
        frame = "tangent" if kind == "tangent" else f"frame{len(vectors)}"
        self.spatial_moments.append((frame, dofs, M, factor))

    def add_moment(self, node: int, value: float, vector: str = "r_x", factor: TimeFactor = None) -> None:
        """A planar nodal moment ``value`` at ``node``, times ``factor(t)`` when given: M delta theta on the node's
        angle where it is a coordinate (geometrically exact beams), otherwise M delta phi with phi the angle of the
        slope ``vector`` (a configuration-dependent generalized force: ancfgen.generated.loads). Spatial
        elements: add_spatial_moment."""
        if self.mesh.element.dim != 2:
            raise ValueError("add_moment is the planar moment; a spatial one is add_spatial_moment")
        rot = self.mesh.element.rotation_component
        if rot is not None:  # the node's angle is a coordinate: M delta theta, a constant generalized force
            holder = self.mesh.element.node_vectors[0]
            if vector not in ("r_x", holder):  # r_x: the default, "the node's orientation"
                raise ValueError(f"moment on node {node}: element {self.mesh.element.variant} has the rotation "
                                 f"angle in {holder!r}, not {vector!r}")
            self._add([self.mesh.dof(node, holder, rot)], [float(value)], factor)
            return
        dofs = np.array([self.mesh.dof(node, vector, i) for i in range(2)])
        self.moments.append((dofs, float(value), factor))

    def configuration_independent(self, t: float = 0.0) -> np.ndarray:
        """The forces that do not depend on e, at time t."""
        F = self.constant.copy()
        for Fk, f in self.timed:
            F += f(t) * Fk
        return F

    def force(self, e: np.ndarray, t: float = 0.0) -> np.ndarray:
        """F_ext(e, t) on all DOFs (at load factor 1)."""
        F = self.configuration_independent(t)
        for dofs, M, f in self.moments:
            scale = 1.0 if f is None else f(t)
            F[dofs] += generated_loads.planar_moment_force(e[dofs[0]], e[dofs[1]], scale * M)
        for frame, sdofs, Mv, f in self.spatial_moments:
            scale = 1.0 if f is None else f(t)
            force = getattr(generated_loads, f"spatial_moment_{frame}_force")
            F[sdofs.ravel()] += force(*e[sdofs.ravel()], *(scale * Mv))
        return F

    def jacobian(self, e: np.ndarray, t: float = 0.0) -> sps.csr_matrix | None:
        """dF_ext/de on all DOFs (None when the loads do not depend on the configuration)."""
        if not self.moments and not self.spatial_moments:
            return None
        rows, cols, vals = [], [], []
        for dofs, M, f in self.moments:
            scale = 1.0 if f is None else f(t)
            J = generated_loads.planar_moment_jacobian(e[dofs[0]], e[dofs[1]], scale * M)
            rows += [dofs[0], dofs[0], dofs[1], dofs[1]]
            cols += [dofs[0], dofs[1], dofs[0], dofs[1]]
            vals += list(J)
        for frame, sdofs, Mv, f in self.spatial_moments:
            scale = 1.0 if f is None else f(t)
            flat = sdofs.ravel()
            jacobian = getattr(generated_loads, f"spatial_moment_{frame}_jacobian")
            rows += list(np.repeat(flat, len(flat)))
            cols += list(np.tile(flat, len(flat)))
            vals += list(jacobian(*e[flat], *(scale * Mv)))
        n = len(self.constant)  # all DOFs (n_dof)
        return sps.csr_matrix((vals, (rows, cols)), shape=(n, n))
