"""Strain and stress recovery at any material point of an element, and the improved beam stresses of
Publication II.

``recover(mesh, e, k, xi)`` evaluates element k at parametric points xi (n_points x n_directions, the
spec's domain: x/L in [0, 1], y/H and z/T in [-1/2, 1/2]) and returns

- continuum variants (beam2d_full, beam2d_linear, beam3243, beam3333): ``ContinuumPoints`` with the position
  r, the deformation gradient F = (dr/dx)(drbar/dx)^-1 (thesis eq. 2.10), J = det F, the Green strain
  E = (F^T F - I)/2 (2.9), the second Piola-Kirchhoff stress S and the Cauchy stress sigma = F S F^T / J;
- elastic-line variants (cable2d, cable3d): ``LinePoints`` with the axial strain eps, the curvature kappa,
  the stress resultants N = EA eps and M = EI kappa, and -- given Young's modulus -- the axial stress at a
  section fibre, sigma_xx = E (eps - y kappa) (small-strain beam).

Derived, not retyped. The stress is the one the kernels integrate: each energy term's generated point kernel
(``point_gradient_<flavor>_<term>``: its density and the exact gradient with respect to the interpolated
gradients q, from the same derivation as the element kernels) is evaluated at the points. With
Psi = sum_terms density / (t det J0) the energy per reference volume (t = measure / prod(sizes), the
out-of-plane thickness of planar elements; the measure from the generated ``measure`` kernel), the first
Piola-Kirchhoff stress is P = dPsi/dF = (dPsi/d[r_x r_y ...]) J0^T (J0 = [rbar_x rbar_y ...]), then
S = F^-1 P and sigma = F S F^T / J -- whatever material law, strain frame or split into terms the variant uses.
The terms are summed at the point: an integration remedy (beam2d_full poisson = centerline, beam2d_linear's
selective reduced integration) changes where a term is sampled, not the pointwise law, so S here is that law
(St. Venant-Kirchhoff under the variant's hypothesis, or the diagonal D). A beam law's centre-line term
(CENTRE_LINE_TERM, law timoshenko) is a resultant: its stress is evaluated on the centre line at the point's x
and spread over the section, so that a twist's shear stresses carry J / I_p-type factors and the section's mean
shear k_s. The elastic-line strains are the
variant's ``line_strains`` output (symbolic/elements/cable2d.py, cable3d.py: the definitions of its axial and
bending terms), emitted as ``output_<flavor>_line_strains``; tests/test_recovery.py checks that
k eps^2 / 2 |rbar_x| reproduces each term's density.

Tensors E and S are material (reference) tensors in the global axes of the reference configuration, sigma
a spatial tensor in the global axes; ``frame`` is the reference beam frame at the point (columns: the unit
tangent t = rbar_x / |rbar_x|, the section direction rbar_y made normal to t, and t x n in 3D), and
``local(X)`` = R^T X R gives E or S in it (E_11 axial, E_12 the shear of x and y, ...).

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
from collections.abc import Callable, Collection
from dataclasses import dataclass
from math import prod
from typing import Any

import numpy as np

from ancfgen.generated import sections
from ancfgen.kernels.variants import VariantInfo
from ancfgen.model.element import CENTRE_LINE_TERM
from ancfgen.model.mesh import Mesh

CONTINUUM = "continuum"
LINE = "line"


# ---- results -------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ContinuumPoints:
    """Strain and stress of a continuum element at n points; tensors (n, d, d), see the module docstring."""

    element: int
    xi: np.ndarray  # (n, n_directions) parametric points
    x: np.ndarray  # (n, d) reference position rbar
    r: np.ndarray  # (n, d) current position
    F: np.ndarray  # deformation gradient dr / drbar
    J: np.ndarray  # (n,) det F
    E: np.ndarray  # Green strain (reference axes)
    S: np.ndarray  # second Piola-Kirchhoff stress (reference axes)
    sigma: np.ndarray  # Cauchy stress (current axes)
    frame: np.ndarray  # (n, d, d) reference beam frame: columns t, n (, b)
    G0: np.ndarray  # (n, d, d) reference gradients per physical length: columns rbar_x, rbar_y (, rbar_z)
    thickness: float  # out of plane (a planar element's; 1 in 3D): P, S and sigma are per unit of it

    def local(self, tensor: np.ndarray) -> np.ndarray:
        """A material tensor (E or S) in the reference beam frame: R^T X R."""
        return np.einsum("nji,njk,nkl->nil", self.frame, tensor, self.frame)


@dataclass(frozen=True)
class LinePoints:
    """Elastic-line strains and stresses at n points of a cable element."""

    element: int
    xi: np.ndarray  # (n, 1)
    x: np.ndarray  # (n, d) reference position of the centre line
    r: np.ndarray  # (n, d) current position of the centre line
    eps: np.ndarray  # (n,) axial strain, as the kernel's axial_strain option (Biot or Green)
    kappa: np.ndarray  # (n,) curvature change, as the kernel's curvature option (2D signed; 3D |.| - |.|bar)
    N: np.ndarray  # (n,) axial force EA eps
    M: np.ndarray  # (n,) bending moment EI kappa
    fibre: np.ndarray | None  # (n, 1 or 2) physical section coordinates (y[, z]) of the fibres
    sigma_xx: np.ndarray | None  # (n,) E (eps - y kappa) at the fibre, when E was given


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


# ---- the variant's definitions, as its kernels evaluate them ----------------------------------------------
def recovery_kind(info: VariantInfo) -> str:
    """CONTINUUM (a gradient per direction, as many components as directions), LINE (the elastic-line strains
    are an output of its kernels), else NotImplementedError naming what the variant lacks."""
    if len(info.directions) == info.dim and info.n_components == info.dim:
        return CONTINUUM
    if any(o.name == "line_strains" for f in info.flavors for o in f.outputs):
        return LINE
    raise NotImplementedError(f"recovery: no strain definition for variant {info.name} "
                              f"(directions {info.directions}, components {info.components})")


def _firsts(ndir: int) -> list[tuple[int, ...]]:
    return [tuple(int(i == d) for i in range(ndir)) for d in range(ndir)]


def _kernel_inputs(mesh: Mesh, e: np.ndarray, k: int, xi: np.ndarray, quantities) -> tuple[np.ndarray, ...]:
    """q, qb (n, n_slots * D), xi and c (n, n_c) of element k at the points, as the point kernels take them."""
    q = np.concatenate([_slot_values(mesh, e, k, m, xi) for m in quantities], axis=1)
    qb = np.concatenate([_slot_values(mesh, mesh.e_ref, k, m, xi) for m in quantities], axis=1)
    c = np.repeat(mesh.params[k:k + 1], len(xi), axis=0)
    return np.ascontiguousarray(q), np.ascontiguousarray(qb), np.ascontiguousarray(xi), np.ascontiguousarray(c)


def _density_gradient(mesh: Mesh, e: np.ndarray, k: int, xi: np.ndarray, centre_line: bool = False,
                      terms: Collection[str] | None = None) -> np.ndarray:
    """(n, D, ndir): d(sum of the terms' densities)/d(parametric gradient r_xi_d) at the points, from the
    generated point kernels (psi = density * prod(size); terms with fixed points or higher derivatives refused):
    every term (of ``terms``, default all) but CENTRE_LINE_TERM, or (``centre_line``) that term alone."""
    el = mesh.element
    ndir, D = len(el.info.directions), el.n_components
    firsts = _firsts(ndir)
    out = np.zeros((len(xi), D, ndir))
    sizes = mesh.params[k, [el.params.index(s) for s in el.info.sizes]]
    for term in el.flavor.terms:
        if (term.name == CENTRE_LINE_TERM) != centre_line or (terms is not None and term.name not in terms):
            continue
        if term.fixed or not set(term.quantities) <= set(firsts):
            raise NotImplementedError(f"recovery: {el.variant}.{term.name} depends on more than the gradients at "
                                      f"the point (assumed strains or higher derivatives)")
        _, g = getattr(el.module, f"point_gradient_{el.flavor.id}_{term.name}")(
            *_kernel_inputs(mesh, e, k, xi, term.quantities))
        for m, multi in enumerate(term.quantities):
            out[:, :, firsts.index(multi)] += g[:, m * D:(m + 1) * D]
    return out / np.prod(sizes)


# ---- interpolation --------------------------------------------------------------------------------------
def _size_indices(mesh: Mesh) -> list[int]:
    return [mesh.element.params.index(s) for s in mesh.element.info.sizes]


def _slot_values(mesh: Mesh, coords: np.ndarray, k: int, multi, points: np.ndarray) -> np.ndarray:
    """(n, D): the parametric derivative d^multi r / dxi^multi = sum_a d^multi N_a scale_a e_a."""
    el = mesh.element
    sizes = mesh.params[k, _size_indices(mesh)]
    scale = np.array([prod(s**m for s, m in zip(sizes, orders)) for orders in el.info.vector_orders()])
    vec = coords[mesh.dofs[k]].reshape(el.n_vectors, -1)
    return el.basis_derivatives(points, tuple(multi)) @ (scale[:, None] * vec)


def _points(mesh: Mesh, xi) -> np.ndarray:
    xi = np.atleast_2d(np.asarray(xi, float))
    ndir = len(mesh.element.info.directions)
    if xi.shape[1] != ndir:
        raise ValueError(f"recovery: points need {ndir} parametric coordinates, got shape {xi.shape}")
    for d, (lo, hi) in enumerate(mesh.element.info.domain):
        if np.any(xi[:, d] < lo - 1e-12) or np.any(xi[:, d] > hi + 1e-12):
            raise ValueError(f"recovery: parametric coordinate {d} outside the domain [{lo}, {hi}]")
    return xi


def _frame(G0: np.ndarray) -> np.ndarray:
    """Orthonormal frame (n, d, d) from the reference gradients' columns by Gram-Schmidt, 3D: b = t x n."""
    t = G0[:, :, 0] / np.linalg.norm(G0[:, :, 0], axis=1)[:, None]
    if G0.shape[1] == 2:
        return np.stack([t, np.stack([-t[:, 1], t[:, 0]], axis=1)], axis=2)
    n = G0[:, :, 1] - np.einsum("ni,ni->n", G0[:, :, 1], t)[:, None] * t
    n /= np.linalg.norm(n, axis=1)[:, None]
    return np.stack([t, n, np.cross(t, n)], axis=2)


# ---- recovery -------------------------------------------------------------------------------------------
def recover(mesh: Mesh, e: np.ndarray, element: int, xi, fibre=None,
            youngs_modulus: float | None = None, terms: Collection[str] | None = None) -> ContinuumPoints | LinePoints:
    """Strains and stresses of ``element`` at parametric points ``xi`` (n x n_directions) for the coordinates
    ``e`` (the mesh's part of a global vector is used). Cables: ``fibre`` (n x 1 or n x 2, physical y[, z]
    across the section; y along the reference normal in 2D, along the principal normal -- towards the centre
    of curvature -- in 3D) and ``youngs_modulus`` give sigma_xx = E (eps - y kappa). Continuum: the stress of
    the energy terms named in ``terms`` (default all)."""
    el = mesh.element
    xi = _points(mesh, xi)
    e = np.asarray(e, float)[: mesh.n_dof]
    e_ref = mesh.e_ref
    zero = (0,) * len(el.info.directions)
    r = _slot_values(mesh, e, element, zero, xi)
    x = _slot_values(mesh, e_ref, element, zero, xi)
    sizes = mesh.params[element, _size_indices(mesh)]
    if recovery_kind(el.info) == LINE:
        out = next(o for o in el.flavor.outputs if o.name == "line_strains")
        values = getattr(el.module, f"output_{el.flavor.id}_line_strains")(
            *_kernel_inputs(mesh, e, element, xi, out.quantities))
        eps, kappa = values[:, out.values.index("eps")], values[:, out.values.index("kappa")]
        names = list(el.params)
        N, M = mesh.params[element, names.index("EA")] * eps, mesh.params[element, names.index("EI")] * kappa
        sig = None
        if fibre is not None:
            fibre = np.atleast_2d(np.asarray(fibre, float))
            if fibre.shape[0] != len(xi):
                fibre = np.broadcast_to(fibre, (len(xi), fibre.shape[1]))
            if youngs_modulus is not None:
                sig = youngs_modulus * (eps - fibre[:, 0] * kappa)
        return LinePoints(element, xi, x, r, np.array(eps), np.array(kappa), N, M, fibre, sig)

    d = el.dim
    firsts = _firsts(d)
    measure = np.zeros(1)
    el.module.measure(np.ascontiguousarray(mesh.params[element:element + 1]), measure)
    thickness = float(measure[0]) / prod(sizes)  # out of plane: measure / prod(sizes)

    def second_piola(points: np.ndarray, centre_line: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(F, S, G0) at the points from the terms of _density_gradient(centre_line)."""
        G = np.stack([_slot_values(mesh, e, element, f, points) / s for f, s in zip(firsts, sizes)], axis=2)
        G0 = np.stack([_slot_values(mesh, e_ref, element, f, points) / s for f, s in zip(firsts, sizes)], axis=2)
        F = G @ np.linalg.inv(G0)
        # d(sum of densities)/d[r_x r_y ...], columns per direction: d/d(r_col) = size * d/dq
        dW = _density_gradient(mesh, e, element, points, centre_line, terms) * sizes[None, None, :]
        P = dW @ np.transpose(G0, (0, 2, 1)) / (thickness * np.linalg.det(G0))[:, None, None]
        S = np.linalg.solve(F, P)
        return F, (S + np.transpose(S, (0, 2, 1))) / 2, G0  # S symmetric to round-off

    F, S, G0 = second_piola(xi, False)
    centre_line = any(t.name == CENTRE_LINE_TERM for t in el.flavor.terms)
    if centre_line and (terms is None or CENTRE_LINE_TERM in terms):  # a beam law's part of the mean strain:
        centre = xi.copy()  # its stress at the centre line, spread over the section (its resultant is the term's)
        centre[:, 1:] = 0.0
        S = S + second_piola(centre, True)[1]
    J = np.linalg.det(F)
    Eg = (np.einsum("nki,nkj->nij", F, F) - np.eye(d)) / 2
    sigma = F @ S @ np.transpose(F, (0, 2, 1)) / J[:, None, None]
    return ContinuumPoints(element, xi, x, r, F, J, Eg, S, sigma, _frame(G0), G0, thickness)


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
    xi = _points(mesh, xi)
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
    r_y = _slot_values(mesh, e, element, (0, 1, 0), xi) / H
    r_z = _slot_values(mesh, e, element, (0, 0, 1), xi) / T
    r_yx = _slot_values(mesh, e, element, (1, 1, 0), xi) / (L * H)
    r_zx = _slot_values(mesh, e, element, (1, 0, 1), xi) / (L * T)
    rb_x = _slot_values(mesh, mesh.e_ref, element, (1, 0, 0), xi) / L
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
        r = _slot_values(mesh, np.asarray(e, float)[: mesh.n_dof], k, (0,) * ndir, xi[None, :])[0]
        out[name] = {"value": value, "element": k, "xi": [float(v) for v in xi], "position": r.tolist()}
    return out
