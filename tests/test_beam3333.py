"""beam3333 (quadratic spatial ANCF beam, 3 nodes x (r, r_y, r_z)) small-deflection cantilevers.

Clamp: r, r_y, r_z of the root node; loads on r of the tip node (Mesh.end_node). With the default reduced
2-point rule along x the element is Timoshenko's beam with shear coefficient 1 (the linear section field
has a constant shear strain): the tip deflection is P L^3 / (3 E I) + P L / (G A), which the element
reproduces at every mesh size (measured ratio 1 - 1.7e-9 from 1 to 16 elements); with the full 3-point rule
it shear-locks (measured ratios to the Timoshenko value 0.751 / 0.985 / 0.9995 at 1 / 4 / 16 elements,
bending in y with H = 0.02)."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static

L, H, T, E = 1.0, 0.02, 0.03, 2.1e11  # height along y, width along z
IY, IZ, A = T * H**3 / 12, H * T**3 / 12, H * T


def tip_response(n_el, nu=0.0, material="svk", force=None, torque=None, n_x=None):
    quadrature = None if n_x is None else {"continuum": [n_x, 3, 3]}
    el = ElementType("beam3333", quadrature=quadrature, law=material)
    m = straight_line(el, [0, 0, 0], [L, 0, 0], n_el, Material(E, nu, 7850.0), Section("rectangle", H, T))
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_y", "r_z") for i in range(3)]] = True
    loads, tip = LoadSet(m), m.end_node
    assert tip == 2 * n_el
    if force is not None:
        loads.add_force(tip, force)
    if torque is not None:  # a couple about x: the generalized forces of the shear stress G theta' (-z, y) of
        # unwarped torsion, on r_y int y^2 dA / I_p and on r_z int z^2 dA / I_p of the torque (an equal split
        # would also shear the section in its plane when H != T)
        loads.add_force(tip, [0.0, 0.0, torque * H**2 / (H**2 + T**2)], "r_y")
        loads.add_force(tip, [0.0, -torque * T**2 / (H**2 + T**2), 0.0], "r_z")
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged, r.message
    return m.node_values(r.e)[tip] - m.nodes[tip]


def timoshenko(inertia, nu=0.0):
    return L**3 / (3 * E * inertia) + L / (E / (2 * (1 + nu)) * A)


@pytest.mark.parametrize("direction, inertia", [(1, IY), (2, IZ)])
@pytest.mark.parametrize("n_el", [1, 4])
def test_reduced_integration_gives_timoshenko_with_unit_shear_coefficient(direction, inertia, n_el):
    force = np.zeros(3)
    force[direction] = 1.0
    u = tip_response(n_el, force=force)
    assert u[0, direction] / timoshenko(inertia) == pytest.approx(1.0, abs=1e-7)
    # the shear part is visible: Euler-Bernoulli alone is off by 3 E I / (G A L^2) (2e-4, 4.5e-4 here)
    assert u[0, direction] / (L**3 / (3 * E * inertia)) - 1 > 1e-4


def test_full_integration_shear_locks():
    """3 points along x: locking that vanishes with mesh refinement, while 2 points are exact at once."""
    ratio = {n: tip_response(n, force=[0, 1.0, 0], n_x=3)[0, 1] / timoshenko(IY) for n in (1, 4, 16)}
    assert ratio[1] < 0.8 and 0.98 < ratio[4] < 0.99 and abs(ratio[16] - 1) < 1e-3, ratio


def test_reduced_integration_has_no_spurious_zero_energy_mode():
    """Free mesh, default 2 x 3 x 3 rule: exactly the 6 rigid-body modes (1 point along x has 15 / 27)."""
    for n_el in (1, 3):
        for n_x, expected in ((2, 6), (1, 15 if n_el == 1 else 27)):
            el = ElementType("beam3333", None, {"continuum": [n_x, 3, 3]})
            m = straight_line(el, [0, 0, 0], [L, 0, 0], n_el, Material(E, 0.3, 7850.0), Section("rectangle", H, T))
            _, K, _ = Assembly(m, np.zeros(m.n_dof, bool)).internal(m.e_ref)
            ev = np.linalg.eigvalsh(K.toarray())
            assert (np.abs(ev) < 1e-9 * ev.max()).sum() == expected, (n_el, n_x)


def test_axial_stretch_is_exact():
    assert tip_response(2, force=[1.0, 0.0, 0.0])[0, 0] == pytest.approx(L / (E * A), rel=1e-7)


def test_torsion_is_the_polar_moment():
    """No warping: twist = M L / (G I_p), I_p = H T (H^2 + T^2) / 12 (Saint-Venant's J is 0.72 I_p here)."""
    G = E / 2
    ip = H * T * (H**2 + T**2) / 12
    u = tip_response(4, torque=1.0)
    r_y = np.array([0.0, 1.0, 0.0]) + u[1]  # vectors r, r_y, r_z
    assert np.arctan2(r_y[2], r_y[1]) / (L / (G * ip)) == pytest.approx(1.0, rel=1e-6)


def test_poisson_locking_and_the_diagonal_remedy():
    """nu = 0.3, St. Venant-Kirchhoff: bending stiffened by about (1 + nu)(1 - 2 nu)/(1 - nu) = 0.743 (the
    locked transverse strains; measured 0.7430 of the Timoshenko value); the diagonal D gives Timoshenko."""
    nu = 0.3
    locked = tip_response(4, nu, force=[0, 1.0, 0])[0, 1] / timoshenko(IY, nu)
    assert locked == pytest.approx((1 + nu) * (1 - 2 * nu) / (1 - nu), rel=2e-3)
    diagonal = tip_response(4, nu, "diagonal", force=[0, 1.0, 0])[0, 1] / timoshenko(IY, nu)
    assert diagonal == pytest.approx(1.0, abs=1e-6)
