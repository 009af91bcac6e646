"""Rigid bodies in scenes: [[body]], body joints and sensors; the slider-crank scene against the Python API."""

from __future__ import annotations

import copy
import csv
import dataclasses
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.model.mechanisms import slider_crank
from ancfgen.model.mesh import Material
from ancfgen.model.profiles import SpinUp
from ancfgen.model.rigid import RigidBody2D
from ancfgen.scene import Body, BodyDrive, BodyPin, Prescribe, Scene, SceneError, Sensor
from ancfgen.scene.build import Model
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.study.models import CRANK, ROD
from ancfgen.study.run import run_scene
from tests.test_scene import _DELETE, QUIET, _with, quick

SCENES = Path(__file__).resolve().parent.parent / "scenes"
SLIDER = tomllib.loads((SCENES / "slider_crank.toml").read_text())
FREE = tomllib.loads((SCENES / "free_flight.toml").read_text())
OMEGA, T_S, THETA0 = 150.0, 0.02, np.pi / 2


def crank_angle(t):
    """The scene's crank drive written out, independent of ancfgen.model.profiles.SpinUp (which the scene
    uses): a smooth start from rest to OMEGA over T_S, from THETA0."""
    if t < T_S:
        return THETA0 + OMEGA / T_S * (t * t / 2 + (T_S / (2 * np.pi)) ** 2
                                       * (np.cos(2 * np.pi * t / T_S) - 1))
    return THETA0 + OMEGA * t - OMEGA * T_S / 2


def _columns(out: Path) -> dict[str, np.ndarray]:
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def test_slider_crank_scene_reproduces_the_python_model(tmp_path):
    """scenes/slider_crank.toml and ancfgen.model.mechanisms.slider_crank with the data of tests/test_slider_crank.py
    (E = 2e10 Pa, 8 elements, h = 1e-4 s, rho_inf = 0.8, modified Newton, t_end = 0.1 s): the same slider
    position at t_end (measured difference 2e-16 m). The scene's Newton tolerances are relative to the beam
    length (0.30 m), so the Python run gets the same length_scale; with the default 1 m they differ by 2e-12 m."""
    scene = Scene.from_toml(SCENES / "slider_crank.toml")
    assert scene.solver.t_end == 0.1 and scene.solver.h == 1e-4
    scene = dataclasses.replace(scene, output=dataclasses.replace(scene.output, plot=False, vtu_every=0))
    model, result, out = run_scene(scene, tmp_path, **QUIET)
    assert result.converged and result.steps == 1000, result.message

    mech = slider_crank(8, crank_angle, CRANK, ROD, rod_material=Material(2e10, 0.3, 2770.0))
    assert model.assembly.n_dof == mech.assembly.n_dof and model.constraints.m == mech.constraints.m
    np.testing.assert_allclose(model.e_ref, mech.q0, rtol=0, atol=1e-16)
    np.testing.assert_allclose(model.assembly.mass_matrix().toarray(), mech.assembly.mass_matrix().toarray(),
                               rtol=1e-14, atol=0)
    api = integrate(mech.assembly, mech.loads, mech.constraints,
                    DynamicSettings(t_end=0.1, h=1e-4, rho_inf=0.8, newton="modified"), q0=mech.q0,
                    length_scale=ROD)
    assert api.converged
    slider_api = api.state.q[mech.mesh.dof(8, "r", 0)]
    data = json.loads((out / "results.json").read_text())
    assert data["sensors"]["slider"]["value"][0] == pytest.approx(slider_api, abs=1e-9)
    assert abs(result.state.q[model.mesh.dof(8, "r", 0)] - slider_api) < 1e-9
    col = _columns(out)
    assert col["slider.x"][-1] == data["sensors"]["slider"]["value"][0]
    # the crank: its body sensor follows the drive, and its pivot stays at the origin
    np.testing.assert_allclose(col["crank.theta"], [crank_angle(t) for t in col["t"]], atol=1e-10)
    x, y, theta = col["crank.x"], col["crank.y"], col["crank.theta"]
    np.testing.assert_allclose(np.hypot(x - CRANK / 2 * np.cos(theta), y - CRANK / 2 * np.sin(theta)), 0,
                               atol=1e-10)
    np.testing.assert_allclose(col["crank.vtheta"][-1], 150.0, rtol=1e-6)
    np.testing.assert_allclose(col["slider.y"], 0.0, atol=1e-12)
    crank = RigidBody2D.rectangle(0.15, 0.02, 0.01, 7800.0, (0.0, 0.075))
    assert data["bodies"]["crank"]["mass"] == crank.mass and data["bodies"]["crank"]["inertia"] == crank.inertia
    assert data["dofs"] == {"total": 8 * 4 + 4 + 3, "free": 39, "constraints": 6}
    assert [j["rows"] for j in data["joints"]][2] == ["drive body crank"]
    assert col["W_joints"][-1] > 20.0  # the drive puts the kinetic energy in
    assert abs(col["E_total"][-1]) < 1e-3 * col["E_kin"][-1]


def test_python_api_scene_with_bodies_equals_toml():
    """The slider-crank scene built from the dataclasses gives the same model as the file."""
    from_file = Scene.from_toml(SCENES / "slider_crank.toml")
    crank = Body("crank", (0.0, 0.075), 90.0, "rectangle", length=0.15, height=0.02, thickness=0.01,
                 density=7800.0)
    joints = (BodyPin("crank", (-0.075, 0.0), at=(0.0, 0.0)), BodyPin("crank", (0.075, 0.0), node=0),
              BodyDrive("crank", SpinUp(150.0, 0.02)), Prescribe(-1, component="y", value=0.0))
    built = Scene(name="slider_crank", geometry=from_file.geometry, elements=8, element=from_file.element,
                  material=from_file.material, section=from_file.section, bodies=(crank,), joints=joints,
                  sensors=(Sensor("slider", -1), Sensor("rod_middle", 4), Sensor("crank", body="crank")),
                  solver=from_file.solver)
    built.validate()
    assert built.bodies == from_file.bodies and built.joints == from_file.joints
    a, b = Model.from_scene(from_file), Model.from_scene(built)
    np.testing.assert_array_equal(a.e_ref, b.e_ref)
    assert a.constraints.labels() == b.constraints.labels()


def test_gravity_acts_on_bodies_and_initial_motion_gives_them_their_rigid_velocity(tmp_path):
    """A free body (explicit mass and inertia) beside the free cable, under gravity g = (1, -9.81), started
    with the scene's rigid motion: its velocity at t = 0 is v0 + w x (x - c), theta' = w; it then falls with
    constant acceleration g (exact for generalized-alpha) and spins at w; V_gravity holds its m g too."""
    data = copy.deepcopy(FREE)
    data["body"] = [{"name": "puck", "mass": 2.0, "inertia": 0.01, "position": [0.5, 0.4], "angle": 30.0}]
    data["sensor"].append({"name": "puck", "body": "puck"})
    data["load"] = [{"kind": "gravity", "g": [1.0, -9.81]}]
    _, result, out = run_scene(quick(Scene.from_dict(data), steps=200, plot=False, vtu_every=0), tmp_path,
                               **QUIET)
    assert result.converged
    col = _columns(out)
    w, c, v0, p0 = 3.0, np.array([0.5, 0.0]), np.array([0.3, -0.2]), np.array([0.5, 0.4])
    vx0, vy0 = v0 + w * np.array([-(p0 - c)[1], (p0 - c)[0]])
    np.testing.assert_allclose([col["puck.vx"][0], col["puck.vy"][0], col["puck.vtheta"][0]], [vx0, vy0, w])
    t = col["t"]
    np.testing.assert_allclose(col["puck.x"], 0.5 + vx0 * t + 0.5 * t**2, atol=1e-12)
    np.testing.assert_allclose(col["puck.y"], 0.4 + vy0 * t - 0.5 * 9.81 * t**2, atol=1e-12)
    np.testing.assert_allclose(col["puck.theta"], math.radians(30.0) + w * t, atol=1e-12)
    # the cable (rho A L = 0.785 kg) and the puck (2 kg) both fall: V_gravity = -sum m g . (x - x0)
    cable = 7850.0 * 1e-4
    drop = (cable * (np.array([col["middle.x"], col["middle.y"]]).T - [0.5, 0.0])
            + 2.0 * (np.array([col["puck.x"], col["puck.y"]]).T - p0)) @ [1.0, -9.81]
    np.testing.assert_allclose(col["V_gravity"], -drop, atol=1e-9)
    assert np.abs(col["E_total"] - col["E_total"][0]).max() < 1e-5 * col["E_kin"].max()


def test_body_clamp_prescribed_body_coordinate_and_default_ground_pin(tmp_path):
    """A cable clamped to a hub body (a rectangle at 45 degrees pinned to the ground where it starts, no
    node and no at), all started in rigid rotation about the pivot: the clamp keeps the cable's slope at its
    angle in the body frame. And a slider body: prescribe on a body coordinate moves it as told."""
    data = copy.deepcopy(FREE)
    del data["initial"]
    data["body"] = [{"name": "hub", "shape": "rectangle", "length": 0.2, "height": 0.05, "thickness": 0.01,
                     "density": 7800.0, "position": [-0.1 / math.sqrt(2), -0.1 / math.sqrt(2)], "angle": 45.0}]
    data["joint"] = [{"kind": "body_pin", "body": "hub", "point": [-0.1, 0.0]},
                     {"kind": "body_clamp", "body": "hub", "point": [0.1, 0.0], "node": 0}]
    data["initial"] = {"angular_velocity": 2.0,
                       "center": [-0.2 / math.sqrt(2), -0.2 / math.sqrt(2)]}
    data["sensor"].append({"name": "hub", "body": "hub"})
    model, result, out = run_scene(quick(Scene.from_dict(data), steps=100, plot=False), tmp_path / "a", **QUIET)
    assert result.converged
    assert model.constraints.labels() == ["pin body hub to ground[0]", "pin body hub to ground[1]",
                                          "pin body hub to node 0[0]", "pin body hub to node 0[1]",
                                          "clamp body hub to node 0 r_x"]
    res = json.loads((out / "results.json").read_text())
    assert res["max_violation"] < 1e-10
    slope = np.array(res["coordinates"]["values"])[0, 1]
    theta = res["bodies"]["hub"]["value"][2]
    assert math.atan2(slope[1], slope[0]) - theta == pytest.approx(-math.radians(45.0), abs=1e-9)
    col = _columns(out)
    np.testing.assert_allclose(col["hub.vtheta"][0], 2.0)
    pivot = np.array([col["hub.x"] - 0.1 * np.cos(col["hub.theta"]), col["hub.y"] - 0.1 * np.sin(col["hub.theta"])])
    np.testing.assert_allclose(pivot.T - data["initial"]["center"], 0, atol=1e-10)

    slider = copy.deepcopy(FREE)
    del slider["initial"]
    slider["body"] = [{"name": "slider", "mass": 0.5, "inertia": 1e-4, "position": [1.0, 0.0]}]
    slider["joint"] = [{"kind": "body_pin", "body": "slider", "point": [0.0, 0.0], "node": -1},
                       {"kind": "prescribe", "body": "slider", "coordinate": "y"},
                       {"kind": "prescribe", "body": "slider", "coordinate": "theta", "value": 0.0},
                       {"kind": "prescribe", "body": "slider", "coordinate": "x",
                        "motion": {"kind": "harmonic", "amplitude": 0.01, "frequency": 5.0}},
                       {"kind": "pin", "node": 0}]
    slider["sensor"].append({"name": "slider", "body": "slider"})
    _, result, out = run_scene(quick(Scene.from_dict(slider), steps=60), tmp_path / "b", **QUIET)
    assert result.converged
    col = _columns(out)
    np.testing.assert_allclose(col["slider.x"], 1.0 + 0.01 * (1 - np.cos(10 * np.pi * col["t"])), atol=1e-12)
    np.testing.assert_allclose(col["tip.x"], col["slider.x"], atol=1e-10)
    np.testing.assert_allclose(col["slider.y"], 0.0, atol=1e-12)
    assert (out / "trajectory.png").read_bytes()[:4] == b"\x89PNG"


# ---- every new key checked -----------------------------------------------------------------------------
_BODY = SLIDER["body"][0]


@pytest.mark.parametrize("path, value, key, words", [
    ("body.0.name", _DELETE, "[body[0].name]", "missing"),
    ("body.0.shape", "disc", "[body[0].shape]", "'rectangle'"),
    ("body.0.length", _DELETE, "[body[0].length]", "missing"),
    ("body.0.density", -7800.0, "[body[0].density]", "> 0"),
    ("body.0.height", "thin", "[body[0].height]", "number"),
    ("body.0.mass", 1.0, "[body[0]]", "unknown key"),
    ("body.0.position", [0.0, 0.075, 0.0], "[body[0].position]", "2 components"),
    ("body.0.position", _DELETE, "[body[0].position]", "missing"),
    ("body.0.angle", "up", "[body[0].angle]", "number"),
    ("body.0.colour", "red", "[body[0]]", "unknown key"),
    ("body", [{"name": "crank", "mass": 1.0, "position": [0.0, 0.0]}], "[body[0].inertia]", "missing"),
    ("body", [{"name": "crank", "mass": 1.0, "inertia": 0.0, "position": [0.0, 0.0]}], "[body[0].inertia]",
     "> 0"),
    ("body", [{"name": "crank", "mass": 1.0, "inertia": 1.0, "length": 0.1, "position": [0.0, 0.0]}],
     "[body[0]]", "unknown key"),
    ("body", [_BODY, _BODY], "[body[1].name]", "duplicate"),
    ("body", {"name": "crank"}, "[body]", "array of tables"),
    ("joint.0.body", "rod", "[joint[0].body]", "unknown body 'rod'"),
    ("joint.0.body", _DELETE, "[joint[0].body]", "missing"),
    ("joint.0.point", [0.0], "[joint[0].point]", "2 components"),
    ("joint.0.point", _DELETE, "[joint[0].point]", "missing"),
    ("joint.0.at", [0.0, 0.0, 0.0], "[joint[0].at]", "2 components"),
    ("joint.0.node", 0, "[joint[0]]", "not both"),
    ("joint.1.node", 9, "[joint[1].node]", "out of range"),
    ("joint.1.node", -10, "[joint[1].node]", "out of range"),
    ("joint.1.to_node", 3, "[joint[1]]", "unknown key"),
    ("joint.2.angle", _DELETE, "[joint[2].angle]", "missing"),
    ("joint.2.angle", {"kind": "spin_up", "omega_s": 150.0}, "[joint[2].angle.T_s]", "missing"),
    ("joint.2.body", "slider", "[joint[2].body]", "unknown body"),
    ("joint.2.point", [0.0, 0.0], "[joint[2]]", "unknown key"),
    ("joint.3", {"kind": "body_clamp", "body": "crank", "point": [0.075, 0.0]}, "[joint[3].node]", "missing"),
    ("joint.3", {"kind": "body_clamp", "body": "crank", "point": [0.075, 0.0], "node": 12}, "[joint[3].node]",
     "out of range"),
    ("joint.3", {"kind": "prescribe", "body": "crank", "coordinate": "z"}, "[joint[3].coordinate]", "'theta'"),
    ("joint.3", {"kind": "prescribe", "body": "crank"}, "[joint[3].coordinate]", "missing"),
    ("joint.3", {"kind": "prescribe", "body": "crank", "coordinate": "x", "component": "x"}, "[joint[3]]",
     "unknown key"),
    ("joint.3", {"kind": "prescribe", "body": "crank", "coordinate": "x", "node": 2}, "[joint[3]]", "not both"),
    ("joint.3", {"kind": "prescribe", "body": "wheel", "coordinate": "x"}, "[joint[3].body]", "unknown body"),
    ("joint.3.kind", "body_weld", "[joint[3].kind]", "'body_pin', 'body_clamp' or 'body_drive'"),
    ("sensor.2.body", "wheel", "[sensor[2].body]", "unknown body 'wheel'"),
    ("sensor.2.vector", "r_x", "[sensor[2]]", "unknown key"),
    ("sensor.2.body", _DELETE, "[sensor[2].node]", "missing"),
    ("solver", {"kind": "static"}, "[body]", "dynamic analysis"),
    ("solver", {"kind": "eigen"}, "[body]", "dynamic analysis"),
])
def test_body_keys_name_their_key(path, value, key, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(_with(path, value, SLIDER), source="slider.toml")
    message = str(err.value)
    assert message.startswith("slider.toml: "), message
    assert key in message and words in message, message


@pytest.mark.parametrize("path, value, key, words", [
    ("joint.1.point", [0.07, 0.0], "[joint[1]]", "violates this joint"),  # the crank tip is not at node 0
    ("joint.0.at", [0.0, 0.01], "[joint[0]]", "violates this joint"),
    ("joint.2", {"kind": "prescribe", "body": "crank", "coordinate": "theta", "value": 90.0}, "[joint[2]]",
     "violates this joint"),  # theta in radians, not degrees
    ("joint.3", {"kind": "body_clamp", "body": "crank", "point": [0.075, 0.0], "node": 0}, "[joint[3]]",
     "redundant"),  # its pin repeats joint[1]
    ("joint.3", {"kind": "prescribe", "body": "crank", "coordinate": "theta"}, "[joint[3]]", "redundant"),
    ("initial", {"velocity": [1.0, 0.0]}, "[initial]", "does not fit joint[0]"),  # moves the pivot
])
def test_impossible_body_joints_name_their_key(path, value, key, words):
    with pytest.raises(SceneError) as err:
        Model.from_scene(Scene.from_dict(_with(path, value, SLIDER), source="slider.toml"))
    message = str(err.value)
    assert message.startswith("slider.toml: "), message
    assert key in message and words in message, message


def test_python_api_body_errors():
    """Scenes built in Python are checked like files: a rectangle without dimensions, a sensor with both a
    node and a body, a body prescribe without its body."""
    scene = Scene.from_toml(SCENES / "slider_crank.toml")
    bad = [({"bodies": (Body("crank", (0.0, 0.075), shape="rectangle", length=0.15),)}, "[body[0].height]"),
           ({"sensors": (Sensor("s", 0, body="crank"),)}, "[sensor[0]] give either node"),
           ({"sensors": (Sensor("s"),)}, "[sensor[0]] missing value"),
           ({"joints": (Prescribe(None, coordinate="x"),)}, "[joint[0].coordinate]"),
           ({"joints": (Prescribe(None),)}, "[joint[0].node] missing"),
           ({"bodies": (Body("crank", (0.0, 0.075), mass=1.0, inertia=1.0, density=3.0),)},
            "[body[0].density] only a shape")]
    for change, words in bad:
        with pytest.raises(SceneError) as err:
            dataclasses.replace(scene, **change).validate()
        assert words in str(err.value), (words, str(err.value))
