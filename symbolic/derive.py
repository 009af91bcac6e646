"""Derivation: element spec -> kernel IR, all by SymPy.

Stages (each a function of the previous output only):

1. ``shape_functions(spec)``: impose the nodal interpolation conditions on the polynomial basis in physical
   local coordinates and solve; return S_a(x) and the size-free parametric N_a(xi) = S_a / prod(size^k_a).
2. ``mass_blocks(spec)``, ``mass_and_gravity(spec)``: M_s^k = rho_k * int S_a S_b dV per distinct component
   density rho_k and f_a = rho * int S_a dV in closed form (M = sum_k M_s^k (x) diag(components of density k),
   which is M_s (x) I_D for one density; f_g = f (x) g on the spatial components).
3. ``derive_term(spec, term, options)``: the energy density at a quadrature point as a function of the
   interpolated quantities q, with its exact gradient and Hessian, CSE'd; plus the reference point parameters.
4. ``derive_element(spec, option_sets=None, constants=None)``: all of the above for every prebuilt (options,
   law) pair (or for the given ones: the on-demand kernels of ``ancfgen.kernels.cache``) -> ``ElementIR``;
   ``constants`` folds element parameters into the expressions as exact numbers before CSE (specialized
   kernels).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass, field

import sympy as sp

from .discrete_gradient import in_invariants
from .ir import CseBlock, DiscreteGradientIR, ElementIR, FlavorIR, OutputIR, TermIR
from .materials import get_law
from .spec import ElementSpec, EnergyTerm, PointOutput, flavor_id


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def param_symbols(spec: ElementSpec) -> dict[str, sp.Symbol]:
    """Element parameters as kernel inputs c[k] (positive reals)."""
    return {name: sp.Symbol(f"c[{k}]", positive=True) for k, (name, _) in enumerate(spec.params)}


def physical_coordinates(spec: ElementSpec) -> tuple[sp.Symbol, ...]:
    """The physical coordinates (x, y, ...) of the variant's directions."""
    return tuple(_sym(d) for d in spec.directions)


def parametric_coordinates(spec: ElementSpec) -> tuple[sp.Symbol, ...]:
    """The parametric coordinates xi_x, xi_y, ... (physical = size * xi)."""
    return tuple(_sym(f"xi_{d}") for d in spec.directions)


def _monomial(coords, exps) -> sp.Expr:
    return sp.Mul(*[c**k for c, k in zip(coords, exps)])


def _deriv(expr: sp.Expr, coords, multi: tuple[int, ...]) -> sp.Expr:
    for c, k in zip(coords, multi):
        if k:
            expr = sp.diff(expr, c, k)
    return expr


@dataclass(frozen=True)
class ShapeFunctions:
    """S[a](x): physical shape functions (depend on the sizes); N[a](xi): parametric, size-free;
    scale[a] = prod(size_d ** k_ad), so S_a(size * xi) = scale_a * N_a(xi)."""

    physical: tuple[sp.Expr, ...]
    parametric: tuple[sp.Expr, ...]
    scale: tuple[sp.Expr, ...]
    labels: tuple[str, ...]  # e.g. "r^(1)", "r_x^(2)"
    coefficients: tuple[tuple[sp.Rational, ...], ...] = field(default=())


def shape_functions(spec: ElementSpec, sizes: dict[str, sp.Symbol] | None = None) -> ShapeFunctions:
    """Solve A c = e for the basis coefficients, where the rows of A are the nodal conditions
    d^k r / dx^k (x_node) = (nodal vector k): S_a(x) = sum_j m_j(x) (A^-1)_{j a}."""
    sizes = sizes or {s: sp.Symbol(s, positive=True) for s in spec.sizes}
    x = physical_coordinates(spec)
    xi = parametric_coordinates(spec)
    size = [sizes[s] for s in spec.sizes]
    monomials = [_monomial(x, exps) for exps in spec.basis]
    rows, scale, labels = [], [], []
    for i, node in enumerate(spec.nodes):
        at_node = {xd: sd * nd for xd, sd, nd in zip(x, size, node)}
        for vname, k in spec.node_vectors:
            rows.append([_deriv(m, x, k).subs(at_node) for m in monomials])
            scale.append(sp.Mul(*[sd**kd for sd, kd in zip(size, k)]))
            labels.append(f"{vname}^({i + 1})")
    A = sp.Matrix(rows)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"{spec.name}: {A.shape[0]} nodal conditions for {A.shape[1]} basis functions")
    if A.det() == 0:
        raise ValueError(f"{spec.name}: the nodal conditions do not determine the basis coefficients")
    coeff = A.inv()
    S = [sp.expand(sum(monomials[j] * coeff[j, a] for j in range(len(monomials)))) for a in range(A.shape[0])]
    to_xi = {xd: sd * xd_ for xd, sd, xd_ in zip(x, size, xi)}
    N = [sp.expand(sp.simplify(s.subs(to_xi) / sc)) for s, sc in zip(S, scale)]
    for a, n in enumerate(N):
        if n.free_symbols - set(xi):
            raise ValueError(f"{spec.name}: N_{a} depends on {n.free_symbols - set(xi)}; basis is not affine")
    xi_monomials = [_monomial(xi, exps) for exps in spec.basis]
    coefficients = []
    for n in N:
        poly = sp.Poly(n, *xi)
        coefficients.append(tuple(sp.Rational(poly.coeff_monomial(m)) for m in xi_monomials))
        if sp.expand(n - sum(cf * m for cf, m in zip(coefficients[-1], xi_monomials))) != 0:
            raise ValueError(f"{spec.name}: N_{len(coefficients) - 1} leaves the span of the basis")
    return ShapeFunctions(tuple(S), tuple(N), tuple(scale), tuple(labels), tuple(coefficients))


def _moments(spec: ElementSpec, degree: int) -> dict[tuple[int, ...], sp.Rational]:
    """int xi^k dxi over the parametric domain for every multi-index k of at most ``degree`` per direction:
    products of the 1D moments (hi^(k+1) - lo^(k+1)) / (k + 1), exact."""
    one_d = [[(hi ** (k + 1) - lo ** (k + 1)) / (k + 1) for k in range(degree + 1)] for lo, hi in spec.domain]
    return {k: sp.Mul(*[one_d[d][kd] for d, kd in enumerate(k)])
            for k in itertools.product(range(degree + 1), repeat=len(spec.domain))}


def _basis_integrals(spec: ElementSpec, shapes: ShapeFunctions) -> tuple[sp.Matrix, list[sp.Rational]]:
    """(int N_a N_b dxi, int N_a dxi) from the exact basis coefficients N_a = sum_i C_ai m_i: C G C^T and C g with
    the monomial moments G_ij = int m_i m_j, g_i = int m_i (_moments), instead of integrating n^2 products."""
    degree = 2 * max(max(m) for m in spec.basis)
    moments = _moments(spec, degree)
    G = sp.Matrix(len(spec.basis), len(spec.basis),
                  lambda i, j: moments[tuple(a + b for a, b in zip(spec.basis[i], spec.basis[j]))])
    g = sp.Matrix([moments[m] for m in spec.basis])
    C = sp.Matrix(shapes.coefficients)
    return C * G * C.T, list(C * g)


def _density_and_scales(spec: ElementSpec, shapes: ShapeFunctions, params: dict[str, sp.Symbol], density_param: str):
    subs = {sp.Symbol(s, positive=True): params[s] for s in spec.sizes}
    return params[density_param] * sp.sympify(spec.measure, locals=params), [s.subs(subs) for s in shapes.scale]


def _scalar_mass(spec: ElementSpec, shapes: ShapeFunctions, params: dict[str, sp.Symbol], density_param: str):
    density, scale = _density_and_scales(spec, shapes, params, density_param)
    NN, _ = _basis_integrals(spec, shapes)
    n = len(shapes.parametric)
    mass = [[None] * n for _ in range(n)]
    for a in range(n):
        for b in range(a, n):
            mass[a][b] = mass[b][a] = sp.factor(density * scale[a] * scale[b] * NN[a, b])
    return mass


def _gravity(spec: ElementSpec, shapes: ShapeFunctions, params: dict[str, sp.Symbol]):
    density, scale = _density_and_scales(spec, shapes, params, spec.density_param)
    _, N = _basis_integrals(spec, shapes)
    return [sp.factor(density * scale[a] * N[a]) for a in range(len(shapes.parametric))]


def mass_blocks(spec: ElementSpec, shapes: ShapeFunctions, params: dict[str, sp.Symbol]):
    """[(density parameter, M_s)] for each distinct component density (spec.mass_densities), M_s[a][b] =
    rho_k * measure * int N_a N_b s_a s_b dxi; the first is the spatial components' density."""
    return [(d, _scalar_mass(spec, shapes, params, d)) for d in spec.mass_densities]


def mass_and_gravity(spec: ElementSpec, shapes: ShapeFunctions, params: dict[str, sp.Symbol]):
    """M_s[a][b] = rho * measure * int N_a N_b s_a s_b dxi,  f[a] = rho * measure * int N_a s_a dxi, with rho
    the density of the spatial components (``density_param``); other densities: ``mass_blocks``."""
    return _scalar_mass(spec, shapes, params, spec.density_param), _gravity(spec, shapes, params)


def cse_block(exprs: list[sp.Expr], prefix: str = "t", optimizations: str | None = "basic") -> CseBlock:
    """Common subexpressions of ``exprs`` (SymPy's cse, basic optimizations unless None) as straight-line code."""
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(prefix, real=True), optimizations=optimizations)
    return CseBlock(tuple(temps), tuple(reduced))


def _ordered(items: list[tuple[sp.Symbol, sp.Expr]]) -> list[tuple[sp.Symbol, sp.Expr]]:
    """The assignments in their given order, except that one waits until the symbols it uses that are
    assigned in ``items`` are (a stable topological order: CSE of nested intermediates hoists temporaries that
    use an intermediate ahead of its assignment)."""
    defined = {s: i for i, (s, _) in enumerate(items)}
    needs = [{defined[v] for v in e.free_symbols if v in defined} for _, e in items]
    waiting: dict[int, list[int]] = {}
    count = [0] * len(items)
    ready: list[int] = []
    for i, deps in enumerate(needs):
        count[i] = len(deps)
        for d in deps:
            waiting.setdefault(d, []).append(i)
        if not deps:
            heapq.heappush(ready, i)
    out = []
    while ready:
        i = heapq.heappop(ready)
        out.append(items[i])
        for w in waiting.get(i, ()):
            count[w] -= 1
            if not count[w]:
                heapq.heappush(ready, w)
    if len(out) != len(items):
        raise ValueError("derive: intermediates depend on each other in a cycle")
    return out


def _reverse(psi: sp.Expr, q: list[sp.Symbol], inter: list[tuple[sp.Symbol, sp.Expr]], hessian: bool
             ) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr],
                        list[sp.Expr]]:
    """psi's gradient w.r.t. q (and with ``hessian`` its upper-triangle Hessian, row-major), by reverse mode.

    The accumulation runs through the intermediates u_k = g_k(q, u_<k), last first (second-order adjoints,
    the "edge pushing" of Gower & Mello, Optim. Methods Softw. 27, 2012). With a = dpsi/dv and H = d2psi/dv dw
    over the variables v still free, eliminating u_k (its arguments x, y; w any variable) adds

        a_x += a_k g_k,x,     H_xw += H_kw g_k,x  (twice for w = x),     H_xy += H_kk g_k,x g_k,y + a_k g_k,xy

    so the work is the arguments of each u_k times the variables it is coupled with: the forward chain rule
    instead carries every u_k's full Hessian in q, dense once a u_k depends on many q (a director through
    nodal angles). Returns the local partial derivatives (psi's and each g_k's, to be CSE'd with the
    intermediates), the accumulations in order (products and sums of symbols), and the gradient and Hessian
    expressions."""
    zero = sp.Integer(0)
    order = {v: i for i, v in enumerate([*q, *(s for s, _ in inter)])}
    partials: list[tuple[sp.Symbol, sp.Expr]] = []
    pushes: list[tuple[sp.Symbol, sp.Expr]] = []

    def named(e: sp.Expr, label: str, into: list) -> sp.Expr:
        if e.is_Atom:
            return e
        into.append((_sym(label), e))
        return into[-1][0]

    def local(g: sp.Expr, tag: str) -> tuple[dict, dict]:
        args = sorted((v for v in g.free_symbols if v in order), key=order.__getitem__)
        first = {x: sp.diff(g, x) for x in args}
        first = {x: d for x, d in first.items() if d != 0}
        second = {}
        if hessian:
            keys = list(first)
            for i, x in enumerate(keys):
                for y in keys[i:]:
                    d = sp.diff(first[x], y)
                    if d != 0:
                        second[x, y] = named(d, f"{tag}_{order[x]}_{order[y]}", partials)
        return {x: named(d, f"{tag}_{order[x]}", partials) for x, d in first.items()}, second

    adj, H2 = local(psi, "f")
    adj = dict(adj)
    H: dict[sp.Symbol, dict[sp.Symbol, sp.Expr]] = {}

    def add(x: sp.Symbol, y: sp.Symbol, inc: sp.Expr) -> None:
        e = H.setdefault(x, {}).get(y, zero) + inc
        H[x][y] = e
        H.setdefault(y, {})[x] = e

    for (x, y), d in H2.items():
        add(x, y, d)
    for k in reversed(range(len(inter))):
        uk, gk = inter[k]
        a_k = named(adj.pop(uk, zero), f"a_{uk}", pushes)
        row = H.pop(uk, {})
        for w in row:
            if w != uk:
                del H[w][uk]
        h_kk = named(row.pop(uk, zero), f"h_{uk}_{uk}", pushes)
        row = {w: named(e, f"h_{uk}_{order[w]}", pushes) for w, e in row.items() if e != 0}
        if a_k == 0 and h_kk == 0 and not row:
            continue
        g_x, g_xy = local(gk, f"{uk}d")
        for x, d in g_x.items():
            if a_k != 0:
                adj[x] = adj.get(x, zero) + a_k * d
            for w, e in row.items():
                add(x, w, (2 if w == x else 1) * e * d)
        if h_kk != 0:
            hg = {x: named(h_kk * d, f"hg_{uk}_{order[x]}", pushes) for x, d in g_x.items()}
            keys = list(g_x)
            for i, x in enumerate(keys):
                for y in keys[i:]:
                    add(x, y, hg[x] * g_x[y])
        if a_k != 0:
            for (x, y), d in g_xy.items():
                add(x, y, a_k * d)
    n = len(q)
    grad = [adj.get(v, zero) for v in q]
    hess = [H.get(q[i], {}).get(q[j], zero) for i in range(n) for j in range(i, n)] if hessian else []
    return partials, pushes, grad, hess


def _head(defs: list[tuple[sp.Symbol, sp.Expr]]) -> CseBlock:
    """The definitions ``defs`` (symbol, expression; intermediates and their derivatives) CSE'd together, without
    "basic" pre-optimizations, as assignments in a dependency order."""
    head = cse_block([g for _, g in defs], prefix="s", optimizations=None)
    return CseBlock(tuple(_ordered([*head.temporaries, *zip([s for s, _ in defs], head.outputs)])), ())


def derivative_blocks(psi: sp.Expr, q: list[sp.Symbol], inter: list[tuple[sp.Symbol, sp.Expr]]
                      ) -> tuple[CseBlock, CseBlock, CseBlock]:
    """Straight-line code for [psi], [psi, g] and [psi, g, h] (g = dpsi/dq, h its upper triangle, row-major).
    Without intermediates: differentiate psi and CSE. With intermediates u_i = g_i(q, u_<i) (each may use the
    earlier ones) and psi = f(q, u): the local partial derivatives of f and of each g_i, CSE'd in one block with
    the g_i (without CSE's "basic" pre-optimizations: on plate3433 they cost 25 of its 36 s and gave 30 % more
    operations), then the reverse accumulation of ``_reverse``, so that a quantity used many times (a normal,
    a director, a strain) is differentiated once, by its own arguments only."""
    if not inter:
        n = len(q)
        grad = [sp.diff(psi, v) for v in q]
        hess = [sp.diff(grad[i], q[j]) for i in range(n) for j in range(i, n)]
        return cse_block([psi]), cse_block([psi, *grad]), cse_block([psi, *grad, *hess])
    first = cse_block([psi], optimizations=None)
    return (CseBlock((*_head(list(inter)).temporaries, *first.temporaries), first.outputs),
            _reverse_block(psi, q, inter, False), _reverse_block(psi, q, inter, True))


def _reverse_block(psi: sp.Expr, q: list[sp.Symbol], inter: list[tuple[sp.Symbol, sp.Expr]], hessian: bool
                   ) -> CseBlock:
    """[psi, g] (and with ``hessian`` h) by the reverse accumulation of ``_reverse`` (derivative_blocks)."""
    partials, pushes, grad, hess = _reverse(psi, q, inter, hessian)
    rest = cse_block([psi, *grad, *hess], optimizations=None)
    return CseBlock((*_head([*inter, *partials]).temporaries, *pushes, *rest.temporaries), rest.outputs)


def hessian_block(psi: sp.Expr, q: list[sp.Symbol], inter: list[tuple[sp.Symbol, sp.Expr]]) -> CseBlock:
    """[psi, dpsi/dq, the upper-triangle Hessian] alone: derivative_blocks' third block (CSE without "basic")."""
    if not inter:
        n = len(q)
        grad = [sp.diff(psi, v) for v in q]
        return cse_block([psi, *grad, *[sp.diff(grad[i], q[j]) for i in range(n) for j in range(i, n)]],
                         optimizations=None)
    return _reverse_block(psi, q, inter, True)


class TermContext:
    """What a term's density function sees.

    ``r(name, at=None)``: the physical derivative of r named e.g. 'r_x' as a vector of SymPy expressions (one
    per component: spec.components, the first dim of them spatial),
    at the quadrature point (one of the term's ``quantities``) or, with ``at``, at a fixed parametric point
    (one of the term's ``fixed``); ``rbar(...)``: the same in the reference configuration, to be used only
    inside ``ref``; ``point(direction)``: the parametric coordinate of the quadrature point (a point
    parameter); ``ref(expr)``: register a reference point parameter, returns the symbol to use;
    ``c[name]``: element parameters; ``options``: the option set; ``law``: the material law
    (symbolic.materials.MaterialLaw; None for a variant without strain measures), ``law.energy(E, ctx.c)``.
    """

    def __init__(self, spec: ElementSpec, term: EnergyTerm, options: dict[str, str], law: str | None = None):
        """The kernel's input symbols (q, qb, xi, c) and the term's quantities as physical derivatives."""
        from .materials import get_law

        self.spec, self.term, self.options = spec, term, options
        name = spec.check_law(law)
        self.law = get_law(name) if name else None
        self.dim = spec.dim
        self.c = param_symbols(spec)
        size = [self.c[s] for s in spec.sizes]
        slots = [(multi, None) for multi in term.quantities] + [(m, tuple(pt)) for m, pt in term.fixed]
        D = spec.n_components  # components per nodal vector (== dim unless the spec adds e.g. an angle)
        self.q_symbols = [_sym(f"q[{k}]") for k in range(len(slots) * D)]
        self.qb_symbols = [_sym(f"qb[{k}]") for k in range(len(slots) * D)]
        self.xi_symbols = [_sym(f"xi[{d}]") for d in range(len(spec.directions))]
        self._r, self._rbar = {}, {}
        for m, (multi, at) in enumerate(slots):
            factor = sp.Mul(*[s**-k for s, k in zip(size, multi)])
            sl = slice(m * D, (m + 1) * D)
            self._r[multi, at] = sp.Matrix(self.q_symbols[sl]) * factor
            self._rbar[multi, at] = sp.Matrix(self.qb_symbols[sl]) * factor
        self.ref_exprs: list[sp.Expr] = []
        self.intermediates: list[tuple[sp.Symbol, sp.Expr]] = []
        self._points: dict[str, sp.Symbol] = {}
        self.measure = sp.Mul(*size)  # dx dy... = prod(size) dxi dyi

    def _key(self, name: str, at) -> tuple[tuple[int, ...], tuple | None]:
        at = None if at is None else tuple(sp.sympify(a) for a in at)
        for vname, k in self.spec.node_vectors:
            if vname == name:
                return k, at
        ndir = len(self.spec.directions)
        k = [0] * ndir
        for letter in name.removeprefix("r_"):
            k[self.spec.directions.index(letter)] += 1
        return tuple(k), at

    def r(self, name: str, at=None) -> sp.Matrix:
        """Physical gradient by name: 'r_x', 'r_xx', 'r_y' (a declared quantity, or fixed quantity with ``at``)."""
        return self._r[self._key(name, at)]

    def rbar(self, name: str, at=None) -> sp.Matrix:
        """``r(name, at)`` in the reference configuration (only inside ``ref``)."""
        return self._rbar[self._key(name, at)]

    def point(self, direction: str) -> sp.Symbol:
        """Parametric coordinate of the quadrature point in ``direction`` (e.g. x/L in [0, 1])."""
        if direction not in self._points:
            self._points[direction] = self.ref(self.xi_symbols[self.spec.directions.index(direction)])
        return self._points[direction]

    def intermediate(self, expr: sp.Expr) -> sp.Symbol:
        """A symbol u_k for ``expr`` (of the current quantities q, point and element parameters; earlier
        intermediates may occur in it): the derivation differentiates the density by the chain rule through it
        (derivative_blocks), so each u_k is differentiated once, not wherever it occurs -- for densities that
        reuse a costly quantity (a normal, an invariant, a director)."""
        self.intermediates.append((_sym(f"u{len(self.intermediates)}"), sp.sympify(expr)))
        return self.intermediates[-1][0]

    def expanded(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` with the intermediates replaced by their definitions (the last first: it may use earlier)."""
        for u, g in reversed(self.intermediates):
            expr = expr.xreplace({u: g})
        return expr

    def ref(self, expr: sp.Expr) -> sp.Symbol:
        """A point parameter computed once from the reference configuration; point parameters inside
        ``expr`` (e.g. ctx.point) are replaced by their own definitions."""
        earlier = {_sym(f"p[{k}]"): e for k, e in enumerate(self.ref_exprs)}
        self.ref_exprs.append(sp.sympify(expr).xreplace(earlier))
        return _sym(f"p[{len(self.ref_exprs) - 1}]")


def folding(spec: ElementSpec, constants: dict[str, float] | None) -> dict[sp.Symbol, sp.Rational]:
    """c[k] -> the exact binary value of the given float (parameters folded in as constants); checks names."""
    params = param_symbols(spec)
    unknown = set(constants or {}) - set(params)
    if unknown:
        raise ValueError(f"{spec.name}: cannot fold unknown parameters {sorted(unknown)}; known: {list(params)}")
    return {params[name]: sp.Rational(float(value)) for name, value in (constants or {}).items()}


PLASTIC = "plastic"  # the term a path-dependent law adds (plastic_term)


class _PlasticPart:
    """The law a plastic term's density sees: ``energy(E, c, name)`` is the law's plastic part phi(E, c, h) at
    the point's state h (symbols h[k], the point parameters after the reference ones), and keeps E for the
    return map."""

    def __init__(self, law):
        self.law, self.strain = law, None
        self.h = {name: _sym(f"h[{k}]") for k, name in enumerate(law.history)}

    def energy(self, E: sp.Matrix, c: dict, name=None) -> sp.Expr:
        if self.strain is not None:
            raise ValueError(f"law {self.law.name}: a plastic term's density evaluates the law once per point")
        self.strain = E
        return self.law.plastic(E, c, self.h, name) if name is not None else self.law.plastic(E, c, self.h)


class _Unit:
    """A law whose energy is 1: the density then gives the reference volume factor (det J0, ...)."""

    @staticmethod
    def energy(E: sp.Matrix, c: dict, name=None) -> sp.Expr:
        return sp.Integer(1)


def _volume_factor(spec: ElementSpec, term: EnergyTerm, options: dict[str, str], law: str | None) -> sp.Expr:
    """The density of ``term`` with a unit energy: dV / (dx dy dz) at a point, in its reference parameters (the
    same p[k] as the term's, which its density registers in the same order)."""
    ctx = TermContext(spec, term, options, law)
    ctx.law = _Unit()
    return term.density(ctx)


def plastic_term(spec: ElementSpec) -> EnergyTerm:
    """The term "plastic" of a path-dependent law: the variant's ``history_term`` over its plastic cells."""
    base = next(t for t in spec.terms if t.name == spec.history_term)
    return EnergyTerm(PLASTIC, base.quantities, spec.plastic_cells, base.density,
                      "plastic part of the step's incremental potential, over cells (symbolic/plasticity.py)")


def derive_term(spec: ElementSpec, term: EnergyTerm, options: dict[str, str],
                constants: dict[str, float] | None = None, law: str | None = None) -> TermIR:
    """psi = density(ctx) * prod(size); gradient and Hessian w.r.t. the parametric quantities q. With
    ``constants``, the code blocks have those parameters substituted (``psi_expr`` stays symbolic: whether a
    term is emitted does not depend on the folded values). The term PLASTIC of a path-dependent law evaluates
    the law's plastic part at the point's state (_PlasticPart) and also gets the return map (``update``)."""
    ctx = TermContext(spec, term, options, law)
    plastic = _PlasticPart(ctx.law) if term.name == PLASTIC else None
    if plastic is not None:
        ctx.law = plastic
    density = term.density(ctx)
    if plastic is not None:  # the state: point parameters after the reference ones
        slots = {h: _sym(f"p[{len(ctx.ref_exprs) + k}]") for k, h in enumerate(plastic.h.values())}
        density = density.xreplace(slots)
        ctx.intermediates = [(u, g.xreplace(slots)) for u, g in ctx.intermediates]
    symbolic_psi = density * ctx.measure
    fold = folding(spec, constants)
    psi = symbolic_psi.xreplace(fold)
    q = ctx.q_symbols
    inter = [(u, g.xreplace(fold)) for u, g in ctx.intermediates]
    symbolic_psi = ctx.expanded(symbolic_psi)
    blocks = derivative_blocks(psi, q, inter)
    free = set().union(*(e.free_symbols for e in ctx.ref_exprs)) if ctx.ref_exprs else set()
    stray = {s for s in free if s.name.startswith("q[")}
    if stray:
        raise ValueError(f"{spec.name}.{term.name}: reference parameter uses current quantities {stray}")
    leaked = {s for s in symbolic_psi.free_symbols if s.name.startswith(("qb[", "xi["))}
    if leaked:
        raise ValueError(f"{spec.name}.{term.name}: the density uses {leaked} directly; wrap reference "
                         f"quantities in ctx.ref() and use ctx.point() for the point coordinates")
    dg, dg_refused = None, "a path-dependent law: the scheme needs an elastic energy"
    if plastic is None and not (ctx.law is not None and getattr(ctx.law, "history", ())):
        form, dg_refused = in_invariants(ctx, psi, inter)
        if form is not None:
            dg = DiscreteGradientIR(len(form.I), cse_block(form.invariants),
                                    hessian_block(form.psi, form.I, form.intermediates), cse_block(form.apply),
                                    form.curvature)
    update, names = None, ()
    if plastic is not None:
        new = plastic.law.update(ctx.expanded(plastic.strain), ctx.c, plastic.h)
        new["volume"] = _volume_factor(spec, term, options, law) * ctx.measure  # dV per unit parametric weight
        names = tuple(new)
        update = cse_block([sp.sympify(v).xreplace(slots).xreplace(fold) for v in new.values()])
    return TermIR(
        name=term.name,
        description=term.description,
        quantities=term.quantities,
        fixed=tuple((m, tuple(float(x) for x in pt)) for m, pt in term.fixed),
        default_quadrature=term.quadrature,
        n_q=len(q),
        n_p=len(ctx.ref_exprs) + (len(plastic.h) if plastic is not None else 0),
        n_history=len(plastic.h) if plastic is not None else 0,
        update=update,
        update_names=names,
        rule="cells" if plastic is not None else "gauss",
        # a term with intermediates nests its reference parameters too: CSE without "basic" (plate3443_shear's
        # reference frame: 197 s with it, 2 s without, and 10 % more operations, not fewer)
        ref=cse_block([e.xreplace(fold) for e in ctx.ref_exprs], optimizations=None if inter else "basic"),
        psi=blocks[0],
        grad=blocks[1],
        hess=blocks[2],
        psi_expr=symbolic_psi,
        ref_exprs=tuple(ctx.ref_exprs),
        discrete_gradient=dg,
        discrete_gradient_refused=dg_refused,
    )


def derive_output(spec: ElementSpec, output: PointOutput, options: dict[str, str],
                  constants: dict[str, float] | None = None, law: str | None = None) -> OutputIR:
    """The named point values of ``output`` as C-ready blocks: point parameters from (qb, xi, c), values from
    (q, p, c)."""
    probe = EnergyTerm(output.name, output.quantities, (1,) * len(spec.directions), output.values)
    ctx = TermContext(spec, probe, options, law)
    values = output.values(ctx)
    fold = folding(spec, constants)
    leaked = {s for v in values.values() for s in sp.sympify(v).free_symbols if s.name.startswith(("qb[", "xi["))}
    if leaked:
        raise ValueError(f"{spec.name}.{output.name}: the values use {leaked} directly; wrap reference "
                         f"quantities in ctx.ref()")
    return OutputIR(output.name, output.quantities, tuple(values), len(ctx.q_symbols), len(ctx.ref_exprs),
                    cse_block([e.xreplace(fold) for e in ctx.ref_exprs]),
                    cse_block([sp.sympify(v).xreplace(fold) for v in values.values()]))


def option_sets(spec: ElementSpec) -> list[tuple[dict[str, str], str | None]]:
    """The prebuilt (options, law) pairs -- a prebuilt entry's key "law" names its law, default the variant's --
    or every combination of options and laws when the spec lists none."""
    if spec.prebuilt:
        return [(spec.check_options({k: v for k, v in o.items() if k != "law"}), spec.check_law(o.get("law")))
                for o in spec.prebuilt]
    keys = sorted(spec.options)
    return [(dict(zip(keys, combo)), law) for combo in itertools.product(*(spec.options[k] for k in keys))
            for law in (spec.laws or (None,))]


_prebuilt_sets = option_sets  # derive_element's parameter of the same name shadows the function


def derive_element(spec: ElementSpec, option_sets: list[tuple[dict[str, str], str | None]] | None = None,
                   constants: dict[str, float] | None = None) -> ElementIR:
    """The kernel IR of ``spec`` for its prebuilt (options, law) pairs, or for ``option_sets`` (each completed
    with the defaults and checked) when given; ``constants`` ({parameter: value}) are folded into every
    expression."""
    fold = folding(spec, constants)
    params = param_symbols(spec)
    sizes = {s: params[s] for s in spec.sizes}
    shapes = shape_functions(spec)
    blocks = mass_blocks(spec, shapes, params)
    gravity = _gravity(spec, shapes, params)
    scale = tuple(s.subs({sp.Symbol(k, positive=True): v for k, v in sizes.items()}) for s in shapes.scale)
    flavors = []
    chosen = _prebuilt_sets(spec) if option_sets is None else [(spec.check_options(o), spec.check_law(law))
                                                               for o, law in option_sets]
    for opts, law in chosen:
        # a term whose density vanishes for this option set is not emitted
        path_dependent = law is not None and bool(get_law(law).history)
        spec_terms = spec.terms + ((plastic_term(spec),) if path_dependent else ())
        terms = tuple(t for t in (derive_term(spec, t, opts, constants, law) for t in spec_terms)
                      if t.psi_expr != 0)
        outputs = tuple(derive_output(spec, o, opts, constants, law) for o in spec.outputs)
        flavors.append(FlavorIR(flavor_id(opts, law), tuple(sorted(opts.items())), law, terms, outputs))
    n = spec.n_vectors
    return ElementIR(
        name=spec.name,
        title=spec.title,
        spec_hash=spec.content_hash(),
        dim=spec.dim,
        components=spec.components,
        component_mass=tuple(spec.mass_densities.index(d) for d in spec.densities),
        mass_densities=spec.mass_densities,
        n_nodes=spec.n_nodes,
        n_vectors=n,
        n_dof=spec.n_dof,
        directions=spec.directions,
        domain=tuple((float(lo), float(hi)) for lo, hi in spec.domain),
        node_vectors=spec.node_vectors,
        params=spec.params,
        vector_scale=tuple(s.xreplace(fold) for s in scale),
        sizes=spec.sizes,
        measure=cse_block([sp.sympify(spec.measure, locals=params).xreplace(fold)]),
        shape_coefficients=shapes.coefficients,
        basis=spec.basis,
        mass=cse_block([m[a][b].xreplace(fold) for _, m in blocks for a in range(n) for b in range(n)]),
        gravity=cse_block([f.xreplace(fold) for f in gravity]),
        flavors=tuple(flavors),
        options=tuple((k, tuple(v)) for k, v in sorted(spec.options.items())),
        laws=spec.laws,
        law_conditions=spec.law_conditions(),
        nodes=tuple(tuple(str(x) for x in node) for node in spec.nodes),
        law_params=spec.law_params(),
    )
