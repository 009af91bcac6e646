"""Solid results: the ParaView arrays of a volume mesh (VTK hexahedra) with the Green strain at the nodes, and
the 3D plots of its deformed boundary.

The cells are the elements with their nodes in VTK's order (symbolic/solids.py): VTK_HEXAHEDRON (12) of the eight
corners for brick8 and brick3843 (ParaView draws the ANCF brick trilinearly between its corners),
VTK_TRIQUADRATIC_HEXAHEDRON (29) of all 27 nodes for brick27. The Green strain E = (F^T F - I) / 2 with F =
[r_x r_y r_z] [rbar_x rbar_y rbar_z]^-1 is evaluated at each element's nodes and averaged over the elements that
share a node (the strain of a C0 solid jumps between elements).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ancfgen.model.volume import FACES, VolumeMesh
from ancfgen.post.body_plots import plot_body, plot_body_modes
from ancfgen.scene.build import Model

VTK_HEXAHEDRON, VTK_TRIQUADRATIC_HEXAHEDRON = 12, 29
PER_ELEMENT = 4  # the plots' sub-grid per element side


def green_strain(mesh: VolumeMesh, e: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n_el, n_points, 3, 3): E at the parametric ``points`` of every element."""
    grads = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    F_cur = np.stack([mesh.interpolate(e, points, m) for m in grads], axis=-1)
    F_ref = np.stack([mesh.interpolate(mesh.e_ref, points, m) for m in grads], axis=-1)
    F = F_cur @ np.linalg.inv(F_ref)
    return 0.5 * (np.swapaxes(F, -1, -2) @ F - np.eye(3))


def cells(mesh: VolumeMesh) -> tuple[np.ndarray, int]:
    """(connectivity, VTK cell type) of the elements (module docstring)."""
    if mesh.element.n_nodes == 27:
        return mesh.connectivity, VTK_TRIQUADRATIC_HEXAHEDRON
    return mesh.connectivity[:, :8], VTK_HEXAHEDRON


def vtu_arrays(model: Model, q: np.ndarray, v: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray, int, dict[str, np.ndarray]]:
    """(points, cells, cell type, point data) of a solid at ``q``: the nodes' positions, the elements (``cells``),
    and at the nodes the displacement, the velocity (given ``v``) and the Green strain."""
    mesh = model.mesh
    assert isinstance(mesh, VolumeMesh)  # a solid scene's
    e = model.mesh_part(q)
    r = mesh.node_values(e)[:, mesh.element.vector_index("r")]
    data = {"displacement": r - mesh.nodes[:, mesh.element.vector_index("r")]}
    if v is not None:
        data["velocity"] = mesh.node_values(model.mesh_part(v))[:, mesh.element.vector_index("r")]
    strain = green_strain(mesh, e, np.array(mesh.element.info.node_positions))
    total, count = np.zeros((mesh.n_nodes, 3, 3)), np.zeros(mesh.n_nodes)
    np.add.at(total, mesh.connectivity, strain)
    np.add.at(count, mesh.connectivity, 1.0)
    connectivity, kind = cells(mesh)
    return r, connectivity, kind, data | {"green_strain": total / count[:, None, None]}


def face_grid(mesh: VolumeMesh, e: np.ndarray, face: str, per_element: int = PER_ELEMENT) -> np.ndarray:
    """(n_b k + 1, n_a k + 1, 3): r on the face at a k x k sub-grid of each element face (k = ``per_element``),
    laid out along the face's two directions (a, b: the other axes in order x, y, z)."""
    axis, end = "xyz".index(face[0]), 1.0 if face[1] == "1" else 0.0
    a, b = (d for d in range(3) if d != axis)
    n = np.array(mesh.divisions)
    k = per_element
    t = np.linspace(0.0, 1.0, k + 1)
    A, B = np.meshgrid(t, t)  # [row (b), column (a)]
    points = np.zeros((A.size, 3))
    points[:, axis], points[:, a], points[:, b] = end, A.ravel(), B.ravel()
    index = np.arange(mesh.n_elements).reshape(n[2], n[1], n[0])  # [k, j, i]
    layer = np.take(index, -1 if end else 0, axis=2 - axis)  # the face's elements: the axes left, (b, a) order
    r = mesh.interpolate(e, points, elements=layer.ravel()).reshape(n[b], n[a], k + 1, k + 1, 3)
    r = r.transpose(0, 2, 1, 3, 4)  # (n_b, k + 1, n_a, k + 1, 3)
    grid = np.empty((n[b] * k + 1, n[a] * k + 1, 3))
    grid[:-1, :-1] = r[:, :k, :, :k].reshape(n[b] * k, n[a] * k, 3)
    grid[:-1, -1] = r[:, :k, -1, k].reshape(n[b] * k, 3)
    grid[-1, :-1] = r[-1, k, :, :k].reshape(n[a] * k, 3)
    grid[-1, -1] = r[-1, k, -1, k]
    return grid


def _draw(ax: Any, mesh: VolumeMesh, e: np.ndarray, base: np.ndarray) -> Any:
    """The six faces at ``e`` coloured by the displacement from ``base``, the element edges at ``base`` faint;
    returns the colour mapping."""
    from matplotlib import cm, colors

    grids = {f: (face_grid(mesh, e, f), face_grid(mesh, base, f)) for f in FACES}
    largest = max(float(np.linalg.norm(g - r, axis=-1).max()) for g, r in grids.values())
    mapping = cm.ScalarMappable(colors.Normalize(0.0, max(largest, 1e-300)), "viridis")
    for grid, ref in grids.values():
        size = np.linalg.norm(grid - ref, axis=-1)
        ax.plot_surface(*np.moveaxis(grid, -1, 0), facecolors=mapping.to_rgba(size), rstride=1, cstride=1,
                        linewidth=0, antialiased=False, shade=True)
        ax.plot_wireframe(*np.moveaxis(ref, -1, 0), rstride=PER_ELEMENT, cstride=PER_ELEMENT, color="0.55",
                          linewidth=0.4, alpha=0.4)
    points = np.concatenate([g.reshape(-1, 3) for pair in grids.values() for g in pair])
    extent = np.ptp(points, axis=0)
    ax.set_box_aspect(np.maximum(extent, 1e-3 * extent.max()))  # true scale
    for axis, name, size in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", extent):
        axis.set_label_text(f"{name} [m]")
        if size < 0.2 * extent.max():  # too thin for readable ticks: the colours show the displacement
            axis.set_ticks([])
    return mapping


def plot_solid(model: Model, e: np.ndarray, path: Path, title: str) -> None:
    """shape.png of a solid: the deformed boundary (true scale) coloured by |displacement|, the reference
    element edges faint."""
    assert isinstance(model.mesh, VolumeMesh)  # a solid scene's
    plot_body(model, e, path, title, _draw)


def plot_solid_modes(model: Model, shapes: np.ndarray, frequencies: np.ndarray, e: np.ndarray, path: Path,
                     title: str, count: int = 6, labels: Sequence[str | None] | None = None) -> None:
    """modes.png of a solid: the first ``count`` mode shapes drawn on ``e``, each scaled so that its largest
    nodal displacement is 10 % of the solid's longest side, titled by ancfgen.post.modes.mode_title."""
    assert isinstance(model.mesh, VolumeMesh)  # a solid scene's
    plot_body_modes(model, shapes, frequencies, e, path, title, _draw, count, labels)
