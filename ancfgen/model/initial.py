"""Initial velocities: the velocity field of a rigid motion, on the nodal coordinates of a mesh.

A rigid motion with translational velocity v0 and angular velocity omega about the point c moves a material
point at r with r' = v0 + omega x (r - c); a material direction (a gradient vector r_x, r_y of an ANCF node)
turns with d(r_x)/dt = omega x r_x. In the plane omega is a scalar (counter-clockwise positive) and
omega x a = omega (-a_y, a_x); in space omega is a 3-vector.
"""

from __future__ import annotations

import numpy as np

from ancfgen.model.mesh import Mesh


def rigid_velocity(mesh: Mesh, angular_velocity=0.0, center=None, velocity=None,
                   e: np.ndarray | None = None) -> np.ndarray:
    """The coordinate velocities (all DOFs) of the rigid motion of the configuration e (default: the
    reference): velocity v0 (default 0) plus rotation with angular_velocity about center (default the
    origin). Position vectors (r) get v0 + omega x (r - c), every other nodal vector omega x vector."""
    dim = mesh.element.dim
    nodes = mesh.nodes if e is None else mesh.node_values(np.asarray(e, float))
    center = np.zeros(dim) if center is None else np.asarray(center, float)
    velocity = np.zeros(dim) if velocity is None else np.asarray(velocity, float)
    if center.shape != (dim,) or velocity.shape != (dim,):
        raise ValueError(f"rigid_velocity: center and velocity need {dim} components")

    def cross(vectors: np.ndarray) -> np.ndarray:  # omega x a for each row a
        if dim == 2:
            return float(angular_velocity) * np.stack([-vectors[:, 1], vectors[:, 0]], axis=1)
        return np.cross(np.asarray(angular_velocity, float), vectors)

    v = np.zeros_like(nodes)
    for a, name in enumerate(mesh.element.node_vectors):
        if name == "r":
            v[:, a, :dim] = velocity + cross(nodes[:, a, :dim] - center)
        else:
            v[:, a, :dim] = cross(nodes[:, a, :dim])
    if mesh.element.rotation_component is not None:  # a node's rotation angle turns with omega
        v[:, :, mesh.element.rotation_component] = float(angular_velocity)
    return v.reshape(-1)
