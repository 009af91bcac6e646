"""Property suite of every element variant and option set.

Shape functions (interpolation conditions, partition of unity), mass matrix (symmetric positive definite,
total mass, equal to an independent sympy.integrate of rho S^T S), gravity, rigid-body invariance, Taylor
tests of the tangent and of the forces, and the compiled kernels against a plain NumPy evaluation of the
same density (lambdified from SymPy, without CSE or the C printer).
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ancfgen.kernels.variants import variant_info
from ancfgen.model import surface, volume
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.mesh import Material, Section, circular_arc, straight_line
from ancfgen.symbolic.derive import TermContext, physical_coordinates, shape_functions
from ancfgen.symbolic.elements import VARIANTS, get_spec

MATERIAL = Material(E=2.0e11, nu=0.3, rho=7800.0)
SECTION = Section("rectangle", height=0.1, width=0.06)
FLAVORS = [(v, f.options, f.law) for v in VARIANTS for f in variant_info(v).flavors]


def _ids(case):
    v, opts, law = case
    return f"{v}-{'-'.join([*opts.values(), *([law] if law else [])])}"


def _mesh(variant, options=None, n_el=3, arc=False, law=None):
    """A line mesh (on an arc: curved), for plates and shells a surface mesh in a tilted plane (curved: a
    cylindrical patch), for solids a tilted box (curved: a ring sector)."""
    el = ElementType(variant, options, law=law)
    if volume.is_solid(el.info):
        place = {"origin": (0.1, 0.2, -0.3), "axes": _rotation(0.4, 3)}
        geometry = volume.ring_sector(1.1, 0.3, 0.2, 1.2, **place) if arc else volume.box(1.8, 0.3, 0.2, **place)
        return volume.volume_mesh(el, geometry, n_el, 2 if n_el > 1 else 1, 1, MATERIAL)
    if tuple(el.info.sizes) == ("L", "W", "T"):
        place = {"origin": (0.1, 0.2, -0.3), "axes": _rotation(0.4, 3)}
        geometry = surface.cylinder(1.3, 1.1, 0.9, **place) if arc else surface.rectangle(1.8, 0.9, **place)
        return surface.surface_mesh(el, geometry, n_el, min(n_el, 2), 0.05, MATERIAL)
    if arc:
        return circular_arc(el, [0.2, -0.1], 1.3, 0.3, 1.9, n_el, MATERIAL, SECTION)
    if el.dim == 3:
        return straight_line(el, [0.1, 0.2, -0.3], [1.9, 0.8, 0.4], n_el, MATERIAL, SECTION)
    return straight_line(el, [0.1, 0.2], [1.9, 0.8], n_el, MATERIAL, SECTION)


def _rigid(m, angle, shift=(0.0, 0.0, 0.0)):
    """Nodal vectors of the mesh m after a rigid rotation by ``angle`` (then ``shift`` of the positions): the
    spatial components of every nodal vector turn, a rotation angle component (theta) gains the angle."""
    el = m.element
    nodes = m.nodes.copy()
    nodes[:, :, : el.dim] = m.nodes[:, :, : el.dim] @ _rotation(angle, el.dim).T
    if el.rotation_component is not None:
        nodes[:, :, el.rotation_component] += angle
    nodes[:, el.node_vectors.index("r"), : el.dim] += np.asarray(shift)[: el.dim]
    return nodes


def _rotation(angle, dim=2):
    """A large rotation: in the plane, or about the axis (0.3, -0.5, 0.8) in space."""
    if dim == 3:
        axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


@pytest.mark.parametrize("variant", VARIANTS)
def test_shape_functions_interpolate_the_nodal_vectors(variant):
    spec = get_spec(variant)
    sf = shape_functions(spec)
    x = physical_coordinates(spec)
    sizes = {s: sp.Rational(7, 5) + k for k, s in enumerate(spec.sizes)}
    S = [s.subs({sp.Symbol(k, positive=True): v for k, v in sizes.items()}) for s in sf.physical]
    a = 0
    for node in spec.nodes:
        at = {xd: sizes[sd] * nd for xd, sd, nd in zip(x, spec.sizes, node)}
        for _, multi in spec.node_vectors:
            for b, Sb in enumerate(S):
                d = Sb
                for xd, k in zip(x, multi):
                    d = sp.diff(d, xd, k)
                assert d.subs(at) == (1 if a == b else 0), (a, b)
            a += 1
    position = [i for i, (_, (_, k)) in enumerate(
        [(n, v) for n in spec.nodes for v in spec.node_vectors]) if sum(k) == 0]
    assert sp.simplify(sum(S[i] for i in position) - 1) == 0  # partition of unity


@pytest.mark.parametrize("variant", VARIANTS)
def test_runtime_tables_equal_sympy_derivatives(variant):
    spec = get_spec(variant)
    el = ElementType(variant)
    sf = shape_functions(spec)
    from ancfgen.symbolic.derive import parametric_coordinates

    xi = parametric_coordinates(spec)
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.5, 1.0, size=(4, len(xi)))
    def expected(multi, points):
        out = np.zeros((len(points), len(sf.parametric)))
        for a, N in enumerate(sf.parametric):
            d = N
            for c, k in zip(xi, multi):
                d = sp.diff(d, c, k)
            out[:, a] = [sp.lambdify(xi, d)(*p) for p in points]
        return out

    for multi in [(0,) * len(xi), *sorted({q for t in el.terms for q in t.quantities})]:
        np.testing.assert_allclose(el.basis_derivatives(pts, multi), expected(multi, pts), rtol=1e-13, atol=1e-13)
    for term in el.terms:
        tspec = next(t for t in spec.terms if t.name == term.name)
        for row, (multi, at) in enumerate(tspec.fixed, start=len(tspec.quantities)):  # same at every point
            want = expected(multi, np.array([[float(a) for a in at]]))[0]
            np.testing.assert_allclose(term.table[:, row, :], np.tile(want, (len(term.points), 1)), atol=1e-13)


def _integral(expr, limits) -> float:
    """The exact integral of a polynomial over a box, term by term (sympy.Poly antiderivatives)."""
    poly = sp.Poly(sp.expand(expr), *[x for x, _, _ in limits])
    total = sp.Integer(0)
    for monomial, coeff in poly.terms():
        term = coeff
        for k, (_, lo, hi) in zip(monomial, limits):
            term *= (hi ** (k + 1) - lo ** (k + 1)) / (k + 1)
        total += term
    return float(total)


@pytest.mark.parametrize("variant", VARIANTS)
def test_mass_matrix_equals_independent_integration(variant):
    spec = get_spec(variant)
    m = _mesh(variant, n_el=1)
    el = m.element
    Ms = el.mass(m.params)[0]
    params = dict(zip(el.params, m.params[0]))
    sf = shape_functions(spec)
    x = physical_coordinates(spec)
    sizes = {sp.Symbol(s, positive=True): sp.nsimplify(params[s]) for s in spec.sizes}
    S = [s.subs(sizes) for s in sf.physical]
    # rho int S_a S_b dV over the physical element: size times the parametric domain (e.g. x in [0, L], y in
    # [-H/2, H/2]); the directions the element does not span enter through the density: rhoA (cables), rho T
    # (planar beams)
    limits = [(xd, lo * sizes[sp.Symbol(s, positive=True)], hi * sizes[sp.Symbol(s, positive=True)])
              for xd, (lo, hi), s in zip(x, spec.domain, spec.sizes)]
    density = params["rhoA"] if "rhoA" in params else params["rho"]
    for s in ("H", "T"):
        if s in params and s not in spec.sizes:
            density *= params[s]
    unit = np.array([[_integral(S[a] * S[b], limits) for b in range(len(S))] for a in range(len(S))])
    ref = density * unit
    np.testing.assert_allclose(Ms, ref, rtol=1e-13, atol=1e-16 * abs(ref).max())
    # the element matrix: each component with its own density (rhoA on x, y and rhoI on theta for the GEB)
    component_density = np.array([density * params[d] / params[spec.density_param] for d in spec.densities])
    np.testing.assert_allclose(el.element_mass(m.params)[0], np.kron(unit, np.diag(component_density)),
                               rtol=1e-13, atol=1e-16 * abs(ref).max())
    assert np.allclose(Ms, Ms.T, rtol=0, atol=0)
    assert np.linalg.eigvalsh(Ms).min() > 0
    # total mass: a unit translation has kinetic energy (1/2) m
    fg = el.gravity(m.params)[0]
    position = [i for i in range(el.n_vectors) if el.node_vectors[i % len(el.node_vectors)] == "r"]
    u = np.zeros(el.n_vectors)
    u[position] = 1.0
    L = params["L"]
    total = params["rhoA"] * L if "rhoA" in params else params["rho"] * np.prod([params[k] for k in "HTW" if k in params]) * L
    assert u @ Ms @ u == pytest.approx(total, rel=1e-14)
    assert fg[position].sum() == pytest.approx(total, rel=1e-14)
    ref_f = [density * _integral(S[a], limits) for a in range(len(S))]
    np.testing.assert_allclose(fg, ref_f, rtol=1e-13, atol=1e-16 * total)


@pytest.mark.parametrize("case", FLAVORS, ids=_ids)
@pytest.mark.parametrize("arc", [False, True], ids=["straight", "arc"])
def test_rigid_motion_gives_zero_energy_and_force(case, arc):
    variant, options, law = case
    m = _mesh(variant, options, arc=arc, law=law)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = _rigid(m, 2.5, [3.0, -1.5, 0.7]).reshape(-1)
    Q, _, W = asm.internal(e, energy=True)
    _, K0, _ = asm.internal(m.e_ref, energy=True)
    scale = abs(K0).max()
    assert abs(W) < 1e-12 * scale
    assert np.abs(Q).max() < 1e-12 * scale


def _random_state(m, amplitude, seed):
    rng = np.random.default_rng(seed)
    return _rigid(m, 0.7).reshape(-1) + amplitude * rng.standard_normal(m.n_dof)


@pytest.mark.parametrize("case", FLAVORS, ids=_ids)
def test_taylor_remainder_of_tangent_and_forces(case):
    """|Q(e + h d) - Q(e) - h K d| = O(h^2) and |W(e + h d) - W(e) - h Q.d| = O(h^2)."""
    variant, options, law = case
    m = _mesh(variant, options, arc=True, law=law)
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = _random_state(m, 0.05, 3)
    d = np.random.default_rng(4).standard_normal(m.n_dof)
    Q, K, W = asm.internal(e, energy=True)
    hs = [1e-3 / 2**k for k in range(5)]
    rq, rw = [], []
    for h in hs:
        Qh, _, Wh = asm.internal(e + h * d, tangent=False, energy=True)
        rq.append(np.linalg.norm(Qh - Q - h * (K @ d)))
        rw.append(abs(Wh - W - h * Q @ d))
    slope_q = np.polyfit(np.log(hs), np.log(rq), 1)[0]
    slope_w = np.polyfit(np.log(hs), np.log(rw), 1)[0]
    assert 1.9 < slope_q < 2.1, rq
    assert 1.9 < slope_w < 2.1, rw
    assert np.allclose((K - K.T).toarray(), 0, atol=1e-12 * abs(K).max())


def _sequential(q, p, c, intermediates, psi):
    """psi(q, p, c) as NumPy code that evaluates the intermediates u_k = g_k(q, p, c, u_<k) one after another."""
    names = [u for u, _ in intermediates]
    steps = [sp.lambdify([q, p, c, names[:k]], g) for k, (_, g) in enumerate(intermediates)]
    last = sp.lambdify([q, p, c, names], psi)

    def evaluate(qv, pv, cv):
        values: list = []
        for step in steps:
            values.append(step(qv, pv, cv, values))
        return last(qv, pv, cv, values)

    return evaluate


@pytest.mark.parametrize("case", FLAVORS, ids=_ids)
def test_compiled_kernel_equals_numpy_evaluation(case):
    """Q_int and W from the C kernel equal a NumPy evaluation of the SymPy density (no CSE, no C printer, its
    intermediates evaluated in turn), its gradient by complex steps (exact to round-off; no symbolic
    derivative: the expanded density of plate3443_shear's 125 nested intermediates is too large to
    differentiate)."""
    variant, options, law = case
    spec = get_spec(variant)
    m = _mesh(variant, options, n_el=2, arc=True, law=law)
    el = m.element
    asm = Assembly(m, np.zeros(m.n_dof, bool))
    e = _random_state(m, 0.05, 7)
    Q_kernel, _, W_kernel = asm.internal(e, tangent=False, energy=True)
    Q_ref, W_ref = np.zeros(m.n_dof), 0.0
    for term in el.terms:
        tspec = next(t for t in spec.terms if t.name == term.name)
        ctx = TermContext(spec, tspec, options, law)  # the density itself, without derive_term's CSE and Hessian
        psi_expr = tspec.density(ctx) * ctx.measure
        q, qb = ctx.q_symbols, ctx.qb_symbols
        c = list(ctx.c.values())
        p = [sp.Symbol(f"p[{k}]", real=True) for k in range(len(ctx.ref_exprs))]
        ref_fn = sp.lambdify([qb, ctx.xi_symbols, c], list(ctx.ref_exprs))
        psi_fn = _sequential(q, p, c, ctx.intermediates, psi_expr)
        for k, dofs in enumerate(m.dofs):
            cv = m.params[k]
            size = dict(zip(el.params, cv))
            multi = el.info.vector_orders()
            s = np.array([np.prod([size[n] ** mm for n, mm in zip(spec.sizes, mv)]) for mv in multi])
            et = s[:, None] * e[dofs].reshape(el.n_vectors, el.n_components)
            etb = s[:, None] * m.e_ref[dofs].reshape(el.n_vectors, el.n_components)
            for T, w, xi in zip(term.table, term.weights, term.points):
                qv = (T @ et).reshape(-1)
                pv = ref_fn((T @ etb).reshape(-1), xi, cv)
                W_ref += w * psi_fn(qv, pv, cv)
                steps = qv + 1e-30j * np.eye(len(qv))
                g = np.array([psi_fn(row, pv, cv).imag / 1e-30 for row in steps]).reshape(len(T), el.n_components)
                Q_ref[dofs] += (w * s[:, None] * (T.T @ g)).reshape(-1)
    assert W_kernel == pytest.approx(W_ref, rel=1e-12)
    np.testing.assert_allclose(Q_kernel, Q_ref, rtol=1e-10, atol=1e-12 * np.abs(Q_ref).max())
