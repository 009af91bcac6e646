"""Spatial arcs and helices as line geometry: nodes on the exact curve, arc-length elements, a stress-free
reference, the Frenet frame, bad values named; a helical spring's axial stiffness against the close-coiled
spring formula; the spatial [initial] rigid motion."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.initial import rigid_velocity
from ancfgen.model.mesh import Material, Section, circular_arc, helix
from ancfgen.scene import Scene, SceneError
from ancfgen.scene.build import Model

SCENES = Path(__file__).resolve().parents[1] / "scenes"
STEEL = Material(2.0e11, 0.0, 7850.0)
WIRE = Section("circle", diameter=0.005)
TILT = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, -0.8], [0.0, 0.8, 0.6]])  # columns: local x, y, z
VARIANTS = ["cable3d", "beam3243", "beam3333"]


def _element(variant: str) -> ElementType:
    return ElementType(variant, section="rectangle" if variant == "cable3d" else "circle")


def _rod_length(mesh, e, samples: int = 200) -> float:
    """The length of the interpolated centre line at e (a dense polyline along every element)."""
    from ancfgen.post.plots import centre_line

    pts = centre_line(SimpleNamespace(element=mesh.element, mesh=mesh), e, samples)  # type: ignore[arg-type]
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


@pytest.mark.parametrize("variant", VARIANTS)
def test_helix_nodes_frame_length_and_stress_free_reference(variant):
    R, p, turns, n_el, c = 0.05, 0.03, 2.5, 40, np.array([0.1, -0.2, 0.3])
    el = _element(variant)
    m = helix(el, c, R, p, turns, n_el, STEEL, WIRE, axes=TILT)
    vec = el.node_vectors
    r = m.nodes[:, vec.index("r")]
    local = (r - c) @ TILT  # back to the helix's own axes
    np.testing.assert_allclose(np.hypot(local[:, 0], local[:, 1]), R, rtol=1e-13)
    phi = np.unwrap(np.arctan2(local[:, 1], local[:, 0]))
    np.testing.assert_allclose(local[:, 2], p * phi / (2 * np.pi), atol=1e-14)
    np.testing.assert_allclose(phi[[0, -1]], [0.0, 2 * np.pi * turns], atol=1e-12)
    length = turns * math.hypot(2 * math.pi * R, p)
    np.testing.assert_allclose(m.params[:, el.params.index("L")].sum(), length, rtol=1e-13)
    assert _rod_length(m, m.e_ref) == pytest.approx(length, rel=1e-4)  # the interpolated curve's length too
    # the frame: r_x = dr/ds (central difference of the exact map), r_y towards the axis, r_z = r_x x r_y
    a = p / (2 * np.pi)
    speed = math.hypot(R, a)
    t = np.stack([-R * np.sin(phi), R * np.cos(phi), a + 0 * phi], axis=1) / speed @ TILT.T
    n = -np.stack([np.cos(phi), np.sin(phi), 0 * phi], axis=1) @ TILT.T
    if "r_x" in vec:
        np.testing.assert_allclose(m.nodes[:, vec.index("r_x")], t, atol=1e-14)
    if "r_y" in vec:
        np.testing.assert_allclose(m.nodes[:, vec.index("r_y")], n, atol=1e-14)
        np.testing.assert_allclose(m.nodes[:, vec.index("r_z")], np.cross(t, n), atol=1e-14)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    Q, K, W = asm.internal(m.e_ref, energy=True)
    scale = abs(K).max() * length
    assert np.abs(Q).max() < 1e-13 * scale and abs(W) < 1e-13 * scale * length


@pytest.mark.parametrize("variant", VARIANTS)
def test_arc_in_a_tilted_plane(variant):
    c, R, a0, a1 = np.array([0.3, 0.1, -0.2]), 0.7, 0.2, 2.9
    el = _element(variant)
    m = circular_arc(el, c, R, a0, a1, 12, STEEL, WIRE, axes=TILT)
    r = m.nodes[:, el.node_vectors.index("r")]
    np.testing.assert_allclose((r - c) @ TILT[:, 2], 0.0, atol=1e-15)  # in the plane
    np.testing.assert_allclose(np.linalg.norm(r - c, axis=1), R, rtol=1e-14)
    local = (r - c) @ TILT
    np.testing.assert_allclose(np.arctan2(local[:, 1], local[:, 0]), np.linspace(a0, a1, len(r)), atol=1e-13)
    if "r_z" in el.node_vectors:
        np.testing.assert_allclose(m.nodes[:, el.node_vectors.index("r_z")], TILT[:, 2] + 0 * r, atol=1e-15)
    assert _rod_length(m, m.e_ref) == pytest.approx(R * (a1 - a0), rel=1e-4)
    Q, K, _ = Assembly(m, np.zeros(m.n_dof, bool)).internal(m.e_ref)
    assert np.abs(Q).max() < 1e-13 * abs(K).max() * R


def _spring_stiffness(variant: str, per_turn: int, D: float, d: float, n: float, pitch: float) -> float:
    """P / delta of a helical spring clamped at its first end and loaded by P along the axis (linear, at the
    reference): the load acts at the axis point level with the free end, carried to the wire end as its force
    P e_z and couple M = (axis point - end) x P e_z; the couple as forces on r_y, r_z (F_a = M' x r_a, with
    M' = M - (M.t) t / 2 so that sum F_a . (theta x r_a) = M . theta). delta = f.u / P (Clapeyron)."""
    el = _element(variant)
    m = helix(el, np.zeros(3), D / 2, pitch, n, int(per_turn * n), STEEL, Section("circle", diameter=d))
    nv = el.node_vectors
    fixed = np.zeros(m.n_dof, bool)
    fixed[: len(nv) * 3] = True
    asm = Assembly(m, fixed)
    _, K, _ = asm.internal(m.e_ref)
    k, P = m.end_node, 1.0
    r_end, ry, rz = (m.nodes[k, nv.index(v)] for v in ("r", "r_y", "r_z"))
    t = np.cross(ry, rz)
    M = np.cross(np.array([0.0, 0.0, r_end[2]]) - r_end, [0.0, 0.0, P])
    M = M - 0.5 * (M @ t) * t
    f = np.zeros(m.n_dof)
    f[m.dof(k, "r", 2)] = P
    for name, ra in (("r_y", ry), ("r_z", rz)):
        f[[m.dof(k, name, i) for i in range(3)]] += np.cross(M, ra)
    u = np.zeros(m.n_dof)
    u[~fixed] = sla.spsolve(K.tocsc(), f[~fixed])
    return P / (f @ u / P)


@pytest.mark.parametrize("variant, per_turn", [("beam3333", 16), ("beam3243", 128)])
def test_helical_spring_against_the_close_coiled_formula(variant, per_turn):
    """k = G d^4 / (8 D^3 n) (close-coiled: torsion only). With nu = 0 (G J = E I for a circle, and no
    Poisson locking of the continuum beams) the open-coiled energy of a pitch angle alpha, U = P^2 R^2 L
    (cos^2 alpha / GJ + sin^2 alpha / EI) / 2 with L = 2 pi R n / cos alpha, gives k_open = k cos alpha
    exactly: the formula's pitch-angle error is 1 - cos alpha (3.2e-3 here). Neither formula holds the
    wire's shear and curvature, of order (d / D)^2 = 2.5e-3 relative (the direct shear alone d^2 / (2 k_s D^2)):
    the tolerances are these sizes. beam3333 is converged at 16 elements per turn (to 1e-4); beam3243, whose
    2-node element converges slowly on the curved coil (2.8 % stiff at 8 per turn), at 128."""
    D, d, n, pitch = 0.1, 0.005, 3.0, 0.025
    G = STEEL.E / (2 * (1 + STEEL.nu))
    k_close = G * d**4 / (8 * D**3 * n)
    alpha = math.atan(pitch / (math.pi * D))
    k = _spring_stiffness(variant, per_turn, D, d, n, pitch)
    assert abs(k / (k_close * math.cos(alpha)) - 1) < (d / D) ** 2
    assert abs(k / k_close - 1) < (1 - math.cos(alpha)) + (d / D) ** 2
    if variant == "beam3333":
        assert _spring_stiffness(variant, 2 * per_turn, D, d, n, pitch) == pytest.approx(k, rel=1e-4)


def _scene(**changes) -> dict:
    data = tomllib.loads((SCENES / "spin_3d.toml").read_text())
    for table, values in changes.items():
        data[table] = copy.deepcopy(values)
    return data


def test_spatial_initial_rigid_motion_is_omega_cross_r_minus_c():
    """spin_3d: the initial velocities of the nodal vectors are v + omega x (r - c) for r and omega x r_x for
    the slopes (computed here), and a rigid motion has no strain: the forces at the reference are zero."""
    scene = Scene.from_dict(_scene(initial={"angular_velocity": [0.3, -1.2, 2.5], "center": [0.1, 0.2, -0.4],
                                            "velocity": [0.5, 0.0, -0.2]}))
    model = Model.from_scene(scene)
    m = model.mesh
    w, c, v = np.array([0.3, -1.2, 2.5]), np.array([0.1, 0.2, -0.4]), np.array([0.5, 0.0, -0.2])
    v0 = model.v0[: m.n_dof].reshape(m.nodes.shape)
    r, rx = m.nodes[:, 0], m.nodes[:, 1]
    expected_r = v + np.array([[w[1] * a[2] - w[2] * a[1], w[2] * a[0] - w[0] * a[2], w[0] * a[1] - w[1] * a[0]]
                               for a in r - c])
    np.testing.assert_allclose(v0[:, 0], expected_r, atol=1e-15)
    np.testing.assert_allclose(v0[:, 1], np.cross(w, rx), atol=1e-15)
    # defaults of the scene's dimension: the origin, no translation, no rotation
    np.testing.assert_allclose(rigid_velocity(m, w), np.cross(w, m.nodes).reshape(-1), atol=1e-15)
    assert not rigid_velocity(m).any()


@pytest.mark.parametrize("initial, key, words", [
    ({"angular_velocity": 2.0}, "initial.angular_velocity", "is spatial: ω is a vector"),
    ({"angular_velocity": [1.0, 2.0]}, "initial.angular_velocity", "is spatial: ω is a vector"),
    ({"center": [1.0, 2.0]}, "initial.center", "expected 3 components, got 2"),
    ({"velocity": [1.0, 2.0, 3.0, 4.0]}, "initial.velocity", "expected 3 components, got 4"),
])
def test_spatial_initial_bad_sizes_name_the_key(initial, key, words):
    with pytest.raises(SceneError, match=rf"\[{key}\].*{words}"):
        Scene.from_dict(_scene(initial=initial))


def test_planar_initial_refuses_a_vector():
    data = tomllib.loads((SCENES / "free_flight.toml").read_text())
    data["initial"]["angular_velocity"] = [0.0, 0.0, 3.0]
    with pytest.raises(SceneError, match=r"\[initial.angular_velocity\] cable2d is planar"):
        Scene.from_dict(data)


HELIX = {"kind": "helix", "radius": 0.05, "pitch": 0.025, "turns": 3.0}


@pytest.mark.parametrize("change, key, words", [
    ({"radius": 0.0}, "geometry.radius", "must be > 0"),
    ({"radius": -1.0}, "geometry.radius", "must be > 0"),
    ({"turns": 0.0}, "geometry.turns", "must be > 0"),
    ({"pitch": 0.0}, "geometry.pitch", "must be nonzero"),
    ({"center": [0.0, 0.0]}, "geometry.center", "expected 3 components"),
    ({"axes": [[1, 0, 0], [0, 1, 0], [0, 1, 1]]}, "geometry.axes", "orthonormal"),
    ({"axes": [[0, 1, 0], [1, 0, 0], [0, 0, 1]]}, "geometry.axes", "right-handed"),
])
def test_bad_helix_values_name_the_key(change, key, words):
    data = tomllib.loads((SCENES / "helix_spring.toml").read_text())
    data["geometry"] = HELIX | change
    with pytest.raises(SceneError, match=rf"\[{key}\].*{words}"):
        Scene.from_dict(data)


def test_a_helix_needs_a_spatial_element():
    data = tomllib.loads((SCENES / "free_flight.toml").read_text())
    data["geometry"] = HELIX
    with pytest.raises(SceneError, match=r"\[geometry.kind\] cable2d is planar: a helix needs a spatial"):
        Scene.from_dict(data)


def test_helix_scene_builds_the_exact_coil():
    scene = Scene.from_toml(SCENES / "helix_spring.toml")
    m = Model.from_scene(scene).mesh
    r = m.nodes[:, 0]
    np.testing.assert_allclose(np.hypot(r[:, 0], r[:, 1]), 0.05, rtol=1e-13)
    np.testing.assert_allclose(r[-1], [0.05, 0.0, 0.075], atol=1e-14)
    assert m.params[:, m.element.params.index("L")].sum() == pytest.approx(3 * math.hypot(0.1 * math.pi, 0.025),
                                                                           rel=1e-13)
