"""A complete record whatever happens (issue 15, item 5): names and folders that stay where they belong, bad
input files as exit 2 naming the file, the mesh's memory checked before anything is allocated, NaN and infinity
refused, results.json with status ``interrupted`` or ``failed`` (the reason, the last time, the plots of what
exists), and the exit codes in ``ancfgen --help``, the README and ``ancfgen --version``.

The kernel builds' announcement and the cleaning of a dead builder's directory are in tests/test_jit.py."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
import tomllib
from importlib.metadata import version
from pathlib import Path

import pytest

import ancfgen.post.results
import ancfgen.study.run
from ancfgen.cli import EXIT_CODES, main
from ancfgen.scene import DynamicAnalysis, Force, Scene, SceneError
from ancfgen.scene.schema import COORDINATE_BYTES, DOF_BYTES, TANGENT_BYTES

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
CANTILEVER = (SCENES / "cantilever.toml").read_text()
PENDULUM = (SCENES / "pendulum.toml").read_text()


def _scene_file(path: Path, text: str, **replace: str) -> Path:
    """``text`` with each ``old = new`` pair of ``replace`` (by key name) swapped, written to ``path``."""
    for key, value in replace.items():
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, count=1, flags=re.MULTILINE)
        assert n == 1, key
    path.write_text(text)
    return path


def _no_traceback(err: str) -> None:
    assert "Traceback" not in err, err


# ---- names and folders ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["../../etc/x", "/tmp/abs", "a/b", "..", "a\\b", ""])
def test_a_name_is_one_path_component(name):
    data = tomllib.loads(CANTILEVER) | {"name": name}
    with pytest.raises(SceneError, match=r"cantilever.toml: \[name\] must be a plain name"):
        Scene.from_dict(data, source="cantilever.toml")


def test_a_name_with_dots_writes_nothing_outside_results(tmp_path, monkeypatch, capsys):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    scene = _scene_file(work / "s.toml", CANTILEVER, name='"../../escaped"')
    assert main(["run", str(scene)]) == 2
    err = capsys.readouterr().err
    assert "[name]" in err and "s.toml" in err
    _no_traceback(err)
    assert not (tmp_path / "escaped").exists() and not (work / "results").exists()


@pytest.mark.parametrize("folder, ok", [("/tmp/elsewhere", False), ("../up", False), ("out/../../up", False),
                                        ("out/run1", True)])
def test_an_output_folder_in_the_scene_stays_in_the_working_tree(folder, ok):
    data = tomllib.loads(CANTILEVER) | {"output": {"folder": folder}}
    if ok:
        assert Scene.from_dict(data).output.folder == folder
    else:
        with pytest.raises(SceneError, match=r"\[output.folder\] must be a relative path inside the working "
                                             r"directory.*--out"):
            Scene.from_dict(data)


def test_an_output_folder_given_explicitly_may_be_anywhere(tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    assert main(["run", str(SCENES / "cantilever.toml"), "--out", str(tmp_path / "elsewhere")]) == 0
    assert json.loads((tmp_path / "elsewhere" / "results.json").read_text())["status"] == "converged"


# ---- bad input files: exit 2, naming the file ---------------------------------------------------------------

def test_a_binary_file_a_folder_and_an_unwritable_results_folder_exit_2(tmp_path, capsys):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)))
    assert main(["run", str(binary)]) == 2
    err = capsys.readouterr().err
    assert f"{binary}: not a text (TOML) file" in err
    _no_traceback(err)

    assert main(["run", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path}: is a folder, not a scene file" in err
    _no_traceback(err)

    blocker = tmp_path / "a_file"
    blocker.write_text("")
    for out in (blocker / "results", blocker):  # a folder under a file, and a file as the folder
        assert main(["run", str(SCENES / "cantilever.toml"), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert f"ancfgen: {out}: " in err and "results folder" in err
        _no_traceback(err)
    if os.geteuid() != 0:  # root writes anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        assert main(["run", str(SCENES / "cantilever.toml"), "--out", str(locked / "out")]) == 2
        assert "is not writable" in capsys.readouterr().err


# ---- the mesh's memory -----------------------------------------------------------------------------------------

def test_a_mesh_too_large_for_the_memory_is_refused_before_anything_is_allocated():
    """10^7 cable2d elements (8 coordinates each): the estimate of Scene.memory, computed here from its
    documented terms, in the message with the limit; [mesh] max_memory moves the limit both ways."""
    data = tomllib.loads(CANTILEVER)
    data["mesh"]["elements"] = 10**7
    need = 10**7 * (64 * TANGENT_BYTES + 8 * COORDINATE_BYTES) + (10**7 + 1) * 4 * DOF_BYTES
    with pytest.raises(SceneError) as err:
        Scene.from_dict(data, source="big.toml")
    message = str(err.value)
    assert message.startswith("big.toml: [mesh.elements] 10000000 cable2d elements need about "
                              f"{need / 1e9:.3g} GB"), message
    assert "physical memory" in message and "[mesh] max_memory" in message
    data["mesh"] |= {"elements": 1000, "max_memory": 1e-4}  # 0.1 MB
    with pytest.raises(SceneError, match=r"\[mesh.elements\] 1000 cable2d elements need about .* than the "
                                         r"0.0001 GB of \[mesh\] max_memory"):
        Scene.from_dict(data)
    data["mesh"] |= {"elements": 10**7, "max_memory": 1e3}
    assert Scene.from_dict(data).memory() == pytest.approx(need)  # validated: nothing built


# ---- finite numbers ------------------------------------------------------------------------------------------

def test_nan_and_infinity_are_refused_as_not_finite():
    scene = Scene.from_toml(SCENES / "cantilever.toml")
    for bad, key in ((dataclasses.replace(scene, loads=(Force(-1, (math.nan, 0.0)),)), "load[0].value"),
                     (dataclasses.replace(scene, material=dataclasses.replace(scene.material, E=math.inf)),
                      "material.E"),
                     (dataclasses.replace(scene, material=dataclasses.replace(scene.material, nu=math.nan)),
                      "material.nu")):
        with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] must be finite, got"):
            bad.validate()
    pendulum = Scene.from_toml(SCENES / "pendulum.toml")
    assert isinstance(pendulum.solver, DynamicAnalysis)
    with pytest.raises(SceneError, match=r"\[solver.h\] must be finite, got nan"):
        dataclasses.replace(pendulum, solver=dataclasses.replace(pendulum.solver, h=math.nan)).validate()
    data = tomllib.loads(CANTILEVER)
    data["load"][0]["value"] = [0.0, math.inf]
    with pytest.raises(SceneError, match=r"\[load\[0\].value\] must be a list of finite numbers"):
        Scene.from_dict(data)


# ---- results.json whatever happens -----------------------------------------------------------------------------

def _rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        return list(csv.reader(f))


@pytest.mark.parametrize("sig, code, why", [(signal.SIGINT, 130, "Ctrl-C"), (signal.SIGTERM, 143, "SIGTERM")])
def test_ctrl_c_during_a_dynamic_run_records_interrupted_with_the_last_time(tmp_path, sig, code, why):
    """`ancfgen run` of a pendulum with t_end far away, SIGINT (or SIGTERM) once the time series has rows:
    exit 130 (143), results.json says interrupted, the reason, the last time (the last row's), and the plots of
    the rows."""
    scene = _scene_file(tmp_path / "long.toml", PENDULUM, t_end="1.0e4", rho_inf="0.5")
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "ancfgen.cli", "run", str(scene), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    series, deadline = out / "timeseries.csv", time.monotonic() + 300
    while not (series.exists() and len(_rows(series)) > 3):  # the header, t = 0 and two more rows
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == code, stderr
    assert f"ancfgen: interrupted ({why})" in stderr
    _no_traceback(stderr)
    data = json.loads((out / "results.json").read_text())
    assert data["status"] == "interrupted" and data["reason"].startswith(f"{why} while solving")
    last = _rows(series)[-1]
    assert data["t"] == float(last[1]) > 0 and data["solver"]["steps"] == int(last[0])
    assert data["solver"]["converged"] is False and data["files"]["rows"] == len(_rows(series)) - 1
    assert data["files"]["plots"] == ["shape.png", "trajectory.png", "energy.png"]
    assert all((out / p).stat().st_size > 10_000 for p in data["files"]["plots"])
    assert len(data["sensors"]["tip"]["value"]) == 2 and "interrupted at t = " in stdout


def test_ctrl_c_during_the_plots_records_interrupted_and_the_plots_missing(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(ancfgen.post.results, "plot_shapes", interrupted)
    assert main(["run", str(SCENES / "cantilever.toml"), "--out", str(tmp_path)]) == 130
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["status"] == "interrupted" and data["reason"] == "Ctrl-C while writing the plots"
    assert data["solver"]["converged"] is True  # the solve itself had converged
    assert data["files"]["plots"] == [] and not (tmp_path / "shape.png").exists()
    assert not (tmp_path / "results.json.tmp").exists()


def test_an_error_during_a_dynamic_run_records_failed_and_exits_3(tmp_path, monkeypatch, capsys):
    """An exception after 57 steps: exit 3 (not 1, "did not converge"), results.json status failed with the
    error, the last time, and the plots of the rows written."""
    real = ancfgen.study.run.integrate

    def failing(*args, record, **kwargs):
        def hook(state, info):
            record(state, info)
            if state.t > 0.057 - 1e-9:
                raise FloatingPointError("overflow in the test")

        return real(*args, record=hook, **kwargs)

    monkeypatch.setattr(ancfgen.study.run, "integrate", failing)
    scene = _scene_file(tmp_path / "p.toml", PENDULUM, t_end="0.5")
    assert main(["run", str(scene), "--out", str(tmp_path / "out")]) == 3
    err = capsys.readouterr().err
    assert "ancfgen: the run failed: FloatingPointError: overflow in the test" in err
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    assert data["status"] == "failed"
    assert data["reason"] == "FloatingPointError: overflow in the test while solving (the dynamic analysis)"
    assert data["t"] == pytest.approx(0.057) and data["files"]["plots"] == ["shape.png", "trajectory.png",
                                                                             "energy.png"]


def test_a_failure_while_the_model_is_built_records_failed(tmp_path, monkeypatch, capsys):
    def failing(scene):
        raise MemoryError("no memory in the test")

    monkeypatch.setattr(ancfgen.study.run.Model, "from_scene", failing)
    assert main(["run", str(SCENES / "cantilever.toml"), "--out", str(tmp_path)]) == 3
    data = json.loads((tmp_path / "results.json").read_text())
    assert data == {"scene": "cantilever", "source": str(SCENES / "cantilever.toml"), "analysis": "static",
                    "status": "failed", "reason": "MemoryError: no memory in the test while building the model",
                    "files": {"plots": []}}


# ---- exit codes, --version -------------------------------------------------------------------------------------

def test_exit_codes_in_the_help_and_the_readme_and_the_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0 and capsys.readouterr().out.strip() == f"ancfgen {version('ancfgen')}"
    for argv in (["--help"], ["run", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        shown = capsys.readouterr().out
        assert "exit status:" in shown
        for code in EXIT_CODES:
            assert re.search(rf"^ +{code}  \S", shown, re.MULTILINE), (argv, code)
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Exit codes"):]
    section = section[: section.find("\n## ", 3)]
    for code in EXIT_CODES:
        assert re.search(rf"^\| `{code}` \|", section, re.MULTILINE), code
    assert {0, 1, 2, 3, 130} <= set(EXIT_CODES)
