"""External loads on the global coordinates: nodal forces, gravity (closed form), nodal moments.

Nodal force F on nodal vector v of node k: virtual work F . delta v, so F adds to v's coordinates (on "r" it
is a point force; on a gradient it is a generalized force). Gravity: f = sum_el (rho int S_a dV) g (x) on each
nodal vector a, from the element's closed-form gravity kernel. A moment M on a node does virtual work
M delta theta, with theta the angle of the node's gradient vector (generated/loads.py, derived in
ancfgen.symbolic.loads): it depends on the configuration and contributes to the tangent.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sps

from .generated import loads as generated_loads
from .mesh import Mesh


@dataclass
class LoadSet:
    """Loads scaled together by one load factor: F_ext(e) = constant + sum of moment loads."""

    mesh: Mesh
    n_dof: int | None = None  # all DOFs (default: the mesh's; more with rigid bodies, Assembly.n_dof)
    constant: np.ndarray = field(init=False)
    moments: list[tuple[np.ndarray, float]] = field(default_factory=list)

    def __post_init__(self):
        self.n_dof = self.n_dof or self.mesh.n_dof
        self.constant = np.zeros(self.n_dof)

    def add_dof_force(self, dof: int, value: float) -> None:
        """A generalized force on one global coordinate (e.g. m g on a rigid body's y)."""
        self.constant[dof] += value

    def add_force(self, node: int, value, vector: str = "r") -> None:
        value = np.asarray(value, float)
        if value.shape != (self.mesh.element.dim,):
            raise ValueError(f"force on node {node}: expected {self.mesh.element.dim} components, got {value}")
        for i, f in enumerate(value):
            self.constant[self.mesh.dof(node, vector, i)] += f

    def add_gravity(self, g) -> None:
        g = np.asarray(g, float)
        fa = self.mesh.element.gravity(self.mesh.params)  # (n_el, n_vectors)
        dim = self.mesh.element.dim
        np.add.at(self.constant, self.mesh.dofs.ravel(), (fa[:, :, None] * g[None, None, :]).reshape(-1))
        del dim

    def add_moment(self, node: int, value: float, vector: str = "r_x") -> None:
        if self.mesh.element.dim != 2:
            raise ValueError("nodal moments are implemented for planar elements")
        dofs = np.array([self.mesh.dof(node, vector, i) for i in range(2)])
        self.moments.append((dofs, float(value)))

    def force(self, e: np.ndarray) -> np.ndarray:
        """F_ext(e) on all DOFs at load factor 1."""
        F = self.constant.copy()
        for dofs, M in self.moments:
            F[dofs] += generated_loads.planar_moment_force(e[dofs[0]], e[dofs[1]], M)
        return F

    def jacobian(self, e: np.ndarray) -> sps.csr_matrix | None:
        """dF_ext/de on all DOFs (None when the loads do not depend on the configuration)."""
        if not self.moments:
            return None
        rows, cols, vals = [], [], []
        for dofs, M in self.moments:
            J = generated_loads.planar_moment_jacobian(e[dofs[0]], e[dofs[1]], M)
            rows += [dofs[0], dofs[0], dofs[1], dofs[1]]
            cols += [dofs[0], dofs[1], dofs[0], dofs[1]]
            vals += list(J)
        return sps.csr_matrix((vals, (rows, cols)), shape=(self.n_dof, self.n_dof))
