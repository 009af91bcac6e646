"""``kind = "body_drive"``: a rigid body's angle driven: its initial angle + angle(t) (a coordinate
constraint on theta)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model.profiles import Profile
from ancfgen.model.rigid import RigidBody2D
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint, Offset, profile_key
from ancfgen.scene.joints.body_pin import BODY
from ancfgen.scene.keys import Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class BodyDrive(Joint):
    """The body's angle: its initial angle + angle(t)."""

    kind: ClassVar[str] = "body_drive"
    order: ClassVar[int] = 7
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (BODY, profile_key("angle", "added to its initial "
                                                                                   "angle (rad)")),
                                                "the body's angle: its initial angle + angle(t) (a `coordinate` "
                                                "constraint on theta)", 'kind = "body_drive"'),)

    body: str
    angle: Profile

    def check(self, checks: Checks, where: str) -> None:
        """The body exists."""
        checks.body(f"{where}.body", self.body)

    def build(self, model: Built, cs: Constraints) -> None:
        """A coordinate constraint on the body's theta: its initial angle + ``angle(t)``."""
        k = model.scene.body_index(self.body)
        body = model.assembly.bodies[k]
        assert isinstance(body, RigidBody2D)  # a scene's [[body]]
        cs.add("coordinate", [model.assembly.body_dofs(k)[2]], [Offset(float(body.angle), self.angle)],
               label=f"drive body {self.body}")
