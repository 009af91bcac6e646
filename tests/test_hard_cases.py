"""Hard cases (issue 5, item 6): slenderness 1e4, two turns of roll-up, nu = 0.49, long-time energy, extreme time
steps, tight and loose tolerances. References are independent: the elastica (ancfgen/study/elastica.py), closed
forms (circle of the pure moment, Euler-Bernoulli with the locking factors), and the energy conservation of the
exact system. The set-ups are those of the report (ancfgen/bench/hard_cases.py), which runs the heavier
sweeps and writes docs/benchmarks/hard_cases.md.
"""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.bench.hard_cases import (
    NU,
    PLANE_STRAIN_EB,
    L,
    free_flight,
    pendulum,
    roll_up,
    roundoff_floor_and_tolerance,
    slender_cantilever,
    tip_ratio,
    tolerance_cantilever,
)
from ancfgen.solvers.dynamics import EnergyGrowthError

# ---- 1. slenderness L/H up to 1e4 with 256 elements -------------------------------------------------------------

@pytest.mark.parametrize("variant, tol", [("cable2d", 1e-7), ("beam2d_svq", 1e-4)])
def test_slenderness_1e4_static_large_deflection_converges_to_the_elastica(variant, tol):
    """P L^2/EI = 3, L/H = 1e4, 256 elements. Measured: cable2d 64 iterations in 11 load steps, error 7.1e-9 L;
    beam2d_svq 64 iterations, 3.0e-5 L (its transverse-shear locking at l_e/H = 39: 1.8e-6 L at L/H = 1e3).
    At this slenderness the round-off floor of the residual is above rtol_residual |F|: without it Newton
    could not pass the residual test."""
    error, result, (_m, asm, loads) = slender_cantilever(variant, 1e4)
    assert result.converged, result.message
    assert result.rejected_steps == 0 and result.newton_iterations <= 80, result.statistics()
    assert error < tol, error
    assert np.all(np.isfinite(result.e))
    floor, relative = roundoff_floor_and_tolerance(asm, loads, result.e)
    assert floor > relative, (floor, relative)


def test_slenderness_1e4_dynamic_pendulum_conserves_energy():
    """A cable2d pendulum of L/H = 1e4 (H = 1e-4 m), 256 elements, rho_inf = 1, compiled stepper, 100 steps of
    1e-3 s: converged, finite, and the total energy of the exact system (conserved) kept to 1e-6 of m g L / 2."""
    r, energy, m = pendulum(256, 1e-4, 1e-3, 0.1)
    assert r.converged, r.message
    assert r.rejected_steps == 0
    st = r.state
    assert np.all(np.isfinite(st.q)) and np.all(np.isfinite(st.v))
    assert -st.q[m.dof(256, "r", 1)] > 0.03  # it does fall (free fall would give g t^2 / 2 = 0.049 m)
    assert abs(energy) < 1e-6, energy


# ---- 2. two full turns of roll-up: M = 4 pi EI / L ----------------------------------------------------------------


@pytest.mark.parametrize("variant, n_el, tol", [("cable2d", 32, 1e-4), ("cable2d", 64, 1e-5), ("geb2d", 16, 1e-12)])
def test_two_turns_of_roll_up_bring_the_tip_and_the_midpoint_back_to_the_root(variant, n_el, tol):
    """Constant curvature 4 pi / L: a circle of circumference L / 2 wound twice; the tip and the midpoint (one
    turn) are at the clamp. Measured tip distance: cable2d 7.3e-5 L (32 el), 4.9e-6 L (64), fourth order;
    geb2d exact to round-off (its linear elements close a regular polygon). 20 load steps, 140-220 iterations."""
    result, tip, mid = roll_up(variant, n_el)
    assert result.converged, result.message
    assert np.linalg.norm(tip) < tol * L and np.linalg.norm(mid) < tol * L, (tip, mid)
    half = roll_up(variant, n_el, turns=0.5)[1]  # sanity: half a turn puts the tip at the diameter 2 L / pi
    assert abs(half[0]) < 100 * tol * L and half[1] == pytest.approx(2 * L / np.pi, rel=max(100 * tol, 1 / n_el**2))  # geb2d: a polygon


# ---- 3. near-incompressible nu = 0.49 ------------------------------------------------------------------------------


@pytest.mark.parametrize("variant, options, expected", [
    # locked: plane strain (lambda + 2 mu instead of E / (1 - nu^2)): (1 - 2 nu) / (1 - nu)^2 = 0.0769 of it
    ("beam2d_full", {"hypothesis": "plane_strain"}, PLANE_STRAIN_EB * (1 - 2 * NU) / (1 - NU) ** 2),
    ("beam2d_full", {"hypothesis": "plane_stress"}, 1 - NU**2),  # locked: E / (1 - nu^2) instead of E
    ("beam3243", {}, (1 + NU) * (1 - 2 * NU) / (1 - NU)),  # locked: 0.0584
    # remedies: no locking
    ("beam2d_full", {"poisson": "centerline"}, 1.0),
    ("beam2d_full", {"law": "diagonal"}, 1.0),
    ("beam3243", {"law": "diagonal"}, 1.0),
    ("beam2d_linear", {"hypothesis": "plane_strain"}, PLANE_STRAIN_EB),  # selective integration: the
    ("beam2d_linear", {"hypothesis": "plane_stress"}, 1.0),  # plane-strain / plane-stress bending moduli
])
def test_nu_049_locking_and_remedies(variant, options, expected):
    """Slender (L/H = 100), nu = 0.49, 32 elements: the tip ratio against Euler-Bernoulli with the locking
    factors in closed form. Measured 0.05848 (beam2d_full plane strain, 13x too stiff), 0.7597 (plane stress),
    0.05848 (beam3243), 1.0000 with the remedies, 0.7597 = 1 - nu^2 for beam2d_linear in plane strain (the
    plane-strain bending modulus: no locking). Discretization (1/(4 n^2) shear locking at 32 el) ~ 2.4e-4."""
    ratio = tip_ratio(variant, options, NU, 32)
    assert ratio == pytest.approx(expected, rel=2e-3), ratio


# ---- 4. long-time energy of a free flexible beam -------------------------------------------------------------------


def test_free_flight_energy_bounded_over_2e4_steps():
    """2e4 steps of h = 1e-3 s, rho_inf = 1 (stable): the energy of the exact system is conserved; the scheme's
    error oscillates (bound 7.5e-6 relative at this h, tests/test_dynamics.py) and does not drift: the last
    quarter's bound is not above the first quarter's, and its mean is the first quarter's (measured bound
    7.7e-6; the error oscillates below zero, mean -3.9e-6)."""
    r, energy = free_flight(20_000)
    assert r.converged and r.steps == 20_000 and r.rejected_steps == 0, r.message
    assert np.all(np.isfinite(energy))
    bound = np.abs(energy).max()
    assert bound < 2e-5, bound
    q = len(energy) // 4
    assert np.abs(energy[-q:]).max() < 1.2 * np.abs(energy[:q]).max()
    assert abs(energy[-q:].mean() - energy[:q].mean()) < 0.2 * bound  # one-sided oscillation, no drift


# ---- 5. very small and very large time steps -----------------------------------------------------------------------

@pytest.mark.parametrize("h, t_end, tol", [(1e-6, 1e-4, 1e-12), (1e-4, 2e-3, 1e-12), (1e-2, 0.2, 1e-3),
                                           (0.1, 1.0, 0.5)])
def test_pendulum_small_and_large_time_steps(h, t_end, tol):
    """h = 1e-6 ... 0.1 s (8 elements, rho_inf = 1): every run converges (h = 0.1 with one step cut to 0.05),
    never a NaN; the energy error is round-off at small h and grows with h (measured 1.3e-4 at 1e-2, 0.24 at
    0.1 of m g L / 2: the large step is stable, not accurate). At h = 0.1 the energy monitor (default
    tolerance) stops the run -- the balance gains 0.108 of the energy in play at t = 0.95 s -- so the
    robustness of the large step is shown with the monitor off."""
    monitor = {"energy_tolerance": None} if h == 0.1 else {}
    if h == 0.1:
        with pytest.raises(EnergyGrowthError, match="energy grew beyond energy_tolerance = 0.1"):
            pendulum(8, 0.01, h, t_end)
    for compiled in (True, False):
        r, energy, _ = pendulum(8, 0.01, h, t_end, compiled=compiled, **monitor)
        assert r.converged, r.message
        assert r.state.t == t_end
        assert np.all(np.isfinite(r.state.q)) and np.isfinite(energy)
        assert abs(energy) < tol, energy


def test_step_that_cannot_converge_stops_with_a_message_and_keeps_the_last_state():
    """h = 0.1 with 8 Newton iterations and h_min = h / 2: the first steps go, then it stops; the message says
    where and why; the state is the last converged one (finite, at the time it reports)."""
    r, energy, _ = pendulum(8, 0.01, 0.1, 1.0, max_iterations=8, h_min=0.05)
    assert not r.converged
    assert "stopped at t = " in r.message and "h_min" in r.message and "every step until then is kept" in r.message
    assert f"stopped at t = {r.state.t:.6g}" in r.message
    assert np.all(np.isfinite(r.state.q)) and np.all(np.isfinite(r.state.v)) and np.isfinite(energy)
    assert 0 < r.state.t < 1.0 and r.steps >= 1


# ---- 6. tight and loose tolerances ---------------------------------------------------------------------------------


def test_static_tolerances_from_1e14_to_1e4():
    """rtol_increment = rtol_residual = tol from 1e-14 to 1e-4: all converge; the distance to the tightest solution
    grows with tol (Newton converges quadratically, so it stays far below tol), and the error against the
    elastica is the discretization's 1.3e-6 L until the tolerance error passes it."""
    runs = {tol: tolerance_cantilever(tol, residual=tol) for tol in (1e-14, 1e-10, 1e-6, 1e-4)}
    for result, tip, ref, _ in runs.values():
        assert result.converged, result.message
        assert np.all(np.isfinite(result.e))
    tight = runs[1e-14][1]
    assert np.linalg.norm(runs[1e-14][1] - runs[1e-14][2]) == pytest.approx(1.307e-6 * L, rel=1e-2)
    distance = [np.linalg.norm(runs[t][1] - tight) / L for t in (1e-10, 1e-6, 1e-4)]
    assert all(d <= t for d, t in zip(distance, (1e-10, 1e-6, 1e-4))), distance
    assert distance[-1] > 0 and distance[0] <= distance[1] <= distance[2], distance
    iterations = [runs[t][0].newton_iterations for t in (1e-14, 1e-10, 1e-6, 1e-4)]
    assert iterations == sorted(iterations, reverse=True), iterations  # looser: fewer iterations


def test_static_increment_tolerance_below_roundoff_stops_with_a_message():
    """rtol_increment = 1e-16 is below the round-off of the increment (|de| stagnates at ~1e-15 L while the residual
    sits at its floor): the solver stops at once -- no load-step halving, which could not help -- with a message
    that blames the tolerance and shows the stagnant |de|, keeping the last converged state, never a NaN."""
    result, _tip, _ref, (asm, loads) = tolerance_cantilever(1e-16)
    assert not result.converged
    assert "rtol_increment = 1e-16" in result.message and "round-off" in result.message
    assert "min_step" not in result.message and result.rejected_steps == 0
    assert "last converged state" in result.message
    de = float(result.message.split("|de| = ")[1].split(" ")[0])
    assert 1e-16 < de < 1e-13  # the increment is at round-off
    assert np.all(np.isfinite(result.e)) and result.load_factor < 1
    Q, _, _ = asm.internal(result.e, tangent=False)
    R = Q - result.load_factor * loads.force(result.e)[asm.free]
    assert np.linalg.norm(R) < 1e-6 * np.linalg.norm(loads.force(result.e))


def test_dynamic_tolerances_from_1e14_to_1e4():
    """Pendulum, h = 1e-3 s, 50 steps, tol_increment = tol: all converge with no cut step; the distance of the
    final state to the tol = 1e-14 run grows with tol and stays below it; below round-off (1e-16) the run still
    ends (steps are cut until the increments pass), converged, with no NaN, and its message says how many steps
    were cut and that the tolerance is below round-off."""
    runs = {tol: pendulum(8, 0.01, 1e-3, 0.05, tol_increment=tol) for tol in (1e-14, 1e-10, 1e-6, 1e-4)}
    for r, energy, _ in runs.values():
        assert r.converged and r.rejected_steps == 0, r.message
        assert abs(energy) < 1e-6
    q0 = runs[1e-14][0].state.q
    distance = [np.abs(runs[t][0].state.q - q0).max() for t in (1e-10, 1e-6, 1e-4)]
    assert all(d < t for d, t in zip(distance, (1e-10, 1e-6, 1e-4))), distance
    assert distance[0] < distance[2] and distance[2] > 0, distance
    iterations = [runs[t][0].newton_iterations for t in (1e-14, 1e-10, 1e-6, 1e-4)]
    assert iterations == sorted(iterations, reverse=True), iterations
    r, energy, _ = pendulum(8, 0.01, 1e-3, 0.05, tol_increment=1e-16)
    assert r.converged and np.all(np.isfinite(r.state.q)) and np.isfinite(energy)
    assert r.rejected_steps > 0 and f"{r.rejected_steps} failed steps were retried" in r.message
    assert "tol_increment = 1e-16 is below double-precision round-off" in r.message
