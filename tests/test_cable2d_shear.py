"""cable2d_shear (Publication IV): Timoshenko shear in the Bernoulli-Euler ANCF cable.

References computed here: Timoshenko's cantilever P L^3/(3 E I) + P L/(k_s G A) (Cowper's k_s) and Reissner's
shearable, extensible elastica (ancfgen/study/elastica.py, solve_bvp). Clamp: r and the transverse
component of r_x at the root."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.elastica import cantilever_tip
from ancfgen.study.models import cantilever, cowper

L, T, E, NU = 1.0, 0.05, 2.0e11, 0.3
G = E / (2 * (1 + NU))
KS = cowper(NU)


def tip(n_el, height, P, variant="cable2d_shear"):
    mesh, asm = cantilever(ElementType(variant), n_el, L, Material(E, NU, 7800.0), Section("rectangle", height, T),
                           axial_slope=False)
    loads = LoadSet(mesh)
    loads.add_force(mesh.n_nodes - 1, [0.0, -P])
    r = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert r.converged, r.message
    return mesh.node_values(r.e)[-1, 0]


@pytest.mark.parametrize("height", [0.01, 0.2, 0.5])
def test_one_element_reproduces_timoshenko(height):
    """Small deflection: gamma from the moment equilibrium makes the cubic field the exact Timoshenko
    solution (measured ratio 1 - 1e-13 at one element, for H/L = 0.01 ... 0.5); cable2d misses the shear
    part PL/(k G A), 0.3 % ... 47 % of the deflection."""
    I, A = T * height**3 / 12, T * height
    P = 1e-6 * E * I
    ref = P * L**3 / (3 * E * I) + P * L / (KS * G * A)
    for n in (1, 3):
        assert -tip(n, height, P)[1] / ref == pytest.approx(1.0, abs=1e-9)
    bernoulli = -tip(1, height, P, "cable2d")[1] / ref
    assert bernoulli == pytest.approx((L**3 / (3 * E * I)) / (L**3 / (3 * E * I) + L / (KS * G * A)), rel=1e-6)


def test_large_deflection_stalls_at_the_error_of_the_linearized_equilibrium():
    """Publication IV: agreement with Timoshenko at moderate deformation, differences under large
    deformation (eq. 3.12 neglects the axial force's moment and the turn by gamma is linearized).
    Thick beam H/L = 0.2, tip error / L vs Reissner's shearable elastica, measured at 8 / 32 / 64 el:
    P L^2/EI = 0.5: 4.9e-6 / 4.8e-6 / 4.8e-6; 3: 1.6e-4 / 1.40e-4 / 1.39e-4; 10: 1.1e-3 / 8.7e-4 / 8.6e-4 --
    mesh refinement stops helping at a model error that grows with the deformation; the shear part of the
    tip displacement itself is 4.9e-3 / 1.5e-2 / 2.4e-2 L, so the element captures 96-99.9 % of it. The
    slender H/L = 0.05 case reaches 2e-8 / 5e-7 / 3e-6 L."""
    H = 0.2
    I, A = T * H**3 / 12, T * H
    EI = E * I
    stall = []
    for load in (0.5, 3.0, 10.0):
        P = load * EI / L**2
        ref = np.array(cantilever_tip(L, EI, E * A, 0.0, -P, GAs=KS * G * A))
        shear_part = np.linalg.norm(ref - np.array(cantilever_tip(L, EI, E * A, 0.0, -P)))
        err = [np.linalg.norm(tip(n, H, P) - ref) / L for n in (8, 32, 64)]
        assert err[2] > 0.95 * err[1], err  # refinement no longer helps: a model error
        assert err[2] < 0.05 * shear_part, (err, shear_part)
        stall.append(err[2])
    assert stall[0] < stall[1] / 10 < stall[2] / 50, stall
