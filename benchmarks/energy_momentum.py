"""The energy-momentum scheme against generalized-alpha on long undamped runs (issue 15 item 2).

Run as ``python benchmarks/energy_momentum.py [--repeats 3] [--no-doc]``. Two scenes of ``scenes/`` with their
solver replaced: the flexible pendulum (``pendulum.toml``, 16 cable2d elements, pinned, gravity) to 20 s, and the
spinning free cable (``free_flight.toml``) to 20 s, each with generalized-alpha at rho_inf = 1 and 0.8 and with
``scheme = "energy_momentum"`` at h = 2e-3, 1e-3 and 5e-4 s, all on the compiled step. Columns:

- the largest drift of E_kin + E_strain + V_gravity from its start over the run, relative to the largest E_kin
  (the pendulum's swing; the free cable's kinetic energy), and for the free cable that of the angular momentum;
- the error at t = 1 s (before the pendulum turns chaotic): max_i |q_i - q_ref,i| / size_i (the length for
  positions, 1 for slopes), q_ref from generalized-alpha at rho_inf = 1 and h = 6.25e-5 s;
- steps, Newton iterations, and the wall time of the integration (median of ``--repeats``, model built once).

Prints the table; writes ``docs/benchmarks/energy_momentum.md`` unless ``--no-doc``.
"""

from __future__ import annotations

import argparse
import copy
import platform
import statistics
import time
import tomllib
from pathlib import Path

import numpy as np

from ancfgen.scene.build import Model
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import DynamicSettings, EnergyGrowthError, integrate

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks" / "energy_momentum.md"
T_END, T_ERROR, H_REF = 20.0, 1.0, 6.25e-5
SCHEMES = [("generalized_alpha", 1.0), ("generalized_alpha", 0.8), ("energy_momentum", None)]
STEPS = [2e-3, 1e-3, 5e-4]


def _model(file: str) -> Model:
    data = tomllib.loads((ROOT / "scenes" / file).read_text())
    data.pop("sensor", None)
    return Model.from_scene(Scene.from_dict(copy.deepcopy(data)))


def _settings(scheme: str, rho_inf: float | None, h: float, t_end: float) -> DynamicSettings:
    return DynamicSettings(t_end=t_end, h=h, scheme=scheme, rho_inf=1.0 if rho_inf is None else rho_inf,
                           energy_tolerance=None)


def _run(model: Model, settings: DynamicSettings, every: int) -> dict:
    """One run: its states every ``every`` steps, the energy and angular-momentum drift, steps and seconds."""
    asm = model.assembly
    M = asm.mass_matrix()
    f_g = model.loads.configuration_independent(0.0)  # gravity (the pendulum's one load): V = -f_g . (q - q_ref)
    energy, kinetic, angular = [], [], []

    def record(st, info):
        Mv = M @ st.v
        kinetic.append(0.5 * st.v @ Mv)
        energy.append(kinetic[-1] + asm.strain_energy(st.q) - f_g @ (st.q - asm.e_ref))
        angular.append(float(st.q[0::2] @ Mv[1::2] - st.q[1::2] @ Mv[0::2]))

    t0 = time.perf_counter()
    try:
        r = integrate(asm, model.loads, model.constraints, settings, v0=model.v0, record=record, every=every,
                      length_scale=model.length_scale)
        state, message, reached = r.state, r.message, r.state.t
    except EnergyGrowthError as err:
        state, message, reached = err.result.state, err.result.message, err.result.state.t
        r = err.result
    seconds = time.perf_counter() - t0
    E, L = np.array(energy), np.array(angular)
    swing = max(kinetic)
    return {"state": state, "seconds": seconds, "steps": r.steps, "iterations": r.newton_iterations,
            "reached": reached, "message": message, "energy": float(np.max(np.abs(E - E[0])) / swing),
            "angular": float(np.max(np.abs(L - L[0])) / max(abs(L[0]), 1e-300))}


def _error(model: Model, q: np.ndarray, q_ref: np.ndarray) -> float:
    scale = model.assembly.coordinate_scales(model.length_scale)
    return float(np.max(np.abs(q - q_ref) / scale))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--no-doc", action="store_true")
    args = parser.parse_args()
    rows = []
    for file in ("pendulum.toml", "free_flight.toml"):
        model = _model(file)
        ref = _run(model, _settings("generalized_alpha", 1.0, H_REF, T_ERROR), 10**9)["state"].q
        for scheme, rho in SCHEMES:
            for h in STEPS:
                short = _run(model, _settings(scheme, rho, h, T_ERROR), 10**9)
                runs = [_run(model, _settings(scheme, rho, h, T_END), max(1, round(0.01 / h)))
                        for _ in range(args.repeats)]
                run = runs[0]
                rows.append({"scene": file.removesuffix(".toml"), "scheme": scheme if rho is None else
                             f"{scheme}, rho_inf = {rho:g}", "h": h, "error": _error(model, short["state"].q, ref),
                             "energy": run["energy"], "angular": run["angular"], "steps": run["steps"],
                             "iterations": run["iterations"], "reached": run["reached"],
                             "seconds": statistics.median(r["seconds"] for r in runs)})
                print(rows[-1]["scene"], rows[-1]["scheme"], h, f"{rows[-1]['error']:.2e}", f"{run['energy']:.2e}",
                      f"{run['angular']:.2e}", run["steps"], run["iterations"], f"{run['reached']:g}",
                      f"{rows[-1]['seconds']:.2f} s", flush=True)
    lines = [
        "# Energy-momentum scheme against generalized-alpha",
        "",
        "> written by `python benchmarks/energy_momentum.py` from the run's numbers -- do not edit",
        "",
        (f"- machine: {platform.machine()}, Python {platform.python_version()}; compiled step; "
         f"median of {args.repeats} run(s)"),
        (f"- runs to {T_END:g} s; energy drift: max |E(t) - E(0)| over the run / max E_kin, E = E_kin + E_strain + "
         "V_gravity; angular momentum drift relative to its start (the free cable; the pendulum's is not conserved)"),
        (f"- error at t = {T_ERROR:g} s against generalized-alpha (rho_inf = 1, h = {H_REF:g} s): max_i |q_i - "
         "q_ref,i| / size_i"),
        "",
        ("| scene | scheme | h s | error at 1 s | energy drift | angular momentum drift | steps | Newton iterations "
         "| reached t s | seconds |"),
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        angular = f"{r['angular']:.1e}" if r["scene"] == "free_flight" else "-"
        lines.append(f"| {r['scene']} | {r['scheme']} | {r['h']:g} | {r['error']:.1e} | {r['energy']:.1e} | "
                     f"{angular} | {r['steps']} | {r['iterations']} | {r['reached']:g} | {r['seconds']:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if not args.no_doc:
        DOC.write_text(text)


if __name__ == "__main__":
    main()
