"""A pre-stressed start (issue 13 item 4): `[initial] static` (the static solution under named loads) and
`released` (loads that act in it only), on scenes/pluck.toml.

References: the static solver itself (the start is its solution), the equilibrium it is (a dynamic run under
the same loads stays there), the strain energy stored (conserved at rho_inf = 1 after the release), and the
modal picture of the release checked against the model's own eigenproblem.
"""

from __future__ import annotations

import copy
import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eigh

from ancfgen.model.loads import LoadSet
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.solvers.dynamics import integrate
from ancfgen.solvers.static import StaticSettings, solve_static

PLUCK = tomllib.loads(Path("scenes/pluck.toml").read_text())


def _run(data: dict) -> tuple[Model, np.ndarray, list[tuple[float, np.ndarray, np.ndarray]]]:
    model = Model.from_scene(Scene.from_dict(copy.deepcopy(data)))
    states: list[tuple[float, np.ndarray, np.ndarray]] = []
    result = integrate(model.assembly, model.loads, model.constraints, model.scene.solver, q0=model.q0,
                       v0=model.v0, record=lambda st, info: states.append((st.t, st.q.copy(), st.v.copy())))
    assert result.converged, result.message
    assert model.q0 is not None
    return model, model.q0, states


def test_the_start_is_the_static_solution_and_an_equilibrium():
    """Kept under its load (not released), the start is the static solve of the same load (solved here
    independently through the API) and the dynamic run stays there for 0.1 s: no displacement beyond 1e-9 of
    the deflection, no kinetic energy beyond 1e-15 of the strain energy stored (measured: 2e-15 m and 4e-22,
    the round-off of the static solve's residual)."""
    data = copy.deepcopy(PLUCK)
    data["initial"].pop("released")
    data["solver"]["t_end"] = 0.1
    model, q0, states = _run(data)
    loads = LoadSet(model.mesh, model.assembly.n_dof)
    loads.add_force(model.mesh.end_node, [0.0, -5.175])
    static = solve_static(model.assembly, loads, StaticSettings(), length_scale=1.0)
    np.testing.assert_allclose(q0, static.e, rtol=0, atol=1e-14)
    deflection = np.abs(q0 - model.e_ref).max()
    assert deflection > 5e-3  # the tip is 1 cm aside
    drift = max(np.abs(q - q0).max() for _, q, _ in states)
    M = model.assembly.mass_matrix()
    kinetic = max(0.5 * v @ (M @ v) for _, _, v in states) / model.assembly.strain_energy(q0)
    assert drift < 1e-9 * deflection and kinetic < 1e-15, (drift, kinetic)


def test_released_the_tip_swings_through_and_keeps_its_energy():
    """Released at t = 0: the stored strain energy U_0 = the work of the static load (P u_tip / 2 to the
    nonlinearity of a 1 % deflection) is conserved at rho_inf = 1 (E_kin + E_strain within 1e-5 of U_0);
    the tip vibrates as the modes of the start: at T_1 / 2 it is at -s_1 u_0 plus what the other modes add,
    at most (1 - s_1) u_0 -- T_1 and the first mode's share s_1 of the start from the model's own K and M.
    Measured: U_0 = P u_tip / 2 (1 - 5.2e-5), energy error 7.3e-7 U_0, the tip at -0.956 u_0 at T_1 / 2
    (s_1 = 0.9707)."""
    model, q0, states = _run(PLUCK)
    asm, free = model.assembly, model.assembly.free
    M_full = asm.mass_matrix()
    U0 = asm.strain_energy(q0)
    tip = model.mesh.dof(model.mesh.end_node, "r", 1)
    u0 = q0[tip] - model.e_ref[tip]
    assert U0 == pytest.approx(5.175 * abs(u0) / 2, rel=1e-3)
    worst = max(abs(0.5 * v @ (M_full @ v) + asm.strain_energy(q) - U0) for _, q, v in states)
    assert worst < 1e-5 * U0, worst / U0
    K = asm.internal(asm.e_ref)[1].toarray()
    M = M_full[free][:, free].toarray()
    w2, modes = eigh(K, M)
    d0 = (q0 - model.e_ref)[free]
    k = list(free).index(tip)
    share = modes[k, 0] * (modes[:, 0] @ (M @ d0)) / d0[k]
    half = math.pi / math.sqrt(w2[0])
    t, y = np.array([(s[0], s[1][tip] - model.e_ref[tip]) for s in states]).T
    at_half = np.interp(half, t, y)
    assert 0.9 < share < 1 and abs(at_half + share * u0) <= (1 - share) * abs(u0), (at_half / u0, share)


@pytest.mark.parametrize("change, key, why", [
    (lambda d: d["initial"].update(static=["push"]), "initial.static",
     r"no \[\[load\]\] is named 'push'; the named ones: \['pull'\]"),
    (lambda d: d["initial"].update(released=["other"]), "initial.released", "'other' is not among initial.static"),
    (lambda d: d["load"].append(dict(d["load"][0])), "load[1].name", "duplicate load name 'pull'"),
    (lambda d: d["initial"].update(angular_velocity=1.0), "initial.angular_velocity",
     "a rigid rotation of a pre-stressed start"),
    (lambda d: d.update(fix=[], joint=[{"kind": "clamp", "node": 0}]), "initial.static",
     "the static start holds \\[\\[fix\\]\\] coordinates only"),
    (lambda d: d.update(solver={"kind": "static"}), "initial",
     r"an initial state \(a rigid motion, a pre-stressed start\) needs a dynamic analysis"),
])
def test_bad_static_starts_name_the_key(change, key, why):
    data = copy.deepcopy(PLUCK)
    change(data)
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(data)


def test_a_start_that_does_not_converge_is_an_error_naming_the_key():
    """A pull far beyond what the load stepping can follow (h_min reached) is refused when the model is built,
    naming [initial.static] and the solver's reason."""
    data = copy.deepcopy(PLUCK)
    data["load"][0]["value"] = [0.0, -5.175e9]
    data["fix"] = [{"node": 0, "coordinates": ["r"]}]  # a pin: the load swings it round, the tangent singular
    with pytest.raises(SceneError, match=r"\[initial\.static\] the static start under \['pull'\] did not converge"):
        Model.from_scene(Scene.from_dict(data))
