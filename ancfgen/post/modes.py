"""What each natural mode is: a label from a mass-weighted decomposition of its displacement field, rigid
modes recognized, spurious ones flagged.

A line element (beam, cable) or a surface element (plate, shell) moves its reference line or mid-surface by
u0(xi) and its section vectors (the nodal vectors r_y, r_z of a direction across the section) by d_s(xi);
near the centre u = u0 + sum_s y_s d_s. With a section symmetric about the line (int rho y_s dA = 0,
int rho y_y y_z dA = 0) the kinetic energy of a mass-normalized shape phi (1 = phi^T M phi) splits exactly as

    int mu_0 |u0|^2 dS + sum_s int mu_s |d_s|^2 dS,    mu_0 = int rho dA,  mu_s = int rho y_s^2 dA,

mu_0 and mu_s taken from the element's own mass matrix (the unit translation and the unit field on the r_s
vectors), so a disk section needs no separate rule. Each part is resolved in the frame of the configuration
linearized about: tangents t_k (the unit r_x; a surface also t_2 = n x t_1), normals n_s (planar: t turned
+90 degrees; spatial line: the current r_y made normal to t, n_z = t x n_y, or without section vectors n_z
the global z made normal to t (global y where t lies within 26 degrees of z), n_y = n_z x t; surface: n = r_x x
r_y normalized). With rot_ks = n_s . (grad u0) t_k the rotation
of the centre line towards n_s, the measures, each integrated over the reference line or surface, are

    axial (membrane)      mu_0 (u0 . t_k)^2
    bending_s             mu_0 (u0 . n_s)^2 + mu_s rot_ks^2             (translation + the section turning with
                                                                        the centre line: Euler-Bernoulli)
    shear_s               mu_s (d_s . t_k + rot_ks)^2                   (the section's tilt relative to the
                                                                        centre-line rotation: Timoshenko's
                                                                        shear angle)
    torsion               (mu_y + mu_z) theta^2,  theta = (mu_y d_y . n_z - mu_z d_z . n_y) / (mu_y + mu_z)
                                                                        (the mu-weighted projection of the
                                                                        section's in-plane motion on a rotation)
    cross_section         mu_s (d_s . n_s)^2 + the rest of the in-plane part (stretch and distortion of the
    (thickness)           section; of a plate, the thickness change)

(sums over k and s). Without shear they partition the kinetic energy; in general the fractions are of their
sum. A planar geometrically exact beam's rotation component theta is its section turning by theta (d_y = -theta
t, mu_y from the theta mass). The bending planes of a spatial line are named by the section direction the
deflection goes along (bending_y: along r_y, in the plane of r_x and r_y); planar lines and surfaces have one
normal and plain names (bending, shear).

Labels: the largest measure, except

- rigid: |lambda| <= ZERO lambda_max (ancfgen.solvers.eigen.ZERO = 1e-15, lambda = omega^2) and phi in the span
  of the rigid motions of the configuration (translations c and small rotations w: r -> c + w x r at position
  vectors, w x v at gradient vectors, theta + w at a rotation component): the M-norm of phi minus its
  M-orthogonal projection on that span at most RIGID_SPAN = 1e-4 (phi has M-norm 1).

Flagged spurious (``spurious`` says why, the label stays the dominant measure):

- "zero-energy": |lambda| <= ZERO lambda_max but not rigid (a mechanism of the discretization; a jointed
  mechanism's real free motion is flagged too, as it is not a rigid motion of the whole mesh);
- "slope-only": ``slope_free`` < SLOPE_ONLY = 0.25, where ``slope_free`` = phi0^T M phi0 with phi0 = phi with
  its gradient vectors along the line or surface (r_x; r_x, r_y of a plate) set to zero: the kinetic energy is
  carried by the slopes, the nodal positions and section vectors barely move (beam2d_svq's mesh-dependent
  slope mode at h/L = 0.25: 0.13 at 8 elements, 0.03 at 16; its genuine modes >= 0.83).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType, gauss_rule
from ancfgen.model.surface import SurfaceMesh
from ancfgen.solvers.eigen import ZERO, Modes

RIGID_SPAN = 1e-4  # largest M-norm of phi off the span of rigid motions for a rigid mode
SLOPE_ONLY = 0.25  # slope_free below this: a slope-only (spurious) mode
POINTS = 4  # Gauss points per element and direction along the line or surface (degree 7: the squared cubics)


@dataclass(frozen=True)
class ModeClass:
    """One mode's label, its measures as fractions of their sum, why it is spurious (None: it is not) and the
    kinetic-energy share without the slopes along the line or surface (see the module docstring)."""

    label: str
    fractions: dict[str, float]
    spurious: str | None
    slope_free: float

    def caption(self) -> str:
        """The label, and why the mode is spurious if it is (plot titles)."""
        return self.label + (f" (spurious: {self.spurious})" if self.spurious else "")

    def record(self) -> dict[str, object]:
        """For results.json."""
        return {"label": self.label, "fractions": self.fractions, "spurious": self.spurious,
                "slope_free": self.slope_free}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rigid_motions(asm: Assembly, e: np.ndarray) -> np.ndarray:
    """(n_dof, n_rigid): translations, then small rotations about each axis, of the configuration e."""
    mesh, el = asm.mesh, asm.element
    dim = el.dim
    orders = [o for _, o in el.info.node_vectors]
    values = mesh.node_values(e[: mesh.n_dof])
    position = np.array([not any(o) for o in orders])
    axes = [np.array([0.0, 0.0, 1.0])] if dim == 2 else list(np.eye(3))
    out = []
    for i in range(dim):
        u = np.zeros(mesh.nodes.shape)
        u[:, position, i] = 1.0
        out.append(u)
    for w in axes:
        u = np.zeros(mesh.nodes.shape)
        v = np.zeros(values.shape[:2] + (3,))
        v[..., :dim] = values[..., :dim]
        u[..., :dim] = np.cross(w, v)[..., :dim]
        if el.rotation_component is not None:
            u[:, position, el.rotation_component] = w[2]
        out.append(u)
    return np.stack([u.reshape(-1) for u in out], axis=1)


def _frames(el: ElementType, cur: list[np.ndarray], sections: dict[int, np.ndarray], surface: bool
            ) -> tuple[list[np.ndarray], dict[str, np.ndarray]]:
    """Unit tangents and normals (by the name of their section direction; "" for the one normal of a planar
    line or a surface) at the points, from the configuration's derivatives along (``cur``) and across
    (``sections``) the line or surface."""
    t1 = _unit(cur[0])
    if surface:
        n = _unit(np.cross(cur[0], cur[1]))
        return [t1, np.cross(n, t1)], {"": n}
    if el.dim == 2:
        return [t1], {"": np.stack([-t1[..., 1], t1[..., 0]], axis=-1)}
    y = next((d for d in sections if el.info.directions[d] == "y"), None)
    if y is not None:
        ny = _unit(sections[y] - _dot(sections[y], t1)[..., None] * t1)
        nz = np.cross(t1, ny)
    else:
        up = np.where(np.abs(t1[..., 2:3]) < 0.9, [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])
        nz = _unit(up - _dot(up, t1)[..., None] * t1)
        ny = np.cross(nz, t1)
    return [t1], {"y": ny, "z": nz}


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


class _Decomposition:
    """The interpolation of a mesh's modes at Gauss points along its line or surface (section coordinates at
    the centre), the frames of the configuration e there, the mass weights mu_0, mu_s per element and the
    reference measure dS; ``measures`` gives a mode's measures (module docstring)."""

    def __init__(self, asm: Assembly, e: np.ndarray):
        """From the mesh and its element's metadata: directions, node vectors' derivative orders, sizes."""
        mesh, el = asm.mesh, asm.element
        info, self.dim, self.nc = el.info, el.dim, el.n_components
        self.surface = isinstance(mesh, SurfaceMesh)
        m = 2 if self.surface else 1  # directions along the line or surface; the rest go across the section
        ndir = len(info.directions)
        orders = np.array(info.vector_orders())  # (n_vectors, ndir)
        size = np.stack([mesh.params[:, el.params.index(s)] for s in info.sizes], axis=1)  # (n_el, ndir)
        scale = np.prod(size[:, None, :] ** orders[None], axis=2)  # (n_el, n_vectors): S_a = scale_a N_a
        x, w = gauss_rule(POINTS, *info.domain[0])
        along = x[:, None]
        if self.surface:
            y, wy = gauss_rule(POINTS, *info.domain[1])
            X, Y = np.meshgrid(x, y, indexing="ij")
            along, w = np.stack([X.ravel(), Y.ravel()], axis=1), np.outer(w, wy).ravel()
        pts = np.zeros((len(along), ndir))
        pts[:, :m] = along
        pts[:, m:] = [(lo + hi) / 2 for lo, hi in info.domain[m:]]

        def basis(d: int | None) -> np.ndarray:  # (n_el, n_pts, n_vectors): S_a or d S_a / d xi_d
            return el.basis_derivatives(pts, tuple(int(k == d) for k in range(ndir)))[None] * scale[:, None, :]

        single = (orders.sum(axis=1) == 1)
        sections = [d for d in range(m, ndir) if np.any(single & (orders[:, d] == 1))]
        self.dofs, self.n_el, self.nv = mesh.dofs, mesh.n_elements, el.n_vectors
        self.N = basis(None)
        self.dN = [basis(d) for d in range(m)]
        sN = {d: basis(d) / size[:, d, None, None] for d in sections}  # d / d y_s, physical
        J = np.stack([self.field(B, mesh.e_ref) for B in self.dN], axis=-1)  # (n_el, n_pts, dim, m) reference
        JJ = np.einsum("epik,epil->epkl", J, J)
        self.pull = np.einsum("epkl,epjl->epkj", np.linalg.inv(JJ), J)  # grad u0 = (d u0 / d xi) pull
        self.dS = w[None] * np.sqrt(np.linalg.det(JJ))
        self.tangents, self.normals = _frames(el, [self.field(B, e) for B in self.dN],
                                              {d: self.field(sN[d], e) for d in sections}, self.surface)
        self.name = {d: info.directions[d] if len(self.normals) > 1 else "" for d in sections}
        self.sN = {self.name[d]: B for d, B in sN.items()}
        Mel = mesh.element_mass()
        measure = self.dS.sum(axis=1)
        unit0 = (~orders.any(axis=1)).astype(float)
        weight = lambda unit, c: np.einsum("a,eab,b->e", unit, Mel[:, c::self.nc, c::self.nc], unit) / measure
        self.mu0 = weight(unit0, 0)
        self.mu = {self.name[d]: weight((single & (orders[:, d] == 1)).astype(float), 0) for d in sections}
        self.theta = el.rotation_component if self.dim == 2 else None
        if self.theta is not None:  # the section turns by theta: d_y = -theta t
            self.mu[""] = weight(unit0, self.theta)
        self.tangent = "membrane" if self.surface else "axial"
        self.section = ("thickness" if self.surface else "cross_section") if sections else None
        suffix = {s: f"_{s}" if s else "" for s in self.normals}
        self.bending = {s: f"bending{suffix[s]}" for s in self.normals}
        self.shear = {s: f"shear{suffix[s]}" for s in self.mu}
        self.torsion = {"y", "z"} <= set(self.mu)
        self.kinds = [self.tangent, *self.bending.values(), *self.shear.values(),
                      *(["torsion"] if self.torsion else []), *([self.section] if self.section else [])]

    def field(self, B: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(n_el, n_pts, dim): sum_a B_a v_a of the spatial components of the global vector v."""
        return np.einsum("epa,ea...->ep...", B, v[self.dofs].reshape(self.n_el, self.nv, self.nc)[..., : self.dim])

    def integral(self, f: np.ndarray, mu: np.ndarray) -> float:
        """int mu f dS over the reference line or surface (mu per element, f per point)."""
        return float(np.sum(self.dS * mu[:, None] * f))

    def measures(self, phi: np.ndarray) -> dict[str, float]:
        """The measures of the shape phi (all DOFs), by kind."""
        u0 = self.field(self.N, phi)
        grad = np.einsum("epik,epkj->epij", np.stack([self.field(B, phi) for B in self.dN], axis=-1), self.pull)
        d = {s: self.field(B, phi) for s, B in self.sN.items()}
        if self.theta is not None:
            angle = np.einsum("epa,ea->ep", self.N, phi[self.dofs].reshape(self.n_el, self.nv, self.nc)[..., self.theta])
            d[""] = -angle[..., None] * self.tangents[0]
        q = dict.fromkeys(self.kinds, 0.0)
        q[self.tangent] = sum(self.integral(_dot(u0, t) ** 2, self.mu0) for t in self.tangents)
        inplane = 0.0  # the section vectors' motion along the other normals (twist and distortion)
        for s, n in self.normals.items():
            q[self.bending[s]] += self.integral(_dot(u0, n) ** 2, self.mu0)
            if s not in d:
                continue
            for t in self.tangents:
                rot = np.einsum("epi,epij,epj->ep", n, grad, t)  # the centre line's rotation towards n
                q[self.bending[s]] += self.integral(rot**2, self.mu[s])
                q[self.shear[s]] += self.integral((_dot(d[s], t) + rot) ** 2, self.mu[s])
            if self.section:
                q[self.section] += self.integral(_dot(d[s], n) ** 2, self.mu[s])
            inplane += sum(self.integral(_dot(d[s], n2) ** 2, self.mu[s]) for s2, n2 in self.normals.items() if s2 != s)
        if self.torsion:
            my, mz = self.mu["y"][:, None], self.mu["z"][:, None]
            a, b = _dot(d["y"], self.normals["z"]), _dot(d["z"], self.normals["y"])
            q["torsion"] = float(np.sum(self.dS * (my * a - mz * b) ** 2 / (my + mz)))
            inplane -= q["torsion"]
        if self.section:
            q[self.section] += max(inplane, 0.0)
        return q


def classify_modes(asm: Assembly, modes: Modes, e: np.ndarray) -> list[ModeClass]:
    """The class of each mode of ``modes`` (natural_modes of ``asm`` linearized about ``e``, all DOFs), by the
    decomposition and criteria of the module docstring."""
    if asm.bodies:
        raise ValueError("mode classification: the assembly has rigid bodies; it classifies an ANCF mesh alone")
    e = np.asarray(e, float)
    if e.shape != (asm.n_dof,) or modes.shapes.shape[1:] != (asm.n_dof,):
        raise ValueError(f"mode classification: e and the shapes must have the assembly's {asm.n_dof} DOFs, got "
                         f"{e.shape} and {modes.shapes.shape}")
    mesh, info = asm.mesh, asm.element.info
    parts = _Decomposition(asm, e)
    M = asm.mass_matrix()
    R = _rigid_motions(asm, e)
    RM = (M @ R).T
    gram_inv = np.linalg.pinv(RM @ R, rcond=1e-10)
    orders = np.array([o for _, o in info.node_vectors])
    m = 2 if parts.surface else 1
    slopes = orders[:, :m].any(axis=1) & ~orders[:, m:].any(axis=1)  # gradients along the line or surface
    out = []
    for omega, phi in zip(modes.omegas, modes.shapes):
        q = parts.measures(phi)
        total = sum(q.values())
        fractions = {k: v / total for k, v in q.items()}
        phi0 = mesh.node_values(phi.copy())
        phi0[:, slopes] = 0.0
        slope_free = float(phi0.reshape(-1) @ (M @ phi0.reshape(-1)))
        zero = omega**2 <= ZERO * modes.omega_max**2
        off = phi - R @ (gram_inv @ (RM @ phi))
        rigid = bool(zero and float(off @ (M @ off)) <= RIGID_SPAN**2)
        spurious = ("zero-energy" if zero and not rigid else "slope-only" if not zero and slope_free < SLOPE_ONLY
                    else None)
        out.append(ModeClass("rigid" if rigid else max(fractions, key=lambda k: fractions[k]), fractions, spurious,
                             slope_free))
    return out


def mode_title(j: int, frequency: float, label: str | None = None) -> str:
    """The title of mode j (from 0) in a mode plot: its number, frequency and, given, its label (e.g. the
    mode's class, "bending (x-z)")."""
    return f"mode {j + 1}: {frequency:.6g} Hz" + (f", {label}" if label else "")
