"""Specialized kernels: one ElementType's kernels with its quadrature rule and/or element parameters compiled
in as constants (issue 5 item 5), built on demand by ancfgen.kernels.cache.

    el = ElementType(variant, options, quadrature, specialize=Specialization(quadrature=True,
                                                                             constants=(("EA", 1e7),)))
    el = ElementType(variant).specialized(mesh.params[0], quadrature=True, fold="section")

Fixed quadrature: every term's point count, table of shape-function derivatives and weights become static
const arrays of the eval kernel, so its loop bounds and table entries are compile-time constants. The C
signatures do not change (the compiled stepper calls the same ``<variant>_<flavor>_eval_batch``): the eval
kernel does not read the runtime ``np_``, ``tab_`` and ``w_`` arguments of a fixed term. The rule is the
element's own (its ``quadrature`` and ``section``), so ElementType always passes the same arrays; the setup
kernel (once per mesh) still reads them, with the points, to compute the point parameters.

Folded parameters: the values are substituted into the SymPy expressions (as the exact rationals of the
binary floats) before differentiation and CSE (symbolic.derive.folding), so the C holds literals.
``fold="section"`` folds every parameter but the element length L (a constant section and material),
``fold="all"`` also L (a uniform mesh). The kernels still receive the ``c`` rows; ElementType.setup (when a
mesh is assembled) raises unless every element's row equals the folded values exactly.

Not options, because there is nothing to drop: gravity is its own kernel (``<variant>_gravity``, evaluated
once when the loads are assembled), never part of the per-iteration eval kernels; "plane stress only" is
what an on-demand build of one flavor (option set and law) already is (``ElementType(..., jit=True)``).

The jit cache key holds the sha256 of ``payload()`` (the folded values and the compiled rules), so two
specializations never share an entry.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol, TypedDict

import numpy as np

FOLD_LEVELS = ("none", "section", "all")


class RuleTerm(Protocol):
    """What a compiled-in rule is read from: a term of the element (ancfgen.model.element.Term)."""

    @property
    def name(self) -> str:
        """The energy term."""

    @property
    def table(self) -> np.ndarray:
        """(n_points, n_rows, n_vectors): the shape-function derivatives at the points."""

    @property
    def weights(self) -> np.ndarray:
        """(n_points,)."""


class Rule(TypedDict):
    """One term's rule as compiled in: the shape-function table (n_points, n_rows, n_vectors) and the weights."""

    table: list[list[list[float]]]
    weights: list[float]


class Payload(TypedDict, total=False):
    """``Specialization.payload()``: what the kernel cache renders and hashes (a key absent: nothing folded of
    that kind)."""

    constants: dict[str, float]  # parameter name -> folded value
    rules: dict[str, Rule]  # term name -> its compiled-in rule


@dataclass(frozen=True)
class Specialization:
    """What a specialized kernel compiles in: the element's quadrature rule (``quadrature``) and the
    parameter values ``constants`` ((name, value) pairs)."""

    quadrature: bool = False
    constants: tuple[tuple[str, float], ...] = ()

    def __post_init__(self) -> None:
        """Reject a parameter folded twice; store the constants sorted by name, as (str, float)."""
        names = [n for n, _ in self.constants]
        if len(set(names)) != len(names):
            raise ValueError(f"specialization: a parameter is folded twice: {names}")
        object.__setattr__(self, "constants", tuple(sorted((str(n), float(v)) for n, v in self.constants)))

    @classmethod
    def of(cls, params: Sequence[str], c_row: Iterable[float] | None = None, *, quadrature: bool = True,
           fold: str | Iterable[str] = "section") -> Specialization:
        """From one row of element parameters (ordered like ``params``): fold "none", "section" (all but the
        length L), "all", or the named parameters."""
        if isinstance(fold, str):
            if fold not in FOLD_LEVELS:
                raise ValueError(f"specialization: fold {fold!r} not one of {list(FOLD_LEVELS)} or a list of "
                                 f"parameters {list(params)}")
            names = {"none": [], "section": [p for p in params if p != "L"], "all": list(params)}[fold]
        else:
            names = list(fold)
            unknown = set(names) - set(params)
            if unknown:
                raise ValueError(f"specialization: cannot fold unknown parameters {sorted(unknown)}; "
                                 f"known: {list(params)}")
        if names and c_row is None:
            raise ValueError(f"specialization: folding {names} needs a row of element parameters")
        row = [] if c_row is None else [float(v) for v in c_row]
        if names and len(row) != len(params):
            raise ValueError(f"specialization: the parameter row has {len(row)} values, expected {len(params)} "
                             f"({list(params)})")
        return cls(quadrature, tuple((n, row[list(params).index(n)]) for n in names))

    def __bool__(self) -> bool:
        """True when anything is compiled in."""
        return self.quadrature or bool(self.constants)

    def payload(self, terms: Sequence[RuleTerm]) -> Payload:
        """What the kernel cache (ancfgen.kernels.cache) renders and hashes: {"constants": {name: value},
        "rules": {term: {"table", "weights"}}} (the rules from the element's Terms)."""
        out: Payload = {}
        if self.constants:
            out["constants"] = dict(self.constants)
        if self.quadrature:
            out["rules"] = {t.name: {"table": t.table.tolist(), "weights": t.weights.tolist()} for t in terms}
        return out

    def check(self, variant: str, params: Sequence[str], c: np.ndarray) -> None:
        """Raise unless every row of ``c`` holds exactly the folded values."""
        c = np.asarray(c, dtype=float)
        for name, value in self.constants:
            column = c[:, list(params).index(name)]
            bad = np.flatnonzero(column != value)
            if len(bad):
                raise ValueError(f"element {variant}: the kernels are specialized with {name} = {value!r} folded "
                                 f"in, but element {bad[0]} has {name} = {float(column[bad[0]])!r} ({len(bad)} of "
                                 f"{len(c)} elements differ); specialize from this mesh's parameters or fold "
                                 f"fewer")

    def describe(self) -> str:
        """e.g. "quadrature + EA, EI, rhoA" (for logs and reports)."""
        parts = (["quadrature"] if self.quadrature else []) + ([", ".join(n for n, _ in self.constants)]
                                                               if self.constants else [])
        return " + ".join(parts) or "none"
