"""``kind = "clamp"``: a node's position and every gradient held at their reference values."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model import constraints
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint
from ancfgen.scene.keys import INTEGER, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class Clamp(Joint):
    """Position and every gradient of the node held at their reference values."""

    kind: ClassVar[str] = "clamp"
    order: ClassVar[int] = 1
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (Key("node", INTEGER, "the clamped node"),),
                                                "position and every gradient (and a rotation angle) held at "
                                                "their reference values", 'kind = "clamp"'),)

    node: int

    def check(self, checks: Checks, where: str) -> None:
        """The node in range."""
        checks.node(f"{where}.node", self.node)

    def build(self, model: Built, cs: Constraints) -> None:
        """ancfgen.model.constraints.clamp at the node."""
        constraints.clamp(cs, model.mesh, model.scene.node_index(self.node))
