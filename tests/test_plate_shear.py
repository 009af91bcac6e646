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

from ancfgen.model import surface
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.solvers.static import StaticSettings, solve_static

E, RHO, A = 1.0e6, 1.0, 1.0
ONE_STEP = StaticSettings(initial_step=1.0, max_step=1.0)


def mindlin_uniform(q: float, h: float, nu: float, k: float = 1.0, bending: float = 1.0, terms: int = 1601) -> float:
    """Centre deflection of the hard simply supported a x a Mindlin plate under uniform q (odd m, n), its
    bending part times ``bending`` (the factor D / D' of a stiffer bending modulus)."""
    m = np.arange(1, terms, 2)[:, None]
    n = np.arange(1, terms, 2)[None, :]
    sign = (-1.0) ** ((m + n) // 2 - 1)
    alpha2 = np.pi**2 * (m**2 + n**2) / A**2
    D, G = E * h**3 / (12 * (1 - nu**2)), E / (2 * (1 + nu))
    q_mn = 16 * q / (np.pi**2 * m * n)
    return float(np.sum(sign * q_mn * (bending / (D * alpha2**2) + 1 / (k * G * h * alpha2))))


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


def _richardson(coarse: float, fine: float) -> tuple[float, float]:
    """(observed order, extrapolated value) of a mesh-halving pair converging at second order."""
    return float(np.log2(abs(coarse - 1) / abs(fine - 1))), fine + (fine - coarse) / 3


def test_no_shear_locking_where_plate3443_locks():
    """a / h = 100, nu = 0: the linearized shear angles converge to Mindlin's plate at second order from the
    coarsest mesh (Richardson's value within 2e-3); plate3443 (r_z bilinear against cubic slopes) locks in
    shear: a third of the deflection at 4 x 4."""
    coarse, fine = (centre_deflection("plate3443_shear", n, 0.01, 0.0) for n in (4, 8))
    order, extrapolated = _richardson(coarse, fine)
    assert 1.6 < order < 2.4 and abs(extrapolated - 1) < 2e-3, (coarse, fine)
    assert centre_deflection("plate3443", 4, 0.01, 0.0) < 0.5


def test_thick_plate_against_mindlin_and_thickness_locking():
    """a / h = 10, nu = 0.3: the decoupled thickness strain converges to Mindlin's plate (k = 1) at second
    order; three-dimensional elasticity (thickness = continuum) locks in thickness -- E_33 is constant through
    the thickness, so bending sees the constrained modulus lambda + 2 mu instead of E / (1 - nu^2): the
    bending part of the deflection scales by (1 - 2 nu) / (1 - nu)^2, the shear part does not."""
    h, nu = 0.1, 0.3
    coarse, fine = (centre_deflection("plate3443_shear", n, h, nu, {"thickness": "decoupled"}) for n in (4, 8))
    order, extrapolated = _richardson(coarse, fine)
    assert 1.6 < order < 2.4 and abs(extrapolated - 1) < 2e-3, (coarse, fine)
    locked = mindlin_uniform(1.0, h, nu, bending=(1 - 2 * nu) / (1 - nu) ** 2) / mindlin_uniform(1.0, h, nu)
    coarse, fine = (centre_deflection("plate3443_shear", n, h, nu) for n in (4, 8))
    order, extrapolated = _richardson(coarse / locked, fine / locked)
    assert 1.6 < order < 2.4 and abs(extrapolated - 1) < 2e-3, (coarse / locked, fine / locked)


def test_linear_shear_angles_give_the_exact_ones_tangent():
    """The r_x . r_z rule of the nodal shear angles (eq. 3.16) has the exact angles' first derivative at the
    (orthogonal) reference, so the same stiffness there: the same small-deflection answer to the load's
    order, a / h = 20, nu = 0."""
    exact = centre_deflection("plate3443_shear", 4, 0.05, 0.0)
    linear = centre_deflection("plate3443_shear", 4, 0.05, 0.0, {"shear_angle": "linear"})
    assert abs(linear / exact - 1) < 1e-5, (linear, exact)
