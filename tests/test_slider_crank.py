"""Flexible slider-crank: rigid crank (prescribed drive), ANCF rod, slider on a line."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.mechanisms import rigid_slider_position, slider_crank
from ancfgen.model.mesh import Material
from ancfgen.solvers.dynamics import DynamicSettings, integrate

OMEGA, T_S, THETA0, L1, L2 = 150.0, 0.02, np.pi / 2, 0.15, 0.30


def crank_angle(t):
    """Smooth start from rest to OMEGA over T_S (the spin-up profile), from THETA0."""
    if t < T_S:
        return THETA0 + OMEGA / T_S * (t * t / 2 + (T_S / (2 * np.pi)) ** 2 * (np.cos(2 * np.pi * t / T_S) - 1))
    return THETA0 + OMEGA * t - OMEGA * T_S / 2


def run(E, n_el=8, t_end=0.1, h=1e-4):
    mech = slider_crank(n_el, crank_angle, L1, L2, rod_material=Material(E, 0.3, 2770.0))
    rows = []

    def record(st, info):
        a = st.q[[mech.mesh.dof(0, "r", i) for i in (0, 1)]]
        b = np.array([st.q[mech.mesh.dof(n_el, "r", 0)], 0.0])
        mid = st.q[[mech.mesh.dof(n_el // 2, "r", i) for i in (0, 1)]]
        chord = (b - a) / np.linalg.norm(b - a)
        deflection = (mid - a)[0] * chord[1] - (mid - a)[1] * chord[0]
        rows.append((st.t, st.q[mech.mesh.dof(n_el, "r", 0)], rigid_slider_position(crank_angle(st.t), L1, L2),
                     deflection))

    r = integrate(mech.assembly, mech.loads, mech.constraints,
                  DynamicSettings(t_end=t_end, h=h, rho_inf=0.8, newton="modified"), q0=mech.q0,
                  record=record, every=5)
    assert r.converged, r.message
    return np.array(rows)


def test_stiff_rod_follows_rigid_kinematics():
    """The slider deviates from the rigid-rod kinematics less and less as the rod stiffens: measured
    max |x_s - x_rigid| = 0.18 m (E = 2e9), 2.8e-4 m (2e10), 2.8e-6 m (2e11) over 2.3 crank turns; the last
    step is ~1/E^2 because the foreshortening of the bending deflection (~ w^2, w ~ 1/E) dominates the
    axial compression (~1/E, about 1.4e-6 m at 2e11)."""
    dev = {E: np.abs(run(E)[:, 1] - run(E)[:, 2]).max() for E in (2e10, 2e11)}
    assert dev[2e11] < 1e-5
    assert 30 < dev[2e10] / dev[2e11] < 300
    assert dev[2e11] > 0


def test_soft_rod_vibrates():
    rows = run(2e9)
    assert np.abs(rows[:, 3]).max() > 1e-2  # visible bending of the rod's midpoint (measured 0.11 m)
    assert np.abs(rows[:, 1] - rows[:, 2]).max() > 1e-2


@pytest.mark.parametrize("E", [2e10])
def test_slider_converges_with_refinement(E):
    """Measured max differences of the slider path: 2.5e-5 (2 vs 4 elements), 1.1e-6 (4 vs 8), 6.8e-8 m."""
    x = {n: run(E, n_el=n)[:, 1] for n in (2, 4, 8, 16)}
    d = [np.abs(x[a] - x[b]).max() for a, b in ((2, 4), (4, 8), (8, 16))]
    assert d[1] < d[0] / 8 and d[2] < d[1] / 8, d
