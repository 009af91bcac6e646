"""Implicit dynamics: generalized-alpha for the index-3 equations of motion (Arnold & Bruls 2007).

    M qdd + Q_int(q) - F_ext(q, t) + G^T lambda = 0,      g(q, t) = 0

on the free DOFs, M constant. With the algorithmic acceleration a (Chung & Hulbert 1993):

    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) qdd_{n+1} + alpha_f qdd_n

alpha_m = (2 rho_inf - 1)/(rho_inf + 1), alpha_f = rho_inf/(rho_inf + 1), gamma = 1/2 + alpha_f - alpha_m,
beta = (gamma + 1/2)^2 / 4. rho_inf = 1 is the trapezoidal rule (no dissipation); Newmark's average
acceleration and HHT-alpha are special cases (``newmark`` and ``hht`` give their parameters).

Newton on (q, lambda) with dqdd/dq = beta' = (1 - alpha_m)/(beta h^2 (1 - alpha_f)). Scaling (Bottasso et al.
2008): the dynamic rows are divided by beta' and the multipliers solved as mu = lambda / beta', so

    [ M + (K + K_lambda - dF/dq)/beta'   G^T ] [dq ]     [ -(M qdd + Q - F + G^T lambda)/beta' ]
    [ G                                  0   ] [dmu]  =  [ -g                                  ]

has entries of order one as h -> 0. ``newton = "modified"`` keeps the factorization across iterations and
steps while Newton contracts fast enough, and refactors otherwise. A step whose Newton iteration fails is
retried with half the step; steps regrow after easy steps; below h_min the run stops with a message and
keeps every step already computed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from .assembly import Assembly
from .constraints import Constraints
from .loads import LoadSet


@dataclass(frozen=True)
class DynamicSettings:
    t_end: float
    h: float
    rho_inf: float = 0.8
    scheme: str = "generalized_alpha"  # or "newmark" (average acceleration), "hht" (alpha from rho_inf)
    newton: str = "full"  # or "modified"
    max_iterations: int = 12
    tol_increment: float = 1e-10  # |dq|_inf <= tol_increment * length_scale
    tol_constraint: float = 1e-11  # |g|_inf <= tol_constraint * length_scale
    modified_contraction: float = 0.3  # refactor when |dq_k| > this * |dq_{k-1}| under modified Newton
    h_min: float | None = None  # default h / 1024
    growth: float = 2.0
    easy_iterations: int = 4

    def parameters(self) -> tuple[float, float, float, float]:
        """(alpha_m, alpha_f, beta, gamma)."""
        r = self.rho_inf
        if not 0 <= r <= 1:
            raise ValueError(f"dynamics: rho_inf must lie in [0, 1], got {r}")
        if self.scheme == "generalized_alpha":
            am, af = (2 * r - 1) / (r + 1), r / (r + 1)
        elif self.scheme == "newmark":
            am, af = 0.0, 0.0
        elif self.scheme == "hht":
            am, af = 0.0, (1 - r) / (1 + r)
        else:
            raise ValueError(f"dynamics: unknown scheme {self.scheme!r}")
        gamma = 0.5 + af - am
        return am, af, (gamma + 0.5) ** 2 / 4, gamma


@dataclass
class State:
    t: float
    q: np.ndarray  # all DOFs
    v: np.ndarray
    qdd: np.ndarray
    a: np.ndarray
    lam: np.ndarray


@dataclass
class DynamicResult:
    converged: bool
    message: str
    state: State
    steps: int = 0
    rejected_steps: int = 0
    newton_iterations: int = 0
    factorizations: int = 0
    seconds: float = 0.0
    history: dict[str, list] = field(default_factory=dict)

    def statistics(self) -> dict:
        return {"converged": self.converged, "message": self.message, "t_end": self.state.t,
                "steps": self.steps, "rejected_steps": self.rejected_steps,
                "newton_iterations": self.newton_iterations, "factorizations": self.factorizations,
                "seconds": self.seconds}


class _Failed(Exception):
    pass


class Integrator:
    """Generalized-alpha for one model: assembly (free DOFs), loads, constraints."""

    def __init__(self, asm: Assembly, loads: LoadSet | None, constraints: Constraints | None,
                 settings: DynamicSettings, length_scale: float = 1.0):
        self.asm, self.loads, self.s = asm, loads, settings
        self.cs = constraints or Constraints(asm.mesh.n_dof)
        self.free = asm.free
        self.length = length_scale
        M = asm.mass_matrix()
        self.M_full = M
        self.M = M[self.free][:, self.free].tocsr()
        self.am, self.af, self.beta, self.gamma = settings.parameters()
        self._lu = None
        self._lu_h = None
        self.factorizations = 0

    # ---- the pieces of the residual -------------------------------------------------------------------------
    def forces(self, q: np.ndarray, t: float, tangent: bool):
        """Q_int - F_ext on the free DOFs, and its tangent (or None)."""
        Q, K, _ = self.asm.internal(q, tangent=tangent)
        if self.loads is not None:
            Q = Q - self.loads.force(q)[self.free]
            if tangent:
                J = self.loads.jacobian(q)
                if J is not None:
                    K = K - J[self.free][:, self.free]
        return Q, K

    def energies(self, st: State) -> dict[str, float]:
        kinetic = 0.5 * st.v @ (self.M_full @ st.v)
        strain = self.asm.strain_energy(st.q)
        return {"kinetic": float(kinetic), "strain": float(strain)}

    def initial_state(self, q0: np.ndarray, v0: np.ndarray, t0: float = 0.0) -> State:
        """Consistent accelerations and multipliers: [M G^T; G 0][qdd; lam] = [F - Q; -d2g/dt2]."""
        free = self.free
        Qf, _ = self.forces(q0, t0, tangent=False)
        m = self.cs.m
        qdd = np.zeros_like(q0)
        lam = np.zeros(m)
        if m:
            _, G, _ = self.cs.evaluate(q0, t0)
            Gf = G[:, free]
            rhs = np.concatenate([-Qf, -self.cs.second_time_derivative(q0, v0, t0)])
            A = sps.bmat([[self.M, Gf.T], [Gf, None]], format="csc")
            sol = spla.splu(A).solve(rhs)
            qdd[free], lam = sol[: len(free)], sol[len(free):]
        else:
            qdd[free] = spla.splu(self.M.tocsc()).solve(-Qf)
        return State(t0, q0.copy(), v0.copy(), qdd, qdd.copy(), lam)

    # ---- one step ---------------------------------------------------------------------------------------------
    def _factor(self, A):
        self.factorizations += 1
        try:
            return spla.splu(A.tocsc())
        except RuntimeError as err:
            raise _Failed(f"singular iteration matrix ({err})") from None

    def step(self, st: State, h: float) -> tuple[State, int]:
        s, free, nf = self.s, self.free, len(self.free)
        am, af, beta, gamma = self.am, self.af, self.beta, self.gamma
        bp = (1 - am) / (beta * h * h * (1 - af))
        t = st.t + h
        # predictor: qdd_{n+1} = 0
        a = (af * st.qdd - am * st.a) / (1 - am)
        q = st.q + h * st.v + h * h * ((0.5 - beta) * st.a + beta * a)
        v = st.v + h * ((1 - gamma) * st.a + gamma * a)
        qdd = np.zeros_like(st.q)
        lam = st.lam.copy()
        previous = np.inf
        modified = s.newton == "modified"
        for it in range(1, s.max_iterations + 1):
            need_tangent = not modified or self._lu is None or self._lu_h != h
            R, K = self.forces(q, t, tangent=need_tangent)
            g, G, Hl = self.cs.evaluate(q, t, lam if self.cs.m else None)
            Gf = G[:, free] if self.cs.m else None
            r1 = (self.M @ qdd[free] + R + (Gf.T @ lam if self.cs.m else 0)) / bp
            rhs = -np.concatenate([r1, g]) if self.cs.m else -r1
            if not np.all(np.isfinite(rhs)):
                raise _Failed("non-finite residual")
            if need_tangent:
                if self.cs.m:
                    K = K + Hl[free][:, free]
                A = self.M + K / bp
                if self.cs.m:
                    A = sps.bmat([[A, Gf.T], [Gf, None]])
                self._lu, self._lu_h = self._factor(A), h
            sol = self._lu.solve(rhs)
            if not np.all(np.isfinite(sol)):
                raise _Failed("singular iteration matrix")
            dq = sol[:nf]
            q[free] += dq
            v[free] += gamma / (beta * h) * dq
            qdd[free] += bp * dq
            if self.cs.m:
                lam += bp * sol[nf:]
            size = float(np.max(np.abs(dq))) if nf else 0.0
            if size <= s.tol_increment * self.length:
                violation = np.max(np.abs(self.cs.evaluate(q, t, jacobian=False)[0])) if self.cs.m else 0.0
                if violation <= s.tol_constraint * self.length:
                    a = a + (1 - af) / (1 - am) * qdd
                    return State(t, q, v, qdd, a, lam), it
            if modified and size > s.modified_contraction * previous:
                self._lu = None  # contraction too slow: refactor with a fresh tangent
            elif size > 1e3 * previous and it > 2:
                raise _Failed(f"Newton diverges (|dq| = {size:.2e})")
            previous = size
        raise _Failed(f"no convergence in {s.max_iterations} iterations")


def integrate(asm: Assembly, loads: LoadSet | None, constraints: Constraints | None, settings: DynamicSettings,
              q0: np.ndarray | None = None, v0: np.ndarray | None = None, length_scale: float = 1.0,
              record: Callable[[State, dict], None] | None = None, every: int = 1,
              progress: Callable[[float], None] | None = None) -> DynamicResult:
    """Run from t = 0 to settings.t_end; ``record(state, info)`` is called at t = 0 and every ``every`` steps
    (and at the end) -- write results as they come there."""
    t0 = time.perf_counter()
    s = settings
    if s.h <= 0 or s.t_end <= 0:
        raise ValueError("dynamics: need h > 0 and t_end > 0")
    integ = Integrator(asm, loads, constraints, s, length_scale)
    q0 = asm.mesh.e_ref.copy() if q0 is None else np.asarray(q0, float).copy()
    v0 = np.zeros_like(q0) if v0 is None else np.asarray(v0, float).copy()
    integ.cs.check(q0, asm.free)
    st = integ.initial_state(q0, v0)
    result = DynamicResult(False, "", st)
    h, h_min = s.h, s.h_min or s.h / 1024
    if record:
        record(st, {"iterations": 0, "h": 0.0})
    while st.t < s.t_end * (1 - 1e-12):
        h_step = min(h, s.t_end - st.t)
        try:
            new, iters = integ.step(st, h_step)
        except _Failed as why:
            result.rejected_steps += 1
            integ._lu = None
            h /= 2
            if h < h_min:
                result.message = (f"stopped at t = {st.t:.6g}: the step to {st.t + 2 * h:.6g} failed ({why}) and "
                                  f"the step size fell below h_min = {h_min:.3g}; every step until then is kept")
                break
            continue
        st = new
        result.steps += 1
        result.newton_iterations += iters
        if iters <= s.easy_iterations and h < s.h:
            h = min(s.h, h * s.growth)
        if record and (result.steps % every == 0 or st.t >= s.t_end * (1 - 1e-12)):
            record(st, {"iterations": iters, "h": h_step})
        if progress:
            progress(st.t / s.t_end)
    else:
        result.converged = True
        result.message = f"reached t = {st.t:.6g} in {result.steps} steps, {result.newton_iterations} iterations"
    result.state = st
    result.factorizations = integ.factorizations
    result.seconds = time.perf_counter() - t0
    return result
