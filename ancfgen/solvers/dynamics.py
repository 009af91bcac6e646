"""Implicit dynamics: generalized-alpha for the index-3 equations of motion (Arnold & Bruls 2007).

    M qdd + Q_int(q) - F_ext(q, t) + G^T lambda = 0,      g(q, t) = 0

on the free DOFs, M constant. With the algorithmic acceleration a (Chung & Hulbert 1993):

    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) qdd_{n+1} + alpha_f qdd_n

alpha_m = (2 rho_inf - 1)/(rho_inf + 1), alpha_f = rho_inf/(rho_inf + 1), gamma = 1/2 + alpha_f - alpha_m,
beta = (gamma + 1/2)^2 / 4. rho_inf = 1 is the trapezoidal rule (no dissipation); Newmark's average
acceleration and HHT-alpha are special cases (``newmark`` and ``hht`` give their parameters). With nonlinear
constraints (unit-length, orthogonality) use rho_inf < 1: at rho_inf = 1 the index-3 iteration lets the
velocity-constraint violation grow (tests/test_rigid3d.py measures it), as Arnold & Bruls (2007) note.

Newton on (q, lambda) with dqdd/dq = beta' = (1 - alpha_m)/(beta h^2 (1 - alpha_f)). Scaling (Bottasso et al.
2008): the dynamic rows are divided by beta' and the multipliers solved as mu = lambda / beta', so

    [ M + (K + K_lambda - dF/dq)/beta'   G^T ] [dq ]     [ -(M qdd + Q - F + G^T lambda)/beta' ]
    [ G                                  0   ] [dmu]  =  [ -g                                  ]

has entries of order one as h -> 0. ``newton = "modified"`` keeps the factorization across iterations and
steps while Newton contracts fast enough, and refactors otherwise; a modified-Newton step that fails is
retried once with full Newton (a fresh tangent every iteration) before the step is cut. A step whose Newton
iteration still fails is retried with half the step; steps regrow after easy steps; below h_min the run stops with a message and
keeps every step already computed.

Optional Rayleigh damping adds D v to the equations of motion, D = alpha M + beta K_0 with K_0 the tangent
stiffness at the initial configuration: linear viscous damping, documented as such (it is not objective
under large rotations when beta > 0: a rigid rotation of a stiffness-damped body dissipates energy).

Error control (``error_tolerance``; None, the default: fixed steps h, cut only when Newton fails). The local
error of q in a step is estimated as Zienkiewicz & Xie do for Newmark (Earthquake Eng. Struct. Dyn. 20 (1991)
871), carried to the generalized-alpha form: with a_n = qdd(t_n + (alpha_m - alpha_f) h) + O(h^2) (Arnold &
Bruls, Multibody Syst. Dyn. 18 (2007) 185), the displacement update differs from the Taylor series by

    e = h^3 qddd (beta - 1/6 + (alpha_m - alpha_f) / 2) ~ h^2 (beta - 1/6 + (alpha_m - alpha_f) / 2) (a_{n+1} - a_n)

(h^2/12 (qdd_{n+1} - qdd_n) for the trapezoidal rule, rho_inf = 1, where a = qdd). The difference is taken of
the algorithmic acceleration a, not of qdd: both give h qddd to leading order, but after large steps
(omega h >> 1) qdd carries the scheme's spurious high-frequency oscillation, decaying only as rho_inf^n, which
a filters out -- with qdd, the spin-up of scenes/spin_up_cable2d.toml drove the controller to steps of 1e-8 s
(benchmarks/error_control.py). The tolerance is on the error at t_end,
relative to the coordinates' sizes (the length scale for positions, 1 for slopes), held by error per unit
step: a step is accepted when max_i |e_i| / size_i <= error_tolerance h / t_end, so the local errors add up to
at most error_tolerance over the run (the global error of an oscillation, whose phase error accumulates, and
not of an unstable motion that amplifies them). With E the ratio of the error to its allowance (e ~ h^3
against an allowance ~ h, so E ~ h^2), the next step is 0.9 h / sqrt(E), clipped to [0.2, growth] h and to
``h_max``; a rejected step (E > 1) is retried at the size the same rule gives; below h_min the run stops.

Energy monitor (``energy_tolerance``, ``EnergyMonitor``): Newton converging at every step does not mean the
run is sound -- at rho_inf = 1 the trapezoidal rule has no numerical dissipation, and a nonlinear flexible model
can gain energy until it blows up while every step still converges (the flexible pendulum of
scenes/pendulum.toml run to 20 s at h = 1e-3 s: H falls by up to 1.2 % of S below H(0) until t = 18.83 s,
then jumps to +136 J in 9 accepted steps and to +9.5e3 J by 18.86 s, where Newton finally fails). After every
converged step, in Python and shared by the compiled and the Python step, the balance of ancfgen.model.energy
is read for the new state before the step is accepted:

    H(t) = E_kin + E_strain + V_gravity - W_loads - W_joints - W_damping

(kinetic plus strain energy minus the work of every non-elastic force since t = 0: conservative loads through
their potential, time-dependent loads, nodal moments, joints -- rheonomic ones put energy in -- and Rayleigh
damping through their work, booked by the trapezoidal rule in the displacement: exact for constant forces,
second order otherwise). H is constant for the exact solution; the scheme's dissipation (rho_inf < 1) only
lowers it, so the criterion is one-sided:

    H(t) - H(0) > energy_tolerance * S(t),   S(t) = max over tau <= t of (E_kin + |E_strain| + |V_gravity|
                                                    + |W_loads| + |W_joints| + |W_damping|)

S is the largest energy in play so far (and at least the round-off floor eps E_ref, E_ref = l^2 max diag(K_0) / 2
with l the model's length scale and K_0 the tangent at the reference: below it the energies are noise, e.g.
the first step of a load that starts while the body is at rest), not H(0): that is 0 for a body released from rest (V_gravity is
measured from the initial state) and does not grow with the energy a drive puts in. H <= S and H(0) =
E_kin(0) + E_strain(0) >= 0, so (H - H(0)) / S <= 1: the tolerance is the fraction of the energy in play that
the balance may gain, in (0, 1] (1 never stops a run); a blow-up's spurious energy soon dominates S and drives
the ratio to 1. A step beyond the tolerance is rejected and the run stops: ``integrate`` raises
EnergyGrowthError with the result up to the last accepted state. The step is not retried with a smaller h: the
criterion is on the drift accumulated since t = 0, which one shorter step does not undo, and the blow-up above
takes 9 steps of 1e-3 s, each converging. ``energy_tolerance = None`` switches the check off (the statistics
are still kept when the caller passes an account to book).

For long undamped nonlinear runs ``scheme = "energy_momentum"`` replaces the family by the midpoint rule with
discrete gradients (ancfgen.solvers.energy_momentum; the same Integrator bookkeeping and compiled step), which
keeps E_kin + E_strain + V_gravity to Newton's tolerance: the pendulum above runs 100 s
(tests/test_energy_momentum.py).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NotRequired, TypedDict

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ancfgen.generated.constraints_binding import SIZES as CONSTRAINT_SIZES
from ancfgen.generated.constraints_binding import address as cs_address
from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import ConstraintError, Constraints
from ancfgen.model.energy import Energies, EnergyAccount
from ancfgen.model.loads import LoadSet, TimeFactor
from ancfgen.solvers.energy_momentum import EnergyMomentumStep
from ancfgen.solvers.state import State, StepFailed

# default energy_tolerance (DynamicSettings; EnergyMonitor): the shipped dynamic scenes gain at most 3.8e-3 of S
# (scenes/slider_crank.toml, in its second step: the drive's work booked by the trapezoidal rule while S is
# still small; the spin-ups 1.5e-3 in their first step, the pendulum 1.6e-8 over 2 s), a blow-up drives the
# ratio to 1 (the 20 s pendulum: 0.75 in the first step of its blow-up)
ENERGY_TOLERANCE = 0.1
ESTIMATOR = "Zienkiewicz-Xie, generalized-alpha form: h^2 (beta - 1/6 + (alpha_m - alpha_f)/2) (a_n+1 - a_n)"


@dataclass(frozen=True)
class DynamicSettings:
    """The integrator's settings: end time, step, scheme and its rho_inf, Newton and its tolerances, step
    control (h_min, growth after easy steps), Rayleigh damping, and the compiled or Python step."""

    t_end: float
    h: float
    rho_inf: float = 0.8
    scheme: str = "generalized_alpha"  # or "newmark" (average acceleration), "hht" (alpha from rho_inf),
    # "energy_momentum" (the midpoint rule with discrete gradients: ancfgen.solvers.energy_momentum)
    newton: str = "full"  # or "modified"
    max_iterations: int = 12
    tol_increment: float = 1e-10  # |dq_i| <= tol_increment * size_i (length_scale for positions, 1 for slopes)
    tol_constraint: float = 1e-11  # |g_r| <= tol_constraint * size_r (the residual's size, Constraints.row_scales)
    modified_contraction: float = 0.3  # refactor when |dq_k| > this * |dq_{k-1}| under modified Newton
    h_min: float | None = None  # default h / 1024
    compiled: bool = True  # the Newton loop of a step in C (ancfgen.solvers._stepper); False: the Python reference
    rayleigh_mass: float = 0.0  # alpha of the Rayleigh damping D = alpha M + beta K_0
    rayleigh_stiffness: float = 0.0  # beta; K_0 = tangent stiffness at the initial configuration (constant)
    growth: float = 2.0
    easy_iterations: int = 4
    energy_tolerance: float | None = ENERGY_TOLERANCE  # stop when H(t) - H(0) > this * S(t) (EnergyMonitor)
    error_tolerance: float | None = None  # error control (module docstring): the error at t_end, relative to
    # the coordinates' sizes; None: fixed steps h (cut only when Newton fails)
    h_max: float | None = None  # error control: the largest step (default t_end / 10); h is the first step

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
        elif self.scheme == "energy_momentum":  # the midpoint rule (ancfgen.solvers.energy_momentum): no rho_inf;
            return 0.0, 0.0, 0.25, 0.5  # the average-acceleration values, its linear equivalent
        else:
            raise ValueError(f"dynamics: unknown scheme {self.scheme!r}")
        gamma = 0.5 + af - am
        return am, af, (gamma + 0.5) ** 2 / 4, gamma


class StepInfo(TypedDict):
    """What ``integrate`` hands ``record`` with each state: the step's Newton iterations and size (0 at t = 0)."""

    iterations: int
    h: float


class ErrorControl(TypedDict):
    """results.json ``solver.error_control``: the step controller's tolerance, its rejected steps and the
    range of the steps it took (s)."""

    tolerance: float
    estimator: str
    rejected_steps: int
    h_smallest: float
    h_largest: float


class EnergyExcess(TypedDict):
    """The step the energy monitor rejected: its time, H - H(0) and S there (J), and their ratio."""

    t: float
    growth: float
    scale: float
    relative: float


class EnergyStatistics(TypedDict):
    """results.json ``solver.energy``: the energy monitor of a run (EnergyMonitor; J and s)."""

    tolerance: float | None  # None: not checked, only measured
    initial: float  # H(0)
    growth: float  # H(t) - H(0) at the last accepted state
    scale: float  # S(t) there
    max_relative_growth: float  # max over accepted states of (H - H(0)) / S
    t_max_growth: float  # where
    exceeded: NotRequired[EnergyExcess]  # the rejected step, when the monitor stopped the run


class DynamicStatistics(TypedDict):
    """``DynamicResult.statistics()``: results.json ``solver`` of a dynamic run."""

    converged: bool
    message: str
    t_end: float  # the time reached
    steps: int
    rejected_steps: int
    newton_iterations: int
    factorizations: int
    seconds: float
    compiled_step: bool
    python_step_reason: NotRequired[str]  # only when the Python step ran
    energy: NotRequired[EnergyStatistics]  # only when the energies were booked (EnergyMonitor)
    error_control: NotRequired[ErrorControl]  # only with error_tolerance


@dataclass
class DynamicResult:
    """The last state of a run and its statistics; ``converged``: t_end reached (``message`` says how, or where
    and why the run stopped)."""

    converged: bool
    message: str
    state: State
    steps: int = 0
    rejected_steps: int = 0
    newton_iterations: int = 0
    factorizations: int = 0
    seconds: float = 0.0
    compiled_step: bool = False  # the Newton loop of each step ran in C (ancfgen.solvers._stepper)
    python_step_reason: str = ""  # why not, when it did not
    energy: EnergyStatistics | None = None  # the energy monitor's, when the energies were booked
    error_control: ErrorControl | None = None  # the step controller's, with error_tolerance

    def statistics(self) -> DynamicStatistics:
        """The run's counts and times, for results.json."""
        out = DynamicStatistics(converged=self.converged, message=self.message, t_end=self.state.t,
                                steps=self.steps, rejected_steps=self.rejected_steps,
                                newton_iterations=self.newton_iterations, factorizations=self.factorizations,
                                seconds=self.seconds, compiled_step=self.compiled_step)
        if not self.compiled_step:
            out["python_step_reason"] = self.python_step_reason
        if self.energy is not None:
            out["energy"] = self.energy
        if self.error_control is not None:
            out["error_control"] = self.error_control
        return out


class EnergyGrowthError(RuntimeError):
    """The energy monitor stopped a run: H(t) - H(0) exceeded energy_tolerance * S(t) (EnergyMonitor).
    ``result``: the run up to the last accepted state (converged false, its message the reason)."""

    def __init__(self, result: DynamicResult):
        """The error of the run ``result``; its message is the result's."""
        super().__init__(result.message)
        self.result = result


class EnergyMonitor:
    """The energy balance of a run, read after every converged step before it is accepted (module docstring).

        H = E_kin + E_strain + V_gravity - W_loads - W_joints - W_damping      (ancfgen.model.energy)
        reject when H - H(0) > tolerance * max(S, floor),  S = max so far of E_kin + E_strain + |V_gravity|
                                                               + |W_*|

    ``account`` books the accepted states (``trial``, then ``commit`` on acceptance); ``tolerance`` None only
    measures."""

    def __init__(self, account: EnergyAccount, tolerance: float | None, floor: float = 0.0):
        """A monitor with nothing booked yet (``start`` books the initial state); ``floor``: the least S (J),
        the energies' round-off (module docstring)."""
        if tolerance is not None and not 0 < tolerance <= 1:  # (False for NaN)
            raise ValueError(f"dynamics: energy_tolerance must lie in (0, 1] (or be None), got {tolerance}")
        self.account, self.tolerance, self.floor = account, tolerance, floor
        self.initial = self.scale = self.growth = self.max_growth = self.t_max = 0.0
        self.exceeded: EnergyExcess | None = None

    @staticmethod
    def in_play(e: Energies) -> float:
        """E_kin + E_strain + |V_gravity| + |W_loads| + |W_joints| + |W_damping| + D_plastic (J)."""
        return (e.E_kin + abs(e.E_strain) + abs(e.V_gravity) + abs(e.W_loads) + abs(e.W_joints)
                + abs(e.W_damping) + e.D_plastic)

    def start(self, st: State) -> None:
        """Book the initial state: H(0) and S(0)."""
        e = self.account.trial(st.q, st.v, st.t, st.lam)
        self.account.commit()
        self.initial, self.scale, self.t_max = e.E_total, self.in_play(e), st.t

    def check(self, st: State) -> str | None:
        """Read the energies of a converged step's state: None (booked) within the tolerance, else why not
        (nothing booked)."""
        e = self.account.trial(st.q, st.v, st.t, st.lam)
        scale = max(self.scale, self.in_play(e))
        growth = e.E_total - self.initial
        relative = growth / max(scale, self.floor) if growth > 0 else 0.0
        if self.tolerance is not None and (relative > self.tolerance or not math.isfinite(e.E_total)):
            self.exceeded = EnergyExcess(t=st.t, growth=growth, scale=scale, relative=relative)
            return (f"the energy grew beyond energy_tolerance = {self.tolerance:g} in the step to t = {st.t:.6g} s "
                    f"although Newton converged: H(t) - H(0) = {growth:.4g} J, {relative:.3g} of the energy in play "
                    f"S = {scale:.4g} J (H(0) = {self.initial:.6g} J)")
        self.account.commit()
        self.scale, self.growth = scale, growth
        if relative > self.max_growth:
            self.max_growth, self.t_max = relative, st.t
        return None

    def statistics(self) -> EnergyStatistics:
        """For results.json (``solver.energy``)."""
        out = EnergyStatistics(tolerance=self.tolerance, initial=self.initial, growth=self.growth, scale=self.scale,
                               max_relative_growth=self.max_growth, t_max_growth=self.t_max)
        if self.exceeded is not None:
            out["exceeded"] = self.exceeded
        return out


def _band_index(i: np.ndarray, j: np.ndarray, perm: np.ndarray, kl: int, ldab: int) -> np.ndarray:
    """Position of A[i, j] (unpermuted unknowns) in LAPACK band storage of the permuted matrix."""
    pi, pj = perm[i], perm[j]
    return (2 * kl + pi - pj + pj * ldab).astype(np.int32)


class ElementBatch(TypedDict):
    """One batch of the element ABI (ancfgen_abi.h) for the compiled step: the kernel's address, its terms'
    tables, weights and point parameters, and the element arrays with their scatter maps."""

    address: int
    tables: list[np.ndarray]
    weights: list[np.ndarray]
    pp: list[np.ndarray]
    dofs: np.ndarray
    params: np.ndarray
    rdofs: np.ndarray
    kmap: np.ndarray
    dg: NotRequired[DiscreteGradientBatch]  # the mesh's discrete gradient (energy-momentum scheme)


class DiscreteGradientBatch(TypedDict):
    """The discrete gradient's entry point (ancfgen_batch_dg) with the quadrature kernels' terms, for the same
    elements as the batch it belongs to."""

    address: int
    tables: list[np.ndarray]
    weights: list[np.ndarray]
    pp: list[np.ndarray]


class ConstraintBatch(TypedDict):
    """One constraint group for the compiled step: the kernel's address, its instances' DOFs, parameters and
    rows, their positions in the band storage (gband: G, gtband: G^T, hband: H), and the work arrays."""

    address: int
    dofs: np.ndarray
    c: np.ndarray
    rows: np.ndarray
    qfree: np.ndarray
    gband: np.ndarray
    gtband: np.ndarray
    hband: np.ndarray
    g: np.ndarray
    G: np.ndarray
    H: np.ndarray
    lam: np.ndarray
    g0: np.ndarray  # energy-momentum: g at the step's start
    Gm: np.ndarray  # energy-momentum: G at the midpoint, then the discrete gradient of g


class StepperParameters(TypedDict):
    """What ancfgen.solvers._stepper.Stepper is built from (its constructor reads these keys): sizes, the
    tangent's CSR pattern with the mass and damping values on it, the band permutation, the external forces F
    (refreshed in place), the scheme's parameters, Newton's tolerances and the batches."""

    n: int
    m: int
    free: np.ndarray
    indptr: np.ndarray
    indices: np.ndarray
    Mv: np.ndarray
    Dv: np.ndarray
    kband: np.ndarray
    perm: np.ndarray
    bandwidth: int
    F: np.ndarray
    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float
    tol_increment: float
    tol_constraint: float
    dof_scale: np.ndarray
    row_scale: np.ndarray
    max_iterations: int
    modified: int
    contraction: float
    singular_pivot: float
    elements: list[ElementBatch]
    constraints: list[ConstraintBatch]
    energy_momentum: int  # the energy-momentum scheme's step (ancfgen.solvers.energy_momentum) instead
    n_all: int  # all DOFs (the coordinates the step reads and writes)


class CompiledStepper:
    """The arrays of ancfgen.solvers._stepper.Stepper: element batches, constraint groups, band maps.

    Unknowns: the free DOFs, then the multipliers; permuted by reverse Cuthill-McKee of the iteration
    matrix's pattern so that LAPACK's banded LU (dgbtrf) serves, with bandwidth printed in ``bandwidth``."""

    def __init__(self, integ: Integrator):
        """The arrays of the integrator's model, its band permutation, and the compiled Stepper built on them."""
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        from ancfgen.solvers._stepper import Stepper

        asm, cs, s = integ.asm, integ.cs, integ.s
        n, m = asm.n_free, cs.m
        reduced = -np.ones(asm.n_dof, dtype=np.int64)
        reduced[asm.free] = np.arange(n)
        rows_k = np.repeat(np.arange(n), np.diff(asm.indptr))
        cols_k = asm.indices.astype(np.int64)
        # constraint pattern (G, G^T, H) on the free DOFs
        pat_r, pat_c = [rows_k], [cols_k]
        groups = []
        for kind, grp in cs.groups.items():
            dofs, rows, *_ = cs.arrays()[kind]
            n_q, n_g, _ = CONSTRAINT_SIZES[kind]
            qf = reduced[dofs]
            gi = np.repeat(rows, n_q, axis=1).reshape(-1, n_g, n_q) + n
            gj = np.broadcast_to(qf[:, None, :], gi.shape)
            ok = gj >= 0
            pat_r += [gi[ok], gj[ok]]
            pat_c += [gj[ok], gi[ok]]
            hi = np.repeat(qf, n_q, axis=1).reshape(-1, n_q, n_q)
            hj = np.broadcast_to(qf[:, None, :], hi.shape)
            hok = (hi >= 0) & (hj >= 0)
            pat_r.append(hi[hok])
            pat_c.append(hj[hok])
            groups.append((kind, grp, dofs, rows, qf, gi, gj, ok, hi, hj, hok))
        N = n + m
        pr, pc = np.concatenate(pat_r), np.concatenate(pat_c)
        pattern = sps.csr_matrix((np.ones(len(pr)), (pr, pc)), shape=(N, N))
        order = reverse_cuthill_mckee(pattern, symmetric_mode=True)
        perm = np.empty(N, dtype=np.int64)
        perm[order] = np.arange(N)
        kl = int(np.abs(perm[pr] - perm[pc]).max()) if len(pr) else 0
        ldab = 3 * kl + 1
        self.bandwidth = kl
        M = integ.M.tocoo()
        key_k = rows_k * N + cols_k
        key_m = M.row.astype(np.int64) * N + M.col
        where = np.searchsorted(key_k, key_m)
        if np.any(key_k[np.minimum(where, len(key_k) - 1)] != key_m):
            raise ValueError("compiled step: the mass matrix pattern leaves the stiffness pattern")
        Mv = np.zeros(len(key_k))
        np.add.at(Mv, where, M.data)
        Dv = np.zeros(len(key_k))
        if integ.D is not None:
            Dc = integ.D.tocoo()
            at = np.searchsorted(key_k, Dc.row.astype(np.int64) * N + Dc.col)
            np.add.at(Dv, at, Dc.data)
        self.loads = integ.loads
        self.free = asm.free
        F = np.zeros(n)  # refreshed by set_time
        el = asm.element
        p: StepperParameters = {
            "n": n, "m": m, "free": asm.free.astype(np.int32), "indptr": asm.indptr, "indices": asm.indices,
            "Mv": Mv, "Dv": Dv, "kband": _band_index(rows_k, cols_k, perm, kl, ldab), "perm": perm.astype(np.int32),
            "bandwidth": kl, "F": F,
            "alpha_m": integ.am, "alpha_f": integ.af, "beta": integ.beta, "gamma": integ.gamma,
            "tol_increment": s.tol_increment, "tol_constraint": s.tol_constraint,
            "dof_scale": np.ascontiguousarray(integ.dof_scale), "row_scale": np.ascontiguousarray(integ.row_scale),
            "max_iterations": s.max_iterations, "modified": int(s.newton == "modified"),
            "contraction": s.modified_contraction, "singular_pivot": 1e-13,
            "elements": ([ElementBatch(address=el.batch_address(),
                                       tables=[t.table for t in el.terms], weights=[t.weights for t in el.terms],
                                       pp=list(asm.pp), dofs=asm.dofs, params=asm.mesh.params,
                                       rdofs=asm.rdofs, kmap=asm.kmap)] if asm.mesh.n_elements else [])
            + self._moment_group(integ, reduced),
            "constraints": [],
            "energy_momentum": int(s.scheme == "energy_momentum"), "n_all": asm.n_dof,
        }
        if s.scheme == "energy_momentum" and asm.mesh.n_elements:
            p["elements"][0]["dg"] = DiscreteGradientBatch(
                address=el.dg_address(), tables=[t.table for t in el.terms], weights=[t.weights for t in el.terms],
                pp=list(asm.discrete_gradient_pp()))
        self.params: list[tuple[Any, np.ndarray]] = []  # (constraint group, its parameter array)
        for kind, grp, dofs, rows, qf, gi, gj, ok, hi, hj, hok in groups:
            n_q, n_g, _ = CONSTRAINT_SIZES[kind]
            gband = -np.ones(gi.shape, dtype=np.int32)
            gtband = -np.ones(gi.shape, dtype=np.int32)
            gband[ok] = _band_index(gi[ok], gj[ok], perm, kl, ldab)
            gtband[ok] = _band_index(gj[ok], gi[ok], perm, kl, ldab)
            hband = -np.ones(hi.shape, dtype=np.int32)
            hband[hok] = _band_index(hi[hok], hj[hok], perm, kl, ldab)
            c = cs.parameters(grp, 0.0)
            self.params.append((grp, c))
            p["constraints"].append({
                "address": cs_address(kind), "dofs": dofs, "c": c, "rows": rows.astype(np.int32),
                "qfree": qf.astype(np.int32), "gband": gband.reshape(len(dofs), -1),
                "gtband": gtband.reshape(len(dofs), -1), "hband": hband.reshape(len(dofs), -1),
                "g": np.zeros((len(dofs), n_g)), "G": np.zeros((len(dofs), n_g * n_q)),
                "H": np.zeros((len(dofs), n_q * n_q)), "lam": np.zeros((len(dofs), n_g)),
                "g0": np.zeros((len(dofs), n_g)), "Gm": np.zeros((len(dofs), n_g * n_q))})
        self.cs = cs
        self.F = F
        if integ.loads is not None:
            F[...] = integ.loads.configuration_independent(0.0)[asm.free]
        self.timed_loads = integ.loads is not None and bool(integ.loads.timed)
        self.rheonomic = [(g, c) for g, c in self.params if any(callable(v) for ps in g.params for v in ps)]
        self.stepper = Stepper(p)

    def _moment_group(self, integ: Integrator, reduced: np.ndarray) -> list[ElementBatch]:
        """The nodal moments (configuration-dependent loads) as one more batch of the element ABI: the generated
        load kernel adds -F and -dF/de at the moment's gradient coordinates (their CSR positions in the tangent's
        pattern); its parameters M f(t) are refreshed by set_time."""
        self.moments: list[tuple[np.ndarray, float, TimeFactor]] = ([] if integ.loads is None
                                                                    else list(integ.loads.moments))
        self.moment_c = np.zeros((len(self.moments), 1))
        if not self.moments:
            return []
        from ancfgen.generated import loads_binding

        asm = integ.asm
        dofs = np.ascontiguousarray([d for d, _, _ in self.moments], dtype=np.int32)
        rdofs = np.ascontiguousarray(reduced[dofs], dtype=np.int32)
        kmap = -np.ones((len(dofs), 4), dtype=np.int32)
        for k, rd in enumerate(rdofs):
            for a, (i, j) in enumerate((i, j) for i in rd for j in rd):
                if i < 0 or j < 0:
                    continue
                row = asm.indices[asm.indptr[i]:asm.indptr[i + 1]]
                at = int(np.searchsorted(row, j))
                if at >= len(row) or row[at] != j:
                    raise ValueError(f"compiled step: the moment on DOFs {list(dofs[k])} reaches outside the "
                                     f"tangent's pattern")
                kmap[k, a] = asm.indptr[i] + at
        self._moment_params(0.0)
        return [ElementBatch(address=loads_binding.batch_address("planar_moment"), tables=[], weights=[], pp=[],
                             dofs=dofs, params=self.moment_c, rdofs=rdofs, kmap=kmap)]

    def _moment_params(self, t: float) -> None:
        for k, (_, M, factor) in enumerate(self.moments):
            self.moment_c[k, 0] = M * (1.0 if factor is None else factor(t))

    def set_time(self, t: float, forces_at: float | None = None) -> None:
        """Refresh the external forces and the moments' time factors at ``forces_at`` (default t; the
        energy-momentum step takes them at the midpoint) and the parameters of rheonomic constraints at t (in
        place: the stepper holds the arrays)."""
        t_f = t if forces_at is None else forces_at
        if self.timed_loads and self.loads is not None:
            self.F[...] = self.loads.configuration_independent(t_f)[self.free]
        if self.moments:
            self._moment_params(t_f)
        for grp, c in self.rheonomic:
            c[...] = self.cs.parameters(grp, t)


class Integrator:
    """Generalized-alpha for one model: assembly (free DOFs), loads, constraints."""

    def __init__(self, asm: Assembly, loads: LoadSet | None, constraints: Constraints | None,
                 settings: DynamicSettings, length_scale: float = 1.0):
        """The free-DOF mass matrix, the scheme's parameters, the convergence scales and the Rayleigh damping
        matrix, once per run."""
        self.asm, self.loads, self.s = asm, loads, settings
        self.cs = constraints or Constraints(asm.n_dof)
        self.free = asm.free
        self.length = length_scale
        scales = asm.coordinate_scales(length_scale)
        self.dof_scale = scales[self.free]
        self.row_scale = self.cs.row_scales(scales)
        M = asm.mass_matrix()
        self.M_full = M
        self.M = M[self.free][:, self.free].tocsr()
        self.am, self.af, self.beta, self.gamma = settings.parameters()
        self.D: sps.csr_matrix | None = None
        if settings.rayleigh_mass or settings.rayleigh_stiffness:
            _, K0, _ = asm.internal(asm.e_ref)
            self.D = (settings.rayleigh_mass * self.M + settings.rayleigh_stiffness * K0).tocsr()
        # the energy-momentum scheme's step instead of generalized-alpha's (ancfgen.solvers.energy_momentum)
        self.energy_momentum = EnergyMomentumStep(self) if settings.scheme == "energy_momentum" else None
        self._lu: spla.SuperLU | None = None  # the iteration matrix's factors, kept under modified Newton
        self._lu_h: float | None = None  # the step they were factored for
        self.factorizations = 0
        self.full_newton = False  # set for one retry when a modified-Newton step fails

    def local_error(self, st: State, new: State, h: float) -> float:
        """The step's local error of q against what error per unit step allows (<= 1: accept; module
        docstring): max_i |h^2 c (a_{n+1} - a_n)_i| / (tol size_i h / t_end), c = beta - 1/6 +
        (alpha_m - alpha_f) / 2, a the algorithmic acceleration."""
        assert self.s.error_tolerance is not None and self.energy_momentum is None  # (refused by that scheme)
        c = abs(self.beta - 1.0 / 6.0 + (self.am - self.af) / 2.0)
        e = h * h * c * np.abs((new.a - st.a)[self.free])
        # Newton leaves q within tol_increment size_i of the step's solution, so qdd (and a) within beta' times that
        # (beta' = (1 - alpha_m) / (beta h^2 (1 - alpha_f))): the estimate's noise is h-independent, and an
        # allowance below it (error per unit step shrinks with h) would cut the step without end
        noise = 10 * c * (1 - self.am) / (self.beta * (1 - self.af)) * self.s.tol_increment * self.dof_scale
        allowed = np.maximum(self.s.error_tolerance * self.dof_scale * h / self.s.t_end, noise)
        return float(np.max(e / allowed)) if len(e) else 0.0

    # ---- the pieces of the residual -------------------------------------------------------------------------
    def forces(self, q: np.ndarray, t: float, tangent: bool):
        """Q_int - F_ext on the free DOFs, and its tangent (or None)."""
        Q, K, _ = self.asm.internal(q, tangent=tangent)
        if self.loads is not None:
            Q = Q - self.loads.force(q, t)[self.free]
            if tangent:
                J = self.loads.jacobian(q, t)
                if J is not None:
                    K = K - J[self.free][:, self.free]
        return Q, K

    def energies(self, st: State) -> dict[str, float]:
        """Kinetic v^T M v / 2 and strain energy of a state (J)."""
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
            raise StepFailed(f"singular iteration matrix ({err})") from None

    def step(self, st: State, h: float) -> tuple[State, int]:
        """One step of size h by Newton on (q, mu) (module docstring), in Python: the new state and its
        iterations; StepFailed when Newton does not converge. The energy-momentum scheme's step when chosen."""
        if self.energy_momentum is not None:
            return self.energy_momentum.step(st, h)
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
        modified = s.newton == "modified" and not self.full_newton
        for it in range(1, s.max_iterations + 1):
            need_tangent = not modified or self._lu is None or self._lu_h != h
            R, K = self.forces(q, t, tangent=need_tangent)
            g, G, Hl = self.cs.evaluate(q, t, lam if self.cs.m else None)
            Gf = G[:, free] if self.cs.m else None
            r1 = self.M @ qdd[free] + R + (Gf.T @ lam if Gf is not None else 0)
            if self.D is not None:
                r1 = r1 + self.D @ v[free]
            r1 = r1 / bp
            rhs = -np.concatenate([r1, g]) if self.cs.m else -r1
            if not np.all(np.isfinite(rhs)):
                raise StepFailed("non-finite residual")
            if need_tangent:
                if self.cs.m:
                    K = K + Hl[free][:, free]
                A = self.M + K / bp
                if self.D is not None:
                    A = A + self.D * (gamma / (beta * h) / bp)
                if Gf is not None:
                    A = sps.bmat([[A, Gf.T], [Gf, None]])
                self._lu, self._lu_h = self._factor(A), h
            assert self._lu is not None  # factored above when there was none
            sol = self._lu.solve(rhs)
            if not np.all(np.isfinite(sol)):
                raise StepFailed("singular iteration matrix")
            dq = sol[:nf]
            q[free] += dq
            v[free] += gamma / (beta * h) * dq
            qdd[free] += bp * dq
            if self.cs.m:
                lam += bp * sol[nf:]
            size = float(np.max(np.abs(dq) / self.dof_scale)) if nf else 0.0
            if size <= s.tol_increment:
                g_new = self.cs.evaluate(q, t, jacobian=False)[0] if self.cs.m else np.zeros(0)
                violation = float(np.max(np.abs(g_new) / self.row_scale)) if self.cs.m else 0.0
                if violation <= s.tol_constraint:
                    a = a + (1 - af) / (1 - am) * qdd
                    return State(t, q, v, qdd, a, lam), it
            if modified and size > s.modified_contraction * previous:
                self._lu = None  # contraction too slow: refactor with a fresh tangent
            elif size > 1e3 * previous and it > 2:
                raise StepFailed(f"Newton diverges (|dq| = {size:.2e})")
            previous = size
        raise StepFailed(f"no convergence in {s.max_iterations} iterations")


def _energy_floor(asm: Assembly, length_scale: float) -> float:
    """eps E_ref, E_ref = l^2 max diag(K_0) / 2: the round-off level of the energies (module docstring)."""
    _, K0, _ = asm.internal(asm.e_ref)
    stiffness = float(np.max(np.abs(K0.diagonal()))) if K0.shape[0] else 0.0
    return float(np.finfo(float).eps) * 0.5 * length_scale**2 * stiffness


def integrate(asm: Assembly, loads: LoadSet | None, constraints: Constraints | None, settings: DynamicSettings,
              q0: np.ndarray | None = None, v0: np.ndarray | None = None, length_scale: float = 1.0,
              record: Callable[[State, StepInfo], None] | None = None, every: int = 1,
              progress: Callable[[float], None] | None = None, account: EnergyAccount | None = None) -> DynamicResult:
    """Run from t = 0 to settings.t_end; ``record(state, info)`` is called at t = 0 and every ``every`` steps
    (and at the end) -- write results as they come there.

    The energy monitor (EnergyMonitor) books every accepted state into ``account`` (made here when none is given
    and ``settings.energy_tolerance`` is set; pass one to read the energies of the states ``record`` sees, e.g.
    ancfgen.post.timeseries.TimeSeries with ``booked=True``). EnergyGrowthError when the energy grows beyond the
    tolerance: its ``result`` holds the last accepted state; the states already recorded stay recorded."""
    t0 = time.perf_counter()
    s = settings
    if s.h <= 0 or s.t_end <= 0:
        raise ValueError("dynamics: need h > 0 and t_end > 0")
    energy_momentum = s.scheme == "energy_momentum"
    integ = Integrator(asm, loads, constraints, s, length_scale)
    q0 = asm.e_ref if q0 is None else np.asarray(q0, float).copy()
    v0 = np.zeros_like(q0) if v0 is None else np.asarray(v0, float).copy()
    integ.cs.check(q0, asm.free)
    spatial_moments = loads is not None and bool(loads.spatial_moments)  # no compiled kernel for them yet
    history = asm.history  # a path-dependent law: its state committed after every accepted step
    if history is not None and history.iterates:
        raise ValueError("dynamics: the law's per-iteration update of the plastic strains (j2_thesis) is the static "
                         "solver's; integrate with the consistent return (law j2)")
    use_compiled = s.compiled and not spatial_moments and history is None
    compiled = CompiledStepper(integ) if use_compiled else None

    def advance(st: State, h: float) -> tuple[State, int]:
        if compiled is None:
            return integ.step(st, h)
        compiled.stepper.set_modified(s.newton == "modified" and not integ.full_newton)
        compiled.set_time(st.t + h, forces_at=st.t + h / 2 if energy_momentum else None)
        new = State(st.t + h, np.empty_like(st.q), np.empty_like(st.q), np.empty_like(st.q),
                    np.empty_like(st.q), st.lam.copy())
        iters = compiled.stepper.step(h, new.q, new.v, new.qdd, new.a, new.lam, st.q, st.v, st.qdd, st.a)
        if iters < 0:
            compiled.stepper.invalidate()
            raise StepFailed({-1: "no convergence", -2: "singular iteration matrix",
                           -3: "non-finite residual"}[iters])
        return new, iters

    st = integ.initial_state(q0, v0)
    reason = ("" if use_compiled else "spatial nodal moments have no compiled kernel: the Python step"
              if spatial_moments else "a path-dependent law commits its state between steps: the Python step"
              if history is not None else "compiled = false: the Python reference step was asked for")
    result = DynamicResult(False, "", st, compiled_step=use_compiled, python_step_reason=reason)
    monitor = None
    if s.energy_tolerance is not None or account is not None:
        if account is None:
            account = EnergyAccount(asm, loads if loads is not None else LoadSet(asm.mesh, asm.n_dof), integ.cs,
                                    (s.rayleigh_mass, s.rayleigh_stiffness))
        monitor = EnergyMonitor(account, s.energy_tolerance, _energy_floor(asm, length_scale))
        monitor.start(st)
    energy_stop = False
    h, h_min = s.h, s.h_min or s.h / 1024
    h_smallest = h
    control = s.error_tolerance is not None
    h_max = s.h_max or s.t_end / 10
    h_largest, h_controlled, error_rejections, just_rejected = 0.0, math.inf, 0, False
    if record:
        record(st, StepInfo(iterations=0, h=0.0))
    while st.t < s.t_end * (1 - 1e-12):
        h_step = min(h, s.t_end - st.t)
        if s.t_end - st.t - h_step < 1e-9 * h_step:  # land on t_end exactly, without a sliver of a step
            h_step = s.t_end - st.t
        try:
            new, iters = advance(st, h_step)
        except StepFailed as why:
            integ._lu = None
            if compiled is not None:
                compiled.stepper.invalidate()
            if s.newton == "modified" and not integ.full_newton:
                integ.full_newton = True  # first retry the same step with a fresh tangent every iteration
                continue
            integ.full_newton = False
            result.rejected_steps += 1
            h /= 2
            if h < h_min:
                result.message = (f"stopped at t = {st.t:.6g}: the step to {st.t + h_step:.6g} failed ({why}) and "
                                  f"the step size fell below h_min = {h_min:.3g}; every step until then is kept")
                break
            continue
        if control:  # the step controller (module docstring): reject, or accept and choose the next step
            ratio = integ.local_error(st, new, h_step)
            growth = 1.0 if just_rejected else s.growth  # no growth right after a rejection (Hairer et al.)
            factor = min(growth, max(0.2, 0.9 / math.sqrt(ratio))) if ratio > 0 else growth
            just_rejected = ratio > 1
            if ratio > 1:
                error_rejections += 1
                h = h_step * factor
                if h < h_min:
                    result.message = (f"stopped at t = {st.t:.6g}: the error control needs a step below h_min = "
                                      f"{h_min:.3g} (the local error of the step to {st.t + h_step:.6g} is "
                                      f"{ratio:.3g} times what error_tolerance = {s.error_tolerance:g} allows); "
                                      f"every step until then is kept")
                    break
                continue
        if monitor is not None:  # before after_step: a rejected state must not move a sliding joint on
            excess = monitor.check(new)
            if excess is not None:
                result.message = f"stopped at t = {st.t:.6g}: {excess}; every step until then is kept"
                energy_stop = True
                break
        try:
            if integ.cs.after_step(new.q):  # a sliding joint moved to the next element: new pattern
                integ._lu = None
                if use_compiled:
                    compiled = CompiledStepper(integ)
        except ConstraintError as err:
            result.message = f"stopped at t = {st.t:.6g}: {err}; every step until then is kept"
            break
        integ.full_newton = False
        if abs(new.t - s.t_end) < 1e-9 * h_step:
            new.t = s.t_end
        if history is not None:  # the accepted step's state (the kernels read it from the next step on)
            history.commit(new.q)
        st = new
        if not control:
            h_smallest = min(h_smallest, h)  # the step h, not the last one shortened to land on t_end
        result.steps += 1
        result.newton_iterations += iters
        if control:
            if h_step >= h * (1 - 1e-12):  # the controller's step (not one shortened to land on t_end)
                h_largest, h_controlled = max(h_largest, h_step), min(h_controlled, h_step)
                h = min(h_max, h_step * factor)
        elif iters <= s.easy_iterations and h < s.h:
            h = min(s.h, h * s.growth)
        if record and (result.steps % every == 0 or st.t >= s.t_end * (1 - 1e-12)):
            record(st, StepInfo(iterations=iters, h=h_step))
        if progress:
            progress(st.t / s.t_end)
    else:
        result.converged = True
        result.message = f"reached t = {st.t:.6g} in {result.steps} steps, {result.newton_iterations} iterations"
        if result.rejected_steps:
            result.message += (f"; {result.rejected_steps} failed steps were retried with half the step (smallest "
                               f"step taken {h_smallest:.3g})")
            if s.tol_increment < 10 * np.finfo(float).eps:
                result.message += (f" -- tol_increment = {s.tol_increment:g} is below double-precision round-off: "
                                   f"a step passes only once its Newton increment vanishes, so steps were cut until "
                                   f"it did; loosen it (e.g. to 1e-12)")
    if control:
        assert s.error_tolerance is not None
        h_controlled = h_controlled if h_largest else 0.0  # (no step of the controller's own size taken)
        result.error_control = ErrorControl(tolerance=s.error_tolerance, estimator=ESTIMATOR,
                                            rejected_steps=error_rejections, h_smallest=h_controlled,
                                            h_largest=h_largest)
        if result.converged:
            result.message += (f"; error control: steps from {h_controlled:.3g} to {h_largest:.3g} s, "
                               f"{error_rejections} rejected for their error")
    result.state = st
    result.factorizations = compiled.stepper.factorizations if compiled else integ.factorizations
    result.seconds = time.perf_counter() - t0
    if monitor is not None:
        result.energy = monitor.statistics()
    if energy_stop:
        raise EnergyGrowthError(result)
    return result
