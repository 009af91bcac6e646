"""J2 plasticity with plastic cells (symbolic/plasticity.py; laws j2 and j2_thesis) against closed forms computed
here.

1. Uniaxial stress, displacement-controlled, on one brick held on three symmetry planes (the state is
   homogeneous: every cell sees the same strain): loading past yield and unloading to zero force against the
   closed form of the additive Green-strain split, E^p_11 = (E_11 - sigma_y / E) / (1 + H / E), S_11 = sigma_y +
   H E^p_11, E_22 = -nu S_11 / E - E^p_11 / 2 (plastic incompressibility), to round-off; the plastic work
   sum w dV S : dE^p against the return's own, sum of (sigma_y + H alpha_n+1) d alpha over the steps (sigma_y E^p
   without hardening); both laws, perfect and hardening.
2. Pure bending of a bar of 27-node bricks (nu = 0, the end face loaded by the linear stress of a moment M, the
   root face on a symmetry plane, so the curvature is uniform) against the moment-curvature relation of the
   elastic-perfectly plastic rectangle, kappa / kappa_e = 1 / sqrt(3 - 2 M / M_e) (M_e = sigma_y b h^2 / 6,
   kappa_e = 2 sigma_y / (E h)), and unloading to the residual curvature kappa - M / (E I) (elastic unloading,
   no reverse yield below 2 M_e); the error falls with the mesh through the height (measured -2.96 %, -0.62 %,
   -0.47 % at M = 1.4 M_e on 1 x 1 x 2, 1 x 1 x 4, 2 x 1 x 8 elements with 3 x 3 x 8 cells each).
3. The consistent return converges quadratically, the thesis's per-iteration update linearly: Newton iterations.
4. The tangent of a plastic state (fixed committed history) is the derivative of the forces (Taylor, slope 2).
5. Scenes: the plastic cantilever yields at the clamp only and its state reads back (a restart); a dynamic run's
   energy balance with the plastic work closes as the step falls.
"""

from __future__ import annotations

import dataclasses
import json
import tempfile
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ancfgen.cli import main
from ancfgen.kernels.variants import OptionError
from ancfgen.model import volume
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.scene import Scene
from ancfgen.scene.build import Model
from ancfgen.scene.schema import DynamicAnalysis, FaceLoad
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.study.run import run_scene

E_MOD, NU, SIGMA_Y = 2.0e11, 0.3, 2.5e8
ONE_STEP = StaticSettings(initial_step=1.0, max_step=1.0)


def _uniaxial_model(law: str, hardening: float):
    el = ElementType("brick8", law=law)
    m = volume.volume_mesh(el, volume.box(1.0, 1.0, 1.0), 1, 1, 1,
                           Material(E_MOD, NU, 7800.0, law=law, sigma_y=SIGMA_Y, H_iso=hardening))
    fixed = np.zeros(m.n_dof, bool)
    for face in ("x0", "y0", "z0"):
        fixed[volume.face_dofs(m, face, "symmetry")] = True
    pulled = [m.dof(int(k), "r", 0) for k in m.face_nodes("x1").ravel()]
    fixed[pulled] = True
    return m, Assembly(m, fixed), pulled


def _stretch(m, asm, pulled, e, strain):
    """Solve with the pulled face at Green strain E_11 = ``strain``; returns (e, Newton iterations)."""
    e = e.copy()
    e[pulled] = np.sqrt(1 + 2 * strain)
    r = solve_static(asm, LoadSet(m), ONE_STEP, e0=e)
    assert r.converged, r.message
    return r.e, r.newton_iterations


@pytest.mark.parametrize("law", ["j2", "j2_thesis"])
@pytest.mark.parametrize("hardening", [0.0, 0.05 * E_MOD])
def test_uniaxial_loading_and_unloading_are_the_closed_form(law, hardening):
    m, asm, pulled = _uniaxial_model(law, hardening)
    e = m.e_ref
    strains = np.linspace(0.0, 5 * SIGMA_Y / E_MOD, 11)[1:]
    for strain in strains:
        e, _ = _stretch(m, asm, pulled, e, strain)
    ep = (strain - SIGMA_Y / E_MOD) / (1 + hardening / E_MOD)
    # the return's plastic work per step, S_11 dE^p_11 with S_11 at the step's end (backward Euler)
    alpha = np.maximum(0.0, (np.concatenate([[0.0], strains]) - SIGMA_Y / E_MOD) / (1 + hardening / E_MOD))
    work = np.sum((SIGMA_Y + hardening * alpha[1:]) * np.diff(alpha))
    s11 = SIGMA_Y + hardening * ep
    e22 = -NU * s11 / E_MOD - ep / 2
    force = asm.internal_full(e)[pulled].sum()
    assert force == pytest.approx(np.sqrt(1 + 2 * strain) * s11, rel=1e-10)  # P_11 = F_11 S_11 on a unit area
    lateral = m.node_values(e)[m.face_nodes("y1").ravel(), 0, 1]
    np.testing.assert_allclose(lateral, np.sqrt(1 + 2 * e22), rtol=1e-12)
    committed = asm.history.committed.reshape(-1, 7)
    np.testing.assert_allclose(committed[:, :3], np.tile([ep, -ep / 2, -ep / 2], (len(committed), 1)), rtol=1e-10)
    assert asm.history.plastic_work == pytest.approx(work, rel=1e-9)  # sigma_y ep for H = 0
    # unloading to E = E^p: no elastic strain, no force, the plastic strain kept
    e, _ = _stretch(m, asm, pulled, e, ep)
    assert abs(asm.internal_full(e)[pulled].sum()) < 1e-9 * s11
    np.testing.assert_allclose(asm.history.committed.reshape(-1, 7)[:, 0], ep, rtol=1e-10)
    np.testing.assert_allclose(m.node_values(e)[m.face_nodes("y1").ravel(), 0, 1], np.sqrt(1 - ep), rtol=1e-12)


def test_the_consistent_return_converges_quadratically_and_the_thesis_update_linearly():
    """Newton iterations per stretch increment past yield, measured 4 (consistent) against 14 (thesis)."""
    counts = {}
    for law in ("j2", "j2_thesis"):
        m, asm, pulled = _uniaxial_model(law, 0.0)
        e, total = m.e_ref, []
        for strain in np.linspace(0.0, 5 * SIGMA_Y / E_MOD, 11)[1:]:
            e, its = _stretch(m, asm, pulled, e, strain)
            total.append(its)
        counts[law] = total[3:]  # the plastic increments
    assert max(counts["j2"]) <= 5
    assert min(counts["j2_thesis"]) >= 2 * max(counts["j2"])


def test_the_tangent_of_a_plastic_state_is_the_derivative_of_its_forces():
    """At a committed plastic state (E^p = (1, -1/2, -1/2) 1e-3, alpha = 1e-3 in every cell) and a further,
    non-proportional trial step that yields every cell again."""
    m, _, _ = _uniaxial_model("j2", 0.02 * E_MOD)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    asm.history.committed[..., :3] = [1e-3, -5e-4, -5e-4]
    asm.history.committed[..., 6] = 1e-3
    asm.history.restore()
    rng = np.random.default_rng(3)
    stretch = np.diag([np.sqrt(1 + 6 * SIGMA_Y / E_MOD), 1.0, 1.0])
    e = (m.e_ref.reshape(-1, 3) @ stretch.T).ravel() + 2e-4 * rng.standard_normal(m.n_dof)
    returned = asm.history.returned(e)
    assert (returned[..., 6] > asm.history.committed[..., 6]).all()  # every cell yields in this step
    d = rng.standard_normal(m.n_dof)
    Q, K, _ = asm.internal(e)
    hs = [1e-6 / 2**k for k in range(5)]
    rq = [np.linalg.norm(asm.internal(e + h * d, tangent=False)[0] - Q - h * (K @ d)) for h in hs]
    assert 1.9 < np.polyfit(np.log(hs), np.log(rq), 1)[0] < 2.1, rq
    assert np.allclose((K - K.T).toarray(), 0, atol=1e-12 * abs(K).max())


E_BEND, SY_BEND, L, B, H = 2.0e11, 2.5e7, 1.0, 0.05, 0.1


@pytest.fixture(scope="module")
def bending():
    """A bar of 27-node bricks (x along L, y the width B, z the height H) with uniform curvature under an end
    moment: (assembly, mesh, solve(M, e0, factors) -> (e, curvature))."""
    el = ElementType("brick27", law="j2", quadrature={"plastic": [3, 3, 8]})
    m = volume.volume_mesh(el, volume.box(L, B, H), 2, 1, 8, Material(E_BEND, 0.0, 7800.0, law="j2",
                                                                      sigma_y=SY_BEND))
    fixed = np.zeros(m.n_dof, bool)
    fixed[volume.face_dofs(m, "x0", "symmetry")] = True  # the root section stays plane, free to contract
    n0, n1 = m.node_at(0.0, 0.0, 0.0), m.node_at(0.0, B, 0.0)
    fixed[[m.dof(n0, "r", 1), m.dof(n0, "r", 2), m.dof(n1, "r", 2)]] = True  # no rigid motion
    asm = Assembly(m, fixed)
    face = m.face_nodes("x1").ravel()
    inertia = B * H**3 / 12

    def solve(moment, e0=None, factors=(0.0, 1.0)):
        loads = LoadSet(m)
        loads.add_vector(volume.face_load(m, "x1", traction=lambda p: np.stack(
            [-moment * (p[:, 2] - H / 2) / inertia, 0 * p[:, 0], 0 * p[:, 0]], axis=1)))
        r = solve_static(asm, loads, StaticSettings(initial_step=0.25, max_step=0.25), e0=e0, length_scale=L,
                         factors=factors)
        assert r.converged, r.message
        slope = np.polyfit(m.nodes[face, 0, 2], m.node_values(r.e)[face, 0, 0], 1)[0]
        return r.e, -slope / L  # u_x = -theta (z - H/2), theta = kappa L

    return asm, m, solve


def test_moment_curvature_and_residual_curvature_of_the_elastic_perfectly_plastic_rectangle(bending):
    asm, _, solve = bending
    Me, ke = SY_BEND * B * H**2 / 6, 2 * SY_BEND / (E_BEND * H)
    _, elastic = solve(0.9 * Me)  # the model's own elastic compliance (its cells integrate E I to 6e-4)
    assert not asm.history.plastic_points().any() and abs(elastic / (0.9 * ke) - 1) < 1e-3
    ratio = 1.4
    e, kappa = solve(ratio * Me)
    exact = ke / np.sqrt(3 - 2 * ratio)
    assert abs(kappa / exact - 1) < 1e-2  # measured -0.47 %
    assert asm.history.plastic_points().any()
    _, residual = solve(ratio * Me, e0=e, factors=(1.0, 0.0))
    # the unloading is elastic, to the geometric nonlinearity of the turned section, (kappa L)^2 = 3e-5 (measured
    # 1.3e-5 of kappa)
    assert abs(residual - (kappa - elastic * ratio / 0.9)) < (kappa * L) ** 2 * kappa
    assert abs(residual / (exact - ratio * ke) - 1) < 3e-2  # against the analytic one: measured -1.1 %


def test_bad_plastic_input_is_an_error_naming_the_key():
    el = ElementType("brick8", law="j2")
    with pytest.raises(ValueError, match="sigma_y = 0.0 must be > 0"):
        volume.volume_mesh(el, volume.box(1.0, 1.0, 1.0), 1, 1, 1, Material(E_MOD, NU, 1.0, law="j2"))
    with pytest.raises(ValueError, match="H_iso = -1.0 must be >= 0"):
        volume.volume_mesh(el, volume.box(1.0, 1.0, 1.0), 1, 1, 1,
                           Material(E_MOD, NU, 1.0, law="j2", sigma_y=1.0, H_iso=-1.0))
    with pytest.raises(OptionError, match="law"):  # a plate has no history term
        ElementType("plate3443", law="j2")
    with pytest.raises(ValueError, match="sigma_y = 1.0 is a constant of the law j2"):
        volume.volume_mesh(ElementType("brick8"), volume.box(1.0, 1.0, 1.0), 1, 1, 1,
                           Material(E_MOD, NU, 1.0, sigma_y=1.0))


SCENES = Path(__file__).resolve().parents[1] / "scenes"


def test_the_plastic_cantilever_scene_yields_at_the_root_and_writes_its_state(tmp_path):
    """scenes/plastic_cantilever.toml (P = 1.35 P_e): the plastic cells are in the elements near the clamp only,
    and history.npz reads back into a fresh model (a restart) with the same state."""
    assert main(["run", str(SCENES / "plastic_cantilever.toml"), "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "results.json").read_text())
    plastic = result["plasticity"]
    assert plastic["plastic_points"] > 0 and plastic["plastic_work"] > 0
    model = Model.from_scene(Scene.from_toml(SCENES / "plastic_cantilever.toml"))
    history = model.assembly.history
    history.load(tmp_path / "history.npz")
    # the outer fibres yield where the moment P (L - x) exceeds M_e, x < L (1 - 1 / 1.35) = 0.26 L: in the
    # elements at the clamp, none from x = 0.375 L on (elements of 0.125 L)
    n_x = model.scene.elements[0]
    column = np.arange(model.mesh.n_elements) % n_x
    yielded = history.plastic_points().any(axis=1)
    assert yielded[column == 0].all() and not yielded[column >= 3].any()
    assert history.plastic_work == pytest.approx(plastic["plastic_work"], rel=1e-15)
    with pytest.raises(ValueError, match="a saved state of"):
        Model.from_scene(_with(SCENES / "plastic_cantilever.toml", {"mesh": {"elements": [4, 1, 2]}})
                         ).assembly.history.load(tmp_path / "history.npz")


def _with(path: Path, changes: dict) -> Scene:
    data = tomllib.loads(path.read_text())
    for table, values in changes.items():
        data[table] = {**data.get(table, {}), **values}
    return Scene.from_dict(data, source=str(path))


def _dynamic(h: float, law: str = "j2") -> np.ndarray:
    """A clamped bar of 27-node bricks under a suddenly applied tip traction of 1.15 P_e, 20 ms (the columns of
    its timeseries.csv)."""
    scene = _with(SCENES / "plastic_cantilever.toml", {
        "mesh": {"elements": [4, 1, 1]}, "element": {"quadrature": {"plastic": [3, 3, 4]}},
        "material": {"rho": 7800.0, "law": law}, "output": {"plot": False}})
    data = dataclasses.replace(scene, loads=(FaceLoad("x1", (0.0, 0.0, 4.0e6)),), sensors=(),
                               solver=DynamicAnalysis(t_end=0.02, h=h, rho_inf=1.0))
    out = Path(tempfile.mkdtemp())
    run_scene(data, out)
    rows = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    return {name: rows[:, i] for i, name in enumerate(header)}


def test_a_dynamic_plastic_run_closes_its_energy_balance_as_the_step_falls():
    """E_kin + E_strain (stored) + D_plastic - W_loads: its largest change over the run, relative to the work
    done, falls with h (measured 1.9e-4, 6.8e-5 at h = 1e-4, 5e-5 s) while the plastic work stays about a third
    of it."""
    errors = []
    for h in (1e-4, 5e-5):
        col = _dynamic(h)
        errors.append(np.abs(col["E_total"] - col["E_total"][0]).max() / col["W_loads"][-1])
        assert 0.2 < col["D_plastic"][-1] / col["W_loads"][-1] < 0.5
    assert errors[1] < errors[0] / 2 and errors[1] < 1e-4, errors


def test_the_thesis_update_is_refused_in_dynamics():
    with pytest.raises(ValueError, match="j2_thesis"):
        _dynamic(1e-4, law="j2_thesis")
