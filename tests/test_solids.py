"""Solids (brick8, brick27, brick3843) on volume meshes (ancfgen.model.volume), against references computed here.

1. Uniaxial stress by a dead traction on a 2 x 2 x 2 mesh held on three symmetry planes: the solution is the
   homogeneous state F = diag(a, b, b) with P_11 = F_11 S_11 = t and S_22 = S_33 = 0, solved here from the
   St. Venant-Kirchhoff law written out by hand -- all three bricks represent it exactly, so the mesh,
   the face load, the symmetry supports and the solver must give it to round-off.
2. A thick cantilever (L / h = 10, nu = 0) under a small tip traction against Timoshenko's tip deflection
   w = P L^3 / (3 E I) + P L / (k G A), k = 5/6: its shear part is 0.6 % of it here, so a solid that is
   within 1e-3 of it carries the shear as the beam theory says; the trilinear brick locks (a known defect,
   measured: 0.56 of it at 8 x 1 x 1).
3. Mass and loads over a curved reference (a ring sector): the volume and a rim pressure's resultant converge
   to the exact ones, and on a box the integrals equal the variants' closed forms.
4. Near incompressibility (nu = 0.4999): full integration locks, the volumetric part at one Gauss point fewer
   (option volumetric = reduced) does not.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import fsolve

from ancfgen.model import volume
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.model.surface import rectangle, surface_mesh
from ancfgen.solvers.static import StaticSettings, solve_static

SOLIDS = ("brick8", "brick27", "brick3843")
ONE_STEP = StaticSettings(initial_step=1.0, max_step=1.0)


def _solve(m, fixed_faces, loads, length):
    fixed = np.zeros(m.n_dof, bool)
    for face, kind in fixed_faces:
        fixed[volume.face_dofs(m, face, kind)] = True
    r = solve_static(Assembly(m, fixed), loads, ONE_STEP, length_scale=length)
    assert r.converged, r.message
    return r.e


def _uniaxial_svk(E: float, nu: float, t: float) -> tuple[float, float]:
    """Stretches (a, b) of St. Venant-Kirchhoff in uniaxial stress P_11 = t: E_11 = (a^2 - 1)/2, E_22 = (b^2 - 1)/2,
    S = lambda tr(E) I + 2 mu E with S_22 = 0 and a S_11 = t."""
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))

    def residual(x):
        e11, e22 = (x[0] ** 2 - 1) / 2, (x[1] ** 2 - 1) / 2
        tr = e11 + 2 * e22
        return [x[0] * (lam * tr + 2 * mu * e11) - t, lam * tr + 2 * mu * e22]

    a, b = fsolve(residual, [1.0 + t / E, 1.0 - nu * t / E], xtol=1e-14)
    return float(a), float(b)


@pytest.mark.parametrize("variant", SOLIDS)
def test_uniaxial_stress_is_the_homogeneous_closed_form(variant):
    E, nu, t = 1.0e6, 0.3, 2.0e5  # a traction of E/5: a stretch of about 1.16
    a, b, c = 1.2, 0.5, 0.4
    m = volume.volume_mesh(ElementType(variant), volume.box(a, b, c), 2, 2, 2, Material(E, nu, 1.0))
    loads = LoadSet(m)
    loads.add_vector(volume.face_load(m, "x1", traction=[t, 0.0, 0.0]))
    e = _solve(m, [("x0", "symmetry"), ("y0", "symmetry"), ("z0", "symmetry")], loads, a)
    sa, sb = _uniaxial_svk(E, nu, t)
    F = np.diag([sa, sb, sb])
    expected = (m.e_ref.reshape(-1, 3) @ F.T).ravel()  # every nodal vector (positions, gradients) mapped by F
    assert sa > 1.1
    assert np.abs(e - expected).max() < 1e-10 * a


@pytest.fixture(scope="module")
def cantilever():
    """Tip deflection (mean over the tip face's nodes) / Timoshenko's, per (variant, divisions)."""
    L, h, E = 1.0, 0.1, 1.0e9
    P = 1e-3 * 3 * E * h**4 / 12 / L**2  # Euler-Bernoulli tip deflection 1e-3 L: linear range
    w_timoshenko = P * L**3 / (3 * E * h**4 / 12) + P * L / (5 / 6 * E / 2 * h * h)

    def tip(variant, n):
        m = volume.volume_mesh(ElementType(variant), volume.box(L, h, h), *n, Material(E, 0.0, 1.0))
        loads = LoadSet(m)
        loads.add_vector(volume.face_load(m, "x1", traction=[0.0, 0.0, P / h**2]))
        e = _solve(m, [("x0", "clamp")], loads, L)
        face = m.face_nodes("x1").ravel()
        return float(np.mean(m.node_values(e)[face, 0, 2] - m.nodes[face, 0, 2])) / w_timoshenko

    return tip


@pytest.mark.parametrize("variant, n", [("brick27", (8, 2, 2)), ("brick3843", (4, 1, 1)), ("brick3843", (8, 2, 2))])
def test_thick_cantilever_carries_timoshenkos_shear(cantilever, variant, n):
    """Measured: brick27 0.99944 (8 x 2 x 2), brick3843 0.99993 (4 x 1 x 1), 0.99998 (8 x 2 x 2)."""
    assert abs(cantilever(variant, n) - 1) < 1e-3


def test_the_trilinear_brick_locks_in_bending(cantilever):
    """Parasitic shear: far too stiff on a coarse mesh, and still 5 % at 32 x 4 x 4 (measured 0.953)."""
    assert cantilever("brick8", (8, 1, 1)) < 0.6
    assert 0.9 < cantilever("brick8", (32, 4, 4)) < 0.97


def test_a_clamp_holds_the_face_and_not_the_gradient_across_it():
    m = volume.volume_mesh(ElementType("brick3843"), volume.box(1.0, 0.2, 0.1), 2, 1, 1, Material(1.0, 0.0, 1.0))
    held = set(volume.face_dofs(m, "x0", "clamp").tolist())
    face = m.face_nodes("x0").ravel()
    assert held == {m.dof(int(k), v, i) for k in face for v in ("r", "r_y", "r_z") for i in range(3)}


@pytest.mark.parametrize("variant", SOLIDS)
def test_mass_and_gravity_on_a_box_are_the_closed_forms(variant):
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    m = volume.volume_mesh(ElementType(variant), volume.box(1.0, 0.3, 0.2, origin=(1, 2, 3), axes=R), 3, 2, 1,
                           Material(1.0, 0.2, 7.0))
    closed = m.element.element_mass(m.params)
    assert np.abs(m.element_mass() - closed).max() < 1e-12 * np.abs(closed).max()
    np.testing.assert_allclose(m.element_gravity(), m.element.gravity(m.params), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("variant, tol", [("brick8", 2e-2), ("brick27", 2e-5), ("brick3843", 2e-5)])
def test_curved_volume_and_rim_pressure_converge(variant, tol):
    """Ring sector inner 1, width 0.2, height 0.1, angle 1 rad, 8 elements around: its volume (1.2^2 - 1) / 2
    * 0.1, and the resultant of a pressure p on the outer rim, -p R h (sin 1, 1 - cos 1, 0)."""
    m = volume.volume_mesh(ElementType(variant), volume.ring_sector(1.0, 0.2, 0.1, 1.0), 8, 1, 1,
                           Material(1.0, 0.0, 1.0))
    exact = (1.2**2 - 1) / 2 * 0.1
    position = list(m.element.node_vectors).index("r")
    mass = m.element_gravity().reshape(m.n_elements, -1, len(m.element.node_vectors))[:, :, position].sum()
    assert abs(mass / exact - 1) < tol
    f = volume.face_load(m, "z1", pressure=2.0).reshape(m.n_nodes, -1, 3)[:, position].sum(axis=0)
    resultant = -2.0 * 1.2 * 0.1 * np.array([np.sin(1.0), 1 - np.cos(1.0), 0.0])
    assert np.abs(f - resultant).max() < tol * np.abs(resultant).max()


def test_nodes_are_numbered_across_the_shortest_direction_first():
    """A beam of bricks along y: the node numbers of a cross-section (v fixed) are contiguous, so the band is
    about one section's worth of nodes."""
    m = volume.volume_mesh(ElementType("brick27"), volume.box(0.2, 3.0, 0.3), 1, 10, 2, Material(1.0, 0.0, 1.0))
    section = np.sort(m.grid[:, 4, :].ravel())
    assert np.all(np.diff(section) == 1)
    assert np.abs(np.diff(np.sort(m.connectivity, axis=1)[:, [0, -1]], axis=1)).max() < 3 * section.size


def test_bad_volume_input_is_an_error_naming_it():
    el = ElementType("brick8")
    mat = Material(1.0, 0.0, 1.0)
    m = volume.volume_mesh(el, volume.box(1.0, 1.0, 1.0), 1, 1, 1, mat)
    with pytest.raises(ValueError, match="unknown face 'x2'"):
        m.face_nodes("x2")
    with pytest.raises(ValueError, match="sides must be positive"):
        volume.box(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="not a solid"):
        volume.volume_mesh(ElementType("plate3443"), volume.box(1.0, 1.0, 1.0), 1, 1, 1, mat)
    with pytest.raises(ValueError, match="not a surface element"):
        surface_mesh(el, rectangle(1.0, 1.0), 1, 1, 0.1, mat)
    with pytest.raises(ValueError, match="inverted"):  # a left-handed placement
        volume.volume_mesh(el, volume.VolumeGeometry("box", (1.0, 1.0, 1.0), lambda u, v, w: np.stack([u, v, -w], -1),
                                                     lambda u, v, w: np.broadcast_to(np.diag([1.0, 1.0, -1.0]),
                                                                                     np.shape(u) + (3, 3))), 1, 1, 1, mat)
    R = np.array([[np.cos(0.3), -np.sin(0.3), 0.0], [np.sin(0.3), np.cos(0.3), 0.0], [0.0, 0.0, 1.0]])
    tilted = volume.volume_mesh(el, volume.box(1.0, 1.0, 1.0, axes=R), 1, 1, 1, mat)
    with pytest.raises(ValueError, match="normal of face x0"):
        volume.face_dofs(tilted, "x0", "symmetry")
    with pytest.raises(ValueError, match="unknown kind 'pin'"):
        volume.face_dofs(m, "x0", "pin")
    with pytest.raises(ValueError, match="outside"):
        volume.point_weights(m, 0.5, 0.5, 1.5)


def _tip_ratio(variant: str, n: tuple[int, int, int], nu: float, volumetric: str) -> float:
    """Tip deflection of the thick cantilever (L / h = 10, clamped, small tip shear) over Timoshenko's (Cowper's
    k for nu), St. Venant-Kirchhoff with the volumetric part at full or reduced integration."""
    L, h, E = 1.0, 0.1, 1.0e7
    P = 1e-4 * 3 * E * h**4 / 12 / L**2
    G, k = E / (2 * (1 + nu)), 10 * (1 + nu) / (12 + 11 * nu)
    w = P * L**3 / (3 * E * h**4 / 12) + P * L / (k * G * h * h)
    m = volume.volume_mesh(ElementType(variant, {"volumetric": volumetric}), volume.box(L, h, h), *n,
                           Material(E, nu, 1.0))
    loads = LoadSet(m)
    loads.add_vector(volume.face_load(m, "x1", traction=[0.0, 0.0, P / h**2]))
    e = _solve(m, [("x0", "clamp")], loads, L)
    k_tip, weights = volume.point_weights(m, L, h / 2, h / 2)
    return float((e[m.dofs[k_tip]].reshape(-1, 3) * weights[:, None]).sum(axis=0)[2] - h / 2) / w


@pytest.mark.parametrize("variant, n, locked, freed", [("brick8", (16, 2, 2), 0.25, 0.97),
                                                       ("brick27", (8, 1, 1), 0.92, 0.96)])
def test_reduced_volumetric_integration_removes_the_volumetric_locking(variant, n, locked, freed):
    """nu = 0.4999 against nu = 0.3 on the same mesh (the ratio removes what does not depend on nu: the trilinear
    brick's shear locking, the clamp): full integration locks (measured 0.18 and 0.898 of the nu = 0.3 answer),
    the volumetric part on one Gauss point fewer does not (0.986, 0.974; what is left is the incompressible
    material at the clamp and Cowper's k against the solid's shear)."""
    full = _tip_ratio(variant, n, 0.4999, "full") / _tip_ratio(variant, n, 0.3, "full")
    reduced = _tip_ratio(variant, n, 0.4999, "reduced") / _tip_ratio(variant, n, 0.3, "reduced")
    assert full < locked < freed < reduced
