"""Spin-up manoeuvre (scenes/spin_up_cable2d.toml, spin_up_beam2d_full.toml; docs/studies/spin_up.md).

A beam (Simo & Vu-Quoc's data: L = 10 m, EA = 2.8e7 N, EI = 1.4e4 N m^2, rho A = 1.2 kg/m) is clamped to a
hub whose angle follows theta(t) (ancfgen.model.profiles.SpinUp, omega_s = 6 rad/s, T_s = 15 s). The tip is observed
in the hub's frame, p = R(-theta(t)) r_tip: its lag angle atan2(p_y, p_x) (negative = behind the rigidly
rotating beam) and its axial displacement p_x - L.

Steady state. At constant omega, in the frame turning with the hub, the bar carries the centrifugal load
rho A omega^2 x per length (x from the hub); axial equilibrium N' + rho A omega^2 x = 0 with a free tip,
N(L) = 0, gives N(x) = rho A omega^2 (L^2 - x^2) / 2, so the axial strain is

    eps(x) = N / (E A) = rho omega^2 (L^2 - x^2) / (2 E),  so  u(L) = int_0^L eps dx = rho omega^2 L^3 / (3 E)

(0.514 mm here). It is the elongation int (|r_x| - 1) dx of the centre line, up to the stretch's own effect
on the radius and the strain measure (relative size eps ~ 8e-5). The tip moves out by a little less: the
residual bending vibration w(x, t) after the spin-up pulls it in by its foreshortening int w'^2 / 2 dx, about
4e-7 m (7e-4 of the stretch) for a 3.7 mm tip amplitude.

The runs are the example scenes with h = 5e-3 s instead of 0.01 s (8 elements, rho_inf = 0.8, t_end = 20 s;
about 2 s each with the compiled step): at h = 0.01 s the integrator's error on the circular motion of the
nodes, O((omega h)^2), adds 6.8e-4 of the stretch to the elongation and would mask the effects compared here;
at h = 5e-3 s it is 2e-4. The tolerances below are the measured values with a margin (the study,
docs/studies/spin_up.md, refines to 16 elements and h = 2.5e-3 s).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ancfgen.model.profiles import ConstantRate, Harmonic, SpinUp
from ancfgen.post.timeseries import read_timeseries
from ancfgen.scene import Scene
from ancfgen.study.models import hub_frame, spin_up_scene
from ancfgen.study.run import run_scene

SCENES = Path(__file__).resolve().parent.parent / "scenes"
VARIANTS = ("cable2d", "beam2d_full")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[Scene, object, dict]]:
    out = {}
    for variant in VARIANTS:
        scene = spin_up_scene(Scene.from_toml(SCENES / f"spin_up_{variant}.toml"), h=5e-3)
        _, result, folder = run_scene(scene, tmp_path_factory.mktemp(variant), log=lambda *a, **k: None)
        out[variant] = (scene, result, hub_frame(scene, read_timeseries(folder / "timeseries.csv")))
    return out


def test_spin_up_profile():
    """theta, theta' and theta'' are continuous at T_s; rate and acceleration are the derivatives."""
    p = SpinUp(6.0, 15.0)
    assert p(0.0) == 0.0 and p.rate(0.0) == 0.0 and p.acceleration(0.0) == 0.0
    eps = 1e-9
    for f in (p, p.rate, p.acceleration):
        assert f(15.0 - eps) == pytest.approx(f(15.0), abs=1e-7)
    assert p(15.0) == pytest.approx(6.0 * 15.0 / 2) and p.rate(15.0) == 6.0 and p.acceleration(20.0) == 0.0
    d = 1e-5
    for t in (0.3, 4.0, 7.5, 11.0, 14.9, 18.0):
        assert (p(t + d) - p(t - d)) / (2 * d) == pytest.approx(p.rate(t), rel=1e-8, abs=1e-9)
        numerical = (p.rate(t + d) - p.rate(t - d)) / (2 * d)
        assert numerical == pytest.approx(p.acceleration(t), rel=1e-6, abs=1e-9)
    assert p.rate(7.5) == pytest.approx(3.0)  # half the final rate at half time (the profile is odd about it)
    c, h = ConstantRate(2.0), Harmonic(0.1, 0.5)
    assert c(3.0) == 6.0 and c.rate(1.0) == 2.0
    assert h(0.0) == 0.0 and h.rate(0.0) == 0.0 and h(1.0) == pytest.approx(0.2)


def test_spin_up_runs_to_the_end(runs):
    for variant, (scene, result, series) in runs.items():
        assert result.converged, (variant, result.message)
        assert series["t"][-1] == pytest.approx(scene.solver.t_end)
        assert result.rejected_steps == 0


def test_tip_lags_behind_the_hub_during_spin_up(runs):
    """The lag angle is negative from the first step to 0.9 T_s (it changes sign near 14.5 s, when the hub's
    acceleration has almost vanished); its peak is -0.0574 rad (cable2d) and -0.0569 rad (beam2d_full) at
    t = 6.76 s and 6.74 s, a tip 0.57 m behind the rigid beam."""
    for variant, (_, _, s) in runs.items():
        spin = (s["t"] > 0) & (s["t"] <= 0.9 * 15.0)
        assert np.all(s["lag"][spin] < 0), variant
        peak = int(np.argmin(s["lag"]))
        assert -0.062 < s["lag"][peak] < -0.053, (variant, s["lag"][peak])
        assert 6.0 < s["t"][peak] < 7.5, (variant, s["t"][peak])
        assert s["transverse"][peak] == pytest.approx(10.0 * math.sin(s["lag"][peak]), rel=1e-3)


def test_settles_to_the_centrifugally_stretched_steady_state(runs):
    """From T_s + 1 s on: the lag stays below 2 % of its peak (measured 0.64 % and 0.51 %); the mean
    elongation is rho omega^2 L^3 / (3 E) within 5e-4 (measured +2.0e-4 for cable2d and +1.2e-4 for
    beam2d_full); the tip's mean outward displacement is that within 1e-3 and below the elongation by the
    foreshortening of the residual vibration (measured -5.4e-4 and -3.2e-4), with an oscillation about it
    below 1e-3 of it (measured 6e-4 and 4e-4)."""
    for variant, (scene, _, s) in runs.items():
        m, L, omega = scene.material, scene.geometry.length, scene.joints[0].angle.omega_s
        stretch = m.rho * omega**2 * L**3 / (3 * m.E)
        after = s["t"] >= 16.0
        peak = np.abs(s["lag"]).max()
        assert np.abs(s["lag"][after]).max() < 0.02 * peak, variant
        elongation, tip = s["elongation"][after].mean(), s["axial"][after].mean()
        assert elongation == pytest.approx(stretch, rel=5e-4), (variant, elongation / stretch - 1)
        assert tip == pytest.approx(stretch, rel=1e-3), (variant, tip / stretch - 1)
        assert -1.5e-3 < (tip - elongation) / stretch < 0, variant  # foreshortening: about -7e-4
        assert s["axial"][after].std() < 1e-3 * stretch, variant
        assert abs(s["transverse"][after].mean()) < 0.1 * np.abs(s["transverse"][after]).max()  # about zero


def test_cable2d_and_beam2d_full_agree(runs):
    """The two elements give the same lag history within 2 % of the peak lag (measured 1.0 %: beam2d_full is
    slightly stiffer at 8 elements -- its peak lag is 1 % smaller -- and converges towards cable2d with
    refinement, see docs/studies/spin_up.md)."""
    (_, _, c), (_, _, b) = runs["cable2d"], runs["beam2d_full"]
    np.testing.assert_allclose(c["t"], b["t"])
    peak = np.abs(c["lag"]).max()
    assert np.abs(c["lag"] - b["lag"]).max() < 0.02 * peak
    assert np.abs(b["lag"]).max() < peak  # the shear-deformable element with 8 elements is the stiffer one
