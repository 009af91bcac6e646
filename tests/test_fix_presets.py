"""[[fix]] kind = "clamp" | "pin" | "simple" (ancfgen.model.mesh.support_coordinates) on every line variant,
against the explicit clamps of the existing scenes and tests and against linear beam theory; and the static
solver's message for an under-constrained scene, which names what is free.

References (small loads, linear theory; x along the beam, load along -y):
  cantilever, tip load P:        w = P L^3 / (3 EI) + P L / (k_s G A)        (Timoshenko)
  simply supported, midspan P:   w = P L^3 / (48 EI) + P L / (4 k_s G A)
with k_s = 10 (1 + nu) / (12 + 11 nu) (Cowper) for the shear-deformable variants. L / H = 20: the shear part is
0.15 % of a cantilever's deflection (0.6 % simply supported), so the shear-rigid cables (cable2d, cable3d) are
checked against the Euler-Bernoulli part alone, every other variant against the sum. The continuum beams (the
variants with a material law: beam2d_full, beam2d_linear, beam3243, beam3333) carry a shear constant over the
section (their field is linear across it), so their shear stiffness is G A: k_s = 1 for them (a
shear_factor is an error for them, and for the cables); Cowper's for cable2d_shear, beam2d_svq and the
geometrically exact beams.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from ancfgen.kernels.variants import variant_info
from ancfgen.model.mesh import support_coordinates
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.study.models import cowper

L, H, E, NU, P = 2.0, 0.1, 2.07e11, 0.0, 1.0e3  # P: w / L ~ 1e-4, linear
EI, GA, KS = E * H**4 / 12, E / (2 * (1 + NU)) * H * H, cowper(NU)
SHEAR_RIGID = {"cable2d", "cable3d"}
LINE_VARIANTS = ["beam2d_full", "beam2d_linear", "beam2d_svq", "beam3243", "beam3333", "cable2d", "cable2d_shear",
                 "cable3d", "geb2d", "geb2d_quadratic"]
# the explicit root clamps of the existing scenes and tests (scenes/*.toml, tests/test_*.py, study.models.root_dofs)
EXPLICIT = {"cable2d": ["r", "r_x.y"],                      # scenes/cantilever.toml
            "cable2d_shear": ["r", "r_x.y"],                # scenes/cantilever_timoshenko.toml
            "cable3d": ["r", "r_x.y", "r_x.z"],             # tests/test_cable3d.py: r and r_x's direction
            "beam2d_full": ["r", "r_x", "r_y"],             # scenes/arc_beam2d_full.toml, root_dofs()
            "beam2d_linear": ["r", "r_y"],                  # tests/test_beam2d_linear.py (root_dofs())
            "beam2d_svq": ["r", "r_x.y", "r_y"],            # tests/test_beam2d_svq.py (axial_slope=False)
            "beam3243": ["r", "r_y", "r_z"],                # tests/test_beam3243.py: the section held
            "beam3333": ["r", "r_y", "r_z"],                # scenes/helix_spring.toml
            "geb2d": ["r"], "geb2d_quadratic": ["r"]}       # scenes/cantilever_geb2d.toml: x, y, theta
# elements per beam: the cables (cubic Hermite, shear-free or shear from the moment equilibrium) and the quadratic
# beams (geb2d_quadratic, beam3333) reach the linear tip deflection on 8 elements (measured: 6e-7 and 2.5e-4 off,
# the same on 8, 16, 32); the continuum and linear-shear beams converge to it from below as h^2 (measured,
# relative to Timoshenko: the cantilever -3.9e-3, -9.8e-4, -2.4e-4 on 8, 16, 32 elements; the simple beam,
# loaded at midspan, -1.5e-2, -3.9e-3, -9.7e-4, -2.4e-4 on 8 ... 64), so they get 32 (cantilever) and 64
ELEMENTS = {"beam2d_full": 32, "beam2d_linear": 32, "beam2d_svq": 32, "beam3243": 32, "geb2d": 32}
REL = 1e-3  # four times the finest errors above; a wrong clamp (a free fibre, a pin) is off by orders more


def shear_compliance(variant: str) -> float:
    """1 / (k_s G A) of the variant's Timoshenko reference (0: shear-rigid)."""
    if variant in SHEAR_RIGID:
        return 0.0
    return 1.0 / ((1.0 if variant_info(variant).laws else KS) * GA)


def scene_data(variant: str, fixes: list[dict], load_node: int, elements: int | None = None) -> dict:
    """A straight beam along x of ``variant``, the given [[fix]]es, a load -P along y at ``load_node``."""
    dim = variant_info(variant).dim
    n = elements or ELEMENTS.get(variant, 8)
    return {"name": "preset", "geometry": {"kind": "line", "start": [0.0] * dim, "end": [L] + [0.0] * (dim - 1)},
            "mesh": {"elements": n}, "element": {"variant": variant},
            "material": {"E": E, "nu": NU, "rho": 7850.0},
            "section": {"shape": "rectangle", "height": H, "width": H,
                        **({"shear_factor": KS} if {"GAs", "ks"} & set(variant_info(variant).law_reads(None)) else {})},
            "fix": fixes, "load": [{"kind": "force", "node": load_node, "value": [0.0, -P] + [0.0] * (dim - 2)}],
            "sensor": [{"name": "at", "node": load_node}],
            "solver": {"kind": "static", "initial_step": 1.0, "max_step": 1.0}}


def deflection(data: dict) -> float:
    """-u_y of the sensor node after a static solve (converged)."""
    model = Model.from_scene(Scene.from_dict(copy.deepcopy(data)))
    result = model.solve()
    assert result.converged, result.message
    return -model.sensors(result.e)["at"]["displacement"][1]


@pytest.mark.parametrize("variant", LINE_VARIANTS)
def test_clamp_preset_is_the_cantilever_clamp(variant):
    """kind = "clamp" matches the explicit clamp of the existing scenes and tests and Timoshenko's tip
    deflection. Where it holds what they do not (beam2d_full: r_x's stretch freed, 1e-10 at this load;
    beam3243: r_x's direction, i.e. the shear at the wall node, held: measured 1.8e-5 on 8 elements, 4.6e-6 on
    32, a fraction of the 1.5e-3 shear part), 1e-6 and 2e-5."""
    w = deflection(scene_data(variant, [{"node": 0, "kind": "clamp"}], -1))
    w_explicit = deflection(scene_data(variant, [{"node": 0, "coordinates": EXPLICIT[variant]}], -1))
    reference = P * L**3 / (3 * EI) + P * L * shear_compliance(variant)
    assert w == pytest.approx(w_explicit, rel=2e-5 if variant == "beam3243" else 1e-6)
    assert w == pytest.approx(reference, rel=REL)


def simple_beam(variant: str, options: dict | None = None) -> dict:
    """A pin at node 0, a roller (kind = "simple") at the last node, P at the midspan node."""
    n = 2 * ELEMENTS.get(variant, 4)  # 64 for the h^2 ones (above), else 8
    data = scene_data(variant, [{"node": 0, "kind": "pin"}, {"node": -1, "kind": "simple"}],
                      n // 2 * (variant_info(variant).n_nodes - 1), n)
    data["element"]["options"] = options or {}
    return data


@pytest.mark.parametrize("variant", LINE_VARIANTS)
def test_pin_and_simple_support_a_simple_beam(variant):
    """Midspan deflection under a midspan load, P L^3 / (48 EI) + P L / (4 k_s G A). beam2d_svq with its
    default linear shear has a zero-energy mode on such supports (test_svq_on_pins_names_its_mode): it takes
    shear = "direct" here."""
    options = {"shear": "direct"} if variant == "beam2d_svq" else None
    w = deflection(simple_beam(variant, options))
    reference = P * L**3 / (48 * EI) + P * L / 4 * shear_compliance(variant)
    assert w == pytest.approx(reference, rel=REL)


def test_svq_on_pins_names_its_mode():
    """beam2d_svq's linear shear field ignores the quadratic part of r_x . t2, a zero-energy mode when r_x is
    free at both ends of the chain (symbolic/elements/beam2d_svq.py): on a pin and a roller the solver stops
    and names the slopes r_x.y it moves, node by node."""
    result = Model.from_scene(Scene.from_dict(simple_beam("beam2d_svq"))).solve()
    assert not result.converged
    assert "): 1 zero-energy mode in r_x.y of nodes 0-64 (" in result.message, result.message


@pytest.mark.parametrize("variant, clamp, pin, simple", [
    ("cable2d", ["r.x", "r.y", "r_x.y"], ["r.x", "r.y"], ["r.y"]),
    ("cable3d", ["r.x", "r.y", "r.z", "r_x.y", "r_x.z"], ["r.x", "r.y", "r.z"], ["r.y", "r.z"]),
    ("beam2d_svq", ["r.x", "r.y", "r_x.y", "r_y.x", "r_y.y"], ["r.x", "r.y"], ["r.y"]),
    ("beam2d_linear", ["r.x", "r.y", "r_y.x", "r_y.y"], ["r.x", "r.y"], ["r.y"]),
    ("geb2d", ["r.x", "r.y", "r.theta"], ["r.x", "r.y"], ["r.y"]),
    ("beam3243", ["r.x", "r.y", "r.z", "r_x.y", "r_x.z", "r_y.x", "r_y.y", "r_y.z", "r_z.x", "r_z.y", "r_z.z"],
     ["r.x", "r.y", "r.z"], ["r.y", "r.z", "r_y.z"]),
])
def test_preset_coordinates(variant, clamp, pin, simple):
    """The table of the presets on a beam along x (the docs' table)."""
    model = Model.from_scene(Scene.from_dict(scene_data(variant, [{"node": 0, "coordinates": ["r"]}], -1)))
    mesh = model.mesh
    for kind, expected in (("clamp", clamp), ("pin", pin), ("simple", simple)):
        held = [f"{v}.{mesh.element.components[i]}" for v, i in support_coordinates(mesh.element.info, mesh.nodes[0], kind)]
        assert held == expected, kind


def test_an_under_constrained_clamp_names_what_is_free():
    """beam2d_svq held at r and r_y only: r_x.y of node 0 is a zero-energy mode (its linear shear field ignores
    r_x's quadratic part when r_x is free at both ends, symbolic/elements/beam2d_svq.py); the solver says so."""
    data = scene_data("beam2d_svq", [{"node": 0, "coordinates": ["r", "r_y"]}], -1)
    model = Model.from_scene(Scene.from_dict(data))
    result = model.solve()
    assert not result.converged
    assert "): 1 zero-energy mode in r_x.y of nodes 0-32 (" in result.message, result.message
    assert 'kind = "clamp"' in result.message


@pytest.mark.parametrize("fix, key, words", [
    ({"node": 0, "kind": "weld"}, "[fix[1].kind]", "'clamp', 'pin' or 'simple'"),
    ({"node": 0}, "[fix[1]]", "coordinates"),
    ({"node": 40, "kind": "pin"}, "[fix[1].node]", "out of range"),
])
def test_bad_presets_name_the_entry(fix, key, words):
    data = scene_data("cable2d", [{"node": 0, "kind": "clamp"}, fix], -1)
    with pytest.raises(SceneError) as err:
        Scene.from_dict(data)
    assert key in str(err.value) and words in str(err.value), str(err.value)


def test_kind_and_coordinates_add_up():
    """A roller that also holds the slope: a sliding clamp (kind and coordinates together are their union)."""
    data = scene_data("cable2d", [{"node": 0, "kind": "simple", "coordinates": ["r_x.y", "r.x"]}], -1)
    model = Model.from_scene(Scene.from_dict(data))
    mesh = model.mesh
    assert sorted(np.flatnonzero(model.assembly.fixed)) == sorted(
        [mesh.dof(0, "r", 0), mesh.dof(0, "r", 1), mesh.dof(0, "r_x", 1)])


def test_simple_support_off_the_axes_is_refused():
    """A roller holds r's components normal to the line: a line off the global axes is an error naming the
    entry."""
    data = scene_data("cable2d", [{"node": 0, "kind": "clamp"}, {"node": -1, "kind": "simple"}], -1)
    data["geometry"]["end"] = [1.2, 1.6]
    with pytest.raises(SceneError, match=r"\[fix\[1\]\.kind\] simple at node -1: .*global axis"):
        Model.from_scene(Scene.from_dict(data))


def test_kind_on_a_surface_is_refused():
    """Surfaces hold edges with [[support]]."""
    data = {"name": "plate", "geometry": {"kind": "rectangle", "a": 1.0, "b": 1.0}, "mesh": {"elements": [2, 2]},
            "element": {"variant": "plate3433"}, "material": {"E": 1e9, "nu": 0.3}, "section": {"thickness": 0.01},
            "fix": [{"node": 0, "kind": "clamp"}]}
    with pytest.raises(SceneError, match=r"\[fix\[0\]\.kind\] .*\[\[support\]\]"):
        Scene.from_dict(data)
