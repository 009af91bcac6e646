"""Circular sections for the spatial continuum beams (beam3243, beam3333): the disk rule across the section,
mass and gravity integrated over the disk, bending and torsion against closed forms.

H = T = diameter d; the section rule replaces the square's Gauss grid by the polar rule element.disk_rule
(weights sum to pi/4, the area ratio disk / square). References: Euler-Bernoulli / Timoshenko (shear
coefficient 1, the linear section field) tip deflections with I = pi d^4 / 64, A = pi d^2 / 4; torsion
G I_p with I_p = pi d^4 / 32 (for the circle the exact J: the section does not warp); mass rho A L and the
rotary inertia rho I_p L; the mass matrix against sympy.integrate over the disk in polar coordinates."""

from __future__ import annotations

from math import gamma

import numpy as np
import pytest
import sympy as sp

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType, disk_rule
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, circular_arc, element_parameter, straight_line
from ancfgen.solvers.static import StaticSettings, solve_static
from ancfgen.symbolic.derive import physical_coordinates, shape_functions
from ancfgen.symbolic.elements import get_spec

L, D, E, RHO = 1.0, 0.03, 2.1e11, 7850.0
A, I, IP = np.pi * D**2 / 4, np.pi * D**4 / 64, np.pi * D**4 / 32
G = E / 2  # nu = 0
CIRCLE = Section("circle", diameter=D)
VARIANTS = ("beam3243", "beam3333")


def _disk_moment(a, b):
    """int y^a z^b over the disk of radius 1/2 (closed form, Beta functions)."""
    if a % 2 or b % 2:
        return 0.0
    return 2 * gamma((a + 1) / 2) * gamma((b + 1) / 2) / gamma((a + b + 2) / 2) * 0.5 ** (a + b + 2) / (a + b + 2)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_disk_rule_is_exact_to_degree_2n_minus_1_and_not_beyond(n):
    p, w = disk_rule(n)
    assert w.sum() == pytest.approx(np.pi / 4, rel=1e-15)
    assert np.all(np.hypot(p[:, 0], p[:, 1]) < 0.5)
    err = {}
    for a in range(2 * n + 1):
        for b in range(2 * n + 1 - a):
            err[a, b] = abs(w @ (p[:, 0] ** a * p[:, 1] ** b) - _disk_moment(a, b))
    assert max(e for (a, b), e in err.items() if a + b <= 2 * n - 1) < 1e-15
    assert max(e for (a, b), e in err.items() if a + b == 2 * n) > 1e-7  # the claim is sharp


def _mesh(variant, n_el, nu=0.0, arc=False):
    el = ElementType(variant, section="circle")  # the disk rule: the mesh checks it against CIRCLE
    mat = Material(E, nu, RHO)
    if arc:
        return circular_arc(el, [0.2, -0.1], 1.3, 0.3, 1.9, n_el, mat, CIRCLE)
    return straight_line(el, [0, 0, 0], [L, 0, 0], n_el, mat, CIRCLE)


@pytest.mark.parametrize("variant", VARIANTS)
def test_circle_parameters_and_section_rule(variant):
    m = _mesh(variant, 2)
    assert m.element.section == "circle"
    np.testing.assert_allclose(m.params[:, m.element.params.index("H")], D)
    np.testing.assert_allclose(m.params[:, m.element.params.index("T")], D)
    assert m.element.terms[0].weights.sum() == pytest.approx(np.pi / 4, rel=1e-14)
    with pytest.raises(ValueError, match="rectangular"):  # planar beams keep their rectangle
        element_parameter("H", 1.0, Material(E), CIRCLE, "beam2d_full")


def test_the_mesh_checks_the_element_section_rule():
    """The line builders take the element as built: a circle needs the disk rule, a rectangle the square's;
    the error says how to build the element."""
    mat = Material(E, 0.0, RHO)
    with pytest.raises(ValueError, match=r"a circle section needs 'circle'.*ElementType\(\.\.\., section='circle'\)"):
        straight_line(ElementType("beam3243"), [0, 0, 0], [L, 0, 0], 2, mat, CIRCLE)
    with pytest.raises(ValueError, match=r"a rectangle section needs 'rectangle'"):
        straight_line(ElementType("beam3243", section="circle"), [0, 0, 0], [L, 0, 0], 2, mat,
                      Section("rectangle", D, D))


@pytest.mark.parametrize("variant", VARIANTS)
def test_mass_matrix_equals_sympy_integration_over_the_disk(variant):
    """rho int_0^L int_disk S_a S_b dA dx, integrated by SymPy in polar coordinates (no quadrature)."""
    m = _mesh(variant, 1)
    el = m.element
    Ms, fg = el.mass(m.params)[0], el.gravity(m.params)[0]
    spec = get_spec(variant)
    x, y, z = physical_coordinates(spec)
    rr, th = sp.symbols("rr th", positive=True)
    d, Ln = sp.nsimplify(D), sp.nsimplify(L)
    sizes = {sp.Symbol("L", positive=True): Ln, sp.Symbol("H", positive=True): d, sp.Symbol("T", positive=True): d}
    S = [s.subs(sizes) for s in shape_functions(spec).physical]

    def integral(f):
        f = sp.integrate(sp.expand(f), (x, 0, Ln)).subs({y: rr * sp.cos(th), z: rr * sp.sin(th)}) * rr
        return float(RHO * sp.integrate(sp.integrate(sp.expand(f), (th, 0, 2 * sp.pi)), (rr, 0, d / 2)))

    ref = np.array([[integral(S[a] * S[b]) if b >= a else 0.0 for b in range(len(S))] for a in range(len(S))])
    ref = ref + np.triu(ref, 1).T
    np.testing.assert_allclose(Ms, ref, rtol=1e-12, atol=1e-14 * abs(ref).max())
    np.testing.assert_allclose(fg, [integral(s) for s in S], rtol=1e-12, atol=1e-14 * RHO * A * L)


@pytest.mark.parametrize("variant", VARIANTS)
def test_mass_translation_and_rotation_about_the_axis(variant):
    """Unit translation: m = rho pi d^2/4 L; spin omega = 1 about x (rdot_y = e_z, rdot_z = -e_y, through the
    centroid): kinetic energy rho I_p L / 2 -- the disk's I_p, not the square's d^4 / 6."""
    m = _mesh(variant, 3)
    el = m.element
    Ms = el.mass(m.params)
    u, w = np.zeros(m.n_dof), np.zeros(m.n_dof)
    for k in range(m.n_nodes):
        u[m.dof(k, "r", 0)] = 1.0
        w[m.dof(k, "r_y", 2)], w[m.dof(k, "r_z", 1)] = 1.0, -1.0

    def twice_kinetic(v):
        return sum(np.einsum("ai,ab,bi->", v[dofs].reshape(el.n_vectors, 3), Ms[k], v[dofs].reshape(el.n_vectors, 3))
                   for k, dofs in enumerate(m.dofs))

    assert twice_kinetic(u) == pytest.approx(RHO * A * L, rel=1e-13)
    assert twice_kinetic(w) == pytest.approx(RHO * IP * L, rel=1e-13)
    position = [a for a in range(el.n_vectors) if el.node_vectors[a % len(el.node_vectors)] == "r"]
    assert el.gravity(m.params)[:, position].sum() == pytest.approx(RHO * A * L, rel=1e-13)


@pytest.mark.parametrize("variant", VARIANTS)
def test_rigid_motion_of_a_circular_arc_is_free(variant):
    m = _mesh(variant, 3, nu=0.3, arc=True)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(2.5) * K + (1 - np.cos(2.5)) * K @ K
    nodes = m.nodes @ R.T
    nodes[:, 0, :] += [3.0, -1.5, 0.7]
    Q, _, W = asm.internal(nodes.reshape(-1), energy=True)
    _, K0, _ = asm.internal(m.e_ref)
    assert abs(W) < 1e-12 * abs(K0).max() and np.abs(Q).max() < 1e-12 * abs(K0).max()


def tip_response(variant, n_el, force=None, torque=None):
    m = _mesh(variant, n_el)
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ("r", "r_y", "r_z") for i in range(3)]] = True
    loads, tip = LoadSet(m), m.end_node
    if force is not None:
        loads.add_force(tip, force)
    if torque is not None:  # int y^2 dA = int z^2 dA: equal halves on r_y and r_z
        loads.add_force(tip, [0.0, 0.0, torque / 2], "r_y")
        loads.add_force(tip, [0.0, -torque / 2, 0.0], "r_z")
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged, r.message
    return dict(zip(m.element.node_vectors, m.node_values(r.e)[tip] - m.nodes[tip]))


def test_beam3243_circular_cantilever_converges_to_euler_bernoulli():
    """Measured ratios 0.9847 (4 elements) and 0.99936 (16): beam3243's shear locking ~1/(4 n^2), the same as
    for its rectangles (tests/test_beam3243.py); y and z alike (the disk is isotropic)."""
    eb = L**3 / (3 * E * I)
    ratio = {n: tip_response("beam3243", n, force=[0, 1.0, 0])["r"][1] / eb for n in (4, 16)}
    assert abs(ratio[16] - 1) < 1e-3 and abs(ratio[4] - 1) > 3 * abs(ratio[16] - 1), ratio
    uz = tip_response("beam3243", 16, force=[0, 0, 1.0])["r"][2] / eb
    assert uz == pytest.approx(ratio[16], rel=1e-9)


def test_beam3333_circular_cantilever_is_timoshenko():
    """Timoshenko with shear coefficient 1: P L^3 / (3 E I) + P L / (G A) (measured 1 - 1.6e-9 at 2 elements;
    Euler-Bernoulli alone would be 3.4e-4 off)."""
    u = tip_response("beam3333", 2, force=[0, 1.0, 0])["r"][1]
    assert u / (L**3 / (3 * E * I) + L / (G * A)) == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("variant", VARIANTS)
def test_torsion_of_the_circle_is_g_times_the_polar_moment(variant):
    """Twist = M L / (G I_p), I_p = pi d^4 / 32 = J of the circle (measured 1 - 1.5e-8 / 1 - 7e-9)."""
    r_y = np.array([0.0, 1.0, 0.0]) + tip_response(variant, 4, torque=1.0)["r_y"]
    assert np.arctan2(r_y[2], r_y[1]) / (L / (G * IP)) == pytest.approx(1.0, rel=1e-6)
