"""brick3843: the ANCF solid brick (Olshevskiy, Dmitrochenko & Kim 2014), 8 nodes x (r, r_x, r_y, r_z).

96 coordinates; basis: the monomials x^a y^b z^c with a, b, c <= 3 of which at most one exponent exceeds 1 (32 of
them: the 8 of the trilinear brick, and each of x^2, x^3 (and of y, z) times the bilinear monomials of the other
two directions), so that along every edge the field is the cubic Hermite interpolation of the corner positions
and slopes, and across it bilinear. On x in [0, L], y in [0, W], z in [0, H], corners in VTK order
(symbolic/solids.py). The 3D continuum with the material law's Psi(E), 4 x 4 x 4 Gauss points (exact for the
linear stiffness: r_x is at most cubic per direction).
"""

from __future__ import annotations

from itertools import product

from ..solids import CORNERS, DOMAIN, PARAMS, SIZES, VOLUMETRIC, continuum, volumetric
from ..spec import ElementSpec, EnergyTerm

#: x^a y^b z^c, a, b, c <= 3, at most one exponent above 1
BASIS = tuple(m for m in product(range(4), repeat=3) if sum(k > 1 for k in m) <= 1)

SPEC = ElementSpec(
    name="brick3843",
    title="ANCF solid brick, 8 nodes x (r, r_x, r_y, r_z) (continuum mechanics)",
    reference="Olshevskiy, Dmitrochenko & Kim, J. Comput. Nonlinear Dyn. 9 (2014) 021001",
    dm_code="3843",
    dim=3,
    directions=("x", "y", "z"),
    domain=DOMAIN,
    sizes=SIZES,
    nodes=CORNERS,
    node_vectors=(("r", (0, 0, 0)), ("r_x", (1, 0, 0)), ("r_y", (0, 1, 0)), ("r_z", (0, 0, 1))),
    basis=BASIS,
    params=PARAMS,
    density_param="rho",
    measure="L*W*H",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (4, 4, 4), continuum, "Psi(E) det J0"),
           EnergyTerm("volumetric", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (3, 3, 3), volumetric,
                      "Psi_vol(E) det J0 (option volumetric = reduced)")),
    options={"volumetric": VOLUMETRIC},
    measures=("green",),
    default_law="svk",
    history_term="continuum",
    plastic_cells=(4, 4, 4),
    prebuilt=({},),  # St. Venant-Kirchhoff; the other laws compile on demand
)
