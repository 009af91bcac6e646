"""Plates and shells against the plate theories: Navier's series for the simply supported square plate
(uniform and central point load, Kirchhoff), its natural frequencies, a strip rolled into a full cylinder by
its end rotation (the elastica of pure bending, nu = 0), curved references stress free, rotated meshes, the
mass over the reference surface, and bad geometry.

References computed here: Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells (1959), sec. 30 (uniform
load, eq. 131 in series form) and sec. 34 (point load); Leissa, Vibration of Plates, NASA SP-160 (1969),
omega_mn = pi^2 (m^2 / a^2 + n^2 / b^2) sqrt(D / (rho h)) for the simply supported plate.
"""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model import surface
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material
from ancfgen.solvers.eigen import natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static

E, NU, RHO = 1.0e6, 0.3, 1.0
A, H = 1.0, 0.01
D = E * H**3 / (12 * (1 - NU**2))
ONE_STEP = StaticSettings(initial_step=1.0, max_step=1.0)


def _navier_uniform(q: float, terms: int = 400) -> float:
    """Centre deflection of the simply supported a x a plate under uniform q (odd m, n)."""
    m = np.arange(1, terms, 2)[:, None]
    n = np.arange(1, terms, 2)[None, :]
    sign = (-1.0) ** ((m + n) // 2 - 1)
    return float(16 * q / (np.pi**6 * D) * np.sum(sign / (m * n * ((m / A) ** 2 + (n / A) ** 2) ** 2)))


def _navier_point(P: float, terms: int = 4000) -> float:
    """Centre deflection under a central point load P: 4 P / (pi^4 D a^2) sum 1 / ((m/a)^2 + (n/a)^2)^2."""
    m = np.arange(1, terms, 2)[:, None]
    n = np.arange(1, terms, 2)[None, :]
    return float(4 * P / (np.pi**4 * D * A**2) * np.sum(1.0 / ((m / A) ** 2 + (n / A) ** 2) ** 2))


def _supported(mesh, kinds: dict[str, str]) -> np.ndarray:
    fixed = np.zeros(mesh.n_dof, bool)
    for edge, kind in kinds.items():
        fixed[surface.edge_dofs(mesh, edge, kind)] = True
    return fixed


def _simply_supported_plate(n: int, variant: str = "plate3433"):
    mesh = surface.surface_mesh(ElementType(variant), surface.rectangle(A, A), n, n, H, Material(E, NU, RHO))
    return mesh, Assembly(mesh, _supported(mesh, dict.fromkeys(surface.EDGES, "simple")))


def _centre_deflection(n: int, load: str) -> float:
    mesh, asm = _simply_supported_plate(n)
    loads = LoadSet(mesh)
    centre = mesh.node_at(A / 2, A / 2)
    if load == "uniform":
        loads.constant += surface.pressure_load(mesh, 1e-6, direction=(0, 0, 1))
    else:
        loads.add_force(centre, [0.0, 0.0, 1e-6])
    result = solve_static(asm, loads, ONE_STEP)
    assert result.converged, result.message
    return result.e[mesh.dof(centre, "r", 2)] - mesh.e_ref[mesh.dof(centre, "r", 2)]


def test_uniform_load_converges_to_navier_at_second_order():
    """The thin plate converges to Navier's series from above at O(h^2) (non-conforming incomplete cubic)."""
    reference = _navier_uniform(1e-6)
    errors = [(_centre_deflection(n, "uniform") - reference) / reference for n in (4, 8, 16)]
    rates = np.log2(np.array(errors[:-1]) / errors[1:])
    assert errors[-1] < 5e-3, errors
    assert np.all((1.9 < rates) & (rates < 2.1)), (errors, rates)


def test_point_load_converges_to_navier():
    reference = _navier_point(1e-6)
    errors = [abs(_centre_deflection(n, "point") - reference) / reference for n in (8, 16)]
    assert errors[1] < 1e-2 and errors[1] < errors[0] / 3, errors


def test_simply_supported_frequencies_against_kirchhoff():
    """The lowest four (m, n = 1 1, 1 2, 2 1, 2 2) converge from below at O(h^2) (8 -> 16 elements per side:
    1.97 for the first, 1.88 for the fourth, whose wavelength is the least resolved)."""
    omega = np.pi**2 * np.array([2.0, 5.0, 5.0, 8.0]) / A**2 * np.sqrt(D / (RHO * H))
    errors = [natural_modes(_simply_supported_plate(n)[1], k=4).omegas / omega - 1 for n in (8, 16)]
    assert np.all(errors[1] < 0) and np.abs(errors[1]).max() < 1e-2, errors
    rates = np.log2(errors[0] / errors[1])
    assert 1.9 < rates[0] < 2.1 and np.all((1.8 < rates) & (rates < 2.1)), rates


def _strip(variant: str, n_x: int, axes=None, origin=None, n_y: int = 1):
    """A cantilever strip L = 1, b = 0.1, h = 0.01, nu = 0, clamped at x = 0."""
    geometry = surface.rectangle(1.0, 0.1, origin=origin, axes=axes)
    mesh = surface.surface_mesh(ElementType(variant), geometry, n_x, n_y, H, Material(E, 0.0, RHO))
    return mesh, _supported(mesh, {"x0": "clamp"})


def _rolled_energy(theta: float, b: float = 0.1, L: float = 1.0) -> float:
    """The strain energy of the strip rolled uniformly by theta in the plate's own strain measures: Green
    membrane strain eps of the mid-line and b_xx = n . r_xx = theta sqrt(1 + 2 eps) / L, so
    W(eps) = E h b L eps^2 / 2 + E b h^3 theta^2 (1 + 2 eps) / (24 L), minimal at eps = -h^2 theta^2 / (12 L^2)
    (the inextensible line's E I theta^2 / (2 L) less a relative 1 / 3 (theta h / L)^2 / 4)."""
    eps = -(H**2) * theta**2 / (12 * L**2)
    return E * H * b * L * eps**2 / 2 + E * b * H**3 * theta**2 * (1 + 2 * eps) / (24 * L)


def test_end_rotation_rolls_the_strip_into_a_full_cylinder():
    """Pure bending, nu = 0: the end slope turned by theta (displacement control, the end free to move) rolls the
    strip uniformly; at theta = 2 pi it closes into a cylinder and its end returns to the clamp. (One element
    across the width curls it anticlastically, b_yy / b_xx = 2 % at 2 pi, an artefact of the non-conforming
    mid-surface that falls as the width is meshed finer: 0.5 % with 2, 0.2 % with 4.)"""
    mesh, fixed = _strip("plate3433", 16, n_y=4)
    tip = mesh.edge_nodes("x1")
    slope = [mesh.dof(int(k), "r_x", i) for k in tip for i in range(3)]
    fixed[slope] = True
    asm = Assembly(mesh, fixed)
    loads = LoadSet(mesh)
    e = mesh.e_ref
    EI = E * 0.1 * H**3 / 12
    for theta in np.linspace(0, 2 * np.pi, 49)[1:]:
        e = e.copy()
        e[slope] = np.tile([np.cos(theta), 0.0, np.sin(theta)], len(tip))
        result = solve_static(asm, loads, ONE_STEP, e0=e)
        assert result.converged, (theta, result.message)
        e = result.e
    assert asm.strain_energy(e) == pytest.approx(_rolled_energy(2 * np.pi), rel=1e-4)
    assert _rolled_energy(2 * np.pi) == pytest.approx(EI * (2 * np.pi) ** 2 / 2, rel=4e-4)
    end = np.array([e[mesh.dof(int(k), "r", i)] for k in tip for i in range(3)]).reshape(-1, 3)
    clamp = mesh.nodes[mesh.edge_nodes("x0"), 0]
    assert np.abs(end - clamp).max() < 1e-3  # back at the clamp: a closed cylinder


def _rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("variant", ["plate3433", "plate3443", "plate3443_shear"])
def test_rotated_plate_gives_the_same_answer(variant):
    """A clamped strip bent into large deflection by a tip force: the same problem placed in another plane
    gives the same displacements, turned, to 1e-10."""
    R = _rotation([0.3, -0.5, 0.8], 1.1)
    answers = []
    for axes, origin in ((None, None), (R, (0.4, -1.2, 2.0))):
        mesh, fixed = _strip(variant, 6, axes, origin)
        loads = LoadSet(mesh)
        normal = (np.eye(3) if axes is None else R) @ [0.0, 0.0, 1.0]
        for k in mesh.edge_nodes("x1"):
            loads.add_force(int(k), 2e-3 * normal)
        result = solve_static(Assembly(mesh, fixed), loads)
        assert result.converged, result.message
        u = (result.e - mesh.e_ref).reshape(mesh.nodes.shape)
        answers.append(u if axes is None else u @ R)  # back to the first plane
    assert np.abs(answers[0][:, 0, 2]).max() > 0.1  # a large deflection
    np.testing.assert_allclose(answers[1], answers[0], rtol=0, atol=1e-10 * np.abs(answers[0]).max())


CURVED = {
    "cylinder": lambda: surface.cylinder(1.0, 2 * np.pi, 0.8),
    "sphere": lambda: surface.sphere(1.0, 2 * np.pi, 0.3),
    "annulus": lambda: surface.annulus(0.4, 1.0, 2 * np.pi, slit=True),
}


@pytest.mark.parametrize("variant", ["plate3433", "plate3443", "plate3443_shear"])
@pytest.mark.parametrize("kind", sorted(CURVED))
def test_curved_references_are_stress_free(variant, kind):
    mesh = surface.surface_mesh(ElementType(variant), CURVED[kind](), 8, 3, 0.02, Material(E, NU, RHO))
    asm = Assembly(mesh, np.zeros(mesh.n_dof, bool))
    Q, K, W = asm.internal(mesh.e_ref, energy=True)
    assert abs(W) < 1e-13 * abs(K).max() and np.abs(Q).max() < 1e-12 * abs(K).max()


def test_mass_over_the_reference_surface():
    """On a flat rectangle the quadrature over the reference equals the closed form; on a spherical zone the
    total mass converges to rho h 2 pi R^2 (cos theta_0 - cos theta_1)."""
    el = ElementType("plate3443")
    flat = surface.surface_mesh(el, surface.rectangle(1.3, 0.7), 3, 2, 0.05, Material(E, NU, 2.0))
    np.testing.assert_allclose(flat.element_mass(), el.element_mass(flat.params), rtol=1e-13,
                               atol=1e-15 * abs(flat.element_mass()).max())
    zone = 2 * np.pi * (np.cos(0.3) - np.cos(np.pi / 2))
    errors = []
    for n in (8, 16):
        mesh = surface.surface_mesh(ElementType("plate3433"), surface.sphere(1.0, 2 * np.pi, 0.3), n, n // 2, 0.02,
                                    Material(E, NU, 3.0))
        total = mesh.element_gravity()[:, ::3].sum()  # the position vectors' shares: a unit translation
        errors.append(abs(total / (3.0 * 0.02 * zone) - 1))
    assert errors[1] < 1e-4 and errors[0] / errors[1] > 2**3.5, errors  # the interpolated sphere: O(h^4)


def test_bad_geometry_is_a_clear_error():
    el = ElementType("plate3433")
    with pytest.raises(ValueError, match="geometry.a"):
        surface.rectangle(0.0, 1.0)
    with pytest.raises(ValueError, match="slit needs the full annulus"):
        surface.annulus(0.5, 1.0, np.pi, slit=True)
    good = surface.rectangle(1.0, 1.0)
    folded = surface.SurfaceGeometry("rectangle", 1.0, 1.0, good.point, good.d_u,
                                     lambda u, v: good.d_v(u, v) * np.sign(0.5 - v)[..., None])
    with pytest.raises(ValueError, match="folded over"):
        surface.surface_mesh(el, folded, 3, 3, 0.01, Material(E, NU, RHO))
    with pytest.raises(ValueError, match="zero area"):
        surface.surface_mesh(el, folded, 2, 2, 0.01, Material(E, NU, RHO))
    with pytest.raises(ValueError, match="no edge 'x0'"):
        surface.surface_mesh(el, surface.cylinder(1.0, 2 * np.pi, 1.0), 4, 2, 0.01, Material(E, NU, RHO)).edge_nodes("x0")


def _linear_static(mesh, fixed, loads, scale: float) -> np.ndarray:
    """The displacement per unit load: the loads (already scaled by ``scale``) so small that the nonlinear
    solve is linear to round-off, divided by ``scale``."""
    result = solve_static(Assembly(mesh, fixed), loads, ONE_STEP)
    assert result.converged, result.message
    return (result.e - mesh.e_ref) / scale


def test_scordelis_lo_roof():
    """The shell obstacle course (MacNeal & Harder, Finite Elem. Anal. Des. 1 (1985) 3-20): a cylindrical roof
    R = 25, L = 50, 80 degrees, t = 0.25, E = 4.32e8, nu = 0, self weight 90 per area, rigid diaphragms at the
    curved ends (the displacement in their plane held), the straight edges free. Vertical displacement at the
    middle of a free edge: 0.3024 (their reference; 0.3006 in Scordelis & Lo's original). On the whole roof:
    0.2977 with 6 x 6 elements, 0.3012 with 8 x 8, 0.3016 with 10 x 10, 0.3012 with 16 x 16."""
    c, s = np.cos(np.deg2rad(50)), np.sin(np.deg2rad(50))
    geometry = surface.cylinder(25.0, np.deg2rad(80), 50.0, axes=[[c, -s, 0], [s, c, 0], [0, 0, 1]])
    answers = []
    for n in (8, 10):
        mesh = surface.surface_mesh(ElementType("plate3433"), geometry, n, n, 0.25, Material(4.32e8, 0.0, 360.0))
        fixed = np.zeros(mesh.n_dof, bool)
        for edge in ("y0", "y1"):
            for k in mesh.edge_nodes(edge):
                fixed[[mesh.dof(int(k), vector, i) for vector in ("r", "r_x") for i in (0, 1)]] = True
        fixed[mesh.dof(mesh.node_at(geometry.a / 2, 0.0), "r", 2)] = True  # the axial rigid translation
        loads = LoadSet(mesh)
        loads.add_gravity([0.0, -1e-6, 0.0])  # rho t g = 360 * 0.25 * 1 = 90 per area, scaled
        u = _linear_static(mesh, fixed, loads, 1e-6)
        answers.append(-u[mesh.dof(mesh.node_at(0.0, 25.0), "r", 1)])
    assert answers == pytest.approx([0.3024] * 2, rel=1e-2)
    assert answers[1] == pytest.approx(answers[0], rel=2e-3)


def test_pinched_hemisphere():
    """MacNeal & Harder's pinched hemisphere with an 18 degree hole: R = 10, t = 0.04, E = 6.825e7, nu = 0.3, a
    quarter with symmetry edges, unit radial forces in and out at the equator; radial displacement under the load
    0.094 (their reference; 0.0924 in later converged solutions). Converges from below: 0.0889 at 8 x 8,
    0.0933 at 16 x 16."""
    geometry = surface.sphere(10.0, np.pi / 2, np.deg2rad(18))
    answers = []
    for n in (8, 16):
        mesh = surface.surface_mesh(ElementType("plate3433"), geometry, n, n, 0.04, Material(6.825e7, 0.3, 1.0))
        fixed = _supported(mesh, {"x0": "symmetry", "x1": "symmetry"})
        fixed[mesh.dof(mesh.node_at(0.0, geometry.b), "r", 2)] = True  # the rigid translation along the pole
        loads = LoadSet(mesh)
        out, inward = mesh.node_at(0.0, geometry.b), mesh.node_at(geometry.a, geometry.b)
        loads.add_force(out, [1e-6, 0.0, 0.0])
        loads.add_force(inward, [0.0, -1e-6, 0.0])
        answers.append(_linear_static(mesh, fixed, loads, 1e-6)[mesh.dof(out, "r", 0)])
    assert answers[0] < answers[1] < 0.094
    assert answers[1] == pytest.approx(0.094, rel=1.5e-2)
