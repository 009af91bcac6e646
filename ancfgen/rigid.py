"""Planar rigid bodies with coordinates (x, y, theta): centre of mass and orientation.

Mass matrix diag(m, m, J), constant (ancfgen.symbolic.rigid); no internal forces. Bodies are appended after
the ANCF mesh in the global coordinate vector (Assembly(mesh, fixed, bodies)); joints to the ground and to
ANCF nodes are constraints of the library (rigid_point_ground2d, rigid_point_node2d, rigid_slope2d).
"""

from __future__ import annotations

from dataclasses import dataclass

from .generated.loads import rectangle_mass_properties


@dataclass(frozen=True)
class RigidBody2D:
    mass: float
    inertia: float  # polar moment of inertia about the centre of mass
    position: tuple[float, float]
    angle: float = 0.0

    @classmethod
    def rectangle(cls, length: float, height: float, thickness: float, density: float,
                  position: tuple[float, float], angle: float = 0.0) -> RigidBody2D:
        """A uniform rectangular plate length x height x thickness, its long side along the body x axis."""
        m, J = rectangle_mass_properties(length, height, thickness, density)
        if m <= 0:
            raise ValueError("rigid body: dimensions and density must be positive")
        return cls(m, J, tuple(position), angle)

    @property
    def coordinates(self) -> tuple[float, float, float]:
        return (*self.position, self.angle)
