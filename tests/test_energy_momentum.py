"""The energy-momentum scheme (ancfgen.solvers.energy_momentum, symbolic/discrete_gradient.py).

The discrete gradient of every flavor that has one: its defining property (W(e1) - W(e0) = Q_dg . (e1 - e0) to
round-off), its consistency with the midpoint force (O(|de|^2)), no net force or moment, its derivative against
finite differences; the constraints' discrete gradient; and runs: free flight in the plane over 1e5 steps and
in space, the compiled step against the Python reference, the shipped pendulum to 100 s, Rayleigh damping, and
the scene's errors.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.kernels.variants import variant_info
from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import Constraints
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.scene import Scene, SceneError
from ancfgen.scene.build import Model
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.solvers.energy_momentum import constraint_discrete_gradient
from ancfgen.symbolic.elements import VARIANTS
from tests.test_dynamics import momenta, spinning_state
from tests.test_elements import FLAVORS, _ids, _mesh, _random_state

SCENES = Path(__file__).resolve().parents[1] / "scenes"
WITH_DG = [c for c in FLAVORS if variant_info(c[0]).flavor(c[1], c[2]).discrete_gradient]
SOFT = Material(E=2e8, nu=0.0, rho=7850.0)
SQUARE = Section("rectangle", height=0.01, width=0.01)


def test_which_variants_have_a_discrete_gradient():
    """Every variant whose energy depends on gradient vectors through their invariants has one; the geometrically
    exact beams (a rotation coordinate) and the plates whose energy reads the orientation of r_x x r_y do not,
    and say why."""
    without = {}
    for v in VARIANTS:
        for f in variant_info(v).flavors:
            if not f.discrete_gradient:
                without.setdefault(v, set()).add(f.discrete_gradient_refused.split(": ", 1)[1].split(" (")[0])
    assert set(without) == {"geb2d", "geb2d_quadratic", "plate3433", "plate3443_shear"}
    assert without["geb2d"] == {"its nodal vectors carry components other than the position"}
    assert without["plate3433"] == {("the density is not a function of the invariants of its vectors: it reads "
                                     "their orientation")}


def _net(m, Q: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(net force on the positions, net moment sum_a a x Q_a about the origin over all nodal vectors a)."""
    el = m.element
    D, dim = el.n_components, el.dim
    Qv, ev = Q.reshape(-1, D)[:, :dim], e.reshape(-1, D)[:, :dim]
    position = np.tile([name == "r" for name in el.node_vectors], m.n_nodes)
    force = Qv[position].sum(axis=0)
    if dim == 2:
        return force, np.atleast_1d((ev[:, 0] * Qv[:, 1] - ev[:, 1] * Qv[:, 0]).sum())
    return force, np.cross(ev, Qv).sum(axis=0)


@pytest.mark.parametrize("case", WITH_DG, ids=_ids)
def test_discrete_gradient_property(case):
    """W(e1) - W(e0) = Q_dg . (e1 - e0) to round-off for steps from 0.1 to 1e-7 (the midpoint force misses it by
    O(|de|^3)); Q_dg - Q(e_m) = O(|de|^2); no net force, and no net moment about the midpoint configuration."""
    variant, options, law = case
    m = _mesh(variant, options, arc=True, law=law)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e0 = _random_state(m, 0.05, 3)
    d = np.random.default_rng(5).standard_normal(m.n_dof) * np.abs(e0).max()
    gaps = []
    for step in (1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-7):
        e1 = e0 + step * d
        Q, _ = asm.discrete_gradient(e0, e1)
        W0, W1 = asm.strain_energy(e0), asm.strain_energy(e1)
        Qm, _, _ = asm.internal(0.5 * (e0 + e1), tangent=False)
        size = abs(W0) + abs(W1) + np.abs(Q * (e1 - e0)).sum()
        assert abs(Q @ (e1 - e0) - (W1 - W0)) < 1e-12 * size, (step, Q @ (e1 - e0), W1 - W0)
        force, moment = _net(m, Q, 0.5 * (e0 + e1))
        scale = np.abs(Q).max() * np.abs(e0).max()
        assert np.abs(force).max() < 1e-11 * np.abs(Q).max() and np.abs(moment).max() < 1e-11 * scale
        if 1e-4 <= step <= 1e-2:
            gaps.append(np.linalg.norm(Q - Qm) / np.linalg.norm(Qm))
    slope = np.polyfit(np.log([1e-2, 1e-3, 1e-4]), np.log(gaps), 1)[0]
    assert 1.8 < slope < 2.2, gaps


@pytest.mark.parametrize("case", WITH_DG, ids=_ids)
def test_discrete_gradient_derivative(case):
    """|Q_dg(e0, e1 + h d) - Q_dg(e0, e1) - h K_dg d| = O(h^2): the Newton matrix is the derivative by e1."""
    variant, options, law = case
    m = _mesh(variant, options, arc=True, law=law)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e0 = _random_state(m, 0.05, 3)
    rng = np.random.default_rng(6)
    e1 = e0 + 0.02 * rng.standard_normal(m.n_dof) * np.abs(e0).max()
    d = rng.standard_normal(m.n_dof)
    Q, K = asm.discrete_gradient(e0, e1, tangent=True)
    hs = [1e-5 / 2**k for k in range(5)]
    rest = [np.linalg.norm(asm.discrete_gradient(e0, e1 + h * d)[0] - Q - h * (K @ d)) for h in hs]
    assert 1.9 < np.polyfit(np.log(hs), np.log(rest), 1)[0] < 2.1, rest


@pytest.mark.parametrize("kind, n_q, params, quadratic", [
    ("unit_length2d", 2, (), False), ("unit_length3d", 3, (), False),
    ("rigid_point_ground2d", 3, (0.3, -0.2, 1.0, 2.0), False), ("orthogonal3d", 6, (), True),
    ("slope_angle2d", 2, (0.4,), True)])
def test_constraint_discrete_gradient(kind, n_q, params, quadratic):
    """G_dg (e1 - e0) = g(e1) - g(e0) to round-off; G_dg - G(e_m) = O(|de|^2) for the nonlinear constraints, and
    round-off for the linear and quadratic ones (G(e_m) is their exact discrete gradient)."""
    rng = np.random.default_rng(7)
    cs = Constraints(n_q)
    cs.add(kind, range(n_q), params)
    e0 = rng.standard_normal(n_q) + 1.0
    d = rng.standard_normal(n_q)
    gaps = []
    for step in (1e-1, 1e-2, 1e-3, 1e-6):
        e1 = e0 + step * d
        g0, g1 = cs.evaluate(e0, 0.0, jacobian=False)[0], cs.evaluate(e1, 0.0, jacobian=False)[0]
        _, G_m, _ = cs.evaluate(0.5 * (e0 + e1), 0.0)
        G = constraint_discrete_gradient(G_m, g0, g1, e1 - e0)
        assert np.allclose(G @ (e1 - e0), g1 - g0, rtol=0, atol=1e-14 * (1 + np.abs(g1).max()))
        if step >= 1e-3:
            gaps.append(abs(G - G_m).max())
    if quadratic:
        assert max(gaps) < 1e-13 * abs(G_m).max()
    else:
        slope = np.polyfit(np.log([1e-1, 1e-2, 1e-3]), np.log(gaps), 1)[0]
        assert 1.8 < slope < 2.2, gaps


def _free_cable(n_el=4):
    m = straight_line(ElementType("cable2d"), [0, 0], [1.0, 0], n_el, SOFT, SQUARE)
    return m, Assembly(m, np.zeros(m.n_dof, bool))


def test_free_flight_conserves_energy_and_momenta_over_1e5_steps():
    """A spinning, translating cable (tests/test_dynamics.py, where generalized-alpha at rho_inf = 1 keeps energy
    and angular momentum to 7.5e-6): 1e5 steps of 1e-3 s, energy, angular and linear momentum to 1e-10."""
    m, asm = _free_cable()
    M = asm.mass_matrix()
    rows = []

    def record(st, info):
        p, L = momenta(m, M, st.q, st.v)
        rows.append((0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q), L, *p))

    settings = DynamicSettings(t_end=100.0, h=1e-3, scheme="energy_momentum", energy_tolerance=None)
    result = integrate(asm, None, None, settings, v0=spinning_state(m), record=record, every=1000)
    assert result.converged and result.steps == 100000 and result.compiled_step
    a = np.array(rows)
    assert len(a) == 101
    assert np.abs(a[:, 0] - a[0, 0]).max() < 1e-10 * a[0, 0]
    assert np.abs(a[:, 1] - a[0, 1]).max() < 1e-10 * abs(a[0, 1])
    assert np.abs(a[:, 2:] - a[0, 2:]).max() < 1e-10 * np.abs(a[0, 2:]).max()


def test_free_flight_in_space():
    """A spatial beam (beam3243, St. Venant-Kirchhoff) thrown spinning about a skew axis: energy and the angular
    momentum vector sum_a q_a x (M v)_a kept to 1e-11 over 500 steps, on the compiled and the Python step alike."""
    el = ElementType("beam3243")
    m = straight_line(el, [0, 0, 0], [1.0, 0, 0], 3, Material(E=2e7, nu=0.3, rho=1000.0),
                      Section("rectangle", height=0.05, width=0.04))
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    M = asm.mass_matrix()
    omega = np.array([0.5, 2.0, 3.0])
    nodes = m.nodes
    v = np.cross(omega, nodes.reshape(-1, 3)).reshape(nodes.shape)
    v[:, 0, :] += [0.2, -0.1, 0.3]
    v0 = v.ravel()
    energies, momenta_ = {}, {}
    for compiled in (True, False):
        rows: list[tuple[float, ...]] = []

        def record(st, info, rows=rows):
            L = np.cross(st.q.reshape(-1, 3), (M @ st.v).reshape(-1, 3)).sum(axis=0)
            rows.append((0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q), *L))

        settings = DynamicSettings(t_end=0.5, h=1e-3, scheme="energy_momentum", energy_tolerance=None,
                                   compiled=compiled, tol_increment=1e-12)
        result = integrate(asm, None, None, settings, v0=v0, record=record, every=50)
        assert result.converged and result.compiled_step == compiled
        a = np.array(rows)
        energies[compiled], momenta_[compiled] = a[:, 0], a[:, 1:]
        assert np.abs(a[:, 0] - a[0, 0]).max() < 1e-11 * a[0, 0]
        assert np.abs(a[:, 1:] - a[0, 1:]).max() < 1e-11 * np.abs(a[0, 1:]).max()
    assert np.allclose(momenta_[True], momenta_[False], rtol=0, atol=1e-12 * np.abs(momenta_[True]).max())


def _pendulum_model(**solver) -> tuple[Model, DynamicSettings]:
    data = tomllib.loads((SCENES / "pendulum.toml").read_text())
    data["solver"].pop("rho_inf")
    data["solver"].update(scheme="energy_momentum", **solver)
    scene = Scene.from_dict(data, source="pendulum.toml")
    return Model.from_scene(scene), scene.solver


def test_compiled_step_equals_the_python_reference():
    """The pinned pendulum under gravity (a constraint, its multipliers, gravity at the midpoint): the compiled
    step and EnergyMomentumStep.step give the same trajectory over 200 steps: q to 1e-13 (Newton's tolerance), v to
    1e-9 of its size (v_n+1 = 2 x / h - v_n: the round-off of the two LU solves, band and sparse, times 2 / h, and
    kept by the alternating recursion)."""
    model, s = _pendulum_model(t_end=0.2, tol_increment=1e-13)
    runs = {}
    for compiled in (True, False):
        settings = dataclasses.replace(s, compiled=compiled)
        runs[compiled] = integrate(model.assembly, model.loads, model.constraints, settings, v0=model.v0).state
    assert np.abs(runs[True].q - runs[False].q).max() < 1e-13
    assert np.abs(runs[True].v - runs[False].v).max() < 1e-9 * np.abs(runs[True].v).max()
    assert np.abs(runs[True].lam - runs[False].lam).max() < 1e-9 * np.abs(runs[True].lam).max()


def test_the_shipped_pendulum_runs_100_s():
    """scenes/pendulum.toml to 100 s (generalized-alpha at rho_inf = 1 blows up at 18.8 s, tests/test_hard_cases.py):
    E_kin + E_strain + V_gravity stays at its start to 1e-10 of the energy in play, the whole way."""
    model, s = _pendulum_model(t_end=100.0)
    asm, loads = model.assembly, model.loads
    M = asm.mass_matrix()
    g = np.array([0.0, -9.81])
    fg = LoadSet(model.mesh, asm.n_dof)
    fg.add_gravity(g)
    f_gravity = fg.configuration_independent(0.0)
    totals, kinetic = [], []

    def record(st, info):
        kinetic.append(0.5 * st.v @ (M @ st.v))
        totals.append(kinetic[-1] + asm.strain_energy(st.q) - f_gravity @ (st.q - asm.e_ref))

    result = integrate(asm, loads, model.constraints, s, v0=model.v0, record=record, every=1000)
    assert result.converged and result.state.t == 100.0
    swing = max(kinetic)
    assert swing > 3.0  # it swings: the drop of the centre of mass is 0.5 m x 0.785 kg x 9.81 = 3.85 J
    assert np.abs(np.array(totals) - totals[0]).max() < 1e-10 * swing


def test_rayleigh_damping_only_removes_energy():
    """With Rayleigh damping the energy falls at every step (dE = -h v_m.D v_m, module docstring)."""
    m, asm = _free_cable()
    M = asm.mass_matrix()
    totals = []

    def record(st, info):
        totals.append(0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q))

    settings = DynamicSettings(t_end=0.5, h=1e-3, scheme="energy_momentum", energy_tolerance=None,
                               rayleigh_mass=2.0, rayleigh_stiffness=1e-4)
    integrate(asm, None, None, settings, v0=spinning_state(m), record=record, every=1)
    drops = np.diff(totals)
    assert np.all(drops < 1e-12 * totals[0]) and totals[-1] < 0.5 * totals[0]


def test_scene_errors_name_the_key():
    data = tomllib.loads((SCENES / "pendulum.toml").read_text())
    data["solver"].update(scheme="energy_momentum", error_tolerance=1e-4)
    with pytest.raises(SceneError, match=r"\[solver.error_tolerance\] .*no error estimate"):
        Scene.from_dict(data, source="pendulum.toml")
    data = tomllib.loads((SCENES / "pendulum.toml").read_text())
    data["solver"]["scheme"] = "energy_momentum"
    data["element"]["variant"] = "geb2d"
    with pytest.raises(SceneError, match=r"\[solver.scheme\] .*geb2d .*components other than the position"):
        Scene.from_dict(data, source="pendulum.toml")
