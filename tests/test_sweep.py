"""ancfgen.study.sweep: the Runner (serial, a local Dask cluster, a scheduler address) and `ancfgen sweep`.

One local cluster of 2 worker processes is shared by the module (its startup takes a few seconds); the
address tests join it as a second client."""

from __future__ import annotations

import csv
import itertools
import json
import os
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.cli import main
from ancfgen.scene import Scene
from ancfgen.study import sweep
from ancfgen.study.run import run_scene
from ancfgen.study.sweep import Runner, SchedulerError, TaskError

CANTILEVER = Path(__file__).resolve().parents[1] / "scenes" / "cantilever.toml"


@pytest.fixture(scope="module")
def local():
    with Runner("local", workers=2) as runner:
        yield runner


# --- tasks (module level: the workers import them by name) ---


def solve(seed: int) -> tuple[list[float], int]:
    """A deterministic bit of linear algebra, and the process that did it."""
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((6, 6)) + 6 * np.eye(6)
    return np.linalg.solve(a, rng.standard_normal(6)).tolist(), os.getpid()


def interval(busy: float) -> tuple[float, float, int]:
    """(start, end, pid) of a busy wait of ``busy`` seconds."""
    start = time.time()
    while time.time() - start < busy:
        pass
    return start, time.time(), os.getpid()


def fails_on_three(x: int) -> int:
    if x == 3:
        raise ValueError("three is not allowed")
    return x


# --- Runner ---


def test_local_map_equals_serial_and_runs_in_the_workers(local):
    items = list(range(8))
    with Runner("serial") as serial:
        expected = serial.map(solve, items)
    done = []
    got = local.map(solve, items, on_done=lambda i, r: done.append(i))
    assert [r[0] for r in got] == [r[0] for r in expected]  # bit for bit, in item order
    assert {r[1] for r in expected} == {os.getpid()}
    assert os.getpid() not in {r[1] for r in got}
    assert sorted(done) == items
    with Runner(local.address) as joined:  # a scheduler address: the same cluster through a second client
        assert [r[0] for r in joined.map(solve, items)] == [r[0] for r in expected]


def test_timed_runs_one_at_a_time_on_one_worker_after_the_cluster_is_idle(local):
    local.timed(interval, [0.0])
    client, chosen = local.client, local.timed_worker  # the worker of timed(), the first by address
    others = [w for w in client.scheduler_info()["workers"] if w != chosen]
    # other work (another client's, say) running on the other worker: timed() must wait for its end
    background = [client.submit(interval, 0.5, workers=[w], pure=False) for w in others]
    while sum(map(len, client.processing().values())) < len(background):
        time.sleep(0.01)
    runs = local.timed(interval, [0.05] * 6)
    assert local.timed_worker == chosen and len(others) == 1
    assert runs[0][0] >= max(f.result()[1] for f in background)
    for (_, end, _), (start, _, _) in itertools.pairwise(runs):
        assert end <= start
    assert len({pid for _, _, pid in runs}) == 1 and runs[0][2] != os.getpid()
    assert local.timed_on.startswith("one Dask worker, tcp://127.0.0.1:")


def test_serial_timed_says_so():
    with Runner() as serial:
        runs = serial.timed(interval, [0.0, 0.0])
    assert {pid for _, _, pid in runs} == {os.getpid()}
    assert serial.timed_on.startswith("serial, in this process")


@pytest.mark.parametrize("scheduler", ["serial", "local"])
def test_a_failing_task_names_its_item(scheduler, local):
    runner = local if scheduler == "local" else Runner()
    for call in (runner.map, runner.timed):
        with pytest.raises(TaskError, match=r"fails_on_three\(items\[2\] = 3\) failed: ValueError: three") as err:
            call(fails_on_three, [1, 2, 3, 4])
        assert err.value.item == 3 and isinstance(err.value.__cause__, ValueError)


def test_bad_schedulers():
    with pytest.raises(SchedulerError, match="'locl': expected 'serial', 'local' or a Dask scheduler address"):
        Runner("locl")
    with pytest.raises(SchedulerError, match="cannot connect"), Runner("tcp://127.0.0.1:1", connect_timeout=0.5):
        pass
    with pytest.raises(RuntimeError, match="not started"):
        Runner("local").map(solve, [1])


def test_without_dask_the_error_names_the_extra(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(sweep, "available", lambda: False)
    with pytest.raises(SchedulerError, match=r'needs Dask .*pip install -e "\.\[scale\]"'):
        Runner("local")
    assert Runner("serial").scheduler == "serial"
    # ancfgen sweep's default (a local cluster) falls back to serial, and says so
    assert main(["sweep", str(CANTILEVER), "--vary", "mesh.elements=2", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr()
    assert 'Dask is not installed' in out.err and "on serial, in this process" in out.out


# --- ancfgen sweep ---


def test_values_parse_as_toml():
    assert sweep.parse_vary("mesh.elements=8,16") == ("mesh.elements", [8, 16])
    assert sweep.parse_values("1e5, 2.5,true") == [1e5, 2.5, True]
    assert sweep.parse_values("biot,green") == ["biot", "green"]
    assert sweep.parse_values('"a,b",[0, -1.5]') == ["a,b", [0, -1.5]]
    with pytest.raises(sweep.SweepError, match="expected KEY=V1,V2"):
        sweep.parse_vary("mesh.elements")


def test_sweep_writes_the_cases_and_the_table(local, tmp_path, capsys):
    out = tmp_path / "sweep"
    status = main(["sweep", str(CANTILEVER), "--vary", "mesh.elements=2,5", "--vary", "load.0.value.1=-1e6,-2e6",
                   "--scheduler", local.address, "--out", str(out)])
    assert status == 0
    printed = capsys.readouterr().out
    assert printed.count("converged,") == 4 and "[4/4]" in printed
    with (out / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["mesh.elements"], r["load.0.value.1"]) for r in rows] == [
        ("2", "-1000000.0"), ("2", "-2000000.0"), ("5", "-1000000.0"), ("5", "-2000000.0")]
    assert (out / "summary.md").read_text().count("\n") == 2 + len(rows)
    base = tomllib.loads(CANTILEVER.read_text())
    for row in rows[1:3]:  # two cases, each against run_scene on the same scene built here
        data = json.loads(json.dumps(base))
        data["mesh"]["elements"] = int(row["mesh.elements"])
        data["load"][0]["value"][1] = float(row["load.0.value.1"])
        _, result, _ = run_scene(Scene.from_dict(data), tmp_path / row["case"], log=lambda *a, **k: None)
        tip = json.loads((tmp_path / row["case"] / "results.json").read_text())["sensors"]["tip"]["value"]
        case = json.loads((out / row["case"] / "results.json").read_text())
        assert result.converged and row["converged"] == "true"
        assert case["sensors"]["tip"]["value"] == tip
        assert [float(row["tip.x"]), float(row["tip.y"])] == tip
        assert int(row["newton_iterations"]) == case["solver"]["newton_iterations"]


def test_a_failing_case_is_a_row(tmp_path):
    scene = tmp_path / "cantilever.toml"
    scene.write_text(CANTILEVER.read_text().replace("initial_step = 0.1", "initial_step = 0.5\nmin_step = 0.25\n"
                                                    "max_iterations = 30"))
    out = tmp_path / "out"
    status = main(["sweep", str(scene), "--vary", "solver.max_iterations=1,30", "--vary", "mesh.elements=0,4",
                   "--scheduler", "serial", "--out", str(out)])
    assert status == 1
    with (out / "summary.csv").open() as f:
        rows = {(r["solver.max_iterations"], r["mesh.elements"]): r for r in csv.DictReader(f)}
    assert [k for k, r in rows.items() if r["converged"] == "true"] == [("30", "4")]
    assert "SceneError" in rows["30", "0"]["message"] and "[mesh.elements] must be >= 1" in rows["30", "0"]["message"]
    assert "SceneError" not in rows["1", "4"]["message"] and rows["1", "4"]["message"]
    assert (out / rows["1", "4"]["case"] / "results.json").is_file()


def test_an_unknown_key_names_the_key_and_the_file(tmp_path, capsys):
    for key, why in (("mesh.element=4,8", "no key 'element' in mesh"),
                     ("load.3.value=1", "load is an array of 1"),
                     ("mesh.elements.x=1", "mesh.elements is a value")):
        assert main(["sweep", str(CANTILEVER), "--vary", key, "--scheduler", "serial",
                     "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert f"--vary {key.split('=')[0]}" in err and why in err and str(CANTILEVER) in err
    assert not any(tmp_path.iterdir())
