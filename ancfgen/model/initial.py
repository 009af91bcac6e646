"""Initial velocities: the velocity field of a rigid motion, on the nodal coordinates of a mesh.

A rigid motion with translational velocity v0 and angular velocity omega about the point c moves a material
point at r with r' = v0 + omega x (r - c); a material direction (a gradient vector r_x, r_y of an ANCF node)
turns with d(r_x)/dt = omega x r_x. In the plane omega is a scalar (counter-clockwise positive) and
omega x a = omega (-a_y, a_x); in space omega is a 3-vector.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ancfgen.model.mesh import Mesh


def rigid_velocity(mesh: Mesh, angular_velocity: float | Sequence[float] | None = None,
                   center: Sequence[float] | None = None, velocity: Sequence[float] | None = None,
                   e: np.ndarray | None = None) -> np.ndarray:
    """The coordinate velocities (all DOFs) of the rigid motion of the configuration e (default: the
    reference): velocity v0 plus rotation with angular_velocity (a number in the plane, a 3-vector in space)
    about center; None: no translation, no rotation, the origin. Position vectors (r) get v0 + omega x (r - c),
    every other nodal vector omega x vector. A value of the wrong size is a ValueError naming it."""
    dim = mesh.element.dim
    nodes = mesh.nodes if e is None else mesh.node_values(np.asarray(e, float))
    c = np.zeros(dim) if center is None else np.asarray(center, float)
    v0 = np.zeros(dim) if velocity is None else np.asarray(velocity, float)
    omega = np.zeros(() if dim == 2 else 3) if angular_velocity is None else np.asarray(angular_velocity, float)
    for name, value, shape in (("center", c, (dim,)), ("velocity", v0, (dim,)),
                               ("angular_velocity", omega, () if dim == 2 else (3,))):
        if value.shape != shape:
            raise ValueError(f"rigid_velocity: {name} of a {dim}D mesh ({mesh.element.variant}) needs "
                             f"{'one number' if shape == () else f'{dim} components'}, got {value.tolist()}")

    def cross(vectors: np.ndarray) -> np.ndarray:  # omega x a for each row a
        if dim == 2:
            return float(omega) * np.stack([-vectors[:, 1], vectors[:, 0]], axis=1)
        return np.cross(omega, vectors)

    v = np.zeros_like(nodes)
    for a, name in enumerate(mesh.element.node_vectors):
        if name == "r":
            v[:, a, :dim] = v0 + cross(nodes[:, a, :dim] - c)
        else:
            v[:, a, :dim] = cross(nodes[:, a, :dim])
    if mesh.element.rotation_component is not None:  # a node's rotation angle turns with omega (planar)
        v[:, :, mesh.element.rotation_component] = float(omega)
    return v.reshape(-1)
