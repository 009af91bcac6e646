"""beam3243 small-deflection cantilevers: bending about both axes, axial stretch, torsion, Poisson locking.

Clamp: r, r_y, r_z fixed at the root node (the section held); r_x stays free -- fixing it would also force
zero axial strain at the root. Loads on r of the tip node (the centroid)."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static

L, H, T, E = 1.0, 0.02, 0.03, 2.1e11  # height along y, width along z
IY, IZ, A = T * H**3 / 12, H * T**3 / 12, H * T  # bending in the y direction uses T H^3 / 12


def tip_response(n_el, nu, material="svk", force=None, torque=None):
    el = ElementType("beam3243", law=material)
    m = straight_line(el, [0, 0, 0], [L, 0, 0], n_el, Material(E, nu, 7850.0), Section("rectangle", H, T))
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_y", "r_z") for i in range(3)]] = True
    loads = LoadSet(m)
    if force is not None:
        loads.add_force(n_el, force)
    if torque is not None:  # a couple about x: forces on the section's gradients (virtual work M dphi)
        loads.add_force(n_el, [0.0, 0.0, torque / 2], "r_y")
        loads.add_force(n_el, [0.0, -torque / 2, 0.0], "r_z")
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged, r.message
    return m.node_values(r.e)[n_el] - m.nodes[n_el]  # (vectors, components)


@pytest.mark.parametrize("direction, inertia", [(1, IY), (2, IZ)])
def test_bending_about_both_axes_converges_to_euler_bernoulli(direction, inertia):
    """nu = 0: measured ratios 0.9846 (4 elements) and 0.9992 (16) -- the mild shear locking ~1/(4 n^2)
    of the fully-parameterized beams (docs/studies/beam2d_full_convergence.md)."""
    force = np.zeros(3)
    force[direction] = 1.0
    ratio = {n: tip_response(n, 0.0, force=force)[0, direction] / (L**3 / (3 * E * inertia)) for n in (4, 16)}
    assert abs(ratio[16] - 1) < 1e-3 and abs(ratio[4] - 1) > 3 * abs(ratio[16] - 1), ratio


def test_axial_stretch_is_exact():
    u = tip_response(4, 0.0, force=[1.0, 0.0, 0.0])
    assert u[0, 0] == pytest.approx(L / (E * A), rel=1e-7)


def test_torsion_has_the_polar_moment_not_saint_venants_constant():
    """The section's linear displacement field cannot warp: the torsional stiffness is G I_p with
    I_p = H T (H^2 + T^2)/12, not G J. Saint-Venant's series for the rectangle gives J / I_p = 0.7228 here;
    the element's twist relative to M L / (G J) must equal that ratio (measured 0.7234 at 16 elements)."""
    G = E / 2
    b, h = min(H, T), max(H, T)
    J = h * b**3 / 3 * (1 - 192 / np.pi**5 * b / h * sum(np.tanh((2 * k + 1) * np.pi * h / (2 * b)) / (2 * k + 1) ** 5
                                                          for k in range(50)))
    ip = H * T * (H**2 + T**2) / 12
    u = tip_response(16, 0.0, torque=1.0)
    r_y = np.array([0.0, 1.0, 0.0]) + u[2]
    twist = np.arctan2(r_y[2], r_y[1])
    assert twist / (L / (G * J)) == pytest.approx(J / ip, rel=2e-3)


def test_poisson_locking_and_the_diagonal_remedy():
    """nu = 0.3 with St. Venant-Kirchhoff: the transverse strains locked by the linear section field stiffen
    bending by E_eff / E = (1 + nu)(1 - 2 nu)/(1 - nu) = 0.743 (measured 0.7424 at 16 elements). The
    Poisson-neglected diagonal D removes it (ratio as for nu = 0) -- by dropping Poisson's effect."""
    nu = 0.3
    ref = L**3 / (3 * E * IY)
    locked = tip_response(16, nu, force=[0, 1.0, 0])[0, 1] / ref
    assert locked == pytest.approx((1 + nu) * (1 - 2 * nu) / (1 - nu), rel=2e-3)
    diagonal = tip_response(16, nu, "diagonal", force=[0, 1.0, 0])[0, 1] / ref
    plain = tip_response(16, 0.0, force=[0, 1.0, 0])[0, 1] / ref
    assert diagonal == pytest.approx(plain, rel=1e-3)
