"""Sections by stiffness (issue 13 item 2): `[section] shape = "stiffnesses"` (EA, EI, GA, rhoA, rhoI) for the
variants whose energy is written in them, and the section keys a variant cannot use refused by name.

References: the same model built from a rectangle and a material (its kernel parameters and its solution),
and Euler-Bernoulli's first cantilever frequency from the stiffnesses alone.
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest

from ancfgen.kernels.variants import variant_info
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.eigen import natural_modes

E, NU, RHO, H, W, L = 2.1e11, 0.3, 7800.0, 0.02, 0.03, 1.5
STRUCTURAL = ["cable2d", "cable2d_shear", "cable3d", "geb2d", "geb2d_quadratic"]


def _scene(variant: str, section: dict, material: dict | None, solver: dict | None = None) -> dict:
    dim = variant_info(variant).dim
    data = {"name": "stiff", "geometry": {"kind": "line", "start": [0.0] * dim, "end": [L] + [0.0] * (dim - 1)},
            "mesh": {"elements": 6}, "element": {"variant": variant}, "section": section,
            "fix": [{"node": 0, "kind": "clamp"}],
            "load": [{"kind": "force", "node": -1, "value": [0.0, -2e3] + [0.0] * (dim - 2)}],
            "sensor": [{"name": "tip", "node": -1}], "solver": solver or {"kind": "static"}}
    if material is not None:
        data["material"] = material
    return data


def _stiffnesses(variant: str) -> dict:
    """The variant's stiffnesses of the rectangle H x W in the material E, nu, rho (Cowper's k_s for GA)."""
    A, I = H * W, W * H**3 / 12
    k = 10 * (1 + NU) / (12 + 11 * NU)
    all_ = {"EA": E * A, "EI": E * I, "GA": k * E / (2 * (1 + NU)) * A, "rhoA": RHO * A, "rhoI": RHO * I}
    params = set(variant_info(variant).params)
    names = {"EA": "EA", "EI": "EI", "GA": "GAs", "rhoA": "rhoA", "rhoI": "rhoI"}
    return {"shape": "stiffnesses", **{k: v for k, v in all_.items() if names[k] in params}}


@pytest.mark.parametrize("variant", STRUCTURAL)
def test_stiffnesses_build_the_model_a_rectangle_and_a_material_build(variant):
    """Kernel parameters equal to 1e-15 and the large-deflection static tip equal to round-off (same kernels,
    same Newton path)."""
    rect = Model.from_scene(Scene.from_dict(_scene(variant, {"shape": "rectangle", "height": H, "width": W},
                                                   {"E": E, "nu": NU, "rho": RHO})))
    stiff = Model.from_scene(Scene.from_dict(_scene(variant, _stiffnesses(variant), None)))
    np.testing.assert_allclose(stiff.mesh.params, rect.mesh.params, rtol=1e-15)
    a, b = rect.solve(), stiff.solve()
    assert a.converged and b.converged
    np.testing.assert_allclose(b.e, a.e, rtol=0, atol=1e-14 * L)


def test_first_frequency_from_the_stiffnesses_alone():
    """cable2d cantilever of EI = 1e4 N m^2, rhoA = 2 kg/m, L = 1.5 m (no material, no shape): the first
    frequency is 1.8751^2 sqrt(EI / (rhoA L^4)) / (2 pi) (Euler-Bernoulli), to 1e-4 with 6 elements (measured:
    6.6e-6 above it; the cubic elements converge from above)."""
    section = {"shape": "stiffnesses", "EA": 1e9, "EI": 1e4, "rhoA": 2.0}
    model = Model.from_scene(Scene.from_dict(_scene("cable2d", section, None, {"kind": "eigen", "modes": 2})))
    result = natural_modes(model.assembly, 2)
    beta = 1.8751040687119611
    expected = beta**2 * math.sqrt(1e4 / (2.0 * L**4)) / (2 * math.pi)
    assert result.frequencies[0] == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("variant, section, material, kind, key, why", [
    ("beam2d_full", {"shape": "stiffnesses", "EA": 1.0, "EI": 1.0}, None, "static", "section.shape",
     "beam2d_full integrates its continuum over the section"),
    ("cable2d", {"shape": "stiffnesses", "EA": 1.0, "EI": 1.0, "GA": 1.0}, None, "static", "section.GA",
     "cable2d has no shear stiffness"),
    ("cable2d", {"shape": "stiffnesses", "EA": 1.0}, None, "static", "section.EI",
     "missing value: cable2d needs its bending stiffness"),
    ("geb2d", {"shape": "stiffnesses", "EA": 1.0, "EI": 1.0, "GA": 1.0, "rhoA": 1.0}, None, "dynamic",
     "section.rhoI", "missing value: geb2d needs its rotary inertia in a dynamic analysis"),
    ("cable2d", {"shape": "stiffnesses", "EA": 1.0, "EI": 1.0}, {"E": 1.0}, "static", "material",
     "the section gives the stiffnesses"),
    ("cable2d", {"shape": "stiffnesses", "EA": 1.0, "EI": 0.0}, None, "static", "section.EI", "must be > 0"),
    ("cable2d", {"shape": "rectangle", "height": H, "width": W}, None, "static", "material", "missing table"),
    ("cable2d", {"shape": "rectangle", "height": H, "width": W, "shear_factor": 0.8}, {"E": E}, "static",
     "section.shear_factor", "cable2d has no shear correction"),
    ("beam2d_full", {"shape": "rectangle", "height": H, "width": W, "shear_factor": 0.8}, {"E": E}, "static",
     "section.shear_factor", "beam2d_full has no shear correction .* its shear is the continuum's"),
])
def test_section_keys_a_variant_cannot_use_are_errors(variant, section, material, kind, key, why):
    solver = {"kind": "static"} if kind == "static" else {"kind": "dynamic", "t_end": 0.01, "h": 1e-3}
    data = _scene(variant, copy.deepcopy(section), material, solver)
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(data)
