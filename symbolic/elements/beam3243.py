"""beam3243: spatial fully-parameterized ANCF beam (Shabana & Yakoub 2001), 2 nodes x (r, r_x, r_y, r_z).

24 coordinates; basis {1, x, x^2, x^3, y, z, x y, x z}: cubic along x in [0, L], linear across the section
y in [-H/2, H/2] (height), z in [-T/2, T/2] (width). Continuum mechanics: F = (dr/dx)(drbar/dx)^-1 (thesis
eq. 2.10), Green strain E = (F^T F - I)/2 (2.9), and the energy density Psi(E) of the material law
(symbolic/materials: St. Venant-Kirchhoff by default, the Poisson-neglected diagonal D, which removes
Poisson locking by removing Poisson's effect altogether, or the large-strain neo-Hookean and Mooney-Rivlin
laws):

W = int Psi(E) det(drbar/dx) dx dy dz over the section.

The linear section cannot warp: the continuum laws twist with G I_p and shear with k_s = 1. The law timoshenko
(measure beam, symbolic/materials/timoshenko.py) gives Timoshenko's E A, E I, Cowper's k_s G A and
Saint-Venant's G J, through a second term, section, on the centre line (one point across).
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


SPEC = ElementSpec(
    name="beam3243",
    title="Spatial fully-parameterized ANCF beam (continuum mechanics)",
    reference="Shabana & Yakoub, J. Mech. Des. 123 (2001) 606-621; Matikainen (2009) thesis sec. 2",
    dm_code="3243",
    dim=3,
    directions=("x", "y", "z"),
    domain=((sp.Integer(0), sp.Integer(1)), (sp.Rational(-1, 2), sp.Rational(1, 2)),
            (sp.Rational(-1, 2), sp.Rational(1, 2))),
    sizes=("L", "H", "T"),
    nodes=((sp.Integer(0), sp.Integer(0), sp.Integer(0)), (sp.Integer(1), sp.Integer(0), sp.Integer(0))),
    node_vectors=(("r", (0, 0, 0)), ("r_x", (1, 0, 0)), ("r_y", (0, 1, 0)), ("r_z", (0, 0, 1))),
    basis=((0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, 0, 1)),
    params=(("L", "element length"), ("H", "section height (y)"), ("T", "section width (z)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (5, 3, 3), continuum, "Psi(E) det J0"),
           EnergyTerm("section", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (5, 1, 1), section,
                      "Psi_0(E) det J0 on the centre line (law timoshenko)")),
    measures=("green", "beam"),
    default_law="svk",
    history_term="continuum",  # J2 plasticity over plastic cells (symbolic/plasticity.py)
    plastic_cells=(4, 8, 8),
    prebuilt=({}, {"law": "diagonal"}, {"law": "timoshenko"}),  # the other laws compile on demand
)
