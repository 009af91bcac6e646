"""geb2d_quadratic: geometrically exact planar beam (Reissner), quadratic, 3 nodes x (x, y, theta).

The physics of geb2d (strains Gamma1 = t1 . r_x - 1, Gamma2 = t2 . r_x, K = theta_x, energy and reference
values, mass diag(rhoA, rhoA, rhoI), moments on theta; see that module) with quadratic Lagrange interpolation:
nodes at x/L = 0, 1/2, 1 (line meshes put the mid node at the element's midpoint; element k has nodes
[2k, 2k + 1, 2k + 2]). Reduced integration of axial_shear with 2 Gauss points (one below the 3 of full
integration of the degree-4 products, where the parasitic shear of bending is what locks), bending with 2,
exact for (K - K_bar)^2 with K linear.
"""

from __future__ import annotations

import sympy as sp

from ..spec import ElementSpec
from .geb2d import PARAMS, terms

SPEC = ElementSpec(
    name="geb2d_quadratic",
    title="Geometrically exact planar beam (Reissner), quadratic",
    reference="Reissner, ZAMP 23 (1972) 795-804; Simo & Vu-Quoc, J. Appl. Mech. 53 (1986) 849-854",
    dm_code=None,
    dim=2,
    directions=("x",),
    domain=((sp.Integer(0), sp.Integer(1)),),
    sizes=("L",),
    nodes=((sp.Integer(0),), (sp.Rational(1, 2),), (sp.Integer(1),)),
    node_vectors=(("r", (0,)),),
    basis=((0,), (1,), (2,)),
    params=PARAMS,
    density_param="rhoA",
    measure="L",
    terms=terms(2),
    components=("x", "y", "theta"),
    component_density=("rhoA", "rhoA", "rhoI"),
)
