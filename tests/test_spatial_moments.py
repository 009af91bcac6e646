"""Spatial nodal moments (issue 13 item 3): M . delta phi through the virtual rotation of a node's frame of
gradients (ancfgen.symbolic.loads, ancfgen.model.loads.LoadSet.add_spatial_moment).

References: the virtual work of a rigid virtual rotation (M . delta phi exactly), finite differences of the
generated force for its Jacobian, and pure bending of a cable (the tip turns by M L / EI, read by the rotation
sensor).
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest

from ancfgen.generated import loads as generated
from ancfgen.scene.build import Model
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import Scene

FRAMES = {"tangent": 1, "frame2": 2, "frame3": 3}
RNG = np.random.default_rng(7)


def _orthonormal() -> np.ndarray:
    q, _ = np.linalg.qr(RNG.normal(size=(3, 3)))
    return q if np.linalg.det(q) > 0 else -q


def _vectors(frame: str, R: np.ndarray) -> np.ndarray:
    """The gradients the frame reads, rows: tangent r_x; frame2 r_y, r_z; frame3 r_x, r_y, r_z (of R)."""
    return {"tangent": R[:, :1].T, "frame2": R[:, 1:].T, "frame3": R.T}[frame]


@pytest.mark.parametrize("frame", sorted(FRAMES))
def test_the_virtual_work_of_a_rigid_virtual_rotation_is_m_dot_dphi(frame):
    """delta a_i = dphi x a_i on an orthonormal frame: Q . delta a = M . dphi to 1e-14 (the tangent: the part of
    dphi normal to it); the Jacobian equals central differences of Q to 1e-7."""
    R = _orthonormal()
    A = _vectors(frame, R)
    M, dphi = RNG.normal(size=3), RNG.normal(size=3)
    Q = np.array(getattr(generated, f"spatial_moment_{frame}_force")(*A.ravel(), *M))
    da = np.cross(dphi, A).ravel()
    expected = M @ dphi
    if frame == "tangent":
        t = A[0]
        expected = M @ (dphi - (dphi @ t) * t)
    assert Q @ da == pytest.approx(expected, abs=1e-14)
    J = np.array(getattr(generated, f"spatial_moment_{frame}_jacobian")(*A.ravel(), *M)).reshape(Q.size, Q.size)
    x, step = (A * (1 + 0.1 * RNG.normal(size=A.shape))).ravel(), 1e-6
    fd = np.column_stack([(np.array(getattr(generated, f"spatial_moment_{frame}_force")(*(x + step * e), *M))
                           - np.array(getattr(generated, f"spatial_moment_{frame}_force")(*(x - step * e), *M)))
                          / (2 * step) for e in np.eye(x.size)])
    Jx = np.array(getattr(generated, f"spatial_moment_{frame}_jacobian")(*x, *M)).reshape(Q.size, Q.size)
    np.testing.assert_allclose(Jx, fd, atol=1e-7 * np.abs(fd).max())
    assert J.shape == (3 * FRAMES[frame],) * 2


def _scene(variant: str, moment: list[float], fraction_of_circle: float | None = None) -> dict:
    """A cantilever along x (L = 1, 16 elements, 1 cm square steel), a moment at the tip, a rotation sensor
    there; ``fraction_of_circle``: scale M_y for pure bending into that much of a circle."""
    E, h = 2e11, 0.01
    EI = E * h**4 / 12
    value = moment if fraction_of_circle is None else [0.0, 2 * math.pi * fraction_of_circle * EI, 0.0]
    return {"name": "moment3d", "geometry": {"kind": "line", "start": [0.0, 0.0, 0.0], "end": [1.0, 0.0, 0.0]},
            "mesh": {"elements": 16}, "element": {"variant": variant}, "material": {"E": E, "nu": 0.0},
            "section": {"shape": "rectangle", "height": h, "width": h}, "fix": [{"node": 0, "kind": "clamp"}],
            "load": [{"kind": "moment", "node": -1, "value": value}],
            "sensor": [{"name": "tip", "node": -1, "quantity": "rotation"}],
            "solver": {"kind": "static", "initial_step": 0.05}}


def test_a_cable_under_an_end_moment_bends_into_a_circle():
    """cable3d (material curvature), M_y = 2 pi EI / (4 L): a quarter circle in the x-z plane, the tip turned by
    M L / EI = pi/2 about y (the moment stays about y) and at (2/pi, 0, -2/pi) L, both to 2e-6 (measured:
    8e-7 rad and 3.3e-7 L at 16 elements). The default cubed curvature converges to 6.4e-5 rad off instead."""
    data = _scene("cable3d", [], 0.25)
    data["element"]["options"] = {"curvature": "material"}
    model = Model.from_scene(Scene.from_dict(data))
    result = model.solve()
    assert result.converged, result.message
    rot = model.sensors(result.e)["tip"]["value"]
    np.testing.assert_allclose(rot, [0.0, math.pi / 2, 0.0], atol=2e-6)
    tip = model.mesh.node_values(result.e)[model.mesh.end_node, 0]
    np.testing.assert_allclose(tip, [2 / math.pi, 0.0, -2 / math.pi], atol=2e-6)


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_a_small_bending_moment_turns_the_tip_of_a_continuum_beam_by_m_l_over_ei(variant):
    """A small M_y (1e-3 of the quarter circle's) on the frame-read beams: the rotation about y is M L / EI
    (Euler-Bernoulli) to 1e-3 at 16 elements (measured: beam3243 5.7e-4 above, beam3333 1e-9), none about x
    or z."""
    data = _scene(variant, [], 0.25e-3)
    model = Model.from_scene(Scene.from_dict(data))
    result = model.solve()
    assert result.converged, result.message
    rot = np.array(model.sensors(result.e)["tip"]["value"])
    expected = 2 * math.pi * 0.25e-3
    assert rot[1] == pytest.approx(expected, rel=1e-3) and abs(rot[0]) + abs(rot[2]) < 1e-6 * expected


@pytest.mark.parametrize("change, key, why", [
    (lambda d: d["load"][0].update(value=[0.0, 1.0]), "load[0].value", ".* is spatial: a moment is a vector"),
    (lambda d: d["load"][0].update(value=1.0), "load[0].value", ".* is spatial: a moment is a vector"),
    (lambda d: d["load"][0].update(vector="r_y"), "load[0].vector", "a spatial moment turns the node's frame"),
])
def test_bad_spatial_moments_name_the_key(change, key, why):
    data = copy.deepcopy(_scene("beam3243", [0.0, 1.0, 0.0]))
    change(data)
    with pytest.raises(SceneError, match=rf"\[{re.escape(key)}\] {why}"):
        Scene.from_dict(data)


def test_a_torque_about_a_cables_tangent_is_refused():
    """cable3d has no torsion: a moment with a part along its tangent would be dropped; it is an error."""
    with pytest.raises(SceneError, match=r"\[load\[0\]\.value\] .*takes no moment about its tangent"):
        Model.from_scene(Scene.from_dict(_scene("cable3d", [1.0, 0.0, 0.0])))


def test_a_dynamic_run_with_a_spatial_moment_takes_the_python_step():
    """No compiled kernel for the spatial moment: the run takes the Python step and says why."""
    data = _scene("cable3d", [0.0, 1e-3, 0.0])
    data["material"]["rho"] = 7850.0
    data["solver"] = {"kind": "dynamic", "t_end": 2e-3, "h": 1e-3}
    from ancfgen.solvers.dynamics import integrate

    model = Model.from_scene(Scene.from_dict(data))
    r = integrate(model.assembly, model.loads, model.constraints, model.scene.solver, v0=model.v0)
    assert r.converged and not r.compiled_step and "spatial nodal moments" in r.python_step_reason


@pytest.mark.parametrize("variant", ["beam3243", "beam3333"])
def test_a_tip_torque_twists_the_continuum_beams_with_g_ip_not_g_j(variant):
    """A small torque M_x on a square section (nu = 0.3): the tip twists by M L / (G I_p), I_p = h^4 / 6, to
    1e-6 (measured: 2e-8 and 6e-12) -- the plane section cannot warp, so the beams are 1 / 0.8436 - 1 = 18.5 %
    stiffer in torsion than Saint-Venant's G J, J = 0.1406 h^4 (issue 13 item 1). This documents the model error:
    it fails when a warping or structural-split remedy lands, which must update it."""
    E, h, nu = 2e11, 0.01, 0.3
    G, Ip = E / (2 * (1 + nu)), h**4 / 6
    M = 1e-3 * G * Ip
    data = _scene(variant, [M, 0.0, 0.0])
    data["material"]["nu"] = nu
    model = Model.from_scene(Scene.from_dict(data))
    result = model.solve()
    assert result.converged, result.message
    twist = model.sensors(result.e)["tip"]["value"][0]
    assert twist == pytest.approx(M / (G * Ip), rel=1e-6)
