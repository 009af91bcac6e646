"""Prebuilt kernels built with -march=native for another processor are refused with the command that rebuilds
them (issue 14 item 7; ancfgen.kernels.buildflags), instead of stopping on an illegal instruction."""

from __future__ import annotations

import json

import pytest

import ancfgen.generated
from ancfgen.kernels import buildflags
from ancfgen.model import element
from ancfgen.model.element import ElementType


def _stamp(folder, cpu: str, flags=("-O3", "-march=native")) -> None:
    (folder / buildflags.STAMP).write_text(json.dumps({"flags": list(flags), "cpu": cpu}))


def test_two_cpu_identities(tmp_path, monkeypatch):
    """Built on CPU a: accepted on a, refused on b with the rebuild command; a portable build ("any") and a
    missing or unreadable stamp accepted everywhere."""
    monkeypatch.setattr(buildflags, "cpu_identity", lambda: "cpu-a")
    _stamp(tmp_path, "cpu-a")
    assert buildflags.prebuilt_problem(tmp_path) is None
    monkeypatch.setattr(buildflags, "cpu_identity", lambda: "cpu-b")
    why = buildflags.prebuilt_problem(tmp_path)
    assert why is not None and "another processor (CPU cpu-a, this one cpu-b)" in why
    assert "python -m pip install -e ." in why
    _stamp(tmp_path, "any", ("-O3",))
    assert buildflags.prebuilt_problem(tmp_path) is None
    (tmp_path / buildflags.STAMP).write_text("{not json")
    assert buildflags.prebuilt_problem(tmp_path) is None
    (tmp_path / buildflags.STAMP).unlink()
    assert buildflags.prebuilt_problem(tmp_path) is None


def test_the_stamp_names_this_cpu_under_march_native():
    assert buildflags.build_stamp(["-O3", "-march=native"])["cpu"] == buildflags.cpu_identity()
    assert buildflags.build_stamp(["-O3", "-march=x86-64-v3"])["cpu"] == "any"
    assert len(buildflags.cpu_identity()) == 16


def test_an_element_refuses_kernels_of_another_processor(monkeypatch, tmp_path):
    """ElementType checks the stamp next to ancfgen.generated before it loads a prebuilt binding."""
    folder = tmp_path / "generated"
    folder.mkdir()
    _stamp(folder, "cpu-a")
    monkeypatch.setattr(ancfgen.generated, "__file__", str(folder / "__init__.py"))
    monkeypatch.setattr(buildflags, "cpu_identity", lambda: "cpu-b")
    element._check_prebuilt.cache_clear()
    try:
        with pytest.raises(RuntimeError, match=r"built with -march=native on another processor"):
            ElementType("cable2d")
    finally:
        element._check_prebuilt.cache_clear()
