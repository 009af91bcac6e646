"""Command line: ``ancfgen run | sweep | generate | docs | bench``."""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import signal
import sys
import textwrap
import threading
import traceback
from collections.abc import Iterator
from pathlib import Path

EXIT_CODES = {  # the exit statuses of every command (README, `ancfgen --help`)
    0: "success: converged (run; sweep: every case), or up to date (generate/docs --check)",
    1: "did not converge (run: results.json status not_converged; sweep: a case), or stale (--check)",
    2: "bad input: the command line, the scene file (unreadable, not TOML, a key or value, the mesh too "
       "large for the memory) or the results folder (not writable); nothing is run",
    3: "failed: an error during the run (results.json status failed, with the reason)",
    130: "interrupted by Ctrl-C (results.json status interrupted, with the last time reached)",
    143: "terminated by SIGTERM (the same record as an interruption)",
}


class Terminated(KeyboardInterrupt):
    """SIGTERM during ``ancfgen run``: handled as an interruption (the record is written), exit status 143."""


def _terminate(signum: int, frame: object) -> None:
    raise Terminated("SIGTERM")


@contextlib.contextmanager
def _kernel_builds_shown() -> Iterator[None]:
    """Show the kernel cache's INFO records (a compile on demand, its progress) on stderr while a run lasts."""
    logger = logging.getLogger("ancfgen.kernels.cache")
    handler, level = logging.StreamHandler(sys.stderr), logger.level
    handler.setFormatter(logging.Formatter("ancfgen: %(message)s"))
    handler.setLevel(logging.INFO)
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)


def repository_root() -> Path:
    """The source tree that generated/ and docs/ belong to (editable install or current directory)."""
    here = Path(__file__).resolve().parent.parent
    for root in (here, Path.cwd()):
        if (root / "symbolic").is_dir() and (root / "generated").is_dir():
            return root
    raise SystemExit("ancfgen: run this from the ancfgen source tree (no symbolic/ and generated/ found)")


class _Log:
    """print, flushed; when stdout is a pipe that was closed (``ancfgen run ... | head``), the rest of the log
    goes nowhere and the run goes on to write its results."""

    def __init__(self) -> None:
        """Printing."""
        self.closed = False

    def __call__(self, *args, **kwargs) -> None:
        """One line of the log."""
        if self.closed:
            return
        try:
            print(*args, **kwargs, flush=True)
        except BrokenPipeError:  # the reader is gone: fd 1 to os.devnull (the exit's flush then succeeds)
            self.closed = True
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _run(args) -> int:
    """One scene (ancfgen.study.run.run_scene); the exit status of EXIT_CODES."""
    from ancfgen.scene import Scene, SceneError
    from ancfgen.study.run import OutputError, run_scene

    main_thread = threading.current_thread() is threading.main_thread()  # signal handlers live there only
    previous = signal.signal(signal.SIGTERM, _terminate) if main_thread else None
    try:
        scene = Scene.from_toml(args.scene)
        with _kernel_builds_shown():
            _, result, _ = run_scene(scene, args.out, log=_Log())
    except (SceneError, OutputError) as err:
        print(f"ancfgen: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as err:  # results.json says so; a dynamic run has written what it computed
        print(f"ancfgen: interrupted ({str(err) or 'Ctrl-C'})", file=sys.stderr)
        return 143 if isinstance(err, Terminated) else 130
    except Exception as err:  # noqa: BLE001 -- any error of the run: results.json status failed, exit 3
        traceback.print_exc()
        print(f"ancfgen: the run failed: {type(err).__name__}: {err}", file=sys.stderr)
        return 3
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)
    return 0 if result.converged else 1


def _sweep(args) -> int:
    """A parameter study (ancfgen.study.sweep.study); the default scheduler is a local Dask cluster when Dask is
    installed, else serial (with a note)."""
    from ancfgen.scene import SceneError
    from ancfgen.study.sweep import (
        SCALE_EXTRA,
        Runner,
        SchedulerError,
        SweepError,
        available,
        cases,
        parse_vary,
        study,
    )

    scheduler = args.scheduler
    if scheduler is None:
        scheduler = "local" if available() else "serial"
        if scheduler == "serial":
            print(f"ancfgen sweep: Dask is not installed, running the cases one by one here ({SCALE_EXTRA} "
                  "for a local cluster)", file=sys.stderr)
    try:
        vary = [parse_vary(v) for v in args.vary]
        out = Path(args.out or Path("results") / f"{Path(args.scene).stem}_sweep")
        todo = cases(args.scene, vary, out)  # an unknown key stops here, before a cluster starts
        with Runner(scheduler, workers=min(len(todo), os.cpu_count() or 1)) as runner:
            rows = study(todo, out, runner, log=lambda line: print(line, flush=True))
    except (SceneError, SweepError, SchedulerError) as err:
        print(f"ancfgen sweep: {err}", file=sys.stderr)
        return 2
    return 0 if all(r["converged"] for r in rows) else 1


def _generate(args) -> int:
    from ancfgen.symbolic.emit import generate

    root = repository_root()
    stale = generate(args.variants or None, root / "generated", check=args.check, jobs=args.jobs)
    if args.check and stale:
        print(f"ancfgen: {stale} generated file(s) are stale; run `ancfgen generate` and rebuild", file=sys.stderr)
        return 1
    if not args.check and stale:
        print("generated/ changed: rebuild the kernels with `pip install -e .`")
    return 0


def _docs(args) -> int:
    """docs/elements/<variant>.md from the derivations and (without variants) docs/scenes.md from the scene
    schema (ancfgen.scene.docs)."""
    from ancfgen.scene.docs import write_scenes_page
    from ancfgen.symbolic.docs import write_docs

    root = repository_root()
    stale = write_docs(args.variants or None, root / "docs" / "elements", check=args.check)
    if not args.variants:
        stale += write_scenes_page(root / "docs" / "scenes.md", check=args.check)
    if args.check and stale:
        print(f"ancfgen: {stale} docs page(s) are stale; run `ancfgen docs`", file=sys.stderr)
        return 1
    return 0


REPORTS = ("workprecision", "roofline", "hard_cases", "strategies", "specializations")  # ancfgen.bench.<name>


def _bench(args) -> int:
    """The reports of docs/benchmarks/ (``ancfgen.bench.<report>``, each ``main(argv) -> int``), one
    after the other, into the source tree the package is imported from."""
    import importlib

    from ancfgen.bench.common import DOCS

    unknown = set(args.reports) - set(REPORTS)
    if unknown:
        print(f"ancfgen bench: unknown report(s) {sorted(unknown)}; known: {', '.join(REPORTS)}", file=sys.stderr)
        return 2
    if not DOCS.is_dir():
        print(f"ancfgen bench: no {DOCS}: the reports write docs/benchmarks/ of the source tree; install it with "
              "`pip install -e .`", file=sys.stderr)
        return 2
    argv = ((["--repeats", str(args.repeats)] if args.repeats is not None else []) + (["--quick"] if args.quick else [])
            + (["--no-doc"] if args.no_doc else []) + ["--scheduler", args.scheduler])
    status = 0
    for name in args.reports or REPORTS:
        print(f"== ancfgen bench: {name}", flush=True)
        status = max(status, importlib.import_module(f"ancfgen.bench.{name}").main(argv))
    return status


def main(argv: list[str] | None = None) -> int:
    """``ancfgen run | sweep | generate | docs | bench``; the exit status."""
    from ancfgen import __version__

    epilog = "exit status:\n" + "\n".join(textwrap.fill(what, 100, initial_indent=f"  {code:>3}  ",
                                                        subsequent_indent=" " * 7) for code, what in EXIT_CODES.items())
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(prog="ancfgen", description=__doc__, formatter_class=raw, epilog=epilog)
    parser.add_argument("--version", action="version", version=f"ancfgen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run a scene file (static, dynamic or eigen) and write its results folder",
                       formatter_class=raw, epilog=epilog)
    p.add_argument("scene", help="scene file (TOML)")
    p.add_argument("--out", help="results folder, anywhere (default: the scene's [output] folder, inside the working "
                                 "directory, or results/<name>)")
    p.set_defaults(func=_run)
    p = sub.add_parser("sweep", help="a parameter study: run a scene for every combination of --vary values")
    p.add_argument("scene", help="scene file (TOML)")
    p.add_argument("--vary", action="append", required=True, metavar="KEY=V1,V2,...",
                   help="a dotted scene key and its values, e.g. mesh.elements=8,16,32 or load.0.value.1=-1e5,-2e5 "
                        "(repeat for a cartesian product)")
    p.add_argument("--scheduler", default=None,
                   help="local (default: a Dask cluster here, one worker process per core), serial, or a Dask "
                        "scheduler address")
    p.add_argument("--out", help="folder of the cases and the summary (default: results/<scene>_sweep)")
    p.set_defaults(func=_sweep)
    p = sub.add_parser("generate", help="derive and emit the kernels into generated/")
    p.add_argument("variants", nargs="*", help="variants (default: all)")
    p.add_argument("--check", action="store_true", help="exit 1 and show the diff if generated/ is stale")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="derivations in parallel processes (default: one per core)")
    p.set_defaults(func=_generate)
    p = sub.add_parser("docs", help="write docs/elements/<variant>.md from the derivations and docs/scenes.md "
                                    "from the scene schema")
    p.add_argument("variants", nargs="*", help="variants (default: all, and docs/scenes.md)")
    p.add_argument("--check", action="store_true", help="exit 1 if the committed pages are stale")
    p.set_defaults(func=_docs)
    p = sub.add_parser("bench", help="the benchmark reports of docs/benchmarks/ (work-precision against Exudyn, ...)")
    p.add_argument("reports", nargs="*", help=f"reports to run (default: all): {', '.join(REPORTS)}")
    p.add_argument("--repeats", type=int, default=None, help="timed repeats per point (default: each report's)")
    p.add_argument("--quick", action="store_true", help="fewer points (a smoke run, not for the report)")
    p.add_argument("--no-doc", action="store_true", help="print only; do not write docs/benchmarks/")
    p.add_argument("--scheduler", default="serial",
                   help="serial (default), local (Dask cluster here) or a Dask scheduler address")
    p.set_defaults(func=_bench)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
