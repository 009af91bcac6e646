"""Kernel strategies other than the quadrature point kernels, derived here and emitted like them.

preint -- pre-integrated St. Venant-Kirchhoff-type energies (Liu, Tian & Hu 2011; Chrono's PreInt). With
r = sum_a N_a(xi) e_a the interpolated gradients of a point are q_m = sum_a T_ma e_a (T: the term's table),
and the energies of the continuum variants depend on q only through the metric M_mn = q_m . q_n (frame
indifference), quadratically:

    psi(q) = 1/2 sum A_mnkl M_mn M_kl + sum B_mn M_mn + c0,

A, B, c0 functions of the point parameters p and the element parameters c. They are read off the kernel's own
density psi (derive: density * measure) at q = 0:

    B_mn = 1/2 d^2 psi / dq_m0 dq_n0,   A_mnkl = 1/4 d^4 psi / dq_m0 dq_n0 dq_k1 dq_l1,   c0 = psi(0)

(differentiating 1/2 A M M, the i = 0, j = 1 and i = 1, j = 0 pairings give 2 A_mnkl each), and psi == the
Gram form is checked exactly at random rational (q, p, c): a density that is not of this form (a non-SVK law,
assumed strains, elastic lines) gets no preint kernels, with the reason in the metadata. The runtime
(ancfgen.model.strategies) sums w A T T T T over the points of each element into D_abcd, and the generated
preint kernel evaluates W = 1/2 D dP dP (templates/kernels.c.j2).

closed_form -- the same Gram form with the point parameters of a straight, undistorted reference
(rbar_xi = size_d e_d, metric Mbar = diag(size^2)) and the element parameters symbolic. The reference is
stress-free, so psi = 1/2 A (M - Mbar)(M - Mbar) (B and c0 checked to match); with q_m(xi) = sum_a T_ma s_a e_a,
M - Mbar is a polynomial in xi whose coefficients mu are strain-sized, and W = 1/2 sum A mu mu int xi^k xi^l
(the monomials' moments, exact) -- written in P instead, W would lose eps / strain^2 to cancellation (measured:
3.5e-12 relative at 3 % strain, against 2e-13 in mu). W(mu(e)) is differentiated and CSE'd. Isotropic
materials and a straight reference only (the runtime checks the reference); 20-30 s of SymPy per flavor, so it
is built on demand (ancfgen.kernels.cache), never prebuilt.
"""

from __future__ import annotations

import dataclasses
import itertools
import random
import time

import sympy as sp

from .derive import TermContext, cse_block, parametric_coordinates, shape_functions
from .ir import ClosedFormIR, ElementIR, GramIR, TermIR
from .spec import ElementSpec

# what the closed form supports: the variants, their option values and laws (isotropic material, one term)
CLOSED_FORM = {"beam2d_full": {"law": ("svk",), "poisson": ("full",)}}


class StrategyError(ValueError):
    """A strategy that the variant or option set does not support."""


def pairs(n: int) -> list[tuple[int, int]]:
    """Unordered pairs (a <= b) of n items, row by row."""
    return [(a, b) for a in range(n) for b in range(a, n)]


def flavor_label(variant: str, options: dict[str, str], law: str | None = None) -> str:
    """e.g. "beam2d_full (hypothesis = plane_stress, law = svk, poisson = full)" (for messages)."""
    named = options | ({"law": law} if law else {})
    return f"{variant} ({', '.join(f'{k} = {v}' for k, v in sorted(named.items())) or 'no options'})"


def _q_symbols(n: int) -> list[sp.Symbol]:
    return [sp.Symbol(f"q[{k}]", real=True) for k in range(n)]


def gram_form(spec: ElementSpec, term: TermIR, options: dict[str, str], law: str | None = None) -> GramIR:
    """A, B, c0 of the term's density psi (module docstring); StrategyError when psi is not of that form."""
    D = spec.n_components
    label = flavor_label(spec.name, options, law)
    if D != spec.dim or D < 2 or len(spec.directions) != spec.dim:
        raise StrategyError(f"strategy preint: element {label} is not a continuum element (components "
                            f"{spec.components}, directions {spec.directions})")
    if term.fixed:
        raise StrategyError(f"strategy preint: element {label}, term {term.name} samples fixed points")
    psi = term.psi_expr
    n_m = len(term.quantities)
    q = _q_symbols(n_m * D)
    if not psi.is_polynomial(*q):  # a neo-Hookean ln J, a unit normal: no Gram form, and no need to differentiate
        raise StrategyError(f"strategy preint: element {label}, term {term.name}: the energy density is not a "
                            f"polynomial in its gradients (a law that is not St. Venant-Kirchhoff-type, or "
                            f"kinematics with norms or roots)")
    zero = {s: 0 for s in q}
    slot_pairs = pairs(n_m)

    # every derivative is taken at q = 0: a component that is not differentiated by is set to 0 first, and one
    # that is, right after its last differentiation -- what remains to differentiate shrinks at every step
    def at_zero(expr: sp.Expr, by: tuple[sp.Symbol, ...]) -> sp.Expr:
        for v in dict.fromkeys(by):
            expr = sp.diff(expr, v, by.count(v)).xreplace({v: 0})
        return expr

    used = {q[m * D] for m in range(n_m)} | {q[m * D + 1] for m in range(n_m)}
    first = psi.xreplace({s: 0 for s in q if s not in used})
    B, A = [], []
    for m, n in slot_pairs:
        d_mn = at_zero(first, (q[m * D], q[n * D])).xreplace({q[j * D]: 0 for j in range(n_m)})
        B.append(d_mn.xreplace(zero) / 2)
        A += [at_zero(d_mn, (q[k * D + 1], q[l * D + 1])).xreplace(zero) / 4 for k, l in slot_pairs]
    c0 = psi.xreplace(zero)
    nu = sp.Symbol(f"c[{[p for p, _ in spec.params].index('nu')}]", positive=True) \
        if "nu" in [p for p, _ in spec.params] else None
    _check_gram(psi, q, nu, n_m, D, A, B, c0, f"strategy preint: element {label}, term {term.name}")
    return GramIR(term.name, n_m, term.n_p, tuple(A), tuple(B), c0, cse_block([*A, *B, c0]))


def _check_gram(psi, q, nu, n_m, D, A, B, c0, where: str) -> None:
    """psi == 1/2 A M M + B M + c0 exactly at two random rational points (q, p, c)."""
    rng = random.Random(20111)
    free = sorted(psi.free_symbols | set().union(*(e.free_symbols for e in [*A, *B, c0])), key=str)
    sl = pairs(n_m)
    Af = {}
    for (i, (m, n)), (j, (k, l)) in itertools.product(enumerate(sl), repeat=2):
        for key in itertools.product(((m, n), (n, m)), ((k, l), (l, k))):
            Af[key] = A[i * len(sl) + j]
    Bf = {}
    for k, (m, n) in enumerate(sl):
        Bf[m, n] = Bf[n, m] = B[k]
    for _ in range(2):
        vals = {}
        for s in free:  # nu in (0, 1/2): the Lame constants stay finite; positive symbols stay positive
            num = sp.Rational(rng.randint(1, 9), 20) if s == nu else sp.Rational(rng.randint(1, 97), rng.randint(1, 31))
            vals[s] = num if s.is_positive or s == nu else num * rng.choice((1, -1))
        qv = [vals.get(s, 0) for s in q]
        M = {(m, n): sum(qv[m * D + i] * qv[n * D + i] for i in range(D)) for m in range(n_m) for n in range(n_m)}
        rebuilt = (sum(Af[(m, n), (k, l)].xreplace(vals) * M[m, n] * M[k, l] for m in range(n_m)
                       for n in range(n_m) for k in range(n_m) for l in range(n_m)) / 2
                   + sum(Bf[m, n].xreplace(vals) * M[m, n] for m in range(n_m) for n in range(n_m))
                   + c0.xreplace(vals))
        if sp.simplify(psi.xreplace(vals) - rebuilt) != 0:
            raise StrategyError(f"{where}: the energy density is not quadratic in the metric q_m . q_n of its "
                                f"gradients (a St. Venant-Kirchhoff-type law in the Green strain)")


def check_closed_form(variant: str, options: dict[str, str], law: str | None = None) -> None:
    """StrategyError unless the closed form supports the variant, options and law (CLOSED_FORM)."""
    allowed = CLOSED_FORM.get(variant)
    if allowed is None:
        raise StrategyError(f"strategy closed_form: not available for element {variant} (only for "
                            f"{', '.join(CLOSED_FORM)}: small planar elements with an isotropic material)")
    named = options | {"law": law}
    for key, values in allowed.items():
        if named.get(key) not in values:
            raise StrategyError(f"strategy closed_form: element {flavor_label(variant, options, law)}: {key} = "
                                f"{named.get(key)!r} is not supported (needs {key} in {list(values)})")


def closed_form(spec: ElementSpec, options: dict[str, str], law: str | None, flavor: str, term: TermIR,
                gram: GramIR) -> ClosedFormIR:
    """W(e, c) = int 1/2 A (M - Mbar)(M - Mbar) dxi over the parametric domain for rbar_xi = size_d e_d (Mbar its
    metric, A the Gram form at that reference; B and c0 checked to be -A Mbar and 1/2 Mbar A Mbar), with
    M_mn = q_m . q_n, q_m = sum_a T_ma s_a e_a; exact integration of the xi-monomials, gradient, Hessian, CSE."""
    t0 = time.perf_counter()
    check_closed_form(spec.name, options, law)
    ctx = TermContext(spec, next(t for t in spec.terms if t.name == term.name), options, law)
    D = spec.n_components
    xi = parametric_coordinates(spec)
    size = [ctx.c[s] for s in spec.sizes]
    qb = {}
    for m, multi in enumerate(term.quantities):
        for i in range(D):
            qb[ctx.qb_symbols[m * D + i]] = size[i] if list(multi) == [int(d == i) for d in range(len(xi))] else 0
    p = {sp.Symbol(f"p[{k}]", real=True): e.xreplace(qb).xreplace(dict(zip(ctx.xi_symbols, xi)))
         for k, e in enumerate(term.ref_exprs)}
    A, B, c0 = ([sp.simplify(a.xreplace(p)) for a in part] for part in (gram.A, gram.B, [gram.c0]))
    shapes = shape_functions(spec)
    nv, sl = spec.n_vectors, pairs(gram.n_m)
    mult = [1 if m == n else 2 for m, n in sl]  # the slot pair stands for (m, n) and (n, m)
    Mbar = [sum(qb[ctx.qb_symbols[m * D + i]] * qb[ctx.qb_symbols[n * D + i]] for i in range(D)) for m, n in sl]
    # stress-free straight reference: psi = 1/2 A (M - Mbar)(M - Mbar), i.e. B = -A Mbar, c0 = 1/2 Mbar A Mbar
    AM = [sum(mult[t] * A[r * len(sl) + t] * Mbar[t] for t in range(len(sl))) for r in range(len(sl))]
    if any(sp.simplify(B[r] + AM[r]) != 0 for r in range(len(sl))) or \
            sp.simplify(c0[0] - sum(mult[r] * Mbar[r] * AM[r] for r in range(len(sl))) / 2) != 0:
        raise StrategyError(f"strategy closed_form: element {flavor_label(spec.name, options, law)} is not stress-free "
                            f"in its straight reference")
    # q_m(xi) = sum_a T_ma s_a e_a; dM_mn(xi) = q_m . q_n - Mbar_mn = sum_k mu_mn,k xi^k: W is a quadratic form in
    # the mu (strain-sized: the large terms of M cancel in them, not in W)
    x = [sp.Symbol(f"x[{k}]", real=True) for k in range(nv * D)]
    s = [sc.xreplace({sp.Symbol(n, positive=True): ctx.c[n] for n in spec.sizes}) for sc in shapes.scale]
    q = [[sum(sp.diff(shapes.parametric[a], *[(v, k) for v, k in zip(xi, multi) if k]) * s[a] * x[a * D + i]
              for a in range(nv)) for i in range(D)] for multi in term.quantities]
    mus, W = {}, sp.Integer(0)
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
    return ClosedFormIR(flavor, cse_block([We, *grad]), cse_block([We, *grad, *hess]), time.perf_counter() - t0)


def closed_form_refusal(variant: str, options: dict[str, str], law: str | None) -> str | None:
    """Why the closed form is not available for the options and law, or None."""
    try:
        check_closed_form(variant, options, law)
    except StrategyError as why:
        return str(why)
    return None


def with_strategies(spec: ElementSpec, ir: ElementIR, closed_forms: bool = False) -> ElementIR:
    """``ir`` with each flavor's preint Gram forms (or the reason there are none) and, when ``closed_forms``,
    its closed form (StrategyError if a flavor has none)."""
    flavors = []
    for f in ir.flavors:
        opts = dict(f.options)
        try:
            preint, refused = tuple(gram_form(spec, t, opts, f.law) for t in f.terms), ""
        except StrategyError as why:
            preint, refused = None, str(why)
        cf = None
        if closed_forms:
            check_closed_form(spec.name, opts, f.law)
            if preint is None or len(f.terms) != 1:
                raise StrategyError(f"strategy closed_form: element {flavor_label(spec.name, opts, f.law)} needs "
                                    f"one term of the Gram form ({refused or f'{len(f.terms)} terms'})")
            cf = closed_form(spec, opts, f.law, f.id, f.terms[0], preint[0])
        flavors.append(dataclasses.replace(f, preint=preint, preint_refused=refused, closed_form=cf))
    return dataclasses.replace(ir, flavors=tuple(flavors))


def position_vectors(spec: ElementSpec) -> list[int]:
    """Indices of the element's position vectors (r at each node: derivative multi-index zero)."""
    return [a for a in range(spec.n_vectors) if not any(spec.node_vectors[a % spec.n_node_vectors][1])]


def pack_size(nv: int, D: int) -> int:
    """Doubles per element of the preint point parameters: D over pairs (packed) and the reference ebar."""
    npair = nv * (nv + 1) // 2
    return npair * (npair + 1) // 2 + nv * D
