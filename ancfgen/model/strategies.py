"""Kernel strategies: how an element's internal forces and tangent are computed.

    quadrature   the generated point kernels, summed over the term's Gauss points (the default of the design)
    preint       pre-integrated St. Venant-Kirchhoff tensors (Liu, Tian & Hu 2011; Chrono's PreInt)
    closed_form  W(e) integrated exactly for a straight reference, gradient and Hessian with CSE

All three come out of the one pipeline (their derivations are in ancfgen.symbolic.strategies, their C in the
variant's kernels: generated/<variant>.c for the prebuilt flavors, the kernel cache for the others and for
every closed form, which is built on demand) and share the C signature of a one-term quadrature eval and its
``ancfgen_batch`` entry point, so statics, dynamics and the compiled stepper use them unchanged
(``ElementType(..., strategy=...)``). This module switches an element to a strategy and computes the
pre-integrated tensors of a mesh; nothing here derives.

The preint tensors. With the Gram form psi = 1/2 A_mnkl M_mn M_kl + B_mn M_mn + c0 of each term at each point
(A, B, c0 from the generated ``gram_<flavor>_<term>(p, c)``), the table T of shape-function derivatives of the
point and P_ab = e_a . e_b, summed over the points of an element:

    W(e) = 1/2 sum D_abcd P_ab P_cd + sum C_ab P_ab + W0,
    D_abcd = sum_pts w A_mnkl T_ma T_nb T_kc T_ld,  C_ab = sum_pts w B_mn T_ma T_nb,  W0 = sum_pts w c0.

The reference is stress-free (F = J0 J0^-1 = I at every point), so W and dW/dP vanish at its Pbar: C = -D Pbar
and W0 = -1/2 Pbar D Pbar (checked here) and the kernel evaluates W = 1/2 D dP dP with dP = P - Pbar, formed as
u_a . ebar_b + ebar_a . u_b + u_a . u_b (u = e - ebar) -- without the cancellation of O(|D| P^2) terms that
costs the plain form eps / strain^2 of relative accuracy in W. The tensors come from the same points, weights
and point parameters as the quadrature kernels (the element's rule, any reference: curved, non-uniform,
circular sections), so preint equals them to rounding; terms with different rules (beam2d_full's centre-line
remedy) add up. Symmetry: D over unordered pairs {a, b} (NV (NV + 1) / 2 of them), stored as the packed upper
triangle with ebar; the size scales s_a of the kernels' parametric frame are folded in, so the kernel works on
the physical coordinates, and positions are taken relative to the element's first one (translation invariance:
Gram products stay of the element's size far from the origin).
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ancfgen.model.element import ElementType, Term

STRATEGIES = ("quadrature", "preint", "closed_form")
DEFAULTS_FILE = "strategy_defaults.json"  # written by the strategies report (ancfgen bench strategies)


class StrategyError(ValueError):
    """A strategy that the variant or option set does not support (the reason comes from the derivation)."""


def pairs(n: int) -> list[tuple[int, int]]:
    """Unordered pairs (a <= b) of n items, row by row (as ancfgen.symbolic.strategies.pairs)."""
    return [(a, b) for a in range(n) for b in range(a, n)]


@cache
def defaults() -> dict:
    """{variant: {flavor: {"strategy": ..., "ns_per_el": {...}}}}: the measured defaults (the strategies report)."""
    path = Path(__file__).with_name(DEFAULTS_FILE)
    return json.loads(path.read_text())["defaults"] if path.is_file() else {}


def default_strategy(variant: str, flavor: str) -> str:
    """The measured winner for the flavor, "quadrature" where nothing was measured or nothing won."""
    return defaults().get(variant, {}).get(flavor, {}).get("strategy", "quadrature")


def _label(el: ElementType) -> str:
    named = el.options | ({"law": el.law} if el.law else {})
    return f"{el.variant} ({', '.join(f'{k} = {v}' for k, v in sorted(named.items())) or 'no options'})"


# ---- preint: the tensors per element -------------------------------------------------------------------------
def scales(el: ElementType, c: np.ndarray) -> np.ndarray:
    """(n_el, n_vectors): s_a = prod(size_d ** k_ad), the parametric frame of the kernels (et_a = s_a e_a)."""
    out = np.ones((len(c), el.n_vectors))
    for a, orders in enumerate(el.info.vector_orders()):
        for size, k in zip(el.info.sizes, orders):
            out[:, a] *= c[:, el.params.index(size)] ** k
    return out


def position_vectors(el: ElementType) -> list[int]:
    """Indices of the element's position vectors (r at each node: derivative multi-index zero)."""
    return [a for a, orders in enumerate(el.info.vector_orders()) if not any(orders)]


def preint_tensors(el: ElementType, quadrature_terms: tuple[Term, ...], dofs: np.ndarray, e_ref: np.ndarray,
                   c: np.ndarray, setup, chunk: int = 256) -> np.ndarray:
    """(n_el, 1, n_pack): per element the packed upper triangle of D over vector pairs, then the reference
    coordinates ebar (see the module docstring), from the quadrature terms' points, weights, tables and point
    parameters (``setup``: the quadrature kernels' setup)."""
    info = el.flavor.preint
    assert info is not None
    grams = {t.name: (t.n_m, t.n_A, t.n_B, getattr(el.module, f"gram_{el.flavor.id}_{t.name}")) for t in info.terms}
    nv, n_el = el.n_vectors, len(dofs)
    ia, ib = np.array(pairs(nv)).T
    npair = len(ia)
    pp = setup(dofs, e_ref, c, *[a for t in quadrature_terms for a in (t.table, t.points)])
    Dt = np.zeros((n_el, npair, npair))
    Ct = np.zeros((n_el, npair))
    W0 = np.zeros(n_el)
    for term, p in zip(quadrature_terms, pp):
        n_m, n_A, n_B, gram = grams[term.name]
        npts = len(term.weights)
        T = term.table[:, :n_m, :]  # (pts, m, a)
        U = T[:, :, None, ia] * T[:, None, :, ib]  # (pts, m, n, pair) = T_ma T_nb
        sl = pairs(n_m)
        # over slot pairs: V_(mn) = T_ma T_nb + T_na T_mb for m < n (A, B symmetric in m, n), T_ma T_mb for m = n
        V = np.stack([U[:, m, n] + U[:, n, m] if m != n else U[:, m, m] for m, n in sl], axis=1)  # (pts, sp, pair)
        w = term.weights
        for lo in range(0, n_el, chunk):
            hi = min(lo + chunk, n_el)
            prow = np.ascontiguousarray(p[lo:hi].reshape(-1, p.shape[-1]))
            crow = np.ascontiguousarray(np.repeat(c[lo:hi], npts, axis=0))
            out = gram(prow, crow).reshape(hi - lo, npts, -1)
            A = out[:, :, :n_A].reshape(hi - lo, npts, len(sl), len(sl))
            B = out[:, :, n_A:n_A + n_B]
            c0 = out[:, :, n_A + n_B]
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
    pos = position_vectors(el)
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


def _placeholders(n_el: int, terms) -> tuple[np.ndarray, ...]:
    """Point parameters of terms whose kernel reads none (one zero per element: the stepper takes pointers)."""
    return tuple(np.zeros((n_el, 1, 1)) for _ in terms)


def check_straight(el: ElementType, q_terms: tuple[Term, ...], dofs: np.ndarray, e_ref: np.ndarray, c: np.ndarray,
                   rtol: float = 1e-10) -> None:
    """The closed form's reference: at every point of the element's rule, the reference gradients
    rbar_xi_d = sum_a T_da s_a e_a are orthogonal with lengths size_d and positively oriented (a rigid motion of
    the straight, undistorted element)."""
    s = scales(el, c)
    D = el.n_components
    et = e_ref[dofs].reshape(len(dofs), el.n_vectors, D) * s[:, :, None]
    size = np.stack([c[:, el.params.index(n)] for n in el.info.sizes], axis=1)
    for term in q_terms:
        J = np.einsum("pma,eai->epim", term.table[:, :D, :], et)  # (el, pts, i, m): columns rbar_xi_m
        G = np.einsum("epim,epin->epmn", J, J) / (size[:, None, :, None] * size[:, None, None, :])
        bad = np.abs(G - np.eye(D)).max(axis=(1, 2, 3)) > rtol
        bad |= np.linalg.det(J).min(axis=1) <= 0
        if bad.any():
            raise ValueError(f"element {el.variant}, strategy closed_form: element {int(np.argmax(bad))} of the mesh "
                             f"is not a straight, undistorted element of its length and height (the closed form "
                             f"assumes one); use strategy preint or quadrature")


# ---- switching an element ------------------------------------------------------------------------------------
def apply(el: ElementType, strategy: str | None) -> str:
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
    if el.specialization:
        raise StrategyError(f"element {_label(el)}: strategy {strategy} does not combine with specialized kernels")
    q_terms, q_setup = el.terms, el._setup
    if el.flavor.preint is None:  # the closed form needs the Gram form too
        raise StrategyError(el.flavor.preint_refused or f"strategy {strategy}: element {_label(el)} has no Gram form")
    if strategy == "preint":
        def setup(dofs, e_ref, c, *_):
            return (preint_tensors(el, q_terms, dofs, e_ref, c, q_setup), *_placeholders(len(dofs), q_terms[1:]))

        el.set_kernels(el.module, "preint", el.module.eval_preint, setup, n_terms=1)
        return strategy
    if el.flavor.closed_form_refused:
        raise StrategyError(el.flavor.closed_form_refused)
    from ancfgen.kernels import cache as kernel_cache

    kernels = kernel_cache.load(el.variant, el.options, law=el.law, closed_form=True)
    el.strategy_path = kernels.path
    module = kernels.module

    def cf_setup(dofs, e_ref, c, *_):
        check_straight(el, q_terms, dofs, e_ref, c)
        return _placeholders(len(dofs), q_terms)

    el.set_kernels(module, f"{el.flavor.id}_cf", getattr(module, f"eval_{el.flavor.id}_cf"), cf_setup, n_terms=1)
    return strategy
