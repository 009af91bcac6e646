"""``kind = "body_clamp"``: a rigid body's point pinned to a node, and the node's gradients held at the angles
they have in the body frame at the start (rigid_slope2d)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ancfgen.model.constraints import ConstraintError
from ancfgen.model.rigid import RigidBody2D
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint
from ancfgen.scene.joints.body_pin import BODY, POINT, pin_to_node
from ancfgen.scene.keys import INTEGER, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class BodyClamp(Joint):
    """The body point pinned to ``node``, and the node's gradients held at the angles they have in the body
    frame at the start (r_x; r_y too for a fully parameterized element)."""

    kind: ClassVar[str] = "body_clamp"
    order: ClassVar[int] = 6
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (BODY, POINT, Key("node", INTEGER, "the clamped node")),
                                                "the pin of `body_pin` to `node`, plus each gradient of the node "
                                                "(r_x; r_y too for `beam2d_full`) kept at the angle it has in "
                                                "the body frame at the start (`rigid_slope2d`; its length stays "
                                                "free)", 'kind = "body_clamp"'),)

    body: str
    point: tuple[float, ...]
    node: int

    def check(self, checks: Checks, where: str) -> None:
        """The body exists; a 2-component point; the node in range."""
        checks.body(f"{where}.body", self.body)
        checks.size(f"{where}.point", self.point, 2)
        checks.node(f"{where}.node", self.node)

    def build(self, model: Built, cs: Constraints) -> None:
        """The body point pinned to the node (rigid_point_node2d), and each gradient of the node at a fixed
        angle in the body frame (rigid_slope2d)."""
        node = pin_to_node(model, cs, self.body, self.point, self.node)
        element, mesh = model.element, model.mesh
        if element.rotation_component is not None:
            raise ConstraintError(f"body_clamp to a node of {element.variant} (a rotation angle coordinate) is "
                                  f"not implemented")
        k = model.scene.body_index(self.body)
        body, dofs = model.assembly.bodies[k], model.assembly.body_dofs(k)
        assert isinstance(body, RigidBody2D)  # a scene's [[body]]
        for v, vector in enumerate(element.node_vectors[1:], start=1):
            ref = mesh.nodes[node, v]
            angle = float(np.arctan2(ref[1], ref[0])) - body.angle  # in the body frame
            cs.add("rigid_slope2d", dofs + [mesh.dof(node, vector, i) for i in range(2)], [angle],
                   label=f"clamp body {self.body} to node {node} {vector}")
