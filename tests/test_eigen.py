"""Natural modes (ancfgen.solvers.eigen) against beam theory: Euler-Bernoulli, Timoshenko, the axially loaded beam.

Steel (E = 2.07e11 Pa, rho = 7850 kg/m^3), L = 1 m, width 0.01 m; height 0.01 m (slender, L/H = 100) or
0.1 m (thick, L/H = 10). References are computed here:

- Euler-Bernoulli: omega_n = (beta_n L)^2 sqrt(EI / (rho A L^4)), beta_n L the roots of cos(bL) cosh(bL) = -1
  (clamped-free) or +1 (free-free), standard (e.g. Blevins, Formulas for Natural Frequency and Mode Shape,
  table 8-1); solved with brentq and checked against the tabulated digits.
- Timoshenko (S. P. Timoshenko, Phil. Mag. 41 (1921) 744; cantilever conditions as in Han, Benaroya & Wei,
  J. Sound Vib. 225 (1999) 935): kGA (w'' - psi') + rho A omega^2 w = 0, EI psi'' + kGA (w' - psi) +
  rho I omega^2 psi = 0, w = psi = 0 at the clamp, psi' = w' - psi = 0 at the free end, with kappa = 1 (the
  plane-section kinematics of beam2d_full) and G = E / 2 (nu = 0). Solved as a transfer matrix expm(A L).
- Axially loaded Euler-Bernoulli beam: EI w'''' - N w'' = lambda rho A w, clamped-free with a dead axial end
  load (free end: w'' = 0, EI w''' - N w' = 0), also by a transfer matrix, in lambda = omega^2 (so that a
  compressed beam past buckling, lambda < 0, has a reference too).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sps
from scipy.integrate import quad
from scipy.optimize import brentq

from ancfgen.model.assembly import Assembly
from ancfgen.model.element import ElementType
from ancfgen.model.loads import LoadSet
from ancfgen.model.mesh import Material, Section, straight_line
from ancfgen.solvers.eigen import Modes, natural_modes
from ancfgen.solvers.static import StaticSettings, solve_static

E, RHO, L, WIDTH = 2.07e11, 7850.0, 1.0, 0.01
SLENDER, THICK = 0.01, 0.1  # heights: L/H = 100 and 10
CABLE_CLAMP = ("r", "r_x")
BEAM_CLAMP = ("r", "r_x", "r_y")
BETA_CLAMPED = (1.875104069, 4.694091133, 7.854757438, 10.995540735)
BETA_FREE = 4.730040745


def props(height: float) -> tuple[float, float, float, float]:
    """EI, EA, rho A, rho I."""
    area, inertia = WIDTH * height, WIDTH * height**3 / 12
    return E * inertia, E * area, RHO * area, RHO * inertia


def model(variant: str, height: float, n_el: int, root=()) -> tuple:
    """Straight beam along x on [0, L]; root: nodal vectors ("r_x") or components ("r_x.y") fixed at node 0."""
    mesh = straight_line(ElementType(variant), [0.0, 0.0], [L, 0.0], n_el, Material(E, 0.0, RHO),
                         Section("rectangle", height=height, width=WIDTH))
    fixed = np.zeros(mesh.n_dof, bool)
    for spec in root:
        name, _, comp = spec.partition(".")
        for i in ([0, 1] if not comp else ["xy".index(comp)]):
            fixed[mesh.dof(0, name, i)] = True
    return mesh, Assembly(mesh, fixed)


@cache
def modes_of(variant: str, height: float, n_el: int, root=(), k: int = 8) -> tuple:
    mesh, asm = model(variant, height, n_el, root)
    return mesh, natural_modes(asm, k=k)


def bending(mesh, modes: Modes) -> np.ndarray:
    """Modes whose transverse (y) displacement of the centreline dominates the axial (x) one."""
    r = np.array([mesh.dof(j, "r", 0) for j in range(mesh.n_nodes)])
    return (modes.shapes[:, r + 1] ** 2).sum(axis=1) > (modes.shapes[:, r] ** 2).sum(axis=1)


def bending_omegas(variant, height, n_el, root, count=4) -> np.ndarray:
    mesh, modes = modes_of(variant, height, n_el, root)
    found = modes.omegas[bending(mesh, modes)]
    assert len(found) >= count, (variant, height, n_el, modes.omegas)
    return found[:count]


def beta_roots(sign: float, count: int) -> np.ndarray:
    """The lowest positive roots of cos(b) cosh(b) = sign (-1: clamped-free, +1: free-free, whose b = 0 is
    skipped), one in each interval (j pi, (j + 1) pi)."""
    f = lambda b: np.cos(b) * np.cosh(b) - sign
    first = 0 if sign < 0 else 1
    return np.array([brentq(f, j * np.pi, (j + 1) * np.pi, xtol=1e-14) for j in range(first, first + count)])


def euler_bernoulli(height: float, beta) -> np.ndarray:
    EI, _, rhoA, _ = props(height)
    return np.asarray(beta) ** 2 * np.sqrt(EI / (rhoA * L**4))


def _roots(D, lo: float, hi: float, count: int, points: int = 1500) -> np.ndarray:
    grid = np.linspace(lo, hi, points)
    values = np.array([D(x) for x in grid])
    change = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
    roots = [brentq(D, grid[i], grid[i + 1], xtol=1e-15 * abs(grid[i + 1]), rtol=1e-14) for i in change]
    assert len(roots) >= count, roots
    return np.array(roots[:count])


@cache
def timoshenko(height: float, count: int = 4, shear: float = E / 2, rotary: bool = True) -> np.ndarray:
    """Cantilever omegas of the Timoshenko beam with kappa G A = shear * A (kappa = 1, G = E/2 by default).

    Below the cut-off omega^2 < kGA / rho I, w = exp(s x) solves it for s^2 = a^2 > 0 and s^2 = -b^2 < 0,
    the roots of EI s^4 + (rho I omega^2 + EI g) s^2 - g (kGA - rho I omega^2) = 0, g = rho A omega^2 / kGA,
    with psi' = w'' + g w. The basis exp(-a x), exp(a (x - L)), cos(b x), sin(b x) stays bounded on [0, L]
    (a transfer matrix expm(A L) loses digits on slender beams); the frequency equation is the determinant
    of the clamp (w = psi = 0 at 0) and free-end (psi' = 0, w' - psi = 0 at L) conditions."""
    EI, _, rhoA, rhoI = props(height)
    kGA, rhoI = shear * WIDTH * height, (rhoI if rotary else 0.0)

    def D(omega):
        g = rhoA * omega**2 / kGA
        c2, c0 = rhoI * omega**2 + EI * g, -g * (kGA - rhoI * omega**2)
        root = np.sqrt(c2**2 - 4 * EI * c0)
        a, b = np.sqrt((root - c2) / (2 * EI)), np.sqrt((root + c2) / (2 * EI))
        # per basis function: w(0), psi(0), psi'(L) L and the shear strain w'(L) - psi(L), simplified by
        # hand (w' - psi = -g w / s, resp. -g sin / b and g cos / b): it is O(g), small on a slender beam,
        # and computing it as a difference would lose the digits of the frequency
        rows = []
        for s, shift in ((-a, 0.0), (a, L)):
            at0, atL = np.exp(-s * shift), np.exp(s * (L - shift))
            rows.append([at0, (s * s + g) / s * at0, (s * s + g) * atL * L, -g / s * atL])
        c, n = np.cos(b * L), np.sin(b * L)
        rows.append([1.0, 0.0, (g - b * b) * c * L, -g * n / b])
        rows.append([0.0, -(g - b * b) / b, (g - b * b) * n * L, g * c / b])
        return np.linalg.det(np.array(rows))

    top = 1.2 * euler_bernoulli(height, BETA_CLAMPED[count - 1])
    return _roots(D, 1e-3 * top, top, count)


def axially_loaded(height: float, N: float, lo: float, hi: float) -> float:
    """Lowest lambda = omega^2 in [lo, hi] of EI w'''' - N w'' = lambda rho A w, clamped-free, dead end load
    (N > 0 tension). State (w, w', w'', w'''); clamp w = w' = 0; free end w'' = 0, EI w''' - N w' = 0."""
    EI, _, rhoA, _ = props(height)

    def D(lam):
        A = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [lam * rhoA / EI, 0, N / EI, 0]])
        P = sla.expm(A * L)
        a, b = P[:, 2], P[:, 3]
        return np.linalg.det([[a[2], b[2]], [EI * a[3] - N * a[1], EI * b[3] - N * b[1]]])

    return float(_roots(D, lo, hi, 1, points=400)[0])


def hermite_error(beta, n_el: int) -> np.ndarray:
    """Leading frequency error of the cubic Hermite (cable) elements with consistent mass, measured to
    follow (beta_n h)^4 / 1440 (an eigenvalue error (beta h)^4 / 720, h = L / n_el)."""
    return (np.asarray(beta) * L / n_el) ** 4 / 1440


# ---- references -----------------------------------------------------------------------------------------
def test_euler_bernoulli_roots_match_the_tabulated_values():
    np.testing.assert_allclose(beta_roots(-1.0, 4), BETA_CLAMPED, rtol=0, atol=1e-9)
    np.testing.assert_allclose(beta_roots(+1.0, 1), [BETA_FREE], rtol=0, atol=1e-9)


def test_timoshenko_reference_reduces_to_euler_bernoulli():
    """Stiff shear and no rotary inertia: the Timoshenko transfer-matrix solution gives Euler-Bernoulli."""
    for height in (SLENDER, THICK):
        stiff = timoshenko(height, shear=1e6 * E, rotary=False)
        np.testing.assert_allclose(stiff, euler_bernoulli(height, BETA_CLAMPED), rtol=1e-7)  # shear: 6e-8
    # and the physical correction is of the expected size ~ (beta r / L)^2: 0.6 % .. 14 % at L/H = 10
    drop = 1 - timoshenko(THICK) / euler_bernoulli(THICK, BETA_CLAMPED)
    np.testing.assert_allclose(drop, [5.747e-3, 3.804e-2, 8.288e-2, 1.3695e-1], rtol=1e-3)


# ---- 1. cable2d cantilever ------------------------------------------------------------------------------
def test_cable_cantilever_bending_frequencies_against_euler_bernoulli():
    """16 elements: modes 1-3 within 1e-4 of Euler-Bernoulli, mode 4 NOT (1.51e-4): the error is the cubic
    Hermite h^4 error (beta_n h)^4 / 1440 (1.31e-7, 5.11e-6, 3.98e-5, 1.51e-4 measured at 16 elements;
    7.8e-9 .. 9.62e-6 at 32), which the modes follow within 2.4 % (mode 1 at 32 elements: 5 %, where the
    roundoff of the smallest eigenvalue, ~ 1e-19 spread^2 = 1e-10, starts to show)."""
    eb = euler_bernoulli(SLENDER, BETA_CLAMPED)
    err16 = bending_omegas("cable2d", SLENDER, 16, CABLE_CLAMP) / eb - 1
    err32 = bending_omegas("cable2d", SLENDER, 32, CABLE_CLAMP) / eb - 1
    assert np.all(np.abs(err16[:3]) < 1e-4), err16
    assert 1e-4 < err16[3] < 1.6e-4, err16  # the 1e-4 target is missed by mode 4 at 16 elements
    assert np.all(np.abs(err32) < 1.1e-5), err32
    np.testing.assert_allclose(err16, hermite_error(BETA_CLAMPED, 16), rtol=0.1)
    np.testing.assert_allclose(err32, hermite_error(BETA_CLAMPED, 32), rtol=0.1)
    # the cable has no shear or rotary inertia: the same relative errors on the thick section
    np.testing.assert_allclose(bending_omegas("cable2d", THICK, 16, CABLE_CLAMP)
                               / euler_bernoulli(THICK, BETA_CLAMPED) - 1, err16, rtol=1e-4, atol=1e-9)


def test_cable_cantilever_axial_frequency_and_the_stretch_clamp():
    """First axial mode of the clamped-free bar, omega = (pi / 2) sqrt(E / rho) / L. Clamping the slope
    direction only (r, r_x.y) it is within 1e-4 at 16 elements (measured 1.4e-11). Clamping all of r_x also
    fixes the axial strain at the root, u'(0) = 0, which a real clamp does not: that costs an O(h) error
    (measured 1.49e-2, 7.42e-3, 3.70e-3 at 8, 16, 32 elements) and leaves the bending modes unchanged."""
    exact = np.pi / 2 * np.sqrt(E / RHO) / L
    for root, check in ((("r", "r_x.y"), lambda err: abs(err) < 1e-4),
                        (CABLE_CLAMP, lambda err: 6.9e-3 < err < 8e-3)):
        mesh, modes = modes_of("cable2d", SLENDER, 16, root)
        err = modes.omegas[~bending(mesh, modes)][0] / exact - 1
        assert check(err), (root, err)
    halving = []
    for n_el in (16, 32):
        mesh, modes = modes_of("cable2d", SLENDER, n_el, CABLE_CLAMP)
        halving.append(modes.omegas[~bending(mesh, modes)][0] / exact - 1)
    assert 1.9 < halving[0] / halving[1] < 2.1, halving
    np.testing.assert_allclose(bending_omegas("cable2d", SLENDER, 16, ("r", "r_x.y")),
                               bending_omegas("cable2d", SLENDER, 16, CABLE_CLAMP), rtol=1e-10)


# ---- 2. beam2d_full cantilever --------------------------------------------------------------------------
# Relative errors of the lowest four bending frequencies against Timoshenko with kappa = 1 (the element's own
# limit), clamp r, r_x, r_y, plane stress, nu = 0, default quadrature, measured:
MEASURED_BEAM = {
    (SLENDER, 16): [7.574e-4, 5.309e-3, 1.2736e-2, 2.3739e-2],
    (SLENDER, 32): [1.894e-4, 1.323e-3, 3.158e-3, 5.845e-3],
    (THICK, 16): [7.955e-4, 5.529e-3, 1.2464e-2, 2.1454e-2],
    (THICK, 32): [2.103e-4, 1.508e-3, 3.415e-3, 5.870e-3],
}


@pytest.mark.parametrize("height", [SLENDER, THICK], ids=["slender", "thick"])
def test_beam2d_full_cantilever_frequencies_documented(height):
    """Documents a deficiency: beam2d_full does NOT reach 1e-4 at 16 elements. The errors (above) come
    from the mild shear locking of its linear r_y against the cubic deflection (second order, error / 4 per
    halving: ~0.2 (beta_n h)^2 for the first modes); on the slender beam they are the same against
    Euler-Bernoulli, which the Timoshenko correction ((beta_n r / L)^2 scale: 5.7e-5 .. 1.8e-3 at L/H = 100)
    hardly changes. Fails if the element gets worse, and also if it gets better (update this table, the
    report and the study)."""
    tim = timoshenko(height)
    for n_el in (16, 32):
        err = bending_omegas("beam2d_full", height, n_el, BEAM_CLAMP) / tim - 1
        np.testing.assert_allclose(err, MEASURED_BEAM[height, n_el], rtol=0.02)
    err16 = bending_omegas("beam2d_full", height, 16, BEAM_CLAMP) / tim - 1
    assert err16.min() > 1e-4  # the 1e-4 target of the issue is not met by any of the four modes
    if height == SLENDER:
        eb = euler_bernoulli(height, BETA_CLAMPED)
        np.testing.assert_allclose(bending_omegas("beam2d_full", height, 16, BEAM_CLAMP) / eb - 1,
                                   [6.99e-4, 4.90e-3, 1.18e-2, 2.19e-2], rtol=0.02)


@pytest.mark.parametrize("height", [SLENDER, THICK], ids=["slender", "thick"])
def test_beam2d_full_converges_to_timoshenko_with_kappa_one(height):
    """With a Timoshenko clamp (r and r_y fixed, r_x free) the error falls by 4.00 per halving (measured
    4.000 .. 4.066 from 16 to 32 to 64 to 128 elements) and the Richardson extrapolation of 64 and 128
    elements lands within 1e-6 of the kappa = 1 Timoshenko reference (measured |.| <= 4.9e-7): the element's
    limit is Timoshenko with kappa = 1, not Euler-Bernoulli, and not Cowper's kappa."""
    tim = timoshenko(height)
    err = {n: bending_omegas("beam2d_full", height, n, ("r", "r_y")) / tim - 1 for n in (32, 64, 128)}
    assert np.all((err[32] / err[64] > 3.95) & (err[32] / err[64] < 4.1)), err
    assert np.all((err[64] / err[128] > 3.95) & (err[64] / err[128] < 4.1)), err
    assert np.abs(err[128] - (err[64] - err[128]) / 3).max() < 1e-6, err


def test_beam2d_full_root_slope_clamp_adds_a_first_order_stiffening_on_the_thick_beam():
    """Also fixing r_x at the root imposes w'(0) = 0, hence zero shear strain at the clamp, which the
    Timoshenko beam does not have: on the thick beam it stiffens mode 4 by 5.78e-4 at 64 and 2.89e-4 at 128
    elements (first order, halving), so the clamp of the issue converges to the same limit, more slowly."""
    tim = timoshenko(THICK)
    diff = [bending_omegas("beam2d_full", THICK, n, BEAM_CLAMP)[3] / tim[3]
            - bending_omegas("beam2d_full", THICK, n, ("r", "r_y"))[3] / tim[3] for n in (64, 128)]
    assert 5e-4 < diff[0] < 6.5e-4 and 1.8 < diff[0] / diff[1] < 2.2, diff


# ---- 3. free-free ---------------------------------------------------------------------------------------
def rigid_motions(mesh) -> np.ndarray:
    """(n_dof, 3): translations in x and y, and the infinitesimal rotation about the origin (every nodal
    vector, position or gradient, turned by J = [[0, -1], [1, 0]])."""
    nodes = mesh.nodes
    tx, ty = np.zeros_like(nodes), np.zeros_like(nodes)
    tx[:, 0, 0], ty[:, 0, 1] = 1.0, 1.0
    rot = np.stack([-nodes[..., 1], nodes[..., 0]], axis=-1)
    return np.stack([tx.ravel(), ty.ravel(), rot.ravel()], axis=1)


def test_free_free_cable_rigid_modes_and_first_elastic_frequency():
    """No fixed DOFs, L/H = 10, 16 elements: three rigid-body modes at |omega| < 1e-6 omega_1 (measured
    3.2e-7) and the first elastic mode within 1e-5 of Euler-Bernoulli (beta_1 L = 4.730040745; measured
    5.24e-6 = (beta h)^4 / 1440 within 1.3 %)."""
    _, modes = modes_of("cable2d", THICK, 16)
    omega1 = euler_bernoulli(THICK, BETA_FREE)
    assert np.all(np.abs(modes.omegas[:3]) < 1e-6 * modes.omegas[3]), modes.omegas[:4]
    err = modes.omegas[3] / omega1 - 1
    assert abs(err) < 1e-5 and abs(err / hermite_error(BETA_FREE, 16) - 1) < 0.05, err
    assert modes.spread == pytest.approx(modes.omega_max / modes.omegas[3], rel=1e-12)  # skips rigid modes


@pytest.mark.parametrize("variant", ["cable2d", "beam2d_full"])
def test_rigid_modes_span_the_rigid_motions_at_the_roundoff_floor(variant):
    """Slender (L/H = 100), 16 elements. The rigid modes come out at the roundoff floor of K, |omega| ~ 1e-9
    omega_max (measured 1.6e-9 and 5.4e-10): below 1e-8 omega_max, but NOT below 1e-6 omega_1 here (3.8e-6
    and 2.9e-6 measured: omega_max / omega_1 is 2.4e3 .. 5.4e3), which a free-free test on a slender beam
    cannot ask for. They are separated from the first elastic mode by 2.6e5 and 3.4e5, and their shapes are
    the rigid motions."""
    mesh, modes = modes_of(variant, SLENDER, 16)
    assert np.all(np.abs(modes.omegas[:3]) < 1e-8 * modes.omega_max), modes.omegas[:4]
    assert modes.omegas[3] > 1e5 * np.abs(modes.omegas[:3]).max()
    R = rigid_motions(mesh)
    coef, *_ = np.linalg.lstsq(R, modes.shapes[:3].T, rcond=None)
    assert np.linalg.norm(R @ coef - modes.shapes[:3].T) < 1e-8 * np.linalg.norm(modes.shapes[:3])
    assert np.linalg.matrix_rank(coef, tol=1e-6 * np.abs(coef).max()) == 3  # all three rigid motions


# ---- 4. constraints -------------------------------------------------------------------------------------
@pytest.mark.parametrize("variant, height, root", [("cable2d", SLENDER, CABLE_CLAMP),
                                                    ("beam2d_full", THICK, BEAM_CLAMP)])
def test_constraint_elimination_equals_fixed_dofs(variant, height, root):
    """A free mesh with G = the identity rows of the root DOFs gives the fixed-DOF cantilever (measured
    1.1e-12 and 6.8e-13 relative); so do scaled, reordered or mixed rows of a sparse G (same null space)."""
    mesh, reference = modes_of(variant, height, 16, root)
    fixed = model(variant, height, 16, root)[1].fixed
    _, free_asm = model(variant, height, 16)
    G = np.eye(mesh.n_dof)[np.flatnonzero(fixed)]
    mixing = np.linalg.qr(np.random.default_rng(3).standard_normal((len(G), len(G))))[0]
    for g in (G, sps.csr_matrix(3.0 * G[::-1]), mixing @ G):
        modes = natural_modes(free_asm, k=8, G=g)
        np.testing.assert_allclose(modes.omegas, reference.omegas, rtol=1e-10)
        assert modes.omega_max == pytest.approx(reference.omega_max, rel=1e-10)
        assert np.abs(modes.shapes[:, fixed]).max() < 1e-12  # the constrained DOFs do not move
        overlap = np.abs(np.sum(modes.shapes * reference.shapes, axis=1)) / np.sum(reference.shapes**2, axis=1)
        np.testing.assert_allclose(overlap, 1.0, atol=1e-8)


def test_redundant_or_malformed_constraints_are_refused():
    mesh, asm = model("cable2d", SLENDER, 4)
    G = np.eye(mesh.n_dof)[:4]
    with pytest.raises(ValueError, match="redundant.*5 rows but rank 4"):
        natural_modes(asm, G=np.vstack([G, G[1]]))
    with pytest.raises(ValueError, match="redundant.*rank 3"):
        natural_modes(asm, G=np.vstack([G[:3], G[0] + 2 * G[2]]))
    with pytest.raises(ValueError, match="n_free"):
        natural_modes(asm, G=G[:, :-1])
    with pytest.raises(ValueError, match="no free motion"):
        natural_modes(asm, G=np.eye(mesh.n_dof))
    no_rows = natural_modes(asm, G=np.zeros((0, mesh.n_dof)))  # nothing to eliminate
    np.testing.assert_allclose(no_rows.omegas[3:], natural_modes(asm).omegas[3:], rtol=1e-8)


# ---- 5. prestress ---------------------------------------------------------------------------------------
def cantilever_mode_ratio() -> float:
    """int phi'^2 / int phi^2 (times L^2) of the first Euler-Bernoulli cantilever mode (4.6478)."""
    b = BETA_CLAMPED[0]
    s = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    phi = lambda x: np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
    dphi = lambda x: b * (np.sinh(b * x) + np.sin(b * x) - s * (np.cosh(b * x) - np.cos(b * x)))
    return quad(lambda x: dphi(x) ** 2, 0, 1)[0] / quad(lambda x: phi(x) ** 2, 0, 1)[0]


def test_tension_stiffens_the_first_bending_mode():
    """Tip force P = 2 EI / L^2 along the axis, solved statically; modes about that state (the geometric
    stiffness comes with the exact tangent). lambda = omega^2 rises by 71.65 % (the axially loaded beam; the
    Rayleigh quotient of the unloaded mode, lambda_0 + P int phi'^2 / (rho A int phi^2), bounds it from
    above at 75.19 %). FE within 5e-5 of the reference (measured 9.0e-6: what is left is the O(P / EA) =
    1.7e-5 stretch of the bar, which the reference with N / (1 + P / EA) only partly captures)."""
    EI, EA, rhoA, _ = props(SLENDER)
    P = 2 * EI / L**2
    mesh, asm = model("cable2d", SLENDER, 16, CABLE_CLAMP)
    loads = LoadSet(mesh)
    loads.add_force(16, [P, 0.0])
    result = solve_static(asm, loads, StaticSettings(), length_scale=L)
    assert result.converged, result.message
    loaded = natural_modes(asm, k=4, e=result.e)
    unloaded = modes_of("cable2d", SLENDER, 16, CABLE_CLAMP)[1]
    assert bending(mesh, loaded)[0] and bending(mesh, unloaded)[0]
    lam0 = euler_bernoulli(SLENDER, BETA_CLAMPED[0]) ** 2
    rayleigh = lam0 + P * cantilever_mode_ratio() / (rhoA * L**2)
    assert axially_loaded(SLENDER, 0.0, 0.5 * lam0, 1.5 * lam0) == pytest.approx(lam0, rel=1e-8)
    ref = axially_loaded(SLENDER, P / (1 + P / EA), lam0, rayleigh)
    assert lam0 < ref < rayleigh and ref / lam0 == pytest.approx(1.7165, abs=1e-4)
    assert loaded.omegas[0] > 1.3 * unloaded.omegas[0]
    assert loaded.omegas[0] / np.sqrt(ref) - 1 == pytest.approx(0, abs=5e-5)


def test_compression_past_buckling_gives_a_negative_omega_not_nan():
    """A uniformly compressed straight cantilever (axial strain -eps with EA eps = 2 P_cr, P_cr = pi^2 EI /
    (4 L^2)) is unstable: lambda_1 < 0, reported as omega_1 = -sqrt(|lambda_1|), within 1e-4 of the axially
    loaded beam (measured 5.2e-5); at EA eps = P_cr / 2 it is stable and softened."""
    EI, EA, _, _ = props(SLENDER)
    mesh, asm = model("cable2d", SLENDER, 16, CABLE_CLAMP)
    lam0 = euler_bernoulli(SLENDER, BETA_CLAMPED[0]) ** 2
    for factor in (0.5, 2.0):
        eps = factor * np.pi**2 * EI / (4 * L**2) / EA
        e = mesh.e_ref.copy()
        nodes = mesh.node_values(e)
        nodes[:, 0, 0] *= 1 - eps
        nodes[:, 1, 0] = 1 - eps
        modes = natural_modes(asm, k=3, e=e)
        assert np.all(np.isfinite(modes.omegas)) and np.all(np.isfinite(modes.shapes))
        ref = axially_loaded(SLENDER, -EA * eps / (1 - eps), -3 * lam0, 3 * lam0)
        assert np.sign(modes.omegas[0]) == np.sign(ref) == (1 if factor < 1 else -1)
        assert modes.omegas[0] / (np.sign(ref) * np.sqrt(abs(ref))) - 1 == pytest.approx(0, abs=1e-4)
        assert modes.omegas[1] > 0


# ---- 6. omega_max and spread ----------------------------------------------------------------------------
def test_omega_max_and_spread_grow_with_refinement():
    """Cable cantilevers, 8 -> 16 elements. The top of the spectrum is whichever grows faster of the axial
    omega_max ~ sqrt(E / rho) / h and the bending omega_max ~ sqrt(EI / rho A) / h^2. Slender (L/H = 100):
    axial on these meshes, spread 7526 -> 15052, growth 2.000 (like n). Thick (L/H = 10): bending, spread
    1090 -> 4360, growth 4.000 (like n^2)."""
    for height, growth in ((SLENDER, 2.0), (THICK, 4.0)):
        coarse, fine = (modes_of("cable2d", height, n, CABLE_CLAMP)[1] for n in (8, 16))
        for modes in (coarse, fine):
            assert np.isfinite(modes.omega_max) and np.isfinite(modes.spread) and modes.spread > 1
            assert modes.spread == pytest.approx(modes.omega_max / modes.omegas[0], rel=1e-14)
        assert fine.spread / coarse.spread == pytest.approx(growth, rel=0.02), (coarse.spread, fine.spread)


@pytest.mark.parametrize("variant, root", [("cable2d", CABLE_CLAMP), ("beam2d_full", BEAM_CLAMP)])
def test_omega_max_matches_a_dense_solve_and_the_element_bound(variant, root):
    """omega_max = sqrt of the largest eigenvalue of the dense (K, M) to 1e-10, and below the largest
    element's own omega_max (Irons-Treharne: the global spectrum lies within the elements' spectra;
    measured ratio 0.732 for the slender cable)."""
    mesh, asm = model(variant, SLENDER, 8, root)
    modes = natural_modes(asm, k=2)
    _, K, _ = asm.internal(mesh.e_ref)
    M = asm.mass_matrix()[asm.free][:, asm.free]
    dense = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)
    assert modes.omega_max == pytest.approx(np.sqrt(dense[-1]), rel=1e-10)
    np.testing.assert_allclose(modes.omegas ** 2, dense[:2], rtol=1e-6)
    one = straight_line(ElementType(variant), [0.0, 0.0], [L / 8, 0.0], 1, Material(E, 0.0, RHO),
                        Section("rectangle", height=SLENDER, width=WIDTH))
    np.testing.assert_array_equal(one.params[0], mesh.params[0])
    element = natural_modes(Assembly(one, np.zeros(one.n_dof, bool)), k=1).omega_max
    assert modes.omega_max <= element * (1 + 1e-12)
    assert modes.omega_max > 0.5 * element


# ---- the modes themselves -------------------------------------------------------------------------------
@pytest.mark.parametrize("variant, root", [("cable2d", CABLE_CLAMP), ("beam2d_full", BEAM_CLAMP)])
def test_shapes_are_mass_normalized_on_all_dofs(variant, root):
    mesh, asm = model(variant, THICK, 8, root)
    modes = natural_modes(asm, k=6)
    M = asm.mass_matrix()
    np.testing.assert_allclose(modes.shapes @ (M @ modes.shapes.T), np.eye(6), atol=1e-9)
    assert np.all(modes.shapes[:, asm.fixed] == 0.0)
    _, K, _ = asm.internal(mesh.e_ref)
    phi = modes.shapes[:, asm.free]
    np.testing.assert_allclose(phi @ (K @ phi.T), np.diag(modes.omegas**2), atol=1e-9 * modes.omegas[-1] ** 2)
    assert np.all(np.diff(modes.omegas) > 0)
    np.testing.assert_allclose(modes.frequencies, modes.omegas / (2 * np.pi), rtol=1e-15)
    big = np.argmax(np.abs(modes.shapes), axis=1)
    assert np.all(modes.shapes[np.arange(6), big] > 0)  # deterministic sign


def test_small_problem_and_bad_arguments():
    """k larger than the free DOFs: all of them, by a dense solve; errors are reported, not NaN."""
    mesh, asm = model("cable2d", SLENDER, 1, CABLE_CLAMP)
    modes = natural_modes(asm, k=20)
    assert modes.omegas.shape == (4,) and modes.shapes.shape == (4, mesh.n_dof)
    assert modes.omega_max == pytest.approx(modes.omegas[-1], rel=1e-12)
    with pytest.raises(ValueError, match="k >= 1"):
        natural_modes(asm, k=0)
    with pytest.raises(ValueError, match="finite vector"):
        natural_modes(asm, e=mesh.e_ref[:-1])
    everything = Assembly(mesh, np.ones(mesh.n_dof, bool))
    with pytest.raises(ValueError, match="every DOF is fixed"):
        natural_modes(everything)
