"""The memory of a model against Scene.memory, the estimate the scene check makes before anything is allocated.

For a few variants and mesh sizes, a fresh process builds the model of a scene (Model.from_scene) and
evaluates one tangent; its peak resident size (ru_maxrss) less that of the same process before the model
is the measured memory, printed next to the estimate and as bytes per tangent entry (n_el n_c²).
Run: python benchmarks/mesh_memory.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from pathlib import Path

SCENES = Path(__file__).resolve().parent.parent / "scenes"

CHILD = """
import json, resource, sys
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
data = json.loads(sys.argv[1])
scene = Scene.from_dict(data)
import numpy as np
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
model = Model.from_scene(scene)
model.assembly.internal(model.assembly.e_ref, tangent=True)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps({"measured": peak - base, "estimate": scene.memory(), "n_c": model.element.info.n_dof}))
"""


def measure(scene: str, elements: int | list[int]) -> dict:
    """The measured and the estimated bytes of one scene with ``elements``, in a fresh process."""
    data = tomllib.loads((SCENES / scene).read_text())
    data["mesh"]["elements"] = elements
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(data)], check=True, capture_output=True,
                         text=True)
    return json.loads(out.stdout)


def main() -> None:
    print(f"{'scene':<24} {'elements':>12} {'measured MB':>12} {'estimate MB':>12} {'B/entry':>8}")
    for scene, sizes in (("cantilever.toml", (20_000, 100_000, 400_000)),
                         ("cantilever_3d.toml", (5_000, 20_000)),
                         ("plate_navier.toml", ([100, 100], [200, 200]))):
        for n in sizes:
            m = measure(scene, n)
            count = n if isinstance(n, int) else n[0] * n[1]
            print(f"{scene:<24} {n!s:>12} {m['measured'] / 1e6:12.1f} {m['estimate'] / 1e6:12.1f} "
                  f"{m['measured'] / (count * m['n_c'] ** 2):8.1f}", flush=True)


if __name__ == "__main__":
    main()
