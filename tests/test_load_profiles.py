"""Loads in time (issue 13 item 3): the load factors f(t) of ancfgen.model.profiles, their scene keys, and the
motion they drive, checked against the momentum balance of a free body.

A free body (no supports, no joints) under a load F f(t) moves its centre of mass as m x_c'' = F f(t), whatever
its elastic deformation (the internal forces cancel): m (x_c(t) - x_c(0)) = F int_0^t int_0^s f, the double
integral computed here by quadrature of the profile -- an independent reference for the whole path (scene key,
record, LoadSet time factor, the compiled step's force refresh) of every profile.
"""

from __future__ import annotations

import copy
import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid
from scipy.linalg import eigh

from ancfgen.model import profiles
from ancfgen.model.energy import Energies, EnergyAccount
from ancfgen.model.loads import LoadSet
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import integrate

RHO, AREA, LENGTH = 7850.0, 1e-4, 1.0
MASS = RHO * AREA * LENGTH
FORCE = 2.0  # N along x at the middle node


def test_profiles_take_their_defining_values():
    """Each factor at the points its definition fixes; the smooth step's slope zero at both ends (central
    differences vanishing with the increment) and 3/2 of the ramp's in the middle; ``off`` releases every kind."""
    ramp, smooth = profiles.Ramp(end=0.3, start=0.1), profiles.SmoothStep(end=0.3, start=0.1)
    assert [ramp(t) for t in (0.0, 0.1, 0.2, 0.3, 1.0)] == pytest.approx([0, 0, 0.5, 1, 1], abs=1e-15)
    assert [smooth(t) for t in (0.05, 0.2, 0.5)] == pytest.approx([0, 0.5, 1], abs=1e-15)
    d = 1e-6
    for t in (0.1, 0.3):
        assert abs(smooth(t + d) - smooth(t - d)) / (2 * d) < 2 * d / 0.2**2  # O(d): 3 d / (2 T^2) for f' = 0
    assert (smooth(0.2 + d) - smooth(0.2 - d)) / (2 * d) == pytest.approx(1.5 / 0.2, rel=1e-8)
    step = profiles.Step(start=0.25)
    assert (step(0.2499), step(0.25), step(7.0)) == (0.0, 1.0, 1.0)
    sine = profiles.Sine(frequency=2.0, phase=90.0, start=0.5)
    assert (sine(0.4), sine(0.5), sine(0.75)) == pytest.approx((0.0, 1.0, -1.0), abs=1e-15)
    table = profiles.Table(times=(0.0, 1.0, 3.0), values=(0.0, 2.0, -2.0))
    assert [table(t) for t in (-1.0, 0.5, 2.0, 3.0, 9.0)] == pytest.approx([0, 1, 0, -2, -2], abs=1e-15)
    for released in (profiles.Ramp(end=0.3, off=0.5), profiles.Step(off=0.5), profiles.Sine(1.0, 90.0, off=0.5),
                     profiles.Table(times=(0.0, 1.0), values=(1.0, 1.0), off=0.5), profiles.SmoothStep(0.2, off=0.5)):
        assert released(0.4999) != 0.0 and released(0.5) == 0.0 and released(3.0) == 0.0


@pytest.mark.parametrize("make, why", [
    (lambda: profiles.Ramp(end=0.1, start=0.2), "end = 0.1 must come after start = 0.2"),
    (lambda: profiles.SmoothStep(end=0.0), "end = 0.0 must come after start = 0.0"),
    (lambda: profiles.Step(start=1.0, off=0.5), "off = 0.5 must come after start = 1.0"),
    (lambda: profiles.Sine(frequency=0.0), "frequency = 0.0 must be > 0"),
    (lambda: profiles.Table(times=(0.0, 1.0, 1.0), values=(0, 1, 2)), r"times\[2\] = 1.0 after times\[1\] = 1.0"),
    (lambda: profiles.Table(times=(0.0, 1.0), values=(0.0,)), "got 2 times and 1 values"),
])
def test_bad_profiles_in_the_api(make, why):
    with pytest.raises(ValueError, match=why):
        make()


def _scene(profile: dict | None, kind: str = "dynamic", load: str = "force", t_end: float = 0.3) -> dict:
    """A free cable2d (4 elements, no supports), the load at its middle node (or gravity along x), its profile."""
    ld: dict = ({"kind": "force", "node": 2, "value": [FORCE, 0.0]} if load == "force"
                else {"kind": "gravity", "g": [FORCE / MASS, 0.0]})
    if profile is not None:
        ld["profile"] = profile
    solver = ({"kind": "dynamic", "t_end": t_end, "h": 1e-3, "rho_inf": 0.9} if kind == "dynamic"
              else {"kind": "static"})
    return {"name": "free_cable", "geometry": {"kind": "line", "start": [0.0, 0.0], "end": [LENGTH, 0.0]},
            "mesh": {"elements": 4}, "element": {"variant": "cable2d"},
            "material": {"E": 2e8, "nu": 0.0, "rho": RHO},
            "section": {"shape": "rectangle", "height": 0.01, "width": 0.01}, "load": [ld], "solver": solver}


def _centre_of_mass_run(data: dict, h: float) -> tuple[np.ndarray, np.ndarray, Model, Energies]:
    """(t, m (x_c(t) - x_c(0))) of the scene's dynamic run at step h, its model and the energies booked at the
    end; m x_c = w . q with w = int rho S dV on the x coordinates, read off the closed-form gravity of
    g = (1, 0)."""
    data = copy.deepcopy(data)
    data["solver"]["h"] = h
    model = Model.from_scene(Scene.from_dict(data))
    unit = LoadSet(model.mesh)
    unit.add_gravity([1.0, 0.0])
    w = unit.gravity
    assert w.sum() == pytest.approx(MASS, rel=1e-12)  # the weights of the x components: the mass
    times, moments = [], []
    account = EnergyAccount(model.assembly, model.loads, model.constraints)
    result = integrate(model.assembly, model.loads, model.constraints, model.scene.solver, v0=model.v0,
                       record=lambda st, info: (times.append(st.t), moments.append(float(w @ st.q))),
                       account=account)
    assert result.converged
    t, mx = np.array(times), np.array(moments)
    end = result.state
    return t, mx - mx[0], model, account.energies(end.q, end.v, end.t)


def _reference(factor, t: np.ndarray) -> np.ndarray:
    """F int_0^t int_0^s f on a grid 20x finer than the steps (kinks and steps of f included as grid points)."""
    fine = np.union1d(np.linspace(0.0, t[-1], 20 * len(t) + 1), t)
    f = np.array([factor(x) for x in fine])
    impulse = cumulative_trapezoid(FORCE * f, fine, initial=0.0)
    return np.interp(t, fine, cumulative_trapezoid(impulse, fine, initial=0.0))


SMOOTH = {  # f continuous: second order
    "ramp": {"kind": "ramp", "start": 0.05, "end": 0.2},
    "smooth_step": {"kind": "smooth_step", "end": 0.15},
    "sine": {"kind": "sine", "frequency": 5.0, "start": 0.02},
    "table": {"kind": "table", "times": [0.0, 0.1, 0.2], "values": [0.0, 1.5, 0.0]},
}
JUMPS = {  # f jumps by df at t_j, between steps: [(t_j, df)]
    "step": ({"kind": "step", "start": 0.1004}, [(0.1004, 1.0)]),
    "sine": ({"kind": "sine", "frequency": 5.0, "phase": 30.0, "start": 0.0203}, [(0.0203, 0.5)]),
    "smooth_step_off": ({"kind": "smooth_step", "end": 0.15, "off": 0.2507}, [(0.2507, -1.0)]),
}
T_END = 0.3


@pytest.mark.parametrize("name", sorted(SMOOTH))
def test_free_cable_moves_as_its_impulse_says(name):
    """m (x_c(t) - x_c(0)) = F int int f for each continuous profile, from the scene through the compiled step:
    second order (the error falls by more than 3.5 from h = 1e-3 s to 5e-4 s) and below 1e-4 of the reach. The
    ramp starts at 0.05 s with the body at rest: its first steps are round-off, which the energy monitor
    (default tolerance) must let through (EnergyMonitor floor)."""
    data = _scene(SMOOTH[name])
    errors = []
    for h in (1e-3, 5e-4):
        t, mx, model, _ = _centre_of_mass_run(data, h)
        ref = _reference(model.scene.loads[0].profile, t)
        errors.append(np.max(np.abs(mx - ref)) / np.max(np.abs(ref)))
    assert errors[0] < 1e-4 and errors[0] / errors[1] > 3.5, errors


@pytest.mark.parametrize("name", sorted(JUMPS))
@pytest.mark.parametrize("h", [1e-3, 5e-4])
def test_a_jump_between_steps_costs_at_most_one_step_of_impulse(name, h):
    """A factor that jumps by df at t_j inside a step is felt from the step's end: the impulse is off by at most
    |df| F h, so m x_c is off by at most sum |df_j| F h (T - t_j) at T (first order in h, and no worse)."""
    profile, jumps = JUMPS[name]
    t, mx, model, _ = _centre_of_mass_run(_scene(profile), h)
    ref = _reference(model.scene.loads[0].profile, t)
    bound = sum(abs(df) * FORCE * h * (T_END - tj) for tj, df in jumps)
    assert np.max(np.abs(mx - ref)) <= bound, (np.max(np.abs(mx - ref)) / bound)


def test_timed_gravity_does_work_instead_of_having_a_potential():
    """Gravity with a ramp: a timed load. The account books its work in W_loads (V_gravity stays 0), and the
    balance closes: E_kin + E_strain = W_loads to the integrator's error (the body translates rigidly)."""
    _, _, model, e = _centre_of_mass_run(_scene({"kind": "ramp", "end": 0.1}, load="gravity"), 1e-3)
    assert not model.loads.gravity.any() and len(model.loads.timed) == 1
    assert e.V_gravity == 0.0 and e.W_loads > 0
    assert abs(e.E_kin + e.E_strain - e.W_loads) < 1e-5 * e.W_loads


@pytest.mark.parametrize("profile, key, why", [
    ({"kind": "ramp", "end": 0.1, "start": 0.2}, "load[0].profile", "end = 0.1 must come after start = 0.2"),
    ({"kind": "ramp"}, "load[0].profile.end", "missing value"),
    ({"kind": "hat"}, "load[0].profile.kind", "unknown load profile 'hat'"),
    ({"kind": "step", "at": 0.1}, "load[0].profile", r"unknown key\(s\) \['at'\]"),
    ({"kind": "table", "times": [0.0, 0.2, 0.1], "values": [0, 1, 0]}, "load[0].profile",
     r"times must increase: times\[2\] = 0.1 after times\[1\] = 0.2"),
    ({"kind": "sine", "frequency": -1.0}, "load[0].profile.frequency", "must be > 0"),
])
def test_bad_profile_names_the_key(profile, key, why):
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(_scene(profile))


def test_profile_in_a_static_scene_is_an_error():
    """A static analysis scales every load by its load factor: a time factor there would be ignored."""
    with pytest.raises(SceneError, match=r"\[load\[0\]\.profile\] a time factor needs a dynamic analysis"):
        Scene.from_dict(_scene({"kind": "ramp", "end": 0.1}, kind="static"))


@pytest.mark.parametrize("periods", [0.0, 1.5, 2.0])
def test_a_ramp_over_whole_periods_leaves_no_vibration(tmp_path, periods):
    """scenes/cantilever_ramp_load.toml with its ramp over `periods` first-mode periods (0: a step): after the
    ramp, one mode of a linear model vibrates about the static deflection with the amplitude
    A_1 = |sin(w T_r / 2) / (w T_r / 2)| (1 for a step, 0 for whole periods). The cantilever is that mode plus
    the others, whose share of the static tip deflection, 1 - s_1, bounds what they add: |A / u_st - s_1 A_1|
    <= 1 - s_1, with w_1 and s_1 from the model's own K and M (dense eigenproblem). Measured: s_1 = 0.9707;
    A / u_st = 0.9941 (step), 0.2063 (1.5 periods; s_1 A_1 = 0.2060), 6.9e-4 (2 periods)."""
    data = tomllib.loads(Path("scenes/cantilever_ramp_load.toml").read_text())
    model0 = Model.from_scene(Scene.from_dict(copy.deepcopy(data)))
    asm, free = model0.assembly, model0.assembly.free
    K = asm.internal(asm.e_ref)[1].toarray()
    M = asm.mass_matrix()[free][:, free].toarray()
    F = model0.loads.configuration_independent(1.0)[free]
    w2, modes = eigh(K, M)
    tip = list(free).index(model0.mesh.dof(model0.mesh.end_node, "r", 1))
    u_static = np.linalg.solve(K, F)[tip]
    share = modes[tip, 0] * (modes[:, 0] @ F) / w2[0] / u_static
    w1 = math.sqrt(w2[0])
    if periods:
        data["load"][0]["profile"]["end"] = periods * 2 * math.pi / w1
    else:
        data["load"][0]["profile"] = {"kind": "step"}
    data["solver"]["t_end"] = 2 * math.pi / w1 * (periods + 2.5)
    model = Model.from_scene(Scene.from_dict(data))
    tips = []
    result = integrate(model.assembly, model.loads, model.constraints, model.scene.solver, v0=model.v0,
                       record=lambda st, info: tips.append((st.t, st.q[model.mesh.dof(model.mesh.end_node, "r", 1)])))
    assert result.converged
    t, y = np.array(tips).T
    after = y[t >= periods * 2 * math.pi / w1] - model.mesh.nodes[model.mesh.end_node, 0, 1]
    amplitude = (after.max() - after.min()) / 2 / abs(u_static)
    one_mode = abs(math.sin(math.pi * periods) / (math.pi * periods)) if periods else 1.0
    print(f"ramp over {periods} periods: A / u_st = {amplitude:.4g}, s_1 A_1 = {share * one_mode:.4g}, "
          f"s_1 = {share:.4f}")
    assert 0.9 < share < 1 and abs(amplitude - share * one_mode) <= 1 - share, (amplitude, share, one_mode)
