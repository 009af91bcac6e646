"""The C compiler flags of every compiled kernel: the prebuilt ones (setup.py) and the on-demand ones
(ancfgen.jit). Plain standard library, so that setup.py can run this file before ancfgen is importable.

-O3 always; ANCFGEN_MARCH (e.g. "native") adds -march=... for a machine-specific build.
"""

from __future__ import annotations

import os
from collections.abc import Mapping


def compile_flags(environ: Mapping[str, str] | None = None) -> list[str]:
    """The extra compile arguments, from ``environ`` (default ``os.environ``)."""
    environ = os.environ if environ is None else environ
    flags = ["-O3", "-std=c99", "-fno-math-errno"]
    if environ.get("ANCFGEN_MARCH"):
        flags.append(f"-march={environ['ANCFGEN_MARCH']}")
    return flags
