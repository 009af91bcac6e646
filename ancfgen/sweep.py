"""Running many independent solves: untimed work in parallel, timing-grade work serially.

``Runner(scheduler)`` is the one entry point for sweeps (``ancfgen bench`` and parameter studies):

- ``map(fn, items)``: untimed work (references, error evaluations, a user's parameter study) -- spread over
  the workers;
- ``timed(fn, items)``: timing-grade runs -- one at a time, in the submitting order, with nothing else
  running, so that parallel work does not distort them.

``scheduler``: ``"serial"`` runs everything in this process (the default of this skeleton).
``fn`` must be a module-level function and ``items`` picklable, so that any scheduler can ship them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any, Self


class Runner:
    """A context manager that runs sweeps (see the module docstring)."""

    def __init__(self, scheduler: str = "serial"):
        if scheduler != "serial":
            raise ValueError(f"scheduler {scheduler!r}: only 'serial' is available")
        self.scheduler = scheduler

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list[Any]:
        """fn(item) for every item (untimed work; may run in parallel)."""
        return [fn(item) for item in items]

    def timed(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list[Any]:
        """fn(item) for every item, one at a time with nothing else running (timing-grade work)."""
        return [fn(item) for item in items]
