"""beam3333: spatial quadratic ANCF beam (Nachbagauer type), 3 nodes x (r, r_y, r_z).

27 coordinates; basis {1, x, x^2} x {1, y, z}: quadratic Lagrange interpolation along x in [0, L] with nodes
at x = 0, L/2, L, linear across the section y in [-H/2, H/2] (height), z in [-T/2, T/2] (width):

    r(x, y, z) = sum_k N_k(x) (r_k + y r_y,k + z r_z,k)

(Nachbagauer, Pechstein, Irschik & Gerstmayr, Multibody Syst. Dyn. 26 (2011) for the planar original;
Nachbagauer, Gruber & Gerstmayr, J. Comput. Nonlinear Dyn. 8 (2013) for the spatial element). No axial
slope is a nodal coordinate: r_x comes from the interpolation and is continuous across nodes only through
the positions, as in a quadratic solid element. Continuum mechanics as beam3243: F = (dr/dx)(drbar/dx)^-1,
Green strain E = (F^T F - I)/2 and the energy density Psi(E) of the material law (symbolic/materials:
St. Venant-Kirchhoff by default, the Poisson-neglected diagonal D, which removes Poisson locking by
removing Poisson's effect altogether, or the large-strain neo-Hookean and Mooney-Rivlin laws):

W = int Psi(E) det(drbar/dx) dx dy dz over the section (rectangular, or a disk by the runtime's section rule).

Integration along x (a runtime choice, ``quadrature = {"continuum": [n_x, n_y, n_z]}``): the default is the
reduced 2-point rule of Nachbagauer et al. With 3 points (full integration of the quadratic field) the
transverse shear strain r_x . r_y, whose r_x is linear and r_y quadratic along x, cannot vanish in pure
bending and the element shear-locks; the 2-point rule samples it where the quadratic element's shear is
exact (the Barlow points), and the assembled stiffness keeps its full rank (no spurious zero-energy mode,
checked in tests/test_beam3333.py). The section is linear: it cannot warp (torsion = G I_p) and, with
nu > 0 and St. Venant-Kirchhoff, locks in Poisson's effect like beam3243. The law timoshenko (measure beam,
symbolic/materials/timoshenko.py) gives Timoshenko's E A, E I, Cowper's k_s G A and Saint-Venant's G J through
the term section on the centre line, integrated along x with the same reduced rule.
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import centreline_density, deformation_gradient, green_strain
from ..spec import ElementSpec, EnergyTerm


def continuum(ctx) -> sp.Expr:
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y", "r_z"))
    return ctx.law.energy(green_strain(F), ctx.c, ctx.intermediate) * p_det


def section(ctx) -> sp.Expr:
    return centreline_density(ctx, ("r_x", "r_y", "r_z"))


_0, _h, _1 = sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)

SPEC = ElementSpec(
    name="beam3333",
    title="Spatial quadratic ANCF beam, 3 nodes x (r, r_y, r_z) (continuum mechanics)",
    reference="Nachbagauer, Pechstein, Irschik & Gerstmayr, Multibody Syst. Dyn. 26 (2011) 245-263; "
              "Nachbagauer, Gruber & Gerstmayr, J. Comput. Nonlinear Dyn. 8 (2013) 021004",
    dm_code="3333",
    dim=3,
    directions=("x", "y", "z"),
    domain=((_0, _1), (-_h, _h), (-_h, _h)),
    sizes=("L", "H", "T"),
    nodes=((_0, _0, _0), (_h, _0, _0), (_1, _0, _0)),
    node_vectors=(("r", (0, 0, 0)), ("r_y", (0, 1, 0)), ("r_z", (0, 0, 1))),
    basis=tuple((i, j, k) for j, k in ((0, 0), (1, 0), (0, 1)) for i in range(3)),
    params=(("L", "element length"), ("H", "section height (y)"), ("T", "section width (z)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (2, 3, 3), continuum, "Psi(E) det J0"),
           EnergyTerm("section", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (2, 1, 1), section,
                      "Psi_0(E) det J0 on the centre line (law timoshenko)")),
    measures=("green", "beam"),
    default_law="svk",
    prebuilt=({}, {"law": "diagonal"}, {"law": "timoshenko"}),  # the other laws compile on demand
)
