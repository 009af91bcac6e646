"""Strain and stress recovery at any material point of an element (the post-processing of the stresses is in
ancfgen.post.stresses; the beam readouts of sensors in ancfgen.model.readouts).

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
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass
from math import prod

import numpy as np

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
    q = np.concatenate([slot_values(mesh, e, k, m, xi) for m in quantities], axis=1)
    qb = np.concatenate([slot_values(mesh, mesh.e_ref, k, m, xi) for m in quantities], axis=1)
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


def slot_values(mesh: Mesh, coords: np.ndarray, k: int, multi, points: np.ndarray) -> np.ndarray:
    """(n, D): the parametric derivative d^multi r / dxi^multi = sum_a d^multi N_a scale_a e_a."""
    el = mesh.element
    sizes = mesh.params[k, _size_indices(mesh)]
    scale = np.array([prod(s**m for s, m in zip(sizes, orders)) for orders in el.info.vector_orders()])
    vec = coords[mesh.dofs[k]].reshape(el.n_vectors, -1)
    return el.basis_derivatives(points, tuple(multi)) @ (scale[:, None] * vec)


def parametric_points(mesh: Mesh, xi) -> np.ndarray:
    """xi as an (n, n_directions) array, checked against the element's parametric domain (a ValueError)."""
    xi = np.atleast_2d(np.asarray(xi, float))
    ndir = len(mesh.element.info.directions)
    if xi.shape[1] != ndir:
        raise ValueError(f"recovery: points need {ndir} parametric coordinates, got shape {xi.shape}")
    for d, (lo, hi) in enumerate(mesh.element.info.domain):
        if np.any(xi[:, d] < lo - 1e-12) or np.any(xi[:, d] > hi + 1e-12):
            raise ValueError(f"recovery: parametric coordinate {d} outside the domain [{lo}, {hi}]")
    return xi


def beam_frame(G0: np.ndarray) -> np.ndarray:
    """Orthonormal frames (n, d, d), columns (t, n(, t x n)), from the columns of G0 (n, d, >= 1 or 2): t along
    the first, n the second made normal to t by Gram-Schmidt in 3D, t turned by +90 degrees in the plane."""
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
    xi = parametric_points(mesh, xi)
    e = np.asarray(e, float)[: mesh.n_dof]
    e_ref = mesh.e_ref
    zero = (0,) * len(el.info.directions)
    r = slot_values(mesh, e, element, zero, xi)
    x = slot_values(mesh, e_ref, element, zero, xi)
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
        G = np.stack([slot_values(mesh, e, element, f, points) / s for f, s in zip(firsts, sizes)], axis=2)
        G0 = np.stack([slot_values(mesh, e_ref, element, f, points) / s for f, s in zip(firsts, sizes)], axis=2)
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
    return ContinuumPoints(element, xi, x, r, F, J, Eg, S, sigma, beam_frame(G0), G0, thickness)
