"""Surface results (plates and shells): the deformed surface from the element's own shape functions, strains at
the nodes, the ParaView arrays (VTK_QUAD cells) and the 3D plots.

Strains, as the variants define them (symbolic/elements/<variant>.py), evaluated here with their shape functions:

- plate3433 (Kirchhoff-Love): the membrane strain E_m = (a - abar) / 2 and the change of curvature
  kappa = b - bbar of the mid-surface, a_ab = r_a . r_b, b_ab = n . r_ab, n = r_x x r_y / |r_x x r_y|, taken to the
  orthonormal frame Q = [e_1 e_2] of the reference tangent plane (e_1 along rbar_x; [rbar_x rbar_y] = Q A, A upper
  triangular) as A^-T (.) A^-1; the strain at height z is E_m - z kappa;
- plate3443 (continuum): the Green strain E = (F^T F - I) / 2 of F = [r_x r_y r_z] [rbar_x rbar_y rbar_z]^-1.

Every tensor is returned 3 x 3 in the global axes of the reference (a surface tensor T as Q T Q^T), so that
its invariants are the frame's. At a node, ``nodal_strains`` averages the elements that share it: the membrane
strain and the Green strain of the mid-surface there depend on the node's own vectors (the elements agree), the
curvature on second derivatives (they differ, as the element is non-conforming).

The corner nodes of an element are at (x/L, y/W) = (0, 0), (1, 0), (1, 1), (0, 1), in the order of the mesh's
connectivity (ancfgen.model.surface).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ancfgen.model.surface import SurfaceMesh
from ancfgen.post.body_plots import plot_body, plot_body_modes
from ancfgen.scene.build import Model

CORNERS = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
PER_ELEMENT = 6  # the plots' sub-grid per element and direction


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _kirchhoff_love(mesh: SurfaceMesh, e: np.ndarray, points: np.ndarray) -> dict[str, np.ndarray]:
    firsts = ((1, 0, 0), (0, 1, 0))
    seconds = ((2, 0, 0), (1, 1, 0), (0, 2, 0))

    def metric_and_curvature(q):
        rx, ry = (mesh.interpolate(q, points, m) for m in firsts)
        rxx, rxy, ryy = (mesh.interpolate(q, points, m) for m in seconds)
        n = np.cross(rx, ry)
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        a = np.stack([np.stack([_dot(rx, rx), _dot(rx, ry)], -1), np.stack([_dot(rx, ry), _dot(ry, ry)], -1)], -2)
        b = np.stack([np.stack([_dot(n, rxx), _dot(n, rxy)], -1), np.stack([_dot(n, rxy), _dot(n, ryy)], -1)], -2)
        return a, b, rx, ry

    a, b, _, _ = metric_and_curvature(e)
    abar, bbar, rbx, rby = metric_and_curvature(mesh.e_ref)
    a11 = np.linalg.norm(rbx, axis=-1)
    e1 = rbx / a11[..., None]
    a12 = _dot(rby, e1)
    e2 = rby - a12[..., None] * e1
    a22 = np.linalg.norm(e2, axis=-1)
    e2 /= a22[..., None]
    A_inv = np.zeros((*a11.shape, 2, 2))
    A_inv[..., 0, 0], A_inv[..., 0, 1], A_inv[..., 1, 1] = 1 / a11, -a12 / (a11 * a22), 1 / a22
    Q = np.stack([e1, e2], axis=-1)  # (..., 3, 2)
    to_global = Q @ np.swapaxes(A_inv, -1, -2)  # Q A^-T: T_global = (Q A^-T) T_cov (A^-1 Q^T)
    return {"membrane_strain": to_global @ ((a - abar) / 2) @ np.swapaxes(to_global, -1, -2),
            "curvature": to_global @ (b - bbar) @ np.swapaxes(to_global, -1, -2)}


def _green(mesh: SurfaceMesh, e: np.ndarray, points: np.ndarray) -> dict[str, np.ndarray]:
    firsts = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    G = np.stack([mesh.interpolate(e, points, m) for m in firsts], axis=-1)
    G0 = np.stack([mesh.interpolate(mesh.e_ref, points, m) for m in firsts], axis=-1)
    F = G @ np.linalg.inv(G0)
    return {"green_strain": (np.swapaxes(F, -1, -2) @ F - np.eye(3)) / 2}


def strains(mesh: SurfaceMesh, e: np.ndarray, points: np.ndarray) -> dict[str, np.ndarray]:
    """The variant's strains (module docstring) at parametric ``points`` (n, 3) of every element, by name:
    (n_el, n, 3, 3) each, global axes of the reference."""
    e = np.asarray(e, float)[: mesh.n_dof]
    if "r_z" in mesh.element.node_vectors:
        return _green(mesh, e, points)
    return _kirchhoff_love(mesh, e, points)


def nodal_strains(mesh: SurfaceMesh, e: np.ndarray) -> dict[str, np.ndarray]:
    """(n_nodes, 3, 3) per strain: the mid-surface values at the element corners, averaged over the elements
    that share each node."""
    count = np.zeros(mesh.n_nodes)
    np.add.at(count, mesh.connectivity, 1.0)
    out = {}
    for name, values in strains(mesh, e, CORNERS).items():
        total = np.zeros((mesh.n_nodes, 3, 3))
        np.add.at(total, mesh.connectivity, values)
        out[name] = total / count[:, None, None]
    return out


def vtu_arrays(model: Model, q: np.ndarray, v: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """(points, quads, point data) of a surface at ``q``: the nodes' positions, the elements' corner nodes
    (VTK_QUAD, counter-clockwise), and at the nodes the displacement, the velocity (given ``v``) and the strains
    (nodal_strains)."""
    mesh = model.mesh
    assert isinstance(mesh, SurfaceMesh)  # a surface scene's
    r = mesh.node_values(model.mesh_part(q))[:, 0]
    data = {"displacement": r - mesh.nodes[:, 0]}
    if v is not None:
        data["velocity"] = mesh.node_values(model.mesh_part(v))[:, 0]
    return r, mesh.connectivity, data | nodal_strains(mesh, q)


def surface_grid(mesh: SurfaceMesh, e: np.ndarray, per_element: int = PER_ELEMENT) -> np.ndarray:
    """(n_y k + 1, n_x k + 1, 3): the surface r at a k x k sub-grid of every element (k = ``per_element``),
    interpolated with the shape functions and laid out on the mesh's (u, v) grid."""
    k = per_element
    t = np.linspace(0.0, 1.0, k + 1)
    X, Y = np.meshgrid(t, t)  # [row a, column b] = (t_b, t_a)
    points = np.stack([X.ravel(), Y.ravel(), 0 * X.ravel()], axis=1)
    n_y, n_x = np.array(mesh.grid.shape) - 1
    r = mesh.interpolate(np.asarray(e, float)[: mesh.n_dof], points).reshape(n_y, n_x, k + 1, k + 1, 3)
    r = r.transpose(0, 2, 1, 3, 4)  # (n_y, k + 1, n_x, k + 1, 3)
    grid = np.empty((n_y * k + 1, n_x * k + 1, 3))
    grid[:-1, :-1] = r[:, :k, :, :k].reshape(n_y * k, n_x * k, 3)
    grid[:-1, -1] = r[:, :k, -1, k].reshape(n_y * k, 3)
    grid[-1, :-1] = r[-1, k, :, :k].reshape(n_x * k, 3)
    grid[-1, -1] = r[-1, k, -1, k]
    return grid


def _draw(ax: Any, mesh: SurfaceMesh, e: np.ndarray, base: np.ndarray) -> Any:
    """The surface at ``e`` coloured by its displacement from ``base`` (both the mesh's coordinates), and the
    element edges at ``base``, faint; returns the colour mapping."""
    from matplotlib import cm, colors

    grid, ref = surface_grid(mesh, e), surface_grid(mesh, base)
    size = np.linalg.norm(grid - ref, axis=-1)
    mapping = cm.ScalarMappable(colors.Normalize(0.0, max(float(size.max()), 1e-300)), "viridis")
    ax.plot_surface(*np.moveaxis(grid, -1, 0), facecolors=mapping.to_rgba(size), rstride=1, cstride=1,
                    linewidth=0, antialiased=False, shade=True)
    ax.plot_wireframe(*np.moveaxis(ref, -1, 0), rstride=PER_ELEMENT, cstride=PER_ELEMENT, color="0.55",
                      linewidth=0.5, alpha=0.5)  # the element edges: every PER_ELEMENT-th grid line
    extent = np.ptp(np.concatenate([grid.reshape(-1, 3), ref.reshape(-1, 3)]), axis=0)
    ax.set_box_aspect(np.maximum(extent, 1e-3 * extent.max()))  # true scale
    for axis, name, size in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", extent):
        axis.set_label_text(f"{name} [m]")
        if size < 0.05 * extent.max():  # too thin for readable ticks: the colours show the displacement
            axis.set_ticks([])
    return mapping


def plot_surface(model: Model, e: np.ndarray, path: Path, title: str) -> None:
    """shape.png of a surface: the deformed surface (true scale) coloured by |displacement|, and the reference
    mesh, faint."""
    assert isinstance(model.mesh, SurfaceMesh)  # a surface scene's
    plot_body(model, e, path, title, _draw)


def plot_surface_modes(model: Model, shapes: np.ndarray, frequencies: np.ndarray, e: np.ndarray, path: Path,
                       title: str, count: int = 6, labels: Sequence[str | None] | None = None) -> None:
    """modes.png of a surface: the first ``count`` mode shapes drawn on ``e``, each scaled so that its largest
    nodal displacement is 10 % of the surface's longer side (Model.length_scale), coloured by its size, titled
    as ancfgen.post.modes.mode_title says (with ``labels[j]``, optional)."""
    assert isinstance(model.mesh, SurfaceMesh)  # a surface scene's
    plot_body_modes(model, shapes, frequencies, e, path, title, _draw, count, labels)
