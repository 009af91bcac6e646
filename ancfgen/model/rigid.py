"""Rigid bodies with constant mass matrices, appended after the ANCF mesh in the global coordinates.

RigidBody2D: coordinates (x, y, theta) of the centre of mass and the orientation; mass matrix
diag(m, m, J), constant; no internal forces. Joints: rigid_point_ground2d, rigid_point_node2d, rigid_slope2d.

RigidBody3D: natural coordinates (Garcia de Jalon & Bayo 1994) -- the centre of mass r and the body axes
u_1, u_2, u_3, 12 coordinates -- with the 6 rigidity constraints |u_i| = 1, u_i . u_j = 0 (added by
``add_rigidity``). This choice is singularity-free (no angles, no Euler-parameter normalization) and keeps
the mass matrix constant, diag(m, E_11, E_22, E_33) (x) I_3 with E_ii = int x_i^2 dm, so a spatial body
needs no quadratic velocity forces -- the same structure as an ANCF element. Joints:
natural_point_ground3d, natural_point_node3d. Mass properties come from ancfgen.symbolic.rigid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ancfgen.generated.loads import box_mass_properties, rectangle_mass_properties


@dataclass(frozen=True)
class RigidBody2D:
    """A planar rigid body: coordinates (x, y, theta) of the centre of mass, mass matrix diag(m, m, J)."""

    mass: float
    inertia: float  # polar moment of inertia about the centre of mass
    position: tuple[float, ...]  # (x, y)
    angle: float = 0.0
    n_coordinates = 3
    length_exponents = (1, 1, 0)  # x, y are lengths, theta is dimensionless

    @classmethod
    def rectangle(cls, length: float, height: float, thickness: float, density: float,
                  position: Sequence[float], angle: float = 0.0) -> RigidBody2D:
        """A uniform rectangular plate length x height x thickness, its long side along the body x axis."""
        m, J = rectangle_mass_properties(length, height, thickness, density)
        if not m > 0:
            raise ValueError("rigid body: dimensions and density must be positive")
        return cls(m, J, tuple(position), angle)

    @property
    def coordinates(self) -> tuple[float, ...]:
        """The initial coordinates (x, y, theta)."""
        return (*self.position, self.angle)

    def mass_block(self) -> np.ndarray:
        """diag(m, m, J)."""
        return np.diag([self.mass, self.mass, self.inertia])


@dataclass(frozen=True)
class SlidingCoordinate:
    """A massless coordinate: the parameter sigma of a point sliding along a cable (constraints.slide)."""

    value: float
    n_coordinates = 1
    length_exponents = (0,)

    @property
    def coordinates(self) -> tuple[float, ...]:
        """The initial coordinate (sigma)."""
        return (self.value,)

    def mass_block(self) -> np.ndarray:
        """A zero block: the coordinate is massless."""
        return np.zeros((1, 1))


@dataclass(frozen=True)
class RigidBody3D:
    """A spatial rigid body in natural coordinates (r, u_1, u_2, u_3): mass matrix
    diag(m, E_11, E_22, E_33) (x) I_3 (module docstring)."""

    mass: float
    second_moments: tuple[float, float, float]  # E_ii = int x_i^2 dm about the centre, principal axes
    position: tuple[float, float, float]
    axes: tuple[tuple[float, ...], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    n_coordinates = 12
    length_exponents = (1, 1, 1) + (0,) * 9  # r is a length, the unit axes are not

    @classmethod
    def box(cls, a: float, b: float, c: float, density: float, position, axes=None) -> RigidBody3D:
        """A uniform box a x b x c along its body axes ``axes`` (rows, orthonormal; default the global ones)."""
        m, *E = box_mass_properties(a, b, c, density)
        if not m > 0:
            raise ValueError("rigid body: dimensions and density must be positive")
        axes = np.eye(3) if axes is None else np.asarray(axes, float)
        if not np.allclose(axes @ axes.T, np.eye(3), atol=1e-12):
            raise ValueError("rigid body: the axes must be orthonormal")
        return cls(m, tuple(E), tuple(position), tuple(map(tuple, axes)))

    @property
    def inertia(self) -> np.ndarray:
        """Principal moments of inertia J_1 = E_22 + E_33, ..."""
        E = self.second_moments
        return np.array([E[1] + E[2], E[0] + E[2], E[0] + E[1]])

    @property
    def coordinates(self) -> tuple[float, ...]:
        """The initial coordinates (r, u_1, u_2, u_3)."""
        return (*self.position, *(x for axis in self.axes for x in axis))

    def mass_block(self) -> np.ndarray:
        """diag(m, E_11, E_22, E_33) (x) I_3."""
        return np.kron(np.diag([self.mass, *self.second_moments]), np.eye(3))

    def add_rigidity(self, cs, dofs: list[int]) -> None:
        """The 6 constraints that keep the axes orthonormal."""
        u = [dofs[3 + 3 * i:6 + 3 * i] for i in range(3)]
        for i in range(3):
            cs.add("unit_length3d", u[i], label=f"rigid body axis {i + 1} unit")
        for i, j in ((0, 1), (1, 2), (2, 0)):
            cs.add("orthogonal3d", u[i] + u[j], label=f"rigid body axes {i + 1}-{j + 1} orthogonal")
