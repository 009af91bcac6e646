"""docs/scenes.md is generated from the scene schema (ancfgen.scene.schema, ancfgen.scene.joints) and must stay
current; it lists every key and every variant; the reader's messages come from the same declarations."""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from pathlib import Path

import pytest

from ancfgen.kernels.variants import available_variants, variant_info
from ancfgen.scene import Scene, SceneError
from ancfgen.scene.docs import render_scenes_page, write_scenes_page
from ancfgen.scene.joints import PROFILES, Joint, kinds
from ancfgen.scene.keys import Choice, Table
from ancfgen.scene.schema import MATERIAL, SCHEMA, SOLVER

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "scenes.md"
CANTILEVER = tomllib.loads((ROOT / "scenes" / "cantilever.toml").read_text())


def _tables() -> list[Table]:
    out = []
    for part in SCHEMA:
        out += list(part.forms.values()) if isinstance(part, Choice) else list(part) if isinstance(part, tuple) \
            else [part]
    out += [f for cls in kinds().values() for f in cls.forms] + list(PROFILES.forms.values())
    return out


def test_committed_page_is_current():
    assert PAGE.read_text() == render_scenes_page(), "docs/scenes.md is stale; run `ancfgen docs`"


def test_every_key_and_every_variant_is_on_the_page():
    text = render_scenes_page()
    for table in _tables():
        assert table.when in text and table.meaning[1:] in text, table  # (the first letter capitalized)
        for key in table.keys:
            assert f"| `{key.name}` |" in text and key.meaning in text.replace("\\|", "|"), (table.when, key.name)
    for name in available_variants():
        info = variant_info(name)
        assert f"[`{name}`](elements/{name}.md) | {info.title} |" in text
        for option, values in info.options.items():
            assert f"`{option}`: " + ", ".join(f"`{v}`" for v in values) in text  # the default first
        assert ", ".join(info.vector_names) in text and ", ".join(info.components) in text


def test_solver_rows_come_from_the_settings_dataclasses():
    """Every field of StaticSettings / DynamicAnalysis is a key of its form, with the field's default."""
    from ancfgen.scene.schema import DynamicAnalysis
    from ancfgen.solvers.static import StaticSettings

    for cls, form in ((StaticSettings, "static"), (DynamicAnalysis, "dynamic")):
        keys = {k.name: k for k in SOLVER.forms[form].keys}
        for f in dataclasses.fields(cls):
            assert f.name in keys, (form, f.name)
            if f.default is not dataclasses.MISSING:
                assert keys[f.name].default == f.default, (form, f.name)


def test_check_mode_detects_a_stale_page(tmp_path):
    path, logged = tmp_path / "scenes.md", []
    assert write_scenes_page(path, log=logged.append) == 1
    assert write_scenes_page(path, check=True, log=logged.append) == 0
    path.write_text(path.read_text().replace("Young's modulus", "Young modulus"))
    assert write_scenes_page(path, check=True, log=logged.append) == 1
    assert any("-| `E` |" in entry and "Young modulus" in entry for entry in logged)
    assert "Young modulus" in path.read_text()  # check mode does not write


def test_the_cli_checks_the_scene_page(monkeypatch, tmp_path, capsys):
    """`ancfgen docs --check` covers docs/scenes.md (the element pages are checked by tests/test_docs.py)."""
    from ancfgen import cli

    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "scenes.md").write_text("stale\n")
    monkeypatch.setattr(cli, "repository_root", lambda: tmp_path)
    monkeypatch.setattr("ancfgen.symbolic.docs.write_docs", lambda *a, **k: 0)
    assert cli.main(["docs", "--check"]) == 1
    assert "stale" in capsys.readouterr().err
    assert cli.main(["docs"]) == 0 and (tmp_path / "docs" / "scenes.md").read_text() == render_scenes_page()


def test_a_range_in_the_table_is_the_check_and_the_message(monkeypatch):
    """The reader checks what the table declares: tightening E's range in the table changes the check and its
    message, with no other edit."""
    from ancfgen.scene import schema

    data = copy.deepcopy(CANTILEVER)
    data["material"]["E"] = 5.0
    Scene.from_dict(data)
    strict = dataclasses.replace(MATERIAL, keys=tuple(dataclasses.replace(k, low=10.0) if k.name == "E" else k
                                                      for k in MATERIAL.keys))
    monkeypatch.setattr(schema, "MATERIAL", strict)
    with pytest.raises(SceneError, match=r"<dict>: \[material.E\] must be > 10.0, got 5.0"):
        Scene.from_dict(data)


def test_a_joint_kind_is_found_by_its_module_alone():
    """Every module of ancfgen/scene/joints/ is a kind the reader knows (no list elsewhere), and a subclass of
    Joint registers itself."""
    modules = sorted(p.stem for p in (ROOT / "ancfgen" / "scene" / "joints").glob("*.py") if p.stem != "__init__")
    assert sorted(kinds()) == modules
    assert all(issubclass(cls, Joint) and cls.kind == name for name, cls in kinds().items())
