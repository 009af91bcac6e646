"""The geometrically exact planar beam (geb2d linear, geb2d_quadratic) against independent references.

References: Timoshenko cantilever tip deflection P L^3 / (3 EI) + P L / (k G A); the linear element with one-point
(reduced) shear has the known discrete tip deflection (1 - (l_e / L)^2 / 4) P L^3 / (3 EI) + P L / (k G A)
(bending part O(h^2), as for Publication V's linear beam); axial stretch u = F L / EA; the extensible elastica
(ancfgen/study/elastica.py, shear-free: the tests make GAs 1e6 times stiffer); an end moment 2 pi EI / L rolls
the beam into a full circle (constant curvature, which the GEB represents exactly: linear elements close a
regular polygon of sides l_e); the Euler-Bernoulli cantilever frequency 1.8751^2 sqrt(EI / (rhoA L^4)) / 2 pi,
which Timoshenko's shear and rotary inertia lower by O((h / L)^2).
"""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.models import cowper

L = 2.0
MATERIAL = Material(E=2.07e11, nu=0.3, rho=7800.0)
SLENDER = Section("rectangle", height=0.1, width=0.1)  # L / h = 20
THICK = Section("rectangle", height=1.0, width=0.1)  # L / h = 2: shear is 45 % of the tip deflection
VARIANTS = ("geb2d", "geb2d_quadratic")


def cantilever(variant, n_el, section=SLENDER, force=None, moment=None, quadrature=None, shear_rigid=False,
               settings=None):
    el = ElementType(variant, quadrature=quadrature)
    m = straight_line(el, [0.0, 0.0], [L, 0.0], n_el, MATERIAL, section)
    if shear_rigid:
        m.params[:, el.params.index("GAs")] *= 1e6
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, "r", i) for i in range(3)]] = True  # x, y, theta
    loads = LoadSet(m)
    if force is not None:
        loads.add_force(m.end_node, force)
    if moment is not None:
        loads.add_moment(m.end_node, moment)
    result = solve_static(Assembly(m, fixed), loads, settings or StaticSettings(initial_step=1.0, max_step=1.0),
                          length_scale=L)
    assert result.converged, result.message
    return m, m.node_values(result.e)


def _stiffness(section):
    E, nu = MATERIAL.E, MATERIAL.nu
    k = cowper(nu)
    return E * section.inertia, E * section.area, k * E / (2 * (1 + nu)) * section.area


def test_mesh_nodes_carry_the_tangent_angle():
    el = ElementType("geb2d_quadratic")
    m = circular_arc(el, [0.0, 0.0], 1.0, 0.0, 1.5 * np.pi, 6, MATERIAL, SLENDER)
    assert m.nodes.shape == (13, 1, 3)
    phi = np.linspace(0.0, 1.5 * np.pi, 13)
    np.testing.assert_allclose(m.nodes[:, 0, :2], np.stack([np.cos(phi), np.sin(phi)], 1), atol=1e-15)
    np.testing.assert_allclose(m.nodes[:, 0, 2], phi + np.pi / 2, atol=1e-14)  # continuous past pi
    assert m.params[0, el.params.index("GAs")] == pytest.approx(_stiffness(SLENDER)[2], rel=1e-14)
    assert m.params[0, el.params.index("rhoI")] == pytest.approx(MATERIAL.rho * SLENDER.inertia, rel=1e-14)


@pytest.mark.parametrize("section", [SLENDER, THICK], ids=["slender", "thick"])
def test_small_deflection_matches_timoshenko(section):
    """Linear: the discrete tip (1 - (l_e/L)^2/4) PL^3/3EI + PL/kGA to 1e-9, i.e. second order in h, and
    the fitted order of the error against Timoshenko is 2; quadratic: nodally exact for the tip load."""
    EI, _, GAs = _stiffness(section)
    P = 1e-7 * EI / L**2  # geometric nonlinearity ~ (P L^2 / EI)^2
    timoshenko = P * L**3 / (3 * EI) + P * L / GAs
    errors = []
    ns = (2, 4, 8, 16)
    for n in ns:
        m, nodes = cantilever("geb2d", n, section, force=[0.0, -P])
        w = -nodes[m.end_node, 0, 1]
        discrete = (1 - (1 / n) ** 2 / 4) * P * L**3 / (3 * EI) + P * L / GAs
        assert w == pytest.approx(discrete, rel=1e-9), n
        errors.append(abs(w - timoshenko) / timoshenko)
        mq, nq = cantilever("geb2d_quadratic", n, section, force=[0.0, -P])
        assert -nq[mq.end_node, 0, 1] == pytest.approx(timoshenko, rel=1e-9), n
        # tip rotation of the Timoshenko beam: P L^2 / 2 EI (shear does not rotate the section)
        assert -nq[mq.end_node, 0, 2] == pytest.approx(P * L**2 / (2 * EI), rel=1e-9)
    order = np.polyfit(np.log(ns), np.log(errors), 1)[0]
    assert -2.05 < order < -1.95, errors


def test_full_integration_of_shear_locks_the_linear_element():
    """The point of the reduced integration: 2 Gauss points on axial_shear stiffen a slender beam badly."""
    EI, _, GAs = _stiffness(SLENDER)
    P = 1e-7 * EI / L**2
    timoshenko = P * L**3 / (3 * EI) + P * L / GAs
    m, nodes = cantilever("geb2d", 4, force=[0.0, -P], quadrature={"axial_shear": 2})
    assert -nodes[m.end_node, 0, 1] < 0.25 * timoshenko


@pytest.mark.parametrize("variant", VARIANTS)
def test_axial_stretch_is_exact(variant):
    """A large axial tip force F = EA / 50: u = F L / EA exactly (Gamma1 is linear in r_x at theta = 0)."""
    _, EA, _ = _stiffness(SLENDER)
    F = EA / 50
    m, nodes = cantilever(variant, 3, force=[F, 0.0])
    x = nodes[:, 0, 0]
    np.testing.assert_allclose(x, m.nodes[:, 0, 0] * (1 + F / EA), rtol=1e-12)
    np.testing.assert_allclose(nodes[:, 0, 1:], 0.0, atol=1e-12 * L)


@pytest.mark.parametrize("load", [1, 5, 10])
def test_large_deflection_matches_the_elastica(load):
    """Dead tip load P L^2 / EI = 1, 5, 10 against the shear-free extensible elastica (GAs x 1e6): linear
    elements converge at order 2, quadratic ones at order 4 (fitted over 8, 16, 32 elements: 3.9-4.4); 32 of
    them within 2e-4 L and 2e-7 L."""
    EI, EA, _ = _stiffness(SLENDER)
    P = load * EI / L**2
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -P))
    ns = (8, 16, 32)
    for variant, order, tol in (("geb2d", 2, 2e-4), ("geb2d_quadratic", 4, 2e-7)):
        errors = []
        for n in ns:
            m, nodes = cantilever(variant, n, force=[0.0, -P], shear_rigid=True, settings=StaticSettings())
            errors.append(np.linalg.norm(nodes[m.end_node, 0, :2] - ref))
        fitted = -np.polyfit(np.log(ns), np.log(errors), 1)[0]
        assert order - 0.15 < fitted < order + 1, (variant, errors, fitted)
        assert errors[-1] < tol * L, (variant, errors)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("n_el", [4, 8])
def test_end_moment_rolls_the_beam_into_a_full_circle(variant, n_el):
    """M = 2 pi EI / L: theta = 2 pi x / L exactly; the tip comes back to the clamp to roundoff. The linear
    element's nodes close a regular polygon of sides l_e (Gamma1 = 0 at the Gauss points): the midpoint node
    is at the distance l_e / sin(pi / n) from the clamp; quadratic ones approach the circle's L / pi."""
    EI, _, _ = _stiffness(SLENDER)
    m, nodes = cantilever(variant, n_el, moment=2 * np.pi * EI / L, settings=StaticSettings(initial_step=0.05))
    x = np.linspace(0.0, L, m.n_nodes)
    np.testing.assert_allclose(nodes[:, 0, 2], 2 * np.pi * x / L, atol=1e-10)
    assert np.linalg.norm(nodes[m.end_node, 0, :2]) < 1e-10 * L
    mid = nodes[m.end_node // 2, 0, :2]
    assert abs(mid[0]) < 1e-10 * L
    if variant == "geb2d":
        assert mid[1] == pytest.approx(L / n_el / np.sin(np.pi / n_el), rel=1e-10)
    else:
        assert mid[1] == pytest.approx(L / np.pi, rel=0.2 / n_el**2)
        assert mid[1] != pytest.approx(L / np.pi, rel=1e-8)


def test_first_frequency_is_timoshenko_below_euler_bernoulli():
    """Slender cantilever (L / h = 40): f_1 within 0.1 % of Euler-Bernoulli, and below it (shear and rotary
    inertia soften it by about 1.4e-4 for this section); the rotary inertia rhoI enters the mass matrix."""
    section = Section("rectangle", height=0.05, width=0.05)
    el = ElementType("geb2d_quadratic")
    m = straight_line(el, [0.0, 0.0], [L, 0.0], 16, MATERIAL, section)
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, "r", i) for i in range(3)]] = True
    asm = Assembly(m, fixed)
    f1 = natural_modes(asm, k=2).frequencies[0]
    EI, rhoA = MATERIAL.E * section.inertia, MATERIAL.rho * section.area
    f_eb = 1.87510407**2 * np.sqrt(EI / (rhoA * L**4)) / (2 * np.pi)
    assert f1 < f_eb
    assert f1 == pytest.approx(f_eb, rel=1e-3)
    M = asm.mass_matrix().toarray()
    theta = [m.dof(k, "r", 2) for k in range(m.n_nodes)]
    assert M[np.ix_(theta, theta)].sum() == pytest.approx(MATERIAL.rho * section.inertia * L, rel=1e-13)


def test_scene_static_cantilever_with_tip_moment():
    """element = "geb2d" in a scene: the root fixes r (x, y and theta), a moment acts on the tip's theta."""
    EI = MATERIAL.E * SLENDER.inertia
    M = np.pi * EI / L  # half a circle: the tip at (0, 2 L / pi), theta = pi
    scene = Scene.from_dict({
        "name": "geb", "geometry": {"kind": "line", "start": [0.0, 0.0], "end": [L, 0.0]},
        "mesh": {"elements": 8}, "element": {"variant": "geb2d_quadratic"},
        "material": {"E": MATERIAL.E, "nu": MATERIAL.nu, "rho": MATERIAL.rho},
        "section": {"shape": "rectangle", "height": 0.1, "width": 0.1},
        "fix": [{"node": 0, "coordinates": ["r"]}],
        "load": [{"kind": "moment", "node": -1, "value": M}],
        "sensor": [{"name": "tip", "node": -1}],
        "solver": {"kind": "static", "initial_step": 0.1}})
    model = Model.from_scene(scene)
    result = model.solve()
    assert result.converged
    tip = model.mesh.node_values(result.e)[-1, 0]
    assert tip[2] == pytest.approx(np.pi, rel=1e-10)
    np.testing.assert_allclose(tip[:2], [0.0, 2 * L / np.pi], atol=2e-3 * L)
