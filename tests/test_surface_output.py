"""Surface output (ancfgen.post.surfaces): the strains written at the nodes are the variants' own -- integrated
with the element's quadrature they give its strain energy -- and surface.vtu read back (meshio, and VTK's own
reader) holds the model's points, quadrilaterals and values.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.model import surface
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material
from ancfgen.post.surfaces import CORNERS, nodal_strains, strains, surface_grid, vtu_arrays
from ancfgen.post.timeseries import write_vtu
from ancfgen.scene import Scene
from ancfgen.scene.build import Model

E, NU = 2.0e5, 0.3
MU, LAMBDA = E / (2 * (1 + NU)), E * NU / ((1 + NU) * (1 - 2 * NU))
SCENES = Path(__file__).resolve().parent.parent / "scenes"


def _deformed(variant: str, geometry, n_x: int = 3, n_y: int = 2, T: float = 0.05, amplitude: float = 0.02):
    mesh = surface.surface_mesh(ElementType(variant), geometry, n_x, n_y, T, Material(E, NU, 1.0))
    rng = np.random.default_rng(7)
    return mesh, mesh.e_ref + amplitude * rng.standard_normal(mesh.n_dof)


def _trace(A):
    return np.einsum("...ii->...", A)


def _svk(Eg, lam):
    """mu E:E + lambda / 2 tr(E)^2."""
    return MU * np.einsum("...ij,...ij->...", Eg, Eg) + lam / 2 * _trace(Eg) ** 2


GEOMETRIES = {"rectangle": lambda: surface.rectangle(1.2, 0.7),
              "cylinder": lambda: surface.cylinder(1.0, np.pi / 2, 0.8),
              "sphere": lambda: surface.sphere(1.0, np.pi / 2, 0.4, 1.2)}


@pytest.mark.parametrize("kind", sorted(GEOMETRIES))
def test_kirchhoff_love_strains_give_the_element_energy(kind):
    """plate3433: sum_p w_p L W |rbar_x x rbar_y| Psi_ps(E_m - z T kappa) over its 4 x 4 x 2 points, with the plane
    stress St. Venant-Kirchhoff Psi_ps = mu E:E + lambda* / 2 tr(E)^2, lambda* = 2 mu lambda / (lambda + 2 mu), is
    the assembled strain energy at a random deformed state."""
    mesh, e = _deformed("plate3433", GEOMETRIES[kind]())
    el = mesh.element
    term = el.terms[0]
    values = strains(mesh, e, term.points * [1.0, 1.0, 0.0])
    z = term.points[:, 2] * mesh.params[:, [el.params.index("T")]]  # (n_el, n_points)
    E_z = values["membrane_strain"] - z[..., None, None] * values["curvature"]
    lam_ps = 2 * MU * LAMBDA / (LAMBDA + 2 * MU)
    rx, ry = (mesh.interpolate(mesh.e_ref, term.points * [1.0, 1.0, 0.0], m) for m in ((1, 0, 0), (0, 1, 0)))
    area = np.linalg.norm(np.cross(rx, ry), axis=-1)
    LWT = np.prod(mesh.params[:, [el.params.index(k) for k in ("L", "W", "T")]], axis=1)
    W = np.einsum("p,e,ep,ep->", term.weights, LWT, area, _svk(E_z, lam_ps))
    reference = Assembly(mesh, np.zeros(mesh.n_dof, bool)).strain_energy(e)
    assert W == pytest.approx(reference, rel=1e-11)


@pytest.mark.parametrize("kind", sorted(GEOMETRIES))
def test_green_strain_gives_the_element_energy(kind):
    """plate3443: sum_p w_p L W T det(drbar/dx) Psi(E) over its 4 x 4 x 3 points is its strain energy."""
    mesh, e = _deformed("plate3443", GEOMETRIES[kind]())
    el = mesh.element
    term = el.terms[0]
    Eg = strains(mesh, e, term.points)["green_strain"]
    G0 = np.stack([mesh.interpolate(mesh.e_ref, term.points, m) for m in ((1, 0, 0), (0, 1, 0), (0, 0, 1))], -1)
    LWT = np.prod(mesh.params[:, [el.params.index(k) for k in ("L", "W", "T")]], axis=1)
    W = np.einsum("p,e,ep,ep->", term.weights, LWT, np.linalg.det(G0), _svk(Eg, LAMBDA))
    reference = Assembly(mesh, np.zeros(mesh.n_dof, bool)).strain_energy(e)
    assert W == pytest.approx(reference, rel=1e-11)


def test_nodal_strains_agree_between_elements_where_they_should():
    """At a node the membrane strain (plate3433) and the Green strain of the mid-surface (plate3443) depend on
    the node's vectors alone: every element sharing the node gives the same value, so the average is each."""
    for variant, name in (("plate3433", "membrane_strain"), ("plate3443", "green_strain")):
        mesh, e = _deformed(variant, GEOMETRIES["cylinder"]())
        corners = strains(mesh, e, CORNERS)[name]  # (n_el, 4, 3, 3)
        nodal = nodal_strains(mesh, e)[name]
        np.testing.assert_allclose(corners, nodal[mesh.connectivity], rtol=0, atol=1e-12 * np.abs(nodal).max())


def test_surface_grid_passes_through_the_nodes():
    mesh, e = _deformed("plate3433", GEOMETRIES["sphere"](), n_x=3, n_y=2)
    grid = surface_grid(mesh, e, per_element=4)
    positions = e.reshape(mesh.nodes.shape)[:, 0]
    np.testing.assert_allclose(grid[::4, ::4], positions[mesh.grid], rtol=0, atol=1e-14)


def _navier_model(elements):
    data = tomllib.loads((SCENES / "plate_navier.toml").read_text())
    data["mesh"]["elements"] = elements
    return Model.from_scene(Scene.from_dict(data))


def test_surface_vtu_reads_back(tmp_path):
    """meshio (and VTK's reader, where installed) read the points, the VTK_QUAD cells and every array as the
    model has them."""
    meshio = pytest.importorskip("meshio")
    model = _navier_model([3, 2])
    rng = np.random.default_rng(3)
    q = model.e_ref + 1e-3 * rng.standard_normal(model.assembly.n_dof)
    v = rng.standard_normal(model.assembly.n_dof)
    points, quads, data = vtu_arrays(model, q, v)
    path = tmp_path / "surface.vtu"
    write_vtu(path, points, data, quads)
    m = meshio.read(path)  # 10 significant digits
    np.testing.assert_allclose(m.points, q.reshape(model.mesh.nodes.shape)[:, 0], rtol=1e-9, atol=1e-14)
    np.testing.assert_array_equal(m.cells_dict["quad"], model.mesh.connectivity)
    assert sorted(m.point_data) == ["curvature", "displacement", "membrane_strain", "velocity"]
    np.testing.assert_allclose(m.point_data["displacement"], (q - model.e_ref).reshape(model.mesh.nodes.shape)[:, 0],
                               rtol=1e-9, atol=1e-16)
    np.testing.assert_allclose(m.point_data["velocity"], v.reshape(model.mesh.nodes.shape)[:, 0], rtol=1e-9)
    strain = nodal_strains(model.mesh, q)
    for name in ("membrane_strain", "curvature"):
        np.testing.assert_allclose(m.point_data[name].reshape(-1, 3, 3), strain[name], rtol=1e-9,
                                   atol=1e-9 * np.abs(strain[name]).max())
    vtk = pytest.importorskip("vtk")
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfCells() == model.mesh.n_elements
    assert {grid.GetCellType(k) for k in range(grid.GetNumberOfCells())} == {vtk.VTK_QUAD}
    assert [grid.GetCell(0).GetPointId(i) for i in range(4)] == model.mesh.connectivity[0].tolist()
    curvature = grid.GetPointData().GetArray("curvature")
    assert curvature.GetNumberOfComponents() == 9
    np.testing.assert_allclose(curvature.GetTuple(5), strain["curvature"][5].ravel(), rtol=1e-9,
                               atol=1e-9 * np.abs(strain["curvature"]).max())


def test_the_beams_polyline_is_unchanged(tmp_path):
    """write_vtu without quadrilaterals still writes one polyline (VTK_POLY_LINE) through the points."""
    meshio = pytest.importorskip("meshio")
    points = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]])
    write_vtu(tmp_path / "line.vtu", points, {"displacement": 2 * points})
    m = meshio.read(tmp_path / "line.vtu")
    np.testing.assert_allclose(m.points[:, :2], points)
    np.testing.assert_allclose(m.point_data["displacement"][:, :2], 2 * points)
