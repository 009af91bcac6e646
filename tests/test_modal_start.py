"""A modal start (issue 13 item 4): `[initial] mode` and `mode_speed`, the velocity field of a natural mode of
the start state, on scenes/modal_start.toml.

References: Euler-Bernoulli's first cantilever frequency, omega_1 = 1.8751^2 sqrt(E I / (rho A L^4)) (the root
of cos(b L) cosh(b L) = -1, found here by brentq), and the free vibration it starts: a single mode at rest
position with velocity v_0 moves as (v_0 / omega_1) sin(omega_1 t), so the tip does; the mass-normalized mode
gives the kinetic energy (speed / largest)^2 / 2.
"""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import integrate
from ancfgen.solvers.eigen import natural_modes

MODAL = tomllib.loads((Path(__file__).resolve().parents[1] / "scenes" / "modal_start.toml").read_text())


def euler_bernoulli_omega1(data: dict) -> float:
    m, s = data["material"], data["section"]
    EI = m["E"] * s["width"] * s["height"] ** 3 / 12
    rhoA = m["rho"] * s["width"] * s["height"]
    L = data["geometry"]["end"][0] - data["geometry"]["start"][0]
    bL = brentq(lambda b: math.cos(b) * math.cosh(b) + 1, 1.0, 3.0)
    return bL**2 * math.sqrt(EI / (rhoA * L**4))


def test_the_modal_start_vibrates_in_its_mode():
    """The tip follows (v / omega_1) sin(omega_1 t) to 1e-3 of its amplitude over two periods (measured 2.3e-4:
    the trapezoidal rule's phase error (omega h)^2 / 12 per radian and the cable's 8-element frequency, 2e-6
    above Euler-Bernoulli's); the start is at rest position, its fastest node the tip at mode_speed."""
    data = copy.deepcopy(MODAL)
    model = Model.from_scene(Scene.from_dict(data))
    mesh, v0 = model.mesh, model.v0
    assert v0 is not None
    speeds = np.linalg.norm(mesh.node_values(v0[: mesh.n_dof])[:, 0, :], axis=1)
    speed = data["initial"]["mode_speed"]
    assert speeds.max() == pytest.approx(speed, rel=1e-12) and np.argmax(speeds) == mesh.end_node
    tip = mesh.dof(mesh.end_node, "r", 1)
    states: list[tuple[float, float]] = []
    result = integrate(model.assembly, model.loads, model.constraints, model.scene.solver, q0=model.q0, v0=v0,
                       record=lambda st, info: states.append((st.t, st.q[tip] - mesh.e_ref[tip])))
    assert result.converged, result.message
    t, u = np.array(states).T
    omega = euler_bernoulli_omega1(data)
    amplitude = speed / omega
    assert t[-1] * omega / (2 * np.pi) > 1.9  # two periods
    assert np.abs(u - amplitude * np.sin(omega * t)).max() < 1e-3 * amplitude


def test_the_modal_velocity_is_the_mass_normalized_mode_scaled():
    """v0 = (speed / largest nodal speed of phi) phi, phi mass-normalized: kinetic energy (speed / largest)^2 / 2;
    the second mode, at its own speed, is M-orthogonal to the first."""
    data = copy.deepcopy(MODAL)
    model = Model.from_scene(Scene.from_dict(data))
    modes = natural_modes(model.assembly, 2)
    M = model.assembly.mass_matrix()
    phi = modes.shapes[0]
    largest = np.linalg.norm(model.mesh.node_values(phi)[:, 0, :], axis=1).max()
    v0 = model.v0
    assert v0 is not None
    assert v0 @ (M @ v0) / 2 == pytest.approx((0.1 / largest) ** 2 / 2, rel=1e-9)
    data["initial"] |= {"mode": 2, "mode_speed": 0.3}
    v2 = Model.from_scene(Scene.from_dict(data)).v0
    assert v2 is not None
    assert abs(v0 @ (M @ v2)) < 1e-9 * math.sqrt((v0 @ (M @ v0)) * (v2 @ (M @ v2)))
    speeds = np.linalg.norm(model.mesh.node_values(v2)[:, 0, :], axis=1)
    assert speeds.max() == pytest.approx(0.3, rel=1e-12)


@pytest.mark.parametrize("change, key, words", [
    ({"mode_speed": None}, "initial.mode_speed", "needs both mode"),
    ({"mode": None}, "initial.mode", "needs both mode"),
    ({"mode": 0}, "initial.mode", ">= 1"),
])
def test_bad_modal_starts_are_errors(change, key, words):
    data = copy.deepcopy(MODAL)
    for name, value in change.items():
        if value is None:
            del data["initial"][name]
        else:
            data["initial"][name] = value
    with pytest.raises(SceneError, match=rf"\[{key}\] .*{words}"):
        Scene.from_dict(data)


def test_more_modes_than_the_model_has_is_an_error():
    data = copy.deepcopy(MODAL)
    data["mesh"]["elements"] = 1
    data["initial"]["mode"] = 9
    with pytest.raises(SceneError, match=r"\[initial.mode\] .*(more than|modes)"):
        Model.from_scene(Scene.from_dict(data))
