"""Kernel strategies (ancfgen.model.strategies): pre-integrated SVK tensors (preint) and beam2d_full's fully integrated
closed form against the quadrature-point kernels -- energy, forces and tangent on random deformed states
(rigidly rotated, strained), on straight, curved and distorted references with non-uniform parameters; the
tangent against central differences of the forces; a static cantilever and a compiled dynamic run; refusals
naming variant and option. The closed form takes about a minute of SymPy per flavor (built once, in the
module's temporary cache)."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.model.strategies import StrategyError, default_strategy, defaults
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.static import StaticSettings, solve_static

# one worker for the module (pytest-xdist): its closed-form kernels take minutes to derive, once per cache
pytestmark = pytest.mark.xdist_group("strategies")

MATERIAL = Material(E=2.1e5, nu=0.3, rho=7.8e-3)
SECTION = Section("rectangle", height=0.1, width=0.05)
LENGTH = 2.0
PS_FULL = {"hypothesis": "plane_stress", "poisson": "full", "law": "svk"}  # options and, under "law", the law
CASES = [  # (variant, options, strategies besides quadrature)
    ("beam2d_full", PS_FULL, ("preint", "closed_form")),
    ("beam2d_full", {"hypothesis": "plane_strain", "poisson": "full", "law": "svk"}, ("preint", "closed_form")),
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "centerline", "law": "svk"}, ("preint",)),
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "full", "law": "diagonal"}, ("preint",)),
    ("beam2d_linear", {"hypothesis": "plane_stress"}, ("preint",)),  # three terms, three rules
    ("beam3243", {"law": "svk"}, ("preint",)),
    ("beam3243", {"law": "diagonal"}, ("preint",)),
    ("beam3333", {"law": "svk"}, ("preint",)),
    ("beam3333", {"law": "diagonal"}, ("preint",)),
]
PAIRS = [(v, o, s) for v, o, strategies in CASES for s in strategies]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("strategy-kernels")


@pytest.fixture(autouse=True)
def _use_cache(cache, monkeypatch):
    monkeypatch.setenv("ANCFGEN_CACHE", str(cache))


_built: dict = {}


def element(variant: str, options: dict, strategy: str) -> ElementType:
    key = (variant, tuple(sorted(options.items())), strategy)
    if key not in _built:
        opts = dict(options)
        _built[key] = ElementType(variant, opts, strategy=strategy, law=opts.pop("law", None))
    return _built[key]


def _rotation(dim: int, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    if dim == 2:
        return np.array([[c, -s], [s, c]])
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + s * K + (1 - c) * K @ K


def meshes(el: ElementType) -> dict:
    """straight (oblique), curved (quarter arc) and distorted (perturbed nodes, non-uniform H and T)."""
    d = el.dim
    end = LENGTH * np.array([0.8, 0.6, 0.0][:d])
    out = {"straight": straight_line(el, [0.0] * d, end, 4, MATERIAL, SECTION),
           "curved": circular_arc(el, [0.0] * d if d == 2 else [0.0, 0.0], 1.3, 0.0, np.pi / 2, 4, MATERIAL, SECTION)}
    m = straight_line(el, [0.0] * d, end, 4, MATERIAL, SECTION)
    rng = np.random.default_rng(3)
    m.nodes += 0.02 * rng.standard_normal(m.nodes.shape)
    for name in ("H", "T"):
        m.params[:, el.params.index(name)] *= np.linspace(0.8, 1.25, m.n_elements)
    out["distorted"] = m
    return out


def states(mesh, n: int = 3):
    """Rigidly rotated (by 0.7 rad about a fixed axis) references with 3 % random strain."""
    rng = np.random.default_rng(11)
    R = _rotation(mesh.element.dim, 0.7)
    for _ in range(n):
        nodes = mesh.nodes @ R.T
        yield (nodes + 0.03 * rng.standard_normal(nodes.shape) * np.abs(mesh.nodes).max()).reshape(-1)


def evaluate(el: ElementType, asm: Assembly, e: np.ndarray):
    Q, Kv, W = np.zeros(asm.n_free), np.zeros(asm.nnz), np.zeros(len(asm.dofs))
    el.evaluate(asm.dofs, e, asm.mesh.params, asm.pp, asm.rdofs, Q, asm.kmap, Kv, W)
    Qf, Wf = np.zeros(asm.n_free), np.zeros(len(asm.dofs))
    el.evaluate(asm.dofs, e, asm.mesh.params, asm.pp, asm.rdofs, Qf, energy=Wf)
    We = np.zeros(len(asm.dofs))
    el.evaluate(asm.dofs, e, asm.mesh.params, asm.pp, energy=We)
    return Q, Kv, W, Qf, Wf, We


@pytest.mark.parametrize("variant, options, strategy", PAIRS)
def test_strategy_equals_the_quadrature_kernels(variant, options, strategy):
    """Q, K and the energy (with and without forces and tangent) to 1e-12 of their largest entry, per
    reference geometry; the closed form refuses the curved and distorted references."""
    quad, other = element(variant, options, "quadrature"), element(variant, options, strategy)
    assert quad.strategy == "quadrature" and other.strategy == strategy
    for geometry, m_q in meshes(quad).items():
        m_o = meshes(other)[geometry]
        if strategy == "closed_form" and geometry != "straight":
            with pytest.raises(ValueError, match=rf"{variant}, strategy closed_form: element \d+ of the mesh is "
                                                 r"not a straight, undistorted element"):
                Assembly(m_o, np.zeros(m_o.n_dof, bool))
            continue
        asm_q, asm_o = Assembly(m_q, np.zeros(m_q.n_dof, bool)), Assembly(m_o, np.zeros(m_o.n_dof, bool))
        for e in states(m_q):
            for a, b in zip(evaluate(other, asm_o, e), evaluate(quad, asm_q, e)):
                assert np.abs(b).max() > 0
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max(), err_msg=geometry)


@pytest.mark.parametrize("variant, options, strategy", PAIRS)
def test_strategy_far_from_the_origin(variant, options, strategy):
    """The same element translated by 2^14 = 16384 (8000 element lengths) against the untranslated quadrature
    kernels, to 1e-10 of the largest entry of Q, K and the energy (the reference and the state are rounded once
    by the translation and translated back exactly, so both sides see the same numbers). Absolute positions make
    Gram products ~1e8 times the element's that cancel: before the kernels translated each element to its
    first node this failed (the element was not even stress-free to 1e-9); measured now 2.5e-12 .. 1.6e-11, the
    quadrature kernels themselves 7.5e-12 .. 4.8e-11 (their reference Jacobian, from absolute positions, loses
    offset / L_e ulps)."""
    quad, other = element(variant, options, "quadrature"), element(variant, options, strategy)
    m_q, m_o = meshes(quad)["straight"], meshes(other)["straight"]
    offset = 2.0**14
    r = other.vector_index("r")
    m_o.nodes[:, r, :] += offset
    m_q.nodes[:, r, :] = m_o.nodes[:, r, :] - offset  # the rounded translated reference, exactly translated back
    asm_q, asm_o = Assembly(m_q, np.zeros(m_q.n_dof, bool)), Assembly(m_o, np.zeros(m_o.n_dof, bool))
    positions = np.zeros(m_o.nodes.shape, bool)
    positions[:, r, :] = True
    for e in states(m_q):
        e_far = e + offset * positions.reshape(-1)
        e_back = e_far - offset * positions.reshape(-1)
        for a, b in zip(evaluate(other, asm_o, e_far), evaluate(quad, asm_q, e_back)):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max())


@pytest.mark.parametrize("variant, options, strategy", PAIRS)
def test_tangent_equals_finite_differences_of_the_forces(variant, options, strategy):
    el = element(variant, options, strategy)
    m = meshes(el)["straight"]
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = next(states(m))
    Q, Kv = np.zeros(asm.n_free), np.zeros(asm.nnz)
    el.evaluate(asm.dofs, e, m.params, asm.pp, asm.rdofs, Q, asm.kmap, Kv)
    K = asm.tangent_matrix(Kv).toarray()
    h = 1e-6 * np.abs(e).max()
    fd = np.zeros_like(K)
    for k in range(m.n_dof):
        Qp, Qm = np.zeros(asm.n_free), np.zeros(asm.n_free)
        ep, em = e.copy(), e.copy()
        ep[k] += h
        em[k] -= h
        el.evaluate(asm.dofs, ep, m.params, asm.pp, asm.rdofs, Qp)
        el.evaluate(asm.dofs, em, m.params, asm.pp, asm.rdofs, Qm)
        fd[:, k] = (Qp - Qm) / (2 * h)
    np.testing.assert_allclose(K, fd, rtol=0, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-13 * np.abs(K).max())


def _cantilever_tip(el: ElementType) -> np.ndarray:
    m = straight_line(el, [0.0] * el.dim, [LENGTH] + [0.0] * (el.dim - 1), 8, MATERIAL, SECTION)
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in el.node_vectors for i in range(el.n_components)]] = True
    asm = Assembly(m, fixed)
    loads = LoadSet(m)
    P = 0.5 * MATERIAL.E * SECTION.inertia / LENGTH**2
    loads.add_force(m.end_node, [0.0, -P] + [0.0] * (el.dim - 2))
    result = solve_static(asm, loads, StaticSettings(), length_scale=LENGTH)
    assert result.converged, result.message
    return m.node_values(result.e)[m.end_node, 0]


@pytest.mark.parametrize("variant, options, strategy",
                         [("beam2d_full", PS_FULL, "preint"), ("beam2d_full", PS_FULL, "closed_form"),
                          ("beam3243", {"law": "svk"}, "preint"), ("beam3333", {"law": "svk"}, "preint")])
def test_static_cantilever_tip_equals_the_quadrature_one(variant, options, strategy):
    """Tip load PL^2/EI = 0.5 on 8 elements: the same tip (the deflection is far from zero)."""
    tip_q = _cantilever_tip(element(variant, options, "quadrature"))
    tip_s = _cantilever_tip(element(variant, options, strategy))
    assert tip_q[1] < -0.05 * LENGTH
    np.testing.assert_allclose(tip_s, tip_q, rtol=0, atol=1e-10 * LENGTH)


@pytest.mark.parametrize("strategy", ["preint", "closed_form"])
def test_compiled_dynamics_follows_the_quadrature_run(strategy):
    """A beam2d_full cantilever falling under gravity for 20 steps in the compiled stepper (the strategy's batch
    entry point): the same trajectory and Newton iterations as the quadrature kernels."""
    runs = {}
    for s in ("quadrature", strategy):
        el = element("beam2d_full", PS_FULL, s)
        m = straight_line(el, [0.0, 0.0], [LENGTH, 0.0], 4, MATERIAL, SECTION)
        fixed = np.zeros(m.n_dof, bool)
        fixed[[m.dof(0, v, i) for v in el.node_vectors for i in range(2)]] = True
        loads = LoadSet(m)
        loads.add_gravity([0.0, -9.81e3])
        r = integrate(Assembly(m, fixed), loads, None, DynamicSettings(t_end=0.02, h=1e-3, compiled=True))
        assert r.converged
        runs[s] = (r, m.e_ref)
    (rq, e_ref), (rs, _) = runs["quadrature"], runs[strategy]
    assert np.abs(rq.state.q - e_ref).max() > 1e-4
    np.testing.assert_allclose(rs.state.q, rq.state.q, rtol=0, atol=1e-10 * np.abs(rq.state.q).max())
    assert rs.newton_iterations == rq.newton_iterations


@pytest.mark.parametrize("variant, options, message", [
    ("beam2d_svq", {}, (r"strategy preint: element beam2d_svq \(shear = linear, transverse = energy\), term axial: "
                       r"the energy density is not a polynomial in its gradients")),
    ("cable2d", {}, r"strategy preint: element cable2d .* is not a continuum element"),
    ("geb2d", {}, r"strategy preint: element geb2d .* is not a continuum element"),
])
def test_unsupported_variants_are_refused_by_name(variant, options, message):
    with pytest.raises(StrategyError, match=message):
        ElementType(variant, options, strategy="preint")


def test_unsupported_closed_forms_and_unknown_strategies_are_refused():
    with pytest.raises(StrategyError, match=r"strategy closed_form: not available for element beam3243"):
        ElementType("beam3243", strategy="closed_form")
    with pytest.raises(StrategyError, match=r"closed_form: element beam2d_full \(.*law = diagonal.*\): "
                                            r"law = 'diagonal' is not supported"):
        ElementType("beam2d_full", law="diagonal", strategy="closed_form")
    with pytest.raises(StrategyError, match=r"poisson = 'centerline' is not supported"):
        ElementType("beam2d_full", {"poisson": "centerline"}, strategy="closed_form")
    with pytest.raises(ValueError, match=r"element beam3243: strategy 'fast' not one of"):
        ElementType("beam3243", strategy="fast")


def test_the_defaults_are_measured_data():
    """Every default names a strategy that runs every mesh (quadrature or preint: the closed form refuses curved
    references) with the medians that chose it; ElementType() picks it up."""
    table = defaults()
    assert table, "ancfgen/model/strategy_defaults.json is missing: run `ancfgen bench strategies`"
    for variant, flavors in table.items():
        for flavor, row in flavors.items():
            assert row["strategy"] in ("quadrature", "preint"), (variant, flavor)
            assert {"quadrature", row["strategy"]} <= set(row["ns_per_el"])
            assert default_strategy(variant, flavor) == row["strategy"]
    assert default_strategy("cable2d", "anything") == "quadrature"
    el = ElementType("beam3243")
    assert el.strategy == default_strategy("beam3243", el.flavor.id)
