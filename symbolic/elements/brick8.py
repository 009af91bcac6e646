"""brick8: the trilinear isoparametric brick, 8 nodes x r (24 coordinates).

Basis {1, x, y, z, x y, y z, x z, x y z} on x in [0, L], y in [0, W], z in [0, H]: the standard 8-node hexahedron
(Zienkiewicz & Taylor, The Finite Element Method, vol. 1, sec. 6), whose nodal vectors are positions only. The 3D
continuum with the material law's Psi(E) (symbolic/solids.py), 2 x 2 x 2 Gauss points (full integration). The
trilinear field locks in bending (parasitic shear: a pure bending moment makes the element shear) and, near
incompressibility, volumetrically; it is kept as the solid reference that everyone has, its locking measured.
"""

from __future__ import annotations

from itertools import product

from ..solids import CORNERS, DOMAIN, PARAMS, SIZES, VOLUMETRIC, continuum, volumetric
from ..spec import ElementSpec, EnergyTerm

SPEC = ElementSpec(
    name="brick8",
    title="Trilinear isoparametric brick, 8 nodes x r (continuum mechanics)",
    reference="Zienkiewicz & Taylor, The Finite Element Method (2000) vol. 1 sec. 6; Matikainen (2009) thesis sec. 2",
    dm_code="3813",
    dim=3,
    directions=("x", "y", "z"),
    domain=DOMAIN,
    sizes=SIZES,
    nodes=CORNERS,
    node_vectors=(("r", (0, 0, 0)),),
    basis=tuple(product((0, 1), repeat=3)),
    params=PARAMS,
    density_param="rho",
    measure="L*W*H",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (2, 2, 2), continuum, "Psi(E) det J0"),
           EnergyTerm("volumetric", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (1, 1, 1), volumetric,
                      "Psi_vol(E) det J0 (option volumetric = reduced)")),
    options={"volumetric": VOLUMETRIC},
    measures=("green",),
    default_law="svk",
    history_term="continuum",
    plastic_cells=(2, 2, 2),
    prebuilt=({},),  # St. Venant-Kirchhoff; the other laws compile on demand
)
