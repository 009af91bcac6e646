"""What the solid (brick) variants share: the unit cube's nodes in VTK's order, the continuum energy density and
the parameters of a brick.

A brick spans x in [0, L], y in [0, W], z in [0, H] (parametric xi = x / L, ... in [0, 1]); its energy is that of
the 3D continuum, W = int Psi(E) det(drbar/dx) dV with F = (dr/dx)(drbar/dx)^-1 (thesis eq. 2.10) and the Green
strain E = (F^T F - I) / 2 (2.9), Psi of the material law (symbolic/materials). Node order (VTK's hexahedra, so
that ParaView reads the connectivity as it is): the corners of the face z = 0 counter-clockwise from the origin,
then those of z = 1; the mid-edge nodes of the edges (0,1), (1,2), (2,3), (3,0), (4,5), (5,6), (6,7), (7,4), (0,4),
(1,5), (2,6), (3,7); the centres of the faces x = 0, x = 1, y = 0, y = 1, z = 0, z = 1; the centre of the cube.
"""

from __future__ import annotations

import sympy as sp

from .mechanics import deformation_gradient, green_strain

_0, _h, _1 = sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)

#: the eight corners of the unit cube (VTK_HEXAHEDRON order)
CORNERS = ((_0, _0, _0), (_1, _0, _0), (_1, _1, _0), (_0, _1, _0),
           (_0, _0, _1), (_1, _0, _1), (_1, _1, _1), (_0, _1, _1))
#: the edges of the cube as pairs of corners (VTK_QUADRATIC_HEXAHEDRON order of its mid-edge nodes)
EDGES = ((0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7))
#: the face centres (VTK_TRIQUADRATIC_HEXAHEDRON order) and the centre
FACE_CENTRES = ((_0, _h, _h), (_1, _h, _h), (_h, _0, _h), (_h, _1, _h), (_h, _h, _0), (_h, _h, _1))
CENTRE = (_h, _h, _h)
#: the parametric domain [0, 1]^3 and the sizes that scale it
DOMAIN = ((_0, _1), (_0, _1), (_0, _1))
SIZES = ("L", "W", "H")
PARAMS = (("L", "element length (x)"), ("W", "element width (y)"), ("H", "element height (z)"),
          ("E", "Young's modulus"), ("nu", "Poisson's ratio"), ("rho", "mass density"))


def mid_edges() -> tuple[tuple[sp.Rational, ...], ...]:
    """The midpoints of EDGES."""
    return tuple(tuple((a + b) / 2 for a, b in zip(CORNERS[i], CORNERS[j])) for i, j in EDGES)


VOLUMETRIC = ("full", "reduced")  # option volumetric: the bulk part at the Gauss points, or one point fewer


def _named(ctx):
    """ctx.intermediate, once per expression: the law's energy and its volumetric part share their invariants
    (so that their difference cancels exactly)."""
    seen: dict = {}

    def name(expr):
        if expr not in seen:
            seen[expr] = ctx.intermediate(expr)
        return seen[expr]
    return name


def _split(ctx) -> bool:
    """Whether this flavor integrates the law's volumetric part separately (option volumetric = reduced)."""
    return ctx.options.get("volumetric") == "reduced" and getattr(ctx.law, "volumetric", None) is not None


def continuum(ctx) -> sp.Expr:
    """Psi(E) det J0 of the 3D continuum (module docstring); with volumetric = reduced, Psi less its volumetric
    part (selective reduced integration: the part of the bulk modulus on one Gauss point fewer per direction,
    term ``volumetric``)."""
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y", "r_z"))
    E, name = green_strain(F), _named(ctx)
    psi = ctx.law.energy(E, ctx.c, name)
    if _split(ctx):
        psi = psi - ctx.law.volumetric(E, ctx.c, name)
    return psi * p_det


def volumetric(ctx) -> sp.Expr:
    """The law's volumetric part times det J0 (option volumetric = reduced; else 0: the term is not emitted)."""
    if not _split(ctx):
        return sp.Integer(0)
    F, p_det = deformation_gradient(ctx, ("r_x", "r_y", "r_z"))
    return ctx.law.volumetric(green_strain(F), ctx.c, _named(ctx)) * p_det
