"""The rotation of a beam node from its reference, read off its nodal gradients (rotation sensors).

ANCF nodes carry no rotation coordinate; their gradient vectors turn with the material around them:

- planar, with r_x (cables, fully parameterized beams): the signed angle from the reference slope rbar_x to
  r_x, atan2(rbar_x x r_x, rbar_x . r_x) in (-pi, pi]; its rate (r_x x rdot_x) / |r_x|^2. Without r_x
  (beam2d_linear: r, r_y) the same of the fibre r_y. With the angle itself a coordinate (geometrically exact
  beams: theta) its change theta - thetabar, and thetadot.
- spatial, with the fibres r_y and r_z (beam3243, beam3333): the rotation R of the polar decomposition
  F = R U of F = A Abar^-1, A = [a_1 a_2 a_3] = [r_x (or r_y x r_z), r_y, r_z] (the nearest rotation to the
  node's deformation gradient, Higham's polar factor by SVD), as its rotation vector theta n (|theta| <= pi);
  the angular velocity omega = 1/2 sum_i a_i x adot_i of orthonormal a_i.
- spatial, with r_x alone (cable3d, no torsion): the smallest rotation taking rbar_x to r_x, about
  rbar_x x r_x; omega = (r_x x rdot_x) / |r_x|^2 (no spin about the tangent: the cable has none).

A time series unwraps the planar angle across its rows (ancfgen.post.timeseries); a single state gives the
principal value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ancfgen.kernels.variants import VariantInfo
from ancfgen.model.recovery import beam_frame


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """theta n of the rotation matrix R (theta in [0, pi]): from the skew part (R - R^T) / 2 = sin(theta) [n]x,
    and near theta = pi, where that vanishes, from the symmetric part cos(theta) I + (1 - cos(theta)) n n^T
    (its largest column; the sign of n from the skew part)."""
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    angle = float(np.arccos(c))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0  # sin(theta) n
    if angle < 1e-8:
        return w  # sin(theta) n = theta n to round-off
    if np.pi - angle > 1e-4:
        return angle * w / np.sin(angle)
    B = ((R + R.T) / 2.0 - c * np.eye(3)) / (1.0 - c)  # the symmetric part cos I + (1 - cos) n n^T: n n^T
    k = int(np.argmax(np.diag(B)))
    n = B[:, k] / np.sqrt(B[k, k])
    if n @ w < 0:
        n = -n
    return angle * n


def nearest_rotation(F: np.ndarray) -> np.ndarray:
    """The rotation factor R of the polar decomposition F = R U (det F > 0): U_svd V_svd^T."""
    U, _, Vt = np.linalg.svd(F)
    R = U @ Vt
    if np.linalg.det(R) < 0:  # a reflected frame: not a deformation of the reference
        raise ValueError("rotation: the node's frame is inverted (det F < 0)")
    return R


def _frame(A: np.ndarray) -> np.ndarray:
    """The frame's vectors as rows (3, 3): r_y x r_z put first when the node has r_y and r_z alone."""
    return np.vstack([np.cross(A[0], A[1]), A]) if len(A) == 2 else A


@dataclass(frozen=True)
class NodeRotation:
    """The rotation sensor of one node: ``kind`` "slope" (planar: the angle of one gradient, r_x or r_y),
    "angle" (planar: the coordinate theta), "frame" (spatial: r_y, r_z, with r_x when the node has it) or
    "tangent" (spatial: r_x alone); ``dofs`` (k, dim) the global coordinates of the k vectors it reads (for
    "angle": theta's, in [0, 0]), ``ref`` their reference values, ``vectors`` their names."""

    kind: str
    dofs: np.ndarray
    ref: np.ndarray
    vectors: tuple[str, ...]

    @property
    def components(self) -> tuple[str, ...]:
        """The names of the value's components: ("angle",) planar, the rotation vector's in space."""
        return ("angle",) if self.kind in ("slope", "angle") else ("rot_x", "rot_y", "rot_z")

    @property
    def rate_components(self) -> tuple[str, ...]:
        """The names of the rate's components."""
        return ("omega",) if self.kind in ("slope", "angle") else ("w_x", "w_y", "w_z")

    def __call__(self, q: np.ndarray, t: float = 0.0, qdd: np.ndarray | None = None) -> np.ndarray:
        """The rotation from the reference at the coordinates q (module docstring; t, qdd unused: the readouts'
        signature, ancfgen.model.readouts)."""
        q = np.asarray(q)
        if self.kind == "angle":
            return np.array([q[self.dofs[0, 0]] - self.ref[0, 0]])
        if self.kind == "slope":
            a, b = self.ref[0], q[self.dofs[0]]
            return np.array([np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b)])
        if self.kind == "tangent":
            a, b = self.ref[0], q[self.dofs[0]]
            axis = np.cross(a, b)
            s = np.linalg.norm(axis)
            angle = np.arctan2(s, a @ b)
            return axis * (angle / s) if s > 0 else np.zeros(3)
        return rotation_vector(self.matrix(q))

    def matrix(self, q: np.ndarray) -> np.ndarray:
        """The rotation as a matrix, 2 x 2 in the plane, 3 x 3 in space: the one ``__call__`` gives as an angle
        or a rotation vector (Rodrigues' formula for the cable's)."""
        if self.kind in ("slope", "angle"):
            (angle,) = self(q)
            c, s = np.cos(angle), np.sin(angle)
            return np.array([[c, -s], [s, c]])
        if self.kind == "frame":
            q = np.asarray(q)
            return nearest_rotation(_frame(q[self.dofs]).T @ np.linalg.inv(_frame(self.ref).T))
        w = self(q)
        angle = float(np.linalg.norm(w))
        if angle == 0.0:
            return np.eye(3)
        K = np.cross(np.eye(3), w / angle)  # [n]x
        return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K

    def reference_frame(self) -> np.ndarray:
        """The node's reference beam frame, columns (tangent, section normal) in the plane, (t, n, t x n) in
        space: the tangent from rbar_x (or thetabar; from the fibre rbar_y turned by -90 degrees, or
        rbar_y x rbar_z, when the node has no r_x), n the section direction rbar_y made normal to it (in the
        plane: t turned by +90 degrees; a cable in space: the global axis least aligned with t, made normal)."""
        if self.kind == "angle":
            t = np.array([np.cos(self.ref[0, 0]), np.sin(self.ref[0, 0])])
        elif self.kind == "slope":
            a = self.ref[0]
            t = a if self.vectors[0] == "r_x" else np.array([a[1], -a[0]])
        else:
            t = (_frame(self.ref) if self.kind == "frame" else self.ref)[0]
        if len(t) == 2:
            return beam_frame(t[None, :, None])[0]
        a = _frame(self.ref)[1] if self.kind == "frame" else np.eye(3)[int(np.argmin(np.abs(t)))]
        return beam_frame(np.stack([t, a], axis=1)[None])[0]

    def rate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The angular velocity at the coordinates q and velocities v (module docstring)."""
        q, v = np.asarray(q), np.asarray(v)
        if self.kind == "angle":
            return np.array([v[self.dofs[0, 0]]])
        if self.kind == "slope":
            a, b = q[self.dofs[0]], v[self.dofs[0]]
            return np.array([(a[0] * b[1] - a[1] * b[0]) / (a @ a)])
        if self.kind == "tangent":
            a, b = q[self.dofs[0]], v[self.dofs[0]]
            return np.cross(a, b) / (a @ a)
        A, Adot = _frame(q[self.dofs]), v[self.dofs]
        if len(Adot) == 2:  # d(r_y x r_z) = rdot_y x r_z + r_y x rdot_z
            Adot = np.vstack([np.cross(Adot[0], A[2]) + np.cross(A[1], Adot[1]), Adot])
        return 0.5 * np.sum([np.cross(a, ad) / (a @ a) for a, ad in zip(A, Adot)], axis=0)


def rotation_kind(info: VariantInfo) -> tuple[str, tuple[str, ...]]:
    """How a node of the variant gives its rotation: (kind, the nodal vectors read) (module docstring);
    ValueError for a variant whose nodes carry no gradient to read it from."""
    names = set(info.vector_names)
    if info.dim == 2:
        if "theta" in info.components:
            return "angle", (info.vector_names[0],)
        for v in ("r_x", "r_y"):
            if v in names:
                return "slope", (v,)
    else:
        if {"r_y", "r_z"} <= names:
            return "frame", (("r_x",) if "r_x" in names else ()) + ("r_y", "r_z")
        if "r_x" in names:
            return "tangent", ("r_x",)
    raise ValueError(f"{info.name}: its nodes carry no gradient to read a rotation from")


def node_rotation(mesh, node: int) -> NodeRotation:
    """The rotation sensor of ``node`` of a line mesh."""
    el = mesh.element
    kind, vectors = rotation_kind(el.info)
    if kind == "angle":
        theta = el.components.index("theta")
        dofs = np.array([[mesh.dof(node, vectors[0], theta)]])
    else:
        dofs = np.array([[mesh.dof(node, v, i) for i in range(el.dim)] for v in vectors])
    return NodeRotation(kind, dofs, mesh.e_ref[dofs], vectors)
