"""Rotation sensors (issue 13 item 5): `[[sensor]] quantity = "rotation"` (ancfgen.model.rotation).

References: rigid rotations of the reference (the rotation and the angular velocity known exactly), the
elastica under an end moment (the tip turns by M L / EI), and a spinning free cable (the angle grows as w t
through whole turns).
"""

from __future__ import annotations

import copy
import csv
import json
import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ancfgen.kernels.variants import variant_info
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.model.rotation import node_rotation, rotation_vector
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.study.run import run_scene

SPATIAL = ["cable3d", "beam3243", "beam3333"]
PLANAR = ["cable2d", "beam2d_full", "beam2d_linear", "geb2d", "beam2d_svq"]
MATERIAL, SECTION = Material(2e11, 0.3, 7850.0), Section("rectangle", height=0.02, width=0.03)


@pytest.mark.parametrize("angle", [0.3, 2.5, math.pi - 1e-6])
def test_rotation_vector_inverts_scipy(angle):
    """The log map against scipy's Rotation.as_rotvec (an independent implementation), up to pi."""
    rv = angle * np.array([0.48, -0.6, 0.64])
    np.testing.assert_allclose(rotation_vector(Rotation.from_rotvec(rv).as_matrix()), rv, atol=1e-9)


def _rigid(mesh, R: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mesh turned rigidly by R about the origin, and the velocities of an angular velocity w there:
    positions and gradients alike turn (r -> R r), and move at w x (R r)."""
    dim = mesh.element.dim
    nodes = mesh.nodes.copy()
    nodes[..., :dim] = mesh.nodes[..., :dim] @ R.T
    vel = np.zeros_like(nodes)
    vel[..., :dim] = np.cross(np.pad(w, (0, 3 - len(w))) if dim == 2 else w,
                              np.pad(nodes[..., :dim], [(0, 0), (0, 0), (0, 3 - dim)]))[..., :dim]
    return nodes.reshape(-1), vel.reshape(-1)


@pytest.mark.parametrize("variant", SPATIAL)
def test_a_rigid_rotation_is_read_exactly_in_space(variant):
    """beam3243 and beam3333 (frames of r_y, r_z) read a rigid rotation's vector and its angular velocity to
    round-off; cable3d (r_x alone) the part of it that turns the tangent, and no spin about the tangent."""
    mesh = straight_line(ElementType(variant), [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 2, MATERIAL, SECTION)
    rv, w = np.array([0.4, -1.1, 0.7]), np.array([0.3, 2.0, -1.5])
    q, v = _rigid(mesh, Rotation.from_rotvec(rv).as_matrix(), w)
    sensor = node_rotation(mesh, mesh.end_node)
    if variant == "cable3d":  # the smallest rotation taking e_x to R e_x; omega without its part along it
        t = Rotation.from_rotvec(rv).apply([1.0, 0.0, 0.0])
        axis = np.cross([1.0, 0.0, 0.0], t)
        expected = axis / np.linalg.norm(axis) * math.acos(t[0])
        w_expected = w - (w @ t) * t
    else:
        expected, w_expected = rv, w
    np.testing.assert_allclose(sensor(q), expected, atol=1e-12)
    np.testing.assert_allclose(sensor.rate(q, v), w_expected, atol=1e-12)


@pytest.mark.parametrize("variant", PLANAR)
def test_a_rigid_rotation_is_read_exactly_in_the_plane(variant):
    """The angle (principal value) and the angular velocity of a rigid planar rotation; the geometrically exact
    beam reads its theta coordinate (here turned with the rest)."""
    el = ElementType(variant)
    mesh = straight_line(el, [0.0, 0.0], [1.0, 0.0], 2, MATERIAL, SECTION)
    angle, w = 2.2, -0.8
    c, s = math.cos(angle), math.sin(angle)
    q, v = _rigid(mesh, np.array([[c, -s], [s, c]]), np.array([0.0, 0.0, w]))
    if "theta" in el.components:
        k = el.components.index("theta")
        q = q.reshape(mesh.nodes.shape)
        q[..., k] += angle
        v = v.reshape(mesh.nodes.shape)
        v[..., k] = w
        q, v = q.reshape(-1), v.reshape(-1)
    sensor = node_rotation(mesh, 1)
    assert sensor(q)[0] == pytest.approx(angle, abs=1e-13)
    assert sensor.rate(q, v)[0] == pytest.approx(w, abs=1e-13)


def _roll(variant: str, fraction: float) -> dict:
    """A cantilever (L = 1) under the end moment that bends it into `fraction` of a circle: M = 2 pi fraction
    EI / L; the rotation sensor at the tip."""
    E, h = 2e11, 0.01
    EI = E * h * h**3 / 12
    return {"name": "roll", "geometry": {"kind": "line", "start": [0.0, 0.0], "end": [1.0, 0.0]},
            "mesh": {"elements": 16}, "element": {"variant": variant}, "material": {"E": E, "nu": 0.0},
            "section": {"shape": "rectangle", "height": h, "width": h}, "fix": [{"node": 0, "kind": "clamp"}],
            "load": [{"kind": "moment", "node": -1, "value": 2 * math.pi * fraction * EI}],
            "sensor": [{"name": "tip", "node": -1, "quantity": "rotation"}],
            "solver": {"kind": "static", "initial_step": 0.05}}


@pytest.mark.parametrize("variant", ["cable2d", "geb2d"])
def test_the_tip_of_a_beam_under_an_end_moment_turns_by_m_l_over_ei(variant, tmp_path):
    """Pure bending, a quarter circle: the tip turns by M L / EI = pi / 2; results.json and the printed summary
    give it (to 1e-6: the elements reproduce the constant curvature to that)."""
    lines: list[str] = []
    run_scene(Scene.from_dict(_roll(variant, 0.25)), tmp_path, log=lines.append)
    tip = json.loads((tmp_path / "results.json").read_text())["sensors"]["tip"]
    assert tip["quantity"] == "rotation" and tip["components"] == ["angle"]
    assert tip["value"][0] == pytest.approx(math.pi / 2, abs=1e-6)
    assert any(re.search(r"tip: rotation \(node 16, angle\) = \[1\.5707", line) for line in lines), lines


def test_a_spinning_cable_turns_through_whole_turns_in_the_time_series(tmp_path):
    """scenes/free_flight.toml (3 rad/s for 2 s, 6 rad: past pi): the middle node's angle in timeseries.csv
    is continued through the turn, w t to the elastic vibration's 1e-3 rad, and the angular velocity 3 rad/s;
    results.json has the continued angle at 2 s."""
    data = tomllib.loads(Path("scenes/free_flight.toml").read_text())
    data["sensor"] = [{"name": "spin", "node": 2, "quantity": "rotation"}]
    data["output"] = {"plot": False, "vtu_every": 0}
    run_scene(Scene.from_dict(copy.deepcopy(data)), tmp_path, log=lambda *a: None)
    with open(tmp_path / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    angle, omega = np.array([float(r["spin.angle"]) for r in rows]), np.array([float(r["spin.omega"]) for r in rows])
    assert np.max(np.abs(angle - 3.0 * t)) < 1e-3 and np.max(np.abs(omega - 3.0)) < 1e-2
    spin = json.loads((tmp_path / "results.json").read_text())["sensors"]["spin"]
    assert spin["value"][0] == pytest.approx(6.0, abs=1e-3) and spin["velocity"][0] == pytest.approx(3.0, abs=1e-2)


@pytest.mark.parametrize("sensor, why", [
    ({"name": "s", "node": 1, "quantity": "angle"},
     r"\[sensor\[0\]\.quantity\] must be one of 'vector', 'rotation', 'section', 'strain' or 'stress', got 'angle'"),
    ({"name": "s", "node": 1, "quantity": "rotation", "vector": "r_x"},
     r"\[sensor\[0\]\.vector\] a rotation sensor reads the node's frame"),
])
def test_bad_rotation_sensors_name_the_key(sensor, why):
    data = _roll("cable2d", 0.25)
    data["sensor"] = [sensor]
    with pytest.raises(SceneError, match=why):
        Scene.from_dict(data)


def test_every_line_variant_has_a_rotation():
    """Each line variant's nodes carry a gradient or an angle to read (ancfgen.model.rotation.rotation_kind)."""
    from ancfgen.model.rotation import rotation_kind

    kinds = {v: rotation_kind(variant_info(v))[0] for v in PLANAR + SPATIAL + ["cable2d_shear", "geb2d_quadratic"]}
    assert kinds["geb2d"] == "angle" and kinds["cable3d"] == "tangent" and kinds["beam3333"] == "frame"
    assert kinds["beam2d_linear"] == "slope" and kinds["cable2d"] == "slope"
