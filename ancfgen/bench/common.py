"""What the reports of ``ancfgen bench`` share: where they write, their command-line flags, the machine they
ran on, and how a report ends."""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
from pathlib import Path

import numpy as np
import scipy

try:
    import exudyn as exu
    import exudyn.itemInterface as eii
except ImportError:  # the peer is optional (the `bench` extra): without it the ancfgen side still runs
    # with the extra installed, mypy types the names as modules (Exudyn ships no stubs, so their attributes are
    # unchecked); the reports test `exu is None` before they use it
    exu = eii = None  # type: ignore[assignment]
NEEDS_EXUDYN = 'this benchmark needs Exudyn 1.13: pip install -e ".[bench]"  (or pip install "exudyn==1.13.*")'

# The source tree the reports read scenes/ and generated/ from and write docs/benchmarks/ into: the checkout
# this package is imported from (an editable install, `pip install -e .`); a wheel has neither folder.
ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs" / "benchmarks"


def report_parser(description: str, repeats: int) -> argparse.ArgumentParser:
    """--repeats (timed repeats per point, medians), --quick (a smoke run), --no-doc (print only),
    --scheduler (ancfgen.study.sweep.Runner: serial, local, or a Dask scheduler address)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--repeats", type=int, default=repeats, help="timed repeats per point (medians)")
    parser.add_argument("--quick", action="store_true", help="fewer points (a smoke run, not for the report)")
    parser.add_argument("--no-doc", action="store_true", help="print only; do not write docs/benchmarks/")
    parser.add_argument("--scheduler", default="serial",
                        help="serial (default), local (a Dask cluster on this machine) or a scheduler address")
    return parser


def finish(text: str, output: Path, no_doc: bool) -> int:
    """Print the report and, unless ``no_doc``, write it to ``output``; the exit status of a report."""
    print(text)
    if not no_doc:
        output.write_text(text)
        print(f"wrote {output}")
    return 0


def machine() -> dict[str, str]:
    """CPU (and whether it has AVX-512), OS, Python, numpy, scipy, Exudyn, the commit of ROOT and the BLAS
    threading environment: the header of a timed report."""
    cpu, flags = "unknown", ""
    try:
        text = Path("/proc/cpuinfo").read_text()
        for line in text.splitlines():
            if line.startswith("model name") and cpu == "unknown":
                cpu = line.split(":", 1)[1].strip()
            if line.startswith("flags") and not flags:
                flags = line
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True, check=True).stdout.strip()
        commit += " (with uncommitted changes in the tree)" if dirty else ""
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    env = {k: os.environ.get(k, "unset") for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS",
                                                   "OMP_NUM_THREADS")}
    return {
        "CPU": f"{cpu}, {os.cpu_count()} logical CPUs, AVX-512 {'yes' if ' avx512f' in flags else 'no'}",
        "OS": platform.platform(),
        "Python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "exudyn": exu.__version__ if exu is not None else "not installed",
        "ancfgen commit": commit,
        "environment": ", ".join(f"{k}={v}" for k, v in env.items()),
    }
