"""beam2d_linear, the linear continuum beam of Publication V: selective reduced integration.

Cantilevers as in tests/test_beam2d_full_convergence.py: L = 2 m, E = 2.07e11 Pa, width 0.1 m, heights
H = 0.02 m (L/H = 100) and 0.5 m (L/H = 4); clamp r and r_y (the element has no r_x) at the root node; tip
force P on r of the tip node, P such that the Euler-Bernoulli deflection is 1e-6 L. The element with its
default quadrature (axial 2 x 2, transverse 2 x 1 on y = 0, shear 1 x 2 at x = L/2) is the linear Timoshenko
beam with reduced shear and kappa = 1, and this is asserted to the solver's accuracy:

    delta_n = (1 - 1/(4 n^2)) P L^3 / (3 E* I) + P L / (G A),   E* = E (plane stress), E/(1 - nu^2) (strain)
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import sympy as sp

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models
from ancfgen.study.elastica import cantilever_tip
from ancfgen.symbolic.elements.beam2d_linear import densities
from ancfgen.symbolic.materials import get_law

L, E, WIDTH = 2.0, 2.07e11, 0.1
SLENDER, THICK = 0.02, 0.5
FULL = {"axial": [2, 2], "transverse": [2, 2], "shear": [2, 2]}  # every term fully integrated
ONE_POINT = {"axial": 1, "transverse": 1, "shear": 1}  # one point per term: hourglass modes


def cantilever(height, nu, n_el, hypothesis="plane_stress", quadrature=None, length=L, young=E, rho=0.0):
    """Mesh and assembly, r and r_y clamped at node 0."""
    element = ElementType("beam2d_linear", {"hypothesis": hypothesis}, quadrature=quadrature)
    return models.cantilever(element, n_el, length, Material(young, nu, rho),
                             Section("rectangle", height=height, width=WIDTH))


def tip_load(height):
    return 1e-6 * L * 3 * E * (WIDTH * height**3 / 12) / L**3


@cache
def _deflection(height, nu, n_el, hypothesis, quadrature_items):
    quadrature = {k: list(v) if isinstance(v, tuple) else v for k, v in quadrature_items}
    mesh, asm = cantilever(height, nu, n_el, hypothesis, quadrature)
    loads = LoadSet(mesh)
    loads.add_force(n_el, [0.0, -tip_load(height)])
    result = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert result.converged, result.message
    return -mesh.node_values(result.e)[n_el, 0, 1]


def deflection(height, nu, n_el, hypothesis="plane_stress", quadrature=None):
    """Downward tip deflection under the tip load (cached; quadrature as ElementType takes it)."""
    items = tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in (quadrature or {}).items()))
    return _deflection(height, nu, n_el, hypothesis, items)


def beam_theory(height, nu, hypothesis="plane_stress"):
    """(Euler-Bernoulli, Timoshenko shear part with kappa = 1) tip deflections under the tip load."""
    modulus = E if hypothesis == "plane_stress" else E / (1 - nu**2)
    P = tip_load(height)
    return P * L**3 / (3 * modulus * WIDTH * height**3 / 12), P * L / (E / (2 * (1 + nu)) * WIDTH * height)


def test_terms_sum_to_st_venant_kirchhoff_and_carry_their_own_quadrature():
    """The three terms add up to the textbook planar St. Venant-Kirchhoff energy: lambda/2 (tr E)^2 + mu E:E with
    lambda* = E nu / (1 - nu^2) in plane stress, lambda = E nu / ((1 + nu)(1 - 2 nu)) in plane strain."""
    Eg = sp.Matrix(2, 2, lambda i, j: sp.Symbol(f"E{min(i, j)}{max(i, j)}"))
    Ey, nu = sp.symbols("E nu", positive=True)
    mu = Ey / (2 * (1 + nu))
    for hypothesis, lam in (("plane_stress", Ey * nu / (1 - nu**2)), ("plane_strain", Ey * nu / ((1 + nu) * (1 - 2 * nu)))):
        terms = densities(get_law("svk"), Eg, {"E": Ey, "nu": nu}, hypothesis)
        assert list(terms) == ["axial", "transverse", "shear"]
        textbook = lam / 2 * Eg.trace() ** 2 + mu * sum(Eg[i, j] ** 2 for i in range(2) for j in range(2))
        assert sp.simplify(sum(terms.values()) - textbook) == 0
    el = ElementType("beam2d_linear")
    points = {t.name: t.points for t in el.terms}
    assert [t.name for t in el.terms] == ["axial", "transverse", "shear"]
    assert points["axial"].shape == (4, 2)
    assert points["transverse"].shape == (2, 2) and np.all(points["transverse"][:, 1] == 0.0)  # y = 0
    assert points["shear"].shape == (2, 2) and np.all(points["shear"][:, 0] == 0.5)  # x = L/2


@pytest.mark.parametrize("hypothesis", ["plane_stress", "plane_strain"])
@pytest.mark.parametrize("nu", [0.0, 0.3])
@pytest.mark.parametrize("height", [SLENDER, THICK], ids=["slender", "thick"])
def test_cantilever_converges_at_second_order_to_timoshenko(height, nu, hypothesis):
    """Measured: the closed form delta_n above holds to < 5e-8 relative at 1..64 elements in every case;
    delta / Timoshenko(kappa = 1) = 0.750013, 0.937503, 0.984376, 0.996094, 0.999023, 0.999756 (slender,
    nu = 0) and 0.757576 ... 0.999763 (thick, nu = 0) at 1, 2, 4, 8, 16, 32 elements: second order from
    below, as beam2d_full's 1 - 1/(4 n^2); no Poisson locking at nu = 0.3 in either hypothesis."""
    bending, shear = beam_theory(height, nu, hypothesis)
    meshes = (1, 2, 4, 8, 16, 32)
    delta = np.array([deflection(height, nu, n, hypothesis) for n in meshes])
    closed = np.array([(1 - 1 / (4 * n**2)) * bending + shear for n in meshes])
    np.testing.assert_allclose(delta, closed, rtol=1e-6)
    error = 1 - delta / (bending + shear)
    slope = np.polyfit(np.log(meshes), np.log(error), 1)[0]
    assert -2.05 < slope < -1.95, error
    if height == SLENDER:  # Euler-Bernoulli: shear is 5e-5 (nu = 0) of the bending deflection here
        assert abs(deflection(height, nu, 64, hypothesis) / bending - 1) < 1e-4


def test_full_integration_locks_and_each_reduction_removes_one_locking():
    """Same element, other quadrature. All terms 2 x 2 (slender, nu = 0): 0.0032, 0.0487, 0.4503 of
    Euler-Bernoulli at 4, 16, 64 elements (shear locking; selective: 0.98438, 0.99902, 0.99994). Thick,
    nu = 0.3, 64 elements: 0.9123 of Timoshenko (the Poisson locking remains when the shear locking has
    gone). Only the transverse term fully integrated (shear still reduced), slender, nu = 0.3: 0.90995 at
    64 elements, the Poisson-locked 1 - nu^2 = 0.91 of beam2d_full."""
    bending, shear = beam_theory(SLENDER, 0.0)
    full = [deflection(SLENDER, 0.0, n, quadrature=FULL) / bending for n in (4, 16, 64)]
    selective = [deflection(SLENDER, 0.0, n) / bending for n in (4, 16, 64)]
    assert full[0] < 0.01 and full[1] < 0.1 and full[2] < 0.5, full
    assert selective[0] > 0.98 and selective[2] > 0.9999, selective
    bending, shear = beam_theory(THICK, 0.3)
    assert deflection(THICK, 0.3, 64, quadrature=FULL) / (bending + shear) == pytest.approx(0.9123, abs=2e-3)
    assert deflection(THICK, 0.3, 64) / (bending + shear) == pytest.approx(1.0, abs=1e-4)
    bending, _ = beam_theory(SLENDER, 0.3)
    poisson_locked = deflection(SLENDER, 0.3, 64, quadrature={"transverse": [2, 2]}) / bending
    assert poisson_locked == pytest.approx(1 - 0.3**2, abs=2e-3)


@pytest.mark.parametrize("hypothesis", ["plane_stress", "plane_strain"])
def test_axial_stretch_is_exact_with_free_contraction(hypothesis):
    """A homogeneous finite stretch (eps = 5 %) is in the element's span and the FE solution is exact:
    nodes at (1 + eps) X, fibres of length sqrt(1 - 2 nu* E_11) with E_11 = ((1 + eps)^2 - 1)/2 (S_22 = 0),
    under the end force P = (1 + eps) E* E_11 H T (first Piola-Kirchhoff). Supports: r at the root node and
    the x-component of its r_y (no rotation; the root section contracts freely). Measured: positions exact
    to the last bit, fibre lengths to 1.1e-16 (plane stress) and 3.3e-16 (plane strain)."""
    nu, young, height, n_el, eps = 0.3, 2e8, 0.05, 3, 0.05
    mesh = straight_line(ElementType("beam2d_linear", {"hypothesis": hypothesis}), [0.0, 0.0], [L, 0.0], n_el,
                         Material(young, nu, 0.0), Section("rectangle", height=height, width=WIDTH))
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[[mesh.dof(0, "r", 0), mesh.dof(0, "r", 1), mesh.dof(0, "r_y", 0)]] = True
    e_star, nu_star = (young, nu) if hypothesis == "plane_stress" else (young / (1 - nu**2), nu / (1 - nu))
    e11 = ((1 + eps) ** 2 - 1) / 2
    loads = LoadSet(mesh)
    loads.add_force(n_el, [(1 + eps) * e_star * e11 * height * WIDTH, 0.0])
    result = solve_static(Assembly(mesh, fixed), loads, StaticSettings(), length_scale=L)
    assert result.converged, result.message
    nodes = mesh.node_values(result.e)
    np.testing.assert_allclose(nodes[:, 0, 0], (1 + eps) * mesh.nodes[:, 0, 0], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(nodes[:, 0, 1], 0.0, atol=1e-14)
    np.testing.assert_allclose(nodes[:, 1, 0], 0.0, atol=1e-14)
    np.testing.assert_allclose(nodes[:, 1, 1], np.sqrt(1 - 2 * nu_star * e11), rtol=1e-12)


def test_one_free_element_has_only_the_three_rigid_zero_energy_modes():
    """Tangent of a single unsupported element (L/H = 20, nu = 0.3) at the reference, eigenvalues over the
    largest: 3 at roundoff (|x| < 1e-16), then 5.8e-4 (bending): rank 5 = 8 - 3. One Gauss point per term
    adds two hourglass modes (bending and an x-linear thickness stretch): rank 3."""
    def eigenvalues(quadrature):
        el = ElementType("beam2d_linear", quadrature=quadrature)
        mesh = straight_line(el, [0.0, 0.0], [L, 0.0], 1, Material(E, 0.3, 0.0),
                             Section("rectangle", 0.1, WIDTH))
        _, K, _ = Assembly(mesh, np.zeros(mesh.n_dof, bool)).internal(mesh.e_ref)
        ev = np.linalg.eigvalsh(K.toarray())
        return ev / ev.max()

    ev = eigenvalues(None)
    assert np.all(np.abs(ev[:3]) < 1e-12) and ev[3] == pytest.approx(5.833e-4, rel=1e-3), ev
    assert np.sum(np.abs(eigenvalues(ONE_POINT)) < 1e-12) == 5


@pytest.mark.parametrize("height", [SLENDER, THICK], ids=["slender", "thick"])
def test_clamped_cantilever_has_no_hourglass_mode(height):
    """16 elements, nu = 0.3: the reduced tangent at the reference is positive definite (smallest over largest
    eigenvalue measured 3.8e-8 slender, 2.4e-5 thick; the solver's singular-pivot threshold is 1e-13) and the
    static solve converges. One point per term: a zero eigenvalue (|min| / max < 1e-15) and the solver stops
    with "singular tangent"."""
    for quadrature, ok in ((None, True), (ONE_POINT, False)):
        mesh, asm = cantilever(height, 0.3, 16, quadrature=quadrature)
        _, K, _ = asm.internal(mesh.e_ref)
        ev = np.linalg.eigvalsh(K.toarray())
        loads = LoadSet(mesh)
        loads.add_force(16, [0.0, -tip_load(height)])
        result = solve_static(asm, loads, StaticSettings(), length_scale=L)
        if ok:
            assert ev.min() > 0 and ev.min() / ev.max() > 1e-9, ev[:3]
            assert result.converged, result.message
        else:
            assert abs(ev.min()) / ev.max() < 1e-14, ev[:3]
            assert not result.converged and "singular tangent" in result.message, result.message


def test_large_deflection_converges_to_the_elastica():
    """Slender (L/H = 100), nu = 0, tip force F = 3 EI / L^2 (tip at (1.4912, -1.2065) m, 0.6 L down):
    |tip - elastica| / L measured 3.29e-3, 2.64e-4, 4.2e-6 at 16, 32, 64 elements (beam2d_full with its
    Poisson remedy: 7.9e-3, 5.4e-4, 1.8e-5). The element carries shear (kappa = 1) that the elastica does
    not, of relative size 5e-5: the last figure is partly cancellation."""
    EI, EA = E * WIDTH * SLENDER**3 / 12, E * WIDTH * SLENDER
    force = 3 * EI / L**2
    reference = np.array(cantilever_tip(L, EI, EA, 0.0, -force))
    errors = []
    for n_el in (16, 32, 64):
        mesh, asm = cantilever(SLENDER, 0.0, n_el)
        loads = LoadSet(mesh)
        loads.add_force(n_el, [0.0, -force])
        result = solve_static(asm, loads, StaticSettings(), length_scale=L)
        assert result.converged, result.message
        errors.append(np.linalg.norm(mesh.node_values(result.e)[-1, 0] - reference) / L)
    assert errors[0] < 5e-3 and errors[1] < 5e-4 and errors[2] < 2e-5, errors
    assert errors[0] > 8 * errors[1], errors


RHO = 7850.0


def test_fibres_restrict_the_axial_deformation_when_nu_is_nonzero():
    """Publication V: the Poisson effect is kept in axial and transverse deformation, so fibres of fixed
    length stiffen the axial modes when nu != 0. Steel cantilever (L = 1 m, 1 cm x 1 cm, 8 elements),
    fibres at nodes 1..8: the first axial frequency rises by 4.455 % at nu = 0.3 (measured; 1/sqrt(1 - nu^2)
    - 1 = 4.83 % if the clamped root did not already hold the contraction there), by 1e-15 at nu = 0; the
    four lowest bending frequencies do not move (1e-8)."""
    for nu, rise in ((0.3, 4.455e-2), (0.0, 0.0)):
        mesh, asm = cantilever(0.01, nu, 8, length=1.0, rho=RHO)
        free = natural_modes(asm, k=12)
        fib = natural_modes(asm, k=12, G=models.fibre_jacobian(mesh, asm, range(1, mesh.n_nodes)))
        r = np.array([mesh.dof(j, "r", 0) for j in range(mesh.n_nodes)])

        def axial(modes, r=r):
            return (modes.shapes[:, r] ** 2).sum(axis=1) > (modes.shapes[:, r + 1] ** 2).sum(axis=1)

        assert fib.omegas[axial(fib)][0] / free.omegas[axial(free)][0] - 1 == pytest.approx(rise, abs=5e-4)
        np.testing.assert_allclose(fib.omegas[~axial(fib)][:4], free.omegas[~axial(free)][:4], rtol=1e-8)
