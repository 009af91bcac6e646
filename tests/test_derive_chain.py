"""derive.derivative_blocks with nested intermediates (an intermediate that uses earlier ones) against the
direct differentiation of the fully substituted density: the chain rule, intermediate by intermediate."""

from __future__ import annotations

import numpy as np
import sympy as sp

from ancfgen.symbolic.derive import derivative_blocks


def _run(block, values: dict) -> list[float]:
    env = dict(values)
    for s, e in block.temporaries:
        env[s] = sp.Float(e.xreplace(env), 30)
    return [float(e.xreplace(env)) for e in block.outputs]


def test_nested_intermediates_give_the_exact_gradient_and_hessian():
    q = list(sp.symbols("q0:4", real=True))
    u = list(sp.symbols("u0:3", real=True))
    inter = [(u[0], sp.sin(q[0] * q[1]) + q[3]),            # of q only
             (u[1], u[0] ** 2 + q[2] * u[0] + sp.sqrt(q[1] ** 2 + 1)),  # of q and u0
             (u[2], sp.exp(u[1] - u[0]) * q[0])]           # of u1, u0 and q
    psi = u[2] * q[1] + u[1] ** 3 / 7 + sp.cos(u[0] * q[2])
    full = psi
    for s, g in reversed(inter):
        full = full.xreplace({s: g})
    n = len(q)
    grad = [sp.diff(full, v) for v in q]
    hess = [sp.diff(full, q[i], q[j]) for i in range(n) for j in range(i, n)]
    at = dict(zip(q, np.random.default_rng(3).uniform(-0.8, 0.8, n)))
    want = [float(e.xreplace(at)) for e in [full, *grad, *hess]]
    p_block, g_block, h_block = derivative_blocks(psi, q, inter)
    for block in (p_block, g_block, h_block):
        got = _run(block, at)
        np.testing.assert_allclose(got, want[:len(got)], rtol=1e-13, atol=1e-13)
    assert len(h_block.outputs) == 1 + n + n * (n + 1) // 2
