"""Sparse assembly on the free DOFs: the CSR pattern and the element scatter maps are built once.

The kernels gather from the full coordinate vector (fixed coordinates included) and scatter forces and
tangent entries straight into the reduced (free-DOF) vector and CSR values; fixed entries map to -1.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

from ancfgen.model.history import History
from ancfgen.model.mesh import Mesh
from ancfgen.model.rigid import RigidBody2D, RigidBody3D, SlidingCoordinate


class Assembly:
    """The global system of one mesh and its rigid bodies on the free DOFs: CSR pattern, scatter maps
    (``rdofs``, ``kmap``) and the point parameters ``pp``, all built once."""

    def __init__(self, mesh: Mesh, fixed: np.ndarray,
                 bodies: tuple[RigidBody2D | RigidBody3D | SlidingCoordinate, ...] = ()):
        """fixed: boolean mask over the global DOFs: the mesh's, then each rigid body's coordinates."""
        self.mesh = mesh
        self.element = mesh.element
        self.bodies = tuple(bodies)
        self.body_start = mesh.n_dof + np.concatenate([[0], np.cumsum([b.n_coordinates for b in bodies])])
        self.n_dof = int(self.body_start[-1])
        self.fixed = np.asarray(fixed, bool)
        if self.fixed.shape != (self.n_dof,):
            raise ValueError(f"fixed mask: expected {self.n_dof} entries, got {self.fixed.shape}")
        self.free = np.flatnonzero(~self.fixed)
        self.n_free = len(self.free)
        reduced = -np.ones(self.n_dof, dtype=np.int64)
        reduced[self.free] = np.arange(self.n_free)
        self.dofs = mesh.dofs
        self.rdofs = np.ascontiguousarray(reduced[self.dofs], dtype=np.int32)
        nd = self.dofs.shape[1]
        rows = np.repeat(self.rdofs, nd, axis=1)
        cols = np.tile(self.rdofs, (1, nd))
        keep = (rows >= 0) & (cols >= 0)
        key = rows.astype(np.int64) * max(self.n_free, 1) + cols
        blocks = [key[keep]]
        for k in range(len(self.bodies)):  # rigid bodies' mass blocks
            r = reduced[self.body_dofs(k)]
            r = r[r >= 0]
            blocks.append((r[:, None] * max(self.n_free, 1) + r[None, :]).ravel())
        pattern = np.unique(np.concatenate(blocks))
        self.indices = (pattern % max(self.n_free, 1)).astype(np.int32)
        row_of = pattern // max(self.n_free, 1)
        self.indptr = np.searchsorted(row_of, np.arange(self.n_free + 1)).astype(np.int32)
        kmap = np.searchsorted(pattern, key)
        kmap[~keep] = -1
        self.kmap = np.ascontiguousarray(kmap, dtype=np.int32)
        self.nnz = len(pattern)
        self.pp = self.element.setup(self.dofs, self.e_ref, mesh.params)
        # a path-dependent law's state at its points, in pp (ancfgen.model.history); None: path-independent
        self.history = History.of(self.element, self.dofs, mesh.params, self.pp)
        self._dg_pp: tuple[np.ndarray, ...] | None = None  # the discrete gradient's point parameters, when asked for

    @property
    def e_ref(self) -> np.ndarray:
        """Reference coordinates: the mesh's, then each rigid body's initial coordinates."""
        return np.concatenate([self.mesh.e_ref, [c for b in self.bodies for c in b.coordinates]])

    def coordinate_scales(self, length: float) -> np.ndarray:
        """The size of each coordinate for convergence tests: length^(1 - order) for the spatial components of
        an ANCF nodal vector (positions ~ length, slopes ~ 1), length^(-order) for its other components (a
        rotation angle ~ 1), length or 1 for rigid-body coordinates."""
        el = self.element
        orders = [sum(k) for _, k in el.info.node_vectors]
        per_node = [length ** (1 - o if i < el.dim else -o) for o in orders for i in range(el.n_components)]
        mesh = np.tile(per_node, self.mesh.n_nodes)
        bodies = [length**e for b in self.bodies for e in b.length_exponents]
        return np.concatenate([mesh, bodies])

    def body_dofs(self, k: int) -> list[int]:
        """Global DOFs of rigid body k: (x, y, theta) in 2D, (r, u_1, u_2, u_3) in 3D."""
        if not 0 <= k < len(self.bodies):
            raise IndexError(f"rigid body {k} out of range ({len(self.bodies)} bodies)")
        return list(range(int(self.body_start[k]), int(self.body_start[k + 1])))

    def coordinate_name(self, dof: int) -> tuple[str, int, str]:
        """(place, index, coordinate) of a global DOF: ("node", 0, "r_x.y") on the mesh, ("body", 1,
        "coordinate 2") on a rigid body."""
        if dof < self.mesh.n_dof:
            node, name = self.mesh.dof_name(dof)
            return "node", node, name
        k = int(np.searchsorted(self.body_start, dof, side="right")) - 1
        return "body", k, f"coordinate {dof - int(self.body_start[k])}"

    def internal(self, e: np.ndarray, tangent: bool = True, energy: bool = False):
        """Q_int on the free DOFs, the CSR tangent (or None) and the strain energy (or None)."""
        W = np.zeros(self.mesh.n_elements) if energy else None
        Q, Kv = self.internal_values(e, tangent, W)
        return Q, (self.tangent_matrix(Kv) if Kv is not None else None), (W.sum() if W is not None else None)

    def internal_values(self, e: np.ndarray, tangent: bool = True, energy: np.ndarray | None = None):
        """Q_int on the free DOFs and the tangent's CSR values (pattern indptr, indices), without building a
        matrix object (the static Newton loop factors the values directly); energy per element into ``energy``."""
        Q = np.zeros(self.n_free)
        Kv = np.zeros(self.nnz) if tangent else None
        self.element.evaluate(self.dofs, e, self.mesh.params, self.pp, self.rdofs, Q, self.kmap, Kv, energy)
        return Q, Kv

    def tangent_matrix(self, values: np.ndarray) -> sps.csr_matrix:
        """The CSR matrix of tangent values on the free DOFs."""
        return sps.csr_matrix((values, self.indices, self.indptr), shape=(self.n_free, self.n_free))

    def internal_full(self, e: np.ndarray) -> np.ndarray:
        """Q_int on all DOFs (at fixed DOFs: the reactions' negatives in equilibrium)."""
        Q = np.zeros(self.n_dof)
        self.element.evaluate(self.dofs, e, self.mesh.params, self.pp, self.dofs, Q)
        return Q

    def discrete_gradient(self, e0: np.ndarray, e1: np.ndarray, tangent: bool = False
                          ) -> tuple[np.ndarray, sps.csr_matrix | None]:
        """The discrete gradient of the strain energy between e0 and e1 on the free DOFs (the energy-momentum
        scheme, ancfgen.solvers.energy_momentum): (e1 - e0)_free . Q = W(e1) - W(e0) when the fixed coordinates
        do not move; with ``tangent`` its derivative by e1 (CSR, not symmetric), else None."""
        Q = np.zeros(self.n_free)
        Kv = np.zeros(self.nnz) if tangent else None
        self.element.discrete_gradient(self.dofs, e0, e1, self.mesh.params, self.discrete_gradient_pp(), self.rdofs, Q,
                                       self.kmap, Kv)
        return Q, (self.tangent_matrix(Kv) if Kv is not None else None)

    def discrete_gradient_pp(self) -> tuple[np.ndarray, ...]:
        """The point parameters the discrete gradient reads (the quadrature kernels', built when first asked for)."""
        if self._dg_pp is None:
            self._dg_pp = self.element.quadrature_setup(self.dofs, self.e_ref, self.mesh.params)
        return self._dg_pp

    def strain_energy(self, e: np.ndarray) -> float:
        """The total strain energy at ``e`` (all DOFs)."""
        W = np.zeros(self.mesh.n_elements)
        self.element.evaluate(self.dofs, e, self.mesh.params, self.pp, energy=W)
        return float(W.sum())

    def mass_matrix(self) -> sps.csr_matrix:
        """Global M = sum_el M_el on all DOFs (M_el = M_s (x) I_D, or one M_s per component density), then each
        rigid body's constant mass block."""
        block = self.mesh.element_mass()
        nd = self.dofs.shape[1]
        rows = [np.repeat(self.dofs, nd, axis=1).ravel()]
        cols = [np.tile(self.dofs, (1, nd)).ravel()]
        data = [block.ravel()]
        for k, body in enumerate(self.bodies):
            d = np.array(self.body_dofs(k))
            rows.append(np.repeat(d, len(d)))
            cols.append(np.tile(d, len(d)))
            data.append(body.mass_block().ravel())
        return sps.csr_matrix((np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
                              shape=(self.n_dof, self.n_dof))
