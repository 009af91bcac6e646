"""plate3443_shear: Publication I's plate -- the fully-parameterized ANCF plate with linearized transverse shear
(Matikainen 2009 thesis sec. 3.2, eq. 3.14-3.16), 4 nodes x (r, r_x, r_y, r_z), 48 coordinates.

The coordinates and the mass are plate3443's: r = S e with the mid-surface r_0(x, y) incomplete cubic and the
transverse gradient r_z(x, y) bilinear; the mass matrix is that interpolation's, constant -- the thesis's
inconsistent kinematics: kinetic and strain energy use different descriptions. The strain energy uses

    r = r_0 + z lambda t_3,   t_3 = R_s(gamma_xz^lin, gamma_yz^lin) n                              (3.14)

with n = r_0,x x r_0,y / |r_0,x x r_0,y| the unit normal of the mid-surface and R_s the rotation that tilts it
by the shear angles in the mid-surface frame (t_1 = r_0,x / |r_0,x|, t_2 = n x t_1; the thesis's "local
coordination", against curvature locking):

    t_3 = sin(a) t_1 - cos(a) sin(b) t_2 + cos(a) cos(b) n,   a = gamma_xz^lin, b = gamma_yz^lin.

The shear angles are interpolated bilinearly from their nodal values (3.15; MITC4's idea with nodal values,
against shear locking), gamma^lin = sum_i N_i gamma^(i), and the nodal values come from the nodal vectors (3.16):

    shear_angle = exact:   sin gamma_xz = r_x . r_z / (|r_x| |r_z|),   sin gamma_yz = -r_y . r_z / (|r_y| |r_z|)
    shear_angle = linear:  gamma_xz = r_x . r_z / (|rbar_x| |rbar_z|),  gamma_yz = -r_y . r_z / (|rbar_y| |rbar_z|)

(the thesis's cheaper approximation r_x . r_z; scaled by the reference lengths so that it is an angle on any
mesh, and with the sign of the exact definition, which the thesis's text drops). The normalization leaves the
thickness stretch undefined, so it is taken from plate3443's interpolation: lambda = |r_z(x, y)|, the length of
the interpolated transverse gradient.

The strain is the continuum one of that map: F_c = [r_0,x + z (lambda t_3)_,x, r_0,y + z (lambda t_3)_,y,
lambda t_3] (the x- and y-derivatives of the director by the chain rule through the fields, shells.along),
F = F_c Fbar_c^-1 with the same map of the reference, E = (F^T F - I)/2, so the interpolated reference (flat or
curved, its fibres normal or not) is stress free. Option ``thickness``:

    continuum  Psi(E) of the 3D law (the published element: thickness locking remains, E_33 is constant
               through the thickness);
    decoupled  the law's transverse plane stress (S_33 = 0 condensed, E_13 and E_23 kept) plus E E_33^2 / 2 of
               the thickness stretch, so the Poisson coupling that causes thickness locking is gone while the
               director length keeps its stiffness.

No shear correction factor (the continuum's own transverse shear). Quadrature: 4 x 4 in the plane; the
thickness is integrated inside the density by Gauss-Legendre with 3 points (exact for Psi quartic in z, a law
quadratic in E on a flat reference).

Every stage is one of derive's intermediates -- the nodal angles, the angle fields, the norms, the frame, sin
and cos of the angles, t_3, the director and, at each height, F and E: 125 of them, differentiated by reverse
accumulation (derive._reverse), 46k operations per in-plane point for psi, gradient and Hessian (the forward
chain rule gave 211k with the thickness points outside the density, 144k inside: too large for gcc).
"""

from __future__ import annotations

import sympy as sp

from ..mechanics import green_strain, norm
from ..shells import along, transverse_plane_stress
from ..spec import ElementSpec, EnergyTerm
from .plate3443 import CORNERS, MID_SURFACE

_0, _h, _1 = sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)
#: the nodal vectors that give the nodal shear angles, at the corners
_NODAL = ("r_x", "r_y", "r_z")


def _bilinear(xi: sp.Expr, eta: sp.Expr) -> list[sp.Expr]:
    """N_i of the corners (CORNERS order) at the parametric point (xi, eta) in [0, 1]^2."""
    return [(1 - xi) * (1 - eta), xi * (1 - eta), xi * eta, (1 - xi) * eta]


def _nodal_angles(r_x, r_y, r_z, rb_x, rb_y, rb_z, rule: str, ref) -> tuple[sp.Expr, sp.Expr]:
    """(gamma_xz, gamma_yz) of one node (eq. 3.16; ``rule`` exact or linear, module docstring); ``ref`` names
    the reference lengths of the linear rule (ctx.ref; the identity in the reference configuration)."""
    if rule == "exact":
        return (sp.asin(r_x.dot(r_z) / (norm(r_x) * norm(r_z))), -sp.asin(r_y.dot(r_z) / (norm(r_y) * norm(r_z))))
    return (r_x.dot(r_z) * ref(1 / (norm(rb_x) * norm(rb_z))), -r_y.dot(r_z) * ref(1 / (norm(rb_y) * norm(rb_z))))


def _named_symmetric(E: sp.Matrix, intermediate) -> sp.Matrix:
    """The symmetric 3 x 3 ``E`` with each of its six entries one ``intermediate``."""
    named = {(i, j): intermediate(E[i, j]) for i in range(3) for j in range(i, 3)}
    return sp.Matrix(3, 3, lambda i, j: named[min(i, j), max(i, j)])


def _director_fields(r, angles, N, N_x, N_y, intermediate):
    """F_c = [dr/dx, dr/dy, dr/dz] of r = r_0 + z lambda t_3 at height z (eq. 3.14), from the quantities
    ``r(name)`` (current or reference), the nodal ``angles`` [(gamma_xz, gamma_yz)] and the bilinear N_i with
    their physical derivatives. Every field below is (value, d/dx, d/dy), the derivatives by the chain rule
    through the fields it is built of (shells.along), and each is named by ``intermediate`` (derive's
    intermediates: differentiated once; the identity for the reference) -- the norms |r_0,x|, |r_0,x x r_0,y|
    and lambda = |r_z|, the frame t_1, n, t_2 and the director lambda t_3."""
    g1, g2, g12 = r("r_x"), r("r_y"), r("r_xy")
    fields = {"g1": (g1, r("r_xx"), g12), "g2": (g2, g12, r("r_yy")), "rz": (r("r_z"), r("r_xz"), r("r_yz"))}
    for k, name in enumerate(("a", "b")):
        fields[name] = tuple(intermediate(sum((w[i] * angles[i][k] for i in range(4)), _0)) for w in (N, N_x, N_y))
    stages = (
        ("s1", lambda f: norm(f["g1"])),
        ("sN", lambda f: norm(f["g1"].cross(f["g2"]))),
        ("lam", lambda f: norm(f["rz"])),
        ("t1", lambda f: f["g1"] / f["s1"]),
        ("n", lambda f: f["g1"].cross(f["g2"]) / f["sN"]),
        ("t2", lambda f: f["n"].cross(f["t1"])),
        ("sa", lambda f: sp.sin(f["a"])),
        ("ca", lambda f: sp.cos(f["a"])),
        ("sb", lambda f: sp.sin(f["b"])),
        ("cb", lambda f: sp.cos(f["b"])),
        ("t3", lambda f: f["sa"] * f["t1"] - f["ca"] * f["sb"] * f["t2"] + f["ca"] * f["cb"] * f["n"]),
        ("d", lambda f: f["lam"] * f["t3"]),
    )
    for name, build in stages:
        values = (along(build, fields, k) for k in range(3))
        fields[name] = tuple(v.applyfunc(intermediate) if isinstance(v, sp.MatrixBase) else intermediate(v)
                             for v in values)
    return (g1, g2, *fields["d"])


def shear_plate(ctx) -> sp.Expr:
    rule = ctx.options["shear_angle"]
    xi, eta = ctx.point("x"), ctx.point("y")
    L, W = ctx.c["L"], ctx.c["W"]
    N = _bilinear(xi, eta)
    N_x, N_y = [sp.diff(w, xi) / L for w in N], [sp.diff(w, eta) / W for w in N]

    def nodal(r, rb, intermediate, ref):
        return [tuple(intermediate(g) for g in _nodal_angles(*(r(k, c) for k in _NODAL), *(rb(k, c) for k in _NODAL),
                                                             rule, ref)) for c in CORNERS]

    angles = nodal(ctx.r, lambda k, c: ctx.rbar(k, c), ctx.intermediate, ctx.ref)
    g1, g2, d, d_x, d_y = _director_fields(ctx.r, angles, N, N_x, N_y, ctx.intermediate)
    angles_b = nodal(ctx.rbar, ctx.rbar, lambda g: g, lambda g: g)
    b1, b2, db, db_x, db_y = _director_fields(ctx.rbar, angles_b, N, N_x, N_y, lambda g: g)
    zeta = sp.Symbol("zeta", real=True)
    points = sp.solve(sp.legendre(3, 2 * zeta), zeta)
    psi = _0
    for zk in points:
        lagrange = sp.Mul(*[(zeta - zo) / (zk - zo) for zo in points if zo != zk])
        w = sp.integrate(lagrange, (zeta, -_h, _h))
        z = ctx.c["T"] * zk
        Fc = sp.Matrix.hstack(g1 + z * d_x, g2 + z * d_y, d)
        Jb = sp.Matrix.hstack(b1 + z * db_x, b2 + z * db_y, db).applyfunc(ctx.ref)
        det_b = Jb.det()
        G = Jb.adjugate() / det_b
        p_G = sp.Matrix(3, 3, [ctx.ref(G[i, j]) for i in range(3) for j in range(3)])
        p_det = ctx.ref(det_b)
        E = green_strain((Fc * p_G).applyfunc(ctx.intermediate))
        E = _named_symmetric(E, ctx.intermediate)
        if ctx.options["thickness"] == "continuum":
            psi += w * ctx.law.energy(E, ctx.c) * p_det
        else:
            psi += w * (transverse_plane_stress(ctx.law, E, ctx.c) + ctx.c["E"] * E[2, 2] ** 2 / 2) * p_det
    return psi


SPEC = ElementSpec(
    name="plate3443_shear",
    title="Publication I's plate: fully-parameterized ANCF plate with linearized transverse shear",
    reference="Matikainen (2009) thesis sec. 3.2 eq. 3.14-3.16 (Publication I); coordinates of Mikkola & Shabana "
              "(2003)",
    dm_code="3443",
    dim=3,
    directions=("x", "y", "z"),
    domain=((_0, _1), (_0, _1), (-_h, _h)),
    sizes=("L", "W", "T"),
    nodes=CORNERS,
    node_vectors=(("r", (0, 0, 0)), ("r_x", (1, 0, 0)), ("r_y", (0, 1, 0)), ("r_z", (0, 0, 1))),
    basis=tuple((i, j, 0) for i, j in MID_SURFACE) + ((0, 0, 1), (1, 0, 1), (0, 1, 1), (1, 1, 1)),
    params=(("L", "element length (x)"), ("W", "element width (y)"), ("T", "plate thickness (z)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*W*T",
    # at a point: the mid-surface's first and second derivatives (r_x - z r_xz, ...: r_z is bilinear, so r_xx
    # and r_yy do not depend on z) and the transverse-gradient field r_z, r_xz, r_yz; at the corners: the nodal
    # vectors of the shear angles
    terms=(EnergyTerm("shear_plate", ((1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1), (2, 0, 0), (1, 1, 0),
                                      (0, 2, 0)),
                      (4, 4, 1), shear_plate, "Psi(E(r_0 + z lambda R_s n)) det Fbar_c",
                      fixed=tuple((k, c) for c in CORNERS for k in ((1, 0, 0), (0, 1, 0), (0, 0, 1)))),),
    options={"shear_angle": ("exact", "linear"), "thickness": ("continuum", "decoupled")},
    measures=("green",),
    default_law="svk",
    quadratic_laws_only=({"thickness": "decoupled"},),  # the condensation S_33 = 0 in closed form
    prebuilt=({},),  # exact angles, continuum thickness, St. Venant-Kirchhoff; the rest compile on demand
)
