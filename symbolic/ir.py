"""The kernel IR: typed, immutable records that the derivation produces and the renderer consumes.

The IR is generic: nodal vectors, parametric quantities, point functions and closed-form matrices. It knows
nothing of slopes, strains or materials -- those stay in the variant modules under ``symbolic/elements``.
Expressions are SymPy objects over the kernel's named inputs (symbols spelled as C array accesses:
``q[k]`` interpolated quantities, ``qb[k]`` their reference values, ``xi[d]`` the point's parametric
coordinates (reference stage only), ``p[k]`` point parameters,
``c[k]`` element parameters).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class CseBlock:
    """Straight-line code: temporaries ``(symbol, expr)`` then output expressions, in order."""

    temporaries: tuple[tuple[sp.Symbol, sp.Expr], ...]
    outputs: tuple[sp.Expr, ...]

    def op_count(self) -> int:
        """SymPy's operation count of the temporaries and outputs."""
        ops = sum(sp.count_ops(e) for _, e in self.temporaries)
        return int(ops + sum(sp.count_ops(e) for e in self.outputs))


@dataclass(frozen=True)
class TermIR:
    """One integrated term: interpolate quantities, evaluate a point function, accumulate with weights.

    Per point: q[m*dim + i] = sum_a T[m][a] * et[a][i] (et: scaled nodal vectors; rows m: the quantities at
    the point, then the fixed quantities at their fixed points); the point function gives
    the density psi(q; p, c), its gradient g = dpsi/dq and Hessian h = d2psi/dq2 (upper triangle, row-major).
    ``ref`` computes the point parameters p from the reference quantities qb once per mesh.
    """

    name: str
    description: str
    quantities: tuple[tuple[int, ...], ...]
    fixed: tuple[tuple[tuple[int, ...], tuple[float, ...]], ...]  # (multi-index, parametric point)
    default_quadrature: tuple[int, ...]
    n_q: int
    n_p: int
    ref: CseBlock  # outputs: p[0..n_p-1]
    psi: CseBlock  # outputs: psi
    grad: CseBlock  # outputs: psi, g[0..n_q-1]
    hess: CseBlock  # outputs: psi, g[...], h upper triangle
    psi_expr: sp.Expr  # uncse'd density, for docs and the NumPy cross-check
    ref_exprs: tuple[sp.Expr, ...]
    # a path-dependent law's term: the state at a point is the last n_history point parameters (after the
    # reference ones, written by the runtime, not by ``ref``); ``update`` computes the state after the step's
    # return and its plastic work, named ``update_names``, from (q, p, c); rule "cells": the points are the
    # centres of equal cells (midpoint rule), "gauss" otherwise
    n_history: int = 0
    update: CseBlock | None = None
    update_names: tuple[str, ...] = ()
    rule: str = "gauss"
    # the energy-momentum discrete gradient of the density (symbolic.discrete_gradient), or None with the reason
    discrete_gradient: DiscreteGradientIR | None = None
    discrete_gradient_refused: str = "not derived"


@dataclass(frozen=True)
class DiscreteGradientIR:
    """A term's density as a function of quadratic invariants of its point vectors, psi(q) = psi~(I(q))
    (symbolic.discrete_gradient): ``invariants`` (outputs I[0..n_inv-1], in q[k]), ``energy`` (outputs psi~,
    dpsi~/dI and its upper-triangle Hessian, in I[k], p[k], c[k]), ``apply`` (outputs g_k = sum_j S[j] dI_j/dq_k,
    in q[k] and S[j]) and ``curvature`` (the nonzero entries (k, l, sum_j S[j] d2I_j/dq_k dq_l), in S[j])."""

    n_inv: int
    invariants: CseBlock
    energy: CseBlock
    apply: CseBlock
    curvature: tuple[tuple[int, int, sp.Expr], ...]


@dataclass(frozen=True)
class OutputIR:
    """Named values at a point (e.g. the strains of an elastic line, for stress recovery): like a term's point
    function, without integration. ``ref`` computes the point parameters from qb and xi; ``values`` the outputs
    ``names`` from q, p and c."""

    name: str
    quantities: tuple[tuple[int, ...], ...]
    names: tuple[str, ...]
    n_q: int
    n_p: int
    ref: CseBlock  # outputs: p[0..n_p-1]
    values: CseBlock  # outputs: one per name


@dataclass(frozen=True)
class GramIR:
    """A term's density as a quadratic form in the metric of its gradients (symbolic.strategies):
    psi = 1/2 A_(mn)(kl) M_mn M_kl + B_(mn) M_mn + c0 over unordered slot pairs; ``code`` outputs A (row-major),
    then B, then c0, in p[k] and c[k]."""

    term: str
    n_m: int
    n_p: int
    A: tuple[sp.Expr, ...]
    B: tuple[sp.Expr, ...]
    c0: sp.Expr
    code: CseBlock


@dataclass(frozen=True)
class ClosedFormIR:
    """A flavor's energy integrated in closed form over a straight reference (symbolic.strategies):
    W, its gradient and (upper-triangle) Hessian in the element coordinates x[k] and parameters c[k]."""

    flavor: str
    grad: CseBlock  # outputs: W, g[0..NDOF-1]
    hess: CseBlock  # outputs: W, g, h upper triangle
    seconds: float  # SymPy time of the derivation


@dataclass(frozen=True)
class FlavorIR:
    """A flavor: one option set and law of a variant with its own point functions, recovery outputs, and the strategies derived for
    it (``preint``: the Gram form of every term, or None with the reason in ``preint_refused``;
    ``closed_form``: only when asked for, on demand)."""

    id: str
    options: tuple[tuple[str, str], ...]
    law: str | None  # the material law (symbolic.materials), None for a variant without strain measures
    terms: tuple[TermIR, ...]
    outputs: tuple[OutputIR, ...] = ()
    preint: tuple[GramIR, ...] | None = None
    preint_refused: str = "not derived"
    closed_form: ClosedFormIR | None = None


@dataclass(frozen=True)
class ElementIR:
    """Everything the renderer needs for one variant."""

    name: str
    title: str
    spec_hash: str
    dim: int  # spatial dimension: the first dim components are spatial
    components: tuple[str, ...]  # of every nodal vector (D = len(components) in the kernels)
    component_mass: tuple[int, ...]  # per component: which scalar mass matrix (index into mass_densities)
    mass_densities: tuple[str, ...]  # distinct density parameters, one scalar mass matrix each
    n_nodes: int
    n_vectors: int
    n_dof: int
    directions: tuple[str, ...]
    domain: tuple[tuple[float, float], ...]
    node_vectors: tuple[tuple[str, tuple[int, ...]], ...]
    params: tuple[tuple[str, str], ...]
    vector_scale: tuple[sp.Expr, ...]  # per nodal vector, in c[k]
    shape_coefficients: tuple[tuple[sp.Rational, ...], ...]  # N_a = sum_j C[a][j] * basis_j(xi)
    basis: tuple[tuple[int, ...], ...]
    sizes: tuple[str, ...]  # the element parameter that scales each parametric direction
    measure: CseBlock  # outputs: the element's measure (what the mass density multiplies), in c[k]
    mass: CseBlock  # outputs: scalar mass matrices M_s^k (n_vectors x n_vectors, row-major), k = mass_densities
    gravity: CseBlock  # outputs: per nodal vector, multiply by g
    flavors: tuple[FlavorIR, ...]
    options: tuple[tuple[str, tuple[str, ...]], ...]  # option -> allowed values, first is the default
    laws: tuple[str, ...] = ()  # material laws it pairs with, the default first
    # (option subset, the laws its flavors take): ElementSpec.quadratic_laws_only with the quadratic laws
    law_conditions: tuple[tuple[tuple[tuple[str, str], ...], tuple[str, ...]], ...] = ()
    law_params: tuple[tuple[str, tuple[str, ...]], ...] = ()  # (law, the parameters only it reads)
    nodes: tuple[tuple[str, ...], ...] = ()  # parametric node positions, exact rationals as text

    @property
    def n_components(self) -> int:
        """Components per nodal vector."""
        return len(self.components)


@dataclass(frozen=True)
class LoadFunction:
    """A plain function of named scalar inputs (rendered as Python into generated/loads.py): ``code``'s outputs
    are returned as ``outputs``."""

    name: str
    doc: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    code: CseBlock


@dataclass(frozen=True)
class LoadKernelIR:
    """A configuration-dependent load as a batch kernel of the element ABI (ancfgen_abi.h): per instance, the
    generalized force F(v; c) on n_q coordinates v (``force``: outputs F, in v[k], c[k]) and its Jacobian dF/dv
    (``jacobian``: outputs row-major). The kernel adds -F and -dF/dv, its part of Q_int - F_ext."""

    name: str
    doc: str
    n_q: int
    params: tuple[str, ...]
    force: CseBlock
    jacobian: CseBlock
