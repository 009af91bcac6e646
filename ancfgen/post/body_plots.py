"""The 3D plots of a body -- a surface or a solid, drawn by ancfgen.post.surfaces or .solids -- at true scale and
coloured by its displacement: its shape after a run, and its mode shapes."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ancfgen.scene.build import Model

Draw = Callable[[Any, Any, np.ndarray, np.ndarray], Any]  # (ax, mesh, e, base) -> the colour mapping it used


def plot_body(model: Model, e: np.ndarray, path: Path, title: str, draw: Draw) -> None:
    """shape.png of a surface or a solid: ``draw`` (ancfgen.post.surfaces, .solids) the body at ``e`` on 3D axes
    at true scale, coloured by |displacement| from the reference, with its colour bar."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    mapping = draw(ax, model.mesh, model.mesh_part(e), model.mesh.e_ref)
    fig.colorbar(mapping, ax=ax, shrink=0.6, label="|displacement| [m]")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_body_modes(model: Model, shapes: np.ndarray, frequencies: np.ndarray, e: np.ndarray, path: Path,
                    title: str, draw: Draw, count: int = 6, labels: Sequence[str | None] | None = None) -> None:
    """modes.png of a surface or a solid: the first ``count`` mode shapes drawn on ``e`` by ``draw``, each scaled
    so that its largest nodal displacement is 10 % of Model.length_scale, titled as ancfgen.post.modes.mode_title
    says (with ``labels[j]``, optional)."""
    import matplotlib

    from ancfgen.post.modes import mode_title

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mesh = model.mesh
    count = min(count, len(frequencies))
    cols = min(count, 3)
    rows = -(-count // cols)
    fig = plt.figure(figsize=(4.5 * cols, 4.0 * rows))
    base = model.mesh_part(e)
    position = mesh.element.vector_index("r")
    for j in range(count):
        phi = shapes[j][: mesh.n_dof]
        size = np.abs(mesh.node_values(phi)[:, position]).max()
        ax = fig.add_subplot(rows, cols, j + 1, projection="3d")
        draw(ax, mesh, base + (0.1 * model.length_scale / size) * phi if size > 0 else base, base)
        ax.set_title(mode_title(j, frequencies[j], labels[j] if labels is not None else None), fontsize=10)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
