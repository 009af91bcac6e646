"""Running many independent solves: untimed work in parallel, timing-grade work serially.

``Runner(scheduler)`` is the one entry point for sweeps (``ancfgen bench`` and parameter studies):

- ``map(fn, items)``: untimed work (references, error evaluations, a user's parameter study) -- spread over
  the workers, results in the order of ``items``;
- ``timed(fn, items)``: timing-grade runs -- one at a time, in the submitting order, all on one worker, each
  started only when nothing else runs on the cluster, so that parallel work does not distort them.
  ``Runner.timed_on`` then names where they ran (for a report to state).

``scheduler``: ``"serial"`` runs everything in this process; ``"local"`` starts a Dask ``LocalCluster`` on
this machine (one single-threaded worker *process* per core: the kernels hold the GIL, so threads would not
run in parallel); any other string is the address of a running Dask scheduler (``tcp://host:8786``). Dask is
an optional dependency (``pip install -e ".[scale]"``), imported only for those two. The local workers are
spawned processes that import the main module: a script that uses ``"local"`` guards its work with
``if __name__ == "__main__":``.
``fn`` must be a module-level function and ``items`` picklable, so that any scheduler can ship them. A task
that raises stops the call with a ``TaskError`` naming the item.

``study(cases(scene_path, vary, out_dir), out_dir, runner)`` is ``ancfgen sweep``: a scene run for every
combination of the values of some of its keys, cases in parallel through ``Runner.map``, and a summary table.
"""

from __future__ import annotations

import copy
import csv
import itertools
import json
import os
import re
import time
import tomllib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Self, TypedDict

if TYPE_CHECKING:
    from distributed import Client, LocalCluster

SCALE_EXTRA = 'pip install -e ".[scale]"'
# [protocol://]host:port, the form of a Dask scheduler address
_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ws|wss|ucx)://)?(?:[\w.-]+|\[[0-9a-fA-F:]+\]):\d+$")


class SchedulerError(RuntimeError):
    """The scheduler string is not usable: unknown form, Dask missing, or no scheduler at the address."""


class TaskError(RuntimeError):
    """fn(item) raised; ``index`` and ``item`` say which one, the cause is the task's exception."""

    def __init__(self, fn: Callable, index: int, item: Any, cause: BaseException):
        """The message names fn, the item and its index, and the cause."""
        super().__init__(f"{getattr(fn, '__qualname__', fn)}(items[{index}] = {item!r}) failed: "
                         f"{type(cause).__name__}: {cause}")
        self.index, self.item = index, item


def available() -> bool:
    """Whether Dask's distributed scheduler can be imported (the ``scale`` extra)."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


class Runner:
    """A context manager that runs sweeps (see the module docstring).

    ``workers``: worker processes of ``"local"`` (default: one per core); ``connect_timeout``: seconds to
    reach a scheduler address; ``poll``: seconds between the checks that the cluster is idle (``timed``).
    """

    def __init__(self, scheduler: str = "serial", *, workers: int | None = None, connect_timeout: float = 10.0,
                 poll: float = 0.02):
        """Check the scheduler string and that Dask is there when it is needed; connect in ``__enter__``."""
        if scheduler not in ("serial", "local") and not _ADDRESS.match(scheduler):
            raise SchedulerError(f"scheduler {scheduler!r}: expected 'serial', 'local' or a Dask scheduler "
                                 "address such as tcp://10.0.0.5:8786")
        if workers is not None and workers < 1:
            raise SchedulerError(f"workers must be >= 1, got {workers}")
        if scheduler != "serial" and not available():
            raise SchedulerError(f"scheduler {scheduler!r} needs Dask (dask[distributed]), which is not "
                                 f"installed: {SCALE_EXTRA}")
        self.scheduler, self.workers, self.connect_timeout, self.poll = scheduler, workers, connect_timeout, poll
        self.client: Client | None = None
        self.cluster: LocalCluster | None = None
        self.timed_on: str | None = None  # where the last timed() call ran, in words
        self.timed_worker: str | None = None  # and the Dask worker's address (None: this process)

    def __enter__(self) -> Self:
        """Start the local cluster or connect to the scheduler (nothing for serial); SchedulerError when it
        cannot."""
        if self.scheduler == "serial":
            return self
        from distributed import Client, LocalCluster

        if self.scheduler == "local":
            # no dashboard: its fixed port would collide between concurrent runs on one machine
            try:
                self.cluster = LocalCluster(n_workers=self.workers or os.cpu_count() or 1, threads_per_worker=1,
                                            processes=True, host="127.0.0.1", dashboard_address=None)
            except RuntimeError as err:
                raise SchedulerError(f"the local Dask cluster did not start ({err}): its worker processes are "
                                     "spawned and import the main module, so a script needs "
                                     "`if __name__ == '__main__':` around its work") from err
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(self.scheduler, timeout=f"{self.connect_timeout}s")
            except (OSError, TimeoutError) as err:
                raise SchedulerError(f"scheduler {self.scheduler!r}: cannot connect ({err})") from None
        return self

    def __exit__(self, *exc) -> None:
        """Close the client and the local cluster."""
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None

    @property
    def address(self) -> str | None:
        """The Dask scheduler's address (None for serial): another Runner can join the same cluster."""
        if self.client is None:
            return None
        # distributed types Client.scheduler as optional; a started client (this one) always has it
        return self.client.scheduler.address  # type: ignore[union-attr]

    def describe(self) -> str:
        """One line for a report: the scheduler and its workers."""
        if self.scheduler == "serial":
            return f"serial, in this process (pid {os.getpid()})"
        workers = self._client().scheduler_info()["workers"]
        threads = sorted({w["nthreads"] for w in workers.values()})
        kind = "local Dask cluster" if self.scheduler == "local" else f"Dask scheduler {self.scheduler}"
        return f"{kind}, {len(workers)} worker(s) of {'/'.join(map(str, threads))} thread(s)"

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any],
            on_done: Callable[[int, Any], None] | None = None) -> list[Any]:
        """fn(item) for every item (untimed work; may run in parallel), in the order of ``items``.
        ``on_done(index, result)`` is called here as each one finishes (in finishing order)."""
        items = list(items)
        if self.scheduler == "serial":
            return [_report(on_done, i, _call(fn, i, item)) for i, item in enumerate(items)]
        from distributed import as_completed

        client = self._client()
        futures = client.map(fn, items, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[Any] = [None] * len(items)
        try:
            for future in as_completed(futures):
                i = index[future.key]
                results[i] = _report(on_done, i, _result(future, fn, i, items[i]))
            return results
        finally:
            client.cancel([f for f in futures if not f.done()])

    def timed(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list[Any]:
        """fn(item) for every item, one at a time with nothing else running (timing-grade work): on one
        worker (the first by address) for the whole call, each item submitted when the previous one is
        done and no task of any client is processing on any worker. Sets ``timed_on`` and ``timed_worker``."""
        if self.scheduler == "serial":
            self.timed_on, self.timed_worker = self.describe(), None
            return [_call(fn, i, item) for i, item in enumerate(items)]
        client = self._client()
        workers = client.scheduler_info()["workers"]
        address = self.timed_worker = min(workers)
        w = workers[address]
        self.timed_on = (f"one Dask worker, {address} (name {w['name']}, {w['nthreads']} thread(s)), alone on "
                         f"the cluster of {len(workers)} worker(s)")
        results = []
        for i, item in enumerate(items):
            self._wait_idle()
            future = client.submit(fn, item, workers=[address], allow_other_workers=False, pure=False)
            results.append(_result(future, fn, i, item))
        return results

    def _client(self) -> Client:
        if self.client is None:
            raise RuntimeError(f"Runner({self.scheduler!r}) is not started: use it as `with Runner(...) as r:`")
        return self.client

    def _wait_idle(self) -> None:
        """Until no task is processing on any worker (other clients' tasks included)."""
        while any(self._client().processing().values()):
            time.sleep(self.poll)


def _call(fn: Callable, i: int, item: Any) -> Any:
    try:
        return fn(item)
    except Exception as err:
        raise TaskError(fn, i, item, err) from err


def _result(future, fn: Callable, i: int, item: Any) -> Any:
    try:
        return future.result()
    except Exception as err:
        raise TaskError(fn, i, item, err) from err


def _report(on_done: Callable[[int, Any], None] | None, i: int, result: Any) -> Any:
    if on_done is not None:
        on_done(i, result)
    return result


# --- parameter study: ancfgen sweep SCENE.toml --vary KEY=V1,V2,... ---------------------------------------


class SweepError(ValueError):
    """A --vary argument is malformed or names a key the scene file does not have."""


def parse_values(text: str) -> list:
    """``V1,V2,...`` as TOML values (int, float, bool, string, array): the whole text as a TOML array, so
    that ``[0, 1],[0, 2]`` are two arrays; failing that, each comma-separated part as a TOML value, or as a
    bare string (``biot,green``)."""
    try:
        return tomllib.loads(f"v = [{text}]")["v"]
    except tomllib.TOMLDecodeError:
        pass
    values = []
    for part in text.split(","):
        part = part.strip()
        try:
            values.append(tomllib.loads(f"v = {part}")["v"])
        except tomllib.TOMLDecodeError:
            values.append(part)
    return values


def parse_vary(text: str) -> tuple[str, list]:
    """``KEY=V1,V2,...`` -> (KEY, values)."""
    key, eq, values = text.partition("=")
    key = key.strip()
    if not eq or not key or not values.strip():
        raise SweepError(f"--vary {text!r}: expected KEY=V1,V2,... (e.g. mesh.elements=8,16,32)")
    parsed = parse_values(values)
    if not parsed or any(v == "" for v in parsed):
        raise SweepError(f"--vary {text!r}: an empty value")
    return key, parsed


def _locate(data: dict, key: str, source: str) -> tuple[dict | list, str | int]:
    """The container and the last index of the dotted ``key`` in the scene's TOML data (tables by name,
    arrays -- ``load``, ``fix``, a vector -- by a 0-based index). The key must exist in the file."""
    node, parts = data, key.split(".")
    for depth, part in enumerate(parts):
        where = ".".join(parts[:depth]) or "the top level"
        if isinstance(node, dict):
            if part not in node:
                raise SweepError(f"{source}: --vary {key}: the scene has no key {part!r} in {where} "
                                 f"(keys there: {', '.join(node)}); a sweep varies keys the file sets")
            index = part
        elif isinstance(node, list):
            if not (part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node)):
                raise SweepError(f"{source}: --vary {key}: {where} is an array of {len(node)}; "
                                 f"{part!r} is not an index in 0..{len(node) - 1}")
            index = int(part)
        else:
            raise SweepError(f"{source}: --vary {key}: {where} is a value ({node!r}), not a table or array")
        if depth == len(parts) - 1:
            return node, index
        node = node[index]
    raise AssertionError("unreachable")


@dataclass(frozen=True)
class Case:
    """One combination: its name (the folder under the study's), the varied values, the scene data."""

    name: str
    values: dict[str, Any]
    data: dict
    source: str
    out_dir: str


def cases(scene_path: str | Path, vary: list[tuple[str, list]], out_dir: str | Path) -> list[Case]:
    """The cartesian product of the varied values (the first key varies slowest), each applied to a copy of
    the scene file's data; an unknown key is a SweepError naming it and the file."""
    from ancfgen.scene import Scene

    scene_path = Path(scene_path)
    Scene.from_toml(scene_path)  # the base scene must be valid (SceneError names the file and key)
    data = tomllib.loads(scene_path.read_text())
    keys = [k for k, _ in vary]
    if len(set(keys)) != len(keys):
        raise SweepError(f"--vary: a key given twice: {min(k for k in keys if keys.count(k) > 1)}")
    for key in keys:
        _locate(data, key, str(scene_path))
    combos = list(itertools.product(*(v for _, v in vary)))
    width = len(str(len(combos) - 1))
    out = []
    for i, combo in enumerate(combos):
        case = copy.deepcopy(data)
        for key, value in zip(keys, combo):
            container, index = _locate(case, key, str(scene_path))
            if isinstance(container, list):
                container[int(index)] = value
            else:
                container[str(index)] = value
        label = "_".join(f"{k}={_text(v)}" for k, v in zip(keys, combo))
        name = f"{i:0{width}d}-" + re.sub(r"[^\w.=+-]+", "_", label)
        out.append(Case(name, dict(zip(keys, combo)), case, f"{scene_path} [{label}]",
                        str((Path(out_dir) / name).absolute())))  # the workers' cwd may differ
    return out


class CaseRow(TypedDict):
    """``run_case``'s row of one case (a line of summary.md and summary.csv)."""

    case: str
    values: dict[str, Any]
    converged: bool
    message: str
    error: str | None  # the exception that stopped the case, if one did
    outputs: dict[str, float]  # ``outputs`` of its results.json
    wall_seconds: float


def run_case(case: Case) -> CaseRow:
    """Run one case into its folder (results.json as ``ancfgen run`` writes it, and run.log); returns its
    row: converged, message, wall seconds, and the main outputs of results.json (``outputs``). Any failure
    is caught and reported in the row (``error``) so that the rest of the sweep goes on."""
    from ancfgen.scene import Scene
    from ancfgen.study.run import run_scene

    t0, lines = time.perf_counter(), list[str]()

    def log(*args: object, end: str = "\n", **_: object) -> None:
        lines.append(" ".join(map(str, args)) + end)

    row = CaseRow(case=case.name, values=case.values, converged=False, message="", error=None, outputs={},
                  wall_seconds=0.0)
    try:
        scene = Scene.from_dict(copy.deepcopy(case.data), source=case.source)
        _, result, folder = run_scene(scene, Path(case.out_dir), log=log)
        row["converged"], row["message"] = bool(result.converged), result.message
        row["outputs"] = outputs(json.loads((folder / "results.json").read_text()))
    except Exception as err:  # noqa: BLE001 -- a case's failure is a row of the table, not the end of the sweep
        row["error"] = row["message"] = f"{type(err).__name__}: {err}"
    row["wall_seconds"] = time.perf_counter() - t0
    Path(case.out_dir).mkdir(parents=True, exist_ok=True)
    (Path(case.out_dir) / "run.log").write_text("".join(lines) + (row["error"] or "") + "\n")
    return row


def outputs(results: dict) -> dict[str, float]:
    """The main numbers of a results.json, flat: the solver's effort (Newton iterations, steps, seconds), the
    analysis' scalars (strain energy; the total energy and constraint violation at the end; frequencies), and
    every sensor's value by component (``tip.x``)."""
    s, out = results["solver"], {}
    for name in ("load_factor", "t_end", "newton_iterations", "accepted_steps", "steps", "rejected_steps",
                 "seconds"):
        if isinstance(s.get(name), int | float) and not isinstance(s[name], bool):  # static steps: a list
            out[name] = s[name]
    if "strain_energy" in results:
        out["strain_energy"] = results["strain_energy"]
    if "energies" in results:
        out |= {k: results["energies"][k] for k in ("E_kin", "E_strain", "E_total") if k in results["energies"]}
        out["max_violation"] = results["max_violation"]
    for k, f in enumerate(results.get("frequencies", [])[:6]):
        out[f"f{k + 1}"] = f
    if "frequency_max" in results:
        out["frequency_max"] = results["frequency_max"]
    for name, sensor in results.get("sensors", {}).items():
        comps = ("x", "y", "theta") if "body" in sensor else ("x", "y", "z")
        value = sensor["value"]
        names = comps if len(value) <= 3 else [str(c) for c in range(len(value))]
        out |= {f"{name}.{c}": v for c, v in zip(names, value)}
    return out


def _text(v: Any) -> str:
    """A value as it reads in a case name and in the Markdown table."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "[" + ",".join(_text(x) for x in v) + "]"
    return str(v)


def write_table(rows: list[CaseRow], keys: list[str], out_dir: str | Path) -> tuple[Path, Path]:
    """summary.csv (full precision) and summary.md of the rows, in case order: the varied values, converged,
    wall seconds, the outputs (the union over the cases; empty where a case has none) and the message."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    names = list(dict.fromkeys(n for r in rows for n in r["outputs"]))
    header = ["case", *keys, "converged", "wall_seconds", *names, "message"]

    def cells(r: CaseRow, fmt: Callable[[Any], str]) -> list[str]:
        return ([r["case"], *(fmt(r["values"][k]) for k in keys), fmt(r["converged"]), fmt(r["wall_seconds"]),
                 *(fmt(r["outputs"][n]) if n in r["outputs"] else "" for n in names), r["message"]])

    csv_path, md_path = out_dir / "summary.csv", out_dir / "summary.md"
    with csv_path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(cells(r, lambda v: json.dumps(v) if isinstance(v, list | bool) else str(v)) for r in rows)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in cells(r, _text)) + " |" for r in rows]
    md_path.write_text("\n".join(lines) + "\n")
    return csv_path, md_path


def study(todo: list[Case], out_dir: str | Path, runner: Runner,
          log: Callable[[str], None] = print) -> list[CaseRow]:
    """``ancfgen sweep``: the cases (``cases``) through ``runner.map``, progress logged as they finish, then
    the summary table in ``out_dir``; returns the rows in case order."""
    done = 0
    log(f"sweep: {len(todo)} case(s) on {runner.describe()}, into {out_dir}/")

    def progress(i: int, row: CaseRow) -> None:
        nonlocal done
        done += 1
        it = row["outputs"].get("newton_iterations")
        status = "converged" if row["converged"] else "FAILED"
        log(f"[{done}/{len(todo)}] {row['case']}: {status}"
            + (f", {it} Newton iterations" if it is not None else "")
            + f", {row['wall_seconds']:.2f} s" + ("" if row["converged"] else f" -- {row['message']}"))

    rows = runner.map(run_case, todo, on_done=progress)
    csv_path, md_path = write_table(rows, list(todo[0].values), out_dir)
    failed = sum(not r["converged"] for r in rows)
    log(f"{len(rows) - failed} of {len(rows)} case(s) converged; table: {md_path}, {csv_path}")
    return rows
