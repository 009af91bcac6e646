"""``kind = "prescribe"``: one coordinate equal to value + motion(t) -- a nodal one (``node``, ``vector``,
``component``) or one of a rigid body's (``body``, ``coordinate`` = x, y or theta; theta's value in radians)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from ancfgen.model import constraints
from ancfgen.model.profiles import Profile
from ancfgen.scene.checks import Checks
from ancfgen.scene.joints import Built, Joint, Offset, profile_key
from ancfgen.scene.keys import INTEGER, NUMBER, STRING, Key, Reader, Table

if TYPE_CHECKING:
    from ancfgen.model.constraints import Constraints

BODY_COORDINATES = ("x", "y", "theta")
_VALUE = Key("value", NUMBER, "the coordinate's value (default: its reference value; m, or rad for theta)", None)
_MOTION = profile_key("motion", "added to the value (default: none)", None)
_COORDINATE = Key("coordinate", STRING, "the body coordinate", choices=BODY_COORDINATES)


@dataclass(frozen=True)
class Prescribe(Joint):
    """One coordinate: value (default its reference value) + motion(t)."""

    kind: ClassVar[str] = "prescribe"
    order: ClassVar[int] = 4
    forms: ClassVar[tuple[Table, ...]] = (
        Table("joint", (Key("node", INTEGER, "the node"),
                        Key("vector", STRING, "its nodal vector", "r"),
                        Key("component", STRING, "the component of that vector (x, y[, z], or theta of a "
                                                 "geometrically exact beam)"),
                        _VALUE, _MOTION),
              "one nodal coordinate equal to value + motion(t)", 'kind = "prescribe", node = ...'),
        Table("joint", (Key("body", STRING, "the body's name"), _COORDINATE, _VALUE, _MOTION),
              "one body coordinate equal to value + motion(t), e.g. a slider's guide",
              'kind = "prescribe", body = ...'))

    node: int | None
    vector: str = "r"
    component: str = "x"
    value: float | None = None
    motion: Profile | None = None
    body: str | None = None
    coordinate: str | None = None

    @classmethod
    def read(cls, reader: Reader, data: dict, where: str) -> Prescribe:
        """The node form, or the body form when ``body`` is given."""
        if "body" not in data:
            return cls(**reader.read(cls.forms[0], data, where, {"kind"}))
        if "node" in data:
            reader.fail(where, "give either node (with vector and component) or body (with coordinate), not both")
        return cls(None, **reader.read(cls.forms[1], data, where, {"kind"}))

    def check(self, checks: Checks, where: str) -> None:
        """One of the two forms: a body coordinate, or a node's vector and component."""
        if self.body is not None:
            checks.body(f"{where}.body", self.body)
            if self.node is not None:
                checks.fail(where, "give either node (with vector and component) or body (with coordinate), "
                            "not both")
            if self.coordinate is None:
                checks.fail(f"{where}.coordinate", "missing value")
            why = _COORDINATE.violation(self.coordinate)
            if why:
                checks.fail(f"{where}.coordinate", why)
            return
        if self.coordinate is not None:
            checks.fail(f"{where}.coordinate", "a body coordinate needs body = <name>; a nodal one is given by "
                        "node, vector and component")
        checks.node(f"{where}.node", self.node)
        checks.vector(f"{where}.vector", self.vector)
        checks.component(f"{where}.component", self.component)

    def build(self, model: Built, cs: Constraints) -> None:
        """A coordinate constraint: the reference value (or ``value``) + ``motion(t)``."""
        if self.body is not None:
            k = model.scene.body_index(self.body)
            c = BODY_COORDINATES.index(self.coordinate)
            value = model.assembly.bodies[k].coordinates[c] if self.value is None else self.value
            cs.add("coordinate", [model.assembly.body_dofs(k)[c]], [Offset(float(value), self.motion)],
                   label=f"prescribe body {self.body} {self.coordinate}")
            return
        mesh, element = model.mesh, model.element
        assert self.node is not None  # the node form (check)
        k, comp = model.scene.node_index(self.node), element.components.index(self.component)
        value = mesh.nodes[k, element.vector_index(self.vector), comp] if self.value is None else self.value
        constraints.prescribe(cs, mesh, k, self.vector, comp, Offset(float(value), self.motion))
