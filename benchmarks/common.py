"""What every report of ``ancfgen bench`` shares: its command-line flags."""

from __future__ import annotations

import argparse


def report_parser(description: str, repeats: int) -> argparse.ArgumentParser:
    """--repeats (timed repeats per point, medians), --quick (a smoke run), --no-doc (print only),
    --scheduler (ancfgen.sweep.Runner: serial, local, or a Dask scheduler address)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--repeats", type=int, default=repeats, help="timed repeats per point (medians)")
    parser.add_argument("--quick", action="store_true", help="fewer points (a smoke run, not for the report)")
    parser.add_argument("--no-doc", action="store_true", help="print only; do not write docs/benchmarks/")
    parser.add_argument("--scheduler", default="serial",
                        help="serial (default), local (a Dask cluster on this machine) or a scheduler address")
    return parser
