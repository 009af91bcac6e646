"""The energy monitor of the generalized-alpha family (ancfgen.solvers.dynamics.EnergyMonitor): a run whose
energy balance H = E_kin + E_strain + V_gravity - W_loads - W_joints - W_damping grows beyond
energy_tolerance * S stops (status failed), the legitimate drift of a conservative run passes, and the booked
gravity potential is the analytic one."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.cli import main
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.energy import EnergyAccount
from ancfgen.model.initial import rigid_velocity
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.post.timeseries import read_timeseries
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import ENERGY_TOLERANCE, DynamicSettings, EnergyGrowthError, integrate
from ancfgen.study import models

SCENES = Path(__file__).resolve().parent.parent / "scenes"
PENDULUM = tomllib.loads((SCENES / "pendulum.toml").read_text())
MATERIAL = Material(E=2e8, nu=0.0, rho=7850.0)
SECTION = Section("rectangle", height=0.01, width=0.01)


def _pendulum_20s(tmp_path: Path, **solver) -> Path:
    """scenes/pendulum.toml run to t_end = 20 s (rho_inf = 1 as shipped), rows every 100 steps, no plots or
    frames: the physics of the shipped scene."""
    data = copy.deepcopy(PENDULUM)
    data["solver"] |= {"t_end": 20.0, "output_every": 100, **solver}
    data["output"] = {"plot": False, "vtu_every": 0}
    lines = [f"{k} = {json.dumps(v)}" for k, v in data.items() if not isinstance(v, dict | list)]
    for table, values in data.items():
        if isinstance(values, dict | list):
            for entry in values if isinstance(values, list) else [values]:
                lines.append(f"[[{table}]]" if isinstance(values, list) else f"[{table}]")
                lines += [f"{k} = {json.dumps(v)}" for k, v in entry.items()]
    path = tmp_path / "pendulum_20s.toml"
    path.write_text("\n".join(lines) + "\n")
    assert tomllib.loads(path.read_text()) == data
    return path


def test_pendulum_blow_up_is_stopped_by_the_cli(tmp_path, capsys):
    """The 20 s pendulum at rho_inf = 1: every step converges, but unmonitored the energy blows up (measured:
    +136 J in 9 steps from 18.83 s, +9.5e3 J by 18.86 s); the run stops before with status failed, the reason,
    the last time reached, and the time series kept up to it."""
    scene = _pendulum_20s(tmp_path)
    t0 = time.perf_counter()
    status = main(["run", str(scene), "--out", str(tmp_path / "out")])
    seconds = time.perf_counter() - t0
    assert status == 3
    assert "EnergyGrowthError" in capsys.readouterr().err
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    assert data["status"] == "failed"
    assert "energy grew beyond energy_tolerance = 0.1" in data["reason"] and "although Newton converged" in data["reason"]
    assert 10.0 < data["t"] < 19.0
    solver = data["solver"]
    assert not solver["converged"] and solver["t_end"] == data["t"]
    energy = solver["energy"]
    assert energy["tolerance"] == ENERGY_TOLERANCE
    assert 0 < energy["max_relative_growth"] <= ENERGY_TOLERANCE
    col = read_timeseries(tmp_path / "out" / "timeseries.csv")
    assert col["t"][-1] == data["t"]  # the last accepted state, written
    growth = col["E_total"] - col["E_total"][0]
    scale = energy["scale"]  # S at the last accepted state: the largest over the run (every step, not only rows)
    assert scale >= (col["E_kin"] + col["E_strain"] + np.abs(col["V_gravity"])).max()
    assert growth.max() <= ENERGY_TOLERANCE * scale  # no blow-up accepted (unmonitored it reaches 9.5e3 J)
    rejected = energy["exceeded"]  # the step that was not accepted: beyond the tolerance, after the last row
    assert rejected["t"] > data["t"] and rejected["relative"] > ENERGY_TOLERANCE
    assert rejected["growth"] == pytest.approx(rejected["relative"] * rejected["scale"])
    assert abs(growth[-1] - energy["growth"]) < 1e-9 * scale  # the monitor reports the series' drift
    print(f"pendulum 20 s through the CLI: stopped at t = {data['t']:.4f} s in {seconds:.1f} s")


def test_pendulum_blow_up_is_stopped_by_the_api():
    """The same through ``integrate``. Unmonitored (energy_tolerance None), every step until the blow-up
    converges while the energy explodes (the defect); monitored, EnergyGrowthError carries the last accepted
    state, before 19 s and before the blow-up. The Python reference step, started from the unmonitored run's
    state 0.3 s before the blow-up, is stopped by the same (shared) monitor."""
    _, asm, loads, cs = models.pendulum(ElementType("cable2d"), 16, MATERIAL, SECTION)
    settings = DynamicSettings(t_end=20.0, h=1e-3, rho_inf=1.0)
    account = EnergyAccount(asm, loads, cs)
    kept: list[tuple[float, np.ndarray, np.ndarray]] = []  # (t, q, v) every 0.1 s

    def keep(st, info):
        if not kept or st.t >= kept[-1][0] + 0.1 - 1e-9:
            kept.append((st.t, st.q.copy(), st.v.copy()))

    free = integrate(asm, loads, cs, dataclasses.replace(settings, energy_tolerance=None), account=account,
                     record=keep)
    assert free.energy is not None and free.energy["growth"] > 1e3  # thousands of joules from 7.6 J in play
    assert free.energy["max_relative_growth"] > 0.9
    t_blow = free.energy["t_max_growth"]  # in the blow-up: (H - H(0)) / S near 1
    assert t_blow < 19.0  # the defect is there
    t0 = time.perf_counter()
    with pytest.raises(EnergyGrowthError, match="energy grew beyond energy_tolerance") as err:
        integrate(asm, loads, cs, settings)
    seconds = time.perf_counter() - t0
    result = err.value.result
    assert not result.converged and result.compiled_step and 10.0 < result.state.t < min(t_blow, 19.0)
    assert result.energy is not None and result.energy["max_relative_growth"] <= ENERGY_TOLERANCE
    assert result.energy["growth"] < ENERGY_TOLERANCE * result.energy["scale"] < 1.0  # J: no blow-up accepted
    assert np.all(np.isfinite(result.state.q)) and np.all(np.isfinite(result.state.v))
    # the Python step from 0.3 s before the blow-up (its H(0): the energy there)
    t_start, q0, v0 = next(k for k in reversed(kept) if k[0] <= t_blow - 0.3)
    with pytest.raises(EnergyGrowthError) as err_python:
        integrate(asm, loads, cs, dataclasses.replace(settings, t_end=1.0, compiled=False), q0=q0, v0=v0)
    python = err_python.value.result
    assert not python.compiled_step and t_start + python.state.t < t_blow
    assert python.energy is not None and python.energy["max_relative_growth"] <= ENERGY_TOLERANCE
    print(f"pendulum 20 s through the API: blow-up at {t_blow:.2f} s unmonitored, stopped at "
          f"{result.state.t:.4f} s in {seconds:.1f} s; Python step from {t_start:.2f} s stopped at "
          f"{t_start + python.state.t:.4f} s")


def _free_cable(n_el: int = 4) -> tuple[Assembly, np.ndarray]:
    """The free_flight cable: no joints, no loads; spinning at 3 rad/s and translating (its rigid velocity)."""
    mesh = straight_line(ElementType("cable2d"), [0.0, 0.0], [1.0, 0.0], n_el, MATERIAL, SECTION)
    return Assembly(mesh, np.zeros(mesh.n_dof, bool)), rigid_velocity(mesh, 3.0, (0.5, 0.0), (0.3, -0.2))


@pytest.mark.parametrize("compiled", [True, False])
def test_free_flight_passes_and_the_monitor_reports_the_drift(compiled):
    """An undamped free elastic cable, rho_inf = 1, h = 5e-4 s: the monitor lets it through (the default
    tolerance), and the drift it reports is that of E_kin + E_strain measured independently (no loads, no joints:
    H = T + U); here the energy only falls, so the largest relative gain is 0."""
    asm, v0 = _free_cable()
    M = asm.mass_matrix()
    states = []
    r = integrate(asm, None, None, DynamicSettings(t_end=1.0, h=5e-4, rho_inf=1.0, compiled=compiled), v0=v0,
                  record=lambda st, info: states.append((st.t, st.q.copy(), st.v.copy())))
    assert r.converged and r.energy is not None and r.energy["tolerance"] == ENERGY_TOLERANCE
    H = np.array([0.5 * v @ (M @ v) + asm.strain_energy(q) for _, q, v in states])
    drift = H - H[0]
    assert r.energy["initial"] == pytest.approx(H[0], rel=1e-14)
    assert r.energy["growth"] == pytest.approx(drift[-1], rel=1e-9, abs=1e-14 * H[0])
    assert r.energy["scale"] == pytest.approx(H.max(), rel=1e-14)
    relative = np.where(drift > 0, drift, 0) / np.maximum.accumulate(H)
    assert r.energy["max_relative_growth"] == pytest.approx(relative.max(), abs=1e-15)
    assert -1e-4 < drift.min() / H[0] and drift[-1] < 0  # a legitimate O(h^2) drift, far below the tolerance


def test_monitor_catches_a_drift_above_a_tight_tolerance():
    """The pendulum's energy rises a little above H(0) between 1.02 and 1.1 s (1.6e-8 of S at most): with a
    tolerance below that, the monitor stops at the first step whose gain, measured independently from the
    recorded states, exceeds it, and reports that step (the compiled step: the Python one takes 10 ms a step
    here; the check is the same code, exercised on it by the tests above)."""
    _, asm, loads, cs = models.pendulum(ElementType("cable2d"), 16, MATERIAL, SECTION)
    settings = DynamicSettings(t_end=1.1, h=1e-3, rho_inf=1.0)
    account = EnergyAccount(asm, loads, cs)
    rows = []  # (t, H - H(0), S) every step
    scale = 0.0

    def keep(st, info):
        nonlocal scale
        e = account.energies(st.q, st.v, st.t)
        scale = max(scale, e.E_kin + e.E_strain + abs(e.V_gravity) + abs(e.W_joints))
        rows.append((st.t, e.E_total, scale))

    free = integrate(asm, loads, cs, dataclasses.replace(settings, energy_tolerance=None), account=account,
                     record=keep)
    assert free.energy is not None
    t, growth, S = np.array(rows).T
    relative = np.where(growth > 0, growth, 0) / np.where(S > 0, S, 1)
    assert free.energy["max_relative_growth"] == pytest.approx(relative.max(), rel=1e-9)
    assert free.energy["t_max_growth"] == t[np.argmax(relative)]
    tol = relative.max() / 2
    first = int(np.argmax(relative > tol))
    with pytest.raises(EnergyGrowthError) as err:
        integrate(asm, loads, cs, dataclasses.replace(settings, energy_tolerance=tol))
    stopped = err.value.result
    assert stopped.energy is not None and stopped.energy["max_relative_growth"] <= tol
    assert stopped.state.t == pytest.approx(t[first - 1], abs=1e-12)
    assert stopped.energy["exceeded"]["t"] == pytest.approx(t[first], abs=1e-12)
    assert stopped.energy["exceeded"]["relative"] == pytest.approx(relative[first], rel=1e-9)


def test_booked_gravity_potential_is_the_analytic_one():
    """A stiff free cable falling from rest under gravity (constant acceleration: generalized-alpha is exact for
    it): the booked V_gravity is -m g^2 t^2 / 2 (the centre of mass falls g t^2 / 2), E_kin its opposite, and
    the monitor sees no growth."""
    stiff = Material(E=2e11, nu=0.0, rho=7850.0)
    mesh = straight_line(ElementType("cable2d"), [0.0, 0.0], [1.0, 0.0], 4, stiff, SECTION)
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    loads = LoadSet(mesh)
    g = 9.81
    loads.add_gravity([0.0, -g])
    account = EnergyAccount(asm, loads, None)
    t_end = 0.5
    r = integrate(asm, loads, None, DynamicSettings(t_end=t_end, h=1e-3, rho_inf=1.0), account=account)
    assert r.converged and r.energy is not None
    mass = stiff.rho * SECTION.height * SECTION.width * 1.0
    e = account.energies(r.state.q, r.state.v, r.state.t)
    analytic = -mass * g**2 * t_end**2 / 2
    assert e.V_gravity == pytest.approx(analytic, rel=1e-9)
    assert e.E_kin == pytest.approx(-analytic, rel=1e-9)
    assert abs(r.energy["growth"]) < 1e-9 * abs(analytic)
    assert r.energy["scale"] == pytest.approx(2 * abs(analytic), rel=1e-9)


@pytest.mark.parametrize("value", ["-0.1", "0.0", "nan", "inf", "1.5"])
def test_bad_energy_tolerance_names_the_key(tmp_path, value):
    """[solver] energy_tolerance must be a number in (0, 1]: the scene error names the key; ancfgen run exits 2."""
    text = (SCENES / "pendulum.toml").read_text().replace("[solver]\n", f"[solver]\nenergy_tolerance = {value}\n")
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SceneError, match=r"\[solver\.energy_tolerance\]"):
        Scene.from_toml(path)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2


@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf, 0.0, 1.5])
def test_bad_energy_tolerance_in_the_api(value):
    """DynamicSettings(energy_tolerance=...) outside (0, 1] (NaN too): a ValueError naming it."""
    asm, v0 = _free_cable(1)
    with pytest.raises(ValueError, match="energy_tolerance"):
        integrate(asm, None, None, DynamicSettings(t_end=1e-3, h=1e-3, energy_tolerance=value), v0=v0)


def test_scene_energy_tolerance_reaches_the_solver(tmp_path):
    """A scene's energy_tolerance is the run's, recorded in results.json (solver.energy.tolerance)."""
    scene = Scene.from_toml(_pendulum_20s(tmp_path, t_end=0.05, energy_tolerance=0.25))
    assert scene.solver.energy_tolerance == 0.25
    model = Model.from_scene(scene)
    assert model.scene.solver.energy_tolerance == 0.25
    assert main(["run", str(tmp_path / "pendulum_20s.toml"), "--out", str(tmp_path / "out")]) == 0
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    assert data["status"] == "converged" and data["solver"]["energy"]["tolerance"] == 0.25
