"""Strain and stress recovery (ancfgen.model.recovery; the improved stresses and the summary: ancfgen.post.stresses) against independent references: Euler-Bernoulli bending
stress, Timoshenko/Jourawski shear 3 Q / (2 A), the St. Venant torsion series of the rectangle (computed
here), finite differences of the interpolated position field, rigid rotations, uniaxial stretch."""

from __future__ import annotations

import numpy as np
import pytest

from ancfgen.model import recovery
from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.post import stresses as rc
from ancfgen.solvers.static import StaticSettings, solve_static

L, H, T, E = 1.0, 0.02, 0.03, 2.1e11  # beam3243: height H along y, width T along z
A, I_Y = H * T, T * H**3 / 12
ROOT = {"cable2d": ("r", "r_x"), "beam2d_full": ("r", "r_y"), "beam3243": ("r", "r_y", "r_z")}


def cantilever(variant, n_el, force, torque=None, nu=0.0, options=None, law=None):
    el = ElementType(variant, options, law=law)
    d = el.dim
    m = straight_line(el, [0.0] * d, [L] + [0.0] * (d - 1), n_el, Material(E, nu, 7850.0),
                      Section("rectangle", H, T))
    fixed = np.zeros(m.n_dof, bool)
    fixed[[m.dof(0, v, i) for v in ROOT[variant] for i in range(d)]] = True
    loads = LoadSet(m)
    loads.add_force(n_el, force)
    if torque is not None:  # a couple about x on the section's gradients (as tests/test_beam3243.py)
        loads.add_force(n_el, [0.0, 0.0, torque / 2], "r_y")
        loads.add_force(n_el, [0.0, -torque / 2, 0.0], "r_z")
    r = solve_static(Assembly(m, fixed), loads, StaticSettings(initial_step=1.0, max_step=1.0), length_scale=L)
    assert r.converged, r.message
    return m, r.e


# ---- (a) cantilever under a small tip load --------------------------------------------------------------
P = 1.0  # N, deflection ~ 1e-4 L


def _bending_point(variant, xi_x, fibre):
    """Parametric point at the top fibre y = H/2 (continuum) or the centre line (cables)."""
    return {"cable2d": [xi_x], "beam2d_full": [xi_x, fibre], "beam3243": [xi_x, fibre, 0.0]}[variant]


@pytest.mark.parametrize("variant", ["cable2d", "beam2d_full", "beam3243"])
def test_root_bending_stress_against_euler_bernoulli(variant):
    """sigma_xx at the top fibre vs -M y / I, M(x) = P (L - x). cable2d: exact at the root (cubic Hermite,
    curvature linear per element). Continuum beams: the bending strain comes from r_y,x, constant per
    element (r_y is linear along x), so the stress is the element's mean moment: exact at element midpoints,
    1 - 1/(2 n) at the root (measured 0.5, 0.875, 0.96875 for 1, 4, 16 elements)."""
    force = [0.0, P] if variant != "beam3243" else [0.0, P, 0.0]
    for n_el in (1, 4, 16):
        m, e = cantilever(variant, n_el, force)
        le = L / n_el
        pts = [_bending_point(variant, s, 0.5) for s in (0.0, 0.5)]
        res = recovery.recover(m, e, 0, pts, fibre=[[H / 2]], youngs_modulus=E)
        stress = res.sigma_xx if variant == "cable2d" else res.local(res.S)[:, 0, 0]
        exact = -P * (L - np.array([0.0, le / 2])) * (H / 2) / I_Y
        if variant == "cable2d":  # the axial part E eps: a membrane-strain ripple ~ w'^2 (measured 1.5e-4)
            assert np.max(np.abs(E * res.eps)) < 3e-4 * np.max(np.abs(exact))
            assert stress - E * res.eps == pytest.approx(exact, rel=1e-5)
        else:
            assert stress[0] / exact[0] == pytest.approx(1 - 1 / (2 * n_el), rel=1e-5)
            assert stress[1] == pytest.approx(exact[1], rel=1e-5)
        if variant == "beam3243":  # Publication II's S_xx = E E_xx: the same at nu = 0
            imp = rc.improved_stresses(m, e, 0, pts)
            assert imp.S_xx == pytest.approx(stress, rel=1e-12)


def test_improved_shear_is_parabolic_and_the_raw_shear_constant():
    """Tip load P along y on beam3243 (4 elements): beam theory S_xy = 3 P / (2 A) at the neutral axis, 0 at
    the faces. The continuum element's shear is constant across the height (measured 0.997..1.003 P/A): it
    misses the peak by a third. Publication II (3.1) with Q_y = mu A r_x . r_y recovers it (measured
    1 - 3e-7); its Q_y is the applied shear force (the element's shear stiffness is mu A)."""
    m, e = cantilever("beam3243", 4, [0.0, P, 0.0])
    ys = [-0.5, -0.25, 0.0, 0.25, 0.5]
    for k, s in ((0, 0.0), (1, 0.5), (3, 0.8)):
        pts = [[s, y, 0.0] for y in ys]
        raw = recovery.recover(m, e, k, pts)
        raw_xy = raw.local(raw.S)[:, 0, 1]
        assert np.ptp(raw_xy) < 0.01 * P / A and raw_xy[2] == pytest.approx(P / A, rel=1e-5)
        for shear in ("ends", "point"):
            imp = rc.improved_stresses(m, e, k, pts, shear=shear)
            beam = 1.5 * P / A * (1 - 4 * np.array(ys) ** 2)
            assert imp.S_xy == pytest.approx(beam, rel=1e-5, abs=1e-6 * P / A)
            assert imp.Q_y == pytest.approx(P, rel=1e-5)
            assert np.all(np.abs(imp.S_xz) < 1e-6 * P / A)
        assert raw_xy[2] / imp.S_xy[2] == pytest.approx(2 / 3, rel=1e-4)


def test_poisson_locked_strain_gives_the_right_stress_through_the_continuum_law_only():
    """nu = 0.3, St. Venant-Kirchhoff: the element bends too little by (1 + nu)(1 - 2 nu)/(1 - nu) = 0.743
    (Poisson locking), but its continuum S_xx -- from the locked law (lambda + 2 mu) E_xx + lambda (...) --
    still balances the moment (at the element midpoint, measured 1.0003 at 16 elements); Publication II's
    E E_xx carries the locked strain (0.743). The diagonal D (Poisson neglected) gets both right."""
    nu = 0.3
    n_el = 16
    exact = -P * (L - L / n_el / 2) * (H / 2) / I_Y
    pt = [[0.5, 0.5, 0.0]]
    m, e = cantilever("beam3243", n_el, [0.0, P, 0.0], nu=nu)
    raw, imp = recovery.recover(m, e, 0, pt), rc.improved_stresses(m, e, 0, pt)
    assert raw.local(raw.S)[0, 0, 0] / exact == pytest.approx(1.0, abs=2e-3)
    assert imp.S_xx[0] / exact == pytest.approx((1 + nu) * (1 - 2 * nu) / (1 - nu), rel=2e-3)
    m, e = cantilever("beam3243", n_el, [0.0, P, 0.0], nu=nu, law="diagonal")
    raw, imp = recovery.recover(m, e, 0, pt), rc.improved_stresses(m, e, 0, pt)
    assert raw.local(raw.S)[0, 0, 0] == pytest.approx(exact, rel=1e-3)
    assert imp.S_xx[0] == pytest.approx(exact, rel=1e-3)


# ---- (b) St. Venant torsion of the rectangle ------------------------------------------------------------
def _series(a, b, y, z, terms=200):
    """Prandtl's phi (Laplacian -2, zero on |y| = a, |z| = b) and its gradient by the Fourier series in y
    (Timoshenko & Goodier, Theory of Elasticity, sec. 109); cosh ratios written with exponentials."""
    y, z = np.asarray(y, float), np.asarray(z, float)
    phi, py, pz = np.zeros_like(y), np.zeros_like(y), np.zeros_like(y)
    for n in range(1, 2 * terms, 2):
        k = n * np.pi / (2 * a)
        c = (-1) ** ((n - 1) // 2) * 32 * a**2 / (np.pi**3 * n**3)
        den = 1 + np.exp(-2 * k * b)
        ch = (np.exp(k * (z - b)) + np.exp(-k * (z + b))) / den
        sh = k * (np.exp(k * (z - b)) - np.exp(-k * (z + b))) / den
        phi += c * (1 - ch) * np.cos(k * y)
        py -= c * (1 - ch) * k * np.sin(k * y)
        pz -= c * sh * np.cos(k * y)
    return phi, py, pz


def _torsion_constant(a, b, terms=200):
    n = np.arange(1, 2 * terms, 2, dtype=float)
    return float(np.sum(256 * a**3 / (np.pi**4 * n**4) * (2 * b - 4 * a / (n * np.pi) * np.tanh(n * np.pi * b / (2 * a)))))


@pytest.mark.parametrize("h, t, gauss, peak", [(0.02, 0.03, 0.021, 0.013), (0.02, 0.02, 0.021, 0.005),
                                              (0.01, 0.03, 0.037, 0.038)])
def test_torsion_function_against_the_series(h, t, gauss, peak):
    """Ritz, 4 terms, against the series: max error of |grad Phi| at the 3 x 3 Gauss points relative to
    the largest there, error of the maximum (mid long side), of J. Measured, H/T = 2/3: 1.96 %, -1.21 %,
    -0.02 %; 1: 1.95 %, -0.36 %, -0.02 %; 1/3: 3.5 %, -3.6 %, -0.19 % -- the thesis's "about 1 %" holds
    for compact sections; 6 terms: 1.6 %, 1.8 %, 1.4 % at the Gauss points. Phi solves Laplacian Phi = 1
    (Phi = -phi_Prandtl / 2) with zero boundary values."""
    a, b = h / 2, t / 2
    g = np.sqrt(0.6) * np.array([-1.0, 0.0, 1.0])
    Y, Z = np.meshgrid(g * a, g * b)
    _, sy, sz = _series(a, b, Y, Z)
    scale = np.max(np.hypot(sy, sz))
    errors = {}
    for n in (4, 6):
        phi = rc.torsion_function(h, t, n)
        fy, fz = phi.gradient(Y, Z)
        errors[n] = np.max(np.hypot(-2 * fy - sy, -2 * fz - sz)) / scale
    assert errors[4] < gauss and errors[6] < errors[4]
    phi = rc.torsion_function(h, t)
    if h <= t:  # maximum at the middle of the long sides, y = +-a
        _, sy, _ = _series(a, b, a, 0.0)
        fy, _ = phi.gradient(a, 0.0)
    else:
        _, _, sy = _series(a, b, 0.0, b)
        _, fy = phi.gradient(0.0, b)
    assert -2 * float(fy) == pytest.approx(float(sy), rel=peak)
    assert phi.torsion_constant == pytest.approx(_torsion_constant(a, b), rel=0.003)
    edge = np.linspace(-1, 1, 7)
    assert np.all(phi(a * edge, b) == 0) and np.all(phi(a, b * edge) == 0)
    lap = 1e-3 * a  # Laplacian Phi = 1 is not met pointwise by a Ritz polynomial: check its mean
    yy, zz = np.meshgrid(np.linspace(-0.9, 0.9, 7) * a, np.linspace(-0.9, 0.9, 7) * b)
    d2 = (phi(yy + lap, zz) + phi(yy - lap, zz) + phi(yy, zz + lap) + phi(yy, zz - lap) - 4 * phi(yy, zz)) / lap**2
    assert np.mean(d2) == pytest.approx(1.0, abs=0.1)


def test_improved_torsional_shear_against_the_closed_form():
    """Tip torque on beam3243 (16 elements): tau_max = T tau_hat / J by the series (tau_hat = max |grad phi|,
    J = 2 int phi). The element's section cannot warp, so its twist is T / (G I_p), too small by J / I_p
    (0.7228 here); (3.2) with that twist ('twist') gives tau_max times J / I_p (measured 0.715); scaled to
    the torque the element carries ('torque') it gives tau_max within the fit's 1.1 % and integrates to
    the applied torque."""
    torque = 1.0
    m, e = cantilever("beam3243", 16, [0.0, 0.0, 0.0], torque=torque)
    a, b = H / 2, T / 2
    _, tau_hat, _ = _series(a, b, a, 0.0)
    J = _torsion_constant(a, b)
    tau_max = torque * abs(float(tau_hat)) / J  # positive twist: S_xz > 0 on the face y = +H/2
    ip = H * T * (H**2 + T**2) / 12
    k = 8
    twist = rc.improved_stresses(m, e, k, [[0.5, 0.5, 0.0]], torsion="twist")
    assert twist.kappa_x[0] == pytest.approx(torque / (E / 2 * ip), rel=2e-3)
    assert twist.S_xz[0] / tau_max == pytest.approx(J / ip, rel=0.02)
    g, w = np.polynomial.legendre.leggauss(8)
    Y, Z = np.meshgrid(g / 2, g / 2, indexing="ij")
    pts = np.stack([np.full(Y.size, 0.5), Y.ravel(), Z.ravel()], axis=1)
    full = rc.improved_stresses(m, e, k, pts, torsion="torque")
    top = rc.improved_stresses(m, e, k, [[0.5, 0.5, 0.0], [0.5, -0.5, 0.0]], torsion="torque")
    assert top.S_xz[0] == pytest.approx(tau_max, rel=0.015) and top.S_xz[1] == pytest.approx(-tau_max, rel=0.015)
    weights = np.outer(w, w).ravel() / 4 * H * T
    carried = np.sum(weights * (full.y * full.S_xz_torsion - full.z * full.S_xy_torsion))
    assert carried == pytest.approx(torque, rel=3e-3)
    assert np.max(np.abs(full.S_xy_shear)) < 1e-6 * tau_max and np.max(np.abs(full.S_xx)) < 1e-3 * tau_max


# ---- (c) F, E, S: finite differences, rigid motion ------------------------------------------------------
def _position(mesh, coords, k, pts):
    return recovery.slot_values(mesh, coords, k, (0,) * pts.shape[1], pts)


def _deformed(variant, seed=0):
    """A mesh of 2 elements and a smooth, non-trivial deformation of it (axial and shear stretch, bending)."""
    el = ElementType(variant)
    d = el.dim
    m = straight_line(el, [0.0] * d, [L] + [0.0] * (d - 1), 2, Material(E, 0.3, 1.0), Section("rectangle", H, T))
    rng = np.random.default_rng(seed)
    e = m.e_ref + 1e-3 * rng.normal(size=m.n_dof)
    return m, e


@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear", "beam3243"])
def test_deformation_gradient_by_finite_differences(variant):
    """F = dr/drbar by central differences of the interpolated r and rbar (basis_derivatives); E and S
    against the St. Venant-Kirchhoff law written here in NumPy (plane stress for the planar beams)."""
    m, e = _deformed(variant)
    el = m.element
    ndir = len(el.info.directions)
    rng = np.random.default_rng(3)
    pts = np.column_stack([rng.uniform(0.1, 0.9, 4)] + [rng.uniform(-0.4, 0.4, 4) for _ in range(ndir - 1)])
    res = recovery.recover(m, e, 1, pts)
    sizes = m.params[1, [el.params.index(s) for s in ("L", "H", "T")[:ndir]]]
    h = 1e-5
    for i, p in enumerate(pts):
        dr, drb = [], []
        for d in range(ndir):
            dp = np.zeros(ndir)
            dp[d] = h
            pp = np.array([p + dp, p - dp])
            rr, rb = _position(m, e, 1, pp), _position(m, m.e_ref, 1, pp)
            dr.append((rr[0] - rr[1]) / (2 * h * sizes[d]))
            drb.append((rb[0] - rb[1]) / (2 * h * sizes[d]))
        F = np.column_stack(dr) @ np.linalg.inv(np.column_stack(drb))
        assert res.F[i] == pytest.approx(F, abs=1e-8)
    Eg = res.E
    assert Eg == pytest.approx((np.einsum("nki,nkj->nij", res.F, res.F) - np.eye(ndir)) / 2, abs=1e-15)
    nu, mu = 0.3, E / 2.6
    lam = E * nu / (1 - nu**2) if ndir == 2 else E * nu / (1.3 * 0.4)
    S = lam * np.trace(Eg, axis1=1, axis2=2)[:, None, None] * np.eye(ndir) + 2 * mu * Eg
    assert res.S == pytest.approx(S, rel=1e-9, abs=1e-9 * E * np.max(np.abs(Eg)))
    sigma = np.einsum("nij,njk,nlk->nil", res.F, res.S, res.F) / res.J[:, None, None]
    assert res.sigma == pytest.approx(sigma, rel=1e-12, abs=1e-3)


def _rotation(d, angle=0.7):
    c, s = np.cos(angle), np.sin(angle)
    if d == 2:
        return np.array([[c, -s], [s, c]])
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + s * K + (1 - c) * K @ K


@pytest.mark.parametrize("variant", ["beam2d_full", "beam2d_linear", "beam3243", "cable2d", "cable3d"])
def test_rigid_rotation(variant):
    """Every nodal vector turned by R (and the mesh moved): E = 0, S = 0 (eps = kappa = 0) to round-off;
    a deformed state turned by R keeps E and S while sigma turns to R sigma R^T."""
    m, e = _deformed(variant, seed=1)
    d = m.element.dim
    R = _rotation(d)
    shift = np.zeros(m.nodes.shape[1:])
    shift[0] = 0.3  # positions move, gradients only turn

    def turn(coords):
        return (m.node_values(coords.copy()) @ R.T + shift).ravel()

    ndir = len(m.element.info.directions)
    pts = np.array([[0.2] + [0.3] * (ndir - 1), [0.9] + [-0.5] * (ndir - 1)])
    rigid = recovery.recover(m, turn(m.e_ref), 0, pts, fibre=[[0.01]], youngs_modulus=E)
    before, after = recovery.recover(m, e, 0, pts), recovery.recover(m, turn(e), 0, pts)
    if variant.startswith("cable"):
        assert np.max(np.abs(rigid.eps)) < 1e-14 and np.max(np.abs(rigid.kappa)) < 1e-12
        assert np.max(np.abs(rigid.sigma_xx)) < 1e-2  # Pa, against E eps ~ 1e8
        assert after.eps == pytest.approx(before.eps, abs=1e-14)
        return
    assert np.max(np.abs(rigid.E)) < 1e-15 and np.max(np.abs(rigid.S)) < 1e-4  # Pa
    assert rigid.F == pytest.approx(np.broadcast_to(R, rigid.F.shape), abs=1e-14)
    assert after.E == pytest.approx(before.E, abs=1e-15)
    scale = np.max(np.abs(before.S))
    assert after.S == pytest.approx(before.S, abs=1e-9 * scale)
    assert after.sigma == pytest.approx(R @ before.sigma @ R.T, abs=1e-9 * scale)


# ---- (d) uniaxial stretch ------------------------------------------------------------------------------
@pytest.mark.parametrize("variant, options, law", [
    ("beam3243", {"law": "svk"}, "svk3"), ("beam3243", {"law": "diagonal"}, "diagonal"),
    ("beam2d_full", {"hypothesis": "plane_stress"}, "svk2"), ("beam2d_linear", {}, "svk2"),
    ("cable2d", {"axial_strain": "biot"}, "biot"), ("cable3d", {"axial_strain": "green"}, "green")])
def test_uniaxial_stress_is_exact(variant, options, law):
    """Axial stretch lam = 1.05 with the section contracted so that the transverse stresses vanish:
    St. Venant-Kirchhoff then gives S_xx = E E_xx exactly, E_xx = (lam^2 - 1)/2, the lateral stretch
    lt^2 = 1 - 2 nu E_xx (plane stress and 3D alike); the diagonal D needs no contraction (lt = 1, S_yy = 0
    only because it has no Poisson term); sigma_xx = lam^2 S_xx / (lam lt^(d-1)); cables eps = lam - 1 (Biot)
    or (lam^2 - 1)/2 (Green), sigma = E eps."""
    nu, stretch = 0.3, 1.05
    options = dict(options)
    el = ElementType(variant, options, law=options.pop("law", None))
    d = el.dim
    m = straight_line(el, [0.0] * d, [L] + [0.0] * (d - 1), 2, Material(E, nu, 1.0), Section("rectangle", H, T))
    Exx = (stretch**2 - 1) / 2
    lt = 1.0 if law in ("diagonal", "biot", "green") else np.sqrt(1 - 2 * nu * Exx)
    nodes = m.node_values(m.e_ref.copy())
    for name in el.node_vectors:
        v = el.vector_index(name)
        nodes[:, v, 0] *= stretch if name in ("r", "r_x") else 1.0
        if name in ("r_y", "r_z"):
            nodes[:, v] *= lt
    e = nodes.ravel()
    ndir = len(el.info.directions)
    pts = np.array([[0.3] + [0.4] * (ndir - 1), [0.8] + [-0.2] * (ndir - 1)])
    res = recovery.recover(m, e, 1, pts, fibre=[[0.005]], youngs_modulus=E)
    if law in ("biot", "green"):
        eps = stretch - 1 if law == "biot" else Exx
        assert res.eps == pytest.approx(eps, rel=1e-12) and res.kappa == pytest.approx(0, abs=1e-12)
        assert res.sigma_xx == pytest.approx(E * eps, rel=1e-12)
        assert res.N == pytest.approx(E * A * eps, rel=1e-12)
        return
    S = np.zeros((d, d))
    S[0, 0] = E * Exx
    assert res.S == pytest.approx(np.broadcast_to(S, res.S.shape), abs=1e-9 * E * Exx)
    assert res.sigma[:, 0, 0] == pytest.approx(stretch * E * Exx / lt ** (d - 1), rel=1e-10)
    assert res.E[:, 0, 0] == pytest.approx(Exx, rel=1e-12)


# ---- results.json ---------------------------------------------------------------------------------------
def test_stress_summary_finds_the_largest_stress():
    """The summary that `ancfgen run` writes for static scenes: cable2d (E, half depth H/2) and beam3243 at
    the first Gauss point of the root element; beam3243's shear is 3 P / (2 A) on the neutral axis."""
    x1 = (1 - np.sqrt(0.6)) / 2 * L / 4  # first of 3 Gauss points of the root element
    m, e = cantilever("cable2d", 4, [0.0, P])
    s = rc.stress_summary(m, e, E, H / 2)
    assert s["axial"]["element"] == 0 and s["axial"]["xi"] == pytest.approx([x1 / (L / 4)])
    assert abs(s["axial"]["value"]) == pytest.approx(P * (L - x1) * (H / 2) / I_Y, rel=1e-3)
    assert s["shear"] is None
    m, e = cantilever("beam3243", 4, [0.0, P, 0.0])
    s = rc.stress_summary(m, e)
    assert s["axial"]["element"] == 0 and abs(s["axial"]["xi"][1]) == 0.5
    assert abs(s["axial"]["value"]) == pytest.approx(P * (L - L / 8) * (H / 2) / I_Y, rel=1e-5)
    assert s["shear"]["value"] == pytest.approx(1.5 * P / A, rel=1e-5) and s["shear"]["xi"][1] == 0.0


# ---- the recovered line strains are the kernels' own ---------------------------------------------------
@pytest.mark.parametrize("variant", ["cable2d", "cable3d"])
def test_line_strains_reproduce_the_energy_densities(variant):
    """At random points, straight and curved references, every option set: EA eps^2 / 2 |rbar_x| and
    EI kappa^2 / 2 |rbar_x| from the line_strains output (what recovery reports) equal the axial and bending
    terms' densities (point_gradient psi / L: the kernels' psi is density times the measure L)."""
    from itertools import product

    from ancfgen.kernels.variants import variant_info

    info = variant_info(variant)
    rng = np.random.default_rng(3)
    length, EA, EI = 0.7, 3.0, 2.0
    c_row = [{"L": length, "EA": EA, "EI": EI}.get(p, 1.0) for p in info.params]
    d = info.dim
    for options in (dict(zip(info.options, combo)) for combo in product(*info.options.values())):
        el = ElementType(variant, options)
        n = 6
        qx = rng.normal(size=(n, d)) + length * np.eye(d)[0]
        qxx = rng.normal(size=(n, d))
        qbx = np.tile(length * np.eye(d)[0], (n, 1))
        qbxx = np.where(np.arange(n)[:, None] < 3, 0.0, 0.05 * rng.normal(size=(n, d)))  # straight, then curved
        xi, c = np.full((n, 1), 0.3), np.tile(c_row, (n, 1))
        both = [np.ascontiguousarray(np.hstack(a)) for a in ((qx, qxx), (qbx, qbxx))]
        strains = getattr(el.module, f"output_{el.flavor.id}_line_strains")(*both, xi, c)
        eps, kappa = strains[:, 0], strains[:, 1]
        g0 = np.linalg.norm(qbx, axis=1) / length
        for term in el.flavor.terms:
            q, qb = (both if term.name == "bending" else (np.ascontiguousarray(qx), np.ascontiguousarray(qbx)))
            psi, _ = getattr(el.module, f"point_gradient_{el.flavor.id}_{term.name}")(q, qb, xi, c)
            expected = (EA * eps**2 if term.name == "axial" else EI * kappa**2) / 2 * g0
            np.testing.assert_allclose(psi / length, expected, rtol=1e-10, atol=1e-14, err_msg=f"{options} {term.name}")
