"""Flexible slider-crank: rigid crank (prescribed drive), ANCF rod, slider on a line."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.study.models import slider_crank_run


def run(E, n_el=8, t_end=0.1, h=1e-4):
    """Rows (t, slider x, rigid-rod slider x, rod midpoint deflection) every 5 steps of a converged run."""
    rows, r, _ = slider_crank_run(E, n_el, t_end, h, every=5)
    assert r.converged, r.message
    return rows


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
