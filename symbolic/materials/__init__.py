"""Material laws, one per module: each module defines ``LAW``, an energy density of the strain measure it
needs. A variant says which measures it provides (``ElementSpec.measures``); every law of those measures can be
paired with it (a flavor is a variant's option set and a law), so adding a law is one file here and its
generated output, and adding a variant copies no law.

Measures:

    green   the Green-Lagrange strain E = (F^T F - I) / 2 of a continuum (thesis eq. 2.9), 3 x 3; planar
            variants provide it under a hypothesis (mechanics.planar_energy): plane strain (E_i3 = 0) or plane
            stress (S_33 = 0, E_33 condensed out of the law's own energy, exact for laws quadratic in E_33)
    biot    the Biot strain U - I, U = sqrt(C) (C = 2 E + I): its laws are handed the Green strain like those of
            green and form U themselves, in closed form for a planar strain only (E_13 = E_23 = 0, biot.py), so
            only beam2d_full provides it (in plane strain; beam2d_linear needs a law quadratic in E)
    beam    the Green strain of a continuum beam with a linear section, over the section and on its centre line
            (the variants' term ``section``, one point across: there the strain is the section's mean value of
            its linear parts); a law of it gives ``energy`` per volume over the section and ``centreline`` per
            volume on the centre line, which the variant integrates with the section's area (timoshenko.py)

A path-dependent law (``history``: J2 plasticity, symbolic/plasticity.py) gives the elastic energy of the total
strain as ``energy`` and the plastic part of a step's incremental potential as ``plastic(E, c, h)``, with the
state h at the point; only variants with a ``history_term`` pair with it (ElementSpec).

A law's ``energy(E, c, name)`` returns Psi per reference volume from the 3 x 3 strain and the element
parameters ``c`` (SymPy symbols by name; the law reads ``params`` of them); ``name(expr)`` returns a symbol
standing for ``expr`` (an element passes ``ctx.intermediate``: derive differentiates each once, by the chain rule),
the identity by default: a non-polynomial law names its invariants (tr C, det C, ...), so that its kernels
differentiate a function of three scalars instead of the strain's entries. Parameters of its own (``own_params``, e.g.
Mooney-Rivlin's c01) are appended to the parameters of every variant that pairs with it. A law quadratic in E
(``is_quadratic``) has a closed plane-stress form and constant moduli; the others (neo-Hookean, Mooney-Rivlin,
Biot) pair only with the option sets of a variant that do not need one (``ElementSpec.quadratic_laws_only``).
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

MEASURES = ("green", "biot", "beam")


@dataclass(frozen=True)
class MaterialLaw:
    """A material law: an energy density of one strain measure."""

    name: str
    title: str
    reference: str
    measure: str  # one of MEASURES
    params: tuple[str, ...]  # the element parameters it reads
    energy: Callable[..., sp.Expr]  # Psi(E, c, name=same), E 3 x 3 (module docstring)
    notes: str = ""
    own_params: tuple[tuple[str, str], ...] = ()  # (name, meaning) of parameters only this law reads
    # path-dependent laws (symbolic/plasticity.py): the state at each point, the plastic part phi(E, c, h) of the
    # step's incremental potential (integrated over plastic cells), the return map update(E, c, h) -> {new
    # state, "plastic_work"}, and whether the state is re-evaluated after each Newton iteration (iterate: the
    # thesis's update with an elastic tangent) or fixed over a step (the consistent return)
    # the volumetric part of the energy (the terms of the bulk modulus) for selective reduced integration;
    # None: no split
    volumetric: Callable[..., sp.Expr] | None = None
    # measure beam: the energy per volume on the centre line (the section's mean strain), None: none
    centreline: Callable[..., sp.Expr] | None = None
    history: tuple[str, ...] = ()
    plastic: Callable[..., sp.Expr] | None = None
    update: Callable[..., dict[str, sp.Expr]] | None = None
    iterate: bool = False

    def __post_init__(self) -> None:
        """ValueError for a measure not in MEASURES."""
        if self.measure not in MEASURES:
            raise ValueError(f"material law {self.name}: unknown measure {self.measure!r}; known: {MEASURES}")


def same(expr: sp.Expr) -> sp.Expr:
    """The default ``name`` of a law's energy: the expression itself."""
    return expr


def det3(C: sp.Matrix) -> sp.Expr:
    """det C of a 3 x 3 by cofactors, its entries kept whole: SymPy's default (Bareiss) expands them, which made
    a neo-Hookean beam3243 kernel 7x slower to derive and its point Hessian about 6x the operations."""
    return (C[0, 0] * (C[1, 1] * C[2, 2] - C[1, 2] * C[2, 1]) - C[0, 1] * (C[1, 0] * C[2, 2] - C[1, 2] * C[2, 0])
            + C[0, 2] * (C[1, 0] * C[2, 1] - C[1, 1] * C[2, 0]))


@cache
def is_quadratic(name: str) -> bool:
    """Whether the law's Psi is a polynomial of degree <= 2 in the strain components (St. Venant-Kirchhoff
    type: closed plane-stress condensation, moduli read off its quadratic form)."""
    law = get_law(name)
    if law.history:  # its plastic part is not (a max(f, 0)^2 term)
        return False
    e = sp.symbols("e11 e12 e13 e22 e23 e33", real=True)
    if law.measure == "biot":  # a planar strain (biot.py)
        e = (e[0], e[1], sp.Integer(0), e[3], sp.Integer(0), e[5])
    E = sp.Matrix([[e[0], e[1], e[2]], [e[1], e[3], e[4]], [e[2], e[4], e[5]]])
    c = {p: sp.Symbol(p, positive=True) for p in (*law.params, *(q for q, _ in law.own_params))}
    psi = law.energy(E, c) + (law.centreline(E, c) if law.centreline is not None else 0)
    try:
        return sp.Poly(psi, *[x for x in e if x != 0]).total_degree() <= 2
    except sp.PolynomialError:
        return False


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
