"""Kernel timings: microseconds per element per call, for internal forces and for forces + tangent.

Prints medians over repeated calls (these machines are shared: look at ratios taken in one run), the
floating-point operations per element call (point-function op counts from the generated code plus the
generic interpolation and contraction multiply-adds), the achieved GFLOP/s, and the wall time of the
default scene. Run: python benchmarks/kernels.py [--repeats N]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from ancfgen.bench.common import ROOT
from ancfgen.bench.timing import flops_per_element, kernel_calls, median_call
from ancfgen.kernels.variants import available_variants, variant_info
from ancfgen.model.element import ElementType
from ancfgen.scene import Scene
from ancfgen.study.run import run_scene


def bench_kernels(repeats: int) -> None:
    print(f"{'variant':<12} {'flavor':<16} {'n_el':>6} {'force µs/el':>12} {'f+K µs/el':>10} "
          f"{'flop/el f+K':>11} {'GFLOP/s f+K':>11}")
    for variant in available_variants():
        for flavor in variant_info(variant).flavors:
            el = ElementType(variant, flavor.options, strategy="quadrature")  # the counted flops are its
            for n_el in (16, 256, 4096):
                force, force_tangent = kernel_calls(el, n_el)
                reps = max(5, repeats * 256 // n_el)
                tf = median_call(force, reps) / n_el * 1e6
                tk = median_call(force_tangent, reps) / n_el * 1e6
                fl = flops_per_element(el, tangent=True)
                print(f"{variant:<12} {flavor.id:<16} {n_el:>6} {tf:>12.3f} {tk:>10.3f} {fl:>11d} "
                      f"{fl / tk / 1e3:>11.2f}")


def bench_scene(repeats: int) -> None:
    scene = Scene.from_toml(ROOT / "scenes" / "cantilever.toml")
    times = []
    for _ in range(max(3, repeats // 20)):
        t0 = time.perf_counter()
        run_scene(scene, Path("/tmp/ancfgen-bench-results"), log=lambda *a, **k: None)
        times.append(time.perf_counter() - t0)
    print(f"\ndefault scene (scenes/cantilever.toml, incl. results and plot): median {statistics.median(times):.3f} s"
          f" over {len(times)} runs")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    bench_kernels(args.repeats)
    bench_scene(args.repeats)
