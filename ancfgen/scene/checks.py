"""The checks of a scene that need more than one key: node ranges, nodal vectors and components of the chosen
element, body names, sizes of vectors that the element decides. ``Scene.validate`` makes one ``Checks`` and
hands it to every part of the scene (and to each joint kind, ancfgen.scene.joints)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NoReturn

from ancfgen.kernels.variants import VariantInfo


@dataclass(frozen=True)
class Checks:
    """``fail(key, why)`` raises the SceneError naming the file and the key."""

    fail: Callable[[str, str], NoReturn]
    info: VariantInfo  # the scene's element variant
    n_nodes: int
    bodies: tuple[str, ...]  # the [[body]] names

    @property
    def components(self) -> tuple[str, ...]:
        """The components of a nodal vector of the element."""
        return self.info.components

    def node(self, key: str, n: int | None) -> None:
        """A node given and in range (-n_nodes <= n < n_nodes)."""
        if n is None:
            self.fail(key, "missing value")
        if not -self.n_nodes <= n < self.n_nodes:
            self.fail(key, f"node {n} out of range: the mesh has {self.n_nodes} nodes (0..{self.n_nodes - 1})")

    def same_node(self, a: int, b: int) -> bool:
        """Whether two node indices (negative ones count from the end) name the same node."""
        return a % self.n_nodes == b % self.n_nodes

    def vector(self, key: str, v: str) -> None:
        """A nodal vector of the element."""
        vectors = list(self.info.vector_names)
        if v not in vectors:
            self.fail(key, f"{v!r} is not a nodal vector of {self.info.name}; known: {vectors}")

    def component(self, key: str, c: str) -> None:
        """A component of the element's nodal vectors."""
        if c not in self.components:
            self.fail(key, f"must be one of {list(self.components)}, got {c!r}")

    def body(self, key: str, name: str) -> None:
        """A [[body]] name."""
        if name not in self.bodies:
            self.fail(key, f"unknown body {name!r}; bodies: {list(self.bodies)}")

    def size(self, key: str, value: tuple[float, ...] | None, n: int) -> None:
        """A vector of n components (the element's dimension, or 2 for the planar bodies); None passes."""
        if value is not None and len(value) != n:
            self.fail(key, f"expected {n} components, got {len(value)}")
