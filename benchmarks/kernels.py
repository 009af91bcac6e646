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
from functools import partial
from pathlib import Path

import numpy as np

from ancfgen.kernels.variants import available_variants, variant_info
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.scene import Scene
from ancfgen.study.run import run_scene

ROOT = Path(__file__).resolve().parent.parent


MATERIAL = Material(2.1e11, 0.3, 7850.0)  # the timing beam: steel, 0.1 m square section, 2 m long
SECTION = Section("rectangle", 0.1, 0.1)


def bench_mesh(el: ElementType, n_el: int):
    """The timing beam along x with n_el elements."""
    return straight_line(el, [0.0] * el.dim, [2.0] + [0.0] * (el.dim - 1), n_el, MATERIAL, SECTION)


def kernel_calls(el: ElementType, n_el: int) -> tuple:
    """(force, force + tangent): calls of ``el`` on the timing beam of ``n_el`` elements at one random deformed
    state."""
    mesh = bench_mesh(el, n_el)
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    e = mesh.e_ref + 1e-3 * np.random.default_rng(0).standard_normal(mesh.n_dof)
    args = (asm.dofs, e, mesh.params, asm.pp, asm.rdofs, np.zeros(asm.n_free))
    return partial(el.evaluate, *args), partial(el.evaluate, *args, asm.kmap, np.zeros(asm.nnz))


def flops_per_element(el: ElementType, tangent: bool) -> int:
    total = 0
    for term, info in zip(el.terms, el.flavor.terms):
        per_point = info.flops_interp + info.flops_force
        per_point += info.ops_hess + info.flops_tangent if tangent else info.ops_grad
        total += per_point * len(term.weights)
    return total


def median_call(fn, repeats: int) -> float:
    fn()
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return statistics.median(samples)


def bench_kernels(repeats: int) -> None:
    print(f"{'variant':<12} {'flavor':<16} {'n_el':>6} {'force µs/el':>12} {'f+K µs/el':>10} "
          f"{'flop/el f+K':>11} {'GFLOP/s f+K':>11}")
    for variant in available_variants():
        for flavor in variant_info(variant).flavors:
            el = ElementType(variant, flavor.options, strategy="quadrature")  # the counted flops are its
            for n_el in (16, 256, 4096):
                m = straight_line(el, [0, 0], [2.0, 0], n_el, Material(2.1e11, 0.3, 7850),
                                  Section("rectangle", 0.1, 0.1))
                asm = Assembly(m, np.zeros(m.n_dof, bool))
                rng = np.random.default_rng(0)
                e = m.e_ref + 1e-3 * rng.standard_normal(m.n_dof)
                Q = np.zeros(asm.n_free)
                Kv = np.zeros(asm.nnz)

                args = (asm.dofs, e, m.params, asm.pp, asm.rdofs, Q)
                force = partial(el.evaluate, *args)
                force_tangent = partial(el.evaluate, *args, asm.kmap, Kv)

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
