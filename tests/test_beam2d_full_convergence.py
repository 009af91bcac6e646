"""beam2d_full on small-deflection cantilevers: convergence, and the Poisson locking it is known to have.

Same setup as benchmarks/locking_beam2d_full.py (see docs/studies/beam2d_full_convergence.md): L = 2 m,
E = 2.07e11, width 0.1 m, clamp r, r_x, r_y at the root node, tip force P on "r" of the tip node with the
Euler-Bernoulli deflection 1e-6 L. The Poisson-locking test documents a deficiency: it fails if the element
stops locking (a remedy must update it, and the study) as well as if it gets worse.
"""

from __future__ import annotations

import itertools
from functools import cache

import numpy as np
import pytest

from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.models import cantilever, cowper

L, E, WIDTH = 2.0, 2.07e11, 0.1
SLENDER, THICK = 0.02, 0.5  # section heights: L/H = 100 and 4


def inertia(height: float) -> float:
    return WIDTH * height**3 / 12


def tip_load(height: float) -> float:
    return 1e-6 * L * 3 * E * inertia(height) / L**3


@cache
def tip_deflection(height: float, nu: float, hypothesis: str, n_el: int, strategy: str | None = None) -> float:
    element = ElementType("beam2d_full", {"hypothesis": hypothesis}, strategy=strategy)
    mesh, asm = cantilever(element, n_el, L, Material(E, nu, 0.0), Section("rectangle", height=height, width=WIDTH))
    loads = LoadSet(mesh)
    loads.add_force(n_el, [0.0, -tip_load(height)])
    result = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert result.converged, result.message
    return -(mesh.node_values(result.e)[n_el, 0, 1] - mesh.nodes[n_el, 0, 1])


def euler_bernoulli(height: float, nu: float, hypothesis: str) -> float:
    modulus = E if hypothesis == "plane_stress" else E / (1 - nu**2)
    return tip_load(height) * L**3 / (3 * modulus * inertia(height))


def timoshenko(height: float, nu: float, hypothesis: str, kappa: float) -> float:
    shear = E / (2 * (1 + nu))
    return euler_bernoulli(height, nu, hypothesis) + tip_load(height) * L / (kappa * shear * WIDTH * height)


def test_slender_nu0_converges_to_euler_bernoulli():
    reference = euler_bernoulli(SLENDER, 0.0, "plane_stress")
    ratios = {n: tip_deflection(SLENDER, 0.0, "plane_stress", n) / reference for n in (1, 4, 8, 16, 32)}
    errors = [abs(ratios[n] - 1) for n in (4, 8, 16, 32)]
    # measured: |ratio - 1| = 1.56e-2, 3.86e-3, 9.27e-4, 1.94e-4 at 4, 8, 16, 32 elements (second order;
    # the last factor, 4.8, is inflated by the limit 1 + 5e-5 of the element's shear flexibility)
    assert errors[-1] < 1e-3
    assert all(a > 3 * b for a, b in itertools.pairwise(errors)), errors
    # shear locking on one element: the shear constraint leaves a constant curvature, 1 - 1/(4 n^2) = 0.75
    # (measured 0.750044); a cubic-capable element would give 1 here
    assert abs(ratios[1] - 0.75) < 2e-3


def test_thick_nu0_against_timoshenko_cowper():
    deflection = tip_deflection(THICK, 0.0, "plane_stress", 32)
    ratio_cowper = deflection / timoshenko(THICK, 0.0, "plane_stress", cowper(0.0))
    ratio_plane = deflection / timoshenko(THICK, 0.0, "plane_stress", 1.0)
    # measured: 0.99363 against Cowper's kappa = 5/6. The element is linear across the height, so its
    # sections stay plane and its shear strain is uniform: its limit is Timoshenko with kappa = 1, 0.99398 of
    # the Cowper value; the full clamp and the centreline load change it by < 1e-4 at this mesh (study,
    # sensitivity table). Against kappa = 1 the 32-element ratio is 0.99965 (discretization only).
    assert 0.99 < ratio_cowper < 1.0
    assert abs(ratio_plane - 1) < 1e-3


@pytest.mark.parametrize("hypothesis, locked", [
    ("plane_stress", 1 - 0.3**2),  # bending modulus E/(1-nu^2) instead of E
    ("plane_strain", (1 - 2 * 0.3) / (1 - 0.3) ** 2),  # lambda + 2 mu instead of E/(1-nu^2)
])
def test_poisson_locking_nu03(hypothesis, locked):
    nu = 0.3
    ratio = tip_deflection(SLENDER, nu, hypothesis, 32) / euler_bernoulli(SLENDER, nu, hypothesis)
    ratio0 = tip_deflection(SLENDER, 0.0, hypothesis, 32) / euler_bernoulli(SLENDER, 0.0, hypothesis)
    # measured at 32 elements: ratio / ratio0 = 0.9100 (plane stress; 1 - nu^2 = 0.9100) and 0.8164 (plane
    # strain; (1-2nu)/(1-nu)^2 = 0.8163): eps_yy is constant across the height and cannot follow the
    # Poisson contraction, which varies linearly with y under bending. Known deficiency, asserted as such.
    assert ratio / ratio0 < 0.95
    assert abs(ratio / ratio0 - locked) < 5e-3


@pytest.mark.parametrize("height", [SLENDER, THICK])
@pytest.mark.parametrize("n_el", [1, 4, 16])
def test_plane_strain_equals_plane_stress_at_nu0(height, n_el):
    """The same kernels' strategy for both hypotheses (their measured defaults differ: preint for plane stress,
    quadrature for plane strain, which would add the two solves' Newton tolerances to the comparison). At nu = 0
    the two laws are the same function, evaluated by differently ordered generated code: the tip deflections
    agree to the round-off of a solve with the tangent's condition number kappa, |du| / u <= 16 eps kappa
    (measured: identical on one processor, 4.5e-10 relative at L/H = 100 with 4 and 16 elements on an AVX-512
    one, where 16 eps kappa = 1.1e-8 and 1.6e-7)."""
    element = ElementType("beam2d_full", {"hypothesis": "plane_stress"})
    _, asm = cantilever(element, n_el, L, Material(E, 0.0, 0.0), Section("rectangle", height=height, width=WIDTH))
    kappa = np.linalg.cond(asm.internal(asm.e_ref)[1].toarray())
    for strategy in ("quadrature", "preint"):
        stress = tip_deflection(height, 0.0, "plane_stress", n_el, strategy)
        strain = tip_deflection(height, 0.0, "plane_strain", n_el, strategy)
        assert abs(strain - stress) <= 16 * np.finfo(float).eps * kappa * abs(stress), strategy
