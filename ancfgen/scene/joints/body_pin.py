"""``kind = "body_pin"``: a revolute joint between a rigid body's point and a node (rigid_point_node2d) or
the ground (rigid_point_ground2d)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ancfgen.model.rigid import RigidBody2D
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint
from ancfgen.scene.keys import INTEGER, STRING, VECTOR, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints

BODY = Key("body", STRING, "the body's name")
POINT = Key("point", VECTOR, "the body point, in the body frame from the centre of mass", unit="m", size=2)


@dataclass(frozen=True)
class BodyPin(Joint):
    """The body point ``point`` (body frame, from the centre of mass) pinned to node ``node``, or to the
    ground at ``at`` (default: where the point starts)."""

    kind: ClassVar[str] = "body_pin"
    order: ClassVar[int] = 5
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (
        BODY, POINT,
        Key("node", INTEGER, "the node it is pinned to (not with at)", None),
        Key("at", VECTOR, "the ground point it is pinned to (not with node; neither: where the point starts)",
            None, "m", size=2)),
        "revolute joint: the body point on the node's position (`rigid_point_node2d`), or on the ground "
        "point (`rigid_point_ground2d`)", 'kind = "body_pin"'),)

    body: str
    point: tuple[float, ...]
    node: int | None = None
    at: tuple[float, ...] | None = None

    def check(self, checks: Checks, where: str) -> None:
        """The body exists; a 2-component point; ``node`` or ``at``, not both."""
        checks.body(f"{where}.body", self.body)
        checks.size(f"{where}.point", self.point, 2)
        if self.node is not None:
            checks.node(f"{where}.node", self.node)
            if self.at is not None:
                checks.fail(where, "give either node or at, not both")
        checks.size(f"{where}.at", self.at, 2)

    def build(self, model: Built, cs: Constraints) -> None:
        """rigid_point_node2d to ``node``, or rigid_point_ground2d to ``at`` (default: where the point
        starts)."""
        k = model.scene.body_index(self.body)
        dofs, name = model.assembly.body_dofs(k), f"body {self.body}"
        if self.node is None:
            at = body_point(model, k, self.point) if self.at is None else self.at
            cs.add("rigid_point_ground2d", dofs, [*self.point, *at], label=f"pin {name} to ground")
            return
        pin_to_node(model, cs, self.body, self.point, self.node)


def body_point(model: Built, k: int, point: tuple[float, ...]) -> np.ndarray:
    """Where the point (body frame) of body k is in the initial configuration."""
    body = model.assembly.bodies[k]
    assert isinstance(body, RigidBody2D)  # a scene's [[body]]
    c, s = math.cos(body.angle), math.sin(body.angle)
    return np.array(body.position) + np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])


def pin_to_node(model: Built, cs: Constraints, body: str, point: tuple[float, ...], node: int) -> int:
    """The body point on the node's position (rigid_point_node2d); returns the node's index."""
    k, node = model.scene.body_index(body), model.scene.node_index(node)
    r = [model.mesh.dof(node, "r", i) for i in range(2)]
    cs.add("rigid_point_node2d", model.assembly.body_dofs(k) + r, list(point), label=f"pin body {body} to node {node}")
    return node
