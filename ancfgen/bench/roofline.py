"""Kernel roofline: ns per element per call, floating-point work per call, achieved GFLOP/s against this core's
measured FMA peak.

Run: ``ancfgen bench roofline [--repeats 30] [--quick] [--no-doc]``; writes ``docs/benchmarks/roofline.md``
with the numbers of this run.

- Peak: a small C micro-benchmark compiled here with the kernels' compiler (gcc, -O3) runs 32 independent
  multiply-add chains (2 flops each): with baseline x86-64 flags (2-wide SSE2 mul + add, no FMA instruction)
  and with -march=native (the compiler packs the chains into AVX-512 or AVX2 FMAs, whatever
  the CPU has). Measured, not derived from flags and clock. (A scalar variant with -fno-tree-vectorize keeps
  the chains in memory and measures store forwarding, not the FPU, so it is not reported.)
- Kernels: every variant's default flavor, and the flavors of EXTRA_FLAVORS (the section law timoshenko of the
  continuum beams), with the quadrature-point kernels (the strategy whose operations the
  generated code counts; the St. Venant-Kirchhoff continuum variants default to pre-integrated tensors, with
  5-12x fewer flops per element: docs/benchmarks/strategies.md), the internal forces and forces + tangent of
  n_el elements per call
  (the installed kernels, compiled with setup.py's flags: -O3 -march=native unless ANCFGEN_MARCH says otherwise;
  the flags of this run are in the header);
  flops per element from the generated code's operation counts (point functions) plus the generic
  interpolation and contraction multiply-adds (generated/<variant>.json), as ``ancfgen.bench.timing`` counts them.
- Compile time: gcc -O3 -c of each generated/<variant>.c alone; generation time (SymPy derivation and
  rendering of every prebuilt option set; minutes in all, skipped by ``--quick``) from ``render_variant``.
"""

from __future__ import annotations

import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ancfgen.bench.common import DOCS, ROOT, finish, report_parser
from ancfgen.bench.timing import flops_per_element, kernel_calls, median_call
from ancfgen.kernels.buildflags import compile_flags
from ancfgen.kernels.variants import available_variants
from ancfgen.model.element import ElementType

OUTPUT = DOCS / "roofline.md"

FMA_SOURCE = r"""
#include <stdio.h>
#include <time.h>
#define CHAINS 32
int main(void) {
    double a[CHAINS], x = 1.0000001, y = 0.9999999;
    for (int k = 0; k < CHAINS; ++k) a[k] = k * 1e-3;
    long n = 200000000L / CHAINS;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < n; ++i)
        for (int k = 0; k < CHAINS; ++k) a[k] = a[k] * x + y;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = 0; for (int k = 0; k < CHAINS; ++k) s += a[k];
    double sec = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    printf("%.6f %.17g\n", 2.0 * n * CHAINS / sec / 1e9, s);
    return 0;
}
"""


def fma_peak(flags: list[str], repeats: int = 5) -> float:
    """GFLOP/s of independent FMA chains compiled with ``flags`` (median of ``repeats`` runs)."""
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = Path(tmp) / "fma.c", Path(tmp) / "fma"
        src.write_text(FMA_SOURCE)
        subprocess.run(["gcc", "-O3", "-ffp-contract=fast", *flags, str(src), "-o", str(exe)], check=True)
        return statistics.median(float(subprocess.run([str(exe)], capture_output=True, text=True,
                                                      check=True).stdout.split()[0]) for _ in range(repeats))


def compile_seconds(variant: str) -> float:
    """Wall seconds of gcc compiling generated/<variant>.c with the build flags."""
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run(["gcc", *compile_flags(), "-c", str(ROOT / "generated" / f"{variant}.c"),
                        "-I", str(ROOT / "generated"), "-I", str(ROOT / "ancfgen" / "kernels"),  # ancfgen_abi.h
                        "-o", str(Path(tmp) / "k.o")], check=True)
        return time.perf_counter() - t0


# flavors measured besides each variant's default: (variant, options, law)
EXTRA_FLAVORS: tuple[tuple[str, dict[str, str], str | None], ...] = (
    ("beam2d_full", {"hypothesis": "plane_stress"}, "timoshenko"), ("beam2d_linear", {"hypothesis": "plane_stress"},
                                                                     "timoshenko"),
    ("beam3243", {}, "timoshenko"), ("beam3333", {}, "timoshenko"))


def kernel_rows(repeats: int, n_el: int = 256) -> list[dict]:
    """Per variant's default flavor and per EXTRA_FLAVORS (quadrature kernels): ns per element of force and
    force + tangent, and their GFLOP/s from the generated flop counts."""
    rows = []
    flavors: list[tuple[str, dict[str, str], str | None]] = [(v, {}, None) for v in available_variants()]
    for extra in EXTRA_FLAVORS:
        flavors.insert(max(i for i, f in enumerate(flavors) if f[0] == extra[0]) + 1, extra)
    for variant, options, law in flavors:
        # the kernels whose flops the generated code counts
        el = ElementType(variant, options, strategy="quadrature", law=law)
        force, force_tangent = kernel_calls(el, n_el)
        t_force = median_call(force, repeats) / n_el
        t_tangent = median_call(force_tangent, repeats) / n_el
        rows.append({"variant": variant, "flavor": el.flavor.id, "ndof": el.n_dof, "default": law is None,
                     "force_ns": t_force * 1e9, "tangent_ns": t_tangent * 1e9,
                     "force_flop": flops_per_element(el, tangent=False),
                     "tangent_flop": flops_per_element(el, tangent=True)})
        print(f"  {variant} {el.flavor.id}: {t_tangent * 1e9:.0f} ns/el force+tangent", flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    """``ancfgen bench roofline``: writes docs/benchmarks/roofline.md."""
    parser = report_parser("kernel roofline", repeats=30)
    args = parser.parse_args(argv)
    baseline = fma_peak([])
    vector = fma_peak(["-march=native"])
    print(f"peak: baseline flags {baseline:.2f}, SIMD FMA {vector:.2f} GFLOP/s", flush=True)
    rows = kernel_rows(args.repeats)
    compiles = {v: compile_seconds(v) for v in dict.fromkeys(r["variant"] for r in rows)}
    generation = {}
    if not args.quick:
        from ancfgen.symbolic.emit import render_variant

        generation = {v: render_variant(v)[1] for v in compiles}
    stamp = "> written by `ancfgen bench roofline` (ancfgen/bench/roofline.py) from the run's numbers — do not edit"
    lines = ["# Kernel roofline", "", stamp, "", f"- machine: {platform.processor() or platform.machine()}, Python {platform.python_version()}",
             (f"- measured peak of one core: baseline flags (SSE2) {baseline:.2f} GFLOP/s, SIMD FMA "
              f"(-march=native) {vector:.2f} GFLOP/s"), f"- kernel build flags: {' '.join(compile_flags())}", "", (__doc__ or "").split("\n\n", 1)[1], "",
             "| variant | flavor | DOFs | force ns/el | force GFLOP/s | f+K ns/el | f+K flop/el | f+K GFLOP/s | "
             "% SSE2 peak | % SIMD peak | compile s |" + (" generation s |" if generation else ""),
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
             + (" ---: |" if generation else "")]
    for r in rows:  # compile and generation are of the variant's module: on its default flavor's row
        gf = r["force_flop"] / r["force_ns"]
        gk = r["tangent_flop"] / r["tangent_ns"]
        module = [f"{compiles[r['variant']]:.1f}"] + ([f"{generation[r['variant']]:.1f}"] if generation else [])
        lines.append(f"| {r['variant']} | {r['flavor']} | {r['ndof']} | {r['force_ns']:.0f} | {gf:.2f} | "
                     f"{r['tangent_ns']:.0f} | {r['tangent_flop']} | {gk:.2f} | {100 * gk / baseline:.0f} | "
                     f"{100 * gk / vector:.0f} | "
                     + " | ".join(module if r["default"] else ["(above)"] * len(module)) + " |")
    return finish("\n".join(lines) + "\n", OUTPUT, args.no_doc)


if __name__ == "__main__":
    sys.exit(main())
