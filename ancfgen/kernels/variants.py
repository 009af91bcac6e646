"""The element variants the kernels provide, as typed records read from their emitted metadata.

``generated/<variant>.json`` (and the ``.json`` of an on-demand cache entry) is written by
``ancfgen.symbolic.emit`` from the variant's spec; this module is its one reader. The variants are the files
in ``generated/`` (one per spec module in ``symbolic/elements/``: the derivation's registry), so adding a
variant adds no name to any list here.

Option checking lives here too, once: ``VariantInfo.complete_options`` (and ``complete_law`` for the material
law, the variant's other axis) fills in the defaults and raises ``OptionError`` naming the option; the element,
the scene reader and the kernel cache all call it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache
from importlib import resources
from typing import Any


class OptionError(ValueError):
    """An option the variant does not define, or a value it does not allow; ``key`` names the option."""

    def __init__(self, variant: str, key: str, message: str):
        """The message reads ``element <variant>: option <key>: <message>``."""
        super().__init__(f"element {variant}: option {key}: {message}")
        self.variant, self.key, self.reason = variant, key, message


@dataclass(frozen=True)
class TermInfo:
    """One energy term of a flavor: the derivative multi-indices it interpolates at each point
    (``quantities``), the ones at fixed points (``fixed``: (multi-index, point)), its point-function sizes and
    operation counts, and its default Gauss points per direction."""

    name: str
    quantities: tuple[tuple[int, ...], ...]
    fixed: tuple[tuple[tuple[int, ...], tuple[float, ...]], ...]
    n_m: int  # table rows: quantities, then fixed quantities
    n_q: int  # interpolated values per point (n_m * components)
    n_p: int  # point parameters per point
    default_quadrature: tuple[int, ...]
    ops_psi: int
    ops_grad: int
    ops_hess: int
    flops_interp: int
    flops_force: int
    flops_tangent: int
    rule: str = "gauss"  # "cells": the points are the centres of equal cells (a path-dependent law's plastic term)
    n_history: int = 0  # the state per point: the last n_history point parameters
    update: tuple[str, ...] = ()  # what the term's update kernel returns per point (the state, then extras)
    iterate: bool = False  # the state is re-evaluated after every Newton iteration (the thesis's update)

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> TermInfo:
        """From one entry of a flavor's ``terms`` in the metadata."""
        return cls(d["name"], tuple(tuple(q) for q in d["quantities"]),
                   tuple((tuple(m), tuple(float(x) for x in at)) for m, at in d["fixed"]), d["n_m"], d["n_q"],
                   d["n_p"], tuple(d["default_quadrature"]), d["ops_psi"], d["ops_grad"], d["ops_hess"],
                   d["flops_interp"], d["flops_force"], d["flops_tangent"], d.get("rule", "gauss"),
                   d.get("n_history", 0), tuple(d.get("update", ())), bool(d.get("iterate", False)))


@dataclass(frozen=True)
class OutputInfo:
    """Named values at a point (recovery; the binding's ``output_<flavor>_<name>``)."""

    name: str
    quantities: tuple[tuple[int, ...], ...]
    values: tuple[str, ...]
    n_q: int


@dataclass(frozen=True)
class GramTermInfo:
    """A term's Gram form (the binding's ``gram_<flavor>_<term>``): n_A + n_B + 1 values per point."""

    name: str
    n_m: int
    n_A: int
    n_B: int


@dataclass(frozen=True)
class PreintInfo:
    """The preint kernel of a flavor: every term's Gram form, and the doubles per element of its tensors."""

    terms: tuple[GramTermInfo, ...]
    n_pack: int


@dataclass(frozen=True)
class FlavorInfo:
    """A flavor: one option set and law of a variant with its own kernels (``id``: the C name part), its
    recovery outputs and strategies (``preint`` None: ``preint_refused`` says why; ``closed_form``: built into
    this module; ``closed_form_refused``: why it cannot be, or None)."""

    id: str
    options: dict[str, str]
    law: str | None  # the material law (None: a variant without continuum strain measures)
    terms: tuple[TermInfo, ...]
    outputs: tuple[OutputInfo, ...] = ()
    preint: PreintInfo | None = None
    preint_refused: str | None = None
    closed_form: bool = False
    closed_form_refused: str | None = None
    discrete_gradient: bool = False  # the energy-momentum scheme's kernel dg_<id> (symbolic/discrete_gradient.py)
    discrete_gradient_refused: str | None = None

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> FlavorInfo:
        """From one entry of ``flavors`` in the metadata."""
        pre = d.get("preint")
        return cls(d["id"], dict(d["options"]), d.get("law"), tuple(TermInfo.from_json(t) for t in d["terms"]),
                   tuple(OutputInfo(o["name"], tuple(tuple(q) for q in o["quantities"]), tuple(o["values"]), o["n_q"])
                         for o in d.get("outputs", [])),
                   PreintInfo(tuple(GramTermInfo(g["name"], g["n_m"], g["n_A"], g["n_B"]) for g in pre["terms"]),
                              pre["n_pack"]) if pre else None,
                   d.get("preint_refused"), bool(d.get("closed_form", False)), d.get("closed_form_refused"),
                   bool(d.get("discrete_gradient", False)), d.get("discrete_gradient_refused"))


@dataclass(frozen=True)
class VariantInfo:
    """What the derivation says of a variant (see ancfgen.symbolic.spec.ElementSpec for the conventions)."""

    name: str
    title: str
    spec_hash: str
    dim: int  # spatial dimension: the first dim components of each nodal vector are spatial
    components: tuple[str, ...]  # of every nodal vector (x, y[, z], then e.g. a rotation angle theta)
    mass_densities: tuple[str | None, ...]  # one scalar mass matrix each; (None,): the one density
    component_mass: tuple[int, ...]  # per component: index into mass_densities
    n_nodes: int
    n_vectors: int  # nodal vectors per element (scalar shape functions)
    n_dof: int
    directions: tuple[str, ...]  # parametric directions
    domain: tuple[tuple[float, float], ...]  # parametric interval per direction
    node_vectors: tuple[tuple[str, tuple[int, ...]], ...]  # (name, derivative multi-index) per node
    params: tuple[str, ...]  # element parameters, in kernel order
    sizes: tuple[str, ...]  # the parameter that scales each parametric direction (physical = size * xi)
    basis: tuple[tuple[int, ...], ...]  # monomial exponents
    shape_coefficients: tuple[tuple[str, ...], ...]  # N_a = sum_j C[a][j] basis_j, exact rationals as text
    options: dict[str, tuple[str, ...]]  # option -> allowed values, the first is the default
    laws: tuple[str, ...]  # the material laws it pairs with, the default first (none: no continuum measure)
    flavors: tuple[FlavorInfo, ...]  # the (option set, law) pairs with kernels in this module
    # (option subset, the laws its flavors take): flavors that need a law quadratic in the strain
    law_conditions: tuple[tuple[dict[str, str], tuple[str, ...]], ...] = ()
    law_params: dict[str, tuple[str, ...]] = field(default_factory=dict)  # law -> the parameters only it reads
    node_positions: tuple[tuple[float, ...], ...] = ()  # parametric position of each node
    plastic_laws: tuple[str, ...] = ()  # its laws with a state at points: their flavors add the term "plastic"

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> VariantInfo:
        """From the metadata ``<variant>.json`` (components and mass densities written only where not the default)."""
        dim = d["dim"]
        components = tuple(d.get("components", ("x", "y", "z")[:dim]))  # written only where not the default
        return cls(
            name=d["name"], title=d["title"], spec_hash=d["spec_hash"], dim=dim, components=components,
            mass_densities=tuple(d.get("mass_densities", [None])),
            component_mass=tuple(d.get("component_mass", [0] * len(components))),
            n_nodes=d["n_nodes"], n_vectors=d["n_vectors"], n_dof=d["n_dof"], directions=tuple(d["directions"]),
            domain=tuple((float(lo), float(hi)) for lo, hi in d["domain"]),
            node_vectors=tuple((v, tuple(k)) for v, k in d["node_vectors"]), params=tuple(d["params"]),
            sizes=tuple(d["sizes"]),
            basis=tuple(tuple(b) for b in d["basis"]),
            shape_coefficients=tuple(tuple(row) for row in d["shape_coefficients"]),
            options={k: tuple(v) for k, v in d["options"].items()}, laws=tuple(d.get("laws", ())),
            flavors=tuple(FlavorInfo.from_json(f) for f in d["flavors"]),
            law_conditions=tuple((dict(c["options"]), tuple(c["laws"])) for c in d.get("law_conditions", ())),
            law_params={k: tuple(v) for k, v in d.get("law_params", {}).items()},
            node_positions=tuple(tuple(float(Fraction(x)) for x in node) for node in d.get("nodes", ())),
            plastic_laws=tuple(d.get("plastic_laws", ())))

    @property
    def n_components(self) -> int:
        """Components per nodal vector."""
        return len(self.components)

    @property
    def vector_names(self) -> tuple[str, ...]:
        """The nodal vectors of a node, e.g. ("r", "r_x", "r_y")."""
        return tuple(v for v, _ in self.node_vectors)

    def vector_orders(self) -> tuple[tuple[int, ...], ...]:
        """Per nodal vector of the element (all nodes): its derivative multi-index."""
        nv = len(self.node_vectors)
        return tuple(self.node_vectors[a % nv][1] for a in range(self.n_vectors))

    def default_options(self) -> dict[str, str]:
        """Every option at its default (the first allowed value)."""
        return {k: v[0] for k, v in self.options.items()}

    def complete_options(self, options: dict[str, str] | None = None) -> dict[str, str]:
        """``options`` completed with the defaults; OptionError for an unknown option or value."""
        out = self.default_options()
        for key, value in (options or {}).items():
            if key not in self.options:
                raise OptionError(self.name, key, f"unknown option of {self.name}; known: {sorted(self.options)}")
            if value not in self.options[key]:
                raise OptionError(self.name, key, f"{value!r} is not one of {list(self.options[key])}")
            out[key] = value
        return out

    def complete_law(self, law: str | None = None, options: dict[str, str] | None = None) -> str | None:
        """The material law: ``law`` or the default; OptionError (key "law") for a law the variant does not pair
        with (with the completed ``options``: nor those options' flavors, ``law_conditions``), or any law for a
        variant without continuum strain measures."""
        if not self.laws:
            if law is not None:
                raise OptionError(self.name, "law", f"{self.name} has no continuum strain measure, so no material "
                                                    f"law (its energy is written in its own stiffnesses); got {law!r}")
            return None
        if law is None:
            return self.laws[0]
        for sub, names in self.law_conditions:
            if law not in names and all((options or {}).get(k) == v for k, v in sub.items()):
                where = " with " + ", ".join(f"{k} = {v}" for k, v in sub.items()) if sub else ""
                raise OptionError(self.name, "law", f"{law!r} is not quadratic in the strain, and {self.name}{where} "
                                                    f"needs a law that is (a closed plane-stress condensation "
                                                    f"S_33 = 0, or moduli read off a quadratic form): one of "
                                                    f"{list(names)}")
        if law not in self.laws:
            raise OptionError(self.name, "law", f"{law!r} is not one of {list(self.laws)}")
        return law

    def law_reads(self, law: str | None) -> tuple[str, ...]:
        """The parameters a flavor of ``law`` (None: the default) reads: ``params`` without the other laws' own
        (``law_params``)."""
        law = law or (self.laws[0] if self.laws else None)
        others = {p for other, names in self.law_params.items() if other != law for p in names}
        own = set(self.law_params.get(law or "", ()))
        return tuple(p for p in self.params if p not in others or p in own)

    def flavor(self, options: dict[str, str], law: str | None = None) -> FlavorInfo | None:
        """The flavor of exactly these (completed) options and law in this module, or None (not prebuilt)."""
        return next((f for f in self.flavors if f.options == options and f.law == law), None)

    def term_names(self, law: str | None = None) -> dict[str, int]:
        """Every term of the prebuilt flavors -> its number of quadrature directions (a flavor that is not
        prebuilt has its terms among these: a term whose density vanishes is dropped; a path-dependent ``law``,
        one of ``plastic_laws``, adds the term "plastic", its cells)."""
        names = {t.name: len(self.directions) for f in self.flavors for t in f.terms}
        return names | ({"plastic": len(self.directions)} if law in self.plastic_laws else {})


def available_variants() -> list[str]:
    """Variants with kernels in ancfgen.generated."""
    return sorted(p.name.removesuffix(".json") for p in resources.files("ancfgen.generated").iterdir()
                  if p.name.endswith(".json"))


@cache
def variant_info(variant: str) -> VariantInfo:
    """The prebuilt metadata of ``variant``; KeyError naming the known ones."""
    if variant not in available_variants():
        raise KeyError(f"unknown element variant {variant!r}; known: {', '.join(available_variants())}")
    return VariantInfo.from_json(json.loads(resources.files("ancfgen.generated").joinpath(f"{variant}.json").read_text()))
