"""Section forces, strains and stresses as sensors (issue 13 item 5): `[[sensor]] quantity = "section" |
"strain" | "stress"` (ancfgen.model.readouts).

References, each computed here by another route than the readout's:

- statics: the section forces at a node balance the loads beyond it, n = sum F and m = sum M + (r_F - r) x F
  at the solved positions, with the node's frame read off its gradients here (scipy's polar decomposition);
- a homogeneous uniaxial stress state set by hand: N = A lambda E E_11, the strain E_11 and the Cauchy stress
  lambda E E_11 in closed form;
- the linear cantilever of Euler-Bernoulli: M(s) = -P (L - s), sigma = -M y / I at a fibre;
- rigid rotations of a deformed state leave every readout unchanged (its components are in the section frame).
"""

from __future__ import annotations

import copy
import csv
import json
import math

import numpy as np
import pytest
from scipy.linalg import polar
from scipy.spatial.transform import Rotation

from ancfgen.kernels.variants import variant_info
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene
from ancfgen.study.run import run_scene

E, NU, H, W = 2e11, 0.3, 0.05, 0.03
EI = E * W * H**3 / 12


def _cantilever(variant: str, loads: list[dict], sensors: list[dict], n_el: int = 6, law: str | None = None,
                section: dict | None = None, kind: str = "static") -> dict:
    dim = variant_info(variant).dim
    material = {"E": E, "nu": NU, "rho": 7800.0} | ({"law": law} if law else {})
    return {"name": "readouts", "geometry": {"kind": "line", "start": [0.0] * dim, "end": [1.0] + [0.0] * (dim - 1)},
            "mesh": {"elements": n_el}, "element": {"variant": variant}, "material": material,
            "section": section or {"shape": "rectangle", "height": H, "width": W},
            "fix": [{"node": 0, "kind": "clamp"}], "load": loads, "sensor": sensors,
            "solver": {"kind": kind, "initial_step": 0.25} if kind == "static" else {"kind": kind},
            "output": {"plot": False}}


def _solve(data: dict) -> tuple[Model, np.ndarray]:
    model = Model.from_scene(Scene.from_dict(copy.deepcopy(data)))
    result = model.solve()
    assert result.converged, result.message
    return model, result.e


def _vector(model: Model, e: np.ndarray, node: int, name: str) -> np.ndarray:
    mesh = model.mesh
    return e[[mesh.dof(node, name, i) for i in range(mesh.element.dim)]]


def _frame(model: Model, e: np.ndarray, node: int) -> np.ndarray:
    """The current section frame of a node of a straight beam along x (columns d_1, d_2(, d_3)), computed here:
    planar, the tangent of the node's slope r_x (or its fibre r_y turned by -90 degrees, or the angle theta);
    spatial, the polar factor of [a_i] [abar_i]^-1 of its gradients (r_x, or r_y x r_z, then r_y, r_z)."""
    el, mesh = model.mesh.element, model.mesh
    names = el.node_vectors
    if el.dim == 2:
        if "theta" in el.components:
            angle = e[mesh.dof(node, "r", el.components.index("theta"))]
        elif "r_x" in names:
            angle = math.atan2(*_vector(model, e, node, "r_x")[::-1])
        else:
            r_y = _vector(model, e, node, "r_y")
            angle = math.atan2(-r_y[0], r_y[1])
        return np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    gradients = [_vector(model, e, node, v) for v in ("r_y", "r_z")]
    first = _vector(model, e, node, "r_x") if "r_x" in names else np.cross(*gradients)
    return polar(np.stack([first, *gradients], axis=1))[0]  # the reference [abar_i] is the identity


def _beyond(model: Model, e: np.ndarray, node: int, loads: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """The resultant (n, m about the node) of the nodal loads beyond ``node`` (its own loads count beyond it,
    node 0's do not), at the solved positions; a spatial cable's moment without its part along the current
    tangent (it takes none: ancfgen.model.loads)."""
    dim = model.mesh.element.dim
    r = np.pad(_vector(model, e, node, "r"), (0, 3 - dim))
    n, m = np.zeros(3), np.zeros(3)
    for ld in loads:
        at = model.scene.node_index(ld["node"])
        if at < node or (node == 0 and at == 0):
            continue
        if ld["kind"] == "force":
            F = np.pad(np.array(ld["value"], float), (0, 3 - dim))
            n += F
            m += np.cross(np.pad(_vector(model, e, at, "r"), (0, 3 - dim)) - r, F)
        elif dim == 2:
            m += [0.0, 0.0, ld["value"]]
        else:
            M = np.array(ld["value"], float)
            if "r_y" not in model.mesh.element.node_vectors:  # a cable: the part along its tangent does no work
                t = _vector(model, e, at, "r_x") / np.linalg.norm(_vector(model, e, at, "r_x"))
                M -= (M @ t) * t
            m += M
    return n[:dim], (m[2:] if dim == 2 else m)


TIP_LOADS = {  # large deflection: tip forces of the order of EI / L^2, moments of the order of EI / L (planar: on the
    # node's slope; spatial: on its frame of gradients, whose generalized forces carry exactly M as the moment of
    # a rigid virtual rotation, ancfgen.symbolic.loads)
    "cable2d": [{"kind": "force", "node": -1, "value": [0.0, -2 * EI]}, {"kind": "moment", "node": -1, "value": EI}],
    "cable2d_shear": [{"kind": "force", "node": -1, "value": [0.0, -2 * EI]},
                      {"kind": "moment", "node": -1, "value": EI}],
    "beam2d_full": [{"kind": "force", "node": -1, "value": [0.3 * EI, -2 * EI]},
                    {"kind": "moment", "node": -1, "value": EI}, {"kind": "force", "node": 3, "value": [0.0, EI]}],
    "beam2d_linear": [{"kind": "force", "node": -1, "value": [0.3 * EI, -2 * EI]},
                      {"kind": "moment", "node": -1, "value": EI, "vector": "r_y"}],
    "beam2d_svq": [{"kind": "force", "node": -1, "value": [0.3 * EI, -2 * EI]},
                   {"kind": "moment", "node": -1, "value": EI}],
    "geb2d": [{"kind": "force", "node": -1, "value": [0.3 * EI, -2 * EI]}, {"kind": "moment", "node": -1, "value": EI}],
    "geb2d_quadratic": [{"kind": "force", "node": -1, "value": [0.3 * EI, -2 * EI]},
                        {"kind": "moment", "node": -1, "value": EI}],
    "cable3d": [{"kind": "force", "node": -1, "value": [0.0, -EI, EI]},
                {"kind": "moment", "node": -1, "value": [0.0, 0.3 * EI, 0.2 * EI]}],
    "beam3243": [{"kind": "force", "node": -1, "value": [0.2 * EI, -EI, EI]},
                 {"kind": "force", "node": 2, "value": [0.0, 0.0, -EI]},
                 {"kind": "moment", "node": -1, "value": [0.5 * EI, 0.2 * EI, 0.0]}],
    "beam3333": [{"kind": "force", "node": -1, "value": [0.2 * EI, -EI, EI]},
                 {"kind": "moment", "node": -1, "value": [0.5 * EI, 0.2 * EI, -0.3 * EI]}],
}


@pytest.mark.parametrize("variant", sorted(TIP_LOADS))
def test_section_forces_at_nodes_balance_the_loads_beyond(variant):
    """Every line variant, large deflection: at each element end, the nodal section forces (the internal forces
    of the element before the node) equal the resultant of the loads beyond it to 1e-9 of the load scale, in
    the node's frame computed here; cable3d (no torsion, no section frame): N, |Q| and |M|."""
    loads = TIP_LOADS[variant]
    info = variant_info(variant)
    n_el = 6
    ends = list(range(0, n_el * (info.n_nodes - 1) + 1, info.n_nodes - 1))
    sensors = [{"name": f"n{k}", "node": k, "quantity": "section"} for k in ends]
    model, e = _solve(_cantilever(variant, loads, sensors, n_el))
    values = model.sensors(e)
    scale = 2 * EI
    for k in ends:
        reading = values[f"n{k}"]
        assert reading["node"] == k and reading["quantity"] == "section"
        value = np.array(reading["value"])
        n_ref, m_ref = _beyond(model, e, k, loads)
        dim = info.dim
        if variant == "cable3d":
            t = _vector(model, e, k, "r_x") / np.linalg.norm(_vector(model, e, k, "r_x"))
            assert reading["components"] == ["N", "Q", "M"]
            assert value[0] == pytest.approx(n_ref @ t, abs=1e-9 * scale)
            assert value[1] == pytest.approx(np.linalg.norm(n_ref - (n_ref @ t) * t), abs=1e-9 * scale)
            assert value[2] == pytest.approx(np.linalg.norm(m_ref), abs=1e-9 * scale)
            assert abs(m_ref @ t) < 1e-9 * scale  # no torsion
            continue
        d = _frame(model, e, k)
        np.testing.assert_allclose(value[:dim], d.T @ n_ref, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(value[dim:], m_ref if dim == 2 else d.T @ m_ref, rtol=0, atol=1e-9 * scale)
        assert reading["components"] == (["N", "Q", "M"] if dim == 2 else ["N", "Q_y", "Q_z", "M_t", "M_y", "M_z"])


def _uniaxial(model: Model, stretch: float) -> tuple[np.ndarray, float, float]:
    """The coordinates of a homogeneous uniaxial St. Venant-Kirchhoff stress state of a straight beam along x:
    F = diag(lambda, mu, mu) with E_22 = E_33 = -nu E_11 (traction-free sides); E_11 and S_11 = E E_11."""
    dim = model.mesh.element.dim
    E11 = (stretch**2 - 1) / 2
    lateral = math.sqrt(1 - 2 * NU * E11)
    F = np.diag([stretch] + [lateral] * (dim - 1))
    nodes = model.mesh.nodes.copy()
    nodes[..., :dim] = model.mesh.nodes[..., :dim] @ F.T
    return nodes.reshape(-1), E11, E * E11


@pytest.mark.parametrize("variant, section", [
    ("beam3243", {"shape": "rectangle", "height": H, "width": W}),
    ("beam3243", {"shape": "circle", "diameter": H}),
    ("beam3333", {"shape": "rectangle", "height": H, "width": W}),
])
def test_a_homogeneous_stretch_gives_the_closed_form_resultants_and_stresses(variant, section):
    """lambda = 1.3 on St. Venant-Kirchhoff (3D) with traction-free sides: at nodes and stations alike,
    N = A lambda E E_11 (P_11 = lambda S_11 over the reference area), no shear force or moment; the strain
    sensor's E_11 and E_22 = -nu E_11; the stress sensor's Cauchy S_11 = F_11 S_11 F_11 / J, the others 0;
    to 1e-12."""
    sensors = [{"name": "root", "node": 0, "quantity": "section"}, {"name": "mid", "at": [0.41], "quantity": "section"},
               {"name": "strain", "at": [0.7, 0.01, -0.005], "quantity": "strain"},
               {"name": "stress", "at": [0.7, 0.01, -0.005], "quantity": "stress"}]
    model = Model.from_scene(Scene.from_dict(_cantilever(variant, [], sensors, 4, section=section)))
    q, E11, S11 = _uniaxial(model, 1.3)
    values = {k: np.array(v["value"]) for k, v in model.sensors(q).items()}
    area = H * W if section["shape"] == "rectangle" else math.pi * H**2 / 4
    N = area * 1.3 * S11
    lateral = math.sqrt(1 - 2 * NU * E11)
    for name in ("root", "mid"):
        np.testing.assert_allclose(values[name], [N, 0, 0, 0, 0, 0], rtol=0, atol=1e-12 * N)
    np.testing.assert_allclose(values["strain"], [E11, -NU * E11, -NU * E11, 0, 0, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(values["stress"], [1.3 * S11 / lateral**2, 0, 0, 0, 0, 0], rtol=0, atol=1e-12 * S11)


def test_the_cable_bending_moment_and_fibre_stress_follow_euler_bernoulli():
    """cable2d, a small tip load (linear: the cubic element holds the exact cubic deflection): at stations,
    N = 0 and M(s) = -P (L - s), at the top fibre sigma = E (eps - y kappa) = -M y / I; to 1e-6 (the
    geometric nonlinearity of P L^2 / EI = 1e-5)."""
    P = 1e-5 * EI
    stations = [0.0, 0.3, 0.5, 0.77, 1.0]
    sensors = ([{"name": f"s{i}", "at": [s], "quantity": "section"} for i, s in enumerate(stations)]
               + [{"name": f"f{i}", "at": [s, H / 2], "quantity": "stress"} for i, s in enumerate(stations)]
               + [{"name": f"e{i}", "at": [s, H / 2], "quantity": "strain"} for i, s in enumerate(stations)])
    model, e = _solve(_cantilever("cable2d", [{"kind": "force", "node": -1, "value": [0.0, -P]}], sensors, 4))
    values = model.sensors(e)
    for i, s in enumerate(stations):
        N, M = values[f"s{i}"]["value"]
        assert values[f"s{i}"]["components"] == ["N", "M"]
        assert abs(N) < 1e-12 * E * H * W  # EA eps at the solution's round-off (and P theta ~ 3e-6 P)
        assert M == pytest.approx(-P * (1 - s), abs=1e-6 * P)
        sigma_ref = P * (1 - s) * (H / 2) / (W * H**3 / 12)
        assert values[f"f{i}"]["value"][0] == pytest.approx(sigma_ref, abs=1e-6 * P * H / (W * H**3 / 12))
        assert values[f"e{i}"]["value"][0] == pytest.approx(sigma_ref / E, abs=1e-6 * P * H / EI)


FRAME_CASES = {
    "cable2d": [{"name": "n", "node": 2, "quantity": "section"}, {"name": "s", "at": [0.4], "quantity": "section"},
                {"name": "f", "at": [0.4, 0.01], "quantity": "stress"}],
    "beam2d_full": [{"name": "n", "node": 2, "quantity": "section"}, {"name": "s", "at": [0.4], "quantity": "section"},
                    {"name": "f", "at": [0.4, 0.01], "quantity": "stress"},
                    {"name": "e", "at": [0.4, -0.02], "quantity": "strain"}],
    "beam3243": [{"name": "n", "node": 2, "quantity": "section"}, {"name": "s", "at": [0.4], "quantity": "section"},
                 {"name": "f", "at": [0.4, 0.01, 0.01], "quantity": "stress"},
                 {"name": "e", "at": [0.4, -0.02, 0.01], "quantity": "strain"}],
    "beam3333": [{"name": "n", "node": 2, "quantity": "section"}, {"name": "s", "at": [0.4], "quantity": "section"},
                 {"name": "f", "at": [0.4, 0.01, 0.01], "quantity": "stress"}],
    "cable3d": [{"name": "n", "node": 2, "quantity": "section"}, {"name": "s", "at": [0.4], "quantity": "section"}],
}


@pytest.mark.parametrize("variant", sorted(FRAME_CASES))
def test_readouts_do_not_change_under_a_rigid_rotation_of_a_deformed_state(variant):
    """The solved large-deflection state turned rigidly (about an axis out of every coordinate plane in space,
    by 2.1 rad in the plane) and moved: every readout's components are the same to 1e-9 of their scale."""
    dim = variant_info(variant).dim
    force = [0.0, -EI] if dim == 2 else [0.0, -EI, 0.5 * EI]
    model, e = _solve(_cantilever(variant, [{"kind": "force", "node": -1, "value": force}], FRAME_CASES[variant], 4))
    R = (np.array([[math.cos(2.1), -math.sin(2.1)], [math.sin(2.1), math.cos(2.1)]]) if dim == 2 else
         Rotation.from_rotvec([0.7, -1.2, 0.4]).as_matrix())
    nodes = e[: model.mesh.n_dof].reshape(model.mesh.nodes.shape).copy()
    nodes[..., :dim] = nodes[..., :dim] @ R.T
    nodes[:, 0, :dim] += np.arange(1, dim + 1)
    before, after = model.sensors(e), model.sensors(nodes.reshape(-1))
    for name, reading in before.items():
        value = np.array(reading["value"])
        np.testing.assert_allclose(after[name]["value"], value, rtol=0, atol=1e-9 * np.max(np.abs(value)))


def test_a_dynamic_run_writes_readouts_to_the_time_series_and_results(tmp_path):
    """A released cantilever swinging under gravity: the readouts' columns in timeseries.csv (no rates), their
    last row equal to results.json, readouts.png drawn. It starts from the static solution under gravity
    ([initial] static), at rest: the root's section forces are the weight beyond it, Q = -rho A g L and
    M = -rho A g int x(s) ds over the deflected line (L^2 / 2 to 2e-8), to 1e-9 -- exact, because the readout
    removes the first element's share of the distributed load at the node (it would miss 1/8 of the weight
    here otherwise)."""
    data = _cantilever("beam2d_full", [{"kind": "gravity", "g": [0.0, -9.81], "name": "g"}],
                       [{"name": "root", "node": 0, "quantity": "section"},
                        {"name": "top", "at": [0.0, H / 2], "quantity": "stress"}], 4, kind="dynamic")
    data["solver"] = {"kind": "dynamic", "h": 1e-4, "t_end": 3e-4}
    data["initial"] = {"static": ["g"]}
    data["output"] = {"plot": True, "vtu_every": 0}
    run_scene(Scene.from_dict(data), tmp_path, log=lambda *a: None)
    with open(tmp_path / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    assert [c for c in rows[0] if c.startswith("root.")] == ["root.N", "root.Q", "root.M"]
    assert [c for c in rows[0] if c.startswith("top.")] == ["top.S_11", "top.S_22", "top.S_12"]
    weight = 7800.0 * H * W * 9.81
    model = Model.from_scene(Scene.from_dict(data))
    xg, wg = np.polynomial.legendre.leggauss(5)
    points = np.zeros((5, 2))
    points[:, 0] = (xg + 1) / 2
    x = model.mesh.interpolate(model.q0, points)[..., 0]  # (n_el, 5): the static start's centre line
    arm = float(np.sum(x * wg / 2) * 0.25)  # int x ds, elements of 0.25 m
    assert arm == pytest.approx(0.5, rel=1e-7)
    assert float(rows[0]["root.Q"]) == pytest.approx(-weight, rel=1e-9)
    assert float(rows[0]["root.M"]) == pytest.approx(-weight * arm, rel=1e-9)
    results = json.loads((tmp_path / "results.json").read_text())["sensors"]
    assert results["root"]["value"] == pytest.approx([float(rows[-1][f"root.{c}"]) for c in "NQM"], rel=1e-12)
    assert "velocity" not in results["root"]
    assert (tmp_path / "readouts.png").exists()


@pytest.mark.parametrize("variant, sensor, why", [
    ("cable2d", {"name": "s", "node": 1, "quantity": "stress"}, r"\[sensor\[0\]\.at\] a stress sensor is placed by at"),
    ("cable2d", {"name": "s", "at": [0.5, 0.1], "quantity": "section"},
     r"\[sensor\[0\]\.at\] expected 1 component\(s\) \[s\], got 2"),
    ("beam3243", {"name": "s", "at": [0.5, 0.0], "quantity": "strain"},
     r"\[sensor\[0\]\.at\] expected 3 component\(s\) \[s, y, z\], got 2"),
    ("cable2d", {"name": "s", "at": [1.5], "quantity": "section"}, r"\[sensor\[0\]\.at\] the station s = 1.5 is outside"),
    ("beam2d_full", {"name": "s", "at": [0.5, 0.04], "quantity": "stress"},
     r"\[sensor\[0\]\.at\] the section point \[0.04\] is outside the section: \|y\| <= 0.025"),
    ("cable3d", {"name": "s", "at": [0.5, 0.01], "quantity": "strain"}, r"\[sensor\[0\]\.quantity\] cable3d gives no"),
    ("geb2d", {"name": "s", "at": [0.5], "quantity": "section"},
     r"\[sensor\[0\]\.quantity\] geb2d gives no section at a station.*give node"),
    ("beam3333", {"name": "s", "node": 1, "quantity": "section"}, r"\[sensor\[0\]\.node\] node 1 is an element's mid"),
    ("beam2d_full", {"name": "s", "at": [0.5], "quantity": "section", "vector": "r_x"},
     r"\[sensor\[0\]\.vector\] a section sensor reads the section"),
    ("beam2d_svq", {"name": "s", "at": [0.5], "quantity": "section"},
     r"\[sensor\[0\]\.quantity\] 'section': beam2d_svq gives none at a station.*give node"),
])
def test_bad_readouts_name_the_key(variant, sensor, why):
    data = _cantilever(variant, [], [sensor], 4)
    with pytest.raises(SceneError, match=why):
        Model.from_scene(Scene.from_dict(data))


def test_a_plastic_law_reads_section_forces_at_nodes_only():
    """Path-dependent laws: the stresses are the state at the integration points, which the recovery does not
    read; a station is refused, a node (the internal forces) is read."""
    data = _cantilever("beam3243", [], [{"name": "s", "at": [0.5], "quantity": "section"}], 2, law="j2")
    data["material"]["sigma_y"] = 2.5e8
    with pytest.raises(SceneError, match=r"\[sensor\[0\]\.quantity\] 'section': the law 'j2' is path-dependent"):
        Model.from_scene(Scene.from_dict(data))
    data["sensor"] = [{"name": "s", "node": 0, "quantity": "section"}]
    model = Model.from_scene(Scene.from_dict(data))
    assert model.sensors(model.e_ref)["s"]["value"] == pytest.approx([0.0] * 6, abs=1e-12 * E * H * W)


def test_the_section_forces_scene_reads_the_statics_of_its_header(tmp_path):
    """scenes/section_forces.toml against the linear statics computed here: the root's nodal section forces
    to 1e-6 (the tip deflects 1e-3 L: the geometric nonlinearity); mid-span's station Q to 1e-5 and M to
    1e-3, the root's top-fibre stress to 5e-4 of Navier's and its strain E_11 = sigma / E (the station
    readouts' h^2 error under the weight's quadratic moment, 7.5e-4 measured: docs/studies/section_forces.md)."""
    scene = Scene.from_toml("scenes/section_forces.toml")
    run_scene(scene, tmp_path, log=lambda *a: None)
    sensors = json.loads((tmp_path / "results.json").read_text())["sensors"]
    L, P, H_, W_ = 2.0, 1e4, 0.2, 0.1
    q = 7850.0 * H_ * W_ * 9.81
    root, mid = np.array(sensors["root"]["value"]), np.array(sensors["mid_span"]["value"])
    assert sensors["root"]["components"] == ["N", "Q_y", "Q_z", "M_t", "M_y", "M_z"]
    np.testing.assert_allclose(root[[1, 5]], [-(q * L + P), -(q * L**2 / 2 + P * L)], rtol=1e-6)
    assert mid[1] == pytest.approx(-(q * L / 2 + P), rel=1e-5)
    assert mid[5] == pytest.approx(-(q * L**2 / 8 + P * L / 2), rel=1e-3)
    sigma = (q * L**2 / 2 + P * L) * (H_ / 2) / (W_ * H_**3 / 12)
    assert sensors["root_top_stress"]["value"][0] == pytest.approx(sigma, rel=5e-4)
    assert sensors["root_top_strain"]["value"][0] == pytest.approx(sigma / 2.1e11, rel=5e-4)


def test_in_a_dynamic_run_the_two_sides_of_a_node_agree():
    """scenes/pluck.toml (released from a static pull: every mode rings): at every recorded state, the section
    forces at an interior node read from the element before it and from the element after it agree to 1e-7 of
    the pull -- the node's equation of motion, M qdd + Q_int = F_ext -- because the readout adds the element's
    inertia M_el qdd (6e-8 N measured); left out, the two sides differ by the node's inertia, 6 N here, more
    than the pull (so the comparison can fail)."""
    from ancfgen.model.readouts import NodeSectionForces
    from ancfgen.solvers.dynamics import integrate

    scene = Scene.from_toml("scenes/pluck.toml")
    model = Model.from_scene(scene)
    states = []
    integrate(model.assembly, model.loads, model.constraints, scene.solver, q0=model.q0, v0=model.v0,
              length_scale=model.length_scale, record=lambda st, info: states.append(st), every=5)
    P = 5.175
    worst, without = 0.0, 0.0
    for node in (2, 4, 7):
        before = NodeSectionForces(model.assembly, model.loads, node)
        after = NodeSectionForces(model.assembly, model.loads, node, after=True)
        for st in states:
            worst = max(worst, np.max(np.abs(before(st.q, st.t, st.qdd) - after(st.q, st.t, st.qdd))))
            without = max(without, np.max(np.abs(before(st.q, st.t) - after(st.q, st.t))))
    assert len(states) > 100 and worst < 1e-7 * P and without > P, (worst, without)


@pytest.mark.parametrize("variant", ["cable2d", "beam2d_full", "beam3243", "beam3333"])
def test_section_forces_at_nodes_of_a_curved_beam_balance_the_tip_load(variant):
    """A quarter-circle cantilever (R = 1 m, clamped at its lower end) under a tip force out of its tangent
    (and out of its plane in space), large deflection: at each element end |n| = |P| and |m| = |(r_tip - r) x P|
    to 1e-9, and N = n . t along the node's current tangent in the plane (the reference frames turn along the
    arc)."""
    dim = variant_info(variant).dim
    force = [0.3 * EI, -EI] if dim == 2 else [0.3 * EI, -EI, 0.5 * EI]
    info = variant_info(variant)
    ends = list(range(0, 6 * (info.n_nodes - 1) + 1, info.n_nodes - 1))
    data = _cantilever(variant, [{"kind": "force", "node": -1, "value": force}],
                       [{"name": f"n{k}", "node": k, "quantity": "section"} for k in ends])
    data["geometry"] = {"kind": "arc", "center": [0.0] * dim, "radius": 1.0, "start_angle": -90.0, "end_angle": 0.0}
    model, e = _solve(data)
    values = model.sensors(e)
    P = np.array(force)
    tip = _vector(model, e, ends[-1], "r")
    for k in ends:
        value = np.array(values[f"n{k}"]["value"])
        n, m = (value[:2], value[2:]) if dim == 2 else (value[:3], value[3:])
        arm = np.pad(tip - _vector(model, e, k, "r"), (0, 3 - dim))
        m_ref = np.cross(arm, np.pad(P, (0, 3 - dim)))
        assert np.linalg.norm(n) == pytest.approx(np.linalg.norm(P), rel=1e-9)
        assert np.linalg.norm(m) == pytest.approx(np.linalg.norm(m_ref), abs=1e-9 * EI)
        if dim == 2:
            t = _vector(model, e, k, "r_x")
            assert n[0] == pytest.approx(P @ t / np.linalg.norm(t), abs=1e-9 * EI)
            assert m[0] == pytest.approx(m_ref[2], abs=1e-9 * EI)
