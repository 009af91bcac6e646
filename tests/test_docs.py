"""The element pages in docs/elements/ are generated from the derivation and must stay current."""

import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest
import sympy as sp

from ancfgen.symbolic.docs import render_docs, write_docs
from ancfgen.symbolic.elements import VARIANTS

DOCS = Path(__file__).resolve().parents[1] / "docs" / "elements"


@cache
def page(name: str) -> str:
    return render_docs(name)


@pytest.mark.parametrize("name", VARIANTS)
def test_committed_page_is_current(name):
    path = DOCS / f"{name}.md"
    assert path.exists(), f"{path} is missing; run `ancfgen docs`"
    assert path.read_text() == page(name), f"{path} is out of date with the derivation; run `ancfgen docs`"


def test_render_is_deterministic_across_processes():
    code = ("import sys\nfrom ancfgen.symbolic.docs import render_docs\n"
            "sys.stdout.write(render_docs('cable2d'))")
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout == page("cable2d")


def _hermite():
    """Cubic Hermite shape functions of the cable, built here independently of derive.py."""
    x, L = sp.Symbol("x", real=True), sp.Symbol("L", positive=True)
    xi = x / L
    return x, L, [1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
                  L * (xi**3 - xi**2)]


def test_cable_page_shows_hermite_shape_functions():
    x, L, H = _hermite()
    text = page("cable2d")
    assert sp.expand(H[0]) == 1 - 3 * x**2 / L**2 + 2 * x**3 / L**3
    for a, h in enumerate(H):
        assert f"S_{{{a + 1}}}(x) &= {sp.latex(sp.expand(h))}" in text


def test_cable_page_shows_consistent_mass_matrix():
    x, L, H = _hermite()
    rhoA = sp.Symbol(r"\rho A", positive=True)
    M = sp.Matrix(4, 4, lambda a, b: rhoA * sp.integrate(H[a] * H[b], (x, 0, L)))
    scale = rhoA * L / 420
    inner = (M / scale).applyfunc(sp.simplify)
    assert inner[0, 0] == 156 and inner[0, 1] == 22 * L
    assert f"M_{{s}} &= {sp.latex(scale)} {sp.latex(inner)}" in page("cable2d")


def test_write_docs_check_detects_stale_page(tmp_path):
    logged = []
    assert write_docs(["cable2d"], tmp_path, log=logged.append) == 1
    assert write_docs(["cable2d"], tmp_path, check=True, log=logged.append) == 0
    path = tmp_path / "cable2d.md"
    path.write_text(path.read_text().replace("156", "157", 1))
    assert write_docs(["cable2d"], tmp_path, check=True, log=logged.append) == 1
    assert any("-M_{s}" in entry and "157" in entry for entry in logged)
    assert "157" in path.read_text()  # check mode does not write


SCREEN = 600  # characters of LaTeX source in one line: the 2 x 2 matrix F = [r_x r_y] J^-1 of beam2d_full


@pytest.mark.parametrize("name", VARIANTS)
def test_no_rendered_expression_is_wider_than_a_screen(name):
    """A continuum energy is shown as its law applied to its strain measures, each defined once: no line of a
    page (a math line is one expression) is longer than SCREEN characters (beam3243's density was 39,383)."""
    widest = max(page(name).splitlines(), key=len)
    assert len(widest) <= SCREEN, f"{name}: a line of {len(widest)} characters: {widest[:120]}..."


def test_a_spatial_continuum_page_defines_each_law_once_and_uses_it_per_flavor():
    """beam3243: each law's Psi(E) is written out exactly once; each flavor's density is that law applied to E."""
    text = page("beam3243")
    for law in ("svk", "diagonal"):
        assert text.count(rf"\Psi_{{\mathrm{{{law}}}}} = ") == 1
        assert text.count(rf"\psi_{{\mathrm{{continuum}}}} = \Psi_{{\mathrm{{{law}}}}}(\mathbf{{E}}) \det \bar{{J}}") == 1


def test_a_planar_page_shows_each_law_under_each_hypothesis():
    text = page("beam2d_full")
    for law in ("svk", "diagonal"):
        for hypothesis in ("stress", "strain"):
            assert text.count(rf"\Psi^{{\mathrm{{plane\ {hypothesis}}}}}_{{\mathrm{{{law}}}}} &= ") == 1
