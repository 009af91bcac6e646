"""Plots of a run: reference and deformed shapes (with the rigid bodies), drawn from the element's own
shape functions along the centre line (surfaces: ancfgen.post.surfaces)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ancfgen.model.surface import SurfaceMesh
from ancfgen.model.volume import VolumeMesh
from ancfgen.scene.build import Model


def centre_line(model: Model, e: np.ndarray, per_element: int = 12) -> np.ndarray:
    """Points of the centre line r(x, y=0), interpolated with the element's own shape functions."""
    el, mesh = model.element, model.mesh
    ndir = len(el.info.directions)
    xi = np.zeros((per_element + 1, ndir))
    xi[:, 0] = np.linspace(0, 1, per_element + 1)
    N = el.basis_derivatives(xi, (0,) * ndir)  # (n_pts, n_vectors)
    sizes = [el.params.index(s) for s in ("L", "H")[:ndir]]
    pts = []
    for k, dofs in enumerate(mesh.dofs):
        vec = e[dofs].reshape(el.n_vectors, el.n_components)[:, : el.dim]  # spatial components
        node_vectors = el.info.vector_orders()
        scale = np.array([np.prod([mesh.params[k, s] ** m for s, m in zip(sizes, mv)]) for mv in node_vectors])
        pts.append(N @ (scale[:, None] * vec))
    return np.concatenate([p if i == 0 else p[1:] for i, p in enumerate(pts)])


def spatial_axes(fig: Any, *where: int) -> Any:
    """A 3D subplot of ``fig`` (mpl_toolkits.mplot3d; ``where``: rows, columns, index)."""
    return fig.add_subplot(*(where or (1, 1, 1)), projection="3d")


def true_scale(ax: Any, *curves: np.ndarray) -> None:
    """Equal data units on the three axes of a 3D ``ax`` (limits and box aspect from the ranges of ``curves``),
    labelled in metres; an axis too thin for readable ticks (< 5 % of the largest range) keeps none."""
    points = np.concatenate(curves)
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = hi - lo
    pad = 1e-3 * max(float(extent.max()), 1e-300)
    for lim, a, b in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lo - pad, hi + pad):
        lim(a, b)
    ax.set_box_aspect(extent + 2 * pad)
    for axis, name, size in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", extent):
        axis.set_label_text(f"{name} [m]")
        if size < 0.05 * extent.max():
            axis.set_ticks([])


def plot_shapes(model: Model, e: np.ndarray, path: Path, title: str) -> None:
    """shape.png: the reference (dashed) and deformed centre lines with the nodes, and the bodies; on 3D axes at
    true scale for a spatial line mesh; of a surface, the 3D surface (ancfgen.post.surfaces.plot_surface); of a
    solid, its boundary (ancfgen.post.solids.plot_solid)."""
    if isinstance(model.mesh, SurfaceMesh):
        from ancfgen.post.surfaces import plot_surface

        plot_surface(model, e, path, title)
        return
    if isinstance(model.mesh, VolumeMesh):
        from ancfgen.post.solids import plot_solid

        plot_solid(model, e, path, title)
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref, cur = centre_line(model, model.mesh.e_ref), centre_line(model, e)
    nodes = model.mesh.node_values(model.mesh_part(e))[:, 0]
    if model.element.dim == 3:
        fig = plt.figure(figsize=(7, 6))
        ax = spatial_axes(fig)
        ax.plot(*ref.T, "--", color="0.6", label="reference")
        ax.plot(*cur.T, "-", color="C0", label="deformed")
        ax.plot(*nodes[:, :3].T, ".", color="C0", ms=4, label="nodes")
        true_scale(ax, ref, cur)
    else:
        fig, ax = plt.subplots(figsize=(7, 5))
        ax.plot(ref[:, 0], ref[:, 1], "--", color="0.6", label="reference")
        ax.plot(cur[:, 0], cur[:, 1], "-", color="C0", label="deformed")
        ax.plot(nodes[:, 0], nodes[:, 1], ".", color="C0", ms=4)
        draw_bodies(ax, model, e)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def draw_bodies(ax, model: Model, e: np.ndarray, initial: bool = True) -> None:
    """The rigid bodies as thick segments (or dots) at e, named, and (dashed, grey) where they start."""
    if initial:
        for _, pts in model.body_lines(model.e_ref):
            ax.plot(pts[:, 0], pts[:, 1], "--", marker="o" if len(pts) == 1 else None, color="0.6", lw=2)
    for name, pts in model.body_lines(e):
        ax.plot(pts[:, 0], pts[:, 1], "-", marker="o" if len(pts) == 1 else None, color="C3", lw=4,
                solid_capstyle="round")
        ax.annotate(name, pts.mean(axis=0), textcoords="offset points", xytext=(4, 4), fontsize=8, color="C3")


