"""Kernel strategies side by side (issue 5, item 4): quadrature-point kernels, pre-integrated St. Venant-Kirchhoff
tensors (preint) and beam2d_full's fully integrated closed form, per variant and flavor.

Run: ``ancfgen bench strategies [--repeats 30] [--quick] [--no-doc]``; writes
``docs/benchmarks/strategies.md`` and the measured defaults ``ancfgen/model/strategy_defaults.json`` (what
``ElementType(strategy=None)`` uses).

- Timing: ns per element of one kernel call over n_el = 256 elements of a straight cantilever mesh (random
  state around the reference), forces and forces + tangent; the strategies of one flavor are timed in
  interleaved rounds (round r times every strategy once), medians over the rounds.
- flop/el: quadrature from the generated code's operation counts plus the generic interpolation and
  contraction multiply-adds (as ``ancfgen.bench.timing``); preint from its loops (dP, S = D dP, Q, the
  contraction Z and the upper triangle of K; 2 flops per multiply-add); closed form from the CSE'd code's
  operation counts.
- Setup: seconds of Assembly(mesh) for the 256 elements (ElementType.setup inside; preint: the tensors, NumPy).
- Generation / compile: rendering (SymPy; for the closed form the exact integration, differentiation and CSE)
  and gcc of each strategy module, in a fresh kernel cache of this run.
- Default: per flavor, the strategy with the lowest force + tangent median (what Newton statics and implicit
  dynamics call), unless it is more than FORCE_SLACK = 10 % slower than quadrature for the forces alone
  (explicit use; the slack keeps a tie on a shared machine from flipping the choice); otherwise quadrature.
  Candidates are the strategies that run every mesh: quadrature and preint. The closed form is measured but
  never the default -- it refuses curved and distorted references, and a default must not.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import sys
import tempfile
import time

import numpy as np

from ancfgen.bench.common import DOCS, ROOT, report_parser
from ancfgen.bench.timing import bench_mesh, flops_per_element
from ancfgen.kernels.buildflags import compile_flags
from ancfgen.kernels.variants import variant_info
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.strategies import DEFAULTS_FILE, StrategyError

OUTPUT = DOCS / "strategies.md"
DEFAULTS = ROOT / "ancfgen" / "model" / DEFAULTS_FILE  # read by ancfgen.model.strategies.defaults()

CASES = [  # (variant, options, law)
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "full"}, "svk"),
    ("beam2d_full", {"hypothesis": "plane_strain", "poisson": "full"}, "svk"),
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "centerline"}, "svk"),
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "full"}, "diagonal"),
    ("beam2d_full", {"hypothesis": "plane_stress", "poisson": "full"}, "timoshenko"),
    ("beam2d_linear", {"hypothesis": "plane_stress"}, "svk"),
    ("beam2d_linear", {"hypothesis": "plane_strain"}, "svk"),
    ("beam2d_linear", {"hypothesis": "plane_stress"}, "timoshenko"),
    ("beam3243", {}, "svk"),
    ("beam3243", {}, "diagonal"),
    ("beam3243", {}, "timoshenko"),
    ("beam3333", {}, "svk"),
    ("beam3333", {}, "diagonal"),
    ("beam3333", {}, "timoshenko"),
]
QUICK = [CASES[0], ("beam3243", {}, "svk")]  # --quick: a planar and a spatial flavor


def preint_flops(el: ElementType, tangent: bool) -> int:
    """2 flops per multiply-add of the preint kernel's loops (templates/strategies.c.j2, part of kernels.c.j2)."""
    nv, D = el.n_vectors, el.n_components
    npair, ndof = nv * (nv + 1) // 2, nv * D
    force = npair * (6 * D + 1) + 2 * npair * npair + 3 * npair + 2 * ndof * nv + ndof
    if not tangent:
        return force
    return force + 2 * npair * nv * nv * D + (ndof * (ndof + 1) // 2) * (2 * nv + 3)


def _n_pack(variant: str) -> int:
    """Doubles per element of the preint tensors of the variant's first flavor."""
    preint = variant_info(variant).flavors[0].preint
    assert preint is not None, f"{variant} has no preint kernel"
    return preint.n_pack


def flops(el: ElementType, tangent: bool) -> int:
    """Flops per element of one force (or force + tangent) call of the element's strategy."""
    if el.strategy == "quadrature":
        return flops_per_element(el, tangent)
    if el.strategy == "preint":
        return preint_flops(el, tangent)
    assert el.strategy_path is not None  # the closed form is a cache entry
    meta = json.loads((el.strategy_path / f"{el.variant}.json").read_text())  # the closed-form cache entry's
    ops = next(f for f in meta["flavors"] if f["id"] == el.flavor.id)["closed_form_ops"]
    return ops["hess" if tangent else "grad"]


def strategies_of(variant: str, options: dict[str, str], law: str) -> list[str]:
    """The strategies an option set and law can take: quadrature, preint, and closed_form unless refused."""
    flavor = variant_info(variant).flavor(variant_info(variant).complete_options(options), law)
    cf = flavor is not None and flavor.closed_form_refused is None
    return ["quadrature", "preint"] + (["closed_form"] if cf else [])


def measure(variant: str, options: dict[str, str], law: str, repeats: int, n_el: int = 256) -> list[dict]:
    """One row per strategy: build seconds, ns per element of force and tangent, flops."""
    rows: list[dict] = []
    for strategy in strategies_of(variant, options, law):
        t0 = time.perf_counter()
        try:
            el = ElementType(variant, options, strategy=strategy, law=law)
        except StrategyError as err:
            print(f"  {variant} {strategy}: {err}", flush=True)
            continue
        made = time.perf_counter() - t0
        mesh = bench_mesh(el, n_el)
        free = np.zeros(mesh.n_dof, bool)
        t0 = time.perf_counter()
        asm = Assembly(mesh, free)
        setup = time.perf_counter() - t0
        lib = el.strategy_path
        seconds = json.loads((lib / "manifest.json").read_text())["seconds"] if lib else {}
        rows.append({"strategy": strategy, "el": el, "asm": asm, "mesh": mesh, "make": made, "setup": setup,
                     "generate": seconds.get("generate"), "compile": seconds.get("compile"),
                     "force": [], "tangent": [], "pp": sum(p[0].size for p in asm.pp)})
    e = rows[0]["mesh"].e_ref + 1e-3 * np.random.default_rng(0).standard_normal(rows[0]["mesh"].n_dof)
    for _ in range(repeats):  # interleaved rounds
        for r in rows:
            el, asm, mesh = r["el"], r["asm"], r["mesh"]
            Q, Kv = np.zeros(asm.n_free), np.zeros(asm.nnz)
            t0 = time.perf_counter()
            el.evaluate(asm.dofs, e, mesh.params, asm.pp, asm.rdofs, Q)
            t1 = time.perf_counter()
            el.evaluate(asm.dofs, e, mesh.params, asm.pp, asm.rdofs, Q, asm.kmap, Kv)
            t2 = time.perf_counter()
            r["force"].append((t1 - t0) / n_el * 1e9)
            r["tangent"].append((t2 - t1) / n_el * 1e9)
    for r in rows:
        r["force_ns"], r["tangent_ns"] = statistics.median(r["force"]), statistics.median(r["tangent"])
        r["force_flop"], r["tangent_flop"] = flops(r["el"], False), flops(r["el"], True)
        print(f"  {variant} {r['el'].flavor.id} {r['strategy']}: force {r['force_ns']:.0f}, "
              f"f+K {r['tangent_ns']:.0f} ns/el", flush=True)
    return rows


FORCE_SLACK = 1.10


DEFAULT_CANDIDATES = ("quadrature", "preint")  # the strategies that run every reference geometry


def choose(rows: list[dict]) -> str:
    """The default: the fastest tangent among DEFAULT_CANDIDATES whose force is within FORCE_SLACK of
    quadrature's, else quadrature."""
    quad = next(r for r in rows if r["strategy"] == "quadrature")
    best = min((r for r in rows if r["strategy"] in DEFAULT_CANDIDATES), key=lambda r: r["tangent_ns"])
    return best["strategy"] if best["force_ns"] <= FORCE_SLACK * quad["force_ns"] else "quadrature"


def main(argv: list[str] | None = None) -> int:
    """``ancfgen bench strategies``: writes docs/benchmarks/strategies.md and strategy_defaults.json."""
    parser = report_parser("kernel strategies", repeats=30)
    args = parser.parse_args(argv)
    cases = QUICK if args.quick else CASES
    before = os.environ.get("ANCFGEN_CACHE")
    with tempfile.TemporaryDirectory() as cache:
        os.environ["ANCFGEN_CACHE"] = cache  # a fresh cache: generation and compile times of this run
        try:
            results = [(variant, options, measure(variant, options, law, args.repeats)) for variant, options, law in cases]
        finally:
            if before is None:
                os.environ.pop("ANCFGEN_CACHE")
            else:
                os.environ["ANCFGEN_CACHE"] = before
    defaults: dict = {}
    stamp = ("> written by `ancfgen bench strategies` (ancfgen/bench/strategies.py) from the run's numbers "
             "— do not edit")
    lines = ["# Kernel strategies", "", stamp, "",
             (f"- machine: {platform.processor() or platform.machine()}, Python {platform.python_version()}, "
             f"{os.cpu_count()} cores shared with other work during the run (look at ratios within a flavor)"),
             f"- kernel build flags: {' '.join(compile_flags())}; {args.repeats} interleaved rounds", "",
             (__doc__ or "").split("\n\n", 1)[1], "",
             ("| variant | flavor | strategy | force ns/el | f+K ns/el | f+K vs quadrature | force flop/el | "
             "f+K flop/el | pp doubles/el | setup s (256 el) | generate s | compile s | default |"),
             "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
    for variant, options, rows in results:
        flavor = rows[0]["el"].flavor.id
        chosen = choose(rows)
        quad = rows[0]["tangent_ns"]
        defaults.setdefault(variant, {})[flavor] = {
            "strategy": chosen, "criterion": "lowest force + tangent median, forces alone at most 10 % slower than quadrature",
            "ns_per_el": {r["strategy"]: {"force": round(r["force_ns"], 1), "force_tangent": round(r["tangent_ns"], 1)}
                          for r in rows}}
        for r in rows:
            fmt = (lambda v: "-" if v is None else f"{v:.2f}")
            lines.append(f"| {variant} | {flavor} | {r['strategy']} | {r['force_ns']:.0f} | {r['tangent_ns']:.0f} | "
                         f"{r['tangent_ns'] / quad:.2f} | {r['force_flop']} | {r['tangent_flop']} | {r['pp']} | "
                         f"{r['setup']:.3f} | {fmt(r['generate'])} | {fmt(r['compile'])} | "
                         f"{'**yes**' if r['strategy'] == chosen else ''} |")
    lines += ["", "Chosen defaults (ratios to quadrature, force / force + tangent):", ""]
    for variant, options, rows in results:
        quad = rows[0]
        ratios = ", ".join(f"{r['strategy']} {r['force_ns'] / quad['force_ns']:.2f} / "
                           f"{r['tangent_ns'] / quad['tangent_ns']:.2f}" for r in rows[1:])
        lines.append(f"- {variant} {quad['el'].flavor.id}: **{choose(rows)}** ({ratios})")
    packs = {v: _n_pack(v) for v in ("beam2d_full", "beam3243", "beam3333")}
    lines += ["", (f"preint storage: D over vector pairs, packed, plus ebar: {packs['beam2d_full']} (beam2d_full), "
              f"{packs['beam3243']} (beam3243), {packs['beam3333']} (beam3333) doubles per element.")]
    text = "\n".join(lines) + "\n"
    print(text)
    if not args.no_doc and not args.quick:
        OUTPUT.write_text(text)
        DEFAULTS.write_text(json.dumps({"written_by": "ancfgen bench strategies (ancfgen/bench/strategies.py)",
                                        "n_el": 256, "repeats": args.repeats, "defaults": defaults},
                                       indent=1, sort_keys=True) + "\n")
        print(f"wrote {OUTPUT} and {DEFAULTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
