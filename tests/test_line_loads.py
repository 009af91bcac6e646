"""Distributed line loads on beams (issue 13 item 3): ancfgen.model.loads.line_load and `[[load]] kind = "line"`.

References: the closed-form gravity vectors of the derivation (a line load of rho A g is gravity), the total
force q L, and Euler-Bernoulli's cantilever under a load on part of its span, which the cubic Hermite
interpolation of the ANCF cable reproduces exactly at the nodes in the linear range (consistent loads).
"""

from __future__ import annotations

import copy
import re

import numpy as np
import pytest

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet, line_load
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene

LINE_VARIANTS = ["cable2d", "cable2d_shear", "cable3d", "beam2d_full", "beam2d_linear", "beam2d_svq", "beam3243",
                 "beam3333", "geb2d", "geb2d_quadratic"]
MATERIAL, SECTION = Material(2.07e11, 0.3, 7850.0), Section("rectangle", height=0.02, width=0.03)


@pytest.mark.parametrize("variant", LINE_VARIANTS)
def test_a_line_load_of_rho_a_g_is_gravity(variant):
    """Runtime quadrature of the shape functions on the centre line against the derivation's closed-form
    gravity (rho int S_a dV, over the section too): equal to 1e-12 on every nodal vector, the slopes' too."""
    el = ElementType(variant)
    end = [1.5, 0.5, -0.25][:el.dim]
    mesh = straight_line(el, [0.0] * el.dim, end, 3, MATERIAL, SECTION)
    g = np.array([0.3, -9.81, 2.0][:el.dim])
    gravity = LoadSet(mesh)
    gravity.add_gravity(g)
    rho_a = MATERIAL.rho * SECTION.area
    f = line_load(mesh, rho_a * g)
    np.testing.assert_allclose(f, gravity.gravity, rtol=1e-12, atol=1e-12 * np.abs(gravity.gravity).max())


def test_on_an_arc_the_load_is_per_reference_length():
    """On a quarter circle of radius R the total force is q times the length of the interpolated reference
    line, which tends to R pi / 2 as the elements shrink (the cubic interpolation of the circle: the error
    falls at least 8-fold per halving)."""
    el = ElementType("cable2d")
    errors = []
    for n_el in (2, 4, 8):
        mesh = circular_arc(el, (0.0, 0.0), 2.0, 0.0, np.pi / 2, n_el, MATERIAL, SECTION)
        f = line_load(mesh, [0.0, -3.0])
        total = sum(f[mesh.dof(k, "r", 1)] for k in range(mesh.n_nodes))
        errors.append(abs(total / (-3.0 * 2.0 * np.pi / 2) - 1))
    assert errors[-1] < 1e-5 and errors[0] / errors[1] > 8 and errors[1] / errors[2] > 8, errors


L, EI = 2.0, 2.07e11 * 0.03 * 0.02**3 / 12


def _cantilever_scene(elements, q: float) -> dict:
    load = {"kind": "line", "value": [0.0, -q]}
    if elements is not None:
        load["elements"] = elements
    return {"name": "line_load", "geometry": {"kind": "line", "start": [0.0, 0.0], "end": [L, 0.0]},
            "mesh": {"elements": 8}, "element": {"variant": "cable2d"},
            "material": {"E": 2.07e11, "nu": 0.3, "rho": 7850.0},
            "section": {"shape": "rectangle", "height": 0.02, "width": 0.03},
            "fix": [{"node": 0, "kind": "clamp"}], "load": [load], "solver": {"kind": "static"}}


@pytest.mark.parametrize("elements, a", [(None, 0.0), ([4, 5, 6, 7], L / 2), ([-2, -1], 3 * L / 4)])
def test_cantilever_under_a_load_on_part_of_its_span(elements, a):
    """q on a <= x <= L of a clamped cable2d (8 elements): tip deflection q (3 L^4 - 4 a^3 L + a^4) / (24 EI)
    (Euler-Bernoulli; q L^4 / 8 EI for the whole span), exact at the nodes for cubic Hermite elements in the
    linear range: q is set for a deflection of 1e-5 L, so the nonlinear terms are 1e-10; agreement to 1e-8."""
    q = 1e-5 * L * 8 * EI / L**4
    model = Model.from_scene(Scene.from_dict(_cantilever_scene(elements, q)))
    result = model.solve()
    assert result.converged
    tip = model.mesh.node_values(result.e)[model.mesh.end_node, 0, 1]
    expected = -q * (3 * L**4 - 4 * a**3 * L + a**4) / (24 * EI)
    assert tip == pytest.approx(expected, rel=1e-8)


@pytest.mark.parametrize("change, key, why", [
    (lambda d: d["load"][0].update(elements=[8]), "load[0].elements", "element 8 is out of range: the mesh has 8"),
    (lambda d: d["load"][0].update(elements=[-9]), "load[0].elements", "element -9 is out of range"),
    (lambda d: d["load"][0].update(elements=[]), "load[0].elements", "must be 'all' or a non-empty list"),
    (lambda d: d["load"][0].update(value=[0.0, 1.0, 2.0]), "load[0].value", "expected 2 components"),
])
def test_bad_line_loads_name_the_key(change, key, why):
    data = copy.deepcopy(_cantilever_scene(None, 1.0))
    change(data)
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(data)


def test_a_line_load_on_a_surface_is_an_error():
    data = {"name": "plate", "geometry": {"kind": "rectangle", "a": 1.0, "b": 1.0}, "mesh": {"elements": [2, 2]},
            "element": {"variant": "plate3433"}, "material": {"E": 2e11, "nu": 0.3, "rho": 7850.0},
            "section": {"thickness": 0.01}, "support": [{"edge": "x0", "kind": "clamp"}],
            "load": [{"kind": "line", "value": [0.0, 0.0, 1.0]}], "solver": {"kind": "static"}}
    with pytest.raises(SceneError, match=r"\[load\[0\]\.kind\] a line load acts along a beam line"):
        Scene.from_dict(data)


def test_bad_values_in_the_api():
    mesh = straight_line(ElementType("cable2d"), [0.0, 0.0], [1.0, 0.0], 2, MATERIAL, SECTION)
    with pytest.raises(ValueError, match="line load: expected 2 components"):
        line_load(mesh, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"element indices must lie in \[0, 2\)"):
        line_load(mesh, [1.0, 2.0], [2])
