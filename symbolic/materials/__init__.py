"""Material laws, one per module: each module defines ``LAW``, an energy density of the strain measure it
needs. A variant says which measures it provides (``ElementSpec.measures``); every law of those measures can be
paired with it (a flavor is a variant's option set and a law), so adding a law is one file here and its
generated output, and adding a variant copies no law.

Measures:

    green   the Green-Lagrange strain E = (F^T F - I) / 2 of a continuum (thesis eq. 2.9), 3 x 3; planar
            variants provide it under a hypothesis (mechanics.planar_energy): plane strain (E_i3 = 0) or plane
            stress (S_33 = 0, E_33 condensed out of the law's own energy, exact for laws quadratic in E_33)

A law's ``energy(E, c)`` returns Psi per reference volume from the 3 x 3 strain and the element parameters
``c`` (SymPy symbols by name; the law reads ``params`` of them).
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

MEASURES = ("green",)


@dataclass(frozen=True)
class MaterialLaw:
    """A material law: an energy density of one strain measure."""

    name: str
    title: str
    reference: str
    measure: str  # one of MEASURES
    params: tuple[str, ...]  # the element parameters it reads
    energy: Callable[[sp.Matrix, dict[str, sp.Expr]], sp.Expr]  # Psi(E; c), E 3 x 3
    notes: str = ""

    def __post_init__(self) -> None:
        """ValueError for a measure not in MEASURES."""
        if self.measure not in MEASURES:
            raise ValueError(f"material law {self.name}: unknown measure {self.measure!r}; known: {MEASURES}")


@cache
def laws() -> dict[str, MaterialLaw]:
    """Every law of this package, by name (its modules, in alphabetical order)."""
    out = {}
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        law = importlib.import_module(f"{__name__}.{info.name}").LAW
        if law.name != info.name:
            raise ValueError(f"material law module {info.name} defines LAW named {law.name!r}")
        out[law.name] = law
    return out


def get_law(name: str) -> MaterialLaw:
    """The law called ``name``; KeyError naming the known ones."""
    if name not in laws():
        raise KeyError(f"unknown material law {name!r}; known: {', '.join(laws())}")
    return laws()[name]


def laws_for(measures: tuple[str, ...], default: str = "") -> tuple[str, ...]:
    """The names of the laws of ``measures``, ``default`` first."""
    names = [n for n, law in laws().items() if law.measure in measures]
    if default:
        if default not in names:
            raise ValueError(f"default law {default!r} is not a law of the measures {measures}: {names}")
        names.remove(default)
        names.insert(0, default)
    return tuple(names)
