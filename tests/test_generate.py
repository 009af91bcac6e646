"""Generation is deterministic, generated/ is current, and the --check path catches a stale file."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ancfgen.cli import main
from ancfgen.symbolic.elements import VARIANTS
from ancfgen.symbolic.emit import generate, render_constraints, render_loads, render_sections, render_variant

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"


@pytest.mark.parametrize("variant", VARIANTS)
def test_rendering_is_deterministic_and_committed(variant):
    """Rendered in this process, equal to what another process committed: deterministic and current.
    (Generation times are reported by `ancfgen generate` and the bench, not asserted here.)"""
    first, _ = render_variant(variant)
    for name, text in first.items():
        assert (GENERATED / name).read_text() == text, f"generated/{name} is stale: run `ancfgen generate`"
        if not name.endswith(".json"):
            assert "do not edit" in text.splitlines()[1] + text.splitlines()[2]


def test_loads_sections_and_constraint_modules_are_current():
    for name, text in (render_loads() | render_sections() | render_constraints()).items():
        assert (GENERATED / name).read_text() == text, f"generated/{name} is stale: run `ancfgen generate`"


def test_check_fails_on_a_stale_file_and_generate_repairs_it(tmp_path, capsys):
    out = tmp_path / "generated"
    shutil.copytree(GENERATED, out, ignore=shutil.ignore_patterns("*.so", "__pycache__", "*_binding.c"))
    assert generate(["cable2d"], out, check=True, log=lambda *a: None) == 0
    stale = out / "cable2d.c"
    stale.write_text(stale.read_text().replace("#define NV 4", "#define NV 5"))
    messages = []
    assert generate(["cable2d"], out, check=True, log=messages.append) == 1
    assert any("-#define NV 5" in m and "+#define NV 4" in m for m in messages)
    assert generate(["cable2d"], out, log=lambda *a: None) == 1
    assert generate(["cable2d"], out, check=True, log=lambda *a: None) == 0


def test_cli_generate_check_passes_on_the_committed_tree():
    """The CLI path, on one variant (every variant is compared above)."""
    assert main(["generate", "--check", "cable2d"]) == 0


def test_parallel_generation_checks_the_same_files(tmp_path):
    """jobs > 1 derives in worker processes: the files equal the committed ones, and a stale one is caught."""
    out = tmp_path / "generated"
    shutil.copytree(GENERATED, out, ignore=shutil.ignore_patterns("*.so", "__pycache__", "*_binding.c"))
    (out / "geb2d.json").write_text("{}\n")
    messages = []
    assert generate(["cable2d", "geb2d"], out, check=True, log=messages.append, jobs=2) == 1
    assert [m.split(":")[0] for m in messages if "derived and rendered" in m] == ["cable2d", "geb2d"]
    assert any("committed/geb2d.json" in m for m in messages)
