"""beam2d_linear: planar linear continuum ANCF beam (Matikainen et al., Publication V), 2 nodes x (r, r_y).

8 coordinates; basis {1, x, y, x y}: linear along x in [0, L] and across y in [-H/2, H/2] (a bilinear
quadrilateral whose nodal data are the end sections' centre r and transverse gradient r_y). r_x = (r^(2) -
r^(1))/L + y (r_y^(2) - r_y^(1))/L is constant along x; r_y does not depend on y.
Continuum mechanics in the reference beam frame R = [t n] (t = rbar_x/|rbar_x|, n = t turned +90 deg):
F = [r_x r_y] Jbar^-1 R with Jbar = [rbar_x rbar_y], E = (F^T F - I)/2 (thesis eqs. 2.9, 2.10), so E_11 is
the axial, E_22 the transverse and E_12 the shear strain; thickness T out of plane. The material law
(symbolic/materials, St. Venant-Kirchhoff (2.19) by default: C11 = C22 = lambda + 2 mu, C12 = lambda) under plane
stress or plane strain (option hypothesis), a quadratic form in the strains, is written exactly as three terms
W = int psi T det Jbar dx dy with their own Gauss points (along x, across y):

  Psi = E*/2 E_11^2 + C22/2 (E_22 + nu* E_11)^2 + 2 mu E_12^2,  E* = C11 - C12^2/C22,  nu* = C12/C22
        axial 2 x 2    transverse 2 x 1 (y = 0)    shear 1 x 2

  (E* = E, nu* = nu in plane stress; E* = E/(1 - nu^2), nu* = nu/(1 - nu) in plane strain)

Selective reduced integration, and why (small strain, straight reference):
- shear at x = L/2 only: r_y is linear in x, so constant curvature (r_y turning linearly) carries a
  parasitic E_12 linear in x with its zero at mid-element. Over the element it costs shear energy ~ G H
  against bending ~ E H^3 and the slender element locks (shear locking); at x = L/2 it vanishes and the
  element is the linear Timoshenko beam with reduced shear (kappa = 1): cantilever tip deflection
  (1 - (l_e/L)^2/4) P L^3/(3 E* I) + P L/(G A), second order. Two points across keep the y-linear part of
  E_12 (from a thickness stretch varying along x).
- transverse, the Poisson coupling, on the centre line y = 0 only: bending makes E_11 linear in y and a free
  section would contract by E_22 = -nu* E_11, also linear in y, but E_22 = (r_y.r_y - 1)/2 is constant
  across the height. Integrated over the section the coupling holds that contraction at zero and bending
  sees C11 instead of E* (Poisson locking, 1 - nu^2 in plane stress); at y = 0 the bending part of E_11
  vanishes, so bending sees E* in both hypotheses while nu still couples the axial and transverse strains
  (as in Publication V: the Poisson effect is kept for axial and transverse deformation, omitted in bending).
  E_22 does not depend on y, so one point across changes only the E_11 inside this term.
- axial 2 x 2 (full): E_11 is constant along x, linear in y; the term carries bending with modulus E*.
  (Reducing lambda tr(E)^2 instead would leave bending 2 mu = E/(1 + nu), too soft; beam2d_full's split
  E/2 E:E would keep shear in the fully integrated part and give plane strain E instead of E/(1 - nu^2).)
No zero-energy mode: of the 5 deformation modes of a free element, axial stretch and bending are in the
axial term, uniform and x-linear thickness stretch in the transverse term, shear in the shear term.

With the law timoshenko (measure beam, materials/timoshenko.py) the quadratic form has no Poisson coupling
(E* = C22 = E, nu* = 0: E A and E I in both hypotheses) and the term section adds the law's centre-line
energy 2 mu (k_s - 1) E_12^2 at x = L/2, y = 0 (the shear term's station, one point across): the section's mean
shear then carries k_s G A -- the linear Timoshenko beam with Cowper's coefficient, its tip deflection
(1 - (l_e/L)^2/4) P L^3/(3 E I) + P L/(k_s G A).
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import deformation_gradient, embed, green_strain, norm, planar_energy
from ..spec import ElementSpec, EnergyTerm


def moduli(law, c: dict[str, sp.Expr], hypothesis: str) -> dict[str, sp.Expr]:
    """E* (uniaxial), C22 (transverse), nu* (contraction) and mu of the planar law, read off its quadratic form
    Psi = C11/2 E_11^2 + C12 E_11 E_22 + C22/2 E_22^2 + 2 mu E_12^2 (a law with higher terms or a coupling of
    shear and normal strains is refused)."""
    e11, e22, e12 = sp.symbols("E_11 E_22 E_12", real=True)
    psi = sp.expand(planar_energy(law, sp.Matrix([[e11, e12], [e12, e22]]), c, hypothesis))
    if sp.Poly(psi, e11, e22, e12).total_degree() > 2 or sp.diff(psi, e11, e12) != 0 or sp.diff(psi, e22, e12) != 0:
        raise ValueError(f"beam2d_linear: material law {law.name} is not of the form C11/2 E_11^2 + C12 E_11 E_22 + "
                         f"C22/2 E_22^2 + 2 mu E_12^2 in the beam frame")
    c11, c22, c12 = sp.diff(psi, e11, 2), sp.diff(psi, e22, 2), sp.diff(psi, e11, e22)
    return {"E*": sp.factor(sp.simplify(c11 - c12**2 / c22)), "C22": sp.factor(sp.simplify(c22)),
            "nu*": sp.factor(sp.simplify(c12 / c22)), "mu": sp.factor(sp.simplify(sp.diff(psi, e12, 2) / 4))}


def split(Eg: sp.Matrix, m: dict[str, sp.Expr]) -> dict[str, sp.Expr]:
    """Psi per energy term from the Green strain in the beam frame and the moduli ``m``."""
    return {"axial": m["E*"] / 2 * Eg[0, 0] ** 2,
            "transverse": m["C22"] / 2 * (Eg[1, 1] + m["nu*"] * Eg[0, 0]) ** 2,
            "shear": 2 * m["mu"] * Eg[0, 1] ** 2}


def densities(law, Eg: sp.Matrix, c: dict[str, sp.Expr], hypothesis: str) -> dict[str, sp.Expr]:
    """Psi per energy term; their sum is the law's planar energy under the hypothesis (and a law of measure
    beam's centre-line energy, term section)."""
    centreline = getattr(law, "centreline", None)
    section = {} if centreline is None else {"section": centreline(embed(Eg), c)}
    return split(Eg, moduli(law, c, hypothesis)) | section


def beam_frame(J0: sp.Matrix) -> sp.Matrix:
    """R = [t n]: t along the reference rbar_x (first column of J0), n = t turned +90 degrees."""
    t = J0[:, 0] / norm(J0[:, 0])
    return sp.Matrix([[t[0], -t[1]], [t[1], t[0]]])


def _density(ctx, term: str) -> sp.Expr:
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y"), beam_frame)
    psi = densities(ctx.law, green_strain(F), ctx.c, ctx.options["hypothesis"]).get(term, sp.Integer(0))
    return psi * ctx.c["T"] * p_det


def axial(ctx) -> sp.Expr:
    return _density(ctx, "axial")


def transverse(ctx) -> sp.Expr:
    return _density(ctx, "transverse")


def shear(ctx) -> sp.Expr:
    return _density(ctx, "shear")


def section(ctx) -> sp.Expr:
    return _density(ctx, "section")


QUANTITIES = ((1, 0), (0, 1))

SPEC = ElementSpec(
    name="beam2d_linear",
    title="Planar linear continuum ANCF beam (selective reduced integration)",
    reference="Matikainen (2009) thesis sec. 3.1 (eq. 3.13) and Publication V",
    dm_code="2222",
    dim=2,
    directions=("x", "y"),
    domain=((sp.Integer(0), sp.Integer(1)), (sp.Rational(-1, 2), sp.Rational(1, 2))),
    sizes=("L", "H"),
    nodes=((sp.Integer(0), sp.Integer(0)), (sp.Integer(1), sp.Integer(0))),
    node_vectors=(("r", (0, 0)), ("r_y", (0, 1))),
    basis=((0, 0), (1, 0), (0, 1), (1, 1)),
    params=(("L", "element length"), ("H", "section height (in plane)"), ("T", "thickness (out of plane)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(EnergyTerm("axial", QUANTITIES, (2, 2), axial, "E* E_11^2 / 2 T det J0"),
           EnergyTerm("transverse", QUANTITIES, (2, 1), transverse,
                      "C22 (E_22 + nu* E_11)^2 / 2 T det J0 at y = 0"),
           EnergyTerm("shear", QUANTITIES, (1, 2), shear, "2 mu E_12^2 T det J0 at x = L/2"),
           EnergyTerm("section", QUANTITIES, (1, 1), section,
                      "Psi_0(E) T det J0 at x = L/2, y = 0 (law timoshenko)")),
    options={"hypothesis": ("plane_stress", "plane_strain")},
    measures=("green", "beam"),
    default_law="svk",
    quadratic_laws_only=({},),  # its moduli are read off the quadratic form
    prebuilt=({"hypothesis": "plane_stress"}, {"hypothesis": "plane_strain"},
              {"hypothesis": "plane_stress", "law": "timoshenko"}),
)
