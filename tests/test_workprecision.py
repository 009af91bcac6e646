"""The pieces of the work-precision bench (ancfgen/bench/workprecision*.py): its references, its models and its
bookkeeping, checked against independent solves. Nothing here is timed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ancfgen.bench import workprecision_common as wc
from ancfgen.bench import workprecision_sweeps as ws
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip


def _tip(model: wc.StaticModel, point: wc.StaticPoint) -> np.ndarray:
    (_, _, ok, tip, msg), = wc.static_repeat(wc.StaticPoint(point.load, point.n_el, (model,), point.angle,
                                                                  point.dim))
    assert ok, msg
    return tip


def test_rotated_elastica_is_the_planar_one_turned_about_x():
    a = 0.7
    x, y = cantilever_tip(wc.L, wc.EI, wc.EA, 0.0, -10.0 * wc.EI / wc.L**2)
    tip = wc.elastica_tip(10.0, angle=a, dim=3)
    np.testing.assert_allclose(tip, [x, y * math.cos(a), y * math.sin(a)], rtol=0, atol=1e-14)
    # the load is turned the same way: the tip displacement's transverse part is parallel to the load
    load = wc.tip_load(wc.StaticPoint(10.0, 4, (), a, 3))
    assert abs(tip[1] * load[2] - tip[2] * load[1]) < 1e-12 * np.linalg.norm(load)


def test_spatial_cable_under_the_turned_load_is_the_planar_cable_turned():
    """cable3d (biot, material) along x under the turned load = cable2d of the same options and quadrature in
    its plane, turned: the rotated planar problem is exact for the 3D code, mesh by mesh."""
    a, n = ws.ANGLE, 8
    tip3 = _tip(ws.SPATIAL[0], wc.StaticPoint(10.0, n, (), a, 3))
    tip2 = _tip(ws.cable_model("biot", "material", 5, 4), wc.StaticPoint(10.0, n, ()))
    np.testing.assert_allclose(tip3, [tip2[0], tip2[1] * math.cos(a), tip2[1] * math.sin(a)], rtol=0,
                               atol=1e-10 * wc.L)
    # and it is a large deflection, with a discretization error the bench can see
    assert abs(tip3[0] - wc.L) > 0.3 * wc.L
    assert 1e-6 < np.linalg.norm(tip3 - wc.elastica_tip(10.0, angle=a, dim=3)) / wc.L < 1e-3


@pytest.mark.parametrize(("strain", "curvature", "axial", "bending"),
                         [("green", "cubed", 3, 2), ("biot", "material", 4, 3)])
def test_quadrature_and_option_point_is_a_direct_solve(strain, curvature, axial, bending):
    n, P = 16, 10.0 * wc.EI / wc.L**2
    el = ElementType("cable2d", {"axial_strain": strain, "curvature": curvature},
                     {"axial": axial, "bending": bending})
    mesh = straight_line(el, [0.0, 0.0], [wc.L, 0.0], n, Material(wc.E, wc.NU, wc.RHO),
                         Section("rectangle", wc.SIDE, wc.SIDE))
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[[mesh.dof(0, "r", 0), mesh.dof(0, "r", 1), mesh.dof(0, "r_x", 1)]] = True
    loads = LoadSet(mesh)
    loads.add_force(mesh.end_node, [0.0, -P])
    r = solve_static(Assembly(mesh, fixed), loads, StaticSettings(), length_scale=wc.L)
    assert r.converged
    direct = mesh.node_values(r.e)[mesh.end_node, 0, :2]
    tip = _tip(ws.cable_model(strain, curvature, axial, bending), wc.StaticPoint(10.0, n, ()))
    np.testing.assert_allclose(tip, direct, rtol=0, atol=1e-12 * wc.L)
    # the options and the quadrature reached the model: the default element gives another tip
    default = _tip(ws.cable_model("biot", "material", 5, 4), wc.StaticPoint(10.0, n, ()))
    assert np.linalg.norm(tip - default) > 1e-9 * wc.L


def test_exudyn_cables_are_the_same_models():
    """The peer pairs of the report: ObjectANCFCable2D with full / reduced integration = cable2d 5/3 / 4/2,
    ObjectANCFCable = cable3d (biot, material) 5/3, on a coarse mesh where the quadrature shows."""
    pytest.importorskip("exudyn")
    p2, p3 = wc.StaticPoint(10.0, 4, ()), wc.StaticPoint(10.0, 4, (), ws.ANGLE, 3)
    for reduced, (a, b) in ((0, (5, 3)), (1, (4, 2))):
        peer = _tip(wc.StaticModel("Exudyn", "x", "ObjectANCFCable2D", reduced=reduced), p2)
        np.testing.assert_allclose(peer, _tip(ws.cable_model("biot", "material", a, b), p2), rtol=0, atol=1e-9)
    other = _tip(ws.cable_model("biot", "material", 5, 4), p2)
    assert np.linalg.norm(other - _tip(ws.cable_model("biot", "material", 4, 2), p2)) > 1e-7
    peer3 = _tip(wc.StaticModel("Exudyn", "x", "ObjectANCFCable"), p3)
    np.testing.assert_allclose(peer3, _tip(ws.SPATIAL[1], p3), rtol=0, atol=1e-9)


def test_median_samples_and_verdict():
    results = [[("a", 3.0, True, 1, ""), ("b", 1.0, True, 1, "")],
               [("a", 1.0, True, 2, ""), ("b", 2.0, True, 2, "")],
               [("a", 2.0, True, 3, ""), ("b", 9.0, True, 3, "")]]
    med = wc.median_samples(results, [16, 16, 16])
    assert med[(16, "a")][0] == 2.0 and med[(16, "a")][1][3] == 3  # the median run's own sample
    assert med[(16, "b")][0] == 2.0 and med[(16, "b")][1][3] == 2
    rows = [("mine", "peer", 8, 1.5, 1e-6, 1e-6), ("mine", "peer", 16, 0.5, 2e-6, 1e-6)]
    text = wc.verdict(rows, "elements")
    assert "slower" in text and "elements 8 (1.50x)" in text and "elements 16" in text.split("less accurate")[1]
    assert "faster than Exudyn at every point" in wc.verdict([("m", "p", 8, 0.999, 1e-6, 1e-6)], "elements")


def test_spin_up_run_follows_the_scene():
    """A spin-up point runs the scene's model: the tip at t_end lies on the turned, slightly lagging beam."""
    p = ws.SpinPoint(4, 1e-2, 1.0, "x")
    (_, _, ok, tip, msg), = ws.spin_repeat(p)
    assert ok, msg
    from ancfgen.model.profiles import SpinUp

    theta = SpinUp(6.0, 15.0)(1.0)
    radius, angle = np.hypot(*tip), math.atan2(tip[1], tip[0])
    assert abs(radius - 10.0) < 1e-3 and -0.05 < angle - theta < 0  # behind the hub, by little at t = 1 s


def test_quick_report_has_every_section(capsys):
    """The smoke run (one repeat; --no-doc writes nothing): every section with its table, the peers' ratios
    where Exudyn is installed, and every model converged except beam2d_full's 2 x 2 Gauss points."""
    from ancfgen.bench.workprecision import OUTPUT, main

    before = OUTPUT.stat().st_mtime_ns if OUTPUT.exists() else None
    assert main(["--quick", "--no-doc", "--repeats", "1"]) == 0
    text = capsys.readouterr().out
    for title in ("Static cantilever, P L^2/EI = 3", "Static cantilever, P L^2/EI = 10", "Flexible pendulum",
                  "time-step sweep", "Newton tolerance sweep: static", "Newton tolerance sweep: flexible",
                  "Quadrature orders and strain options", "Quadrature orders: beam2d_full", "Spin-up: mesh sweep",
                  "Spin-up: time-step sweep", "Spatial cantilever"):
        assert f"## {title}" in text or title in text, title
    assert "build flags" in text and "fails" not in text  # --quick leaves out beam2d_full 2 x 2
    if wc.exu is not None:
        assert text.count("time ratio ancfgen/Exudyn") >= 8
    assert (OUTPUT.stat().st_mtime_ns if OUTPUT.exists() else None) == before
