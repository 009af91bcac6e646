"""Reference solutions of beam theory for the continuum beams' section laws (tests/test_timoshenko_law.py,
benchmarks/thick_beams.py): Saint-Venant's torsion constant of a rectangle, Timoshenko's natural frequencies,
and Kirchhoff's rod in space.

- ``prandtl_torsion_constant``: Prandtl's stress function, Laplacian phi = -2 in the section and phi = 0 on
  its boundary, J = 2 int phi dA; the 5-point Laplacian on three grids (20, 40, 80 intervals across the
  shorter side) and two Richardson extrapolations (the error falls as h^2, h^4): measured 1.6e-7 (square) to
  2e-8 (4 : 1) of the series of ancfgen.model.mesh.Section.
- ``timoshenko_omegas``: the harmonic Timoshenko equations k G A (w'' - psi') + rho A w^2 w = 0,
  E I psi'' + k G A (w' - psi) + rho I w^2 psi = 0 by Chebyshev collocation (each equation divided by its
  stiffness, the boundary rows replaced by the supports), clamped-free or simply supported; against the
  simply supported closed form (``simply_supported_omega``) 1e-13 at 30 points.
- ``kirchhoff_tip``: Kirchhoff's rod (inextensible, unshearable), clamped at s = 0 along x with its body frame
  [x, y, z] there, under a dead tip force F and moment M: r' = d_1, R' = R [kappa]x, kappa = C^-1 R^T m,
  m' = -r' x F, m(L) = M, C = diag(G J, E int z^2 dA, E int y^2 dA); shooting on m(0) (solve_ivp DOP853 at
  rtol 1e-12, scipy.optimize.root) with load continuation.

Only numpy and scipy are used: the references are independent of the finite-element code they check.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.integrate import solve_ivp
from scipy.optimize import root

__all__ = ["kirchhoff_tip", "prandtl_torsion_constant", "simply_supported_omega", "timoshenko_omegas"]


def prandtl_torsion_constant(height: float, width: float) -> float:
    """J = 2 int phi dA of Prandtl's stress function on the height x width rectangle (module docstring)."""
    def on_grid(n: int) -> float:
        h = min(height, width) / n
        ny, nz = round(height / h), round(width / h)

        def second(m: int) -> sps.csr_matrix:
            return sps.csr_matrix(sps.eye(m - 1, k=-1) - 2 * sps.eye(m - 1) + sps.eye(m - 1, k=1)) * (1 / h**2)

        phi = spla.spsolve(sps.kronsum(second(nz), second(ny)).tocsc(), -2 * np.ones((ny - 1) * (nz - 1)))
        return float(2 * phi.sum() * h * h)  # the trapezoidal rule (phi = 0 on the boundary)

    J = [on_grid(n) for n in (20, 40, 80)]
    once = [(4 * J[1] - J[0]) / 3, (4 * J[2] - J[1]) / 3]
    return (16 * once[1] - once[0]) / 15


def _chebyshev(n: int, length: float) -> np.ndarray:
    """The Chebyshev differentiation matrix d/ds on s = length (1 - x) / 2 (s_0 = 0, s_n = length)."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    D = np.outer(c, 1 / c) / (x[:, None] - x[None, :] + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    return -2 / length * D


def timoshenko_omegas(support: str, L: float, EI: float, kGA: float, rhoA: float, rhoI: float, count: int,
                      n: int = 30) -> np.ndarray:
    """The ``count`` lowest circular frequencies (rad/s) of a Timoshenko beam of length L, ``support``
    "cantilever" (clamped at 0, free at L) or "simple" (w = 0 and psi' = 0 at both ends)."""
    if support not in ("cantilever", "simple"):
        raise ValueError(f"support must be 'cantilever' or 'simple', got {support!r}")
    D = _chebyshev(n, L)
    Id, Z = np.eye(n + 1), np.zeros((n + 1, n + 1))
    c = kGA / EI * L**2
    K = -np.block([[D @ D, -D / L], [c * D * L, D @ D - c / L**2 * Id]])
    M = np.block([[rhoA / kGA * Id, Z], [Z, rhoI / EI * Id]])

    def row(field: int, k: int, derivative: bool) -> np.ndarray:
        out = np.zeros(2 * (n + 1))
        out[field * (n + 1):(field + 1) * (n + 1)] = D[k] if derivative else Id[k]
        return out

    w, psi = 0, 1
    rows = {"cantilever": [(0, row(w, 0, False)), (n, row(w, n, True) - row(psi, n, False)),
                           (n + 1, row(psi, 0, False)), (2 * n + 1, row(psi, n, True))],
            "simple": [(0, row(w, 0, False)), (n, row(w, n, False)), (n + 1, row(psi, 0, True)),
                       (2 * n + 1, row(psi, n, True))]}[support]
    for i, r in rows:
        K[i], M[i] = r, 0.0
    lam = sla.eig(K, M, right=False)
    lam = np.sort(lam[np.isfinite(lam) & (np.abs(lam.imag) < 1e-8 * np.abs(lam)) & (lam.real > 0)].real)
    return np.sqrt(lam[:count])


def simply_supported_omega(m: int, L: float, EI: float, kGA: float, rhoA: float, rhoI: float) -> float:
    """Mode m's bending root of (k G A q^2 - rho A w^2)(E I q^2 + k G A - rho I w^2) = (k G A q)^2, q = m pi / L."""
    q = m * np.pi / L
    a, b = rhoA * rhoI, -(rhoA * (EI * q**2 + kGA) + rhoI * kGA * q**2)
    c = kGA * q**2 * (EI * q**2 + kGA) - (kGA * q) ** 2
    return float(np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)))


def kirchhoff_tip(L: float, stiffness, force, moment, steps: int = 8) -> np.ndarray:
    """Tip position of Kirchhoff's rod (module docstring); ``stiffness`` = (G J, E int z^2 dA, E int y^2 dA)."""
    C, F, M = (np.asarray(v, float) for v in (stiffness, force, moment))

    def shoot(m0: np.ndarray, f: np.ndarray) -> np.ndarray:
        def rhs(_s: float, y: np.ndarray) -> np.ndarray:
            R = y[3:12].reshape(3, 3)
            k = (R.T @ y[12:]) / C
            K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
            return np.hstack([R[:, 0], (R @ K).ravel(), -np.cross(R[:, 0], f)])

        y0 = np.hstack([np.zeros(3), np.eye(3).ravel(), m0])
        return solve_ivp(rhs, (0, L), y0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]

    def residual(lam: float) -> Callable[[np.ndarray], np.ndarray]:
        return lambda m: shoot(m, lam * F)[12:] - lam * M

    m0 = np.zeros(3)
    for lam in np.linspace(0, 1, steps + 1)[1:]:
        solution = root(residual(float(lam)), m0, tol=1e-13)
        if not solution.success:
            raise RuntimeError(f"kirchhoff_tip: shooting failed at load factor {lam:.3g}: {solution.message}")
        m0 = solution.x
    return shoot(m0, F)[:3]
