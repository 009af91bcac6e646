"""Element variants, one per module; each defines ``SPEC`` (an ElementSpec)."""

from __future__ import annotations

import importlib

from ..spec import ElementSpec

VARIANTS = ("cable2d", "cable2d_shear", "beam2d_full", "beam2d_linear", "beam2d_svq", "cable3d", "beam3243", "geb2d", "geb2d_quadratic", "beam3333")


def get_spec(name: str) -> ElementSpec:
    if name not in VARIANTS:
        raise KeyError(f"unknown element variant {name!r}; known: {', '.join(VARIANTS)}")
    return importlib.import_module(f"{__name__}.{name}").SPEC
