"""The energy-momentum scheme: the midpoint rule with discrete gradients, for long undamped nonlinear runs.

With q_m = (q_n + q_{n+1}) / 2, t_m = t_n + h / 2 (Gonzalez, J. Nonlinear Sci. 6 (1996) 449; Simo & Tarnow,
ZAMP 43 (1992) 757; constraints as in Gonzalez, Comput. Methods Appl. Mech. Eng. 190 (1999) 1763):

    q_{n+1} - q_n = h (v_n + v_{n+1}) / 2
    M (v_{n+1} - v_n) / h + D (v_n + v_{n+1}) / 2 + Q_dg(q_n, q_{n+1}) - F(q_m, t_m) + G_dg^T lambda = 0
    g(q_{n+1}, t_{n+1}) = 0

on the free DOFs, M constant. Q_dg is the discrete gradient of the strain energy W (Assembly.discrete_gradient,
derived per element in symbolic/discrete_gradient.py): (q_{n+1} - q_n) . Q_dg = W(q_{n+1}) - W(q_n) to round-off.
G_dg is that of the constraints, row by row: G_r(q_m) + (g_r(q_{n+1}) - g_r(q_n) - G_r(q_m) dq) dq_r / |dq_r|^2
(dq_r: the step on the coordinates of row r, both g at t_{n+1}); for the library's linear and quadratic
constraints the correction vanishes.

Multiplying the momentum equation by dq = q_{n+1} - q_n:

    E_kin(n+1) - E_kin(n) + W(q_{n+1}) - W(q_n) = F . dq - h v_m . D v_m - lambda . (g(q_{n+1}) - g(q_n))

For scleronomic constraints, satisfied at both ends, the last term vanishes; for gravity and constant nodal
forces F . dq is minus the change of their potential. So E_kin + W + V is conserved to the Newton tolerance,
whatever h (no growth, as the trapezoidal end of generalized-alpha shows on nonlinear models: the note of
ancfgen.solvers.dynamics), and Rayleigh damping only removes energy. Without external forces and constraints the
midpoint rule keeps the linear and angular momentum (M constant, Q_dg without net force and moment) to
round-off. The scheme has no numerical dissipation: high frequencies that the mesh resolves badly keep their
energy (use generalized-alpha with rho_inf < 1 where they should be damped), and accelerations are the step's
mean (v_{n+1} - v_n) / h, not those at t_{n+1}.

Newton on (q_{n+1}, mu = lambda / b), b = 2 / h^2, with the midpoint tangent (dQ_dg/dq_{n+1} ~ K(q_m) / 2):

    [ M + h^2/4 (K(q_m) + K_lambda(q_m) - dF/dq) + h/2 D   G(q_m)^T ] [dq ]   [ -r / b ]
    [ G(q_{n+1})                                           0        ] [dmu] = [ -g     ]

which differs from the exact Jacobian by O(h) terms (those of Q_dg's correction and of the midpoint strains):
the iteration contracts linearly, quickly for steps that resolve the motion. ``newton = "modified"`` keeps the
factorization while it contracts, as the generalized-alpha step does.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sps

from ancfgen.solvers.state import State, StepFailed

if TYPE_CHECKING:
    from ancfgen.solvers.dynamics import Integrator


def constraint_discrete_gradient(G_m: sps.csr_matrix, g0: np.ndarray, g1: np.ndarray, dq: np.ndarray
                                 ) -> sps.csr_matrix:
    """G_dg: each row of G(q_m) plus (g1_r - g0_r - G_r(q_m) dq) dq_r / |dq_r|^2 on that row's pattern (module
    docstring), so that G_dg dq = g1 - g0; rows whose coordinates do not move keep G(q_m)."""
    G = G_m.tocsr(copy=True)
    G.sum_duplicates()
    defect = g1 - g0 - G @ dq
    step = dq[G.indices]
    rows = np.repeat(np.arange(G.shape[0]), np.diff(G.indptr))
    norm2 = np.bincount(rows, weights=step**2, minlength=G.shape[0])
    scale = np.bincount(rows, weights=G.data**2, minlength=G.shape[0])
    factor = np.where(norm2 > 1e-30 * np.maximum(scale, 1e-300), defect / np.where(norm2 > 0, norm2, 1.0), 0.0)
    G.data = G.data + factor[rows] * step
    return G


class EnergyMomentumStep:
    """The energy-momentum step (module docstring) of an Integrator, which keeps the bookkeeping (mass matrix,
    scales, damping, the factorization between iterations, the initial state) as for generalized-alpha."""

    def __init__(self, integ: Integrator):
        """ValueError when the element has no discrete gradient or error control is asked for."""
        refused = integ.asm.element.discrete_gradient_refused
        if refused:
            raise ValueError(f"scheme energy_momentum: element {integ.asm.element.variant} has no discrete gradient "
                             f"of its energy: {refused}")
        if integ.s.error_tolerance is not None:
            raise ValueError("scheme energy_momentum: error control (error_tolerance) has no error estimate for the "
                             "midpoint rule yet; use fixed steps or generalized-alpha")
        self.integ = integ

    def step(self, st: State, h: float) -> tuple[State, int]:
        """One step of size h (module docstring): the new state and its iterations; StepFailed when Newton does
        not converge."""
        integ = self.integ
        s, free, nf, cs = integ.s, integ.free, len(integ.free), integ.cs
        b = 2.0 / (h * h)
        t_m, t = st.t + h / 2, st.t + h
        q0 = st.q
        # the unknown is the step x = q_{n+1} - q_n, not q_{n+1}: v_{n+1} = 2 x / h - v_n then carries no round-off
        # of the coordinates (|q| eps 2 / h per step, which would walk the momenta off by ~1e-13 per step)
        x = h * st.v + 0.5 * h * h * st.qdd  # predictor
        lam = st.lam.copy()
        previous = np.inf
        modified = s.newton == "modified" and not integ.full_newton
        for it in range(1, s.max_iterations + 1):
            need_tangent = not modified or integ._lu is None or integ._lu_h != h
            q, q_m = q0 + x, q0 + 0.5 * x
            v = 2.0 * x / h - st.v
            Q_dg, K = integ.asm.discrete_gradient(q0, q, tangent=need_tangent)
            r = integ.M @ ((v - st.v)[free] / h) + Q_dg
            if integ.loads is not None:
                r = r - integ.loads.force(q_m, t_m)[free]
            if integ.D is not None:
                r = r + integ.D @ (0.5 * (v + st.v)[free])
            if cs.m:
                g1, G1, _ = cs.evaluate(q, t)
                g0 = cs.evaluate(q0, t, jacobian=False)[0]
                _, G_m, H_m = cs.evaluate(q_m, t, lam)
                G_dg = constraint_discrete_gradient(G_m, g0, g1, x)
                r = r + G_dg[:, free].T @ lam
            rhs = -np.concatenate([r / b, g1]) if cs.m else -r / b
            if not np.all(np.isfinite(rhs)):
                raise StepFailed("non-finite residual")
            if need_tangent:
                assert K is not None
                K = 2.0 * K  # the iteration matrix is written with dQ_dg/dq_n+1 ~ K(q_m) / 2
                if integ.loads is not None:
                    J = integ.loads.jacobian(q_m, t_m)
                    if J is not None:
                        K = K - J[free][:, free]
                if cs.m:
                    K = K + H_m[free][:, free]
                A = integ.M + K * (0.25 * h * h)
                if integ.D is not None:
                    A = A + integ.D * (0.5 * h)
                if cs.m:
                    A = sps.bmat([[A, G_m[:, free].T], [G1[:, free], None]])
                integ._lu, integ._lu_h = integ._factor(A), h
            assert integ._lu is not None  # factored above when there was none
            sol = integ._lu.solve(rhs)
            if not np.all(np.isfinite(sol)):
                raise StepFailed("singular iteration matrix")
            dq = sol[:nf]
            x[free] += dq
            if cs.m:
                lam += b * sol[nf:]
            size = float(np.max(np.abs(dq) / integ.dof_scale)) if nf else 0.0
            if size <= s.tol_increment:
                violation = 0.0
                q = q0 + x
                if cs.m:
                    violation = float(np.max(np.abs(cs.evaluate(q, t, jacobian=False)[0]) / integ.row_scale))
                if violation <= s.tol_constraint:
                    v = 2.0 * x / h - st.v
                    qdd = (v - st.v) / h  # the step's mean acceleration
                    return State(t, q, v, qdd, qdd.copy(), lam), it
            if modified and size > s.modified_contraction * previous:
                integ._lu = None  # contraction too slow: refactor with a fresh tangent
            elif size > 1e3 * previous and it > 2:
                raise StepFailed(f"Newton diverges (|dq| = {size:.2e})")
            previous = size
        raise StepFailed(f"no convergence in {s.max_iterations} iterations")
