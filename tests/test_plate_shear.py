"""Publication I's plate (plate3443_shear): the thesis's claims, measured against plate theory computed here.

Navier's series for the simply supported square plate under uniform load with Mindlin's shear term (the
deflection of the hard simply supported Mindlin plate is the Kirchhoff series plus q_mn / (k G h alpha_mn^2),
alpha_mn^2 = pi^2 (m^2 + n^2) / a^2; Reddy, Theory and Analysis of Elastic Plates and Shells (2007) sec. 10.2);
the continuum's own transverse shear, k = 1 (the element has no shear correction factor). Thesis sec. 3.2: the
linearized shear angles remove shear locking and the mid-surface frame curvature locking; thickness locking
remains with three-dimensional elasticity (nu > 0), removed by the decoupled thickness option.
"""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model import surface
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.solvers.static import StaticSettings, solve_static

E, RHO, A = 1.0e6, 1.0, 1.0
ONE_STEP = StaticSettings(initial_step=1.0, max_step=1.0)


def mindlin_uniform(q: float, h: float, nu: float, k: float = 1.0, terms: int = 1601) -> float:
    """Centre deflection of the hard simply supported a x a Mindlin plate under uniform q (odd m, n)."""
    m = np.arange(1, terms, 2)[:, None]
    n = np.arange(1, terms, 2)[None, :]
    sign = (-1.0) ** ((m + n) // 2 - 1)
    alpha2 = np.pi**2 * (m**2 + n**2) / A**2
    D, G = E * h**3 / (12 * (1 - nu**2)), E / (2 * (1 + nu))
    q_mn = 16 * q / (np.pi**2 * m * n)
    return float(np.sum(sign * q_mn * (1 / (D * alpha2**2) + 1 / (k * G * h * alpha2))))


def centre_deflection(variant: str, n: int, h: float, nu: float, options=None, law=None) -> float:
    """Hard simple supports on all edges (r, the along-edge gradient and the fibre's along-edge component
    held), uniform pressure q = 1e-6 E (h / a)^3 (linear range)."""
    el = ElementType(variant, options, law=law)
    mesh = surface.surface_mesh(el, surface.rectangle(A, A), n, n, h, Material(E, nu, RHO))
    fixed = np.zeros(mesh.n_dof, bool)
    for edge in surface.EDGES:
        fixed[surface.edge_dofs(mesh, edge, "simple_hard")] = True
    loads = LoadSet(mesh)
    q = 1e-6 * E * (h / A) ** 3
    loads.constant += surface.pressure_load(mesh, q, direction=(0, 0, 1))
    result = solve_static(Assembly(mesh, fixed), loads, ONE_STEP)
    assert result.converged, result.message
    centre = mesh.node_at(A / 2, A / 2)
    w = result.e[mesh.dof(centre, "r", 2)] - mesh.e_ref[mesh.dof(centre, "r", 2)]
    return w / mindlin_uniform(q, h, nu)


def test_no_shear_locking_where_plate3443_locks():
    """a / h = 100, nu = 0, 6 x 6 elements: plate3443 (r_z bilinear against cubic slopes) locks in shear;
    the linearized shear angles do not."""
    ratio_shear = centre_deflection("plate3443_shear", 6, 0.01, 0.0)
    ratio_3443 = centre_deflection("plate3443", 6, 0.01, 0.0)
    assert abs(ratio_shear - 1) < 1e-2, ratio_shear
    assert ratio_3443 < 0.8, ratio_3443


def test_thick_plate_against_mindlin_and_thickness_locking():
    """a / h = 10, nu = 0.3: three-dimensional elasticity (thickness = continuum) locks in thickness -- E_33
    constant through the thickness, the bending stiffened towards the plane strain modulus; the decoupled
    thickness strain converges to Mindlin's plate (k = 1)."""
    decoupled = [centre_deflection("plate3443_shear", n, 0.1, 0.3, {"thickness": "decoupled"}) for n in (4, 8)]
    continuum = centre_deflection("plate3443_shear", 8, 0.1, 0.3)
    assert abs(decoupled[1] - 1) < 5e-3 and abs(decoupled[1] - 1) < abs(decoupled[0] - 1), decoupled
    assert continuum < decoupled[1] - 0.05, (continuum, decoupled)


@pytest.mark.parametrize("rule", ["exact", "linear"])
def test_shear_angle_rules_agree_in_the_linear_range(rule):
    """The r_x . r_z approximation of the nodal shear angles (eq. 3.16) equals the exact angle to first
    order: the same small-deflection answer, a / h = 20, nu = 0."""
    ratio = centre_deflection("plate3443_shear", 4, 0.05, 0.0, {"shear_angle": rule})
    assert abs(ratio - 1) < 2e-2, ratio
