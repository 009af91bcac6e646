"""Specialized kernels (ancfgen.kernels.specialize): what compiling exactly what a scene needs buys.

Run: ``ancfgen bench specializations [--repeats 30] [--quick] [--no-doc]``; writes
``docs/benchmarks/specializations.md`` with the numbers of this run.

- Kernels per variant (default flavor, 256 elements per call, random deformed state), ns per element for the
  internal forces and for forces + tangent: the prebuilt module of generated/ (every prebuilt flavor in one
  module, built by setup.py), the same option set compiled alone on demand ("one option set": what "plane
  stress only" means), and on-demand builds with the quadrature compiled in ("quadrature"), the section and
  material parameters folded in ("section": all but L), all parameters folded ("all"), and the quadrature
  with all parameters ("quadrature + all"). Every round calls every build once (interleaved, in a shuffled
  order); the table has the medians over the rounds and each build's time relative to the prebuilt one
  (< 1: faster). "prebuilt again" calls the prebuilt kernels a second time in each round: its ratio is the noise of the
  measurement. Every column but the last runs the quadrature strategy (the one specializations apply to);
  "default strategy" is the prebuilt element with its measured default (ancfgen.model.strategies: pre-integrated
  St. Venant-Kirchhoff tensors where they won), for comparison.
- Build time: deriving, rendering and compiling (Cython and C) each on-demand build into a fresh cache (wall
  time of the ElementType construction).
- Static solve: a cable2d cantilever of 64 elements under a tip load PL^2/EI = 3 (Newton with load steps,
  banded LU), the prebuilt element against "quadrature + all", interleaved, medians.
- Gravity is not an option: it is its own kernel, evaluated once when the loads are assembled, never in the
  per-iteration eval kernels, so there is nothing to drop from them.
"""

from __future__ import annotations

import importlib
import os
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Hashable, Mapping
from typing import TypedDict, TypeVar

import numpy as np

from ancfgen.bench.common import DOCS, finish, report_parser
from ancfgen.bench.timing import MATERIAL, SECTION, bench_mesh, flops_per_element, kernel_calls
from ancfgen.kernels.buildflags import compile_flags
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study import models

K = TypeVar("K", bound=Hashable)
OUTPUT = DOCS / "specializations.md"
VARIANTS = ("cable2d", "beam2d_full", "beam3243", "beam3333", "geb2d")
class _Fold(TypedDict):
    """ElementType.specialized's keyword arguments."""

    quadrature: bool
    fold: str


BUILDS: dict[str, _Fold | None] = {  # name -> ElementType.specialized arguments (None: the option set alone)
    "one option set": None,
    "quadrature": {"quadrature": True, "fold": "none"},
    "section": {"quadrature": False, "fold": "section"},
    "all": {"quadrature": False, "fold": "all"},
    "quadrature + all": {"quadrature": True, "fold": "all"},
}


def build(el: ElementType, name: str, row: np.ndarray) -> tuple[ElementType, float]:
    """The on-demand build ``name`` of ``el`` and the seconds it took."""
    t0 = time.perf_counter()
    spec = BUILDS[name]
    out = (ElementType(el.variant, el.options, jit=True, strategy="quadrature") if spec is None
           else el.specialized(row, **spec))
    return out, time.perf_counter() - t0


def interleaved(calls: Mapping[K, Callable[[], object]], repeats: int) -> dict[K, float]:
    """Median seconds per call of each function, every round calling each once in a shuffled order (after one
    warm-up each): no function always runs first, after the same neighbour."""
    for fn in calls.values():
        fn()
    samples: dict[K, list[float]] = {k: [] for k in calls}
    rng = np.random.default_rng(1)
    names = list(calls)
    for _ in range(repeats):
        for i in rng.permutation(len(names)):
            t0 = time.perf_counter()
            calls[names[i]]()
            samples[names[i]].append(time.perf_counter() - t0)
    return {k: statistics.median(v) for k, v in samples.items()}


def variant_rows(variant: str, repeats: int, n_el: int) -> dict:
    """The variant's report rows: build seconds and kernel medians of the prebuilt, default-strategy and
    specialized builds (BUILDS), timed interleaved."""
    general = ElementType(variant, strategy="quadrature")
    row = bench_mesh(general, n_el).params[0]
    default = ElementType(variant)  # the measured default strategy (ancfgen.model.strategies), for comparison
    elements, seconds = {"prebuilt": general, "prebuilt again": general, "default strategy": default}, {}
    for name in BUILDS:
        elements[name], seconds[name] = build(general, name, row)
        print(f"  {variant}: built {name} in {seconds[name]:.1f} s", flush=True)
    calls = {}
    for name, el in elements.items():
        force, tangent = kernel_calls(el, n_el)
        calls[name, "force"], calls[name, "tangent"] = force, tangent
    medians = interleaved(calls, repeats)
    return {"variant": variant, "flavor": general.flavor.id, "build_s": seconds, "strategy": default.strategy,
            "flop": flops_per_element(general, tangent=True),
            "ns": {k: v / n_el * 1e9 for k, v in medians.items()}}


def cantilever(el: ElementType, n_el: int = 64):
    """A closure solving the cable2d cantilever (tip load PL^2/EI = 3) from the reference state."""
    mesh, asm = models.cantilever(el, n_el, 2.0, MATERIAL, SECTION)  # the timing beam, clamped
    loads = LoadSet(mesh)
    loads.add_force(n_el, [0.0, -3.0 * MATERIAL.E * SECTION.inertia / 2.0**2])

    def solve():
        result = solve_static(asm, loads, StaticSettings(), length_scale=2.0)
        assert result.converged, result.message
        return mesh.node_values(result.e)[n_el, 0]
    return solve


def main(argv: list[str] | None = None) -> int:
    """``ancfgen bench specializations``: writes docs/benchmarks/specializations.md."""
    parser = report_parser("specialized kernels against the general ones", repeats=30)
    args = parser.parse_args(argv)
    variants = VARIANTS[:1] if args.quick else VARIANTS
    repeats = min(args.repeats, 5) if args.quick else args.repeats
    n_el = 256
    importlib.import_module("ancfgen.symbolic.emit")  # SymPy and the derivation, before the first build is timed
    with tempfile.TemporaryDirectory(prefix="ancfgen-specializations-") as cache:
        previous = os.environ.get("ANCFGEN_CACHE")
        os.environ["ANCFGEN_CACHE"] = cache  # a fresh cache: every on-demand build is timed
        try:
            rows = [variant_rows(v, repeats, n_el) for v in variants]
            general = ElementType("cable2d", strategy="quadrature")
            special = general.specialized(bench_mesh(general, 64).params[0], quadrature=True, fold="all")
            solves = {"prebuilt": cantilever(general), "quadrature + all": cantilever(special)}
            tips = {k: f() for k, f in solves.items()}
            static = interleaved(solves, max(3, repeats // 3))
        finally:
            if previous is None:
                del os.environ["ANCFGEN_CACHE"]
            else:
                os.environ["ANCFGEN_CACHE"] = previous
    names = ["prebuilt", "prebuilt again", *BUILDS, "default strategy"]
    stamp = ("> written by `ancfgen bench specializations` (ancfgen/bench/specializations.py) from the run's "
             "numbers — do not edit")
    lines = ["# Specialized kernels", "", stamp, "",
             (f"- machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, shared with other "
             f"jobs while this ran (look at the ratios, measured side by side), Python {platform.python_version()}"),
             (f"- kernel build flags: {' '.join(compile_flags())}; {n_el} elements per call; {repeats} interleaved "
             f"rounds{' (--quick)' if args.quick else ''}"), "", (__doc__ or "").split("\n\n", 1)[1], ""]
    for what, label in (("force", "forces"), ("tangent", "forces + tangent")):
        lines += [f"## {label}: ns/el (time / prebuilt)", "",
                  "| variant | flavor | " + " | ".join(names) + " |",
                  "| --- | --- |" + " ---: |" * len(names)]
        for r in rows:
            base = r["ns"]["prebuilt", what]
            cells = [f"{base:.0f}"] + [f"{r['ns'][n, what]:.0f} ({r['ns'][n, what] / base:.2f})" for n in names[1:]]
            cells[-1] += f" {r['strategy']}"
            lines.append(f"| {r['variant']} | {r['flavor']} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["## build time of each on-demand build (s)", "", "| variant | " + " | ".join(BUILDS) + " |",
              "| --- |" + " ---: |" * len(BUILDS)]
    lines += [f"| {r['variant']} | " + " | ".join(f"{r['build_s'][n]:.1f}" for n in BUILDS) + " |" for r in rows]
    ratio = static["quadrature + all"] / static["prebuilt"]
    diff = float(np.abs(tips["quadrature + all"] - tips["prebuilt"]).max())
    lines += ["", "## static solve: cable2d cantilever, 64 elements, PL^2/EI = 3", "",
              "| element | median s | time / prebuilt |", "| --- | ---: | ---: |",
              f"| prebuilt | {static['prebuilt']:.4f} | 1.00 |",
              f"| quadrature + all | {static['quadrature + all']:.4f} | {ratio:.2f} |", "",
              f"The two tips differ by {diff:.1e} (tip at {tips['prebuilt'].round(6).tolist()})."]
    return finish("\n".join(lines) + "\n", OUTPUT, args.no_doc)


if __name__ == "__main__":
    sys.exit(main())
