"""Specialized kernels (ancfgen.kernels.specialize): the quadrature rule and/or parameter values compiled in give the
same forces, tangents and energies as the general kernels on random deformed states, the same static
cantilever tip, and run in the compiled dynamic stepper; the cache key covers the specialization; a mesh
whose parameters differ from the folded ones is refused.

Per variant three builds (quadrature; fold "section"; quadrature + fold "all"), shared by the module through
one temporary cache; each build takes 10-30 s."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.kernels import cache as jit
from ancfgen.kernels.specialize import Specialization
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, line_mesh, straight_line
from ancfgen.scene import Scene, SceneError
from ancfgen.scene.build import Model
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.static import StaticSettings, solve_static

MATERIAL = Material(E=2.1e5, nu=0.3, rho=7.8e-3)
SECTION = Section("rectangle", height=0.1, width=0.05)
LENGTH = 2.0
VARIANTS = {  # variant -> (options, end point of the beam line)
    "cable2d": ({"axial_strain": "biot", "curvature": "material"}, [LENGTH, 0.0]),
    "beam2d_full": ({"hypothesis": "plane_stress", "poisson": "full"}, [LENGTH, 0.0]),  # the default law, svk
    "beam3243": ({}, [LENGTH, 0.0, 0.0]),  # the default law, svk
    "geb2d": ({}, [LENGTH, 0.0]),
}
KINDS = {  # name -> ElementType.specialized arguments
    "quadrature": {"quadrature": True, "fold": "none"},
    "section": {"quadrature": False, "fold": "section"},
    "both": {"quadrature": True, "fold": "all"},
}


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("specialized-kernels")


@pytest.fixture(autouse=True)
def _use_cache(cache, monkeypatch):
    monkeypatch.setenv("ANCFGEN_CACHE", str(cache))


def _mesh(el: ElementType, n_el: int = 8):
    end = VARIANTS[el.variant][1]
    return straight_line(el, [0.0] * len(end), end, n_el, MATERIAL, SECTION)


_built: dict[tuple[str, str], ElementType] = {}


def specialized(variant: str, kind: str) -> ElementType:
    """The general element's specialization ``kind`` for the test mesh's parameters (built once per module)."""
    if (variant, kind) not in _built:
        general = ElementType(variant, VARIANTS[variant][0], strategy="quadrature")
        _built[variant, kind] = general.specialized(_mesh(general).params[0], **KINDS[kind])
    return _built[variant, kind]


def _evaluate(el: ElementType, asm: Assembly, e: np.ndarray):
    Q, Kv, W = np.zeros(asm.n_free), np.zeros(asm.nnz), np.zeros(len(asm.dofs))
    el.evaluate(asm.dofs, e, asm.mesh.params, asm.pp, asm.rdofs, Q, asm.kmap, Kv, W)
    Qf, Wf = np.zeros(asm.n_free), np.zeros(len(asm.dofs))
    el.evaluate(asm.dofs, e, asm.mesh.params, asm.pp, asm.rdofs, Qf, energy=Wf)
    return Q, Kv, W, Qf, Wf


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_specialized_kernels_equal_the_general_ones(variant, kind):
    """Q, K and the energy (with and without the tangent) on three random deformed states, to 1e-13."""
    general = ElementType(variant, VARIANTS[variant][0], strategy="quadrature")
    special = specialized(variant, kind)
    assert special.specialization and special.cache_path is not None
    m_g, m_s = _mesh(general), _mesh(special)
    np.testing.assert_array_equal(m_g.params, m_s.params)
    asm_g, asm_s = Assembly(m_g, np.zeros(m_g.n_dof, bool)), Assembly(m_s, np.zeros(m_s.n_dof, bool))
    for pg, ps in zip(asm_g.pp, asm_s.pp):
        np.testing.assert_allclose(ps, pg, rtol=1e-14, atol=1e-14 * max(np.abs(pg).max(), 1.0))
    rng = np.random.default_rng(7)
    for _ in range(3):
        e = m_g.e_ref + 0.05 * rng.standard_normal(m_g.n_dof)
        for a, b in zip(_evaluate(special, asm_s, e), _evaluate(general, asm_g, e)):
            assert np.abs(b).max() > 0
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13 * np.abs(b).max())


def _cantilever_tip(el: ElementType) -> np.ndarray:
    m = _mesh(el)
    fixed = np.zeros(m.n_dof, bool)
    for v in el.node_vectors:
        for i in range(el.n_components):
            fixed[m.dof(0, v, i)] = True
    asm = Assembly(m, fixed)
    loads = LoadSet(m)
    EI = MATERIAL.E * SECTION.inertia
    P = 0.5 * EI / LENGTH**2
    loads.add_force(8, [0.0, -P] + [0.0] * (el.dim - 2))
    result = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
    assert result.converged, result.message
    return m.node_values(result.e)[8, 0]


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_static_cantilever_tip_equals_the_general_one(variant):
    """A tip load PL^2/EI = 0.5 on 8 elements: the specialized element (quadrature + all parameters folded)
    lands on the general element's tip; the deflection is far from zero, so the comparison means something."""
    tip_g = _cantilever_tip(ElementType(variant, VARIANTS[variant][0], strategy="quadrature"))
    tip_s = _cantilever_tip(specialized(variant, "both"))
    assert tip_g[1] < -0.05 * LENGTH
    np.testing.assert_allclose(tip_s, tip_g, rtol=0, atol=1e-10 * LENGTH)


def test_compiled_dynamics_runs_with_a_specialized_element():
    """A cable2d cantilever sagging under gravity: the compiled stepper with the specialized element
    (its batch entry point) follows the general element's trajectory step by step."""
    runs = {}
    for name, el in (("general", ElementType("cable2d", VARIANTS["cable2d"][0])),
                     ("special", specialized("cable2d", "both"))):
        m = _mesh(el)
        fixed = np.zeros(m.n_dof, bool)
        fixed[[m.dof(0, v, i) for v in el.node_vectors for i in range(2)]] = True
        asm = Assembly(m, fixed)
        loads = LoadSet(m)
        loads.add_gravity([0.0, -9.81])
        r = integrate(asm, loads, None, DynamicSettings(t_end=0.05, h=1e-3, compiled=True))
        assert r.converged
        runs[name] = r
    q = runs["general"].state.q
    assert np.abs(q - _mesh(ElementType("cable2d")).e_ref).max() > 1e-5  # it sagged (2.9e-5)
    np.testing.assert_allclose(runs["special"].state.q, q, rtol=0, atol=1e-10 * np.abs(q).max())
    assert runs["special"].newton_iterations == runs["general"].newton_iterations


def test_cache_key_covers_the_folded_values_and_the_rule():
    el = ElementType("cable2d")
    other_rule = ElementType("cable2d", quadrature={"axial": 6})
    row = _mesh(el).params[0]
    changed = row.copy()
    changed[el.params.index("EI")] *= 1 + 1e-15
    payloads = {
        "general": None,
        "quadrature": Specialization.of(el.params, quadrature=True, fold="none").payload(el.terms),
        "other rule": Specialization.of(el.params, quadrature=True, fold="none").payload(other_rule.terms),
        "section": Specialization.of(el.params, row, quadrature=False).payload(el.terms),
        "section, EI + 1 ulp": Specialization.of(el.params, changed, quadrature=False).payload(el.terms),
        "all": Specialization.of(el.params, row, quadrature=False, fold="all").payload(el.terms),
        "both": Specialization.of(el.params, row, quadrature=True, fold="all").payload(el.terms),
    }
    keys = {n: jit.cache_key(jit.key_inputs("cable2d", el.options, p)) for n, p in payloads.items()}
    assert len(set(keys.values())) == len(keys), keys
    assert keys["general"] == jit.cache_key(jit.key_inputs("cable2d", el.options, {}))  # general keys unchanged


def test_a_mesh_with_other_parameters_is_refused():
    special = specialized("cable2d", "section")
    m = _mesh(special)
    m.params[2, special.params.index("EI")] *= 2
    with pytest.raises(ValueError, match=r"EI = .* folded in, but element 2 has EI = "):
        Assembly(m, np.zeros(m.n_dof, bool))
    stiffer = straight_line(special, [0.0, 0.0], [LENGTH, 0.0], 8, Material(E=2 * MATERIAL.E), SECTION)
    with pytest.raises(ValueError, match=r"element 0 has EA = 2100\.0\d* \(8 of 8 elements differ\)"):
        Assembly(stiffer, np.zeros(stiffer.n_dof, bool))


def test_bad_specializations_are_refused():
    el = ElementType("cable2d")
    with pytest.raises(ValueError, match=r"cannot fold unknown parameters \['E'\]"):
        el.specialized(_mesh(el).params[0], fold=["E"])
    with pytest.raises(ValueError, match="needs a row of element parameters"):
        el.specialized(fold="section")
    with pytest.raises(ValueError, match="fold 'some' not one of"):
        el.specialized(_mesh(el).params[0], fold="some")
    with pytest.raises(ValueError, match="compiled on demand, but jit=False"):
        ElementType("cable2d", jit=False, specialize=Specialization(quadrature=True))


CANTILEVER = tomllib.loads((Path(__file__).resolve().parent.parent / "scenes" / "cantilever.toml").read_text())


def _scene(**element) -> Scene:
    data = copy.deepcopy(CANTILEVER)
    data["element"] |= element
    return Scene.from_dict(data, source="cantilever.toml")


def test_scene_specialize_solves_like_the_general_scene():
    """[element] specialize = ["quadrature", "section"]: the model's element has the rule and every parameter
    but L compiled in, and the static solve lands where the general scene's does."""
    general, special = Model.from_scene(_scene()), Model.from_scene(_scene(specialize=["quadrature", "section"]))
    spec = special.element.specialization
    assert spec.quadrature and [n for n, _ in spec.constants] == ["EA", "EI", "rhoA"]
    assert special.mesh.element is special.element and special.assembly.element is special.element
    ra, rb = general.solve(), special.solve()
    assert ra.converged and rb.converged
    np.testing.assert_allclose(rb.e, ra.e, rtol=0, atol=1e-10 * np.abs(ra.e).max())


@pytest.mark.parametrize("element, words", [
    ({"specialize": ["quadrature", "fast"]}, "expected a list of 'quadrature' and one of 'section' or 'all'"),
    ({"specialize": ["section", "all"]}, "expected a list of 'quadrature' and one of 'section' or 'all'"),
    ({"specialize": "all"}, "expected a list"),
    ({"specialize": [{"all": 1}]}, "expected a list"),
    ({"specialize": ["all"], "strategy": "preint"}, "specialized kernels use the quadrature strategy"),
])
def test_bad_scene_specializations_name_their_key(element, words):
    with pytest.raises(SceneError, match=r"\[element.specialize\].*" + words):
        _scene(**element)


def test_a_specialized_scene_builds_its_element_once(monkeypatch):
    """Scene -> model in one pass: the section rule and the specialization are decided from the scene before
    the element is built, so ElementType is made once (a general element, then a specialized copy, before)."""
    made = []
    real = ElementType.__init__

    def counting(self, *args, **kwargs):
        made.append(kwargs["specialize"])
        real(self, *args, **kwargs)

    monkeypatch.setattr(ElementType, "__init__", counting)
    model = Model.from_scene(_scene(specialize=["quadrature", "section"]))
    assert made == [model.element.specialization] and model.mesh.element is model.element


def test_scene_folding_lengths_that_differ_is_a_scene_error(monkeypatch):
    """fold "all" takes the first element's values; a mesh whose lengths differ (here one element made 1 ulp
    longer) is refused as a SceneError naming [element] specialize, before anything is computed."""
    from ancfgen.scene import build

    def uneven_line(*args, **kwargs):
        mesh = line_mesh(*args, **kwargs)
        k = mesh.element.params.index("L")
        mesh.params[3, k] = np.nextafter(mesh.params[3, k], np.inf)
        return mesh

    monkeypatch.setattr(build, "line_mesh", uneven_line)
    with pytest.raises(SceneError, match=r"cantilever.toml: \[element\] specialize = \['all'\]: .*element 3 has L"):
        Model.from_scene(_scene(specialize=["all"]))
