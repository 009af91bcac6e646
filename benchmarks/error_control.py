"""Work-precision of error-controlled time steps against fixed steps (issue 15 item 1).

Run as ``python benchmarks/error_control.py [--repeats 3]``. Three dynamic scenes of ``scenes/``, each with its
solver replaced: the flexible pendulum (``pendulum.toml``, 8 elements, 1 s, rho_inf = 1), the spinning free
cable (``free_flight.toml``, 1 s) and the spin-up (``spin_up_cable2d.toml``, 20 s, rho_inf = 0.8). For each:
fixed steps h and the controller (``[solver] error_tolerance``, first step 1e-3 s or the scene's h) at several
tolerances; the error is max_i |q_i(t_end) - q_ref,i| / size_i (the length scale for positions, 1 for
slopes), the reference a converged fixed-step run (h / 8 of the finest row, flagged as such). Wall time:
median of ``--repeats`` runs of the integration alone (model built once), the runs of a scene interleaved per
repeat. Prints the table; writes ``docs/benchmarks/error_control.md`` (``--no-doc``: print only).
"""

from __future__ import annotations

import argparse
import copy
import math
import statistics
import time
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np

from ancfgen.scene.build import Model
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import DynamicSettings, integrate

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks" / "error_control.md"

CASES = {  # scene file, its changes, fixed steps, tolerances, first step of the controller
    "pendulum": ("pendulum.toml", {"mesh": {"elements": 8}, "sensor": [], "solver": {"t_end": 1.0}},
                 [2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4], [1e-3, 1e-4, 1e-5], 1e-3),
    "free_flight": ("free_flight.toml", {"solver": {"t_end": 1.0}}, [2e-3, 1e-3, 5e-4, 2.5e-4],
                    [1e-3, 1e-4, 1e-5], 1e-3),
    "spin_up": ("spin_up_cable2d.toml", {}, [2e-2, 1e-2, 5e-3, 2.5e-3], [1e-2, 1e-3, 1e-4], 1e-2),
}


def _model(name: str) -> Model:
    file, changes, *_ = CASES[name]
    data = tomllib.loads((ROOT / "scenes" / file).read_text())
    for table, values in changes.items():
        if isinstance(values, dict):
            data[table] = {**data[table], **values}
        else:
            data[table] = values
    if not data.get("sensor"):
        data.pop("sensor", None)
    return Model.from_scene(Scene.from_dict(copy.deepcopy(data)))


def _run(model: Model, settings: DynamicSettings) -> tuple[np.ndarray, float, dict]:
    t0 = time.perf_counter()
    r = integrate(model.assembly, model.loads, model.constraints, settings, q0=model.q0, v0=model.v0,
                  length_scale=model.length_scale)
    seconds = time.perf_counter() - t0
    info = {"steps": r.steps, "rejected": (r.error_control or {}).get("rejected_steps", 0),
            "stopped": "" if r.converged else f"stopped at t = {r.state.t:.4g} s"}
    return r.state.q, seconds, info


def measure(name: str, repeats: int) -> list[dict]:
    """One row per fixed step and per tolerance: error, steps, rejected steps, median seconds."""
    _, _, steps, tolerances, first = CASES[name]
    model = _model(name)
    base = model.scene.solver
    assert isinstance(base, DynamicSettings)
    base = replace(base, energy_tolerance=None)
    scales = model.assembly.coordinate_scales(model.length_scale)
    reference, _, _ = _run(model, replace(base, h=min(steps) / 8))
    configs = ([("fixed", h, replace(base, h=h)) for h in steps]
               + [("controller", tol, replace(base, h=first, error_tolerance=tol)) for tol in tolerances])
    times: dict[int, list[float]] = {i: [] for i in range(len(configs))}
    rows: list[dict] = []
    for repeat in range(repeats):
        for i, (kind, value, settings) in enumerate(configs):
            q, seconds, info = _run(model, settings)
            times[i].append(seconds)
            if repeat == 0:
                error = float(np.max(np.abs(q - reference) / scales)) if not info["stopped"] else math.nan
                rows.append({"case": name, "kind": kind, "value": value, "error": error, **info})
    for i, row in enumerate(rows):
        row["seconds"] = statistics.median(times[i])
    return rows


def table(rows: list[dict]) -> str:
    """Markdown: a row per run; the controller's error over its tolerance."""
    header = ("| case | steps by | h or tolerance | error at t_end | error / tolerance | steps | rejected | "
              "median s |")
    lines = [header, "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ratio = f"{r['error'] / r['value']:.2g}" if r["kind"] == "controller" and not r["stopped"] else ""
        error = r["stopped"] or f"{r['error']:.3g}"
        lines.append(f"| {r['case']} | {r['kind']} | {r['value']:g} | {error} | {ratio} | {r['steps']} | "
                     f"{r['rejected']} | {r['seconds']:.3g} |")
    return "\n".join(lines)


def main() -> None:
    """Measure every case, print the table, write the doc."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-doc", action="store_true")
    args = ap.parse_args()
    rows = [row for name in CASES for row in measure(name, args.repeats)]
    text = table(rows)
    print(text)
    if not args.no_doc:
        DOC.write_text("# Error-controlled time steps against fixed steps\n\nWritten by "
                       "`python benchmarks/error_control.py` (its docstring says what is measured and how); "
                       f"median of {args.repeats} runs on this machine, the reference a converged fixed-step run "
                       "(h / 8 of the finest fixed row).\n\n" + text + "\n")
        print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
