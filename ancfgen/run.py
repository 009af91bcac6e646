"""Scene -> model (element, mesh, constraints, loads) -> static solution -> results folder.

Results folder: ``results.json`` (scene echo, sensors, final nodal coordinates, solver statistics; schema in
docs/scenes.md) and ``shape.png`` (reference and deformed centre lines).
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .assembly import Assembly
from .element import ElementType
from .loads import LoadSet
from .mesh import Mesh, circular_arc, straight_line
from .scene import Arc, Force, Gravity, Moment, Scene
from .static import StaticResult, solve_static


@dataclass
class Model:
    scene: Scene
    element: ElementType
    mesh: Mesh
    assembly: Assembly
    loads: LoadSet

    @classmethod
    def from_scene(cls, scene: Scene) -> Model:
        ch = scene.element
        element = ElementType(ch.variant, ch.options, ch.quadrature)
        g = scene.geometry
        if isinstance(g, Arc):
            mesh = circular_arc(element, g.center, g.radius, math.radians(g.start_angle),
                                math.radians(g.end_angle), scene.elements, scene.material, scene.section)
        else:
            mesh = straight_line(element, g.start, g.end, scene.elements, scene.material, scene.section)
        fixed = np.zeros(mesh.n_dof, bool)
        for fx in scene.fixes:
            node = scene.node_index(fx.node)
            for c in fx.coordinates:
                name, _, comp = c.partition(".")
                comps = range(element.dim) if not comp else ["xyz".index(comp)]
                for i in comps:
                    fixed[mesh.dof(node, name, i)] = True
        loads = LoadSet(mesh)
        for ld in scene.loads:
            if isinstance(ld, Force):
                loads.add_force(scene.node_index(ld.node), ld.value, ld.vector)
            elif isinstance(ld, Moment):
                loads.add_moment(scene.node_index(ld.node), ld.value, ld.vector)
            elif isinstance(ld, Gravity):
                loads.add_gravity(ld.g)
        return cls(scene, element, mesh, Assembly(mesh, fixed), loads)

    def sensors(self, e: np.ndarray) -> dict[str, dict]:
        out = {}
        nodes, ref = self.mesh.node_values(e), self.mesh.nodes
        for sn in self.scene.sensors:
            k, v = self.scene.node_index(sn.node), self.element.vector_index(sn.vector)
            out[sn.name] = {"node": k, "vector": sn.vector, "value": nodes[k, v].tolist(),
                            "displacement": (nodes[k, v] - ref[k, v]).tolist()}
        return out

    def solve(self, progress=None) -> StaticResult:
        return solve_static(self.assembly, self.loads, self.scene.solver, length_scale=self.scene.geometry.length,
                            progress=progress)


def centre_line(model: Model, e: np.ndarray, per_element: int = 12) -> np.ndarray:
    """Points of the centre line r(x, y=0), interpolated with the element's own shape functions."""
    el, mesh = model.element, model.mesh
    ndir = len(el.meta["directions"])
    xi = np.zeros((per_element + 1, ndir))
    xi[:, 0] = np.linspace(0, 1, per_element + 1)
    N = el.basis_derivatives(xi, (0,) * ndir)  # (n_pts, n_vectors)
    sizes = [el.params.index(s) for s in ("L", "H")[:ndir]]
    pts = []
    for k, dofs in enumerate(mesh.dofs):
        vec = e[dofs].reshape(el.n_vectors, el.dim)
        node_vectors = [el.meta["node_vectors"][a % len(el.node_vectors)][1] for a in range(el.n_vectors)]
        scale = np.array([np.prod([mesh.params[k, s] ** m for s, m in zip(sizes, mv)]) for mv in node_vectors])
        pts.append(N @ (scale[:, None] * vec))
    return np.concatenate([p if i == 0 else p[1:] for i, p in enumerate(pts)])


def plot_shapes(model: Model, e: np.ndarray, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ref, cur = centre_line(model, model.mesh.e_ref), centre_line(model, e)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(ref[:, 0], ref[:, 1], "--", color="0.6", label="reference")
    ax.plot(cur[:, 0], cur[:, 1], "-", color="C0", label="deformed")
    nodes = model.mesh.node_values(e)[:, 0]
    ax.plot(nodes[:, 0], nodes[:, 1], ".", color="C0", ms=4)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_scene(scene: Scene, out_dir: Path | None = None, log=print) -> tuple[Model, StaticResult, Path]:
    """Solve a scene and write its results folder; returns the model, the result and the folder."""
    t0 = time.perf_counter()
    model = Model.from_scene(scene)
    setup = time.perf_counter() - t0

    def progress(lam: float) -> None:
        log(f"\r  load factor {lam:6.3f} [{'#' * int(30 * lam):<30}]", end="")

    result = model.solve(progress=progress if sys.stdout.isatty() else None)
    if sys.stdout.isatty():
        log("")
    out_dir = Path(out_dir or scene.output.folder or Path("results") / scene.name)
    out_dir.mkdir(parents=True, exist_ok=True)
    sensors = model.sensors(result.e)
    data = {
        "scene": scene.name,
        "source": scene.source,
        "element": {"variant": model.element.variant, "options": model.element.options,
                    "quadrature": {t.name: len(t.weights) for t in model.element.terms}},
        "elements": model.mesh.n_elements,
        "dofs": {"total": model.mesh.n_dof, "free": model.assembly.n_free},
        "solver": result.statistics() | {"setup_seconds": setup},
        "strain_energy": model.assembly.strain_energy(result.e),
        "sensors": sensors,
        "coordinates": {"layout": "(node, nodal vector, component)", "node_vectors": model.element.node_vectors,
                        "values": model.mesh.node_values(result.e).tolist()},
    }
    (out_dir / "results.json").write_text(json.dumps(data, indent=1) + "\n")
    if scene.output.plot:
        plot_shapes(model, result.e, out_dir / "shape.png",
                    f"{scene.name}: {model.element.variant}, {model.mesh.n_elements} elements, "
                    f"load factor {result.load_factor:.3g}")
    log(f"{scene.name}: {model.element.variant} x {model.mesh.n_elements}, {model.assembly.n_free} free DOFs: "
        f"{result.message} in {result.seconds:.3f} s")
    for name, s in sensors.items():
        log(f"  {name}: {s['vector']}(node {s['node']}) = {np.array2string(np.array(s['value']), precision=9)}"
            f"  displacement {np.array2string(np.array(s['displacement']), precision=9)}")
    log(f"  results in {out_dir}/")
    return model, result, out_dir
