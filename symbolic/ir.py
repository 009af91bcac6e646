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


@dataclass(frozen=True)
class FlavorIR:
    """One option set of a variant: its own point functions."""

    id: str
    options: tuple[tuple[str, str], ...]
    terms: tuple[TermIR, ...]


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
    mass: CseBlock  # outputs: scalar mass matrices M_s^k (n_vectors x n_vectors, row-major), k = mass_densities
    gravity: CseBlock  # outputs: per nodal vector, multiply by g
    flavors: tuple[FlavorIR, ...]
    options: tuple[tuple[str, tuple[str, ...]], ...]  # option -> allowed values, first is the default

    @property
    def n_components(self) -> int:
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
