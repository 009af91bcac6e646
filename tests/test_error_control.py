"""Error-controlled time steps (issue 15 item 1): the local error estimate of ancfgen.solvers.dynamics and the
controller built on it.

References: the exact solution of one linear mode (the estimate against the true local error of a step), and
a converged run of the flexible pendulum at a tiny fixed step (the error at t_end against the tolerance).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
import tomllib
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eigh

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import DynamicSettings, State, integrate
from ancfgen.study import models

MATERIAL, SECTION = Material(2e8, 0.0, 7850.0), Section("rectangle", 0.01, 0.01)


@pytest.mark.parametrize("scheme", ["generalized_alpha", "newmark"])
def test_the_estimate_is_the_local_error_of_a_linear_mode(scheme):
    """A clamped cable2d started on its first mode, q = q_ref + A phi sin(w t) (A = 1e-6 L: linear to 1e-12):
    after one step from the exact state the error against the exact solution is h^3 qddd / 12 to leading order
    for the trapezoidal rule (rho_inf = 1) and average acceleration alike, and so is the estimate
    h^2 (beta - 1/6 + (alpha_m - alpha_f)/2) (a_1 - a_0) (a = qdd at rho_inf = 1): their ratio within 2 % of 1
    at w h = 0.01."""
    _, asm = models.cantilever(ElementType("cable2d"), 8, 1.0, MATERIAL, SECTION)
    free = asm.free
    K = asm.internal(asm.e_ref)[1].toarray()
    M = asm.mass_matrix()[free][:, free].toarray()
    w2, modes = eigh(K, M)
    w, phi = math.sqrt(w2[0]), modes[:, 0] / np.abs(modes[:, 0]).max()
    A, h = 1e-6, 0.01 / math.sqrt(w2[0])
    v0 = np.zeros(asm.n_dof)
    v0[free] = A * w * phi
    states: list[State] = []
    settings = DynamicSettings(t_end=h, h=h, rho_inf=1.0, scheme=scheme, tol_increment=1e-14,
                               energy_tolerance=None)
    integrate(asm, None, None, settings, v0=v0, record=lambda st, info: states.append(st))
    assert len(states) == 2  # one step
    first, second = states
    exact = asm.e_ref[free] + A * phi * math.sin(w * h)
    true = second.q[free] - exact
    am, af, beta, _ = settings.parameters()
    estimate = h * h * (beta - 1 / 6 + (am - af) / 2) * (second.a - first.a)[free]
    k = int(np.argmax(np.abs(true)))
    assert abs(true[k]) > 1e3 * np.finfo(float).eps * abs(exact[k])  # well above round-off
    print(f"{scheme}: estimate / true local error = {estimate[k] / true[k]:.5f}")
    assert estimate[k] / true[k] == pytest.approx(1.0, abs=0.02), estimate[k] / true[k]


@cache
def _pendulum() -> tuple[Assembly, object, object, np.ndarray]:
    """The 8-element flexible pendulum (ancfgen.study.models.pendulum) and its state at 1 s from a fixed step of
    1e-5 s (error about 1e-6 of the coordinates' sizes: the fixed-step error falls as h^2 from 3.4e-6 at 2e-5)."""
    _, asm, loads, cs = models.pendulum(ElementType("cable2d"), 8, MATERIAL, SECTION)
    ref = integrate(asm, loads, cs, DynamicSettings(t_end=1.0, h=1e-5, rho_inf=1.0, energy_tolerance=None))
    return asm, loads, cs, ref.state.q


@pytest.mark.parametrize("rho_inf", [1.0, 0.8])
@pytest.mark.parametrize("tolerance", [1e-3, 1e-4, 1e-5])
def test_the_error_at_t_end_is_within_three_times_the_tolerance(tolerance, rho_inf):
    """The flexible pendulum swinging 1 s from the horizontal under error control (first step 1e-3 s): its
    coordinates at t_end lie within 3 tolerance (and not below tolerance / 10: the steps are not wasted) of
    the converged reference, relative to their sizes. Measured: 0.40, 0.85, 0.64 of the tolerance at rho_inf
    = 1 (3804, 11859, 37522 steps; fixed steps of 1e-3 s give 6.3e-4 in 1000)."""
    asm, loads, cs, reference = _pendulum()
    r = integrate(asm, loads, cs, DynamicSettings(t_end=1.0, h=1e-3, rho_inf=rho_inf, error_tolerance=tolerance))
    assert r.converged and r.error_control is not None, r.message
    error = np.max(np.abs(r.state.q - reference) / asm.coordinate_scales(1.0))
    assert tolerance / 10 < error < 3 * tolerance, error / tolerance
    assert "error control: steps from" in r.message
    ec = r.error_control
    assert ec["h_smallest"] <= ec["h_largest"] <= 0.1 and ec["tolerance"] == tolerance


def test_a_step_the_controller_cannot_make_small_enough_stops_with_the_state_kept():
    """h_min above what the tolerance needs: the run stops at the first rejected step it cannot shrink, with a
    message naming error_tolerance and h_min; the state is the last accepted one (finite)."""
    asm, loads, cs, _ = _pendulum()
    r = integrate(asm, loads, cs, DynamicSettings(t_end=1.0, h=1e-3, h_min=5e-4, rho_inf=1.0,
                                                  error_tolerance=1e-6))
    assert not r.converged
    assert re.search(r"stopped at t = \S+: the error control needs a step below h_min = 0.0005", r.message)
    assert np.all(np.isfinite(r.state.q)) and r.state.t < 1.0


SCENE = {"name": "pendulum", "geometry": {"kind": "line", "start": [0.0, 0.0], "end": [1.0, 0.0]},
         "mesh": {"elements": 8}, "element": {"variant": "cable2d"}, "material": {"E": 2e8, "rho": 7850.0},
         "section": {"shape": "rectangle", "height": 0.01, "width": 0.01}, "joint": [{"kind": "pin", "node": 0}],
         "load": [{"kind": "gravity", "g": [0.0, -9.81]}],
         "solver": {"kind": "dynamic", "t_end": 0.2, "h": 1e-3, "error_tolerance": 1e-4, "h_max": 0.01}}


@pytest.mark.parametrize("change, key, why", [
    ({"error_tolerance": 0.0}, "solver.error_tolerance", r"must lie in \(0, 1\)"),
    ({"error_tolerance": 2.0}, "solver.error_tolerance", r"must lie in \(0, 1\)"),
    ({"h_max": 1e-4}, "solver.h_max", "must be >= h = 0.001"),
    ({"error_tolerance": None}, "solver.h_max", "bounds the steps of error control"),
])
def test_bad_error_control_names_the_key(change, key, why):
    data = copy.deepcopy(SCENE)
    data["solver"].update(change)
    data["solver"] = {k: v for k, v in data["solver"].items() if v is not None}
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(data)


def test_the_scene_keys_reach_the_controller(tmp_path):
    """`[solver] error_tolerance` and `h_max` in a scene: results.json has the controller's statistics."""
    import json

    from ancfgen.study.run import run_scene  # (the CLI's runner)

    run_scene(Scene.from_dict(copy.deepcopy(SCENE)), tmp_path, log=lambda *a: None)
    solver = json.loads((tmp_path / "results.json").read_text())["solver"]
    ec = solver["error_control"]
    assert ec["tolerance"] == 1e-4 and ec["h_largest"] <= 0.01 and solver["converged"]
    assert ec["estimator"].startswith("Zienkiewicz-Xie")


@pytest.mark.parametrize("tolerance", [1e-2, 1e-3])
def test_the_stiff_spin_up_runs_under_the_controller_within_its_tolerance(tolerance):
    """scenes/spin_up_cable2d.toml (rho_inf = 0.8, 20 s): the estimate on the algorithmic acceleration a keeps
    the steps away from the scheme's spurious oscillation of qdd after large steps (with qdd differences the
    run stopped at 7-9 s, its steps below h_min = 1e-5 s). The error at t_end against a fixed step of
    2.5e-4 s (its own error 2.3e-6 of the sizes at 2.5e-3, falling as h^2) is below the tolerance; measured:
    0.014 and 0.0015 of it (2462 and 7869 steps): the bound holds, but error per unit step over-resolves this
    damped run (fixed steps of 1e-2 s reach 3.9e-5 in 2000)."""
    model = _spin_up_model()
    reference = _spin_up_reference()
    settings = dataclasses.replace(model.scene.solver, energy_tolerance=None, error_tolerance=tolerance)
    r = integrate(model.assembly, model.loads, model.constraints, settings, v0=model.v0,
                  length_scale=model.length_scale)
    assert r.converged, r.message
    error = np.max(np.abs(r.state.q - reference) / model.assembly.coordinate_scales(model.length_scale))
    assert error < tolerance, error / tolerance


def _spin_up_model() -> Model:
    """The model of scenes/spin_up_cable2d.toml."""
    return Model.from_scene(Scene.from_dict(tomllib.loads(Path("scenes/spin_up_cable2d.toml").read_text())))


@cache
def _spin_up_reference() -> np.ndarray:
    """The spin-up's coordinates at 20 s from a fixed step of 2.5e-4 s."""
    model = _spin_up_model()
    settings = dataclasses.replace(model.scene.solver, h=2.5e-4, energy_tolerance=None)
    r = integrate(model.assembly, model.loads, model.constraints, settings, v0=model.v0,
                  length_scale=model.length_scale)
    assert r.converged
    return r.state.q
