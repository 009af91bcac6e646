"""brick27: the triquadratic isoparametric brick, 27 nodes x r (81 coordinates).

Basis x^a y^b z^c, a, b, c in {0, 1, 2} (the Lagrange hexahedron of order 2; Zienkiewicz & Taylor, The Finite
Element Method, vol. 1, sec. 6) on x in [0, L], y in [0, W], z in [0, H], nodes at the corners, mid-edges, face
centres and centre in VTK_TRIQUADRATIC_HEXAHEDRON order (symbolic/solids.py). The 3D continuum with the
material law's Psi(E), 3 x 3 x 3 Gauss points (full integration).
"""

from __future__ import annotations

from itertools import product

from ..solids import (
    CENTRE,
    CORNERS,
    DOMAIN,
    FACE_CENTRES,
    PARAMS,
    SIZES,
    VOLUMETRIC,
    continuum,
    mid_edges,
    volumetric,
)
from ..spec import ElementSpec, EnergyTerm

SPEC = ElementSpec(
    name="brick27",
    title="Triquadratic isoparametric brick, 27 nodes x r (continuum mechanics)",
    reference="Zienkiewicz & Taylor, The Finite Element Method (2000) vol. 1 sec. 6",
    dm_code="32713",
    dim=3,
    directions=("x", "y", "z"),
    domain=DOMAIN,
    sizes=SIZES,
    nodes=CORNERS + mid_edges() + FACE_CENTRES + (CENTRE,),
    node_vectors=(("r", (0, 0, 0)),),
    basis=tuple(product((0, 1, 2), repeat=3)),
    params=PARAMS,
    density_param="rho",
    measure="L*W*H",
    terms=(EnergyTerm("continuum", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (3, 3, 3), continuum, "Psi(E) det J0"),
           EnergyTerm("volumetric", ((1, 0, 0), (0, 1, 0), (0, 0, 1)), (2, 2, 2), volumetric,
                      "Psi_vol(E) det J0 (option volumetric = reduced)")),
    options={"volumetric": VOLUMETRIC},
    measures=("green",),
    default_law="svk",
    history_term="continuum",
    plastic_cells=(3, 3, 3),
    prebuilt=({},),  # St. Venant-Kirchhoff; the other laws compile on demand
)
