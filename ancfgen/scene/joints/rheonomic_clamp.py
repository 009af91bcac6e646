"""``kind = "rheonomic_clamp"``: a clamp to a hub at the node's reference position that turns by angle(t)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model import constraints
from ancfgen.model.profiles import Profile
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint, profile_key
from ancfgen.scene.keys import INTEGER, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class RheonomicClamp(Joint):
    """Clamp to a hub at the node's reference position that turns by angle(t)."""

    kind: ClassVar[str] = "rheonomic_clamp"
    order: ClassVar[int] = 2
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (
        Key("node", INTEGER, "the clamped node"),
        profile_key("angle", "the hub's angle (rad)")),
        "clamp to a hub at the node's reference position turning by angle(t): the position is held and each "
        "gradient keeps its reference direction turned by angle(t) (its length stays free); planar",
        'kind = "rheonomic_clamp"'),)

    node: int
    angle: Profile

    def check(self, checks: Checks, where: str) -> None:
        """The node in range; a planar element."""
        checks.node(f"{where}.node", self.node)
        if checks.info.dim != 2:
            checks.fail(f"{where}.kind", "the rheonomic clamp is planar")

    def build(self, model: Built, cs: Constraints) -> None:
        """ancfgen.model.constraints.rheonomic_clamp at the node, turning by ``angle``."""
        constraints.rheonomic_clamp(cs, model.mesh, model.scene.node_index(self.node), self.angle)
