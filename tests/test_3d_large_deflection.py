"""Spatial large deflections out of the plane, compared between converged runs of different variants.

1. Bathe & Bolourchi's 45-degree bend (Int. J. Numer. Meth. Eng. 14 (1979); Simo & Vu-Quoc, Comput. Methods
   Appl. Mech. Eng. 58 (1986) sec. 7.2): an eighth of a circle, R = 100, in the x-y plane, unit
   square section, E = 1e7, nu = 0, clamped at the root, tip load P = 600 along z (out of the plane): bending
   about both axes coupled with torsion. beam3243 (cubic, slow convergence from its shear locking ~ (L_e/H)^2)
   and beam3333 (quadratic, reduced integration) are the same continuum model (St. Venant-Kirchhoff, linear
   section field, nu = 0), so their converged tips must agree to discretization error. Tolerance: the
   difference of beam3243's two finest levels (64 and 128 elements: measured 5.8e-3; it converges at rate
   2, so its error at 128 is about a third of that). Measured: |beam3333(32) - beam3243(128)| = 1.4e-3,
   |beam3333(32) - beam3333(16)| = 1.9e-3; tip (47.143, 15.685, 53.477) against Simo & Vu-Quoc's
   (47.23, 15.79, 53.37) -- a different (shear-deformable, inextensible-section) model, checked to 0.2 only.
   cable3d has no torsional stiffness and cannot carry this load as a beam does; it is not compared here.

2. A straight cantilever (L = 1, square section H = 0.01, nu = 0) under a tip force along y (2 EI/L^2) and a
   mid-span force along z (12 EI/L^2): a non-planar deformed line. With an isotropic section and forces
   through the centre line the torsional moment vanishes along the whole rod (Kirchhoff: M.t is constant
   and zero at the free end), so the torsion-free cable3d is a valid reference for the beams' centre line.
   beam3333 (32, 64 elements), beam3243 (128, 256) and cable3d (32, 64); tolerances from the measured
   level differences (beam3243: 2.3e-5, beam3333 3.5e-6, cable3d 4.8e-6). Between the beams and
   the cable there is also a physical difference: the cable's curvature and axial strain are the centre
   line's, the continuum beams' come from a strained section (shear and stretch couplings) -- measured
   about 0.9 (H/L)^2 L at mid-span for H = 0.02 and 0.01 (it scales with H^2), so that comparison allows
   (H/L)^2 L more. Measured: |beam3333(64) - beam3243(256)| = 6.5e-6 (tip), 6.4e-6 (mid-span),
   |cable3d(64) - beam3333(64)| = 5.2e-5 (tip), 9.3e-5 (mid-span).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static


def _solve(m, variant, loads, length):
    fixed = np.zeros(m.n_dof, bool)
    clamp = ("r", "r_x") if variant == "cable3d" else ("r", "r_y", "r_z")
    fixed[[m.dof(0, v, i) for v in clamp for i in range(3)]] = True
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(), length_scale=length)
    assert r.converged, r.message
    return m.node_values(r.e)[:, 0]


R, P = 100.0, 600.0


@cache
def bend_tip(variant, n_el):
    m = circular_arc(ElementType(variant), [0.0, R], R, -np.pi / 2, -np.pi / 4, n_el, Material(1.0e7, 0.0, 1.0),
                     Section("rectangle", 1.0, 1.0))
    loads = LoadSet(m)
    loads.add_force(m.end_node, [0.0, 0.0, P])
    return _solve(m, variant, loads, R)[m.end_node]


def test_45_degree_bend_beam3333_equals_beam3243():
    tol = np.linalg.norm(bend_tip("beam3243", 128) - bend_tip("beam3243", 64))
    assert 1e-3 < tol < 1e-2  # the measured convergence this tolerance stands on
    assert np.linalg.norm(bend_tip("beam3333", 32) - bend_tip("beam3243", 128)) < tol
    assert np.linalg.norm(bend_tip("beam3333", 32) - bend_tip("beam3333", 16)) < tol
    # a coarse beam3243 mesh is far off: the comparison can fail
    assert np.linalg.norm(bend_tip("beam3243", 16) - bend_tip("beam3243", 128)) > 50 * tol
    np.testing.assert_allclose(bend_tip("beam3333", 32), [47.23, 15.79, 53.37], atol=0.2)


L, H, E = 1.0, 0.01, 2.1e11
EI = E * H**4 / 12


@cache
def cantilever(variant, n_el):
    """(tip, mid-span) positions of the straight cantilever with the tip force along y and the mid-span force
    along z."""
    m = straight_line(ElementType(variant), [0, 0, 0], [L, 0, 0], n_el, Material(E, 0.0, 7850.0),
                      Section("rectangle", H, H))
    mid = int(np.argmin(np.abs(m.nodes[:, 0, 0] - L / 2)))
    loads = LoadSet(m)
    loads.add_force(m.end_node, [0.0, 2 * EI / L**2, 0.0])
    loads.add_force(mid, [0.0, 0.0, 12 * EI / L**2])
    r = _solve(m, variant, loads, L)
    return r[m.end_node], r[mid]


LEVELS = {"beam3333": (32, 64), "beam3243": (128, 256), "cable3d": (32, 64)}


def _level_difference(variant):
    coarse, fine = (cantilever(variant, n) for n in LEVELS[variant])
    return max(np.linalg.norm(a - b) for a, b in zip(coarse, fine))


def _converged(variant):
    return cantilever(variant, LEVELS[variant][1])


def test_straight_cantilever_deforms_out_of_its_plane():
    tip, mid = _converged("beam3333")
    assert tip[1] > 0.3 and tip[2] > 0.6 and mid[2] > 0.25  # large, and along both y and z
    normal = np.cross(tip, mid)  # not in a plane through the root's tangent
    assert abs(normal[0]) / np.linalg.norm(normal) > 0.05


def test_straight_cantilever_beam3333_equals_beam3243():
    tol = _level_difference("beam3243") + _level_difference("beam3333")
    assert tol < 1e-4
    for a, b in zip(_converged("beam3333"), _converged("beam3243")):
        assert np.linalg.norm(a - b) < tol


@pytest.mark.parametrize("beam", ["beam3333", "beam3243"])
def test_straight_cantilever_cable3d_equals_the_beams_centre_line(beam):
    tol = _level_difference("cable3d") + _level_difference(beam) + (H / L) ** 2 * L
    for a, b in zip(_converged("cable3d"), _converged(beam)):
        assert np.linalg.norm(a - b) < tol
    coarse = cantilever("cable3d", 4)
    assert max(np.linalg.norm(a - b) for a, b in zip(coarse, _converged(beam))) > 10 * tol
