"""Plots of spatial line meshes: shape.png and modes.png on 3D axes at true scale, the deformed curve and the
nodes where the solution puts them; planar plots stay 2D; mode titles with their frequency (and a label)."""

from __future__ import annotations

import dataclasses
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D

from ancfgen.post.modes import mode_title
from ancfgen.scene import Scene
from ancfgen.study.run import run_scene

SCENES = Path(__file__).resolve().parents[1] / "scenes"
QUIET = {"log": lambda *a, **k: None}
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def figures(monkeypatch):
    """Every figure saved during the test, by file name (the plots close them after saving)."""
    saved: dict[str, Figure] = {}
    real = Figure.savefig

    def keep(fig, path, *args, **kwargs):
        saved[Path(path).name] = fig
        return real(fig, path, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    return saved


def _lines(ax) -> dict[str, np.ndarray]:
    """The (n, 3) data of each labelled 3D line of ``ax``."""
    return {line.get_label(): np.array(line.get_data_3d()).T for line in ax.get_lines()}


def test_spatial_shape_is_drawn_in_3d_at_the_solution(tmp_path, figures):
    """cantilever_3d (tip deflected about 1.89 m in z): 3D axes, the nodes at the solution's nodal positions,
    the deformed curve through them (its z is the solution's z), the reference dashed, equal scales."""
    model, result, out = run_scene(Scene.from_toml(SCENES / "cantilever_3d.toml"), tmp_path, **QUIET)
    assert result.converged
    assert (out / "shape.png").read_bytes().startswith(PNG)
    ax = figures["shape.png"].axes[0]
    assert isinstance(ax, Axes3D)
    lines = _lines(ax)
    mesh = model.mesh
    nodes = result.e[: mesh.n_dof].reshape(mesh.nodes.shape)[:, mesh.element.node_vectors.index("r")]
    np.testing.assert_allclose(lines["nodes"], nodes, rtol=0, atol=1e-15)
    curve = lines["deformed"]
    per = (len(curve) - 1) // mesh.n_elements
    np.testing.assert_allclose(curve[::per, 2], nodes[:, 2], atol=1e-14)
    assert nodes[-1, 2] - mesh.nodes[-1, 0, 2] < -1.8  # the deflection the 2D plot hid
    np.testing.assert_allclose(lines["reference"][::per], mesh.nodes[:, 0], atol=1e-14)
    assert [line.get_linestyle() for line in ax.get_lines()[:2]] == ["--", "-"]
    ranges = np.ptp(np.concatenate([curve, lines["reference"]]), axis=0)
    aspect = ax.get_box_aspect()
    np.testing.assert_allclose(aspect / aspect.max(), ranges / ranges.max(), rtol=5e-3)


def test_planar_shape_stays_2d(tmp_path, figures):
    run_scene(Scene.from_toml(SCENES / "cantilever.toml"), tmp_path, **QUIET)
    assert not isinstance(figures["shape.png"].axes[0], Axes3D)


def test_spatial_modes_are_3d_and_titled(tmp_path, figures):
    """The planar eigen scene turned spatial (cable3d along x): every mode on 3D axes, titled with its number,
    the frequency and the class that results.json reports."""
    data = tomllib.loads((SCENES / "cantilever_modes.toml").read_text())
    g = data["geometry"]
    g["start"], g["end"] = [*g["start"], 0.0], [*g["end"], 0.0]
    data["element"] = {"variant": "cable3d"}
    data["fix"] = [{"node": 0, "coordinates": ["r", "r_x"]}]
    data.pop("load", None)
    scene = Scene.from_dict(data)
    scene = dataclasses.replace(scene, solver=dataclasses.replace(scene.solver, modes=4))
    _, result, out = run_scene(scene, tmp_path, **QUIET)
    assert result.converged and (out / "modes.png").read_bytes().startswith(PNG)
    axes = [ax for ax in figures["modes.png"].axes if ax.get_title()]
    assert len(axes) == 4 and all(isinstance(ax, Axes3D) for ax in axes)
    f = result.modes.frequencies
    classes = json.loads((out / "results.json").read_text())["classification"]
    assert [ax.get_title() for ax in axes] == [f"mode {j + 1}: {f[j]:.6g} Hz, {classes[j]['label']}"
                                               for j in range(4)]
    # the square section bends alike in x-y and x-z: the modes 1 and 2 are a pair
    assert f[1] == pytest.approx(f[0], rel=1e-8)


def test_mode_title_takes_a_label():
    assert mode_title(2, 12.3456789) == "mode 3: 12.3457 Hz"
    assert mode_title(0, 1.0, "bending (x-z)") == "mode 1: 1 Hz, bending (x-z)"
