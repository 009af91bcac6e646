"""Implicit dynamics: conservation in free flight, the flexible pendulum, constraints and their Jacobians."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.generated import constraints_binding
from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import ConstraintError, Constraints, clamp, pin, prescribe, rheonomic_clamp
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.dynamics import DynamicSettings, integrate
from ancfgen.study import models

PENDULUM_MATERIAL = Material(E=2e8, nu=0.0, rho=7850.0)  # soft: visibly flexible
PENDULUM_SECTION = Section("rectangle", height=0.01, width=0.01)
G = np.array([0.0, -9.81])


def _mesh(n_el, variant="cable2d", material=PENDULUM_MATERIAL, section=PENDULUM_SECTION):
    return straight_line(ElementType(variant), [0, 0], [1.0, 0], n_el, material, section)


def momentum_weights(m):
    """w[a]: rho int S_a dV per nodal vector (linear momentum p = sum_a w_a v_a)."""
    fa = m.element.gravity(m.params)
    w = np.zeros((m.n_dof // m.element.dim,))
    np.add.at(w, (m.dofs[:, 0::2] // m.element.dim).ravel(), fa.ravel())
    return w


def momenta(m, M, q, v):
    w = momentum_weights(m)
    qx, qy, vx, vy = q[0::2], q[1::2], v[0::2], v[1::2]
    Ms = M[0::2][:, 0::2]
    return np.array([w @ vx, w @ vy]), qx @ (Ms @ vy) - qy @ (Ms @ vx)


def spinning_state(m, omega=3.0, velocity=(0.3, -0.2), center=(0.5, 0.0)):
    """Rigid motion: v = v0 + omega x (r - c) for positions, omega x r_x for slopes."""
    nodes, v = m.nodes, np.zeros_like(m.nodes)
    rel = nodes[:, 0, :] - center
    v[:, 0, :] = np.asarray(velocity) + omega * np.stack([-rel[:, 1], rel[:, 0]], axis=1)
    v[:, 1, :] = omega * np.stack([-nodes[:, 1, 1], nodes[:, 1, 0]], axis=1)
    return v.ravel()


def test_free_flight_conserves_momentum_and_energy():
    """10^4 steps of a spinning, translating, unconstrained cable without gravity (h = 1e-3 s).

    Linear momentum is conserved to round-off. Angular momentum and energy are not conserved exactly by the
    trapezoidal family for nonlinear forces: with rho_inf = 1 they oscillate with a bounded O(h^2) amplitude
    (measured 7.5e-6 relative at h = 1e-3, 1.9e-6 at 5e-4: the axial vibration excited by the spin-up is
    resolved with omega h ~ 0.25) and do not drift; with rho_inf = 0.6 the energy decays."""
    m = _mesh(4)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    M = asm.mass_matrix()
    runs = {}
    for rho_inf in (1.0, 0.6):
        rows = []

        def record(st, info, rows=rows):
            p, J = momenta(m, M, st.q, st.v)
            rows.append((*p, J, 0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q)))

        r = integrate(asm, None, None, DynamicSettings(t_end=10.0, h=1e-3, rho_inf=rho_inf, newton="modified"),
                      v0=spinning_state(m), record=record, every=10)
        assert r.converged and r.steps == 10_000
        runs[rho_inf] = np.array(rows)
    for rows in runs.values():
        drift = np.abs(rows - rows[0]) / np.abs(rows[0])
        assert drift[:, :2].max() < 1e-13  # linear momentum: to round-off
        assert drift[:, 2].max() < 2e-5  # angular momentum: bounded
    energy = runs[1.0][:, 3] / runs[1.0][0, 3] - 1
    half = len(energy) // 2
    assert np.abs(energy).max() < 2e-5
    assert np.abs(energy[half:]).max() < 1.5 * np.abs(energy[:half]).max()  # no growth over 10^4 steps
    damped = runs[0.6][:, 3] / runs[0.6][0, 3] - 1
    assert damped[-200:].mean() < energy[-200:].mean() - 1e-6  # numerical dissipation takes energy out
    assert damped.max() < 2e-5


def pendulum(n_el, h, t_end, rho_inf=1.0, newton="full", every=1):
    """Cable pinned at (0, 0), released from the horizontal at rest under gravity."""
    m, asm, loads, cs = models.pendulum(ElementType("cable2d"), n_el, PENDULUM_MATERIAL, PENDULUM_SECTION)
    M = asm.mass_matrix()
    F = loads.force(m.e_ref)
    out = []

    def record(st, info):
        energy = 0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q) - F @ (st.q - m.e_ref)
        violation = np.abs(cs.evaluate(st.q, st.t, jacobian=False)[0]).max()
        out.append({"t": st.t, "energy": energy, "tip": st.q[[m.dof(n_el, "r", 0), m.dof(n_el, "r", 1)]],
                    "lam": st.lam.copy(), "qdd": st.qdd.copy(), "violation": violation})

    r = integrate(asm, loads, cs, DynamicSettings(t_end=t_end, h=h, rho_inf=rho_inf, newton=newton),
                  record=record, every=every)
    assert r.converged, r.message
    return m, out


def test_pendulum_energy_error_small_and_second_order():
    """rho_inf = 1: the total energy error over 2 s is below 1e-4 of m g L / 2 at h = 1e-3, and it
    shrinks with h like h^2."""
    scale = PENDULUM_MATERIAL.rho * PENDULUM_SECTION.area * 9.81 * 0.5  # m g L / 2 = 3.85 J
    errors = {}
    for h in (2e-3, 1e-3):
        _, out = pendulum(8, h, 2.0, every=10)
        errors[h] = max(abs(o["energy"]) for o in out) / scale
    assert errors[1e-3] < 1e-4, errors
    order = np.log2(errors[2e-3] / errors[1e-3])
    assert 1.5 < order < 2.6, (errors, order)


def test_pendulum_multiplier_is_the_pin_reaction_and_constraint_holds():
    """Momentum balance of the whole cable: d p/dt = m g - lambda (G = I on the pinned position)."""
    m, out = pendulum(8, 1e-3, 0.6, every=50)
    w = momentum_weights(m)
    mass = w[0::2].sum()  # w over position vectors sums to the mass
    for o in out[1:]:
        qdd = o["qdd"]
        pdot = np.array([w @ qdd[0::2], w @ qdd[1::2]])
        reaction = pdot - mass * G
        np.testing.assert_allclose(-o["lam"], reaction, rtol=1e-8, atol=1e-8 * mass * 9.81)
        assert o["violation"] <= 1e-10
    assert np.linalg.norm(out[-1]["lam"]) > 0.5 * mass * 9.81  # a real reaction, not a trivial zero


def test_pendulum_converges_in_h_and_elements():
    """Tip position at t = 0.5 s: differences between successive h shrink at second order, and the
    element refinement converges."""
    tips = {h: pendulum(8, h, 0.5, every=10_000)[1][-1]["tip"] for h in (4e-3, 2e-3, 1e-3)}
    d1 = np.linalg.norm(tips[4e-3] - tips[2e-3])
    d2 = np.linalg.norm(tips[2e-3] - tips[1e-3])
    assert 3.0 < d1 / d2 < 5.0, (d1, d2)
    by_n = {n: pendulum(n, 1e-3, 0.5, every=10_000)[1][-1]["tip"] for n in (4, 8, 16)}
    e1 = np.linalg.norm(by_n[4] - by_n[8])
    e2 = np.linalg.norm(by_n[8] - by_n[16])
    assert e2 < e1 / 4, (e1, e2)


def test_modified_newton_matches_full_newton():
    _, full = pendulum(8, 1e-3, 0.3, newton="full", every=100)
    _, mod = pendulum(8, 1e-3, 0.3, newton="modified", every=100)
    np.testing.assert_allclose(mod[-1]["tip"], full[-1]["tip"], atol=1e-8)


@pytest.mark.parametrize("kind", sorted(constraints_binding.SIZES))
def test_constraint_jacobian_and_hessian_taylor(kind):
    n_q, n_g, n_c = constraints_binding.SIZES[kind]
    rng = np.random.default_rng(abs(hash(kind)) % 2**32)
    cs = Constraints(n_q)
    cs.add(kind, range(n_q), list(rng.uniform(0.2, 1.0, n_c)))
    q, d, lam = rng.standard_normal(n_q), rng.standard_normal(n_q), rng.standard_normal(n_g)
    g, Gm, H = cs.evaluate(q, 0.0, lam)
    hs = [1e-3 / 2**k for k in range(4)]
    rg, rh = [], []
    for h in hs:
        gh, Gh, _ = cs.evaluate(q + h * d, 0.0)
        rg.append(np.linalg.norm(gh - g - h * (Gm @ d)))
        rh.append(np.linalg.norm(Gh.T @ lam - Gm.T @ lam - h * (H @ d)))
    for r in (rg, rh):
        if max(r) < 1e-14:  # linear constraint: the remainder is zero
            continue
        slope = np.polyfit(np.log(hs), np.log(r), 1)[0]
        assert 1.9 < slope < 2.1, (kind, r)


def test_rheonomic_clamp_follows_the_angle():
    m = _mesh(2)
    cs = Constraints(m.n_dof)
    rheonomic_clamp(cs, m, 0, lambda t: 0.5 * t)
    e = m.e_ref.copy()
    theta = 0.7
    e[m.dof(0, "r_x", 0)], e[m.dof(0, "r_x", 1)] = 1.3 * np.cos(theta), 1.3 * np.sin(theta)
    g, _, _ = cs.evaluate(e, theta / 0.5)
    assert np.abs(g).max() < 1e-15
    assert np.abs(cs.evaluate(e, 1.0)[0]).max() > 1e-3


def test_bad_constraint_definitions_are_clear_errors():
    m = _mesh(4)
    cs = Constraints(m.n_dof)
    with pytest.raises(ConstraintError, match="node 9 out of range"):
        pin(cs, m, 9)
    with pytest.raises(ConstraintError, match="r_y"):
        prescribe(cs, m, 0, "r_y", 0, 0.0)
    with pytest.raises(ConstraintError, match="unknown constraint type"):
        cs.add("weld", [0, 1])
    clamp(cs, m, 0)
    pin(cs, m, 0)  # the position is already clamped
    with pytest.raises(ConstraintError, match="redundant constraints: pin node 0"):
        cs.check(m.e_ref, np.arange(m.n_dof))
    fixed_only = Constraints(m.n_dof)
    pin(fixed_only, m, 0)
    with pytest.raises(ConstraintError, match="only on fixed coordinates"):
        fixed_only.check(m.e_ref, np.arange(4, m.n_dof))


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_compiled_step_equals_python_reference(newton):
    """The C Newton loop (banded LU, RCM ordering) and the Python/SciPy reference step agree."""
    runs = {}
    for compiled in (True, False):
        m = _mesh(8)
        asm = Assembly(m, np.zeros(m.n_dof, bool))
        loads = LoadSet(m)
        loads.add_gravity(G)
        cs = Constraints(m.n_dof)
        rheonomic_clamp(cs, m, 0, lambda t: 2.0 * t**2)
        r = integrate(asm, loads, cs, DynamicSettings(t_end=0.2, h=2e-3, newton=newton, compiled=compiled))
        assert r.converged
        runs[compiled] = r
    np.testing.assert_allclose(runs[True].state.q, runs[False].state.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs[True].state.lam, runs[False].state.lam, rtol=1e-6,
                               atol=1e-6 * np.abs(runs[False].state.lam).max())
    assert runs[True].newton_iterations == runs[False].newton_iterations


def test_rayleigh_damping_dissipates_and_compiled_equals_reference():
    """D = alpha M + beta K_0 on the pendulum: energy decays faster than undamped; both step paths agree."""
    finals = {}
    for compiled in (True, False):
        for beta in (0.0, 1e-3):
            m = _mesh(6)
            asm = Assembly(m, np.zeros(m.n_dof, bool))
            loads = LoadSet(m)
            loads.add_gravity(G)
            cs = Constraints(m.n_dof)
            pin(cs, m, 0)
            settings = DynamicSettings(t_end=0.3, h=1e-3, rho_inf=1.0, rayleigh_mass=0.5, rayleigh_stiffness=beta,
                                       compiled=compiled)
            r = integrate(asm, loads, cs, settings)
            assert r.converged
            M, F = asm.mass_matrix(), loads.force(m.e_ref)
            st = r.state
            finals[compiled, beta] = (st.q, 0.5 * st.v @ (M @ st.v) + asm.strain_energy(st.q) - F @ (st.q - m.e_ref))
    for beta in (0.0, 1e-3):
        np.testing.assert_allclose(finals[True, beta][0], finals[False, beta][0], atol=1e-9)
        assert finals[True, beta][1] < -1e-3  # dissipated (the undamped run keeps E to 1e-5 J)
    assert finals[True, 1e-3][1] < finals[True, 0.0][1]


def _clamped_cantilever() -> tuple[Assembly, LoadSet]:
    """Four cable2d elements, node 0 clamped (its 4 coordinates fixed), and an empty load set."""
    m = _mesh(4)
    fixed = np.zeros(m.n_dof, bool)
    fixed[:4] = True
    return Assembly(m, fixed), LoadSet(m)


def test_time_dependent_force_moves_the_compiled_and_reference_alike():
    runs = {}
    for compiled in (True, False):
        asm, loads = _clamped_cantilever()
        loads.add_force(4, [0.0, -0.5], factor=lambda t: np.sin(20 * t))
        r = integrate(asm, loads, None, DynamicSettings(t_end=0.2, h=1e-3, compiled=compiled))
        runs[compiled] = r.state.q
    np.testing.assert_allclose(runs[True], runs[False], atol=1e-10)
    assert np.abs(runs[True] - _mesh(4).e_ref).max() > 1e-3


def test_convergence_sizes_of_coordinates_and_residuals():
    """Newton tests |dq_i| / size_i and |g_r| / size_r: positions and position residuals by the length
    scale, slopes, angles and unit-length residuals by 1 (so a model in millimetres keeps its slopes'
    tolerance)."""
    from ancfgen.model.constraints import transverse_fibres
    from ancfgen.model.rigid import RigidBody2D

    m = _mesh(2, "beam2d_full")
    body = RigidBody2D(1.0, 0.1, (0.0, 0.0))
    asm = Assembly(m, np.zeros(m.n_dof + 3, bool), (body,))
    sizes = asm.coordinate_scales(1000.0)
    np.testing.assert_array_equal(sizes[:6], [1000.0, 1000.0, 1.0, 1.0, 1.0, 1.0])  # r, r_x, r_y of node 0
    np.testing.assert_array_equal(sizes[-3:], [1000.0, 1000.0, 1.0])  # x, y, theta
    cs = Constraints(asm.n_dof)
    pin(cs, m, 0)
    transverse_fibres(cs, m, [1])
    cs.add("coordinate", [asm.body_dofs(0)[2]], [0.0])
    np.testing.assert_array_equal(cs.row_scales(sizes), [1000.0, 1000.0, 1.0, 1.0])


def test_nodal_moments_take_the_compiled_step():
    """A cantilever under a tip moment with a time factor (configuration-dependent: it follows the node's
    rotation): the compiled step (the generated load kernel in the stepper) equals the Python reference step,
    iteration for iteration; the result says which step ran and why."""
    runs = {}
    for compiled in (True, False):
        asm, loads = _clamped_cantilever()
        loads.add_moment(4, 2.0, factor=lambda t: np.sin(15 * t))
        r = integrate(asm, loads, None, DynamicSettings(t_end=0.2, h=1e-3, compiled=compiled))
        assert r.converged and r.compiled_step == compiled
        assert ("python_step_reason" in r.statistics()) == (not compiled)
        runs[compiled] = r
    np.testing.assert_allclose(runs[True].state.q, runs[False].state.q, rtol=0, atol=1e-11)
    assert runs[True].newton_iterations == runs[False].newton_iterations
    assert np.abs(runs[True].state.q - _mesh(4).e_ref).max() > 1e-3
