"""Reference solution: planar cantilever (extensible elastica) under a dead tip load.

Model (Reissner beam; shear deformation optional), reference arc length s in [0, L]:

    x'     = (1 + eps) cos(theta) - gamma sin(theta)
    y'     = (1 + eps) sin(theta) + gamma cos(theta)
    theta' = m / EI
    m'     = -(r' x n) = -(1 + eps) (cos(theta) Fy - sin(theta) Fx)

with constant internal force n = F = (Fx, Fy) (dead tip load, no distributed
load), axial force N = n . t = Fx cos(theta) + Fy sin(theta), t = (cos, sin),
axial strain eps = N / EA (eps = 0 for EA = inf, the inextensible elastica), shear strain
gamma = V / GAs with the shear force V = n . (-sin, cos) (gamma = 0 for GAs = inf, the default), and
planar cross product a x b = a_x b_y - a_y b_x.

Boundary conditions: x(0) = y(0) = theta(0) = 0 (clamped, tangent along +x),
m(L) = 0 (free end loaded by the force F only).

The boundary-value problem is solved with scipy.integrate.solve_bvp in
dimensionless variables (s/L, x/L, y/L, m L/EI, F L^2/EI), using continuation
in the load fraction from the straight configuration.  The branch obtained is
the one connected to the unloaded straight beam (for a compressive axial load
beyond buckling this is the trivial straight branch).

Only numpy and scipy are used: the reference of the tests, the reports and the studies is independent of the
finite-element code it checks.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_bvp

__all__ = ["cantilever_solution", "cantilever_tip"]

#: target accuracy of the tip position, relative to L
_ACCURACY = 1e-10
#: smallest tolerance solve_bvp accepts without clipping (100 * machine eps)
_MIN_TOL = 100.0 * np.finfo(float).eps
_MAX_NODES = 200_000


def _make_problem(fx: float, fy: float, kk: tuple[float, float]):
    """ODE right-hand side, its Jacobian and the BCs in dimensionless form.

    State Y = (x, y, theta, m) with x, y in units of L, m in units of EI/L;
    fx, fy = F L^2/EI; kk = (EI / (EA L^2), EI / (GAs L^2)) (0: inextensible, shear-rigid).
    """
    k, j = kk

    def fun(s, Y):
        th, m = Y[2], Y[3]
        c, sn = np.cos(th), np.sin(th)
        lam = 1.0 + k * (fx * c + fy * sn)          # stretch 1 + eps
        g = j * (fy * c - fx * sn)                  # shear strain gamma
        xp, yp = lam * c - g * sn, lam * sn + g * c
        return np.vstack((xp, yp, m, -(xp * fy - yp * fx)))

    def fun_jac(s, Y):
        th = Y[2]
        c, sn = np.cos(th), np.sin(th)
        N = fx * c + fy * sn                        # axial force
        Nt = fy * c - fx * sn                       # dN/dtheta (= transverse force)
        lam = 1.0 + k * N
        g = j * Nt
        J = np.zeros((4, 4, th.size))
        J[0, 2] = k * Nt * c - lam * sn + j * N * sn - g * c
        J[1, 2] = k * Nt * sn + lam * c - j * N * c - g * sn
        J[2, 3] = 1.0
        J[3, 2] = -(k * Nt * Nt - lam * N) - j * N * N + j * Nt * Nt
        return J

    def bc(Ya, Yb):
        return np.array([Ya[0], Ya[1], Ya[2], Yb[3]])

    def bc_jac(Ya, Yb):
        Ja = np.zeros((4, 4))
        Jb = np.zeros((4, 4))
        Ja[0, 0] = Ja[1, 1] = Ja[2, 2] = 1.0
        Jb[3, 3] = 1.0
        return Ja, Jb

    return fun, fun_jac, bc, bc_jac


def _solve(fx, fy, k, s, Y, tol, max_nodes=_MAX_NODES):
    fun, fun_jac, bc, bc_jac = _make_problem(fx, fy, k)
    return solve_bvp(fun, bc, s, Y, fun_jac=fun_jac, bc_jac=bc_jac,
                     tol=tol, max_nodes=max_nodes)


def _refine(s):
    """Mesh with the midpoints of every interval inserted."""
    mid = 0.5 * (s[:-1] + s[1:])
    out = np.empty(2 * s.size - 1)
    out[0::2] = s
    out[1::2] = mid
    return out


def _dimensionless_solution(fx, fy, k, tol):
    """Continuation in the load fraction; returns a converged solve_bvp result."""
    fmag = math.hypot(fx, fy)
    s = np.linspace(0.0, 1.0, 101)
    Y = np.zeros((4, s.size))
    Y[0] = s                                        # straight, unloaded beam
    if fmag == 0.0:
        return None, s, Y

    lam_done = 0.0
    step = min(1.0, 1.0 / fmag)
    ctol = max(tol, 1e-8)                           # cheaper tolerance while continuing
    while lam_done < 1.0:
        lam_try = min(1.0, lam_done + step)
        sol = _solve(lam_try * fx, lam_try * fy, k, s, Y, ctol)
        if sol.status == 0:
            lam_done = lam_try
            # resample on a uniform mesh: solve_bvp never removes nodes, and
            # rough intermediate iterates can inflate the mesh needlessly
            s = np.linspace(0.0, 1.0, min(sol.x.size, 401))
            Y = sol.sol(s)
            step = min(2.0 * step, 1.0)
        else:
            step *= 0.5
            if step < 1e-6:
                raise RuntimeError(
                    "cantilever_tip: load continuation failed at load fraction "
                    f"{lam_done:.6g}: {sol.message}")

    # final solve at the full load with the requested tolerance
    sol = _solve(fx, fy, k, s, Y, tol)
    if sol.status != 0:
        raise RuntimeError(f"cantilever_tip: solve_bvp failed: {sol.message}")
    return sol, sol.x, sol.y


def cantilever_solution(L: float, EI: float, EA: float, Fx: float, Fy: float,
                        *, tol: float = 1e-10, GAs: float = math.inf):
    """Solve the cantilever elastica and return the solve_bvp result.

    The returned object's ``sol(s_over_L)`` gives the dimensionless state
    (x/L, y/L, theta, m L/EI) as a function of s/L.  Returns ``None`` for a
    zero load (straight beam).  See :func:`cantilever_tip` for the model and
    the accuracy check.
    """
    return _solve_checked(L, EI, EA, Fx, Fy, tol, GAs)[0]


def _solve_checked(L, EI, EA, Fx, Fy, tol, GAs=math.inf):
    if not (L > 0 and EI > 0 and EA > 0 and GAs > 0):
        raise ValueError("L, EI, EA and GAs must be positive (EA and GAs may be math.inf)")
    k = tuple(0.0 if math.isinf(X) else EI / (X * L * L) for X in (EA, GAs))
    fx = Fx * L * L / EI
    fy = Fy * L * L / EI
    tol = max(float(tol), _MIN_TOL)

    sol, s, Y = _dimensionless_solution(fx, fy, k, tol)
    if sol is None:
        return None, (float(L), 0.0)
    tip = Y[:2, -1].copy()

    # accuracy check: re-solve on a refined mesh (midpoints inserted) with a
    # 10x tighter tolerance (or, if that is below solve_bvp's round-off floor,
    # the same tolerance); repeat until two successive tip positions agree to
    # better than _ACCURACY (relative to L)
    tight = tol
    for _ in range(3):
        tight = max(tight * 0.1, _MIN_TOL)
        s2 = _refine(s)
        # node cap: a tolerance below the round-off floor makes solve_bvp add
        # nodes without bound, so fail early in that case
        cap = min(_MAX_NODES, max(20_000, 3 * s2.size))
        sol2 = _solve(fx, fy, k, s2, sol.sol(s2), tight, cap)
        if sol2.status != 0:
            # tight tolerance below the round-off floor: finer mesh, same tol
            tight = tight * 10.0
            sol2 = _solve(fx, fy, k, s2, sol.sol(s2), tight)
        if sol2.status != 0:
            raise RuntimeError(
                f"cantilever_tip: solve_bvp failed in the accuracy check "
                f"(tol={tight:.1e}): {sol2.message}")
        tip2 = sol2.y[:2, -1].copy()
        diff = float(np.max(np.abs(tip2 - tip)))
        sol, s, tip = sol2, sol2.x, tip2
        if diff < _ACCURACY:
            break
    else:
        raise RuntimeError(
            f"cantilever_tip: tip position not converged to {_ACCURACY:g} L "
            f"(last change {diff:.3g} L)")
    return sol, (float(L * tip[0]), float(L * tip[1]))


def cantilever_tip(L: float, EI: float, EA: float, Fx: float, Fy: float,
                   *, tol: float = 1e-10, GAs: float = math.inf) -> tuple[float, float]:
    """Tip position (x(L), y(L)) of a clamped-free planar beam under a dead tip load.

    Equations (s in [0, L], constant internal force n = (Fx, Fy)):
        x' = (1+eps) cos(theta),  y' = (1+eps) sin(theta),  theta' = m/EI,
        m' = -(r' x n) = -(1+eps) (Fy cos(theta) - Fx sin(theta)),
        eps = N/EA,  N = Fx cos(theta) + Fy sin(theta)   (eps = 0 if EA = inf);
    with a finite shear stiffness GAs (Reissner's beam) r' gains gamma (-sin, cos), gamma = V/GAs,
    V = Fy cos(theta) - Fx sin(theta), and m' = -(r' x n).
    Boundary conditions: x(0) = y(0) = theta(0) = 0,  m(L) = 0.

    Solved in dimensionless form with scipy.integrate.solve_bvp (residual
    tolerance ``tol``) using load continuation from the straight beam.  The
    result is then checked by re-solving on a mesh with all midpoints inserted
    and tolerance tol/10 (or tol, if tol/10 is below the round-off floor;
    repeated up to 3 times) until the tip position
    changes by less than 1e-10 L; the refined value is returned.  With the
    default tol = 1e-10 the tip is accurate to ~1e-14 L (against the
    closed-form elliptic-integral solution, inextensible case).  Much smaller
    tol (<~1e-12) runs into the round-off floor of solve_bvp's residual
    estimate and fails.  Raises RuntimeError if solve_bvp fails or the check
    does not converge; ValueError for non-positive L, EI or EA.
    """
    return _solve_checked(L, EI, EA, Fx, Fy, tol, GAs)[1]


# --------------------------------------------------------------------------
# self-checks (run: python -m ancfgen.study.elastica)
# --------------------------------------------------------------------------

def _elliptic_inextensible(p):
    """Closed-form inextensible cantilever under vertical dead load P (p = P L^2/EI).

    Tip angle alpha from sqrt(p) = K(m) - F(phi1, m), m = (1 + sin alpha)/2,
    sin(phi1) = 1/sqrt(2m); then x/L = sqrt(2 sin(alpha)/p) and
    delta_v/L = 1 - 2 (E(m) - E(phi1, m)) / sqrt(p).
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

    def parts(alpha):
        m = 0.5 * (1.0 + math.sin(alpha))
        phi1 = math.asin(1.0 / math.sqrt(2.0 * m))
        return m, phi1

    def g(alpha):
        m, phi1 = parts(alpha)
        return ellipk(m) - ellipkinc(phi1, m) - math.sqrt(p)

    alpha = brentq(g, 1e-12, 0.5 * math.pi - 1e-12, xtol=1e-15, rtol=1e-15)
    m, phi1 = parts(alpha)
    x = math.sqrt(2.0 * math.sin(alpha) / p)
    dv = 1.0 - 2.0 * (ellipe(m) - ellipeinc(phi1, m)) / math.sqrt(p)
    return x, dv, alpha


def _main():
    import time

    L, EI = 2.0, 3.0

    print("Check 1: small load, inextensible, Fy = -1e-4 EI/L^2")
    Fy = -1e-4 * EI / L**2
    x, y = cantilever_tip(L, EI, math.inf, 0.0, Fy)
    lin = Fy * L**3 / (3.0 * EI)
    print(f"  y(L) = {y:.12e}   F L^3/(3EI) = {lin:.12e}   rel diff = {(y - lin) / lin:.3e}")
    print(f"  x(L)/L - 1 = {x / L - 1:.3e}")

    print("\nCheck 2: inextensible, Fy = -P  (literature: Bisshopp & Drucker 1945)")
    lit = {1.0: (0.30172, 0.05643), 10.0: (0.81061, 0.55500)}
    print("  PL^2/EI   dv/L (BVP)        dh/L (BVP)        dv/L (elliptic)   dh/L (elliptic)   "
          "|BVP-ellip|   lit dv   lit dh   diff dv    diff dh")
    for p in (1.0, 2.0, 5.0, 10.0, 20.0):
        x, y = cantilever_tip(L, EI, math.inf, 0.0, -p * EI / L**2)
        dv, dh = -y / L, (L - x) / L
        xe, dve, _ = _elliptic_inextensible(p)
        dhe = 1.0 - xe
        err = max(abs(dv - dve), abs(dh - dhe))
        line = (f"  {p:7.1f}   {dv:.12f}   {dh:.12f}   {dve:.12f}   {dhe:.12f}   {err:.2e}")
        if p in lit:
            lv, lh = lit[p]
            line += f"   {lv:.5f}  {lh:.5f}  {dv - lv:+.1e}  {dh - lh:+.1e}"
        print(line)

    print("\nCheck 3: extensible, purely axial load Fx")
    EA = 50.0
    for Fx in (5.0, -5.0):
        x, y = cantilever_tip(L, EI, EA, Fx, 0.0)
        ex = L * (1.0 + Fx / EA)
        print(f"  Fx = {Fx:+.1f}, EA = {EA}: x(L) = {x:.15f}  L(1+Fx/EA) = {ex:.15f}  "
              f"diff = {x - ex:.1e}  y(L) = {y:.1e}")

    print("\nExtensible, transverse load (p = 10, EA L^2/EI = 100 and 1e4, and inf):")
    for r in (1e2, 1e4, math.inf):
        x, y = cantilever_tip(L, EI, r * EI / L**2, 0.0, -10.0 * EI / L**2)
        print(f"  EA L^2/EI = {r:g}: x/L = {x / L:.12f}  y/L = {y / L:.12f}")

    print("\nTiming: one call at P L^2/EI = 10 (inextensible)")
    t0 = time.perf_counter()
    n = 5
    for _ in range(n):
        cantilever_tip(L, EI, math.inf, 0.0, -10.0 * EI / L**2)
    print(f"  {(time.perf_counter() - t0) / n * 1e3:.1f} ms per call")


if __name__ == "__main__":
    _main()
