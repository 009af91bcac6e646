"""A point sliding without friction along a cable: the joint follows its parameter from element to element."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.constraints import ConstraintError, Constraints, slide
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.model.rigid import RigidBody2D, SlidingCoordinate
from ancfgen.solvers.dynamics import DynamicSettings, integrate

G = 9.81


def bead_on(mesh, sigma0, fixed_cable=True, mass=0.1):
    el = mesh.element
    k = min(int(sigma0), mesh.n_elements - 1)
    xi = np.array([[sigma0 - k]])
    N = el.basis_derivatives(xi, (0,))[0]
    L = mesh.params[k, el.params.index("L")]
    scale = np.array([1.0, L, 1.0, L])
    s0 = (N * scale) @ mesh.e_ref[mesh.dofs[k]].reshape(4, 2)
    bead = RigidBody2D(mass, 1e-6, tuple(s0), 0.0)
    bodies = (bead, SlidingCoordinate(sigma0))
    fixed = np.zeros(mesh.n_dof + 4, bool)
    fixed[: mesh.n_dof] = fixed_cable
    asm = Assembly(mesh, fixed, bodies)
    bead_dofs, sigma = asm.body_dofs(0), asm.body_dofs(1)[0]
    cs = Constraints(asm.n_dof)
    slide(cs, mesh, sigma, bead_dofs[:2], sigma0)
    loads = LoadSet(mesh, asm.n_dof)
    loads.add_dof_force(bead_dofs[1], -mass * G)
    return asm, cs, loads, bead_dofs, sigma


def test_bead_slides_down_an_incline_across_elements():
    """s(t) = g sin(alpha) t^2 / 2 along a fixed straight guide, crossing element boundaries."""
    alpha = 0.4
    L = 2.0
    mesh = straight_line(ElementType("cable2d"), [0, 0], [L * np.cos(alpha), -L * np.sin(alpha)], 5,
                         Material(2e11), Section("rectangle", 0.01, 0.01))
    asm, cs, loads, bead, sigma = bead_on(mesh, 0.2)
    t_end = 0.8
    r = integrate(asm, loads, cs, DynamicSettings(t_end=t_end, h=1e-3, rho_inf=0.9), q0=asm.e_ref)
    assert r.converged, r.message
    travelled = (r.state.q[sigma] - 0.2) * L / 5
    assert r.state.q[sigma] > 3.0  # crossed three element boundaries
    assert travelled == pytest.approx(G * np.sin(alpha) * t_end**2 / 2, rel=1e-6)
    start = asm.e_ref[bead[:2]]
    np.testing.assert_allclose(r.state.q[bead[:2]] - start, travelled * np.array([np.cos(alpha), -np.sin(alpha)]),
                               atol=1e-9)


def test_bead_on_a_circular_guide_is_a_pendulum():
    """On a fixed arc of radius R (from -30 to -150 degrees), released 45 degrees from the bottom: the bead
    swings through several elements, keeps its energy and stays on the circle (the cubic interpolation of
    the arc is accurate to ~1e-7 R at 16 elements)."""
    R = 1.0
    mesh = circular_arc(ElementType("cable2d"), [0, 0], R, -np.pi / 6, -5 * np.pi / 6, 16, Material(2e11),
                        Section("rectangle", 0.01, 0.01))
    asm, cs, loads, bead, sigma = bead_on(mesh, 2.0)
    m = asm.bodies[0].mass
    energies, radii, sigmas = [], [], []

    def record(st, info):
        x, y = st.q[bead[:2]]
        vx, vy = st.v[bead[:2]]
        energies.append(0.5 * m * (vx * vx + vy * vy) + m * G * y)
        radii.append(np.hypot(x, y))
        sigmas.append(st.q[sigma])

    r = integrate(asm, loads, cs, DynamicSettings(t_end=2.0, h=1e-3, rho_inf=0.95), q0=asm.e_ref,
                  record=record, every=10)
    assert r.converged, r.message
    assert np.ptp(sigmas) > 11.5  # swings from sigma = 2 to 14 (symmetric about the bottom at 8)
    assert np.ptp(energies) < 1e-5 * m * G * R  # measured 6.4e-7
    assert np.abs(np.array(radii) - R).max() < 2e-6 * R  # measured 7.6e-7: the cubic arc's own error


def test_slider_leaving_the_cable_stops_with_a_message():
    mesh = straight_line(ElementType("cable2d"), [0, 0], [1.0, -1.0], 2, Material(2e11),
                         Section("rectangle", 0.01, 0.01))
    asm, cs, loads, _, _ = bead_on(mesh, 1.5)
    r = integrate(asm, loads, cs, DynamicSettings(t_end=2.0, h=1e-3, rho_inf=0.9), q0=asm.e_ref)
    assert not r.converged and "left the cable" in r.message and 0 < r.state.t < 2.0
    with pytest.raises(ConstraintError, match="outside"):
        slide(Constraints(asm.n_dof), mesh, asm.body_dofs(1)[0], asm.body_dofs(0)[:2], 3.0)
