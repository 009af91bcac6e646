"""Scenes: the TOML file and the Python API agree; every impossible value is a clear error naming its key."""

from __future__ import annotations

import copy
import csv
import dataclasses
import json
import math
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import ancfgen.study.run
from ancfgen.cli import main
from ancfgen.model.initial import rigid_velocity
from ancfgen.scene import DynamicAnalysis, Fix, Force, Line, Scene, SceneError, Sensor
from ancfgen.scene.build import Model
from ancfgen.study.models import cowper
from ancfgen.study.run import run_scene

SCENES = Path(__file__).resolve().parent.parent / "scenes"
BASE = tomllib.loads((SCENES / "cantilever.toml").read_text())
PENDULUM = tomllib.loads((SCENES / "pendulum.toml").read_text())
SPIN = tomllib.loads((SCENES / "spin_up_cable2d.toml").read_text())
MODES = tomllib.loads((SCENES / "cantilever_modes.toml").read_text())
QUIET = {"log": lambda *a, **k: None}


def _with(path: str, value, base=BASE):
    """A copy of a scene (default: the cantilever) with one key replaced (path like 'material.E' or
    'fix.0.node')."""
    data = copy.deepcopy(base)
    *parents, last = path.split(".")
    node = data
    for p in parents:
        node = node[int(p)] if p.isdigit() else node[p]
    if value is _DELETE:
        del node[int(last) if last.isdigit() else last]
    else:
        node[int(last) if last.isdigit() else last] = value
    return data


_DELETE = object()


@pytest.mark.parametrize("path, value, key, words", [
    ("geometry.end", [0.0, 0.0], "[geometry]", "zero length"),
    ("geometry.start", [0.0], "[geometry.start]", "expected 2 or 3 components, got 1"),
    ("material.E", 0.0, "[material.E]", "> 0"),
    ("material.E", -2e11, "[material.E]", "> 0"),
    ("material.nu", 0.5, "[material.nu]", "(-1.0, 0.5)"),
    ("material.nu", -1.0, "[material.nu]", "(-1.0, 0.5)"),
    ("material.rho", -1.0, "[material.rho]", ">= 0"),
    ("material.E", _DELETE, "[material.E]", "missing"),
    ("material.G", 1.0, "[material]", "unknown key"),
    ("material.law", "svk", "[material.law]", "cable2d has no continuum strain measure"),
    ("material.law", 3, "[material.law]", "string"),
    ("section.height", 0.0, "[section.height]", "> 0"),
    ("section.shape", "hexagon", "[section.shape]", "rectangle"),
    ("mesh.elements", 0, "[mesh.elements]", ">= 1"),
    ("mesh.elements", 2.5, "[mesh.elements]", "integer"),
    ("element.variant", "beam9999", "[element.variant]", "unknown variant"),
    ("element.options", {"axial_strain": "log"}, "[element.options.axial_strain]", "not one of"),
    ("element.options", {"strain": "biot"}, "[element.options.strain]", "unknown option"),
    ("element.quadrature", {"axial": 0}, "[element.quadrature.axial]", "integer"),
    ("element.quadrature", {"shear": 3}, "[element.quadrature.shear]", "unknown term"),
    ("fix.0.node", 33, "[fix[0].node]", "out of range"),
    ("fix.0.node", -34, "[fix[0].node]", "out of range"),
    ("fix.0.coordinates", ["r_y"], "[fix[0].coordinates]", "not a nodal vector"),
    ("fix.0.coordinates", ["r.z"], "[fix[0].coordinates]", "component"),
    ("load.0.node", 40, "[load[0].node]", "out of range"),
    ("load.0.value", [1.0, 2.0, 3.0], "[load[0].value]", "2 components"),
    ("load.0.kind", "traction", "[load[0].kind]", "force"),
    ("sensor.0.vector", "r_xx", "[sensor[0].vector]", "not a nodal vector"),
    ("sensor.1.name", "tip", "[sensor[1].name]", "duplicate"),
    ("solver.initial_step", 0.0, "[solver]", "initial_step"),
    ("solver.max_iterations", 0, "[solver]", "max_iterations"),
    ("solver.kind", "quasi_static", "[solver.kind]", "'static', 'dynamic' or 'eigen'"),
    ("joint", [{"kind": "pin", "node": 0}], "[joint]", "dynamic and eigen"),
    ("geometry.kind", "spline", "[geometry.kind]", "line"),
])
def test_impossible_values_name_their_key(path, value, key, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(_with(path, value), source="cantilever.toml")
    message = str(err.value)
    assert message.startswith("cantilever.toml: "), message
    assert key in message and words in message, message


def test_unknown_top_level_key_and_bad_toml(tmp_path):
    with pytest.raises(SceneError, match=r"\[scene\] unknown key\(s\) \['meshes'\]"):
        Scene.from_dict(_with("meshes", 3))
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[geometry\n")
    with pytest.raises(SceneError, match="not valid TOML"):
        Scene.from_toml(bad)
    with pytest.raises(SceneError, match="no such scene file"):
        Scene.from_toml(tmp_path / "missing.toml")


def test_cli_reports_a_bad_scene_and_exits_2(tmp_path, capsys):
    path = tmp_path / "s.toml"
    text = (SCENES / "cantilever.toml").read_text().replace("E = 2.07e11", "E = -1.0")
    path.write_text(text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "[material.E] must be > 0" in err and str(path) in err
    assert not (tmp_path / "out").exists()


def test_python_api_equals_toml_scene(tmp_path):
    from_file = Scene.from_toml(SCENES / "cantilever.toml")
    built = Scene(
        name="cantilever", geometry=Line((0.0, 0.0), (2.0, 0.0)), elements=32,
        element=from_file.element, material=from_file.material, section=from_file.section,
        fixes=(Fix(0, ("r", "r_x.y")),), loads=(Force(-1, (0.0, -1293750.0)),),
        sensors=(Sensor("tip", -1), Sensor("tip_slope", -1, "r_x")), solver=from_file.solver)
    built.validate()
    a, b = Model.from_scene(from_file), Model.from_scene(built)
    np.testing.assert_array_equal(a.assembly.fixed, b.assembly.fixed)
    np.testing.assert_array_equal(a.loads.constant, b.loads.constant)
    ra, rb = a.solve(), b.solve()
    np.testing.assert_array_equal(ra.e, rb.e)


def test_run_writes_results_folder(tmp_path):
    scene = Scene.from_toml(SCENES / "cantilever.toml")
    _, _, out = run_scene(scene, tmp_path / "res", log=lambda *a, **k: None)
    data = json.loads((out / "results.json").read_text())
    assert data["solver"]["converged"] is True
    tip = data["sensors"]["tip"]
    np.testing.assert_allclose(tip["displacement"], [-0.508537304326, -1.207239854550], atol=1e-7)
    values = np.array(data["coordinates"]["values"])
    assert values.shape == (33, 2, 2) and np.all(np.isfinite(values))
    assert data["strain_energy"] > 0
    png = (out / "shape.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_timoshenko_scene_matches_the_closed_form(tmp_path):
    """scenes/cantilever_timoshenko.toml (cable2d_shear, Cowper's k_s from the section by default) against
    P L^3/(3 E I) + P L/(k_s G A); an explicit shear_factor = 1 gives the k_s = 1 value."""
    E, nu, H, T, P = 2.0e11, 0.3, 0.2, 0.05, 1000.0
    I, A, G = T * H**3 / 12, H * T, E / (2 * (1 + nu))
    for k, section in ((cowper(nu), {}), (1.0, {"shear_factor": 1.0})):
        scene = Scene.from_toml(SCENES / "cantilever_timoshenko.toml")
        if section:
            scene = dataclasses.replace(scene, section=dataclasses.replace(scene.section, **section))
        _, _, out = run_scene(scene, tmp_path / f"k{k:.3f}", **QUIET)
        tip = json.loads((out / "results.json").read_text())["sensors"]["tip"]["displacement"]
        assert -tip[1] == pytest.approx(P / (3 * E * I) + P / (k * G * A), rel=1e-9)


def quick(scene: Scene, steps: int = 40, **output) -> Scene:
    """A dynamic scene cut to its first ``steps`` steps (the example scenes run for seconds; the tests that
    they run need only a few steps): t_end replaced, everything else as in the file."""
    if scene.kind != "dynamic":
        return scene
    s = scene.solver
    return dataclasses.replace(scene, solver=dataclasses.replace(s, t_end=min(s.t_end, steps * s.h)),
                               output=dataclasses.replace(scene.output, **output))


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENES.glob("*.toml")))
def test_every_example_scene_runs(name, tmp_path):
    scene = quick(Scene.from_toml(SCENES / f"{name}.toml"))
    _, result, out = run_scene(scene, tmp_path, **QUIET)
    assert result.converged, result.message
    data = json.loads((out / "results.json").read_text())
    assert data["analysis"] == scene.kind and data["solver"]["converged"] is True
    pngs = {"static": ["shape.png"], "dynamic": ["shape.png", "trajectory.png", "energy.png"],
            "eigen": ["modes.png"]}[scene.kind]
    for png in pngs:
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png


# ---- dynamic and eigen scenes -------------------------------------------------------------------------
@pytest.mark.parametrize("base, path, value, key, words", [
    (PENDULUM, "joint.0.node", 17, "[joint[0].node]", "out of range"),
    (PENDULUM, "joint.0.node", -18, "[joint[0].node]", "out of range"),
    (PENDULUM, "joint.0.to_node", 40, "[joint[0].to_node]", "out of range"),
    (PENDULUM, "joint.0.to_node", 0, "[joint[0].to_node]", "itself"),
    (PENDULUM, "joint.0.at", [0.0, 0.0, 0.0], "[joint[0].at]", "2 components"),
    (PENDULUM, "joint.0.kind", "weld", "[joint[0].kind]", "'pin', 'clamp'"),
    (PENDULUM, "joint.0.kind", _DELETE, "[joint[0].kind]", "missing"),
    (PENDULUM, "joint.0.angle", 3.0, "[joint[0]]", "unknown key"),
    (PENDULUM, "joint", [{"kind": "pin", "node": 0, "to_node": 3, "at": [0.0, 0.0]}], "[joint[0]]",
     "not both"),
    (PENDULUM, "joint", [{"kind": "transverse_fibres"}], "[joint[0].kind]", "r_y"),
    (PENDULUM, "joint", [{"kind": "prescribe", "node": -1, "component": "z"}], "[joint[0].component]", "'x'"),
    (PENDULUM, "joint", [{"kind": "prescribe", "node": -1, "vector": "r_y", "component": "x"}],
     "[joint[0].vector]", "not a nodal vector"),
    (PENDULUM, "joint", [{"kind": "prescribe", "node": -1}], "[joint[0].component]", "missing"),
    (PENDULUM, "solver.h", 0.0, "[solver.h]", "> 0"),
    (PENDULUM, "solver.h", -1e-3, "[solver.h]", "> 0"),
    (PENDULUM, "solver.h", 3.0, "[solver.h]", "<= t_end"),
    (PENDULUM, "solver.h", "small", "[solver.h]", "number"),
    (PENDULUM, "solver.h", _DELETE, "[solver.h]", "missing"),
    (PENDULUM, "solver.t_end", _DELETE, "[solver.t_end]", "missing"),
    (PENDULUM, "solver.t_end", 0.0, "[solver.t_end]", "> 0"),
    (PENDULUM, "solver.rho_inf", 1.5, "[solver.rho_inf]", "[0, 1]"),
    (PENDULUM, "solver.rho_inf", -0.1, "[solver.rho_inf]", "[0, 1]"),
    (PENDULUM, "solver.scheme", "rk4", "[solver.scheme]", "one of"),
    (PENDULUM, "solver.newton", "quasi", "[solver.newton]", "one of"),
    (PENDULUM, "solver.max_iterations", 0, "[solver.max_iterations]", ">= 1"),
    (PENDULUM, "solver.max_iterations", 2.5, "[solver.max_iterations]", "integer"),
    (PENDULUM, "solver.output_every", 0, "[solver.output_every]", ">= 1"),
    (PENDULUM, "solver.h_min", 0.1, "[solver.h_min]", "<= h"),
    (PENDULUM, "solver.tol_increment", 0.0, "[solver.tol_increment]", "> 0"),
    (PENDULUM, "solver.rayleigh_mass", -1.0, "[solver.rayleigh_mass]", ">= 0"),
    (PENDULUM, "solver.compiled", 1, "[solver.compiled]", "true or false"),
    (PENDULUM, "solver.initial_step", 0.1, "[solver]", "unknown key"),
    (PENDULUM, "material.rho", 0.0, "[material.rho]", "needs a mass"),
    (PENDULUM, "output", {"vtu_every": -1}, "[output.vtu_every]", ">= 0"),
    (PENDULUM, "initial", {"velocity": [1.0, 0.0, 0.0]}, "[initial.velocity]", "2 components"),
    (PENDULUM, "initial", {"spin": 1.0}, "[initial]", "unknown key"),
    (PENDULUM, "initial", {"angular_velocity": "fast"}, "[initial.angular_velocity]", "number"),
    (SPIN, "joint.0.angle", {"kind": "bang_bang"}, "[joint[0].angle.kind]", "unknown profile"),
    (SPIN, "joint.0.angle", {"kind": "spin_up", "omega_s": 6.0}, "[joint[0].angle.T_s]", "missing"),
    (SPIN, "joint.0.angle", {"kind": "spin_up", "omega_s": 6.0, "T_s": 0.0}, "[joint[0].angle.T_s]", "> 0"),
    (SPIN, "joint.0.angle", {"kind": "constant_rate", "omega": 1.0, "phase": 0.0}, "[joint[0].angle]",
     "unknown key"),
    (SPIN, "joint.0.angle", _DELETE, "[joint[0].angle]", "missing"),
    (MODES, "solver.modes", 0, "[solver.modes]", ">= 1"),
    (MODES, "solver.about", "buckled", "[solver.about]", "'reference' or 'static'"),
    (MODES, "initial", {"angular_velocity": 1.0}, "[initial]", "dynamic"),
    (MODES, "output", {"vtu_every": 1}, "[output.vtu_every]", "dynamic"),
])
def test_dynamic_and_eigen_keys_name_their_key(base, path, value, key, words):
    with pytest.raises(SceneError) as err:
        Scene.from_dict(_with(path, value, base), source="scene.toml")
    message = str(err.value)
    assert message.startswith("scene.toml: "), message
    assert key in message and words in message, message


@pytest.mark.parametrize("base, path, value, key, words", [
    # a clamp where the pin already holds the position: redundant with the joint before it
    (PENDULUM, "joint", [{"kind": "pin", "node": 0}, {"kind": "clamp", "node": 0}], "[joint[1]]",
     "redundant"),
    (BASE | {"solver": {"kind": "eigen"}}, "joint", [{"kind": "pin", "node": 0}], "[joint[0]]",
     "only on fixed coordinates"),
    (PENDULUM, "joint.0.at", [0.0, 0.1], "[joint[0]]", "violates this joint"),
    (PENDULUM, "joint", [{"kind": "prescribe", "node": -1, "component": "y", "value": 0.5}], "[joint[0]]",
     "violates this joint"),
    (PENDULUM, "initial", {"velocity": [1.0, 0.0]}, "[initial]", "does not fit joint[0]"),
    (SPIN, "joint.0.angle", {"kind": "constant_rate", "omega": 2.0}, "[initial]", "does not fit joint[0]"),
    (PENDULUM | {"fix": [{"node": 0, "coordinates": ["r_x"]}]}, "joint", [], "[initial]", "held by [[fix]]"),
])
def test_impossible_joints_and_initial_motions_name_their_key(base, path, value, key, words):
    data = _with(path, value, base)
    if key == "[initial]" and "fix" in data:
        data["initial"] = {"angular_velocity": 1.0}
    with pytest.raises(SceneError) as err:
        Model.from_scene(Scene.from_dict(data, source="scene.toml"))
    message = str(err.value)
    assert message.startswith("scene.toml: "), message
    assert key in message and words in message, message


def test_cli_exits_2_on_a_redundant_joint_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text((SCENES / "pendulum.toml").read_text() + '\n[[joint]]\nkind = "clamp"\nnode = 0\n')
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "[joint[1]] redundant constraints" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def _rows(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], float)


def test_dynamic_run_writes_time_series_paraview_and_plots(tmp_path):
    """The pendulum for 0.2 s: rows every 10 steps and at the end, documented columns, energies that balance,
    a ParaView collection of VTU polylines, results.json and the PNGs."""
    scene = quick(Scene.from_toml(SCENES / "pendulum.toml"), steps=205, vtu_every=5)
    _, result, out = run_scene(scene, tmp_path, **QUIET)
    assert result.converged and result.steps == 205
    header, rows = _rows(out / "timeseries.csv")
    assert header == ["step", "t", "h", "iterations", "tip.x", "tip.y", "tip.vx", "tip.vy", "middle.x",
                      "middle.y", "middle.vx", "middle.vy", "E_kin", "E_strain", "V_gravity", "W_loads",
                      "W_joints", "W_damping", "D_plastic", "E_total", "violation"]
    col = {name: rows[:, i] for i, name in enumerate(header)}
    np.testing.assert_array_equal(col["step"], [*range(0, 201, 10), 205])  # every 10 steps, and the last
    np.testing.assert_allclose(col["t"], col["step"] * 1e-3, rtol=1e-9)
    np.testing.assert_allclose(col["h"][1:], 1e-3, rtol=1e-9)
    assert col["h"][0] == 0 and np.all(col["iterations"][1:] >= 1)
    np.testing.assert_allclose(col["tip.x"][0], 1.0) and np.testing.assert_allclose(col["tip.vy"][0], 0.0)
    assert col["tip.vy"][-1] < -1.0  # falling
    # energy: gravity's work turns into kinetic and strain energy; the pin does no work
    assert col["E_kin"][-1] > 0.1 and col["V_gravity"][-1] < -0.1
    assert np.abs(col["E_total"]).max() < 1e-5 * col["E_kin"][-1]
    assert np.abs(col["W_joints"]).max() < 1e-12 and np.all(col["W_loads"] == 0)
    assert col["violation"].max() <= 1e-10
    data = json.loads((out / "results.json").read_text())
    np.testing.assert_allclose(data["sensors"]["tip"]["value"], [col["tip.x"][-1], col["tip.y"][-1]])
    np.testing.assert_allclose(data["sensors"]["tip"]["velocity"], [col["tip.vx"][-1], col["tip.vy"][-1]])
    assert data["t"] == pytest.approx(0.205) and data["files"]["rows"] == len(rows)
    assert data["joints"][0]["rows"] == ["pin node 0[0]", "pin node 0[1]"]
    # ParaView: the .pvd lists every 5th row and the last state, each a polyline with its point data
    frames = ET.parse(out / "timeseries.pvd").getroot().findall("./Collection/DataSet")
    times = [float(f.get("timestep")) for f in frames]
    np.testing.assert_allclose(times, [*col["t"][::5], col["t"][-1]])
    assert data["files"]["frames"] == len(frames)
    piece = ET.parse(out / frames[-1].get("file")).getroot().find("./UnstructuredGrid/Piece")
    n = int(piece.get("NumberOfPoints"))
    assert n == 16 * 12 + 1 and piece.get("NumberOfCells") == "1"
    points = np.array(piece.find("./Points/DataArray").text.split(), float).reshape(n, 3)
    np.testing.assert_allclose(points[-1, :2], [col["tip.x"][-1], col["tip.y"][-1]], atol=1e-9)
    arrays = {a.get("Name"): np.array(a.text.split(), float).reshape(n, 3)
              for a in piece.findall("./PointData/DataArray")}
    np.testing.assert_allclose(arrays["displacement"][-1, :2], [col["tip.x"][-1] - 1.0, col["tip.y"][-1]],
                               atol=1e-9)
    np.testing.assert_allclose(arrays["velocity"][-1, :2], [col["tip.vx"][-1], col["tip.vy"][-1]], atol=1e-9)
    assert piece.find("./Cells/DataArray[@Name='types']").text.strip() == "4"  # VTK_POLY_LINE
    for png in ("shape.png", "trajectory.png", "energy.png"):
        assert len((out / png).read_bytes()) > 10_000


def test_interrupted_run_keeps_what_it_computed(tmp_path, monkeypatch):
    """Ctrl-C after 57 steps: the rows written so far are on disk, the last state is added, the .pvd is
    valid, and the interrupt reaches the caller."""
    real = ancfgen.study.run.integrate

    def interrupted(*args, record, **kwargs):
        def hook(state, info):
            record(state, info)
            if state.t > 0.057 - 1e-9:
                raise KeyboardInterrupt

        return real(*args, record=hook, **kwargs)

    monkeypatch.setattr(ancfgen.study.run, "integrate", interrupted)
    scene = quick(Scene.from_toml(SCENES / "pendulum.toml"), steps=500, vtu_every=2)
    with pytest.raises(KeyboardInterrupt):
        run_scene(scene, tmp_path, **QUIET)
    _, rows = _rows(tmp_path / "timeseries.csv")
    np.testing.assert_array_equal(rows[:, 0], [*range(0, 51, 10), 57])
    frames = ET.parse(tmp_path / "timeseries.pvd").getroot().findall("./Collection/DataSet")
    assert float(frames[-1].get("timestep")) == pytest.approx(0.057)
    assert all((tmp_path / f.get("file")).exists() for f in frames)


def test_initial_rigid_motion(tmp_path):
    """[initial]: a free, spinning and translating cable (no joints, no gravity) starts with the rigid
    velocity field, and keeps its energy; the library helper reproduces tests/test_dynamics.spinning_state."""
    from tests.test_dynamics import _mesh, spinning_state

    m = _mesh(4)
    np.testing.assert_array_equal(rigid_velocity(m, 3.0, (0.5, 0.0), (0.3, -0.2)), spinning_state(m))
    data = _with("joint", _DELETE, PENDULUM)
    del data["load"]
    data["initial"] = {"angular_velocity": 3.0, "center": [0.5, 0.0], "velocity": [0.3, -0.2]}
    scene = Scene.from_dict(data)
    assert isinstance(scene.solver, DynamicAnalysis)
    _, result, out = run_scene(quick(scene, steps=100, plot=False, vtu_every=0), tmp_path, **QUIET)
    assert result.converged
    header, rows = _rows(out / "timeseries.csv")
    col = {name: rows[:, i] for i, name in enumerate(header)}
    np.testing.assert_allclose([col["tip.vx"][0], col["tip.vy"][0]], [0.3, -0.2 + 3.0 * 0.5])
    np.testing.assert_allclose([col["middle.vx"][0], col["middle.vy"][0]], [0.3, -0.2])
    np.testing.assert_allclose(col["E_kin"][0], 0.5 * 7850e-4 * (0.3**2 + 0.2**2 + 9.0 / 12), rtol=1e-12)
    assert np.abs(col["E_total"] - col["E_total"][0]).max() < 1e-5 * col["E_kin"][0]


def test_eigen_scene_against_euler_bernoulli_and_with_joints(tmp_path):
    """cantilever_modes: the four lowest bending frequencies of Euler-Bernoulli (to 1e-3 here;
    tests/test_eigen.py holds the tight checks), and the same modes when the root is a [[joint]] clamp
    instead of [[fix]]."""
    _, result, out = run_scene(Scene.from_toml(SCENES / "cantilever_modes.toml"), tmp_path / "fix", **QUIET)
    assert result.converged
    data = json.loads((out / "results.json").read_text())
    E, rho, L, h = 2.07e11, 7850.0, 1.0, 0.01
    for f, beta in zip(data["frequencies"], (1.875104069, 4.694091133, 7.854757438, 10.995540735)):
        assert f == pytest.approx(beta**2 / (2 * math.pi * L**2) * math.sqrt(E * h**2 / 12 / rho), rel=1e-3)
    assert np.array(data["shapes"]["values"]).shape == (6, 17, 2, 2)
    assert data["spread"] == pytest.approx(data["omega_max"] / (2 * math.pi * data["frequencies"][0]))
    joint = _with("fix", _DELETE, MODES) | {"joint": [{"kind": "clamp", "node": 0}]}
    _, with_joint, out = run_scene(Scene.from_dict(joint), tmp_path / "joint", **QUIET)
    assert with_joint.converged
    np.testing.assert_allclose(with_joint.modes.frequencies, result.modes.frequencies, rtol=1e-9)
    assert json.loads((out / "results.json").read_text())["dofs"]["constraints"] == 4


def test_eigen_about_the_static_state(tmp_path):
    """about = "static": a cantilever pulled along its axis is stiffer in bending than the unloaded one."""
    pulled = _with("load", [{"kind": "force", "node": -1, "value": [2e4, 0.0]}], MODES)
    pulled["solver"]["about"] = "static"
    _, result, out = run_scene(Scene.from_dict(pulled), tmp_path, **QUIET)
    assert result.converged and result.static.converged
    _, reference, _ = run_scene(Scene.from_toml(SCENES / "cantilever_modes.toml"), tmp_path / "ref", **QUIET)
    assert np.all(result.modes.frequencies[:4] > reference.modes.frequencies[:4] * 1.001)
    assert "static" in json.loads((out / "results.json").read_text())


def test_prescribed_motion_and_constant_rate_hub(tmp_path):
    """A prescribe joint with a harmonic motion moves its coordinate as told; a hub turning at a constant
    rate, started with the matching [initial] rotation, carries the beam round at that rate."""
    data = _with("joint", [{"kind": "pin", "node": 0},
                           {"kind": "prescribe", "node": -1, "component": "y",
                            "motion": {"kind": "harmonic", "amplitude": 0.01, "frequency": 2.0}}], PENDULUM)
    del data["load"]
    _, result, out = run_scene(quick(Scene.from_dict(data), steps=60, plot=False), tmp_path / "a", **QUIET)
    assert result.converged
    header, rows = _rows(out / "timeseries.csv")
    col = {name: rows[:, i] for i, name in enumerate(header)}
    np.testing.assert_allclose(col["tip.y"], 0.01 * (1 - np.cos(4 * np.pi * col["t"])), atol=1e-12)
    assert col["W_joints"][-1] > 0  # the prescribed motion puts energy in
    data = _with("joint.0.angle", {"kind": "constant_rate", "omega": 2.0}, SPIN)
    data["initial"] = {"angular_velocity": 2.0, "center": [0.0, 0.0]}
    _, result, out = run_scene(quick(Scene.from_dict(data), steps=50, plot=False), tmp_path / "b", **QUIET)
    assert result.converged
    header, rows = _rows(out / "timeseries.csv")
    col = {name: rows[:, i] for i, name in enumerate(header)}
    np.testing.assert_allclose(np.arctan2(col["tip.y"], col["tip.x"]), 2.0 * col["t"], atol=1e-4)


def test_rayleigh_damping_work_closes_the_energy_balance(tmp_path):
    """With Rayleigh damping the mechanical energy falls, and W_damping accounts for it: E_total stays put."""
    data = copy.deepcopy(PENDULUM)
    data["solver"] |= {"rayleigh_mass": 2.0, "rayleigh_stiffness": 1e-3, "output_every": 5}
    _, result, out = run_scene(quick(Scene.from_dict(data), steps=200, plot=False, vtu_every=0), tmp_path, **QUIET)
    assert result.converged
    header, rows = _rows(out / "timeseries.csv")
    col = {name: rows[:, i] for i, name in enumerate(header)}
    assert col["W_damping"][-1] < -0.01 * col["E_kin"][-1]
    assert np.all(np.diff(col["W_damping"]) <= 0)
    assert np.abs(col["E_total"]).max() < 1e-3 * abs(col["W_damping"][-1])


def test_transverse_fibres_and_pin_to_node_in_a_scene(tmp_path):
    """beam2d_full on the spinning hub with |r_y| = 1 at every node; a closed ring (a full-circle arc whose
    last node is pinned to its first, which is pinned to the ground) falling under gravity: both run, and
    their constraints hold."""
    data = _with("joint", [*SPIN["joint"], {"kind": "transverse_fibres"}],
                 tomllib.loads((SCENES / "spin_up_beam2d_full.toml").read_text()))
    _, result, out = run_scene(quick(Scene.from_dict(data), steps=30, plot=False), tmp_path / "a", **QUIET)
    assert result.converged
    results = json.loads((out / "results.json").read_text())
    assert results["dofs"]["constraints"] == 4 + 9 and results["max_violation"] <= 1e-9
    r_y = np.array(results["coordinates"]["values"])[:, 2]
    np.testing.assert_allclose(np.linalg.norm(r_y, axis=1), 1.0, atol=1e-9)
    ring = _with("geometry", {"kind": "arc", "center": [0.0, -0.2], "radius": 0.2, "start_angle": 90.0,
                              "end_angle": 450.0}, PENDULUM)
    ring["joint"] = [{"kind": "pin", "node": 0}, {"kind": "pin", "node": -1, "to_node": 0}]
    _, result, out = run_scene(quick(Scene.from_dict(ring), steps=50, plot=False), tmp_path / "b", **QUIET)
    assert result.converged
    values = np.array(json.loads((out / "results.json").read_text())["coordinates"]["values"])
    np.testing.assert_allclose(values[-1, 0], values[0, 0], atol=1e-10)  # the ring stays closed
    assert values[8, 0, 1] < -0.4 - 1e-4  # and sags under gravity


def test_spatial_line_geometry_is_checked_against_the_element():
    with pytest.raises(SceneError, match=r"\[geometry.start\] cable2d is 2D"):
        Scene.from_dict(_with("geometry.start", [0.0, 0.0, 0.0]) | {"geometry": {
            "kind": "line", "start": [0.0, 0.0, 0.0], "end": [2.0, 0.0, 0.0]}})
    with pytest.raises(SceneError, match=r"\[geometry.start\] expected 2 or 3 components"):
        Scene.from_dict(_with("geometry.start", [0.0, 0.0, 0.0, 0.0]))
    data = tomllib.loads((SCENES / "cantilever_3d.toml").read_text())
    data["load"] = [{"kind": "moment", "node": -1, "value": 1.0}]
    with pytest.raises(SceneError, match=r"\[load\[0\].value\] cable3d is spatial: a moment is a vector"):
        Scene.from_dict(data)


def test_the_material_law_is_chosen_in_the_scene(tmp_path):
    """[material] law pairs the variant with a law: the element is built with it, results.json records it, and a
    law the variant does not pair with names the key and the laws it does."""
    data = tomllib.loads((Path(__file__).parents[1] / "scenes" / "cantilever_3d.toml").read_text())
    data["element"] = {"variant": "beam3243"}
    data["material"]["nu"] = 0.3
    data["section"] = {"shape": "rectangle", "height": 0.02, "width": 0.03}
    data["fix"] = [{"node": 0, "coordinates": ["r", "r_y", "r_z"]}]
    for law in ("svk", "diagonal"):
        scene = Scene.from_dict(_with("material.law", law, data), source="s.toml")
        assert Model.from_scene(scene).element.law == law
    with pytest.raises(SceneError, match=r"s.toml: \[material.law\] 'rubber' is not one of \['svk', 'diagonal', 'j2', "
                                         r"'j2_thesis', 'mooney_rivlin', 'neo_hookean', 'timoshenko'\]"):
        Scene.from_dict(_with("material.law", "rubber", data), source="s.toml")
