"""The [[joint]] kinds of a scene, one module each: its record (a frozen dataclass), its scene keys (its part of
the schema, ``forms``), its checks (``check``, from Scene.validate) and its build (``build``: its constraints,
from Model.from_scene).

A kind registers itself by subclassing ``Joint`` with a ``kind``; ``kinds()`` imports every module of this
package, so adding a kind is adding its module (and, for a new constraint type, its g(e, t) in
symbolic/constraints.py).
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

from ancfgen.model.profiles import ConstantRate, Harmonic, Profile, SpinUp
from ancfgen.scene.checks import Checks
from ancfgen.scene.keys import NUMBER, REQUIRED, TABLE, Choice, Key, Reader, Table

if TYPE_CHECKING:
    from ancfgen.model.assembly import Assembly
    from ancfgen.model.constraints import Constraints
    from ancfgen.model.element import ElementType
    from ancfgen.model.mesh import Mesh


class _Indices(Protocol):
    def node_index(self, node: int) -> int:
        """The node's index from 0 (a negative one counts from the end)."""

    def body_index(self, name: str) -> int:
        """The index of the [[body]] called ``name``."""


class Built(Protocol):
    """What a joint's build reads of the model being built (ancfgen.scene.build.Model)."""

    @property
    def scene(self) -> _Indices:
        """The scene: its node and body indices."""

    @property
    def mesh(self) -> Mesh:
        """The line mesh."""

    @property
    def element(self) -> ElementType:
        """The element type of the mesh."""

    @property
    def assembly(self) -> Assembly:
        """The assembly (the bodies' DOFs and initial coordinates)."""

_KINDS: dict[str, type[Joint]] = {}


class Joint:
    """A [[joint]] kind. Subclasses set ``kind`` and ``forms`` (the key tables; several when a key chooses
    the form, e.g. prescribe on a node or on a body) and implement ``check`` and ``build``."""

    kind: ClassVar[str]
    forms: ClassVar[tuple[Table, ...]]
    order: ClassVar[int] = 100  # where the docs and the "must be one of" message list it

    def __init_subclass__(cls, **kwargs: Any) -> None:
        """Register the kind; TypeError for a kind defined twice."""
        super().__init_subclass__(**kwargs)
        if cls.kind in _KINDS:
            raise TypeError(f"joint kind {cls.kind!r} is defined twice: {_KINDS[cls.kind]} and {cls}")
        _KINDS[cls.kind] = cls

    @classmethod
    def read(cls, reader: Reader, data: dict, where: str) -> Joint:
        """From the TOML table (its only form by default)."""
        return cls(**reader.read(cls.forms[0], data, where, {"kind"}))

    def check(self, checks: Checks, where: str) -> None:
        """The checks that need the whole scene (node ranges, vector names, bodies)."""
        raise NotImplementedError

    def build(self, model: Built, cs: Constraints) -> None:
        """Add its constraints to ``cs``; ConstraintError for an impossible one."""
        raise NotImplementedError


@cache
def kinds() -> dict[str, type[Joint]]:
    """Every joint kind by its scene name (the modules of this package, imported once)."""
    for module in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{module.name}")
    return dict(sorted(_KINDS.items(), key=lambda kv: (kv[1].order, kv[0])))


@dataclass(frozen=True)
class Offset:
    """value + motion(t): the parameter of a prescribed coordinate."""

    value: float
    motion: Profile | None = None

    def __call__(self, t: float) -> float:
        """value + motion(t)."""
        return self.value + (self.motion(t) if self.motion is not None else 0.0)


# the profiles of a joint angle or motion (ancfgen.model.profiles; each starts at f(0) = 0)
PROFILES = Choice("profile", {
    "spin_up": Table("profile", (Key("omega_s", NUMBER, "the final rate ω_s", unit="rad/s"),
                                 Key("T_s", NUMBER, "the duration T_s of the spin-up", unit="s", low=0)),
                     "(ω_s/T_s)(t²/2 + (T_s/2π)²(cos(2πt/T_s) − 1)) for t < T_s, then ω_s t − ω_s T_s/2 "
                     "(Simo & Vu-Quoc's spin-up)", 'kind = "spin_up"', SpinUp),
    "constant_rate": Table("profile", (Key("omega", NUMBER, "the rate ω", unit="rad/s or m/s"),),
                           "ω t", 'kind = "constant_rate"', ConstantRate),
    "harmonic": Table("profile", (Key("amplitude", NUMBER, "the amplitude a", unit="rad or m"),
                                  Key("frequency", NUMBER, "the frequency f", unit="Hz", low=0)),
                      "a (1 − cos(2π f t)) (starts at rest)", 'kind = "harmonic"', Harmonic),
}, "a motion f(t) of a joint (ancfgen.model.profiles; each starts at f(0) = 0)", noun="profile")


def profile_key(name: str, meaning: str, default: Any = REQUIRED) -> Key:
    """A key whose value is a profile table, e.g. ``angle = { kind = "spin_up", omega_s = 6.0, T_s = 15.0 }``."""
    return Key(name, TABLE, meaning, default, choice=PROFILES)
