"""Element specifications: plain data that says what an element variant *is*.

A spec names the parametric directions, the nodes and their parametric positions, the nodal coordinate
vectors (position and gradients, as derivative multi-indices), the polynomial basis, the element parameters
(sizes, section and material constants), and the energy terms with their default quadrature. The physics of
each term -- its strain measures and energy density -- is a function in the variant's module that builds
SymPy expressions from the symbols that `derive` hands it.

Parametric domain: direction d runs over the unit interval given by ``domain[d]`` (e.g. x/L in [0, 1], y/H in
[-1/2, 1/2]); the physical local coordinate is ``size_d * xi_d``. A nodal vector with derivative multi-index k
is the physical derivative d^|k| r / dx^k, so its shape function scales as prod(size_d ** k_d).

Components: every nodal vector has the same ``components`` (default the first ``dim`` of x, y, z; the kernels'
Kronecker structure is S_a (x) I_D with D = len(components)). The first ``dim`` components are spatial -- a
position or a physical gradient: forces, gravity, pins, meshes and plots use them -- and any further ones are
generalized coordinates such as the rotation angle theta of a geometrically exact beam's node
(components x, y, theta). ``component_density`` names the mass-density parameter of each component (default
``density_param`` for all): M = sum_k M_s^k (x) diag(components of density k), one scalar M_s^k per distinct
density (e.g. rhoA on x, y and rhoI on theta); the spatial components share one density, the one of gravity.
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Callable
from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class EnergyTerm:
    """One term of the strain energy, integrated with its own quadrature.

    ``quantities``: derivative multi-indices (w.r.t. the parametric coordinates) of r that the energy density
    needs at a quadrature point, e.g. ((1,), (2,)) for r_x and r_xx.  ``fixed``: quantities evaluated at fixed
    parametric points instead, as (multi-index, point) pairs, e.g. (((1,), (0,)), ((1,), (1,))) for r_x at both
    ends -- for assumed-strain interpolations (a strain sampled at tying points and interpolated).
    ``quadrature``: default Gauss points per direction.  ``density``: ``density(ctx) -> sympy.Expr`` builds the
    energy density (see derive.TermContext).
    """

    name: str
    quantities: tuple[tuple[int, ...], ...]
    quadrature: tuple[int, ...]
    density: Callable
    description: str = ""
    fixed: tuple[tuple[tuple[int, ...], tuple[sp.Rational, ...]], ...] = ()


@dataclass(frozen=True)
class PointOutput:
    """Named values at a point of the element, not integrated: what stress recovery needs beyond the energy
    terms (e.g. the axial strain and curvature of an elastic line). ``values(ctx) -> {name: sympy.Expr}`` is
    built like an energy density (derive.TermContext) from the ``quantities`` at the point."""

    name: str
    quantities: tuple[tuple[int, ...], ...]
    values: Callable
    description: str = ""


@dataclass(frozen=True)
class ElementSpec:
    """What an element variant is; see the module docstring for the conventions."""

    name: str
    title: str
    reference: str
    dm_code: str | None  # Dmitrochenko-Mikkola code (dimension, nodes, vectors per node, components)
    dim: int  # components of r (2 = planar)
    directions: tuple[str, ...]  # parametric directions, e.g. ("x",) or ("x", "y")
    domain: tuple[tuple[sp.Rational, sp.Rational], ...]  # unit parametric interval per direction
    sizes: tuple[str, ...]  # element parameter that scales each direction (physical = size * xi)
    nodes: tuple[tuple[sp.Rational, ...], ...]  # parametric node positions
    node_vectors: tuple[tuple[str, tuple[int, ...]], ...]  # e.g. (("r", (0,)), ("r_x", (1,)))
    basis: tuple[tuple[int, ...], ...]  # monomial exponents in the parametric coordinates
    params: tuple[tuple[str, str], ...]  # element parameters (name, meaning), in kernel order
    density_param: str  # mass density parameter: M = density * integral(S^T S) * measure
    measure: str  # what density multiplies, e.g. "L" (per length) or "L*H*T" (per volume)
    terms: tuple[EnergyTerm, ...]
    options: dict[str, tuple[str, ...]] = field(default_factory=dict)  # option -> allowed values (1st = default)
    prebuilt: tuple[dict[str, str], ...] = ()  # option sets compiled into generated/
    notes: str = ""
    components: tuple[str, ...] = ()  # names of each nodal vector's components; () = ("x", "y", "z")[:dim]
    component_density: tuple[str, ...] = ()  # mass-density parameter per component; () = density_param for all
    outputs: tuple[PointOutput, ...] = ()  # point values for recovery (PointOutput)
    measures: tuple[str, ...] = ()  # strain measures it provides (symbolic.materials): its laws are those of these
    default_law: str = ""  # the law of a flavor that names none (one of ``laws``)
    # option subsets whose flavors need a law quadratic in E (materials.is_quadratic: a closed plane-stress
    # condensation, moduli read off the quadratic form); ({},): every flavor, so only those laws pair with it
    quadratic_laws_only: tuple[dict[str, str], ...] = ()
    # the term whose law a path-dependent law (symbolic/plasticity.py) adds its plastic part to, as the term
    # "plastic" over plastic_cells cells per direction (midpoint rule); "": the variant takes no such law
    history_term: str = ""
    plastic_cells: tuple[int, ...] = ()

    def __post_init__(self):
        """Default the components to the spatial ones; append its laws' own parameters; check the component
        densities and parameters."""
        if not self.components:
            object.__setattr__(self, "components", ("x", "y", "z")[: self.dim])
        if self.measures:
            from .materials import get_law

            own = [p for name in self.laws for p in get_law(name).own_params]
            object.__setattr__(self, "params", self.params + tuple(dict.fromkeys(own)))
        if len(self.components) < self.dim:
            raise ValueError(f"{self.name}: {len(self.components)} components for a {self.dim}D element")
        names = {p for p, _ in self.params}
        if self.component_density:
            if len(self.component_density) != len(self.components):
                raise ValueError(f"{self.name}: component_density needs one parameter per component")
            if set(self.component_density) - names:
                raise ValueError(f"{self.name}: unknown density parameters {set(self.component_density) - names}")
            if set(self.component_density[: self.dim]) != {self.density_param}:
                raise ValueError(f"{self.name}: the spatial components must have the density {self.density_param}")

    @property
    def n_components(self) -> int:
        """Components of each nodal vector (D of the kernels); the first ``dim`` are spatial."""
        return len(self.components)

    @property
    def densities(self) -> tuple[str, ...]:
        """The mass-density parameter of each component."""
        return self.component_density or (self.density_param,) * self.n_components

    @property
    def mass_densities(self) -> tuple[str, ...]:
        """The distinct densities, in order of first appearance: one scalar mass matrix each."""
        return tuple(dict.fromkeys(self.densities))

    @property
    def n_nodes(self) -> int:
        """Nodes per element."""
        return len(self.nodes)

    @property
    def n_node_vectors(self) -> int:
        """Nodal vectors per node."""
        return len(self.node_vectors)

    @property
    def n_vectors(self) -> int:
        """Nodal vectors per element (scalar shape functions)."""
        return self.n_nodes * self.n_node_vectors

    @property
    def n_dof(self) -> int:
        """Coordinates per element: nodal vectors x components."""
        return self.n_vectors * self.n_components

    @property
    def laws(self) -> tuple[str, ...]:
        """The material laws of the measures it provides, the default first (none without measures); only the
        quadratic ones when every flavor needs one (``quadratic_laws_only`` holds {})."""
        from .materials import get_law, is_quadratic, laws_for

        names = laws_for(self.measures, self.default_law) if self.measures else ()
        names = tuple(n for n in names if self.history_term or not get_law(n).history)
        return tuple(n for n in names if is_quadratic(n)) if {} in self.quadratic_laws_only else names

    def law_conditions(self) -> tuple[tuple[tuple[tuple[str, str], ...], tuple[str, ...]], ...]:
        """(option subset, the laws its flavors take) per entry of ``quadratic_laws_only``."""
        from .materials import is_quadratic

        quadratic = tuple(n for n in self.laws if is_quadratic(n))
        return tuple((tuple(sorted(sub.items())), quadratic) for sub in self.quadratic_laws_only)

    def law_params(self) -> tuple[tuple[str, tuple[str, ...]], ...]:
        """(law, the parameters only it reads) for its laws that have any (MaterialLaw.own_params)."""
        from .materials import get_law

        return tuple((n, tuple(p for p, _ in get_law(n).own_params)) for n in self.laws if get_law(n).own_params)

    def needs_quadratic_law(self, options: dict[str, str]) -> bool:
        """Whether the flavor of these (completed) options needs a law quadratic in E."""
        return any(all(options.get(k) == v for k, v in sub.items()) for sub in self.quadratic_laws_only)

    def default_options(self) -> dict[str, str]:
        """Every option at its default (the first allowed value)."""
        return {k: v[0] for k, v in self.options.items()}

    def check_options(self, options: dict[str, str]) -> dict[str, str]:
        """Complete ``options`` with defaults; raise ValueError naming a bad key or value."""
        out = self.default_options()
        for key, value in options.items():
            if key not in self.options:
                raise ValueError(f"{self.name}: unknown option {key!r}; known: {sorted(self.options)}")
            if value not in self.options[key]:
                raise ValueError(f"{self.name}: option {key} = {value!r} not in {list(self.options[key])}")
            out[key] = value
        return out

    def check_law(self, law: str | None, options: dict[str, str] | None = None) -> str | None:
        """The law of a flavor: ``law`` (None: the default), checked against ``laws`` and, with the flavor's
        completed ``options``, against ``quadratic_laws_only``; None without measures."""
        from .materials import is_quadratic

        if not self.measures:
            if law is not None:
                raise ValueError(f"{self.name}: has no continuum strain measure for a material law (law {law!r})")
            return None
        law = law or self.laws[0]
        if law not in self.laws:
            raise ValueError(f"{self.name}: material law {law!r} not one of {list(self.laws)}")
        if options is not None and self.needs_quadratic_law(options) and not is_quadratic(law):
            raise ValueError(f"{self.name}: material law {law!r} is not quadratic in the strain, and the options "
                             f"{options} need one (a plane-stress condensation S_33 = 0 in closed form)")
        return law

    def content_hash(self) -> str:
        """Hash of everything that defines the variant: the data and the source of its energy functions."""
        h = hashlib.sha256()
        h.update(repr((self.name, self.dim, self.directions, self.domain, self.sizes, self.nodes,
                       self.node_vectors, self.basis, self.params, self.density_param, self.measure,
                       sorted(self.options.items()), self.prebuilt)).encode())
        if self.components != ("x", "y", "z")[: self.dim] or self.component_density:  # only when not default
            h.update(repr((self.components, self.component_density)).encode())
        if self.measures:  # the laws it pairs with are part of what it is
            from .materials import get_law

            h.update(repr((self.measures, self.laws, self.quadratic_laws_only)).encode())
            if self.history_term:
                h.update(repr((self.history_term, self.plastic_cells)).encode())
            for name in self.laws:
                law = get_law(name)
                for f in (law.energy, law.plastic, law.update):  # a path-dependent law's too (plasticity.py)
                    if f is not None:
                        h.update(inspect.getsource(inspect.getmodule(f)).encode())
        for term in self.terms:
            h.update(repr((term.name, term.quantities, term.fixed, term.quadrature)).encode())
            h.update(inspect.getsource(inspect.getmodule(term.density)).encode())
        for out in self.outputs:
            h.update(repr((out.name, out.quantities)).encode())
            h.update(inspect.getsource(inspect.getmodule(out.values)).encode())
        return h.hexdigest()[:16]


def flavor_id(options: dict[str, str], law: str | None = None) -> str:
    """A C identifier for an option set and law, e.g. axial_strain=biot, curvature=material -> 'biot_material';
    the law takes the place of an option named "material" (hypothesis=plane_stress, svk, poisson=full ->
    'plane_stress_svk_full')."""
    named = options | ({"material": law} if law else {})
    return "_".join(named[k] for k in sorted(named)) or "default"
