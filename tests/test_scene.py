"""Scenes: the TOML file and the Python API agree; every impossible value is a clear error naming its key."""

from __future__ import annotations

import copy
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.cli import main
from ancfgen.run import Model, run_scene
from ancfgen.scene import Fix, Force, Line, Scene, SceneError, Sensor

SCENES = Path(__file__).resolve().parent.parent / "scenes"
BASE = tomllib.loads((SCENES / "cantilever.toml").read_text())


def _with(path: str, value):
    """A copy of the cantilever scene with one key replaced (path like 'material.E' or 'fix.0.node')."""
    data = copy.deepcopy(BASE)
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
    ("geometry.start", [0.0], "[geometry.start]", "2 components"),
    ("material.E", 0.0, "[material.E]", "> 0"),
    ("material.E", -2e11, "[material.E]", "> 0"),
    ("material.nu", 0.5, "[material.nu]", "(-1.0, 0.5)"),
    ("material.nu", -1.0, "[material.nu]", "(-1.0, 0.5)"),
    ("material.rho", -1.0, "[material.rho]", ">= 0"),
    ("material.E", _DELETE, "[material.E]", "missing"),
    ("material.G", 1.0, "[material]", "unknown key"),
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
    ("load.0.kind", "pressure", "[load[0].kind]", "force"),
    ("sensor.0.vector", "r_xx", "[sensor[0].vector]", "not a nodal vector"),
    ("sensor.1.name", "tip", "[sensor[1].name]", "duplicate"),
    ("solver.initial_step", 0.0, "[solver]", "initial_step"),
    ("solver.max_iterations", 0, "[solver]", "max_iterations"),
    ("solver.kind", "dynamic", "[solver.kind]", "static"),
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


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENES.glob("*.toml")))
def test_every_example_scene_runs(name, tmp_path):
    scene = Scene.from_toml(SCENES / f"{name}.toml")
    _, result, _ = run_scene(scene, tmp_path, log=lambda *a, **k: None)
    assert result.converged, result.message
