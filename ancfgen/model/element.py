"""A compiled element variant with a chosen option set, material law and quadrature.

Reads ``generated/<variant>.json`` (what the derivation produced) and binds ``<variant>_binding``. The
quadrature is a runtime choice: tables of parametric shape-function derivatives at Gauss points are built
here from the exact polynomial coefficients the derivation exported, so changing the number of points needs
no regeneration.

The section rule is a runtime choice too: ``section="circle"`` (spatial elements spanning x, y, z) replaces the
Gauss grid across the section by a rule over the disk inscribed in the parametric square (diameter H = T),
and the mass matrix and gravity load -- closed-form over the square in the kernels -- by the same integrals
over the disk, evaluated here with rules exact for their polynomial degree.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from math import prod
from pathlib import Path
from typing import cast

import numpy as np

from ancfgen.kernels.buildflags import prebuilt_problem
from ancfgen.kernels.specialize import Specialization
from ancfgen.kernels.variants import FlavorInfo, TermInfo, VariantInfo, variant_info


@cache
def _check_prebuilt() -> None:
    """RuntimeError when the prebuilt kernels were built for another processor (ancfgen.kernels.buildflags)."""
    import ancfgen.generated

    problem = prebuilt_problem(Path(ancfgen.generated.__file__).parent)
    if problem:
        raise RuntimeError(problem)


def gauss_rule(n: int, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre points and weights on [lo, hi]."""
    if n < 1:
        raise ValueError(f"quadrature needs at least one point, got {n}")
    x, w = np.polynomial.legendre.leggauss(n)
    return lo + (x + 1) * (hi - lo) / 2, w * (hi - lo) / 2


def cell_rule(n: int, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """The centres and widths of n equal cells of [lo, hi] (the composite midpoint rule)."""
    if n < 1:
        raise ValueError(f"plastic cells need at least one cell per direction, got {n}")
    width = (hi - lo) / n
    return lo + width * (np.arange(n) + 0.5), np.full(n, width)


def disk_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Points (m, 2) and weights of a polar product rule on the disk of radius 1/2 about the origin (the
    circle inscribed in the parametric section [-1/2, 1/2]^2): n Gauss-Legendre radii on [0, 1/2] with the
    Jacobian rho in the weights, times 2n equally spaced angles (offset by half a step). Exact for
    polynomials in (y, z) of total degree <= 2n - 1, like the n x n Gauss rule on the square: an even degree
    k <= 2n - 2 has a radial integrand of degree k + 1 <= 2n - 1 and angular frequencies |m| <= k < 2n (the
    equally spaced rule is exact unless m is a non-zero multiple of 2n); odd degrees vanish by the rule's
    symmetry (with an even number of angles, every point has its antipode). Weights sum to pi/4. n = 1 is the
    centre with weight pi/4 (exact to degree 1 too): a term with one point across is a centre-line term."""
    if n == 1:
        return np.zeros((1, 2)), np.array([np.pi / 4])
    rho, w_rho = gauss_rule(n, 0.0, 0.5)
    theta = 2 * np.pi * (np.arange(2 * n) + 0.5) / (2 * n)
    R, TH = np.meshgrid(rho, theta, indexing="ij")
    W = np.meshgrid(w_rho * rho, np.full(2 * n, np.pi / n), indexing="ij")
    return np.stack([(R * np.cos(TH)).ravel(), (R * np.sin(TH)).ravel()], axis=1), (W[0] * W[1]).ravel()


SECTIONS = ("rectangle", "circle")
# a beam law's energy of the centre-line strain (symbolic.mechanics.centreline_density): one point across, always
CENTRE_LINE_TERM = "section"


@dataclass(frozen=True)
class Term:
    """One energy term with its quadrature rule: the points, weights and table of shape-function derivatives
    the kernels read."""

    name: str
    quantities: tuple[tuple[int, ...], ...]
    points: np.ndarray  # (n_points, n_directions)
    weights: np.ndarray  # (n_points,)
    table: np.ndarray  # (n_points, n_rows, n_vectors): d^m N_a / dxi^m at the points, then the fixed rows
    n_history: int = 0  # a path-dependent law's term: the state per point (the last point parameters)
    update: tuple[str, ...] = ()  # what ElementType.update returns per point: the state, then extras
    iterate: bool = False  # the state re-evaluated after every Newton iteration (the thesis's update)


class ElementType:
    """One variant, one flavor (option set and law), one quadrature: the kernels and the tables they need."""

    def __init__(self, variant: str, options: dict[str, str] | None = None,
                 quadrature: dict[str, int | list[int]] | None = None, section: str = "rectangle",
                 jit: bool | None = None, specialize: Specialization | None = None,
                 strategy: str | None = None, law: str | None = None):
        """``jit``: None (default) loads prebuilt kernels from ancfgen.generated and compiles the others on
        demand (ancfgen.kernels.cache, cached); True compiles even a prebuilt flavor; False never compiles.
        ``specialize``: kernels with this element's quadrature and/or parameter values compiled in
        (ancfgen.kernels.specialize; built on demand, after the general ones, which give the terms).
        ``strategy``: quadrature, preint or closed_form kernels (ancfgen.model.strategies); None: the measured
        default of ancfgen/model/strategy_defaults.json (quadrature for specialized kernels).
        ``law``: the material law of a continuum variant (ancfgen.symbolic.materials; None: its default)."""
        info = variant_info(variant)
        self.variant = variant
        if section not in SECTIONS:
            raise ValueError(f"element {variant}: section rule {section!r} not one of {list(SECTIONS)}")
        if section == "circle" and (info.directions != ("x", "y", "z") or not {"H", "T", "rho"} <= set(info.params)):
            raise ValueError(f"element {variant}: a circular section needs a spatial continuum element "
                             f"(directions x, y, z; parameters H, T, rho)")
        self.section = section
        self._quadrature_arg = quadrature
        self.options: dict[str, str] = info.complete_options(options)
        self.law: str | None = info.complete_law(law, self.options)
        flavor = info.flavor(self.options, self.law)
        self.jit = jit
        self.cache_path: Path | None = None  # the cache entry of on-demand kernels
        if jit or (flavor is None and jit is None):
            from ancfgen.kernels import cache as kernel_cache

            kernels = kernel_cache.load(variant, self.options, law=self.law)
            info = VariantInfo.from_json(kernels.meta)
            self.module, self.cache_path = kernels.module, kernels.path
            flavor = info.flavors[0]
        elif flavor is None:
            raise ValueError(f"element {variant}: options {self.options}{f' with law {self.law}' if self.law else ''} "
                             f"are not prebuilt in generated/")
        else:
            _check_prebuilt()
            self.module = importlib.import_module(f"ancfgen.generated.{variant}_binding")
        self.info: VariantInfo = info
        self.flavor: FlavorInfo = flavor
        self.dim: int = info.dim  # spatial: the first dim components of each nodal vector
        # components of every nodal vector (x, y[, z], then e.g. a rotation angle theta) and their densities
        self.components: list[str] = list(info.components)
        self.n_components: int = len(self.components)
        self.mass_densities: list[str | None] = list(info.mass_densities)  # None: the one density
        self.component_mass: list[int] = list(info.component_mass)
        self.n_nodes: int = info.n_nodes
        self.n_vectors: int = info.n_vectors
        self.n_dof: int = info.n_dof
        self.node_vectors: list[str] = list(info.vector_names)
        self.params: list[str] = list(info.params)
        quadrature = dict(quadrature or {})
        unknown = set(quadrature) - {t.name for t in self.flavor.terms}
        if unknown:
            raise ValueError(f"element {variant}: quadrature for unknown terms {sorted(unknown)}; "
                             f"terms: {[t.name for t in self.flavor.terms]}")
        self.terms = tuple(self._term(t, quadrature.get(t.name)) for t in self.flavor.terms)
        self.specialization = specialize or None
        if self.specialization:
            if jit is False:
                raise ValueError(f"element {variant}: specialized kernels are compiled on demand, but jit=False")
            from ancfgen.kernels import cache as kernel_cache

            kernels = kernel_cache.load(variant, self.options, law=self.law,
                                specialization=self.specialization.payload(self.terms))
            self.module, self.cache_path = kernels.module, kernels.path
        self.set_kernels(self.module, self.flavor.id, getattr(self.module, f"eval_{self.flavor.id}"),
                         getattr(self.module, f"setup_{self.flavor.id}"), n_terms=len(self.terms))
        # the energy-momentum discrete gradient (symbolic/discrete_gradient.py) reads the quadrature kernels' point
        # parameters whatever the strategy
        self._dg = getattr(self.module, f"dg_{self.flavor.id}", None)
        self._dg_module, self._quadrature_setup = self.module, self._setup
        from ancfgen.model.strategies import (
            apply,  # quadrature, preint or closed_form (None: the measured default)
        )

        self.strategy_path: Path | None = None  # the cache entry of closed-form kernels
        self.strategy: str = apply(self, strategy)

    def set_kernels(self, module, kernel: str, evaluate, setup, n_terms: int) -> None:
        """The kernels this element evaluates (its strategy: ancfgen.model.strategies): ``module`` (mass,
        gravity, measure, recovery), ``kernel`` the batch entry point's name in it, ``evaluate`` and ``setup``
        (point parameters per term), and how many terms' (table, weights, pp) the eval kernel takes."""
        self.module, self.kernel, self._eval, self._setup, self._kernel_terms = module, kernel, evaluate, setup, n_terms

    def batch_address(self) -> int:
        """The address of the element's batch entry point (ancfgen_abi.h), for compiled solvers."""
        return self.module.batch_address(self.kernel)

    def _term(self, t: TermInfo, order) -> Term:
        ndir = len(self.info.directions)
        order = list(t.default_quadrature) if order is None else order
        order = [order] * ndir if isinstance(order, int) else list(order)
        if len(order) != ndir or not all(isinstance(n, int) and n >= 1 for n in order):
            raise ValueError(f"element {self.variant}: quadrature of term {t.name} must be "
                             f"{ndir} positive integer(s), got {order}")
        if t.name == CENTRE_LINE_TERM and any(n != 1 for n in order[1:]):
            raise ValueError(f"element {self.variant}: term {t.name} is the centre line (the section's mean strain): "
                             f"one point across, got quadrature {order}; choose the points along x only")
        if t.rule == "cells":  # the centres of order[d] equal cells per direction (plastic cells: midpoint rule)
            rules = [cell_rule(n, *self.info.domain[d]) for d, n in enumerate(order)]
            grids = np.meshgrid(*[r[0] for r in rules], indexing="ij")
            points = np.stack([g.ravel() for g in grids], axis=1)
            weights = cast(np.ndarray, prod(np.meshgrid(*[r[1] for r in rules], indexing="ij"))).ravel()
        elif self.section == "circle":  # Gauss along x times the disk rule of the same degree as the square's
            points, weights = self._disk_grid(order[0], max(order[1:]))
        else:
            rules = [gauss_rule(n, *self.info.domain[d]) for d, n in enumerate(order)]
            grids = np.meshgrid(*[r[0] for r in rules], indexing="ij")
            points = np.stack([g.ravel() for g in grids], axis=1)
            weights = cast(np.ndarray, prod(np.meshgrid(*[r[1] for r in rules], indexing="ij"))).ravel()
        rows = [self.basis_derivatives(points, q) for q in t.quantities]
        for multi, at in t.fixed:  # the same row at every point
            rows.append(np.repeat(self.basis_derivatives(np.array([at], float), multi), len(points), 0))
        table = np.stack(rows, axis=1)
        return Term(t.name, t.quantities, np.ascontiguousarray(points), np.ascontiguousarray(weights),
                    np.ascontiguousarray(table), t.n_history, t.update, t.iterate)

    def _disk_grid(self, n_x: int, n_section: int) -> tuple[np.ndarray, np.ndarray]:
        x, wx = gauss_rule(n_x, *self.info.domain[0])
        yz, wyz = disk_rule(n_section)
        points = np.concatenate([np.repeat(x, len(yz))[:, None], np.tile(yz, (n_x, 1))], axis=1)
        return points, np.outer(wx, wyz).ravel()

    def specialized(self, c_row=None, *, quadrature: bool = True, fold: str | list[str] = "section") -> ElementType:
        """The same element with kernels specialized (ancfgen.kernels.specialize.Specialization.of): the quadrature
        compiled in, and the parameters of ``fold`` ("none", "section": all but L, "all", or names) folded
        in with their values in ``c_row`` (one row of the mesh's params)."""
        spec = Specialization.of(self.params, c_row, quadrature=quadrature, fold=fold)
        return ElementType(self.variant, self.options, self._quadrature_arg, self.section, self.jit, spec, law=self.law)

    def _section_integrals(self, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rho L H T s_a s_b int_disk N_a N_b, rho L H T s_a int_disk N_a) per element, by rules exact for the
        products of the basis (Gauss along x, the disk rule across)."""
        basis = np.array(self.info.basis)
        points, weights = self._disk_grid(int(basis[:, 0].max()) + 1, int(basis[:, 1:].sum(axis=1).max()) + 1)
        N = self.basis_derivatives(points, (0, 0, 0))  # (n_points, n_vectors)
        Mq, fq = (N * weights[:, None]).T @ N, weights @ N
        size = {k: c[:, self.params.index(k)] for k in ("L", "H", "T")}
        multi = self.info.vector_orders()
        s = np.stack([size["L"] ** m[0] * size["H"] ** m[1] * size["T"] ** m[2] for m in multi], axis=1)
        density = c[:, self.params.index("rho")] * size["L"] * size["H"] * size["T"]
        return (density[:, None, None] * s[:, :, None] * s[:, None, :] * Mq[None]), density[:, None] * s * fq[None]

    def basis_derivatives(self, points: np.ndarray, multi: tuple[int, ...]) -> np.ndarray:
        """(n_points, n_vectors): d^multi N_a / dxi^multi, from the exact coefficients of the derivation."""
        coeff = np.array([[float(Fraction(c)) for c in row] for row in self.info.shape_coefficients])
        out = np.zeros((len(points), self.n_vectors))
        for j, exps in enumerate(self.info.basis):
            factor, powers = 1.0, []
            for k, m in zip(exps, multi):
                if m > k:
                    factor = 0.0
                    break
                factor *= prod(range(k - m + 1, k + 1))
                powers.append(k - m)
            if factor == 0.0:
                continue
            mono = factor * np.prod(points ** np.array(powers, dtype=float), axis=1)
            out += np.outer(mono, coeff[:, j])
        return out

    def vector_index(self, name: str) -> int:
        """The index of nodal vector ``name`` (e.g. "r_x") within a node; KeyError naming the known ones."""
        if name not in self.node_vectors:
            raise KeyError(f"element {self.variant} has nodal vectors {self.node_vectors}, not {name!r}")
        return self.node_vectors.index(name)

    # ---- kernels ----------------------------------------------------------------------------------------
    def setup(self, dofs: np.ndarray, e_ref: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, ...]:
        """Point parameters per term, from the reference configuration (checks the rows ``c`` against the
        folded values of a specialization)."""
        if self.specialization:
            self.specialization.check(self.variant, self.params, c)
        args = []
        for term in self.terms:
            args += [term.table, term.points]
        return self._setup(dofs, e_ref, c, *args)

    def evaluate(self, dofs, e, c, pp, rdofs=None, Q=None, kmap=None, Kv=None, energy=None) -> None:
        """Add internal forces into Q[rdofs], tangent into Kv[kmap]; write energy per element."""
        args = []
        for term, p in zip(self.terms[: self._kernel_terms], pp):
            args += [term.table, term.weights, p]
        self._eval(dofs, e, c, *args, rdofs, Q, kmap, Kv, energy)

    @property
    def discrete_gradient_refused(self) -> str | None:
        """Why this element has no energy-momentum discrete gradient, or None when it has one."""
        if self._dg is not None:
            return None
        return self.flavor.discrete_gradient_refused or "its kernels were generated without one"

    def dg_address(self) -> int:
        """The address of the discrete gradient's batch entry point (ancfgen_abi.h), for the compiled step."""
        if self._dg is None:
            raise ValueError(f"element {self.variant}: no discrete gradient ({self.discrete_gradient_refused})")
        return self._dg_module.dg_address(self.flavor.id)

    def quadrature_setup(self, dofs: np.ndarray, e_ref: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, ...]:
        """The point parameters of the quadrature kernels (``setup``'s, whatever the strategy)."""
        args = []
        for term in self.terms:
            args += [term.table, term.points]
        return self._quadrature_setup(dofs, e_ref, c, *args)

    def discrete_gradient(self, dofs: np.ndarray, e0: np.ndarray, e1: np.ndarray, c: np.ndarray,
                          pp: tuple[np.ndarray, ...], rdofs: np.ndarray, Q: np.ndarray, kmap=None, Kv=None) -> None:
        """Add the discrete gradient of the strain energy between e0 and e1 into Q[rdofs] ((e1 - e0) . Q_dg =
        W(e1) - W(e0): symbolic/discrete_gradient.py) and with Kv its derivative by e1 into Kv[kmap]; ``pp``
        from ``quadrature_setup``."""
        if self._dg is None:
            raise ValueError(f"element {self.variant}: no discrete gradient ({self.discrete_gradient_refused})")
        args = []
        for term, p in zip(self.terms, pp):
            args += [term.table, term.weights, p]
        self._dg(dofs, e0, e1, c, *args, rdofs, Q, kmap, Kv)

    def update(self, k: int, dofs: np.ndarray, e: np.ndarray, c: np.ndarray, pp: np.ndarray) -> np.ndarray:
        """(n_el, n_points, len(terms[k] update)): the returned state and extras (TermInfo.update) at the points of
        term k, a path-dependent law's, at the coordinates e and with the committed state in pp's last slots."""
        term = self.terms[k]
        return getattr(self.module, f"update_{self.flavor.id}_{term.name}")(dofs, e, c, term.table, pp)

    @property
    def rotation_component(self) -> int | None:
        """Index of the nodal rotation angle 'theta' among the components (a geometrically exact beam), or None."""
        return self.components.index("theta") if "theta" in self.components else None

    def element_mass(self, c: np.ndarray) -> np.ndarray:
        """(n_el, n_dof, n_dof) element mass matrices, node-major like the element's coordinates:
        M_el = sum_k M_s^k (x) diag(components of density k), i.e. M_s (x) I_D with one density."""
        nv, D, nm = self.n_vectors, self.n_components, len(self.mass_densities)
        if nm == 1:
            blocks = self.mass(c)[:, None]
        else:
            out = np.zeros((len(c), nm * nv * nv))
            self.module.mass(c, out)
            blocks = out.reshape(len(c), nm, nv, nv)
        select = np.zeros((nm, D, D))
        for i, k in enumerate(self.component_mass):
            select[k, i, i] = 1.0
        return np.einsum("ekab,kij->eaibj", blocks, select).reshape(len(c), nv * D, nv * D)

    def mass(self, c: np.ndarray) -> np.ndarray:
        """(n_el, n_vectors, n_vectors) scalar mass matrices of the spatial components' density; M_el = M_s (x)
        I_D when all components have that density (otherwise see element_mass)."""
        if len(self.mass_densities) > 1:
            out = np.zeros((len(c), len(self.mass_densities) * self.n_vectors * self.n_vectors))
            self.module.mass(c, out)
            return out[:, : self.n_vectors * self.n_vectors].reshape(len(c), self.n_vectors, self.n_vectors)
        if self.section == "circle":
            return self._section_integrals(c)[0]
        out = np.zeros((len(c), self.n_vectors * self.n_vectors))
        self.module.mass(c, out)
        return out.reshape(len(c), self.n_vectors, self.n_vectors)

    def gravity(self, c: np.ndarray) -> np.ndarray:
        """(n_el, n_vectors): rho int S_a dV; the load on vector a is this times g."""
        if self.section == "circle":
            return self._section_integrals(c)[1]
        out = np.zeros((len(c), self.n_vectors))
        self.module.gravity(c, out)
        return out
