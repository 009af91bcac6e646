"""Static large-deflection benchmarks of cable2d against references computed here or published."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip

L = 2.0
MATERIAL = Material(E=2.07e11)
SECTION = Section("rectangle", height=0.1, width=0.1)
EI = MATERIAL.E * SECTION.inertia
EA = MATERIAL.E * SECTION.area
BIOT = {"axial_strain": "biot", "curvature": "material"}


def cantilever(n_el, tip_force=None, tip_moment=None, root=("r", "r_x"), options=BIOT, settings=None,
               variant="cable2d", quadrature=None):
    el = ElementType(variant, options, quadrature)
    m = straight_line(el, [0, 0], [L, 0], n_el, MATERIAL, SECTION)
    fixed = np.zeros(m.n_dof, bool)
    for spec in root:
        name, _, comp = spec.partition(".")
        for i in ([0, 1] if not comp else ["xy".index(comp)]):
            fixed[m.dof(0, name, i)] = True
    asm = Assembly(m, fixed)
    loads = LoadSet(m)
    if tip_force is not None:
        loads.add_force(n_el, tip_force)
    if tip_moment is not None:
        loads.add_moment(n_el, tip_moment)
    result = solve_static(asm, loads, settings or StaticSettings(), length_scale=L)
    return m, asm, loads, result


@pytest.mark.parametrize("load", range(1, 11))
def test_large_deflection_cantilever_matches_extensible_elastica(load):
    """Vertical dead tip load P L^2 / EI = 1..10: 16 elements within 3e-4 L, 64 within 1e-5 L."""
    P = load * EI / L**2
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -P))
    for n_el, tol in ((16, 3e-4), (64, 1e-5)):
        m, _, _, result = cantilever(n_el, tip_force=[0.0, -P])
        assert result.converged, result.message
        tip = m.node_values(result.e)[n_el, 0]
        assert np.linalg.norm(tip - ref) < tol * L, (n_el, tip, ref)


def test_elastica_error_decreases_with_refinement():
    P = 5 * EI / L**2
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -P))
    errors = []
    for n_el in (4, 8, 16, 32):
        m, _, _, result = cantilever(n_el, tip_force=[0.0, -P])
        errors.append(np.linalg.norm(m.node_values(result.e)[n_el, 0] - ref))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 3.0), (errors, rates)  # cubic Hermite: about h^4 at the tip


@pytest.mark.parametrize("n_el, tol", [(16, 1e-3), (64, 1e-5)])
def test_end_moment_rolls_the_cable_into_a_full_circle(n_el, tol):
    """M = 2 pi EI / L: the tip comes back to the clamp and the tip slope points along +x again."""
    m, _, _, result = cantilever(n_el, tip_moment=2 * np.pi * EI / L,
                                 settings=StaticSettings(initial_step=0.05))
    assert result.converged, result.message
    tip, slope = m.node_values(result.e)[n_el, :2]
    assert np.linalg.norm(tip) < tol * L, tip
    assert np.linalg.norm(slope - [1.0, 0.0]) < 10 * tol, slope
    # midpoint: diametrically opposite the clamp, at height L / pi
    mid = m.node_values(result.e)[n_el // 2, 0]
    assert np.linalg.norm(mid - [0.0, L / np.pi]) < 10 * tol * L, mid


EXUDYN_TIP_DISPLACEMENT = np.array([-0.508537304326, -1.207239854550])  # Exudyn ANCFCable2D docs, converged


@pytest.mark.parametrize("n_el", [32, 64, 128, 256])
def test_reproduces_exudyn_documented_cantilever(n_el):
    """Exudyn's ObjectANCFCable2D static cantilever: L = 2 m, E = 2.07e11 Pa, 0.1 m square, tip load 3EI/L^2;
    root fixes x, y and the y-component of the slope. Biot axial strain, material curvature."""
    settings = StaticSettings(rtol_increment=1e-12)
    m, _, _, result = cantilever(n_el, tip_force=[0.0, -3 * EI / L**2], root=("r", "r_x.y"), settings=settings)
    assert result.converged, result.message
    disp = m.node_values(result.e)[n_el, 0] - m.nodes[n_el, 0]
    assert np.abs(disp - EXUDYN_TIP_DISPLACEMENT).max() < 1e-7, disp - EXUDYN_TIP_DISPLACEMENT


def test_solver_that_cannot_go_on_keeps_the_last_converged_state():
    """Too few iterations for big load steps: it converges part of the way, then stops with a message,
    keeping an equilibrium state at the load factor it reports -- no NaN."""
    settings = StaticSettings(initial_step=0.2, max_step=0.5, min_step=0.1, max_iterations=6, growth=2.0)
    _, asm, loads, result = cantilever(16, tip_force=[0.0, -10 * EI / L**2], settings=settings)
    assert not result.converged
    assert "last converged state" in result.message and "min_step" in result.message
    assert result.steps and 0 < result.load_factor < 1
    assert np.all(np.isfinite(result.e))
    Q, _, _ = asm.internal(result.e, tangent=False)
    R = Q - result.load_factor * loads.force(result.e)[asm.free]
    assert np.linalg.norm(R) < 1e-8 * result.load_factor * np.linalg.norm(loads.force(result.e))


def test_solver_that_cannot_start_returns_the_initial_state():
    settings = StaticSettings(initial_step=0.5, max_step=0.5, min_step=0.2, max_iterations=1)
    m, _, _, result = cantilever(8, tip_force=[0.0, -EI / L**2], settings=settings)
    assert not result.converged and not result.steps and result.load_factor == 0.0
    np.testing.assert_array_equal(result.e, m.e_ref)
    assert "stopped at load factor 0" in result.message


def test_green_strain_and_cubed_curvature_agree_at_small_strain():
    """All four cable options agree on a moderate deflection to O(strain) differences."""
    P = 2 * EI / L**2
    tips = []
    for axial in ("biot", "green"):
        for curvature in ("material", "cubed"):
            m, _, _, r = cantilever(16, tip_force=[0.0, -P],
                                    options={"axial_strain": axial, "curvature": curvature})
            assert r.converged
            tips.append(m.node_values(r.e)[16, 0])
    spread = np.ptp(np.array(tips), axis=0)
    assert np.abs(spread).max() < 1e-3 * L  # axial strain P / EA ~ 1e-4 separates them
    assert np.abs(spread).max() > 0  # but they are different formulations


@pytest.mark.parametrize("curvature", ["material", "cubed"])
def test_quarter_circle_cantilever_matches_castigliano(curvature):
    """Curved reference (arc mesh builder, reference strain and curvature subtracted): a quarter circle of
    radius R clamped at phi = 0, small tip force Fx. With the decoupled energy N^2/2EA + M^2/2EI,
    M = -Fx R (1 - sin phi), N = -Fx sin phi, Castigliano gives
    u_x = Fx R^3 / EI (3 pi / 4 - 2) + Fx R pi / (4 EA),   u_y = Fx R^3 / (2 EI) - Fx R / (2 EA).
    This is exact for the material curvature. The cubed curvature (r_x x r_xx)/|r_x|^3 = K(rbar) / stretch
    couples stretch and bending on a curved reference (kappa ~ -K(rbar) eps), which shifts the answer by
    O(I / (A R^2)) = O(h^2 / 12 R^2); it is checked against that bound."""
    from ancfgen.model.mesh import circular_arc

    R, n_el = 1.0, 32
    el = ElementType("cable2d", {"axial_strain": "biot", "curvature": curvature})
    section = Section("rectangle", height=0.05, width=0.05)
    m = circular_arc(el, [0.0, 0.0], R, 0.0, np.pi / 2, n_el, MATERIAL, section)
    ei, ea = MATERIAL.E * section.inertia, MATERIAL.E * section.area
    Fx = -1e-6 * ei / R**2
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_x") for i in (0, 1)]] = True
    loads = LoadSet(m)
    loads.add_force(n_el, [Fx, 0.0])
    result = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=R)
    assert result.converged
    u = m.node_values(result.e)[n_el, 0] - m.nodes[n_el, 0]
    expected = np.array([Fx * R**3 / ei * (3 * np.pi / 4 - 2) + Fx * R * np.pi / (4 * ea),
                         Fx * R**3 / (2 * ei) - Fx * R / (2 * ea)])
    coupling = section.inertia / (section.area * R**2)  # 2.1e-4 here
    np.testing.assert_allclose(u, expected, rtol=1e-4 if curvature == "material" else 5 * coupling)
    if curvature == "cubed":
        assert np.abs(u / expected - 1).max() > 0.1 * coupling  # the coupling is real


def test_zero_energy_mode_is_reported_not_solved():
    """beam2d_full with one Gauss point across the height has a zero-energy mode: the tangent is singular
    to roundoff, and the solver must say so instead of returning a meaningless 'converged' state."""
    m, _, _, result = cantilever(4, tip_force=[0.0, -1e-6 * 3 * EI / L**2], root=("r", "r_x", "r_y"),
                                 options={"hypothesis": "plane_stress"}, variant="beam2d_full",
                                 quadrature={"continuum": [5, 1]},
                                 settings=StaticSettings(initial_step=1.0, max_step=1.0, min_step=0.5))
    assert not result.converged
    assert "singular tangent" in result.message
    np.testing.assert_array_equal(result.e, m.e_ref)
