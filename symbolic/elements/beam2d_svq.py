"""beam2d_svq: the Simo-Vu-Quoc strain energy inside the planar fully-parameterized ANCF beam
(Publication III, second approach; thesis eqs. 3.3-3.11).

Kinematics and mass of beam2d_full: 2 nodes x (r, r_x, r_y), 12 coordinates, cubic along x in [0, L], linear
across y in [-H/2, H/2]; the mass matrix is the constant ANCF one, rho int S^T S dV. The strain energy is
Reissner's (Simo & Vu-Quoc's) for the elastic line r0(x) = r(x, 0) with the orthonormal moving frame taken
from the transverse gradient: t2 = r_y / |r_y|, t1 = t2 turned -90 degrees (theta: the angle of t2 from e2),

  Gamma1 = t1 . r_x - 1 (axial, 3.10 at y = 0),  Gamma2 = t2 . r_x (shear, 3.11),
  K = theta_x = (r_y x r_y,x) / |r_y|^2 (rate of rotation of the section along x),

  W = int [EA/2 (Gamma1 - Gamma1bar)^2 + EI/2 (K - Kbar)^2 + k_s G A/2 (Gamma2 - Gamma2bar)^2] dx

with EA = E H T, EI = E T H^3 / 12, G = E / (2 (1 + nu)); bars: the same measures of the reference (zero for a
straight reference with unit r_y). x is the reference arc length (the mesh builders give |rbar_x| = 1).
The integrals run along x on the centre line (one point across, y = 0), per unit length (divided by H).

  shear = direct: Gamma2 at the Gauss points (3 along x).
          linear: Publication III's remedy, Gamma2 interpolated linearly along the element between tying
                  points (an assumed-strain field, as in MITC elements). r_x is quadratic and t2 linear in x,
                  so pointwise Gamma2 has a quadratic part that a linear field drops. Tying at the nodes
                  would leave the nodal transverse displacement without stiffness (Gamma2 then sees only
                  nodal slopes; a singular tangent), so the tying points are the two Gauss points
                  xi = 1/2 -+ sqrt(3)/6. Caveat, measured: the shear field then ignores the Legendre P2 part
                  of r_x.t2, a zero-energy mode when r_x is free at both ends of a chain (a free-floating
                  beam); a clamp of r_x blocks it.
  transverse = energy: the stretch of r_y (which the Simo-Vu-Quoc energy does not see) is restrained by
                  EA/2 (|r_y| / |rbar_y| - 1)^2 per length ("additional terms for the strain energy").
               none: no such term; |r_y| is then a zero-energy mode and must be held by the constraints
                  |r_y| - 1 = 0 (eq. 3.13, ancfgen.constraints.transverse_fibres).
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import cross2, norm
from ..spec import ElementSpec, EnergyTerm

# tying points of the assumed shear strain: the two Gauss points along x (on the centre line)
_TYING = tuple((sp.Rational(1, 2) + s * sp.sqrt(3) / 6, sp.Integer(0)) for s in (-1, 1))


def frame(r_y: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
    """(t1, t2): t2 = r_y / |r_y|, t1 = t2 turned -90 degrees."""
    t2 = r_y / norm(r_y)
    return sp.Matrix([t2[1], -t2[0]]), t2


def axial_strain(r_x: sp.Matrix, r_y: sp.Matrix) -> sp.Expr:
    """Gamma1 = t1 . r_x - 1 on the centre line."""
    return frame(r_y)[0].dot(r_x) - 1


def shear_strain(r_x: sp.Matrix, r_y: sp.Matrix) -> sp.Expr:
    """Gamma2 = t2 . r_x."""
    return frame(r_y)[1].dot(r_x)


def section_curvature(r_y: sp.Matrix, r_yx: sp.Matrix) -> sp.Expr:
    """K = d theta / dx = (r_y x r_y,x) / |r_y|^2."""
    return cross2(r_y, r_yx) / r_y.dot(r_y)


def _per_length(ctx, line_density: sp.Expr) -> sp.Expr:
    return line_density / ctx.c["H"]  # the term integrates over the (unit) parametric height with one point


def _EA(c) -> sp.Expr:
    return c["E"] * c["H"] * c["T"]


def axial(ctx) -> sp.Expr:
    bar = ctx.ref(axial_strain(ctx.rbar("r_x"), ctx.rbar("r_y")))
    gamma1 = axial_strain(ctx.r("r_x"), ctx.r("r_y")) - bar
    return _per_length(ctx, _EA(ctx.c) * gamma1**2 / 2)


def bending(ctx) -> sp.Expr:
    c = ctx.c
    bar = ctx.ref(section_curvature(ctx.rbar("r_y"), ctx.rbar("r_xy")))
    kappa = section_curvature(ctx.r("r_y"), ctx.r("r_xy")) - bar
    return _per_length(ctx, c["E"] * c["T"] * c["H"] ** 3 / 12 * kappa**2 / 2)


def _shear_at(ctx, at=None, bar=False) -> sp.Expr:
    r = ctx.rbar if bar else ctx.r
    return shear_strain(r("r_x", at), r("r_y", at))


def _shear_energy(ctx, gamma2: sp.Expr) -> sp.Expr:
    c = ctx.c
    G = c["E"] / (2 * (1 + c["nu"]))
    return _per_length(ctx, c["ks"] * G * c["H"] * c["T"] * gamma2**2 / 2)


def shear(ctx) -> sp.Expr:
    """shear = linear: Gamma2 from its values at the tying points (the term's fixed quantities)."""
    if ctx.options["shear"] != "linear":
        return sp.Integer(0)
    xi = ctx.point("x")
    (a, _), (b, _) = _TYING
    ga, gb = [_shear_at(ctx, at) - ctx.ref(_shear_at(ctx, at, bar=True)) for at in _TYING]
    return _shear_energy(ctx, (ga * (b - xi) + gb * (xi - a)) / (b - a))


def shear_direct(ctx) -> sp.Expr:
    """shear = direct: Gamma2 at the Gauss points."""
    if ctx.options["shear"] != "direct":
        return sp.Integer(0)
    return _shear_energy(ctx, _shear_at(ctx) - ctx.ref(_shear_at(ctx, bar=True)))


def transverse(ctx) -> sp.Expr:
    if ctx.options["transverse"] == "none":
        return sp.Integer(0)
    stretch = norm(ctx.r("r_y")) / ctx.ref(norm(ctx.rbar("r_y"))) - 1
    return _per_length(ctx, _EA(ctx.c) * stretch**2 / 2)


SPEC = ElementSpec(
    name="beam2d_svq",
    title="Planar fully-parameterized ANCF beam with the Simo-Vu-Quoc strain energy",
    reference="Matikainen (2009) thesis eqs. 3.3-3.11 and Publication III; Simo & Vu-Quoc, J. Appl. Mech. 53 "
              "(1986); kinematics Omar & Shabana, J. Sound Vib. 243 (2001)",
    dm_code="2232",
    dim=2,
    directions=("x", "y"),
    domain=((sp.Integer(0), sp.Integer(1)), (sp.Rational(-1, 2), sp.Rational(1, 2))),
    sizes=("L", "H"),
    nodes=((sp.Integer(0), sp.Integer(0)), (sp.Integer(1), sp.Integer(0))),
    node_vectors=(("r", (0, 0)), ("r_x", (1, 0)), ("r_y", (0, 1))),
    basis=((0, 0), (1, 0), (2, 0), (3, 0), (0, 1), (1, 1)),
    params=(("L", "element length"), ("H", "section height (in plane)"), ("T", "thickness (out of plane)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("ks", "shear correction factor"),
            ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(
        EnergyTerm("axial", ((1, 0), (0, 1)), (3, 1), axial, "EA/2 Gamma1^2 on the centre line"),
        EnergyTerm("bending", ((0, 1), (1, 1)), (2, 1), bending, "EI/2 K^2, K = d theta / dx"),
        EnergyTerm("shear", (), (2, 1), shear, "k_s G A/2 Gamma2^2, Gamma2 linear between two tying points",
                   fixed=tuple((k, at) for at in _TYING for k in ((1, 0), (0, 1)))),
        EnergyTerm("shear_direct", ((1, 0), (0, 1)), (3, 1), shear_direct, "k_s G A/2 Gamma2^2 at the points"),
        EnergyTerm("transverse", ((0, 1),), (2, 1), transverse, "EA/2 (|r_y| - 1)^2"),
    ),
    options={"shear": ("linear", "direct"), "transverse": ("energy", "none")},
    prebuilt=(
        {"shear": "linear", "transverse": "energy"},
        {"shear": "linear", "transverse": "none"},
        {"shear": "direct", "transverse": "energy"},
    ),
)
