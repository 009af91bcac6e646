"""Kernel strategies (issue 5, item 4): how an element's internal forces and tangent are computed.

    quadrature   the generated point kernels, summed over the term's Gauss points (the default of the design)
    preint       pre-integrated St. Venant-Kirchhoff tensors (Liu, Tian & Hu 2011; Chrono's PreInt)
    closed_form  W(e) integrated exactly by SymPy for a straight reference, gradient and Hessian with CSE

All three share the C signature of a one-term quadrature eval and its ``ancfgen_batch`` entry point, so statics,
dynamics and the compiled stepper use them unchanged (``ElementType(..., strategy=...)``).

The Gram form. With r = sum_a N_a(xi) e_a (Kronecker structure N_a (x) I_D), the interpolated gradients of a
point are q_m = sum_a T_ma e_a (T: the term's table of shape-function derivatives), and the energies of the
continuum variants depend on q only through the metric M_mn = q_m . q_n (frame indifference), quadratically:

    psi(q) = 1/2 sum A_mnkl M_mn M_kl + sum B_mn M_mn + c0,

with A, B, c0 functions of the point parameters p (J0^-1, det J0) and the element parameters c. They are read
off the kernel's own density psi (derive: density * prod(size)) by SymPy, at q = 0:

    B_mn = 1/2 d^2 psi / dq_m0 dq_n0,   A_mnkl = 1/4 d^4 psi / dq_m0 dq_n0 dq_k1 dq_l1,   c0 = psi(0)

(differentiate 1/2 A M M: the i = 0, j = 1 and i = 1, j = 0 pairings give 2 A_mnkl each), and the identity
psi == the Gram form is checked exactly at random rational (q, p, c) -- a density that is not of this form
(a non-SVK law, assumed strains, elastic lines) is refused. Summing over the points with P_ab = e_a . e_b:

    W(e) = 1/2 sum D_abcd P_ab P_cd + sum C_ab P_ab + W0,
    D_abcd = sum_pts w A_mnkl T_ma T_nb T_kc T_ld,  C_ab = sum_pts w B_mn T_ma T_nb,  W0 = sum_pts w c0,

The reference is stress-free (F = J0 J0^-1 = I at every point), so W and dW/dP vanish at its Pbar: C = -D Pbar
and W0 = -1/2 Pbar D Pbar (checked at setup) and W = 1/2 D dP dP with dP = P - Pbar, formed in the kernel as
u_a . ebar_b + ebar_a . u_b + u_a . u_b (u = e - ebar) -- without the cancellation of O(|D| P^2) terms that
costs the plain form eps / strain^2 of relative accuracy in W. Then S_ab = dW/dP_ab = sum_cd D_abcd dP_cd,
Q_ai = 2 sum_b S_ab e_bi and K_ai,bj = 2 S_ab delta_ij + 4 sum_cf D_(ac)(bf) e_ci e_fj (templates/strategies.c.j2). The tensors come from
the same points, weights and point parameters as the quadrature kernels (the element's rule, any reference:
curved, non-uniform, circular sections), so preint equals them to rounding; for a straight reference the
default rules of beam2d_full and beam3243 integrate the element exactly, beam3333's 2-point rule is its
intended reduced integration. Symmetry: D over unordered pairs {a, b} (NV (NV + 1) / 2 of them), stored as
the packed upper triangle with ebar; the size scales s_a of the kernels' parametric frame are folded in, so the kernel
works on the physical coordinates. Terms with different rules (beam2d_full's centre-line remedy) add up.

The closed form: the same Gram form with the point parameters of a straight, undistorted reference
(rbar_xi = size_d e_d, metric Mbar = diag(size^2)) and the element parameters symbolic. The reference is
stress-free, so psi = 1/2 A (M - Mbar)(M - Mbar) (B and c0 checked to match); with q_m(xi) = sum_a T_ma s_a e_a,
M - Mbar is a polynomial in xi whose coefficients mu are strain-sized, and W = 1/2 sum A mu mu int xi^k xi^l
(the monomials' moments, exact) -- written in P instead, W loses eps / strain^2 to cancellation (measured:
3.5e-12 relative at 3 % strain, against 2e-13 in mu). W(mu(e)) differentiated and CSE'd into C. Isotropic
materials only (the energy is then invariant under the reference's rigid motions; the setup checks that the
reference is one).

Compiled modules: the rendered C is compiled into a shared library under the JIT cache root
(``ancfgen.jit.cache_root()/strategies/<key>``, key = sha256 of ancfgen.jit.key_inputs plus the strategy and
this file's source) and called through ctypes; the batch entry point's address goes to the stepper.
"""

from __future__ import annotations

import ctypes
import hashlib
import itertools
import json
import os
import random
import shutil
import subprocess
import time
import uuid
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np

# SymPy is imported by the functions that derive (ElementType and scenes import this module at start-up)
STRATEGIES = ("quadrature", "preint", "closed_form")
DEFAULTS_FILE = "strategy_defaults.json"  # written by benchmarks/strategies.py


class StrategyError(ValueError):
    """A strategy that the variant or option set does not support."""


def _pairs(n: int) -> list[tuple[int, int]]:
    return [(a, b) for a in range(n) for b in range(a, n)]


# ---- the Gram form, from the variant's density ------------------------------------------------------------
@dataclass(frozen=True)
class GramTerm:
    name: str
    n_m: int  # slots (interpolated gradients) of the term
    exprs: tuple  # (A: n_pairs(n_m)^2 values row-major over slot pairs, B: n_pairs(n_m), c0) in p[k], c[k]
    ctx: object  # the TermContext (point parameters' definitions)


def _flavor_label(variant: str, options: dict[str, str]) -> str:
    return f"{variant} ({', '.join(f'{k} = {v}' for k, v in sorted(options.items())) or 'no options'})"


@cache
def _gram(variant: str, options: tuple[tuple[str, str], ...]) -> tuple[GramTerm, ...]:
    import sympy as sp

    from ancfgen.symbolic.derive import TermContext
    from ancfgen.symbolic.elements import get_spec

    spec, opts = get_spec(variant), dict(options)
    label = _flavor_label(variant, opts)
    D = spec.n_components
    if D != spec.dim or D < 2 or len(spec.directions) != spec.dim:
        raise StrategyError(f"strategy preint: element {label} is not a continuum element (components "
                            f"{spec.components}, directions {spec.directions})")
    out = []
    for term in spec.terms:
        if term.fixed:
            raise StrategyError(f"strategy preint: element {label}, term {term.name} samples fixed points")
        ctx = TermContext(spec, term, opts)
        psi = term.density(ctx) * ctx.measure  # what derive_term emits
        if psi == 0:
            continue
        q = ctx.q_symbols
        n_m = len(term.quantities)
        zero = {s: 0 for s in q}
        sp_pairs = _pairs(n_m)
        B = [sp.diff(psi, q[m * D], q[n * D]).xreplace(zero) / 2 for m, n in sp_pairs]
        A = []
        for m, n in sp_pairs:
            d2 = sp.diff(psi, q[m * D], q[n * D])
            A += [sp.diff(d2, q[k * D + 1], q[l * D + 1]).xreplace(zero) / 4 for k, l in sp_pairs]
        c0 = psi.xreplace(zero)
        _check_gram(psi, ctx, n_m, D, A, B, c0, f"strategy preint: element {label}, term {term.name}")
        out.append(GramTerm(term.name, n_m, (tuple(A), tuple(B), c0), ctx))
    return tuple(out)


def _full(values, n_m: int) -> dict:
    """{(m, n): value} over ordered slot pairs from values over unordered pairs."""
    idx = {}
    for k, (m, n) in enumerate(_pairs(n_m)):
        idx[m, n] = idx[n, m] = values[k]
    return idx


def _check_gram(psi, ctx, n_m, D, A, B, c0, where: str) -> None:
    """psi == 1/2 A M M + B M + c0 exactly at two random rational points (q, p, c)."""
    import sympy as sp
    rng = random.Random(20111)
    free = sorted(psi.free_symbols | set().union(*(e.free_symbols for e in [*A, *B, c0])), key=str)
    npairs = len(_pairs(n_m))
    Af = {}
    for (i, (m, n)), (j, (k, l)) in itertools.product(enumerate(_pairs(n_m)), repeat=2):
        for key in itertools.product(((m, n), (n, m)), ((k, l), (l, k))):
            Af[key] = A[i * npairs + j]
    Bf = _full(B, n_m)
    for _ in range(2):
        vals = {}
        for s in free:  # nu in (0, 1/2): the Lame constants stay finite; positive symbols stay positive
            num = sp.Rational(rng.randint(1, 9), 20) if s == ctx.c.get("nu") else sp.Rational(rng.randint(1, 97), rng.randint(1, 31))
            vals[s] = num if s.is_positive or s == ctx.c.get("nu") else num * rng.choice((1, -1))
        q = [vals.get(s, 0) for s in ctx.q_symbols]
        M = {(m, n): sum(q[m * D + i] * q[n * D + i] for i in range(D)) for m in range(n_m) for n in range(n_m)}
        rebuilt = (sum(Af[(m, n), (k, l)].xreplace(vals) * M[m, n] * M[k, l] for m in range(n_m)
                       for n in range(n_m) for k in range(n_m) for l in range(n_m)) / 2
                   + sum(Bf[m, n].xreplace(vals) * M[m, n] for m in range(n_m) for n in range(n_m))
                   + c0.xreplace(vals))
        if sp.simplify(psi.xreplace(vals) - rebuilt) != 0:
            raise StrategyError(f"{where}: the energy density is not quadratic in the metric q_m . q_n of its "
                                f"gradients (a St. Venant-Kirchhoff-type law in the Green strain)")


@dataclass(frozen=True)
class GramFunctions:
    name: str
    n_m: int
    A: object  # (p rows, c rows) -> GramTerm's A values
    B: object
    c0: object


@cache
def _functions(variant: str, options: tuple[tuple[str, str], ...]) -> tuple[GramFunctions, ...]:
    """The lambdified Gram forms; the SymPy extraction (seconds for the spatial beams) is cached as srepr text
    next to the compiled modules (ancfgen.jit.cache_root()/strategies/gram-<key>.json)."""
    import sympy as sp

    from ancfgen.kernels import cache as jit

    path = jit.cache_root() / "strategies" / f"gram-{_key(variant, dict(options), 'gram')}.json"
    try:
        rows = json.loads(path.read_text())
    except (OSError, ValueError):
        rows = [{"name": g.name, "n_m": g.n_m, "n_p": len(g.ctx.ref_exprs), "A": [sp.srepr(a) for a in g.exprs[0]],
                 "B": [sp.srepr(b) for b in g.exprs[1]], "c0": sp.srepr(g.exprs[2])}
                for g in _gram(variant, options)]
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.name}.tmp-{uuid.uuid4().hex[:8]}")
        tmp.write_text(json.dumps(rows))
        os.replace(tmp, path)
    from ancfgen.symbolic.elements import get_spec

    c = [sp.Symbol(f"c[{k}]", positive=True) for k in range(len(get_spec(variant).params))]
    out = []
    for row in rows:
        p = [sp.Symbol(f"p[{k}]", real=True) for k in range(row["n_p"])]
        fns = [sp.lambdify([p, c], [sp.sympify(x) for x in v], cse=True, modules="numpy")
               for v in (row["A"], row["B"], [row["c0"]])]
        out.append(GramFunctions(row["name"], row["n_m"], *fns))
    return tuple(out)


def gram_terms(variant: str, options: dict[str, str]) -> tuple[GramFunctions, ...]:
    """The Gram forms of the variant's terms for ``options`` (StrategyError when not of that form)."""
    return _functions(variant, tuple(sorted(options.items())))


# ---- preint: the tensors per element -------------------------------------------------------------------------
def scales(el, c: np.ndarray) -> np.ndarray:
    """(n_el, n_vectors): s_a = prod(size_d ** k_ad), the parametric frame of the kernels (et_a = s_a e_a)."""
    from ancfgen.symbolic.elements import get_spec

    sizes, nv = get_spec(el.variant).sizes, len(el.node_vectors)
    out = np.ones((len(c), el.n_vectors))
    for a in range(el.n_vectors):
        for size, k in zip(sizes, el.info.vector_orders()[a]):
            out[:, a] *= c[:, el.params.index(size)] ** k
    return out


def preint_tensors(el, quadrature_terms, dofs: np.ndarray, e_ref: np.ndarray, c: np.ndarray,
                   setup, chunk: int = 256) -> np.ndarray:
    """(n_el, 1, n_pack): per element the packed upper triangle of D over vector pairs, then the reference
    coordinates ebar (see the module docstring), from the quadrature terms' points, weights, tables and point parameters."""
    grams = {g.name: g for g in gram_terms(el.variant, el.options)}
    nv, n_el = el.n_vectors, len(dofs)
    pairs = _pairs(nv)
    ia, ib = np.array(pairs).T
    npair = len(pairs)
    pp = setup(dofs, e_ref, c, *[a for t in quadrature_terms for a in (t.table, t.points)])
    Dt = np.zeros((n_el, npair, npair))
    Ct = np.zeros((n_el, npair))
    W0 = np.zeros(n_el)
    for term, p in zip(quadrature_terms, pp):
        g = grams[term.name]
        n_m, npts = g.n_m, len(term.weights)
        T = term.table[:, :n_m, :]  # (pts, m, a)
        U = T[:, :, None, ia] * T[:, None, :, ib]  # (pts, m, n, pair) = T_ma T_nb
        sl = _pairs(n_m)
        for lo in range(0, n_el, chunk):
            hi = min(lo + chunk, n_el)
            prow = p[lo:hi].reshape(-1, p.shape[-1]).T
            crow = np.repeat(c[lo:hi], npts, axis=0).T
            N = (hi - lo) * npts
            A = np.stack([np.broadcast_to(v, (N,)) for v in g.A(prow, crow)], -1).reshape(hi - lo, npts, len(sl), len(sl))
            B = np.stack([np.broadcast_to(v, (N,)) for v in g.B(prow, crow)], -1).reshape(hi - lo, npts, len(sl))
            c0 = np.broadcast_to(g.c0(prow, crow)[0], (N,)).reshape(hi - lo, npts)
            # over slot pairs: V_(mn) = T_ma T_nb + T_na T_mb for m < n (A, B symmetric in m, n), T_ma T_mb for m = n
            V = np.stack([U[:, m, n] + U[:, n, m] if m != n else U[:, m, m] for m, n in sl], axis=1)  # (pts, sp, pair)
            w = term.weights
            Dt[lo:hi] += np.einsum("p,eprs,prA,psB->eAB", w, A, V, V, optimize=True)
            Ct[lo:hi] += np.einsum("p,epr,prA->eA", w, B, V, optimize=True)
            W0[lo:hi] += c0 @ w
    s = scales(el, c)
    sp_ = s[:, ia] * s[:, ib]
    Dt *= sp_[:, :, None] * sp_[:, None, :]
    Ct *= sp_
    # the reference is stress-free (F = I at every point): S(Pbar) = D Pbar + C = 0 and W(Pbar) = 0, so
    # W = 1/2 D dP dP with dP = P - Pbar; checked here, to rounding of the terms that cancel
    xb = e_ref[dofs]
    X = xb.reshape(n_el, nv, -1)
    from ancfgen.symbolic.elements import get_spec

    pos = position_vectors(get_spec(el.variant))
    X[:, pos] -= X[:, pos[:1]]  # translated to the element, as the kernel does with e (translate_to_element)
    Pbar = np.einsum("eai,ebi->eab", X, X)[:, ia, ib] * np.where(ia == ib, 1.0, 2.0)
    DP = np.einsum("eAB,eB->eA", Dt, Pbar)
    S0 = DP + Ct
    W_ref = np.einsum("eA,eA->e", Pbar, DP / 2 + Ct) + W0
    size = np.abs(DP).max(axis=1) + np.abs(Ct).max(axis=1)
    bad = (np.abs(S0).max(axis=1) > 1e-9 * size) | (np.abs(W_ref) > 1e-9 * np.abs(Pbar * DP).sum(axis=1))
    if bad.any():
        raise StrategyError(f"strategy preint: element {int(np.argmax(bad))} of the {el.variant} mesh is not "
                            f"stress-free in its reference configuration")
    iu = np.triu_indices(npair)
    return np.ascontiguousarray(np.concatenate([Dt[:, iu[0], iu[1]], xb], axis=1)[:, None, :])


# ---- closed form: the Gram form of a straight reference, integrated by SymPy ------------------------------------
CLOSED_FORM = {"beam2d_full": {"material": ("svk",), "poisson": ("full",)}}  # isotropic, one term


@dataclass(frozen=True)
class ClosedForm:
    flavor: str
    grad: object  # CseBlock: W, g[NDOF]
    hess: object  # CseBlock: W, g, h (upper triangle)
    seconds: float  # SymPy derivation (integration, differentiation, CSE)


def check_closed_form(variant: str, options: dict[str, str]) -> None:
    allowed = CLOSED_FORM.get(variant)
    if allowed is None:
        raise StrategyError(f"strategy closed_form: not available for element {variant} (only for "
                            f"{', '.join(CLOSED_FORM)}: small planar elements with an isotropic material)")
    for key, values in allowed.items():
        if options.get(key) not in values:
            raise StrategyError(f"strategy closed_form: element {_flavor_label(variant, options)}: option {key} = "
                                f"{options.get(key)!r} is not supported (needs {key} in {list(values)})")


@cache
def closed_form(variant: str, options: tuple[tuple[str, str], ...]) -> ClosedForm:
    """W(e, c) = int 1/2 A (M - Mbar)(M - Mbar) dxi over the parametric domain for rbar_xi = size_d e_d (Mbar its
    metric, A the Gram form at that reference; B and c0 checked to be -A Mbar and 1/2 Mbar A Mbar), with
    M_mn = q_m . q_n, q_m = sum_a T_ma s_a e_a; exact integration of the xi-monomials, gradient, Hessian, CSE."""
    import sympy as sp

    from ancfgen.symbolic.derive import cse_block, parametric_coordinates, shape_functions
    from ancfgen.symbolic.elements import get_spec
    from ancfgen.symbolic.spec import flavor_id

    t0 = time.perf_counter()
    opts = dict(options)
    check_closed_form(variant, opts)
    spec = get_spec(variant)
    (g,) = _gram(variant, tuple(sorted(opts.items())))
    ctx, D = g.ctx, spec.n_components
    xi = parametric_coordinates(spec)
    size = [ctx.c[s] for s in spec.sizes]
    qb = {}
    for m, multi in enumerate(ctx.term.quantities):
        for i in range(D):
            qb[ctx.qb_symbols[m * D + i]] = size[i] if list(multi) == [int(d == i) for d in range(len(xi))] else 0
    p = {sp.Symbol(f"p[{k}]", real=True): e.xreplace(qb).xreplace(dict(zip(ctx.xi_symbols, xi)))
         for k, e in enumerate(ctx.ref_exprs)}
    A, B, c0 = ([sp.simplify(a.xreplace(p)) for a in part] for part in (g.exprs[0], g.exprs[1], [g.exprs[2]]))
    shapes = shape_functions(spec)
    nv, sl = spec.n_vectors, _pairs(g.n_m)
    mult = [1 if m == n else 2 for m, n in sl]  # the slot pair stands for (m, n) and (n, m)
    Mbar = [sum(qb[ctx.qb_symbols[m * D + i]] * qb[ctx.qb_symbols[n * D + i]] for i in range(D)) for m, n in sl]
    # stress-free straight reference: psi = 1/2 A (M - Mbar)(M - Mbar), i.e. B = -A Mbar, c0 = 1/2 Mbar A Mbar
    AM = [sum(mult[t] * A[r * len(sl) + t] * Mbar[t] for t in range(len(sl))) for r in range(len(sl))]
    if any(sp.simplify(B[r] + AM[r]) != 0 for r in range(len(sl))) or \
            sp.simplify(c0[0] - sum(mult[r] * Mbar[r] * AM[r] for r in range(len(sl))) / 2) != 0:
        raise StrategyError(f"strategy closed_form: element {_flavor_label(variant, opts)} is not stress-free in "
                            f"its straight reference")
    # q_m(xi) = sum_a T_ma s_a e_a; dM_mn(xi) = q_m . q_n - Mbar_mn = sum_k mu_mn,k xi^k: W is a quadratic form in
    # the mu (strain-sized: the large terms of M cancel in them, not in W)
    x = [sp.Symbol(f"x[{k}]", real=True) for k in range(nv * D)]
    s = [sc.xreplace({sp.Symbol(n, positive=True): ctx.c[n] for n in spec.sizes}) for sc in shapes.scale]
    q = [[sum(sp.diff(shapes.parametric[a], *[(v, k) for v, k in zip(xi, multi) if k]) * s[a] * x[a * D + i]
              for a in range(nv)) for i in range(D)] for multi in ctx.term.quantities]
    mus, W = {}, 0
    dM = []
    for r, (m, n) in enumerate(sl):
        poly = sp.Poly(sp.expand(sum(q[m][i] * q[n][i] for i in range(D)) - Mbar[r]), *xi)
        terms = []
        for k, (monomial, coeff) in enumerate(poly.terms()):
            mu = sp.Symbol(f"mu{r}_{k}", real=True)
            mus[mu] = coeff
            terms.append((mu, monomial))
        dM.append(terms)

    def moment(monomial) -> sp.Expr:
        out = sp.Integer(1)
        for k, (lo, hi) in zip(monomial, spec.domain):
            out *= (hi ** (k + 1) - lo ** (k + 1)) / (k + 1)
        return out

    for r, t in itertools.product(range(len(sl)), repeat=2):
        quad = sum(mu1 * mu2 * moment([a + b for a, b in zip(m1, m2)]) for mu1, m1 in dM[r] for mu2, m2 in dM[t])
        W += mult[r] * mult[t] * A[r * len(sl) + t] * quad / 2
    We = W.xreplace(mus)
    grad = [sp.diff(We, v) for v in x]
    hess = [sp.diff(grad[i], x[j]) for i in range(len(x)) for j in range(i, len(x))]
    return ClosedForm(flavor_id(opts), cse_block([We, *grad]), cse_block([We, *grad, *hess]),
                      time.perf_counter() - t0)


# ---- rendering and compiling --------------------------------------------------------------------------------
def render(variant: str, preint: bool, closed_forms: tuple[ClosedForm, ...]) -> str:
    """The C source of a strategy module (deterministic; stamped with variant, template, spec hash, SymPy)."""
    import sympy as sp

    from ancfgen.symbolic.elements import get_spec
    from ancfgen.symbolic.emit import _environment, _hess_targets, c_lines

    spec = get_spec(variant)
    nv, D = spec.n_vectors, spec.n_components
    pairs = _pairs(nv)
    index = {ab: k for k, ab in enumerate(pairs)}
    table = [[index[min(a, b), max(a, b)] for b in range(nv)] for a in range(nv)]
    n = nv * D
    cfs = [{"id": cf.flavor, "ops_grad": cf.grad.op_count(), "ops_hess": cf.hess.op_count(),
            "grad_code": c_lines(cf.grad, ["return", *[f"g[{k}]" for k in range(n)]]),
            "hess_code": c_lines(cf.hess, ["return", *[f"g[{k}]" for k in range(n)], *_hess_targets(n)])}
           for cf in closed_forms]
    for cf in cfs:  # the return goes last
        for key in ("grad_code", "hess_code"):
            lines = cf[key]
            ret = next(k for k, ln in enumerate(lines) if ln.startswith("return "))
            cf[key] = lines[:ret] + lines[ret + 1:] + [lines[ret]]
    header = "\n".join(["/*", f" * {variant} -- kernel strategies: {'preint ' if preint else ''}"
                        f"{' '.join(cf.flavor + ' closed form' for cf in closed_forms)}".rstrip(),
                        " * generated by ancfgen (ancfgen.strategies) -- do not edit", " * template: strategies.c.j2",
                        f" * spec hash: {spec.content_hash()}", f" * sympy: {sp.__version__}", " */"])
    return _environment().get_template("strategies.c.j2").render(
        header=header, variant=variant, name=f"{variant}_strategy", n_vectors=nv, n_components=D, n_dof=n,
        n_params=len(spec.params), n_pairs=len(pairs), n_pack=pack_size(nv, D), pair_table=table,
        mult=[1 if a == b else 2 for a, b in pairs], pair_b=[a for a, _ in pairs],
        pair_f=[b for _, b in pairs], positions=position_vectors(spec), preint=preint, closed_forms=cfs)


def position_vectors(spec) -> list[int]:
    """Indices of the element's position vectors (r at each node: derivative multi-index zero)."""
    return [a for a in range(spec.n_vectors) if not any(spec.node_vectors[a % spec.n_node_vectors][1])]


def pack_size(nv: int, D: int) -> int:
    """Doubles per element of the preint point parameters: D over pairs (packed) and the reference ebar."""
    npair = nv * (nv + 1) // 2
    return npair * (npair + 1) // 2 + nv * D


def _generated_dir() -> Path:
    return Path(str(resources.files("ancfgen.generated")))


def _key(variant: str, options: dict[str, str], strategy: str) -> str:
    from ancfgen.kernels import cache as jit

    inputs = jit.key_inputs(variant, options) | {
        "strategy": strategy, "strategies_source": hashlib.sha256(Path(__file__).read_bytes()).hexdigest(),
        "header": hashlib.sha256((_generated_dir() / f"{variant}.h").read_bytes()).hexdigest()}
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


@dataclass(frozen=True)
class Compiled:
    lib: ctypes.CDLL
    path: Path
    built: bool
    seconds: dict  # {"generate": s, "compile": s} when built here


def compile_module(variant: str, options: dict[str, str], strategy: str) -> Compiled:
    """The strategy's shared library from the cache, rendered and compiled first when missing (an entry is
    complete when its manifest's sha256 of the library matches; two builds of one key are safe: the second
    rename fails and the first entry is used)."""
    from ancfgen.kernels import cache as jit
    from ancfgen.kernels.buildflags import compile_flags

    key = _key(variant, options, strategy)
    root = jit.cache_root() / "strategies"
    entry = root / key
    lib_name = f"lib{variant}_{strategy}.so"

    def complete() -> bool:
        try:
            manifest = json.loads((entry / "manifest.json").read_text())
            return jit._sha256(entry / lib_name) == manifest["sha256"]
        except (OSError, ValueError, KeyError):
            return False

    seconds, built = {}, False
    if not complete():
        t0 = time.perf_counter()
        if strategy == "preint":
            source = render(variant, True, ())
        else:
            source = render(variant, False, (closed_form(variant, tuple(sorted(options.items()))),))
        seconds["generate"] = time.perf_counter() - t0
        root.mkdir(parents=True, exist_ok=True)
        tmp = root / f"{key}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}"
        tmp.mkdir()
        (tmp / f"{variant}_{strategy}.c").write_text(source)
        cmd = [*jit._compiler(), *compile_flags(), "-fPIC", "-shared", "-I", str(_generated_dir()),
               "-o", lib_name, f"{variant}_{strategy}.c", "-lm"]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, check=False)
        seconds["compile"] = time.perf_counter() - t0
        (tmp / "build.log").write_text(" ".join(cmd) + "\n" + proc.stdout + proc.stderr)
        if proc.returncode != 0:
            raise RuntimeError(f"compiling the {strategy} kernels of {variant} failed; log: {tmp / 'build.log'}")
        (tmp / "manifest.json").write_text(json.dumps({"key": key, "sha256": jit._sha256(tmp / lib_name),
                                                       "seconds": seconds}, indent=1) + "\n")
        if entry.exists():  # incomplete: replace
            shutil.rmtree(entry, ignore_errors=True)
        try:
            os.rename(tmp, entry)
            built = True
        except OSError:
            shutil.rmtree(tmp, ignore_errors=True)
            if not complete():
                raise
    return Compiled(ctypes.CDLL(str(entry / lib_name)), entry, built, seconds)


# ---- the kernels as ElementType uses them -------------------------------------------------------------------
_I32 = ctypes.POINTER(ctypes.c_int)
_F64 = ctypes.POINTER(ctypes.c_double)
_ARGS = [ctypes.c_int, _I32, _F64, _F64, ctypes.c_int, _F64, _F64, _F64, _I32, _F64, _I32, _F64, _F64]


def _ptr(a, kind):
    return None if a is None else a.ctypes.data_as(kind)


class StrategyEval:
    """eval(dofs, e, c, *per-term (table, weights, pp), rdofs, Q, kmap, Kv, energy) of one compiled strategy
    kernel, with the bindings' checks; ``address`` is its ancfgen_batch entry point (it reads term 0: the
    element's other terms, e.g. beam2d_full's centre-line term, are integrated into term 0's tensors)."""

    def __init__(self, lib: ctypes.CDLL, symbol: str, el, n_pack: int | None):
        self._fn = getattr(lib, symbol)
        self._fn.argtypes, self._fn.restype = _ARGS, None
        self.address = ctypes.cast(getattr(lib, f"{symbol}_batch"), ctypes.c_void_p).value
        self.n_dof, self.n_c, self.n_pack, self.where = el.n_dof, len(el.params), n_pack, el.variant

    def __call__(self, dofs, e, c, *args):
        """args: (table, weights, pp) per term of the flavor (the kernel reads the first term's), then rdofs, Q,
        kmap, Kv, energy (each may be None), as ElementType.evaluate passes them."""
        (table, weights, pp), (rdofs, Q, kmap, Kv, energy) = args[:3], args[-5:]
        n_el, nd = len(dofs), self.n_dof
        arrays = {"dofs": (dofs, np.int32, (n_el, nd)), "e": (e, np.float64, None), "c": (c, np.float64, (n_el, self.n_c)),
                  "pp": (pp, np.float64, (n_el, 1, self.n_pack) if self.n_pack else None)}
        if Q is not None:
            arrays |= {"rdofs": (rdofs, np.int32, (n_el, nd)), "Q": (Q, np.float64, None)}
        if Kv is not None:
            arrays |= {"kmap": (kmap, np.int32, (n_el, nd * nd)), "Kv": (Kv, np.float64, None)}
        if energy is not None:
            arrays["energy"] = (energy, np.float64, (n_el,))
        for name, (a, dtype, shape) in arrays.items():
            if a is None or a.dtype != dtype or not a.flags.c_contiguous or (shape and a.shape != shape):
                raise ValueError(f"{self.where} strategy kernel: {name} must be a C-contiguous {np.dtype(dtype)} "
                                 f"array{f' of shape {shape}' if shape else ''}")
        if n_el == 0:
            return
        if dofs.min() < 0 or dofs.max() >= len(e):
            raise IndexError("dofs: index out of range of e")
        if Q is not None and rdofs.max() >= len(Q):
            raise IndexError("rdofs: index out of range of Q")
        if Kv is not None and kmap.max() >= len(Kv):
            raise IndexError("kmap: index out of range of Kv")
        self._fn(n_el, _ptr(dofs, _I32), _ptr(e, _F64), _ptr(c, _F64), len(weights), _ptr(table, _F64),
                 _ptr(weights, _F64), _ptr(pp, _F64), _ptr(rdofs if Q is not None else None, _I32), _ptr(Q, _F64),
                 _ptr(kmap if Kv is not None else None, _I32), _ptr(Kv, _F64), _ptr(energy, _F64))


class StrategyModule:
    """What ElementType.module provides (mass, gravity, ... of the quadrature module) with the strategy's
    batch entry point."""

    def __init__(self, base, flavor: str, address: int):
        self._base, self._flavor, self._address = base, flavor, address

    def batch_address(self, flavor: str) -> int:
        if flavor != self._flavor:
            raise KeyError(f"unknown flavor {flavor!r}")
        return self._address

    def __getattr__(self, name: str):
        return getattr(self._base, name)


@cache
def defaults() -> dict:
    """{variant: {flavor: {"strategy": ..., "ns_per_el": {...}}}}: the measured defaults (benchmarks/strategies.py)."""
    path = Path(__file__).with_name(DEFAULTS_FILE)
    return json.loads(path.read_text())["defaults"] if path.is_file() else {}


def default_strategy(variant: str, flavor: str) -> str:
    """The measured winner for the flavor, "quadrature" where nothing was measured or nothing won."""
    return defaults().get(variant, {}).get(flavor, {}).get("strategy", "quadrature")


def _placeholders(n_el: int, terms) -> tuple[np.ndarray, ...]:
    """Point parameters of terms whose kernel reads none (one zero per element: the stepper takes pointers)."""
    return tuple(np.zeros((n_el, 1, 1)) for _ in terms)


def apply(el, strategy: str | None) -> str:
    """Switch ``el`` (an ElementType built with the quadrature kernels) to ``strategy`` (None: the measured
    default; explicit strategies other than quadrature are refused for specialized kernels). Its terms stay
    the quadrature terms: their rules are what preint integrates (and what ElementType.setup passes), the
    point parameters become the tensors (term 0) and placeholders. Returns the strategy used."""
    if strategy is None:
        strategy = "quadrature" if el.specialization else default_strategy(el.variant, el.flavor.id)
    if strategy not in STRATEGIES:
        raise ValueError(f"element {el.variant}: strategy {strategy!r} not one of {list(STRATEGIES)}")
    if strategy == "quadrature":
        return strategy
    label = _flavor_label(el.variant, el.options)
    if el.specialization:
        raise StrategyError(f"element {label}: strategy {strategy} does not combine with specialized kernels")
    if strategy == "closed_form":
        check_closed_form(el.variant, el.options)
    gram_terms(el.variant, el.options)  # StrategyError when the density is not of the Gram form
    lib = compile_module(el.variant, el.options, strategy)
    el.strategy_path = lib.path
    q_terms, q_setup = el.terms, el._setup
    if strategy == "preint":
        kernel = StrategyEval(lib.lib, f"{el.variant}_strategy_preint_eval", el, pack_size(el.n_vectors, el.n_components))

        def setup(dofs, e_ref, c, *_):
            return (preint_tensors(el, q_terms, dofs, e_ref, c, q_setup), *_placeholders(len(dofs), q_terms[1:]))
    else:
        kernel = StrategyEval(lib.lib, f"{el.variant}_strategy_{el.flavor.id}_cf_eval", el, None)

        def setup(dofs, e_ref, c, *_):
            check_straight(el, q_terms, dofs, e_ref, c)
            return _placeholders(len(dofs), q_terms)
    el._setup, el._eval = setup, kernel
    el.module = StrategyModule(el.module, el.flavor.id, kernel.address)
    return strategy


def check_straight(el, q_terms, dofs: np.ndarray, e_ref: np.ndarray, c: np.ndarray, rtol: float = 1e-10) -> None:
    """The closed form's reference: at every point of the element's rule, the reference gradients
    rbar_xi_d = sum_a T_da s_a e_a are orthogonal with lengths size_d and positively oriented (a rigid motion of
    the straight, undistorted element)."""
    from ancfgen.symbolic.elements import get_spec

    sizes = get_spec(el.variant).sizes
    s = scales(el, c)
    D = el.n_components
    et = e_ref[dofs].reshape(len(dofs), el.n_vectors, D) * s[:, :, None]
    for term in q_terms:
        J = np.einsum("pma,eai->epim", term.table[:, :D, :], et)  # (el, pts, i, m): columns rbar_xi_m
        size = np.stack([c[:, el.params.index(n)] for n in sizes], axis=1)
        G = np.einsum("epim,epin->epmn", J, J) / (size[:, None, :, None] * size[:, None, None, :])
        bad = np.abs(G - np.eye(D)).max(axis=(1, 2, 3)) > rtol
        bad |= np.linalg.det(J).min(axis=1) <= 0
        if bad.any():
            raise ValueError(f"element {el.variant}, strategy closed_form: element {int(np.argmax(bad))} of the mesh "
                             f"is not a straight, undistorted element of its length and height (the closed form "
                             f"assumes one); use strategy preint or quadrature")
