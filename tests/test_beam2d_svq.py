"""beam2d_svq: the Simo-Vu-Quoc energy inside the fully-parameterized ANCF beam (Publication III).

References computed here: Timoshenko's tip deflection P L^3/(3 E I) + P L/(k_s G A) (Cowper's k_s), and
Reissner's shearable elastica (ancfgen/study/elastica.py with GAs = k_s G A, solve_bvp). Clamp: r, r_y and
the transverse component of r_x at the root (the section and the tangent's direction held; fixing all of r_x
would also force zero axial strain there)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models
from ancfgen.study.elastica import cantilever_tip

L, T, E, NU = 1.0, 0.05, 2.0e11, 0.3
G = E / (2 * (1 + NU))
KS = models.cowper(NU)


def cantilever(n_el, height, shear="linear", transverse="energy"):
    el = ElementType("beam2d_svq", {"shear": shear, "transverse": transverse})
    return models.cantilever(el, n_el, L, Material(E, NU, 7800.0), Section("rectangle", height, T), axial_slope=False)


def tip_position(n_el, height, load, shear="linear"):
    mesh, asm = cantilever(n_el, height, shear)
    loads = LoadSet(mesh)
    loads.add_force(mesh.n_nodes - 1, load)
    r = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert r.converged, r.message
    return mesh.node_values(r.e)[-1, 0]


def timoshenko(height, P):
    I, A = T * height**3 / 12, T * height
    return P * L**3 / (3 * E * I) + P * L / (KS * G * A)


@pytest.mark.parametrize("shear", ["linear", "direct"])
@pytest.mark.parametrize("height", [0.01, 0.2])
def test_small_deflection_converges_at_second_order_to_timoshenko(height, shear):
    """Measured ratios (slender, linear shear): 0.750 0.9375 0.98438 0.99609 (1, 2, 4, 8 el) = 1 - 1/(4 n^2),
    like the linear geometrically exact beam (the section angle, from r_y, is linear per element); thick
    (H/L = 0.2): 0.757 0.939 0.985 0.996. No slenderness dependence: no shear locking."""
    P = 1e-6 * E * T * height**3 / 12
    ref = timoshenko(height, P)
    err = [abs(-tip_position(n, height, [0.0, -P], shear)[1] / ref - 1) for n in (2, 4, 8, 16)]
    orders = np.log2(np.array(err[:-1]) / err[1:])
    assert err[-1] < 1.5e-3, err
    assert np.all((orders > 1.8) & (orders < 2.2)), orders


def test_axial_stretch_is_exact():
    P = 1e-4 * E * 0.05 * T
    x = tip_position(3, 0.05, [P, 0.0])[0]
    assert x - L == pytest.approx(P * L / (E * 0.05 * T), rel=1e-9)


@pytest.mark.parametrize("load", [3.0, 10.0])
def test_large_deflection_converges_to_reissners_shearable_elastica(load):
    """P L^2/EI = 3 and 10, H/L = 0.05: tip error / L vs the shearable, extensible elastica. Measured at
    4/8/16/32/64 elements, load 3: 5.3e-2 4.9e-3 5.8e-4 1.2e-4 2.9e-5; load 10: 9.8e-2 1.2e-2 1.2e-3 2.0e-4
    4.8e-5 -- second order once the mesh resolves the deflection (shear = direct: within 20 % of these)."""
    H = 0.05
    EI, EA, GAs = E * T * H**3 / 12, E * T * H, KS * G * T * H
    P = load * EI / L**2
    ref = np.array(cantilever_tip(L, EI, EA, 0.0, -P, GAs=GAs))
    err = [np.linalg.norm(tip_position(n, H, [0.0, -P]) - ref) / L for n in (16, 32, 64)]
    assert err[-1] < 1e-4, err
    assert err[0] / err[1] > 3.5 and err[1] / err[2] > 3.5, err


def _pendulum_tip(n_el, transverse):
    """Pendulum (1 m, 1 cm x 1 cm, E = 2e8 Pa) pinned at node 0, released horizontal, 0.2 s, h = 1e-3;
    the fibres |r_y| - 1 = 0 at every node when transverse = none. Returns (tip, max | |r_y| - 1 |)."""
    mesh, asm, loads, cs = models.pendulum(ElementType("beam2d_svq", {"transverse": transverse}), n_el,
                                           Material(2.0e8, 0.3, 7800.0), Section("rectangle", height=0.01, width=0.01),
                                           fibres=transverse == "none")
    ry = np.array([[mesh.dof(k, "r_y", i) for i in range(2)] for k in range(mesh.n_nodes)])
    seen = []
    r = integrate(asm, loads, cs, DynamicSettings(t_end=0.2, h=1e-3, rho_inf=0.8),
                  record=lambda st, info: seen.append(np.abs(np.linalg.norm(st.q[ry], axis=1) - 1).max()))
    assert r.converged, r.message
    return mesh.node_values(r.state.q)[-1, 0], max(seen)


def test_fibre_constraints_replace_the_transverse_energy():
    """transverse = none leaves |r_y| without stiffness; the constraints (eq. 3.13) hold it to round-off.
    With the energy instead, bent elements lengthen r_y (the interpolated section direction depends on the
    nodal lengths, so stretching relieves bending): measured max | |r_y| - 1 | = 5.4e-3 at 4 elements
    (converged in h). The two models' tips differ by 3.1e-3 / 1.6e-4 / 6.6e-6 m at 4 / 8 / 16 elements:
    the difference is a discretization effect that vanishes at about fourth order."""
    tip_c, worst_c = _pendulum_tip(4, "none")
    tip_e, worst_e = _pendulum_tip(4, "energy")
    tip_c8, _ = _pendulum_tip(8, "none")
    tip_e8, _ = _pendulum_tip(8, "energy")
    assert worst_c <= 1e-10 and worst_e > 1e-3, (worst_c, worst_e)
    d4, d8 = np.linalg.norm(tip_c - tip_e), np.linalg.norm(tip_c8 - tip_e8)
    assert d8 < 5e-4 and d8 < d4 / 8, (d4, d8)


def test_rigid_rotation_costs_no_energy_and_a_curved_reference_is_stress_free():
    """Every term subtracts its reference value: a quarter circle is unstressed; rotated by 1 rad, too."""
    from ancfgen.model.mesh import circular_arc
    el = ElementType("beam2d_svq")
    mesh = circular_arc(el, [0.0, 0.0], 2.0, 0.0, math.pi / 2, 6, Material(E, NU, 7800.0),
                        Section("rectangle", 0.05, T))
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    c, s = math.cos(1.0), math.sin(1.0)
    rot = np.array([[c, -s], [s, c]])
    e = (mesh.nodes @ rot.T).reshape(-1) + np.tile([0.3, -0.2] + [0.0] * 4, mesh.n_nodes)
    for state in (mesh.e_ref, e):
        Q, _, W = asm.internal(state, tangent=False, energy=True)
        assert abs(W) < 1e-18 * E and np.abs(Q).max() < 1e-6
