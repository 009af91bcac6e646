"""The energy account of a dynamic run, fed every step (``EnergyAccount.step``) and read where a row is
written (``EnergyAccount.energies``).

    E_kin = v^T M v / 2,   E_strain (the elements' strain energy),
    V_gravity = -f_g . (q - q_0)   (the potential of the closed-form gravity load, LoadSet.gravity),
    W_loads   = f_c . (q - q_0) + the work of the configuration- or time-dependent loads (nodal moments, time
                factors), f_c the constant loads other than gravity,
    W_joints  = the work of the joints' reaction forces -G^T lambda (the power a rheonomic joint puts in; zero
                for a fixed joint),
    W_damping = the work of the Rayleigh damping forces -D v (<= 0), D = alpha M + beta K_0,
    D_plastic = the plastic work of a path-dependent law's committed steps (ancfgen.model.history; 0 otherwise),
    E_total   = E_kin + E_strain + V_gravity - W_loads - W_joints - W_damping + D_plastic

With a path-dependent law, E_strain is the step's incremental potential: at a committed state the stored
energy, at a state not yet committed the stored energy plus the step's plastic work (symbolic/plasticity.py), so
E_strain + D_plastic is the same either side of the commit.

E_total is the kinetic plus strain energy minus the work of every force other than the elastic ones since
t = 0: constant for the exact solution, so its change is the integrator's energy error. The work of the
variable loads, of the joints and of the damping is accumulated every step by the trapezoidal rule in the
displacement, dW = (f_n + f_{n+1}) . (q_{n+1} - q_n) / 2 -- exact for constant forces, second order otherwise;
the work of constant forces is f . (q - q_0) exactly.

A state can be proposed before it is booked (``trial``, then ``commit``): the energy monitor of
ancfgen.solvers.dynamics reads the energies of a step before the step is accepted, and a rejected step leaves
the account as it was (the commit-on-acceptance rule of the solvers' history).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import Constraints
from ancfgen.model.loads import LoadSet

COLUMNS = ("E_kin", "E_strain", "V_gravity", "W_loads", "W_joints", "W_damping", "D_plastic", "E_total")


@dataclass(frozen=True)
class Energies:
    """The energies of one state (J), and the largest joint violation max |g(q, t)| there (NaN: not evaluated)."""

    E_kin: float
    E_strain: float
    V_gravity: float
    W_loads: float
    W_joints: float
    W_damping: float
    violation: float
    D_plastic: float = 0.0

    @property
    def E_total(self) -> float:
        """E_kin + E_strain + V_gravity - W_loads - W_joints - W_damping + D_plastic (constant when the account
        balances)."""
        return (self.E_kin + self.E_strain + self.V_gravity - self.W_loads - self.W_joints - self.W_damping
                + self.D_plastic)

    def values(self) -> tuple[float, ...]:
        """In the order of COLUMNS."""
        return tuple(getattr(self, name) for name in COLUMNS)


class EnergyAccount:
    """The energies of a run of ``integrate(assembly, loads, constraints, ...)``; ``rayleigh``: (alpha, beta) of
    the integrator's damping D = alpha M + beta K_0 (K_0 the tangent at the reference)."""

    def __init__(self, assembly: Assembly, loads: LoadSet, constraints: Constraints | None,
                 rayleigh: tuple[float, float] = (0.0, 0.0)):
        """Zero work at the start; M and K_0 (for the damping) assembled once."""
        self.assembly, self.loads = assembly, loads
        self.cs = constraints if constraints is not None and constraints.m else None
        self.M = assembly.mass_matrix()
        self.f_constant = loads.constant - loads.gravity  # constant forces other than gravity
        self.variable = bool(loads.moments or loads.spatial_moments or loads.timed)
        self.D = None
        if any(rayleigh):
            M = self.M[assembly.free][:, assembly.free]
            _, K0, _ = assembly.internal(assembly.e_ref)
            self.D = (rayleigh[0] * M + rayleigh[1] * K0).tocsr()
        self.q0: np.ndarray | None = None
        self.w_variable = self.w_joints = self.w_damping = 0.0
        self._prev: tuple[np.ndarray, tuple[np.ndarray | None, ...]] | None = None
        self._trial: tuple[np.ndarray, tuple[np.ndarray | None, ...], tuple[float, ...]] | None = None

    def _forces(self, q: np.ndarray, v: np.ndarray, t: float, lam: np.ndarray) -> tuple[np.ndarray | None, ...]:
        """The forces whose work is accumulated: variable loads, joint reactions, damping (None: none)."""
        variable = self.loads.force(q, t) - self.loads.constant if self.variable else None
        joints = -self.cs.reaction(q, t, lam) if self.cs is not None else None
        damping = None
        if self.D is not None:
            damping = np.zeros_like(v)
            damping[self.assembly.free] = -(self.D @ v[self.assembly.free])
        return variable, joints, damping

    def _propose(self, q: np.ndarray, v: np.ndarray, t: float, lam: np.ndarray) -> tuple[float, ...]:
        """Hold the state as the trial one, with the work of the accumulated forces since the last commit."""
        forces = self._forces(q, v, t, lam)
        work = (0.0, 0.0, 0.0)
        if self._prev is not None:
            q_prev, previous = self._prev
            dq = q - q_prev
            done = [0.0 if f is None else 0.5 * float((f0 + f) @ dq) for f0, f in zip(previous, forces)]
            work = (done[0], done[1], done[2])
        self._trial = (q.copy(), forces, work)
        return work

    def trial(self, q: np.ndarray, v: np.ndarray, t: float, lam: np.ndarray, violation: bool = False) -> Energies:
        """The energies of a proposed next state (the first call: the initial state), with the work done since
        the last committed one; nothing is booked until ``commit``. ``violation``: evaluate max |g| too (else
        NaN)."""
        work = self._propose(q, v, t, lam)
        return self._energies(q, v, t, q if self.q0 is None else self.q0, self.w_variable + work[0],
                              self.w_joints + work[1], self.w_damping + work[2], violation)

    def commit(self) -> None:
        """Book the state of the last ``trial``."""
        if self._trial is None:
            raise RuntimeError("EnergyAccount.commit: no trial state")
        q, forces, work = self._trial
        if self.q0 is None:
            self.q0 = q
        self.w_variable += work[0]
        self.w_joints += work[1]
        self.w_damping += work[2]
        self._prev, self._trial = (q, forces), None

    def step(self, q: np.ndarray, v: np.ndarray, t: float, lam: np.ndarray) -> None:
        """Take the state of the next step (the first call: the initial state) and add the work done since the
        last one (``trial`` and ``commit`` at once)."""
        self._propose(q, v, t, lam)
        self.commit()

    def energies(self, q: np.ndarray, v: np.ndarray, t: float) -> Energies:
        """At the state last given to ``step`` (or committed)."""
        assert self.q0 is not None, "EnergyAccount.energies before the first step"
        return self._energies(q, v, t, self.q0, self.w_variable, self.w_joints, self.w_damping, True)

    def _energies(self, q: np.ndarray, v: np.ndarray, t: float, q0: np.ndarray, w_variable: float,
                  w_joints: float, w_damping: float, violation: bool) -> Energies:
        dq = q - q0
        g_max = math.nan
        if violation:
            g_max = float(np.max(np.abs(self.cs.evaluate(q, t, jacobian=False)[0]))) if self.cs is not None else 0.0
        return Energies(E_kin=0.5 * float(v @ (self.M @ v)), E_strain=self.assembly.strain_energy(q),
                        V_gravity=0.0 - float(self.loads.gravity @ dq),  # (0.0 -: no -0.0 in the file)
                        W_loads=float(self.f_constant @ dq) + w_variable, W_joints=w_joints,
                        W_damping=w_damping, violation=g_max,
                        D_plastic=history.plastic_work if (history := self.assembly.history) is not None else 0.0)
