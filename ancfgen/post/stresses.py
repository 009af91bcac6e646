"""The improved beam stresses of Publication II and the stress summary of a run, on the recovery of
ancfgen.model.recovery (``recover``: strains and stresses at any material point of an element).

``improved_stresses(mesh, e, k, xi)`` (spatial fully-parameterized beams, beam3243): Publication II
(Gerstmayr & Matikainen 2006; thesis sec. 3.1, eqs. 3.1-3.2), in the section frame:

    S_xx   = E E_xx                                  transverse normal stresses neglected (no Poisson locking)
    S_xy^S = 6 Q_y / (W H^3) (H^2/4 - y^2),  Q_y = mu A gamma_xy      (3.1), S_xz^S alike with z, T
    S_xy^T = -2 mu kappa_x dPhi/dz,  S_xz^T = 2 mu kappa_x dPhi/dy    (3.2)

with gamma_xy = 2 E_12 and gamma_xz = 2 E_13 on the centre line (= r_x . r_y for a unit, orthogonal
reference section), interpolated linearly along the element between its ends ("shear stresses are
interpolated linearly along the longitudinal direction", thesis p. 34) or taken at the point; the twist
kappa_x = (r_y,x . r_z - r_z,x . r_y) / (2 |r_y| |r_z| |rbar_x|) minus the same of the reference (the axial
component of the section frame's curvature vector, d_2' . d_3 = -d_3' . d_2 for a frame turning about d_1;
for a section turned by phi(x) about the axis it is phi'); and Phi the torsion function of the rectangle,
Laplacian Phi = 1 in the section and Phi = 0 on its boundary (so Phi = -phi_Prandtl / 2 with the signs of
3.2), approximated by a Ritz polynomial (``torsion_function``).

``stress_summary(mesh, e, ...)``: the largest axial and shear stress over a mesh and where; `ancfgen run`
writes it to a static scene's results.json (``stresses``).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ancfgen.generated import sections
from ancfgen.model.mesh import Mesh
from ancfgen.model.recovery import (
    CONTINUUM,
    LINE,
    ContinuumPoints,
    LinePoints,
    parametric_points,
    recover,
    recovery_kind,
    slot_values,
)


@dataclass(frozen=True)
class ImprovedStresses:
    """Publication II stresses of a spatial beam at n points (section frame, see the module docstring)."""

    element: int
    xi: np.ndarray  # (n, 3)
    y: np.ndarray  # (n,) physical section coordinates
    z: np.ndarray
    S_xx: np.ndarray  # E E_xx
    S_xy_shear: np.ndarray  # (3.1) from Q_y
    S_xz_shear: np.ndarray  # (3.1) from Q_z
    S_xy_torsion: np.ndarray  # (3.2)
    S_xz_torsion: np.ndarray  # (3.2)
    gamma_xy: np.ndarray  # shear strains used (interpolated or at the point)
    gamma_xz: np.ndarray
    Q_y: np.ndarray  # mu A gamma
    Q_z: np.ndarray
    kappa_x: np.ndarray  # twist

    @property
    def S_xy(self) -> np.ndarray:
        """Shear (3.1) plus torsion (3.2)."""
        return self.S_xy_shear + self.S_xy_torsion

    @property
    def S_xz(self) -> np.ndarray:
        """Shear (3.1) plus torsion (3.2)."""
        return self.S_xz_shear + self.S_xz_torsion


# ---- Publication II -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TorsionFunction:
    """Phi(y, z) on |y| <= H/2, |z| <= T/2 with Laplacian Phi = 1, Phi = 0 on the boundary (Ritz)."""

    H: float
    T: float
    coefficients: np.ndarray  # of (y^2 - a^2)(z^2 - b^2) * TORSION_MONOMIALS on the unit problem a = 1, b = T/H
    _field: Callable[[np.ndarray, np.ndarray], list[np.ndarray]]  # (y, z) -> [Phi, dPhi/dy, dPhi/dz]
    torsion_constant: float  # J = -4 int Phi dA (= 2 int phi_Prandtl dA) of the fit

    def __call__(self, y, z) -> np.ndarray:
        """Phi(y, z), broadcast."""
        y, z = np.broadcast_arrays(np.asarray(y, float), np.asarray(z, float))
        return np.broadcast_to(self._field(y, z)[0], y.shape)

    def gradient(self, y, z) -> tuple[np.ndarray, np.ndarray]:
        """(dPhi/dy, dPhi/dz)."""
        y, z = np.broadcast_arrays(np.asarray(y, float), np.asarray(z, float))
        v = self._field(y, z)
        return np.broadcast_to(v[1], y.shape), np.broadcast_to(v[2], y.shape)

    @property
    def n_terms(self) -> int:
        """The Ritz terms of the fit."""
        return len(self.coefficients)


N_TORSION_TERMS = 6  # the Ritz bases generated/sections.py holds (ancfgen.symbolic.sections.TORSION_MONOMIALS)


def torsion_function(H: float, T: float, n_terms: int = 4) -> TorsionFunction:
    """Torsion function of the H x T rectangle (y across H, z across T) by Ritz with ``n_terms`` even monomials
    (ancfgen.symbolic.sections, emitted to generated/sections.py); four terms give the shear within about 1 % at
    the maximum, 2 % at the Gauss points (thesis p. 34 says about 1 %; tests/test_recovery.py measures it against
    the series solution)."""
    if not 1 <= n_terms <= N_TORSION_TERMS:
        raise ValueError(f"torsion_function: 1..{N_TORSION_TERMS} terms, got {n_terms}")
    system = getattr(sections, f"torsion_system_{n_terms}")
    field = getattr(sections, f"torsion_field_{n_terms}")
    area = getattr(sections, f"torsion_area_{n_terms}")
    a, beta = H / 2, T / H  # solved on the unit problem a = 1, b = T / H: Phi(y, z) = a^2 Phi_1(y / a, z / a)
    values = np.array(system(1.0, beta), float)
    K, f = values[: n_terms**2].reshape(n_terms, n_terms), values[n_terms**2:]
    c = np.linalg.solve(K, f)

    def scaled(y, z):
        v = field(y / a, z / a, 1.0, beta, *c)
        return [a**2 * v[0], a * v[1], a * v[2]]

    return TorsionFunction(H, T, c, scaled, float(-4 * a**4 * area(1.0, beta, *c)[0]))


def improved_stresses(mesh: Mesh, e: np.ndarray, element: int, xi, shear: str = "ends",
                      torsion: str = "twist", n_terms: int = 4) -> ImprovedStresses:
    """Publication II stresses (module docstring) at parametric points xi (n x 3) of a spatial beam.

    shear: 'ends' -- gamma interpolated linearly between the element's ends (the thesis); 'point' -- at the
    point's x. torsion: 'twist' -- (3.2) with the element's twist; 'torque' -- the same distribution scaled
    to carry the element's own torque mu I_p kappa_x (its section cannot warp, so its torsional stiffness
    is G I_p, not G J: 'twist' then gives the St. Venant stress of the element's -- too small -- twist,
    'torque' the stress in equilibrium with the torque the element transmits; factor I_p / J)."""
    el = mesh.element
    if el.dim != 3 or el.info.directions != ("x", "y", "z") or recovery_kind(el.info) != CONTINUUM:
        raise NotImplementedError(f"improved_stresses: spatial continuum beams only, not {el.variant}")
    if shear not in ("ends", "point") or torsion not in ("twist", "torque"):
        raise ValueError(f"improved_stresses: shear 'ends' or 'point', torsion 'twist' or 'torque'; "
                         f"got {shear!r}, {torsion!r}")
    xi = parametric_points(mesh, xi)
    e = np.asarray(e, float)[: mesh.n_dof]
    par = dict(zip(el.params, mesh.params[element]))
    L, H, T, Emod, nu = (par[n] for n in ("L", "H", "T", "E", "nu"))
    mu = float(sections.lame_constants(Emod, nu)[1])
    area = H * T
    y, z = xi[:, 1] * H, xi[:, 2] * T
    at_point = _continuum(mesh, e, element, xi)
    S_xx = Emod * at_point.local(at_point.E)[:, 0, 0]
    line = np.zeros_like(xi)
    line[:, 0] = xi[:, 0] if shear == "point" else 0.0
    if shear == "ends":
        ends = _continuum(mesh, e, element, [[0.0, 0, 0], [1.0, 0, 0]])
        g = 2 * ends.local(ends.E)
        s = xi[:, 0]
        gamma_xy = (1 - s) * g[0, 0, 1] + s * g[1, 0, 1]
        gamma_xz = (1 - s) * g[0, 0, 2] + s * g[1, 0, 2]
    else:
        c = _continuum(mesh, e, element, line)
        g = 2 * c.local(c.E)
        gamma_xy, gamma_xz = g[:, 0, 1], g[:, 0, 2]
    Q_y, Q_z = mu * area * gamma_xy, mu * area * gamma_xz
    S_xy_s = 6 * Q_y / (T * H**3) * (H**2 / 4 - y**2)
    S_xz_s = 6 * Q_z / (H * T**3) * (T**2 / 4 - z**2)
    centre = np.zeros_like(xi)
    centre[:, 0] = xi[:, 0]
    kappa_x = _twist(mesh, e, element, centre, (L, H, T)) - _twist(mesh, mesh.e_ref, element, centre, (L, H, T))
    phi = torsion_function(H, T, n_terms)
    dphi_y, dphi_z = phi.gradient(y, z)
    factor = 1.0
    if torsion == "torque":
        factor = (H * T * (H**2 + T**2) / 12) / phi.torsion_constant  # I_p / J
    S_xy_t = -2 * mu * kappa_x * dphi_z * factor
    S_xz_t = 2 * mu * kappa_x * dphi_y * factor
    return ImprovedStresses(element, xi, y, z, S_xx, S_xy_s, S_xz_s, S_xy_t, S_xz_t, gamma_xy, gamma_xz,
                            Q_y, Q_z, kappa_x)


def _continuum(mesh: Mesh, e: np.ndarray, element: int, xi) -> ContinuumPoints:
    """``recover`` for a continuum element."""
    points = recover(mesh, e, element, xi)
    assert isinstance(points, ContinuumPoints), f"{mesh.element.variant} is not a continuum element"
    return points


def _twist(mesh: Mesh, e: np.ndarray, element: int, xi: np.ndarray, sizes) -> np.ndarray:
    """(r_y,x . r_z - r_z,x . r_y) / (2 |r_y| |r_z| |r_x|_ref) at the points (module docstring)."""
    L, H, T = sizes
    r_y = slot_values(mesh, e, element, (0, 1, 0), xi) / H
    r_z = slot_values(mesh, e, element, (0, 0, 1), xi) / T
    r_yx = slot_values(mesh, e, element, (1, 1, 0), xi) / (L * H)
    r_zx = slot_values(mesh, e, element, (1, 0, 1), xi) / (L * T)
    rb_x = slot_values(mesh, mesh.e_ref, element, (1, 0, 0), xi) / L
    num = np.einsum("ni,ni->n", r_yx, r_z) - np.einsum("ni,ni->n", r_zx, r_y)
    return num / (2 * np.linalg.norm(r_y, axis=1) * np.linalg.norm(r_z, axis=1) * np.linalg.norm(rb_x, axis=1))


# ---- results summary ------------------------------------------------------------------------------------
SAMPLE_X = 3  # Gauss points along each element for the summary
SAMPLE_ACROSS = (-0.5, 0.0, 0.5)  # section points (faces and centre) per direction across


def stress_summary(mesh: Mesh, e: np.ndarray, youngs_modulus: float | None = None,
                   half_depth: float | None = None) -> dict[str, Any]:
    """The largest axial and shear stress over the elements, with where it is (element, parametric point,
    deformed position): sampled at SAMPLE_X Gauss points along each element and, across the section, at the
    faces and the centre. Axial: the section-frame S_11 of the continuum law (beam2d_*), Publication II's
    E E_xx (spatial beams) or E (eps - y kappa) at y = +-half_depth (cables, given E); shear: |S_12| (planar),
    |(S_xy, S_xz)| of Publication II (spatial); cables have none. Raises NotImplementedError for a variant
    without a recovery."""
    el = mesh.element
    g, _ = np.polynomial.legendre.leggauss(SAMPLE_X)
    xs = (g + 1) / 2
    ndir = len(el.info.directions)
    across = list(itertools.product(SAMPLE_ACROSS, repeat=ndir - 1))
    pts = np.array([[x, *c] for x in xs for c in across])
    best: dict[str, tuple[float, tuple[float, int, np.ndarray] | None]] = {"axial": (-1.0, None),
                                                                          "shear": (-1.0, None)}
    kind = recovery_kind(el.info)
    if kind == LINE and (youngs_modulus is None or half_depth is None):
        raise ValueError("stress_summary: cables need Young's modulus and the section's half depth")
    for k in range(mesh.n_elements):
        shear: np.ndarray | None
        if kind == LINE:
            assert half_depth is not None  # checked above
            rows = []
            for y in (half_depth, -half_depth):
                line_points = recover(mesh, e, k, pts, fibre=[[y]], youngs_modulus=youngs_modulus)
                assert isinstance(line_points, LinePoints)
                rows.append((line_points.sigma_xx, line_points.r))
            axial = np.concatenate([s for s, _ in rows])
            where = np.concatenate([pts, pts])
            shear = None
        elif el.dim == 3:
            imp = improved_stresses(mesh, e, k, pts)
            axial, shear, where = imp.S_xx, np.hypot(imp.S_xy, imp.S_xz), pts
        else:
            res = _continuum(mesh, e, k, pts)
            S = res.local(res.S)
            axial, shear, where = S[:, 0, 0], np.abs(S[:, 0, 1]), pts
        for name, values in (("axial", axial), ("shear", shear)):
            if values is None:
                continue
            i = int(np.argmax(np.abs(values)))
            if abs(values[i]) > best[name][0]:
                best[name] = (abs(values[i]), (float(values[i]), k, where[i]))
    out: dict[str, Any] = {
        "sampling": f"{SAMPLE_X} Gauss points along each element; across: faces and centre",
        "axial_measure": {LINE: "E (eps - y kappa) at y = +-half depth"}.get(
            kind, "E E_xx (Publication II)" if el.dim == 3 else "S_11, section frame"),
        "shear_measure": None if kind == LINE else (
            "|(S_xy, S_xz)| (Publication II)" if el.dim == 3 else "|S_12|, section frame")}
    for name, (_, hit) in best.items():
        if hit is None:
            out[name] = None
            continue
        value, k, xi = hit
        r = slot_values(mesh, np.asarray(e, float)[: mesh.n_dof], k, (0,) * ndir, xi[None, :])[0]
        out[name] = {"value": value, "element": k, "xi": [float(v) for v in xi], "position": r.tolist()}
    return out
