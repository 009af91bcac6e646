"""``kind = "transverse_fibres"``: |r_y| = 1 at the nodes (Matikainen et al. 2009, eq. 3.13)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model import constraints
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint
from ancfgen.scene.keys import NODES, Key, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints


@dataclass(frozen=True)
class TransverseFibres(Joint):
    """|r_y| = 1 at the nodes (None: every node)."""

    kind: ClassVar[str] = "transverse_fibres"
    order: ClassVar[int] = 3
    forms: ClassVar[tuple[Table, ...]] = (Table("joint", (
        Key("nodes", NODES, '"all" (the default: every node) or a list of node indices', None),),
        "|r_y| = 1 at the nodes (Matikainen et al. 2009, eq. 3.13); elements with a gradient r_y only",
        'kind = "transverse_fibres"'),)

    nodes: tuple[int, ...] | None = None

    def check(self, checks: Checks, where: str) -> None:
        """The element has r_y; the nodes in range."""
        if "r_y" not in checks.info.vector_names:
            checks.fail(f"{where}.kind", f"transverse_fibres needs the gradient r_y, which {checks.info.name} "
                        f"has not")
        for n in self.nodes or ():
            checks.node(f"{where}.nodes", n)

    def build(self, model: Built, cs: Constraints) -> None:
        """unit_length on r_y at each node (every node when ``nodes`` is None)."""
        nodes = None if self.nodes is None else [model.scene.node_index(n) for n in self.nodes]
        constraints.transverse_fibres(cs, model.mesh, nodes)
