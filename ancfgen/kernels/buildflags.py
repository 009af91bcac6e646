"""The C compiler flags of every compiled kernel: the prebuilt ones (setup.py) and the on-demand ones
(ancfgen.kernels.cache). Plain standard library, so that setup.py can run this file before ancfgen is importable.

-O3 always, and -march=native by default: the kernels are built on the machine that runs them (editable or
local installs), and the FMA/AVX instructions make them 1.3-2x faster (ancfgen.bench.roofline: beam3243
force + tangent 23 instead of 41 us/el). ANCFGEN_MARCH sets another target (e.g. "x86-64-v3"); "none" or ""
leaves -march out (portable builds, e.g. wheels).

Code built with -march=native runs only on processors with the build machine's instruction set (elsewhere: an
illegal instruction, no message). setup.py writes ``generated/_built_for.txt`` (``build_stamp``: the flags
and, for -march=native, this CPU's identity) and rebuilds every extension when the stamp is of another
processor; ancfgen.model.element refuses prebuilt kernels whose stamp is not of this one
(``prebuilt_problem``), naming the command that rebuilds them. The on-demand kernels carry the resolved target
in their cache key (ancfgen.kernels.cache).
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
from collections.abc import Mapping
from pathlib import Path

STAMP = "_built_for.txt"  # in generated/ by the extensions: JSON, not committed, not named like a variant


def compile_flags(environ: Mapping[str, str] | None = None) -> list[str]:
    """The extra compile arguments, from ``environ`` (default ``os.environ``)."""
    environ = os.environ if environ is None else environ
    flags = ["-O3", "-std=c99", "-fno-math-errno"]
    march = environ.get("ANCFGEN_MARCH", "native")
    if march and march != "none":
        flags.append(f"-march={march}")
    return flags


def cpu_identity() -> str:
    """This processor's identity: a hash of /proc/cpuinfo's first "flags" line (Linux), else the platform's
    processor name."""
    try:
        with open("/proc/cpuinfo") as f:
            flags = next((line.split(":", 1)[1].strip() for line in f if line.startswith("flags")), "")
    except OSError:
        flags = ""
    text = flags or platform.processor() or platform.machine()
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def build_stamp(flags: list[str]) -> dict[str, object]:
    """What prebuilt code built with ``flags`` needs of the processor: its identity under -march=native, else
    "any" (a named or no target runs on every processor that has it)."""
    return {"flags": flags, "cpu": cpu_identity() if "-march=native" in flags else "any"}


def prebuilt_problem(folder: Path) -> str | None:
    """Why the prebuilt kernels in ``folder`` cannot run here (their stamp is of another processor), or None
    (the same processor, a portable build, or no stamp)."""
    try:
        stamp = json.loads((folder / STAMP).read_text())
    except (OSError, ValueError):
        return None
    cpu = stamp.get("cpu", "any")
    if cpu in ("any", cpu_identity()):
        return None
    return (f"the prebuilt kernels in {folder} were built with -march=native on another processor (CPU "
            f"{cpu}, this one {cpu_identity()}): they may stop on an illegal instruction here; rebuild them for "
            f"this one with `python -m pip install -e .`")
