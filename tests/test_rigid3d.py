"""Spatial rigid bodies in natural coordinates: the heavy top against an independent Newton-Euler solution,
and torque-free rotation with its invariants."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import Constraints
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Mesh
from ancfgen.model.rigid import RigidBody3D
from ancfgen.solvers.dynamics import DynamicSettings, integrate

A, B, C, RHO = 0.06, 0.06, 0.3, 7800.0
S = np.array([0.0, 0.0, -C / 2])  # body point pinned to the origin (the bottom of the top)
G = np.array([0.0, 0.0, -9.81])


def top_state(tilt=0.5, spin=25.0):
    """Axes tilted about the world x axis; spinning about the body's own axis; pinned at S."""
    R = Rotation.from_rotvec([tilt, 0.0, 0.0]).as_matrix()
    omega = R @ np.array([0.0, 0.0, spin])
    return R, omega


def build(R, omega, gravity=True, pinned=True):
    body = RigidBody3D.box(A, B, C, RHO, tuple(-R @ S), R.T)
    mesh = Mesh.empty(ElementType("cable2d"))
    asm = Assembly(mesh, np.zeros(12, bool), (body,))
    cs = Constraints(asm.n_dof)
    dofs = asm.body_dofs(0)
    body.add_rigidity(cs, dofs)
    if pinned:
        cs.add("natural_point_ground3d", dofs, [*S, 0.0, 0.0, 0.0], label="pivot")
    loads = LoadSet(mesh, asm.n_dof)
    if gravity:
        for i in range(3):
            loads.add_dof_force(dofs[i], body.mass * G[i])
    q0 = asm.e_ref
    pin = np.zeros(3) if pinned else q0[:3]
    v0 = np.concatenate([np.cross(omega, q0[:3] - pin), *(np.cross(omega, q0[3 + 3 * i:6 + 3 * i]) for i in range(3))])
    return body, asm, cs, loads, q0, v0


def newton_euler_reference(body, R0, omega0, t_end):
    """Rotation about the fixed pivot: J_p w' + w x J_p w = rho x (R^T m g), rho = -S the centre of mass
    seen from the pivot in body axes, J_p = J + m (|rho|^2 I - rho rho^T); quaternion kinematics."""
    m, rho = body.mass, -S
    Jp = np.diag(body.inertia) + m * (rho @ rho * np.eye(3) - np.outer(rho, rho))

    def rhs(t, y):
        R = Rotation.from_quat(y[:4]).as_matrix()
        w = y[4:]
        wdot = np.linalg.solve(Jp, np.cross(rho, R.T @ (m * G)) - np.cross(w, Jp @ w))
        qx, qy, qz, qw = y[:4]
        wx, wy, wz = w  # body rates; q' = 1/2 q (x) (w, 0), scalar-last
        qdot = 0.5 * np.array([qw * wx + qy * wz - qz * wy, qw * wy + qz * wx - qx * wz,
                               qw * wz + qx * wy - qy * wx, -qx * wx - qy * wy - qz * wz])
        return np.concatenate([qdot, wdot])

    y0 = np.concatenate([Rotation.from_matrix(R0).as_quat(), R0.T @ omega0])
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=1e-12, atol=1e-12)
    R = Rotation.from_quat(sol.y[:4, -1] / np.linalg.norm(sol.y[:4, -1])).as_matrix()
    return R @ rho  # centre of mass


def test_heavy_top_matches_newton_euler():
    R0, omega0 = top_state()
    body, asm, cs, loads, q0, v0 = build(R0, omega0)
    t_end = 0.5
    ref = newton_euler_reference(body, R0, omega0, t_end)
    errors = []
    for h in (2e-3, 1e-3):
        r = integrate(asm, loads, cs, DynamicSettings(t_end=t_end, h=h, rho_inf=1.0), q0=q0, v0=v0)
        assert r.converged, r.message
        errors.append(np.linalg.norm(r.state.q[:3] - ref))
        g, _, _ = cs.evaluate(r.state.q, t_end, jacobian=False)
        assert np.abs(g).max() < 1e-11  # rigidity and pivot hold
    assert errors[1] < 2e-3 * C, errors  # measured 1.6e-4 m at h = 1e-3 (0.5 mm path over 2 precession swings)
    assert 3.0 < errors[0] / errors[1] < 5.0, errors  # second order


def test_torque_free_rotation_keeps_momentum_and_energy():
    """A wobbling free body, 4 s at h = 1e-3 with rho_inf = 0.95: measured angular momentum error 3.7e-6 and
    energy error 1.2e-7 relative (second order in h). With rho_inf = 1 (the trapezoidal rule) the index-3
    iteration is not stable for these quadratic rigidity constraints: the velocity-constraint violation
    grows (5e-6 after 0.01 s, 0.55 after 2 s) and the energy error reaches 4 % at 2 s -- the known reason why
    index-3 generalized-alpha needs rho_inf < 1 (Arnold & Bruls 2007); checked here as well."""
    R0 = Rotation.from_rotvec([0.3, -0.2, 0.1]).as_matrix()
    omega0 = np.array([2.0, 0.5, 9.0])  # not about a principal axis: the body wobbles
    body, asm, cs, _, q0, v0 = build(R0, omega0, gravity=False, pinned=False)
    M = asm.mass_matrix()
    E = np.diag([body.mass, *body.second_moments])
    rows = []

    def record(st, info):
        r, u = st.q[:3], st.q[3:].reshape(3, 3)
        rd, ud = st.v[:3], st.v[3:].reshape(3, 3)
        L = body.mass * np.cross(r, rd) + sum(E[i + 1, i + 1] * np.cross(u[i], ud[i]) for i in range(3))
        rows.append((*L, 0.5 * st.v @ (M @ st.v)))

    drift = {}
    for rho_inf, t_end in ((0.95, 4.0), (1.0, 2.0)):  # at rho_inf = 1, Newton fails before 4 s
        rows.clear()
        r = integrate(asm, None, cs, DynamicSettings(t_end=t_end, h=1e-3, rho_inf=rho_inf), q0=q0, v0=v0,
                      record=record, every=20)
        assert r.converged
        a = np.array(rows)
        drift[rho_inf] = (np.abs(a[:, :3] - a[0, :3]).max() / np.linalg.norm(a[0, :3]),
                          np.abs(a[:, 3] / a[0, 3] - 1).max())
    assert drift[0.95][0] < 2e-5 and drift[0.95][1] < 1e-6, drift
    assert drift[1.0][1] > 1e-2, drift  # the rho_inf = 1 instability (documented above)
