"""The continuum beams' law timoshenko (symbolic/materials/timoshenko.py) against Timoshenko's beam with Cowper's
shear coefficient and Saint-Venant torsion; the plain continuum law (svk) beside it with its model error.

References, independent of the elements (ancfgen.study.beam_theory and ancfgen.study.elastica: numpy and scipy):
- tip deflection of a cantilever P L^3 / (3 E I) + P L / (k_s G A), k_s Cowper's (J. Appl. Mech. 33 (1966)):
  10 (1 + nu) / (12 + 11 nu) for the rectangle (study.models.cowper), 6 (1 + nu) / (7 + 6 nu) for the circle;
- Saint-Venant's J of the rectangle from Prandtl's stress function by finite differences (it checks
  Section.saint_venant_constant, the series, to 1e-6); the circle's pi d^4 / 32;
- natural frequencies of the Timoshenko beam by Chebyshev collocation, itself checked here against the simply
  supported closed form;
- the shearable elastica: Reissner's planar beam with E A, E I, k_s G A by scipy's solve_bvp;
- bending with torsion in space: Kirchhoff's rod with G J, E int z^2 dA, E int y^2 dA by shooting.
"""

from __future__ import annotations

import copy
import re
import tomllib
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.model.recovery import recover
from ancfgen.post.modes import classify_modes
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.beam_theory import (
    kirchhoff_tip,
    prandtl_torsion_constant,
    simply_supported_omega,
    timoshenko_omegas,
)
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.models import cowper, root_dofs

L, E, NU, RHO = 1.0, 2.1e11, 0.3, 7850.0
G = E / (2 * (1 + NU))
COWPER_CIRCLE = 6 * (1 + NU) / (7 + 6 * NU)
# converged meshes: beam3333 (quadratic, reduced along x) is exact for a tip load at any mesh; beam2d_full and
# beam3243 (cubic r, linear section gradients) converge as 1 - 1/(4 n^2), the rate of the linear-rotation beams
# (docs/studies/locking.md): 2.4e-4 at 32 elements
ELEMENTS = {"beam2d_full": 32, "beam2d_linear": 32, "beam3243": 32, "beam3333": 4}
# frequencies converge at order 2 (the cubic beams: the third mode 2.6e-3 off at 32 elements, 6.5e-4 at 64) and
# order 4 (beam3333: 1.6e-3 at 8, 1e-4 at 16)
MODAL_ELEMENTS = {"beam2d_full": 64, "beam2d_linear": 128, "beam3243": 64, "beam3333": 16}


# ---- models ------------------------------------------------------------------------------------------------
def _section(shape: str, h: float) -> Section:
    """Height h L and width h L / 2 (so that bending in y, bending in z and torsion are apart), or a circle."""
    return Section("rectangle", h * L, h * L / 2) if shape == "rectangle" else Section("circle", diameter=h * L)


def _mesh(variant: str, law: str, n_el: int, section: Section):
    rule = "circle" if section.shape == "circle" else "rectangle"
    options = {"hypothesis": "plane_stress"} if variant in ("beam2d_full", "beam2d_linear") else {}
    el = ElementType(variant, options, law=law, section=rule)
    return straight_line(el, [0.0] * el.dim, [L] + [0.0] * (el.dim - 1), n_el, Material(E, NU, RHO, law=law),
                         section)


def _held(m, node: int, vectors, components=None) -> list[int]:
    return [m.dof(node, v, i) for v in vectors for i in (components or range(m.element.dim))]


def _solve(m, fixed: list[int], add_loads) -> np.ndarray:
    """The static solution (all coordinates) with ``fixed`` held under the loads ``add_loads(loads)`` adds."""
    mask = np.zeros(m.n_dof, bool)
    mask[fixed] = True
    loads = LoadSet(m)
    add_loads(loads)
    r = solve_static(Assembly(m, mask), loads, StaticSettings(), length_scale=L)
    assert r.converged, r.message
    return r.e


def _static(m, fixed: list[int], add_loads) -> np.ndarray:
    return m.node_values(_solve(m, fixed, add_loads))


def _clamp(m) -> list[int]:
    """r and the section's gradients at the root; r_x stays free (the section turns, the axis may shear)."""
    return root_dofs(m, [v for v in m.element.node_vectors if v != "r_x"])


def tip_deflection_ratio(variant: str, law: str, h: float, shape: str = "rectangle", k: float | None = None) -> float:
    """Tip deflection under a small tip force (Euler-Bernoulli part 1e-6 L) over Timoshenko's with Cowper's (or
    with the shear factor ``k``)."""
    section = _section(shape, h)
    m = _mesh(variant, law, ELEMENTS[variant], section)
    P = 1e-6 * 3 * E * section.inertia / L**3
    values = _static(m, _clamp(m), lambda loads: loads.add_force(m.end_node, [0.0, P] + [0.0] * (m.element.dim - 2)))
    k = k or (cowper(NU) if shape == "rectangle" else COWPER_CIRCLE)
    return values[m.end_node, 0, 1] / (P * L**3 / (3 * E * section.inertia) + P * L / (k * G * section.area))


# ---- the torsion constant ----------------------------------------------------------------------------------
@pytest.mark.parametrize("aspect", [1.0, 2.0, 4.0])
def test_the_rectangles_torsion_constant_is_prandtls(aspect):
    """The series of Section.saint_venant_constant against the finite-difference J (measured 1.6e-7, 5e-8,
    2e-8 apart: the extrapolation's error); either orientation of the rectangle."""
    J = prandtl_torsion_constant(aspect, 1.0)
    assert Section("rectangle", aspect, 1.0).saint_venant_constant == pytest.approx(J, rel=1e-6)
    assert Section("rectangle", 1.0, aspect).saint_venant_constant == pytest.approx(J, rel=1e-6)


# ---- thick cantilevers: deflection, twist ------------------------------------------------------------------
@pytest.mark.parametrize("variant", ["beam2d_full", "beam3243", "beam3333"])
@pytest.mark.parametrize("h", [0.05, 0.1, 0.25])
def test_thick_cantilever_deflection_is_timoshenko_with_cowper(variant, h):
    """Within 1e-3 (measured: beam3333 1 - 1e-9 .. at 4 elements, the cubic beams 1 - 2.4e-4 at 32); the plain
    continuum law misses by its model error: k_s = 1 and, in 3D, Poisson's locking of the linear section
    (measured 0.74 in 3D, 0.91 for the planar plane-stress beam)."""
    ratio = tip_deflection_ratio(variant, "timoshenko", h)
    plain = tip_deflection_ratio(variant, "svk", h)
    assert abs(ratio - 1) < 1e-3, ratio
    assert abs(plain - 1) > 5e-2, plain


@pytest.mark.parametrize("h", [0.05, 0.1, 0.25])
def test_the_linear_beam_is_timoshenkos_with_the_shear_factor_of_its_law(h):
    """beam2d_linear (selective reduced integration, 32 elements: (l_e/L)^2 / 4 = 2.4e-4 of the bending part):
    with the law timoshenko within 1e-3 of Timoshenko with Cowper's k_s; with svk within 1e-3 of Timoshenko
    with k_s = 1 -- its model error is the shear factor alone (no Poisson locking: its transverse term sits on
    the centre line), 1 / 0.85 - 1 of the shear part, 0.71 % of the deflection at h = 0.25 (measured) -- and
    the two differ by more than the tolerance there."""
    ratio = tip_deflection_ratio("beam2d_linear", "timoshenko", h)
    plain = tip_deflection_ratio("beam2d_linear", "svk", h, k=1.0)
    assert abs(ratio - 1) < 1e-3 and abs(plain - 1) < 1e-3, (ratio, plain)
    if h == 0.25:
        assert abs(tip_deflection_ratio("beam2d_linear", "svk", h) - 1) > 5e-3


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
@pytest.mark.parametrize("h", [0.1, 0.25])
def test_thick_circular_cantilever_is_timoshenko_with_cowper(variant, h):
    assert abs(tip_deflection_ratio(variant, "timoshenko", h, "circle") - 1) < 1e-3


def tip_twist(variant: str, law: str, section: Section, torque: float) -> tuple[float, float]:
    """The angles of the tip's r_y and r_z about x under a spatial tip moment about x (equal halves on r_y and
    r_z, ancfgen.symbolic.loads)."""
    m = _mesh(variant, law, 4, section)
    values = _static(m, _clamp(m), lambda loads: loads.add_spatial_moment(m.end_node, [torque, 0.0, 0.0]))
    r_y = values[m.end_node, m.element.node_vectors.index("r_y")]
    r_z = values[m.end_node, m.element.node_vectors.index("r_z")]
    return np.arctan2(r_y[2], r_y[1]), np.arctan2(-r_z[1], r_z[2])


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
@pytest.mark.parametrize("height, width", [(0.1, 0.1), (0.2, 0.1), (0.1, 0.4), (0.05, 0.25)])
def test_tip_twist_is_saint_venants(variant, height, width):
    """Twist M L / (G J) with J from Prandtl's stress function, to 1e-6 (measured 2e-9), r_y and r_z alike (the
    section turns rigidly: the torque's halves on r_y and r_z meet the stiffness halves J / 2); the plain law is
    stiffer by I_p / J (1.19 .. 3.1 here) and distorts the section (r_y and r_z turn apart)."""
    section = Section("rectangle", height, width)
    J = prandtl_torsion_constant(height, width)
    torque = 1e-4 * G * J / L
    linear = torque * L / (G * J)
    twist_y, twist_z = tip_twist(variant, "timoshenko", section, torque)
    assert twist_y / linear == pytest.approx(1, abs=1e-6) and twist_z / linear == pytest.approx(1, abs=1e-6)
    ip = height * width * (height**2 + width**2) / 12
    plain = np.mean(tip_twist(variant, "svk", section, torque)) / linear
    assert abs(plain - 1) > 0.5 * (1 - J / ip), plain


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_the_circle_twists_with_its_polar_moment(variant):
    section = Section("circle", diameter=0.1)
    J = np.pi * 0.1**4 / 32
    torque = 1e-4 * G * J / L
    np.testing.assert_allclose(tip_twist(variant, "timoshenko", section, torque), torque * L / (G * J), rtol=1e-6)


# ---- frequencies -------------------------------------------------------------------------------------------
def test_the_collocated_timoshenko_frequencies_meet_the_closed_form():
    """The reference's own check: collocation against the simply supported closed form (modes 1-4)."""
    A, I = 0.02, 0.1 * 0.2**3 / 12
    args = (E * I, cowper(NU) * G * A, RHO * A, RHO * I)
    closed = [simply_supported_omega(m, L, *args) for m in (1, 2, 3, 4)]
    np.testing.assert_allclose(timoshenko_omegas("simple", L, *args, count=4), closed, rtol=1e-10)


def bending_omegas(variant: str, law: str, h: float, support: str, count: int = 3) -> np.ndarray:
    """The lowest bending frequencies in the x-y plane (the modes labelled so by ancfgen.post.modes)."""
    section = _section("rectangle", h)
    m = _mesh(variant, law, MODAL_ELEMENTS[variant], section)
    dim, end = m.element.dim, m.end_node
    fixed = _clamp(m) if support == "cantilever" else (
        _held(m, 0, ["r"]) + _held(m, end, ["r"], [1] + ([2] if dim == 3 else []))
        + (_held(m, 0, ["r_y"], [2]) if dim == 3 else []))  # pins at both ends; the twist held at the root
    mask = np.zeros(m.n_dof, bool)
    mask[fixed] = True
    asm = Assembly(m, mask)
    modes = natural_modes(asm, k=5 * count + 1)
    plane = "bending_y" if dim == 3 else "bending"
    out = [w for w, c in zip(modes.omegas, classify_modes(asm, modes, m.e_ref)) if c.label == plane]
    assert len(out) >= count, [c.label for c in classify_modes(asm, modes, m.e_ref)]
    return np.array(out[:count])


@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear", "beam3243", "beam3333"])
@pytest.mark.parametrize("support", ["cantilever", "simple"])
@pytest.mark.parametrize("h", [0.1, 0.25])
def test_bending_frequencies_are_timoshenkos(variant, support, h):
    """The lowest three bending frequencies within 1e-3 of Timoshenko's with Cowper's k_s and rotary inertia
    rho I (the continuum's mass matrix has it); the plain law is off by its model error (beam2d_linear's, the
    shear factor alone, shows in the third frequency: it is within 1e-3 of Timoshenko's with k_s = 1)."""
    section = _section("rectangle", h)
    A, I = section.area, section.inertia
    ref = timoshenko_omegas(support, L, E * I, cowper(NU) * G * A, RHO * A, RHO * I, count=3)
    err = np.abs(bending_omegas(variant, "timoshenko", h, support) / ref - 1)
    assert err.max() < 1e-3, err
    if variant == "beam2d_linear":
        plain = timoshenko_omegas(support, L, E * I, G * A, RHO * A, RHO * I, count=3)
        assert np.abs(bending_omegas(variant, "svk", h, support) / plain - 1).max() < 1e-3
        assert np.abs(plain[2] / ref[2] - 1) > 2e-3
        return
    assert np.abs(bending_omegas(variant, "svk", h, support, 1) / ref[0] - 1).max() > 1e-2


# ---- large deflections -------------------------------------------------------------------------------------
def test_shearable_elastica():
    """A slender cantilever (H / L = 0.01) with a small k_s, so that the shear matters (E I / (k_s G A L^2) =
    0.005) while strains stay small, under P L^2 / E I = 3: beam2d_full with the law timoshenko against
    Reissner's shearable elastica (solve_bvp). The two differ by the strain measure (Green's against Reissner's
    engineering strains), of the order of the square of the largest strain (shear 3 x 0.005, bending 0.015)
    times L: 2.3e-4 L (measured 7.2e-5 L at 64 elements, 1.1e-4 L converged at 128); the shear moves the tip by
    7.2e-3 L."""
    H, ratio, load = 0.01, 0.005, 3.0
    EI, A = E * H**4 / 12, H * H
    ks = EI / (ratio * G * A * L**2)
    m = _mesh("beam2d_full", "timoshenko", 64, Section("rectangle", H, H, shear_factor=ks))
    P = load * EI / L**2
    tip = _static(m, _clamp(m), lambda loads: loads.add_force(m.end_node, [0.0, P]))[m.end_node, 0]
    reference = np.array(cantilever_tip(L, EI, E * A, 0.0, P, GAs=ks * G * A))
    unsheared = np.array(cantilever_tip(L, EI, E * A, 0.0, P))
    assert np.linalg.norm(tip - reference) < (3 * ratio * load) ** 2 * L
    assert np.linalg.norm(unsheared - reference) > 20 * np.linalg.norm(tip - reference)


@cache
def _bent_and_twisted(variant: str, law: str, n_el: int) -> np.ndarray:
    section = Section("rectangle", 0.02, 0.01)
    m = _mesh(variant, law, n_el, section)
    yy = section.second_moments()[0]
    force, moment = [0.0, E * yy / L**2, 0.0], [G * section.saint_venant_constant / L, 0.0, 0.0]

    def loads(ls):
        ls.add_force(m.end_node, force)
        ls.add_spatial_moment(m.end_node, moment)

    return _static(m, _clamp(m), loads)[m.end_node, 0]


def test_bending_with_torsion_in_space_is_kirchhoffs_rod():
    """A slender rectangular cantilever (H = 2 T = 0.02 L) under a tip force along y (P L^2 / E I_z = 1) and a
    tip torque about x (M L / G J = 1, a radian of twist) fixed in space: the twist turns the strong axis,
    so the bending couples into z. beam3333 (16, 32 elements) against Kirchhoff's rod with G J, E I_y, E I_z;
    allowed: the continuum beam's strained-section difference of ~(H / L)^2 L (tests/test_3d_large_deflection.py)
    plus the mesh's level difference (measured: 1.7e-4 L at 16, 1.8e-4 L at 32 and 64 elements; beam3243 1.3e-3
    at 32, 5.5e-4 at 64, converging slowly). The plain law (G I_p, Poisson's locking) misses by 0.15 L."""
    section = Section("rectangle", 0.02, 0.01)
    yy, zz = section.second_moments()
    stiffness = np.array([G * section.saint_venant_constant, E * zz, E * yy])
    reference = kirchhoff_tip(L, stiffness, [0.0, E * yy / L**2, 0.0], [G * section.saint_venant_constant / L, 0.0, 0.0])
    fine, coarse = _bent_and_twisted("beam3333", "timoshenko", 32), _bent_and_twisted("beam3333", "timoshenko", 16)
    assert abs(reference[2]) > 0.05 * L  # out of the plane of the force
    assert np.linalg.norm(fine - reference) < (0.02**2 + np.linalg.norm(fine - coarse)) * L
    assert np.linalg.norm(_bent_and_twisted("beam3333", "svk", 32) - reference) > 1e-2 * L


# ---- frame indifference ------------------------------------------------------------------------------------
@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear", "beam3243", "beam3333"])
def test_rigid_rotation_of_a_deformed_state_keeps_its_energy(variant):
    """Energy W(R e + c) = W(e) and Q(R e + c) = R Q(e) to round-off for a strained state e."""
    m = _mesh(variant, "timoshenko", 3, _section("rectangle", 0.2))
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    rng = np.random.default_rng(7)
    e = m.e_ref + 0.02 * rng.standard_normal(m.n_dof)
    dim = m.element.dim
    if dim == 2:
        a = 2.1
        R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    else:
        R = sla.expm(np.array([[0, -0.8, 0.5], [0.8, 0, -1.9], [-0.5, 1.9, 0]]))
    vectors = e.reshape(-1, dim)
    turned = vectors @ R.T
    positions = [m.dof(k, "r", 0) // dim for k in range(m.n_nodes)]
    turned[positions] += np.arange(1, dim + 1) * 0.7
    Q, _, W = asm.internal(e, energy=True)
    Qr, _, Wr = asm.internal(turned.ravel(), energy=True)
    assert W > 0 and Wr == pytest.approx(W, rel=1e-12)
    np.testing.assert_allclose(Qr.reshape(-1, dim), Q.reshape(-1, dim) @ R.T, atol=1e-11 * np.abs(Q).max())


# ---- scenes ------------------------------------------------------------------------------------------------
SCENE = tomllib.loads((Path(__file__).resolve().parents[1] / "scenes" / "thick_beam_torsion.toml").read_text())


def _tip_rotation(data: dict) -> np.ndarray:
    model = Model.from_scene(Scene.from_dict(copy.deepcopy(data)))
    result = model.solve()
    assert result.converged, result.message
    values = model.mesh.node_values(result.e)[model.mesh.end_node]
    r_y = values[model.mesh.element.node_vectors.index("r_y")]
    return np.arctan2(r_y[2], r_y[1])


def test_the_scenes_torsion_constant_and_shear_factor_are_read():
    """Halving J doubles the (small) twist; a given k_s replaces Cowper's in the deflection."""
    data = copy.deepcopy(SCENE)
    data["load"] = [{"kind": "moment", "node": -1, "value": [1e3, 0.0, 0.0]}]
    J = Section("rectangle", 0.2, 0.1).saint_venant_constant
    twist = _tip_rotation(data)
    assert twist == pytest.approx(1e3 * L / (G * J), rel=1e-6)
    data["section"]["torsion_constant"] = J / 2
    assert _tip_rotation(data) == pytest.approx(2 * twist, rel=1e-6)
    data = copy.deepcopy(SCENE)
    P, A, I = 1e3, 0.02, 0.1 * 0.2**3 / 12
    data["load"] = [{"kind": "force", "node": -1, "value": [0.0, P, 0.0]}]
    data["section"]["shear_factor"] = 0.5
    model = Model.from_scene(Scene.from_dict(data))
    result = model.solve()
    tip = model.mesh.node_values(result.e)[model.mesh.end_node, 0, 1]
    assert tip == pytest.approx(P * L**3 / (3 * E * I) + P * L / (0.5 * G * A), rel=1e-6)


@pytest.mark.parametrize("change, key, words", [
    ({"section.torsion_constant": 1e-5, "material.law": "svk"}, "section.torsion_constant",
     "beam3333 with law svk has no Saint-Venant torsion to take: remove torsion_constant or use law timoshenko"),
    ({"section.shear_factor": 0.8, "material.law": "svk"}, "section.shear_factor",
     "with law svk its shear is the continuum's over the plane section .* the law timoshenko takes k_s"),
    ({"section.torsion_constant": -1e-5}, "section.torsion_constant", "must be > 0"),
    ({"section.torsion_constant": 1e-5, "element.variant": "beam2d_full", "geometry.end": [1.0, 0.0],
      "geometry.start": [0.0, 0.0]}, "section.torsion_constant", "a planar element does not twist"),
])
def test_section_keys_of_the_law_are_errors_elsewhere(change, key, words):
    data = copy.deepcopy(SCENE)
    data["load"], data["sensor"] = [], []
    for path, value in change.items():
        table, name = path.split(".")
        data[table][name] = value
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] .*{words}"):
        Scene.from_dict(data)


# ---- recovered stresses ------------------------------------------------------------------------------------
def _solved(variant: str, section: Section, add_loads):
    m = _mesh(variant, "timoshenko", 4, section)
    return m, _solve(m, _clamp(m), lambda loads: add_loads(m, loads))


def _section_integrals(m, e, element: int, at: float, section: Section):
    """(int S dA, int y S dA, int z S dA) over the section at x/L_e = at (4 x 4 Gauss: exact for these fields)."""
    g, w = np.polynomial.legendre.leggauss(4)
    pts = np.array([[at, a / 2, b / 2] for a in g for b in g])
    weights = np.outer(w, w).ravel() / 4 * section.area
    S = recover(m, e, element, pts).S
    y, z = pts[:, 1] * section.height, pts[:, 2] * section.width
    return (np.einsum("n,nij->ij", weights, S), np.einsum("n,nij->ij", weights * y, S),
            np.einsum("n,nij->ij", weights * z, S))


# where each element's section forces are exact: beam3243's curvature is constant over an element (its section
# gradients are linear in x), so its moment is exact at the middle; beam3333's shear strain is sampled at the
# Barlow points of its reduced rule, and its shear force is exact there (measured: 0.74 P at the middle)
EXACT_AT = {"beam3243": 0.5, "beam3333": 0.5 - 0.5 / np.sqrt(3)}


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_recovered_stresses_carry_the_section_forces(variant):
    """Statics: under a tip force P along y the section's shear force is P and its moment P (L - x); under a tip
    torque M the twist's shear stresses carry M, each half (int y S_13 dA and -int z S_12 dA) M / 2, as
    Saint-Venant's do (recovery spreads the centre-line term over the section; evaluated at the point instead,
    int y S_13 dA would be k_s / k_13 = 2.48 times its half and -int z S_12 dA k_s / k_12 = 0.62 times)."""
    section = Section("rectangle", 0.2, 0.1)
    P = 1e-6 * E * section.inertia / L**2
    m, e = _solved(variant, section, lambda m, loads: loads.add_force(m.end_node, [0.0, P, 0.0]))
    at = EXACT_AT[variant]
    for element in (0, 2):
        x = (element + at) * L / 4
        force, y_moment, _ = _section_integrals(m, e, element, at, section)
        assert force[0, 1] == pytest.approx(P, rel=1e-6)
        assert -y_moment[0, 0] == pytest.approx(P * (L - x), rel=1e-6)
    M = 1e-6 * G * section.saint_venant_constant / L
    m, e = _solved(variant, section, lambda m, loads: loads.add_spatial_moment(m.end_node, [M, 0.0, 0.0]))
    _, y_moment, z_moment = _section_integrals(m, e, 1, at, section)
    assert y_moment[0, 2] == pytest.approx(M / 2, rel=1e-6)
    assert -z_moment[0, 1] == pytest.approx(M / 2, rel=1e-6)


def test_the_centre_line_term_keeps_one_point_across():
    with pytest.raises(ValueError, match=r"term section is the centre line .* one point across, got quadrature"):
        ElementType("beam3243", law="timoshenko", quadrature={"section": [5, 2, 2]})
    el = ElementType("beam3243", law="timoshenko", quadrature={"section": [7, 1, 1]})  # along x: any
    assert len(next(t for t in el.terms if t.name == "section").weights) == 7
