"""The C compiler flags of every compiled kernel: the prebuilt ones (setup.py) and the on-demand ones
(ancfgen.kernels.cache). Plain standard library, so that setup.py can run this file before ancfgen is importable.

-O3 always, and -march=native by default: the kernels are built on the machine that runs them (editable or
local installs), and the FMA/AVX instructions make them 1.3-2x faster (ancfgen.bench.roofline: beam3243
force + tangent 23 instead of 41 us/el). ANCFGEN_MARCH sets another target (e.g. "x86-64-v3"); "none" or ""
leaves -march out (portable builds, e.g. wheels).
"""

from __future__ import annotations

import os
from collections.abc import Mapping


def compile_flags(environ: Mapping[str, str] | None = None) -> list[str]:
    """The extra compile arguments, from ``environ`` (default ``os.environ``)."""
    environ = os.environ if environ is None else environ
    flags = ["-O3", "-std=c99", "-fno-math-errno"]
    march = environ.get("ANCFGEN_MARCH", "native")
    if march and march != "none":
        flags.append(f"-march={march}")
    return flags
