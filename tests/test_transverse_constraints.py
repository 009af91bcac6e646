"""The transverse-fibre constraint |r_y| - 1 = 0 at the nodes (thesis eq. 3.13, Publication V) on beam2d_full.

What the study (benchmarks/transverse_constraints.py, docs/studies/transverse_constraints.md) found, as
assertions: on a slender, coarsely meshed cantilever the fibres remove the thickness-stretch modes, whose
cut-off sqrt(12 E' / rho) / H is then replaced by the shear cut-off sqrt(12 G / rho) / H, only sqrt(E' / G)
lower; where the axial mode is the highest (thick beam) they change nothing; the bending frequencies do not
move; the constraint holds in a large-motion dynamic run; and without it the nodal fibres of a bent element
lengthen by theta^2 / 12 (the mechanism by which the constraint changes the model under large curvature).

Steel cantilevers (E = 2.07e11 Pa, rho = 7850 kg/m^3, L = 1 m, width 0.01 m), clamp r, r_x, r_y at node 0,
fibres at nodes 1..n (node 0's r_y is fixed already).
"""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.constraints import ConstraintError, Constraints, transverse_fibres
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models

E, RHO, L, WIDTH = 2.07e11, 7850.0, 1.0, 0.01
SLENDER, THICK = 0.01, 0.1


def cantilever(height: float, nu: float, n_el: int, young: float = E, width: float = WIDTH):
    return models.cantilever(ElementType("beam2d_full"), n_el, L, Material(young, nu, RHO),
                             Section("rectangle", height=height, width=width))


def both(height: float, nu: float, n_el: int, k: int = 4):
    mesh, asm = cantilever(height, nu, n_el)
    return natural_modes(asm, k=k), natural_modes(asm, k=k, G=models.fibre_jacobian(mesh, asm, range(1, mesh.n_nodes)))


def test_fibres_replace_the_thickness_cutoff_by_the_shear_cutoff_on_a_slender_coarse_mesh():
    """L/H = 100, nu = 0.3 (plane stress), 8 elements (l_e = 12.5 H). Without the fibres the highest mode is
    the thickness stretch: omega_max = 1.8681e6 rad/s, +0.18 % above sqrt(12 E / ((1 - nu^2) rho)) / H =
    1.8647e6. With them it is the shear mode: 1.1223e6, +1.7 % above sqrt(12 G / rho) / H = 1.1034e6. The
    ratio, measured 1.6646 (the spread drops by the same factor), is bounded by sqrt(E' / G) = sqrt(2 / (1 -
    nu)) = 1.690: that is all the constraint can buy."""
    free, fib = both(SLENDER, 0.3, 8)
    thickness = np.sqrt(12 * E / ((1 - 0.3**2) * RHO)) / SLENDER
    shear = np.sqrt(12 * E / (2 * 1.3) / RHO) / SLENDER
    assert free.omega_max / thickness - 1 == pytest.approx(1.8e-3, abs=1e-3)
    assert fib.omega_max / shear - 1 == pytest.approx(1.7e-2, abs=3e-3)
    ratio = free.omega_max / fib.omega_max
    assert 1.64 < ratio < 1.69, ratio  # measured 1.6646
    assert ratio < np.sqrt(2 / 0.7)  # the bound: thickness over shear cut-off
    assert free.spread / fib.spread == pytest.approx(ratio, rel=1e-8)


def test_fibres_buy_nothing_where_the_axial_mode_is_the_highest():
    """L/H = 10, nu = 0, 8 elements (l_e = 1.25 H, below the crossover l_e ~ 2.76 H): the highest mode is the
    axial one, 9.549 c / l_e = 3.923e5 rad/s, whatever the fibres do (ratio measured 1 + 1e-15)."""
    free, fib = both(THICK, 0.0, 8)
    assert free.omega_max / fib.omega_max == pytest.approx(1.0, abs=1e-9)
    assert free.omega_max / (np.sqrt(E / RHO) * 8 / L) == pytest.approx(9.549, abs=2e-3)


def axial_mask(modes, mesh) -> np.ndarray:
    """Modes whose axial (x) centreline displacement dominates the transverse (y) one."""
    r = np.array([mesh.dof(j, "r", 0) for j in range(mesh.n_nodes)])
    return (modes.shapes[:, r] ** 2).sum(axis=1) > (modes.shapes[:, r + 1] ** 2).sum(axis=1)


@pytest.mark.parametrize("height, nu", [(SLENDER, 0.0), (SLENDER, 0.3), (THICK, 0.3)])
def test_fibres_leave_the_bending_frequencies_alone(height, nu):
    """The lowest bending modes (4 on the slender beam, 3 of the lowest 4 on the thick one, whose third is
    axial) move by at most 1e-8 relative (measured 3e-11 .. 4e-11 on the slender beam, 1.5e-13 on the thick
    one: the roundoff of the shift-invert solve);
    linearized about the straight beam, the constraint only blocks the thickness stretch, which bending does
    not use. The axial mode among them does move (next test)."""
    mesh, _ = cantilever(height, nu, 8)
    free, fib = both(height, nu, 8)
    bending = ~axial_mask(free, mesh)
    assert bending.sum() == (4 if height == SLENDER else 3)
    assert np.array_equal(bending, ~axial_mask(fib, mesh))
    np.testing.assert_allclose(fib.omegas[bending], free.omegas[bending], rtol=1e-8)


def test_with_nu_the_fibres_stiffen_the_axial_modes():
    """nu = 0.3: the nodes can no longer contract across the height, so the first axial frequency rises
    by 4.62 % (measured; 1/sqrt(1 - nu^2) - 1 = 4.83 % if nowhere could), Publication V's "restriction of
    axial deformation when nu != 0". With nu = 0 it is unchanged (measured 5e-14)."""
    def first_axial(modes, mesh):
        return modes.omegas[axial_mask(modes, mesh)][0]

    for nu, rise in ((0.3, 4.62e-2), (0.0, 0.0)):
        mesh, asm = cantilever(SLENDER, nu, 8)
        free = natural_modes(asm, k=12)
        fib = natural_modes(asm, k=12, G=models.fibre_jacobian(mesh, asm, range(1, mesh.n_nodes)))
        assert first_axial(fib, mesh) / first_axial(free, mesh) - 1 == pytest.approx(rise, abs=5e-4)


def test_a_fibre_at_the_clamped_node_is_refused_as_redundant():
    mesh, asm = cantilever(SLENDER, 0.3, 4)
    with pytest.raises(ValueError, match="redundant constraints: G has 5 rows but rank 4"):
        natural_modes(asm, G=models.fibre_jacobian(mesh, asm, range(mesh.n_nodes)))
    cs = Constraints(mesh.n_dof)
    transverse_fibres(cs, mesh)
    with pytest.raises(ConstraintError, match="fibre node 0 acts only on fixed coordinates"):
        cs.check(mesh.e_ref, asm.free)


SOFT = 2e8  # the flexible pendulum's modulus (1 cm x 1 cm section)


@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear"])
def test_pendulum_keeps_the_fibres_at_unit_length_while_the_free_ones_stretch(variant):
    """A pendulum of 4 elements (1 m, 1 cm x 1 cm, E = 2e8 Pa, nu = 0.3; pinned, released horizontal under
    gravity, 0.3 s, h = 1e-3, rho_inf = 0.8): with the fibres at every node (all are free: the pin holds r
    only), max | |r_y| - 1 | at the nodes over every step <= 1e-10 (measured 2.2e-16 for both variants);
    without them the fibres stretch (measured 5.4e-3 for beam2d_full, the mechanism of the next test, and
    6.7e-3 for beam2d_linear) and the tip ends 0.061 m (beam2d_full) and 0.085 m (beam2d_linear) away
    (measured): on so coarse a mesh the constraint changes the model."""
    worst, tips = {}, {}
    for fibres in (False, True):
        mesh, asm, loads, cs = models.pendulum(ElementType(variant), 4, Material(SOFT, 0.3, RHO),
                                               Section("rectangle", height=0.01, width=0.01), L, fibres)
        ry = np.array([[mesh.dof(k, "r_y", i) for i in range(2)] for k in range(mesh.n_nodes)])
        seen = []

        def record(st, info, seen=seen, ry=ry):
            seen.append(np.abs(np.linalg.norm(st.q[ry], axis=1) - 1).max())

        r = integrate(asm, loads, cs, DynamicSettings(t_end=0.3, h=1e-3, rho_inf=0.8), record=record)
        assert r.converged and r.rejected_steps == 0, r.message
        assert len(seen) == r.steps + 1
        worst[fibres], tips[fibres] = max(seen), mesh.node_values(r.state.q)[-1, 0]
    assert worst[True] <= 1e-10, worst
    assert worst[False] > 2e-3, worst
    assert np.linalg.norm(tips[True] - tips[False]) > 0.03, tips


def test_unconstrained_nodal_fibres_lengthen_by_theta_squared_over_12_in_large_bending():
    """Soft cantilever (1 cm x 1 cm, E = 2e8 Pa, nu = 0) under a 0.5 N tip force: a large deflection.
    Linear interpolation between two unit fibres at an angle theta shortens them in between; the element
    keeps the average length by lengthening the nodal fibres: |r_y| - 1 = theta^2 / 12 - H^2 kappa^2 / 12
    (the second term: the bending strain's own thinning), measured ratio 0.989 at x = L / 4 on 16
    elements. The fibre constraint forbids exactly this, so under large curvature it stiffens the coarse
    element (an O((kappa l_e)^2) change of the model that vanishes with refinement)."""
    mesh, asm = cantilever(0.01, 0.0, 16, young=SOFT, width=0.01)
    loads = LoadSet(mesh)
    loads.add_force(16, [0.0, -0.5])
    res = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert res.converged, res.message
    ry = mesh.node_values(res.e)[:, 2]
    theta = np.diff(np.unwrap(np.arctan2(ry[:, 1], ry[:, 0])))
    k = 4
    kappa = (theta[k - 1] + theta[k]) / 2 / (L / 16)
    predicted = (theta[k - 1] ** 2 + theta[k] ** 2) / 24 - 0.01**2 * kappa**2 / 12
    stretch = np.linalg.norm(ry[k]) - 1
    assert stretch > 5e-4  # a real stretch (measured 7.2e-4), not roundoff
    assert stretch / predicted == pytest.approx(0.989, abs=0.01)
