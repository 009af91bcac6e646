"""Plate and shell scenes (scenes/plate_*.toml, cylinder_pressure.toml) against the references computed here, a
dynamic surface run, sensors at surface points, and every impossible surface value a SceneError naming its key.

References: Navier's series for the simply supported square plate (Timoshenko & Woinowsky-Krieger, Theory of
Plates and Shells, 1959, sec. 30) and its Kirchhoff frequencies omega_mn = pi^2 (m^2 + n^2) / a^2 sqrt(D / (rho h))
(Leissa, NASA SP-160, 1969); the elastica of a cantilever under a dead tip load (ancfgen.study.elastica) for the
strip; the membrane state of a pressurized cylinder with free ends, w = p R^2 / (E t).
"""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from ancfgen.scene import Scene, SceneError
from ancfgen.scene.build import Model
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.run import run_scene

SCENES = Path(__file__).resolve().parent.parent / "scenes"
QUIET = {"log": lambda *a, **k: None}


def _scene(name: str) -> dict:
    return tomllib.loads((SCENES / f"{name}.toml").read_text())


NAVIER, MODES, STRIP, CYLINDER = (_scene(n) for n in ("plate_navier", "plate_modes", "plate_strip",
                                                        "cylinder_pressure"))
CANTILEVER = _scene("cantilever")


def _bending_stiffness(data: dict) -> float:
    E, nu, h = data["material"]["E"], data["material"]["nu"], data["section"]["thickness"]
    return E * h**3 / (12 * (1 - nu**2))


def _navier_centre(q: float, a: float, D: float, terms: int = 400) -> tuple[float, float]:
    """Centre deflection w_c and curvature w_xx there of the simply supported a x a plate under uniform q (odd
    m, n): w = sum a_mn sin(m pi x / a) sin(n pi y / a), a_mn = 16 q / (pi^6 D m n ((m/a)^2 + (n/a)^2)^2)."""
    m = np.arange(1, terms, 2)[:, None]
    n = np.arange(1, terms, 2)[None, :]
    a_mn = 16 * q / (np.pi**6 * D * m * n * ((m / a) ** 2 + (n / a) ** 2) ** 2) * (-1.0) ** ((m + n) // 2 - 1)
    return float(a_mn.sum()), float(-(a_mn * (m * np.pi / a) ** 2).sum())


def _run(data: dict, tmp_path: Path, source: str):
    model, result, out = run_scene(Scene.from_dict(data, source=source), tmp_path / "out", **QUIET)
    assert result.converged, result.message
    return model, json.loads((out / "results.json").read_text()), out


def test_navier_plate_scene(tmp_path):
    """The centre deflection is Navier's to 0.5 % (from above: the non-conforming plate is too flexible), and so
    is the curvature at the centre node written to surface.vtu, to 1 %."""
    model, data, out = _run(NAVIER, tmp_path, "plate_navier.toml")
    w, w_xx = _navier_centre(NAVIER["load"][0]["value"], NAVIER["geometry"]["a"], _bending_stiffness(NAVIER))
    named = re.search(r"w_c = ([0-9.e-]+) m", NAVIER["description"])  # the reference the scene should reproduce
    assert named and float(named.group(1)) == pytest.approx(w, rel=1e-5)
    got = data["sensors"]["centre"]["displacement"][2]
    assert 0 < got / w - 1 < 5e-3, got / w - 1
    meshio = pytest.importorskip("meshio")
    vtu = meshio.read(out / "surface.vtu")
    centre = model.mesh.node_at(0.5, 0.5)
    curvature = vtu.point_data["curvature"].reshape(-1, 3, 3)[centre]
    assert curvature[0, 0] == pytest.approx(w_xx, rel=1e-2) and curvature[1, 1] == pytest.approx(w_xx, rel=1e-2)
    assert abs(curvature[0, 1]) < 1e-6 * abs(w_xx)  # the principal directions at the centre: x and y
    assert (out / "shape.png").stat().st_size > 0


def test_plate_modes_scene(tmp_path):
    """The six lowest frequencies are Kirchhoff's to 1 %, from below; modes.vtu holds each shape's position part
    at the nodes."""
    _, data, out = _run(MODES, tmp_path, "plate_modes.toml")
    D, rho, h, a = (_bending_stiffness(MODES), MODES["material"]["rho"], MODES["section"]["thickness"],
                    MODES["geometry"]["a"])
    f = np.pi * np.array([2.0, 5.0, 5.0, 8.0, 10.0, 10.0]) / (2 * a**2) * math.sqrt(D / (rho * h))
    errors = np.array(data["frequencies"]) / f - 1
    assert np.all(errors < 0) and np.all(errors > -1e-2), errors
    named = re.search(r"f_11 = ([0-9.]+) Hz", MODES["description"])
    assert named and float(named.group(1)) == pytest.approx(f[0], rel=1e-4)
    meshio = pytest.importorskip("meshio")
    vtu = meshio.read(out / "modes.vtu")
    shapes = np.array(data["shapes"]["values"])[:, :, 0]  # (mode, node, component) of r
    for j in range(6):
        np.testing.assert_allclose(vtu.point_data[f"mode_{j + 1}"], shapes[j], rtol=0, atol=1e-9 * abs(shapes).max())
    assert (out / "modes.png").stat().st_size > 0


def test_plate_strip_scene_against_the_elastica(tmp_path):
    """nu = 0: the strip under a dead end line load follows the elastica of E I = E b h^3 / 12, EA = E b h, to
    1e-5 of its length (the tip's position at mid-width; 16 x 2 elements)."""
    _, data, _ = _run(STRIP, tmp_path, "plate_strip.toml")
    E, b, h, L = STRIP["material"]["E"], STRIP["geometry"]["b"], STRIP["section"]["thickness"], STRIP["geometry"]["a"]
    P = STRIP["load"][0]["value"][2] * b
    x, z = cantilever_tip(L, E * b * h**3 / 12, E * b * h, 0.0, P)
    tip = data["sensors"]["tip"]["value"]
    assert f"({x / L:.4f}, {z / L:.4f}) L" in (SCENES / "plate_strip.toml").read_text()  # its comment says so
    assert abs(tip[0] - x) < 1e-5 * L and abs(tip[2] - z) < 1e-5 * L and abs(tip[1] - b / 2) < 1e-12, (tip, x, z)


def test_pressurized_cylinder_scene(tmp_path):
    """The radius grows by p R^2 / (E t) to 1e-3; the membrane strain at every node of surface.vtu is the hoop
    strain p R / (E t) around and -nu times it along the axis, to 1e-3 of the hoop strain."""
    _, data, out = _run(CYLINDER, tmp_path, "cylinder_pressure.toml")
    E, nu, t = CYLINDER["material"]["E"], CYLINDER["material"]["nu"], CYLINDER["section"]["thickness"]
    R, p = CYLINDER["geometry"]["radius"], CYLINDER["load"][0]["value"]
    w, hoop = p * R**2 / (E * t), p * R / (E * t)
    u = np.array(data["sensors"]["middle"]["displacement"])
    radial = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)  # the sensor is at 45 degrees
    assert np.dot(u, radial) == pytest.approx(w, rel=1e-3)
    meshio = pytest.importorskip("meshio")
    vtu = meshio.read(out / "surface.vtu")
    points = vtu.points
    phi = np.arctan2(points[:, 1], points[:, 0])
    around = np.stack([-np.sin(phi), np.cos(phi), 0 * phi], axis=1)
    E_m = vtu.point_data["membrane_strain"].reshape(-1, 3, 3)
    np.testing.assert_allclose(np.einsum("ni,nij,nj->n", around, E_m, around), hoop, rtol=0, atol=1e-3 * hoop)
    np.testing.assert_allclose(E_m[:, 2, 2], -nu * hoop, rtol=0, atol=1e-3 * hoop)


def test_dynamic_surface_scene(tmp_path):
    """A plate under a sudden pressure, a few steps: the time series' sensor at the centre, the VTU frames of
    quadrilaterals and the final state in results.json agree; the total energy is kept (rho_inf = 1)."""
    data = copy.deepcopy(NAVIER)
    data["mesh"]["elements"] = [4, 4]
    data["solver"] = {"kind": "dynamic", "t_end": 2e-3, "h": 2.5e-4, "rho_inf": 1.0}
    data["output"] = {"vtu_every": 2}
    model, res, out = _run(data, tmp_path, "dynamic.toml")
    frames = ET.parse(out / "timeseries.pvd").getroot().findall(".//DataSet")
    assert len(frames) == res["files"]["frames"] and len(frames) >= 4
    meshio = pytest.importorskip("meshio")
    last = meshio.read(out / frames[-1].get("file"))
    final = np.array(res["coordinates"]["values"])[:, 0]
    velocity = np.array(res["velocities"]["values"])[:, 0]
    np.testing.assert_allclose(last.points, final, rtol=0, atol=1e-10)  # VTU: 10 significant digits
    np.testing.assert_array_equal(last.cells_dict["quad"], model.mesh.connectivity)
    np.testing.assert_allclose(last.point_data["velocity"], velocity, rtol=0, atol=1e-9 * np.abs(velocity).max())
    centre = model.mesh.node_at(0.5, 0.5)  # a node: the sensor at its (u, v) reads its nodal vector
    np.testing.assert_allclose(res["sensors"]["centre"]["value"], final[centre], rtol=0, atol=1e-14)
    rows = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    columns = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert rows[-1, columns.index("centre.z")] == pytest.approx(final[centre, 2], abs=1e-14)
    energy = rows[:, columns.index("E_total")]
    assert np.abs(energy - energy[0]).max() < 1e-6 * rows[:, columns.index("E_kin")].max()
    assert (out / "shape.png").stat().st_size > 0 and (out / "trajectory.png").stat().st_size > 0


def test_sensors_at_surface_points_interpolate_the_reference():
    """On the reference the sensors read the interpolated surface: a flat rectangle's (u, v, 0) and r_x = (1, 0,
    0) anywhere (the basis reproduces linear fields), a cylinder's point on the circle to 5e-6 of the radius
    (cubic Hermite arcs of 11.25 degrees)."""
    data = copy.deepcopy(NAVIER)
    data["mesh"]["elements"] = [3, 5]
    data["sensor"] = [{"name": "p", "at": [0.3, 0.71]}, {"name": "t", "at": [0.3, 0.71], "vector": "r_x"},
                      {"name": "edge", "at": [1.0, 1.0], "vector": "r_y"}]
    model = Model.from_scene(Scene.from_dict(data))
    read = model.sensors(model.e_ref)
    np.testing.assert_allclose(read["p"]["value"], [0.3, 0.71, 0.0], atol=1e-14)
    np.testing.assert_allclose(read["t"]["value"], [1.0, 0.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(read["edge"]["value"], [0.0, 1.0, 0.0], atol=1e-14)
    data = copy.deepcopy(CYLINDER)
    data["mesh"]["elements"] = [8, 1]
    data["sensor"] = [{"name": "q", "at": [0.1, 0.3]}]
    model = Model.from_scene(Scene.from_dict(data))
    x, y, z = model.sensors(model.e_ref)["q"]["value"]
    assert math.hypot(x, y) == pytest.approx(1.0, abs=5e-6) and math.atan2(y, x) == pytest.approx(0.1, abs=5e-6)
    assert z == pytest.approx(0.3, abs=1e-14)


def test_a_force_at_a_surface_point_acts_on_the_nearest_node():
    data = copy.deepcopy(NAVIER)
    data["mesh"]["elements"] = [4, 4]
    data["load"] = [{"kind": "force", "at": [0.49, 0.76], "value": [0.0, 0.0, 2.0]}]
    model = Model.from_scene(Scene.from_dict(data))
    node = model.mesh.node_at(0.5, 0.75)
    assert np.flatnonzero(model.loads.constant).tolist() == [model.mesh.dof(node, "r", 2)]


def test_edge_load_and_pressure_sum_to_their_resultants():
    """The consistent loads of a line load along a cylinder's straight edge and of a pressure along a fixed
    direction add up (on the positions' coordinates) to q times the edge's length and p times the area."""
    data = copy.deepcopy(CYLINDER)
    data["load"] = [{"kind": "edge", "edge": "x1", "value": [1.0, 2.0, 3.0]}]
    model = Model.from_scene(Scene.from_dict(data))
    position = model.loads.constant.reshape(model.mesh.nodes.shape)[:, 0]
    np.testing.assert_allclose(position.sum(axis=0), [1.0, 2.0, 3.0], rtol=1e-12)  # length 1
    data["load"] = [{"kind": "pressure", "value": 2.0, "direction": [0.0, 0.0, 1.0]}]
    model = Model.from_scene(Scene.from_dict(data))
    position = model.loads.constant.reshape(model.mesh.nodes.shape)[:, 0]
    area = math.pi / 2  # radius 1, 90 degrees, length 1; the interpolated surface's is 2e-6 less (8 elements)
    np.testing.assert_allclose(position.sum(axis=0), [0.0, 0.0, 2.0 * area], rtol=1e-5, atol=1e-12)


def _with(base: dict, path: str, value) -> dict:
    data = copy.deepcopy(base)
    *parents, last = path.split(".")
    node = data
    for p in parents:
        node = node[int(p)] if p.isdigit() else node[p]
    node[int(last) if last.isdigit() else last] = value
    return data


FULL_CYLINDER = _with(_with(CYLINDER, "geometry.angle", 360.0), "support", [])
ANNULUS = _with(_with(NAVIER, "geometry", {"kind": "annulus", "inner": 0.5, "outer": 1.0}), "support", [])


@pytest.mark.parametrize("base, path, value, key, words", [
    (NAVIER, "geometry.a", 0.0, "[geometry.a]", "> 0"),
    (NAVIER, "geometry.b", -1.0, "[geometry.b]", "> 0"),
    (CYLINDER, "geometry.radius", -1.0, "[geometry.radius]", "> 0"),
    (CYLINDER, "geometry.angle", 400.0, "[geometry.angle]", "(0, 360]"),
    (NAVIER, "section.thickness", 0.0, "[section.thickness]", "> 0"),
    (NAVIER, "section", {"shape": "rectangle", "height": 0.01, "width": 0.1}, "[section.shape]",
     "plate3433 is a surface element"),
    (CANTILEVER, "section", {"thickness": 0.01}, "[section.thickness]", "cable2d is a beam"),
    (CANTILEVER, "section", {"height": 0.01}, "[section.shape]", "missing value"),
    (NAVIER, "geometry", {"kind": "line", "start": [0.0, 0.0, 0.0], "end": [1.0, 0.0, 0.0]}, "[geometry.kind]",
     "'rectangle', 'annulus', 'cylinder' or 'sphere'"),
    (CANTILEVER, "geometry", {"kind": "rectangle", "a": 1.0, "b": 1.0}, "[geometry.kind]", "'line' or 'arc'"),
    (ANNULUS, "geometry.outer", 0.5, "[geometry.outer]", "must be > inner = 0.5"),
    (_with(ANNULUS, "geometry.angle", 180.0), "geometry.slit", True, "[geometry.slit]", "a sector of 180.0"),
    (_with(NAVIER, "geometry", {"kind": "sphere", "radius": 1.0, "angle": 90.0, "polar_hole": 18.0}),
     "geometry.end", 10.0, "[geometry.end]", "must be > polar_hole = 18.0"),
    (NAVIER, "geometry.axes", [[1, 0, 0], [0, 1, 0], [0, 1, 1]], "[geometry.axes]", "orthonormal"),
    (NAVIER, "geometry.axes", [[0, 1, 0], [1, 0, 0], [0, 0, 1]], "[geometry.axes]", "right-handed"),
    (NAVIER, "geometry.axes", [[1, 0, 0], [0, 1, 0]], "[geometry.axes]", "3 lists of 3 finite numbers"),
    (NAVIER, "mesh.elements", 8, "[mesh.elements]", "[n_x, n_y]"),
    (NAVIER, "mesh.elements", [8], "[mesh.elements]", "two integers"),
    (NAVIER, "mesh.elements", [8, 0], "[mesh.elements]", ">= 1"),
    (NAVIER, "mesh.elements", [8, 2.5], "[mesh.elements]", "two integers"),
    (NAVIER, "mesh.elements", [1, 2, 3], "[mesh.elements]", "along x and y, [n_x, n_y]"),
    (CANTILEVER, "mesh.elements", [8, 2], "[mesh.elements]", "cable2d is a beam"),
    (_with(FULL_CYLINDER, "mesh.elements", [2, 2]), "load", [], "[mesh.elements]", "n_x >= 3"),
    (FULL_CYLINDER, "support", [{"edge": "x0", "kind": "clamp"}], "[support[0].edge]",
     "closed in x (angle = 360 degrees): it has no edge 'x0'"),
    (FULL_CYLINDER, "load", [{"kind": "edge", "edge": "x1", "value": [0.0, 0.0, 1.0]}], "[load[0].edge]",
     "no edge 'x1'"),
    (NAVIER, "support.0.edge", "z0", "[support[0].edge]", "'x0', 'x1', 'y0' or 'y1'"),
    (NAVIER, "support.0.kind", "pinned", "[support[0].kind]", "'clamp'"),
    (CANTILEVER, "support", [{"edge": "x0", "kind": "clamp"}], "[support]", "cable2d is a beam"),
    (CANTILEVER, "load", [{"kind": "pressure", "value": 1.0}], "[load[0].kind]", "surface elements"),
    (NAVIER, "load.0.direction", [0.0, 0.0], "[load[0].direction]", "3 components"),
    (NAVIER, "load", [{"kind": "force", "at": [0.5, 1.5], "value": [0.0, 0.0, 1.0]}], "[load[0].at]",
     "outside the surface"),
    (NAVIER, "load", [{"kind": "force", "at": [0.5, 0.5], "node": 3, "value": [0.0, 0.0, 1.0]}], "[load[0]]",
     "either node or at"),
    (NAVIER, "load", [{"kind": "force", "value": [0.0, 0.0, 1.0]}], "[load[0].node]", "missing value"),
    (NAVIER, "sensor", [{"name": "s"}], "[sensor[0].node]", "missing value"),
    (NAVIER, "sensor.0.at", [-0.1, 0.5], "[sensor[0].at]", "outside the surface"),
    (NAVIER, "sensor.0.node", 4, "[sensor[0]]", "not node and at"),
    (CANTILEVER, "sensor.0", {"name": "tip", "at": [0.5, 0.0]}, "[sensor[0].at]", "cable2d is a beam"),
    (NAVIER, "element.specialize", ["quadrature"], "[element.specialize]", "not for surface elements"),
])
def test_impossible_surface_values_name_their_key(base, path, value, key, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(_with(base, path, value), source="plate.toml")
    message = str(err.value)
    assert message.startswith("plate.toml: ") and key in message and words in message, message


def test_a_componentwise_support_off_the_axes_names_it():
    """symmetry holds components along global axes: on the meridian of a sphere at 60 degrees (its plane's normal
    is no axis) it is refused when the model is built, naming the support."""
    data = _with(NAVIER, "geometry", {"kind": "sphere", "radius": 1.0, "angle": 60.0, "polar_hole": 18.0})
    data = _with(data, "support", [{"edge": "x1", "kind": "symmetry"}])
    with pytest.raises(SceneError, match=r"plate.toml: \[support\[0\]\] surface support: .* not along a global axis"):
        Model.from_scene(Scene.from_dict(data, source="plate.toml"))
