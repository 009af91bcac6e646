"""Bending frequencies of the shear-deformable planar beams against Timoshenko's simply supported beam.

Reference computed here: for w = W sin(k x), psi = Psi cos(k x), k = n pi / L, the Timoshenko equations
rho A w_tt = k_s G A (w'' - psi'), rho I psi_tt = E I psi'' + k_s G A (w' - psi) give
(k_s G A k^2 - rho A w^2)(E I k^2 + k_s G A - rho I w^2) = (k_s G A k)^2, the lower root the bending branch
(rho I = 0 for the elements without rotary inertia). Supports: x, y at node 0, y at the last node."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.eigen import natural_modes
from ancfgen.study.models import cowper

E, NU, RHO, T, L = 2.0e11, 0.3, 7800.0, 0.05, 1.0
G, KS = E / (2 * (1 + NU)), cowper(NU)


def timoshenko(n, height, rotary):
    A, I, k = height * T, T * height**3 / 12, n * np.pi / L
    rI = RHO * I if rotary else 0.0
    a = rI * RHO * A
    b = -(RHO * A * (E * I * k**2 + KS * G * A) + rI * KS * G * A * k**2)
    c = KS * G * A * k**2 * (E * I * k**2 + KS * G * A) - (KS * G * A * k) ** 2
    return np.sqrt(-c / b if a == 0 else (-b - np.sqrt(b * b - 4 * a * c)) / (2 * a))


def bending_omegas(variant, n_el, height, count=3):
    mesh = straight_line(ElementType(variant), [0.0, 0.0], [L, 0.0], n_el, Material(E, NU, RHO),
                         Section("rectangle", height, T))
    fixed = np.zeros(mesh.n_dof, bool)
    fixed[[mesh.dof(0, "r", 0), mesh.dof(0, "r", 1), mesh.dof(mesh.end_node, "r", 1)]] = True
    modes = natural_modes(Assembly(mesh, fixed), k=8)
    out = [w for w, phi in zip(modes.omegas, modes.shapes)
           if np.abs(mesh.node_values(phi)[:, 0, 1]).sum() > np.abs(mesh.node_values(phi)[:, 0, 0]).sum()]
    return np.array(out[:count])


@pytest.mark.parametrize("variant, rotary, order, err16", [
    ("geb2d_quadratic", True, 3.8, 3e-4),  # measured (H/L = 0.2) 2.9e-6 3.9e-5 1.7e-4; order 4
    ("geb2d", True, 1.9, 5e-2),  # 4.5e-3 1.5e-2 3.0e-2 (H/L = 0.05: 4.3e-2 3rd); order 2
    ("cable2d_shear", False, 1.9, 5e-3),  # 8.8e-5 1.1e-3 3.9e-3; order 2: its mass is the constant
                                          # Bernoulli-Euler one, not the sheared field's
])
@pytest.mark.parametrize("height", [0.05, 0.2])
def test_bending_frequencies_converge_to_timoshenko(variant, rotary, order, err16, height):
    ref = np.array([timoshenko(n, height, rotary) for n in (1, 2, 3)])
    e16 = np.abs(bending_omegas(variant, 16, height) / ref - 1)
    e32 = np.abs(bending_omegas(variant, 32, height) / ref - 1)
    assert np.all(e16 < err16), e16
    assert np.all(np.log2(e16 / e32) > order), (e16, e32)


def test_bernoulli_euler_cable_misses_the_shear_frequency_drop():
    """cable2d: the thick beam's frequencies stay 4.9 / 18 / 38 % above Timoshenko at any mesh."""
    ref = np.array([timoshenko(n, 0.2, False) for n in (1, 2, 3)])
    assert np.all(bending_omegas("cable2d", 32, 0.2) / ref - 1 > 0.04)
