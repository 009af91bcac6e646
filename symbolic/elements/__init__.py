"""Element variants, one per module; each defines ``SPEC`` (an ElementSpec). The modules are the registry:
adding a variant is adding its file (and running ``ancfgen generate``); the runtime lists the variants that
generated/ holds (ancfgen.kernels.variants), the same set once generated/ is current (``generate --check``)."""

from __future__ import annotations

import importlib
import pkgutil

from ..spec import ElementSpec

VARIANTS = tuple(sorted(m.name for m in pkgutil.iter_modules(__path__)))


def get_spec(name: str) -> ElementSpec:
    """The SPEC of variant ``name``; KeyError naming the known ones."""
    if name not in VARIANTS:
        raise KeyError(f"unknown element variant {name!r}; known: {', '.join(VARIANTS)}")
    return importlib.import_module(f"{__name__}.{name}").SPEC
