"""cable3d against cable2d (planar deformation in a tilted plane) and against beam theory out of plane."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static

L, N_EL = 2.0, 16
MATERIAL = Material(2.07e11, 0.0, 7850.0)
SECTION = Section("circle", diameter=0.05)
EI = MATERIAL.E * SECTION.inertia


def cantilever(variant, options, start, end, force, up=(0.0, 0.0, 1.0)):
    el = ElementType(variant, options)
    m = straight_line(el, start, end, N_EL, MATERIAL, SECTION, up=up) if el.dim == 3 else \
        straight_line(el, start, end, N_EL, MATERIAL, SECTION)
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_x") for i in range(el.dim)]] = True
    asm = Assembly(m, fixed)
    loads = LoadSet(m)
    loads.add_force(N_EL, force)
    r = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert r.converged, r.message
    return m, r


@pytest.mark.parametrize("load", [0.5, 3.0, 8.0])
def test_planar_deflection_in_a_tilted_plane_equals_cable2d(load):
    """The plane spanned by the axis and a load turned by 0.6 rad about it: cable3d (material curvature)
    must give exactly cable2d's large deflection in that plane."""
    P = load * EI / L**2
    m2, r2 = cantilever("cable2d", {"axial_strain": "biot", "curvature": "material"}, [0, 0], [L, 0], [0, -P])
    tip2 = m2.node_values(r2.e)[N_EL, 0]
    phi = 0.6
    direction = np.array([0.0, np.cos(phi), np.sin(phi)])
    m3, r3 = cantilever("cable3d", {"axial_strain": "biot", "curvature": "material"}, [0, 0, 0], [L, 0, 0],
                        -P * direction)
    tip3 = m3.node_values(r3.e)[N_EL, 0]
    np.testing.assert_allclose(tip3, [tip2[0], 0, 0] + tip2[1] * direction, atol=1e-10 * L)


def test_small_out_of_plane_deflection_and_both_bending_planes():
    """Axis along (1, 1, 1)/sqrt(3), tip force normal to it: PL^3/(3EI) plus the shear-free axial part 0."""
    axis = np.ones(3) / np.sqrt(3)
    normal = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    P = 1e-6 * 3 * EI / L**3 * L
    for opts in ({"curvature": "cubed"}, {"curvature": "material"}):
        m, r = cantilever("cable3d", opts, [0, 0, 0], L * axis, P * normal)
        u = m.node_values(r.e)[N_EL, 0] - m.nodes[N_EL, 0]
        assert u @ normal == pytest.approx(P * L**3 / (3 * EI), rel=1e-6)
        assert abs(u @ np.cross(axis, normal)) < 1e-9 * abs(u @ normal)


def test_cantilever_frequencies_come_in_pairs():
    el = ElementType("cable3d")
    m = straight_line(el, [0, 0, 0], [1.0, 0, 0], N_EL, MATERIAL, Section("circle", diameter=0.01))
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_x") for i in range(3)]] = True
    modes = natural_modes(Assembly(m, fixed), k=4)
    section = Section("circle", diameter=0.01)
    w1 = 1.875104069**2 * np.sqrt(MATERIAL.E * section.inertia / (MATERIAL.rho * section.area))
    np.testing.assert_allclose(modes.omegas[:2], [w1, w1], rtol=1e-6)  # the two bending planes
