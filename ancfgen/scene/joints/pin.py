"""``kind = "pin"``: a node's position held at its reference position (or ``at``), or joined to ``to_node``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model import constraints
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint
from ancfgen.scene.keys import DIM, INTEGER, VECTOR, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class Pin(Joint):
    """Node position held at its reference position (or ``at``), or joined to ``to_node``."""

    kind: ClassVar[str] = "pin"
    order: ClassVar[int] = 0
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (
        Key("node", INTEGER, "the pinned node"),
        Key("to_node", INTEGER, "the node it is pinned to (not with at)", None),
        Key("at", VECTOR, "the ground point it is pinned to (not with to_node; default: where the node starts)",
            None, "m", size=DIM)),
        "the node's position held at its reference position (or `at`), or equal to the position of "
        "`to_node` (pin_ground / pin_nodes)", 'kind = "pin"'),)

    node: int
    to_node: int | None = None
    at: tuple[float, ...] | None = None

    def check(self, checks: Checks, where: str) -> None:
        """The nodes in range; ``to_node`` or ``at``, not both; ``at`` of the element's dimension."""
        checks.node(f"{where}.node", self.node)
        if self.to_node is not None and self.at is not None:
            checks.fail(where, "give either to_node or at, not both")
        if self.to_node is not None:
            checks.node(f"{where}.to_node", self.to_node)
            if checks.same_node(self.to_node, self.node):
                checks.fail(f"{where}.to_node", "a node cannot be pinned to itself")
        checks.size(f"{where}.at", self.at, checks.info.dim)

    def build(self, model: Built, cs: Constraints) -> None:
        """pin_ground (at ``at`` or the reference position) or pin_nodes (to ``to_node``)."""
        index = model.scene.node_index
        constraints.pin(cs, model.mesh, index(self.node), None if self.to_node is None else index(self.to_node),
                        self.at)
