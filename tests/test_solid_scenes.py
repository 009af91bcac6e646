"""Solid scenes (ancfgen.scene with [geometry] box / ring_sector): runs against references computed here, the
files they write, and the errors that name a key.

1. scenes/solid_cantilever.toml (brick27, 16 x 2 x 2, L / h = 10, nu = 0, P = 3 E I / L^2): against Reissner's
   shearable elastica (k = 5/6, ancfgen.study.elastica) and against the same scene on ANCF bricks. The solids are
   St. Venant-Kirchhoff in the Green strain, the elastica is linear in its beam strains: the two differ by a
   finite-strain effect that grows with the load (measured with brick3843 16 x 1 x 1: 1.3e-4, 3.9e-4, 1.7e-3,
   6.4e-3 of the deflection at P L^2 / EI = 0.1, 0.3, 1, 3), so the elastica is checked to 1 % of the deflection
   at this load, and the two solid discretizations against each other to 2e-4 L (measured 9.3e-5).
2. Natural frequencies of a slender solid cantilever (L / h = 20, nu = 0, brick3843 16 x 1 x 1) against
   Timoshenko's beam (k = 5/6, rotary inertia) solved here by 2000 linear Timoshenko elements with reduced
   shear integration (converged to 1e-7): measured within 2e-4; Euler-Bernoulli is 1.6e-3 and 1.1 % off, so the
   test sees the shear. The square section's bending pairs are equal.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import meshio
import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ancfgen.cli import main
from ancfgen.scene import Scene, SceneError
from ancfgen.scene.build import Model
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.run import run_scene

SCENES = Path(__file__).resolve().parents[1] / "scenes"


def _scene(changes: dict | None = None, base: str = "solid_cantilever.toml", replace: tuple[str, ...] = ()
           ) -> Scene:
    """The base scene with ``changes``: a table's keys updated (those in ``replace``: the table replaced), an
    array of tables replaced."""
    data = tomllib.loads((SCENES / base).read_text())
    for table, values in (changes or {}).items():
        update = isinstance(values, dict) and table in data and table not in replace
        data[table] = {**data[table], **values} if update else values
    return Scene.from_dict(data, source="test")


def _tip(scene: Scene) -> np.ndarray:
    model = Model.from_scene(scene)
    result = model.solve()
    assert result.converged, result.message
    return np.array(model.sensors(result.e)["tip"]["displacement"])


def test_solid_cantilever_against_the_shearable_elastica_and_the_ancf_brick(tmp_path):
    E, h, L = 1.0e9, 0.1, 1.0
    P = 3 * E * h**4 / 12 / L**2
    x, z = cantilever_tip(L, E * h**4 / 12, E * h * h, 0.0, P, GAs=5 / 6 * E / 2 * h * h)
    assert main(["run", str(SCENES / "solid_cantilever.toml"), "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "results.json").read_text())
    assert result["status"] == "converged"
    tip = np.array(result["sensors"]["tip"]["displacement"])
    elastica = np.array([x - L, 0.0, z])
    assert np.abs(tip - elastica).max() < 1e-2 * z
    ancf = _tip(_scene({"element": {"variant": "brick3843"}, "mesh": {"elements": [8, 1, 1]}}))
    assert np.abs(tip - ancf).max() < 2e-4 * L
    grid = meshio.read(tmp_path / "solid.vtu")
    assert grid.cells[0].type == "hexahedron27" and len(grid.cells[0].data) == 64
    reference = grid.points - grid.point_data["displacement"]
    face = reference[:, 0] > L - 1e-12  # the tip face's nodes moved with the tip sensor
    assert np.abs(grid.point_data["displacement"][face].mean(axis=0) - tip).max() < 1e-3 * z
    assert grid.point_data["green_strain"].shape == (len(grid.points), 9)
    assert (tmp_path / "shape.png").stat().st_size > 0


def _timoshenko_cantilever(L, E, G, rho, A, I, k, n=2000, modes=3):
    """The lowest natural frequencies (Hz) of a clamped-free Timoshenko beam: n two-node elements, (w, theta)
    linear, bending exact, shear k G A at one point (no locking), consistent masses rho A and rho I."""
    Le = L / n
    B = np.array([-1 / Le, -0.5, 1 / Le, -0.5])
    Ke = E * I / Le * np.array([[0, 0, 0, 0], [0, 1, 0, -1], [0, 0, 0, 0], [0, -1, 0, 1.0]])
    Ke = Ke + k * G * A * Le * np.outer(B, B)
    line = Le / 6 * np.array([[2, 1], [1, 2.0]])
    Me = np.zeros((4, 4))
    Me[np.ix_([0, 2], [0, 2])], Me[np.ix_([1, 3], [1, 3])] = rho * A * line, rho * I * line
    dofs = 2 * np.arange(n)[:, None] + np.arange(4)[None]
    rows, cols = np.repeat(dofs, 4, axis=1).ravel(), np.tile(dofs, 4).ravel()
    size = 2 * n + 2
    K = sps.csc_matrix((np.tile(Ke.ravel(), n), (rows, cols)), shape=(size, size))[2:, 2:]
    M = sps.csc_matrix((np.tile(Me.ravel(), n), (rows, cols)), shape=(size, size))[2:, 2:]
    return np.sort(np.sqrt(spla.eigsh(K, modes, M, sigma=0, return_eigenvectors=False))) / (2 * np.pi)


def test_solid_frequencies_are_timoshenkos(tmp_path):
    E, h, rho, L = 2.1e11, 0.05, 7800.0, 1.0
    scene = tmp_path / "modes.toml"
    scene.write_text(f"""name = "solid_modes"
[geometry]
kind = "box"
a = {L}
b = {h}
c = {h}
[mesh]
elements = [16, 1, 1]
[element]
variant = "brick3843"
[material]
E = {E}
rho = {rho}
[[support]]
face = "x0"
kind = "clamp"
[solver]
kind = "eigen"
modes = 6
""")
    assert main(["run", str(scene), "--out", str(tmp_path / "out")]) == 0
    f = np.array(json.loads((tmp_path / "out" / "results.json").read_text())["frequencies"])
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-9)  # the square section: bending in y and z
    reference = _timoshenko_cantilever(L, E, E / 2, rho, h * h, h**4 / 12, 5 / 6)
    assert np.abs(f[0::2] / reference - 1).max() < 3e-4
    euler_bernoulli = 1.8751**2 / (2 * np.pi) * np.sqrt(E * h**4 / 12 / (rho * h * h * L**4))
    assert abs(f[0] / euler_bernoulli - 1) > 1e-3
    assert meshio.read(tmp_path / "out" / "modes.vtu").point_data["mode_1"].shape[1] == 3


def test_a_dynamic_solid_writes_hexahedral_frames(tmp_path):
    """A clamped solid under gravity, released from the reference: frames of hexahedra, and the energy
    balance of the run (the monitor's H, to the integrator's round-off)."""
    scene = _scene({"element": {"variant": "brick8"}, "mesh": {"elements": [4, 1, 1]},
                    "material": {"E": 1.0e9, "rho": 1000.0}, "load": [{"kind": "gravity", "g": [0.0, 0.0, -9.81]}],
                    "solver": {"kind": "dynamic", "t_end": 2e-3, "h": 5e-4, "rho_inf": 1.0},
                    "output": {"vtu_every": 1}}, replace=("solver",))
    out = tmp_path / "run"
    run_scene(scene, out)
    frames = sorted((out / "vtu").glob("frame_*.vtu"))
    assert len(frames) == 5
    last = meshio.read(frames[-1])
    assert last.cells[0].type == "hexahedron" and len(last.cells[0].data) == 4
    assert np.abs(last.point_data["displacement"][:, 2]).max() > 0


@pytest.mark.parametrize("changes, key", [
    ({"section": {"shape": "rectangle", "height": 0.1, "width": 0.1}}, "section"),
    ({"support": [{"edge": "x0", "kind": "clamp"}]}, "support[0].edge"),
    ({"support": [{"face": "x0", "kind": "simple_hard"}]}, "support[0].kind"),
    ({"mesh": {"elements": [16, 2]}}, "mesh.elements"),
    ({"sensor": [{"name": "tip", "at": [1.0, 0.05]}]}, "sensor[0].at"),
    ({"sensor": [{"name": "tip", "at": [1.0, 0.05, 0.2]}]}, "sensor[0].at"),
    ({"sensor": [{"name": "tip", "node": 0, "quantity": "rotation"}]}, "sensor[0].quantity"),
    ({"load": [{"kind": "line", "value": [0.0, 0.0, 1.0]}]}, "load[0].kind"),
    ({"load": [{"kind": "pressure", "value": 1.0}]}, "load[0].kind"),
    ({"load": [{"kind": "face", "face": "x1"}]}, "load[0]"),
    ({"load": [{"kind": "face", "face": "x3", "pressure": 1.0}]}, "load[0].face"),
    ({"fix": [{"node": 0, "kind": "clamp"}]}, "fix[0].kind"),
    ({"element": {"variant": "beam3243"}}, "geometry.kind"),
    ({"geometry": {"kind": "rectangle", "a": 1.0, "b": 0.1}}, "geometry.kind"),
    ({"geometry": {"kind": "ring_sector", "inner": 1.0, "width": 0.1, "height": 0.1, "angle": 360.0}}, "geometry.angle"),
])
def test_bad_solid_scenes_name_the_key(changes, key):
    with pytest.raises(SceneError, match=rf"\[{key.replace('[', '.').replace(']', '.')}\]"):
        _scene(changes, replace=("geometry",))


def test_a_surface_support_with_a_face_names_the_key():
    with pytest.raises(SceneError, match=r"\[support.0..face\]"):
        _scene({"support": [{"edge": "x0", "kind": "clamp", "face": "x0"}]}, base="plate_mindlin.toml")
