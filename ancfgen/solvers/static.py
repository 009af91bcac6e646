"""Static equilibrium Q_int(e) = lambda F_ext(e) by Newton-Raphson with load stepping.

The load factor lambda goes from 0 to 1. Each step starts from the last converged state and iterates
K delta = -R with the exact tangent K = dQ_int/de - lambda dF_ext/de on the free DOFs. A step converges
when both the residual and the increment are small:

    |R| <= rtol_residual * max(|lambda F_ext|, |Q_int|) + atol_residual + 100 eps | |K| |e| |   and
    |delta_i| <= rtol_increment * size_i   (size_i: length_scale for positions, 1 for slopes)

The term 100 eps | |K| |e| | is the roundoff floor of the residual (eps: machine epsilon): it grows like
EI / L_e^3 on fine meshes, and no Newton iteration can go below it.

A step that diverges (non-finite values, a singular tangent, or no convergence in max_iterations) is
retried with half the load increment (a tangent whose smallest LU pivot is below singular_pivot times
the largest counts as singular: a mechanism or a zero-energy mode of an under-integrated element); a step that converges in few iterations lets the next one grow.
When the increment falls below min_step on a singular tangent, the message names the coordinates that its
zero-energy modes move (ancfgen.solvers.nullspace; computed on that failure path only).
When the increment falls below min_step the solver stops with a message and returns the last converged
state -- never a NaN. An increment tolerance below the round-off of the coordinates (the residual at its floor,
|delta| / size stagnating below 1e-12) stops the solver at once with a message that names the tolerance: a
smaller load step would not help.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypedDict

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ancfgen.model.assembly import Assembly
from ancfgen.model.loads import LoadSet
from ancfgen.solvers.banded import BandedPattern
from ancfgen.solvers.nullspace import describe_null_space

EPS = float(np.finfo(float).eps)
ROUNDOFF_INCREMENT = 1e-12  # |de| / size below which a stagnating increment is round-off, not slow convergence


@dataclass(frozen=True)
class StaticSettings:
    """Load stepping (first, smallest and largest load-factor increment, growth after easy steps) and Newton's
    iterations and tolerances (module docstring)."""

    initial_step: float = 0.1
    min_step: float = 1e-6
    max_step: float = 0.5
    growth: float = 1.5
    easy_iterations: int = 5  # grow the step after a step that converged in at most this many
    max_iterations: int = 30
    rtol_residual: float = 1e-10
    atol_residual: float = 1e-12
    rtol_increment: float = 1e-10
    singular_pivot: float = 1e-13  # smallest / largest LU pivot below which the tangent counts as singular

    def validate(self) -> None:
        """ValueError (message starting "solver: ") for inconsistent steps or tolerances."""
        if not 0 < self.min_step <= self.initial_step <= 1 or self.max_step < self.initial_step:
            raise ValueError("solver: need 0 < min_step <= initial_step <= max_step and initial_step <= 1")
        if self.growth < 1 or self.max_iterations < 1:
            raise ValueError("solver: need growth >= 1 and max_iterations >= 1")
        if min(self.rtol_residual, self.rtol_increment) <= 0 or self.atol_residual < 0:
            raise ValueError("solver: tolerances must be positive")


@dataclass
class StepRecord:
    """One accepted load step: its load factor, Newton iterations, and last residual and increment norms."""

    load_factor: float
    iterations: int
    residual: float
    increment: float


class StaticStatistics(TypedDict):
    """``StaticResult.statistics()``: results.json ``solver`` of a static run."""

    converged: bool
    message: str
    load_factor: float
    accepted_steps: int
    rejected_steps: int
    newton_iterations: int
    seconds: float
    steps: list[dict[str, float]]  # the StepRecords' fields, per accepted step


@dataclass
class StaticResult:
    """The last converged state of a load-stepped solve and its steps; ``converged``: the end load factor reached."""

    e: np.ndarray  # last converged coordinates (all DOFs)
    load_factor: float  # reached load factor (the end factor, 1.0 by default, when converged)
    converged: bool
    message: str
    steps: list[StepRecord] = field(default_factory=list)
    rejected_steps: int = 0
    newton_iterations: int = 0
    seconds: float = 0.0

    def statistics(self) -> StaticStatistics:
        """The solve's counts, times and steps, for results.json."""
        return {"converged": self.converged, "message": self.message, "load_factor": self.load_factor,
                "accepted_steps": len(self.steps), "rejected_steps": self.rejected_steps,
                "newton_iterations": self.newton_iterations, "seconds": self.seconds,
                "steps": [vars(s) for s in self.steps]}


Solve = Callable[[np.ndarray], np.ndarray]


class _Diverged(Exception):
    """A Newton step that failed; for a singular tangent, ``tangent`` builds it (free DOFs) and ``head`` says so
    ("singular tangent (pivot ratio ...)") without the generic advice."""

    def __init__(self, message: str, tangent: Callable[[], sps.csr_matrix] | None = None, head: str = ""):
        super().__init__(message)
        self.tangent, self.head = tangent, head


class _Unreachable(Exception):
    """The residual is at its round-off floor but the increment tolerance is below what round-off lets |de| reach:
    a smaller load step cannot help."""


def _factor(asm: Assembly, band: BandedPattern | None, Kv: np.ndarray, extra: sps.csr_matrix | None,
            s: StaticSettings) -> tuple[Solve, Solve]:
    """(solve, |K| @ |x|) of the tangent (CSR values Kv) + extra: banded LU for band patterns (``band``: line
    meshes), else sparse LU (also when a load Jacobian ``extra`` reaches outside the band). Raises _Diverged for
    a singular tangent."""
    solve: Solve
    absmul: Solve
    if band is not None and band.holds(extra):
        lu = band.factor(Kv, extra)
        ratio = 0.0 if lu.singular else lu.pivot_ratio()
        solve, absmul = lu.solve, (lambda x: band.abs_matvec(Kv, x) + (abs(extra) @ np.abs(x) if extra is not None
                                                                       else 0.0))
    else:
        K = asm.tangent_matrix(Kv)
        A = K if extra is None else K + extra
        try:
            splu = spla.splu(A.tocsc())
        except RuntimeError as err:  # exactly singular factor
            raise _Diverged(f"singular tangent ({err})", lambda: A, f"singular tangent ({err})") from None
        pivots = np.abs(splu.U.diagonal())
        ratio = float(pivots.min() / pivots.max()) if len(pivots) and pivots.max() > 0 else 0.0
        solve, absmul = splu.solve, (lambda x: abs(A) @ np.abs(x))
    if ratio <= s.singular_pivot:
        head = f"singular tangent (pivot ratio {ratio:.1e})"
        raise _Diverged(f"{head}: a mechanism or zero-energy mode -- check the boundary conditions and the quadrature",
                        lambda: asm.tangent_matrix(Kv) + (extra if extra is not None else 0), head)
    return solve, absmul


def _singular_message(asm: Assembly, why: _Diverged) -> str:
    """The failure ``why``, and for a singular tangent what it leaves free (ancfgen.solvers.nullspace), named by
    node and coordinate."""
    if why.tangent is None:
        return str(why)
    free = describe_null_space(why.tangent(), lambda i: asm.coordinate_name(int(asm.free[i])))
    if not free:
        return str(why)
    return (f"{why.head}: {free} (under-constrained: hold them, e.g. add them to [[fix]] or use kind = \"clamp\"; "
            f"or an under-integrated element: check the quadrature)")


def _finite(*arrays: np.ndarray) -> bool:
    """All entries finite: their sums are (a sum overflowing to inf counts as divergence too)."""
    return math.isfinite(sum(float(a.sum()) for a in arrays))


def _newton(asm: Assembly, band: BandedPattern | None, loads: LoadSet, e0: np.ndarray, lam: float,
            s: StaticSettings, length: float):
    e = e0.copy()
    free = asm.free
    sizes = asm.coordinate_scales(length)[free]
    previous = np.inf
    for it in range(1, s.max_iterations + 1):
        Qi, Kv = asm.internal_values(e)
        F = loads.force(e)[free] * lam
        R = Qi - F
        J = loads.jacobian(e)
        extra = None if J is None else -lam * J[free][:, free]
        if not _finite(R, Kv):
            raise _Diverged("non-finite residual or tangent")
        res = math.sqrt(R @ R)
        solve, absmul = _factor(asm, band, Kv, extra, s)
        delta = solve(-R)
        if not _finite(delta):
            raise _Diverged("non-finite increment")
        e[free] += delta
        if asm.history is not None and asm.history.iterates:  # the thesis's update of the plastic strains
            asm.history.iterate(e)
        inc = float(np.max(np.abs(delta) / sizes)) if len(delta) else 0.0
        scale = math.sqrt(max(F @ F, Qi @ Qi))
        floor = 100 * EPS * math.sqrt(float((m := absmul(e[free])) @ m))
        residual_ok = res <= s.rtol_residual * scale + s.atol_residual + floor
        if residual_ok and inc <= s.rtol_increment:
            return e, it, res, inc
        if residual_ok and it >= 3 and inc <= ROUNDOFF_INCREMENT and inc > previous / 2:
            raise _Unreachable(f"the residual is at its round-off floor (|R| = {res:.3e}) and |de| = {inc:.3e} stopped "
                               f"falling, above rtol_increment = {s.rtol_increment:g}: the increment tolerance is below "
                               f"the round-off of the coordinates; loosen rtol_increment (e.g. to 1e-12)")
        previous = inc
    raise _Diverged(f"no convergence in {s.max_iterations} iterations (|R| = {res:.3e}, |de| = {inc:.3e})")


def solve_static(asm: Assembly, loads: LoadSet, settings: StaticSettings | None = None,
                 e0: np.ndarray | None = None, length_scale: float = 1.0, progress=None,
                 factors: tuple[float, float] = (0.0, 1.0)) -> StaticResult:
    """Load-stepped Newton from e0 (default: the reference configuration), the load factor from ``factors[0]``
    to ``factors[1]`` (default 0 to 1; e.g. (1, 0) unloads a path-dependent model from its loaded state e0)."""
    s = settings or StaticSettings()
    s.validate()
    t0 = time.perf_counter()
    e = (asm.e_ref if e0 is None else np.asarray(e0, float)).copy()
    start, end = (float(f) for f in factors)
    if start == end:
        raise ValueError(f"solve_static: the load factor must change, got factors = {factors}")
    sign = 1.0 if end > start else -1.0
    result = StaticResult(e.copy(), start, False, "")
    lam, step = start, s.initial_step
    band = BandedPattern.of(asm.n_free, asm.indptr, asm.indices)  # the tangent's band storage, or None
    while sign * (end - lam) > 0:
        target = end if abs(end - lam) <= step else lam + sign * step
        try:
            e_new, iters, res, inc = _newton(asm, band, loads, e, target, s, length_scale)
        except _Unreachable as why:
            if asm.history is not None:
                asm.history.restore()
            result.message = (f"stopped at load factor {lam:.6g}: step to {target:.6g}: {why}; "
                              f"the result is the last converged state")
            break
        except _Diverged as why:
            if asm.history is not None:  # the cut step's trial states are discarded
                asm.history.restore()
            result.rejected_steps += 1
            step /= 2
            if step < s.min_step:
                result.message = (f"stopped at load factor {lam:.6g}: step to {target:.6g} failed "
                                  f"({_singular_message(asm, why)}) and "
                                  f"the load increment fell below min_step = {s.min_step:g}; "
                                  f"the result is the last converged state")
                break
            continue
        result.newton_iterations += iters
        lam, e = target, e_new
        if asm.history is not None:  # a path-dependent law: the converged step's state is committed
            asm.history.commit(e)
        result.steps.append(StepRecord(lam, iters, res, inc))
        result.e, result.load_factor = e.copy(), lam
        if progress:
            progress(lam)
        if iters <= s.easy_iterations:
            step = min(s.max_step, step * s.growth)
    else:
        result.converged = True
        result.message = f"converged in {len(result.steps)} load steps, {result.newton_iterations} iterations"
    result.seconds = time.perf_counter() - t0
    return result
