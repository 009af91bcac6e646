"""beam2d_full: planar fully-parameterized ANCF beam (Omar & Shabana 2001), 2 nodes x (r, r_x, r_y).

12 coordinates; basis {1, x, x^2, x^3, y, x y}: cubic along x in [0, L], linear across y in [-H/2, H/2].
Continuum mechanics: F = (dr/dx)(drbar/dx)^-1 (thesis eq. 2.10), Green strain E = (F^T F - I)/2 (2.9),
thickness T out of plane, W = int Psi(E) T det(drbar/dx) dx dy, Psi the material law (symbolic/materials:
St. Venant-Kirchhoff by default, the Poisson-neglected diagonal D, the large-strain neo-Hookean and
Mooney-Rivlin laws, or the law of the Biot strain U - I) in its planar form, and the options

  hypothesis plane_stress: S_33 = 0, E_33 condensed out of the law (mechanics.planar_energy): closed for a law
                           quadratic in E only, so the large-strain laws are refused here
             plane_strain: E_i3 = 0
  poisson    full:       Psi integrated over the section.
             centerline: the Poisson-locking remedy of Publication III: Psi is split into its nu = 0 part
                         (E/2 E:E for svk and diagonal), integrated over the section (term continuum), and the rest
                         Psi - Psi(nu = 0), integrated on the centre line y = 0 only (term poisson, one Gauss
                         point across): the bending strains, linear in y, vanish there, so the linear transverse
                         field can no longer lock bending through Poisson's coupling. Bending then has the
                         stiffness E I: it is a plane-stress remedy (prebuilt with plane stress only).

With the law timoshenko (measure beam) the shear correction k_s acts on the section's mean shear through the
term section, on the centre line y = 0 (materials/timoshenko.py): Timoshenko's beam with E A, E I, k_s G A.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from ..materials import same
from ..mechanics import deformation_gradient, embed, green_strain, planar_energy
from ..spec import ElementSpec, EnergyTerm


def densities(law, Eg: sp.Matrix, c: dict[str, sp.Expr], options: dict[str, str],
              name: Callable[[sp.Expr], sp.Expr] = same) -> dict[str, sp.Expr]:
    """Psi per energy term as a function of the Green strain (terms missing here carry no energy; ``name``:
    the law's invariants, materials); a law of measure beam adds its centre-line energy (term section)."""
    full = planar_energy(law, Eg, c, options["hypothesis"], name)
    centreline = getattr(law, "centreline", None)
    section = {} if centreline is None else {"section": centreline(embed(Eg), c, name)}
    if options["poisson"] == "full":
        return {"continuum": full, **section}
    if section:
        raise ValueError(f"beam2d_full: law {law.name} has no Poisson coupling for poisson = centerline to "
                         f"remove; use poisson = full")
    poisson_free = planar_energy(law, Eg, c | {"nu": sp.Integer(0)}, options["hypothesis"], name)
    return {"continuum": poisson_free, "poisson": full - poisson_free}


def _density(ctx, term: str) -> sp.Expr:
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y"))
    psi = densities(ctx.law, green_strain(F), ctx.c, ctx.options, ctx.intermediate).get(term, sp.Integer(0))
    return psi * ctx.c["T"] * p_det


def continuum(ctx) -> sp.Expr:
    return _density(ctx, "continuum")


def poisson(ctx) -> sp.Expr:
    return _density(ctx, "poisson")


def section(ctx) -> sp.Expr:
    return _density(ctx, "section")


SPEC = ElementSpec(
    name="beam2d_full",
    title="Planar fully-parameterized ANCF beam (continuum mechanics)",
    reference="Omar & Shabana, J. Sound Vib. 243 (2001); Matikainen (2009) thesis sec. 2 and Publication III",
    dm_code="2232",
    dim=2,
    directions=("x", "y"),
    domain=((sp.Integer(0), sp.Integer(1)), (sp.Rational(-1, 2), sp.Rational(1, 2))),
    sizes=("L", "H"),
    nodes=((sp.Integer(0), sp.Integer(0)), (sp.Integer(1), sp.Integer(0))),
    node_vectors=(("r", (0, 0)), ("r_x", (1, 0)), ("r_y", (0, 1))),
    basis=((0, 0), (1, 0), (2, 0), (3, 0), (0, 1), (1, 1)),
    params=(("L", "element length"), ("H", "section height (in plane)"), ("T", "thickness (out of plane)"),
            ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density")),
    density_param="rho",
    measure="L*H*T",
    terms=(EnergyTerm("continuum", ((1, 0), (0, 1)), (5, 3), continuum, "Psi(E) T det J0"),
           EnergyTerm("poisson", ((1, 0), (0, 1)), (5, 1), poisson, "(Psi - Psi_nu=0) T det J0 at y = 0"),
           EnergyTerm("section", ((1, 0), (0, 1)), (5, 1), section, "Psi_0(E) T det J0 at y = 0 (law timoshenko)")),
    options={"hypothesis": ("plane_stress", "plane_strain"), "poisson": ("full", "centerline")},
    measures=("green", "biot", "beam"),  # biot: U = sqrt(C) is closed in the plane (materials/biot.py)
    default_law="svk",
    quadratic_laws_only=({"hypothesis": "plane_stress"},),  # the condensation S_33 = 0 in closed form
    prebuilt=(
        {"hypothesis": "plane_stress", "poisson": "full", "law": "svk"},
        {"hypothesis": "plane_strain", "poisson": "full", "law": "svk"},
        {"hypothesis": "plane_stress", "poisson": "centerline", "law": "svk"},
        {"hypothesis": "plane_stress", "poisson": "full", "law": "diagonal"},
        {"hypothesis": "plane_stress", "poisson": "full", "law": "timoshenko"},
    ),
)
