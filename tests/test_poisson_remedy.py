"""beam2d_full's Poisson-locking remedy (Publication III) and the Poisson-neglected diagonal D."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static

L, E, T = 2.0, 2.07e11, 0.1


def ratio(options, H, nu, n_el, law=None):
    """Tip deflection under a small tip load against Euler-Bernoulli (clamp r, r_x, r_y)."""
    el = ElementType("beam2d_full", options, law=law)
    m = straight_line(el, [0, 0], [L, 0], n_el, Material(E, nu, 7850.0), Section("rectangle", H, T))
    fixed = np.zeros(m.n_dof, bool)
    fixed[:6] = True
    inertia = T * H**3 / 12
    P = 1e-6 * 3 * E * inertia / L**2
    loads = LoadSet(m)
    loads.add_force(n_el, [0.0, -P])
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged
    return -m.node_values(r.e)[n_el, 0, 1] / (P * L**3 / (3 * E * inertia))


CENTERLINE = {"poisson": "centerline"}


@pytest.mark.parametrize("n_el", [4, 16, 64])
def test_centerline_integration_removes_poisson_locking(n_el):
    """Slender, nu = 0.3: locked 0.8958 / 0.9092 / 0.9100 at 4 / 16 / 64 elements (~1 - nu^2); with the
    remedy 0.98444 / 0.99909 / 1.00000, i.e. the nu = 0 convergence (the shear modulus differs slightly)."""
    locked = ratio({}, 0.02, 0.3, n_el)
    remedied = ratio(CENTERLINE, 0.02, 0.3, n_el)
    assert locked < 0.92
    assert remedied == pytest.approx(ratio({}, 0.02, 0.0, n_el), rel=2e-4)


def test_thick_beam_with_the_remedy_is_timoshenko_with_plane_sections():
    """L/H = 4, nu = 0.3: the element's limit is Timoshenko with kappa = 1 (plane sections):
    1 + 3 E I / (G A L^2) = 1 + (E / 4G)(H/L)^2 = 1.040625 (measured 1.04049 at 64 elements)."""
    nu, H = 0.3, 0.5
    G = E / (2 * (1 + nu))
    expected = 1 + E / (4 * G) * (H / L) ** 2
    assert ratio(CENTERLINE, H, nu, 64) == pytest.approx(expected, rel=5e-4)


def test_diagonal_constitutive_matrix_neglects_poisson():
    """D = diag(E, E, mu): no Poisson coupling at all, so bending is unlocked too (not generally
    recommended: transverse contraction is lost as well). In bending it agrees with the centre-line remedy
    to 1.3e-9 (the remedy's centre-line Poisson term still acts on the axial and transverse strains)."""
    for n_el in (4, 16):
        diagonal = ratio({}, 0.02, 0.3, n_el, law="diagonal")
        assert diagonal == pytest.approx(ratio(CENTERLINE, 0.02, 0.3, n_el), rel=1e-7)
        assert diagonal > 0.98


def test_remedy_flavor_has_the_centerline_term_with_one_point_across():
    el = ElementType("beam2d_full", CENTERLINE)
    names = [t.name for t in el.terms]
    assert names == ["continuum", "poisson"]
    assert np.all(el.terms[1].points[:, 1] == 0.0)  # y = 0: the centre line
    assert [t.name for t in ElementType("beam2d_full").terms] == ["continuum"]  # no empty term emitted
