"""Publication III's claim: the Simo-Vu-Quoc energy inside ANCF (beam2d_svq) converges like the geometrically
exact element (geb2d) when the interpolation orders of the section angle match (linear in both).

Cantilever L = 1 m, width 0.05 m, E = 2e11 Pa, nu = 0.3, k_s Cowper's; the set-up of the locking study
(benchmarks/locking.py)."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.models import cantilever, cowper

LENGTH, YOUNG, WIDTH, NU = 1.0, 2.0e11, 0.05, 0.3


def tip(variant, options, n_el, height, P):
    mesh, asm = cantilever(ElementType(variant, options), n_el, LENGTH, Material(YOUNG, NU, 7800.0),
                           Section("rectangle", height, WIDTH), axial_slope=False)
    loads = LoadSet(mesh)
    loads.add_force(mesh.end_node, [0.0, -P])
    r = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
    assert r.converged, r.message
    return mesh.node_values(r.e)[mesh.end_node, 0, :2]


@pytest.mark.parametrize("height", [0.01, 0.2])
def test_small_deflection_equals_the_geometrically_exact_beam(height):
    """Linear regime (tip deflection 1e-6 L): beam2d_svq with Gamma2 linear between its Gauss tying points and
    geb2d with reduced integration give the same tip deflection at every mesh (measured relative difference
    9e-10 at 1 element, 4e-13 at 8: the deflection's own nonlinearity), both 1 - 1/(4 n^2) of Timoshenko."""
    P = 1e-6 * 3 * YOUNG * WIDTH * height**3 / 12
    for n in (1, 2, 4, 8):
        a, b = tip("beam2d_svq", {"shear": "linear"}, n, height, P), tip("geb2d", {}, n, height, P)
        assert a[1] / b[1] - 1 == pytest.approx(0.0, abs=3e-9), n


def test_large_deflection_converges_at_the_same_rate():
    """H/L = 0.2, P L^2/EI = 10, tip error vs Reissner's shearable elastica, measured at 4/8/16/32 el:
    svq linear 2.0e-2 3.1e-3 7.2e-4 1.8e-4; geb2d 5.5e-3 1.5e-3 3.8e-4 9.6e-5 (both second order, svq
    within a factor 2 of geb2d from 16 elements on, worse on coarse meshes); svq direct 2.2e-2 4.4e-3 1.4e-3
    5.3e-4: sampled pointwise, Gamma2 converges at about first order here -- the linear interpolation is the
    remedy that matters at large deflection (in the linear regime both agree, see benchmarks/locking.py)."""
    H = 0.2
    EI, EA = YOUNG * WIDTH * H**3 / 12, YOUNG * WIDTH * H
    GAs = cowper(NU) * YOUNG / (2 * (1 + NU)) * WIDTH * H
    P = 10.0 * EI / LENGTH**2
    ref = np.array(cantilever_tip(LENGTH, EI, EA, 0.0, -P, GAs=GAs))
    err = {key: [np.linalg.norm(tip(v, o, n, H, P) - ref) for n in (8, 16, 32)]
           for key, v, o in (("svq", "beam2d_svq", {"shear": "linear"}), ("geb", "geb2d", {}),
                             ("direct", "beam2d_svq", {"shear": "direct"}))}
    for key in ("svq", "geb"):
        e = err[key]
        assert e[1] / e[2] > 3.5, (key, e)
    assert err["svq"][2] < 2.5 * err["geb"][2], err
    assert err["direct"][2] > 2.5 * err["svq"][2] and err["direct"][1] / err["direct"][2] < 3.0, err
