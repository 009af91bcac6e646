"""Natural frequencies and mode shapes of the structure linearized about a configuration.

Small vibrations about an equilibrium state e (the reference, or a solved static state) obey
M q'' + K q = 0 on the free DOFs, with K = dQ_int/de the exact tangent of the internal forces at e (so a
prestressed state brings its geometric stiffness along) and M the constant mass matrix. Harmonic motion
q = phi cos(omega t) gives the generalized symmetric eigenproblem

    K phi = omega^2 M phi,        phi^T M phi = 1 (mass-normalized),   f = omega / (2 pi).

Only the internal forces enter K: configuration-dependent loads (nodal moments, follower forces) would add
a load stiffness -dF_ext/de, which is not included; dead forces (constant nodal forces, gravity) have none.

Extra linear(ized) constraints G dq = 0 (G: m x n_free, full row rank) are eliminated with an orthonormal
null-space basis T (G T = 0, T^T T = I, from a QR factorization of G^T): q = T z and the projected problem
T^T K T z = omega^2 T^T M T z is solved. T is dense, n_free x (n_free - m): meant for a few thousand free
DOFs at most (the QR costs O(n_free^3) time and O(n_free^2) memory).

The lowest k eigenpairs come from ARPACK (scipy.sparse.linalg.eigsh) in shift-invert mode about
sigma = -1e-9 lambda_max, slightly below zero: (K - sigma M) is then positive definite even when K is
singular (rigid-body modes of an unsupported structure), and those modes come out with lambda at the
roundoff floor of K instead of failing: |omega| ~ 1e-9 omega_max (5e-10 .. 2e-9 measured on 2D beams), that
is ~ 1e-9 spread omega_1 -- below 1e-6 omega_1 only when the spread is below ~ 1e3. The same roundoff
limits the lowest elastic eigenvalues to a relative accuracy of roughly 1e-19 spread^2.
"Lowest" means nearest sigma, which is the lowest for a stable state (K positive semidefinite); a state
beyond a stability limit has lambda < 0, reported as a negative omega = -sqrt(|lambda|) (an imaginary
frequency) -- never a NaN. The highest eigenvalue lambda_max = omega_max^2 (the one that limits explicit
time steps, omega_max dt <= 2) comes from eigsh which='LM' on (K, M) without shift.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypedDict

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ancfgen.model.assembly import Assembly
from ancfgen.solvers.static import StaticResult

SHIFT = 1e-9  # sigma = -SHIFT * lambda_max for the shift-invert solve of the lowest modes
ZERO = 1e-15  # |lambda| <= ZERO * lambda_max: a zero (rigid-body) mode at roundoff, skipped by `spread`
RESIDUAL = 1e-8  # largest accepted |K phi - lambda M phi| / (lambda_max |M phi|) of a returned pair


@dataclass
class Modes:
    """The lowest natural modes (mass-normalized shapes on all DOFs) and the highest natural frequency."""

    frequencies: np.ndarray  # Hz, ascending, the lowest k: omegas / (2 pi)
    omegas: np.ndarray  # rad/s: sign(lambda) sqrt(|lambda|), lambda = omega^2 the eigenvalues of (K, M)
    shapes: np.ndarray  # (k, n_dof): mode shapes on ALL DOFs (zeros at fixed DOFs), phi^T M phi = 1
    omega_max: float  # sqrt(lambda_max): highest natural circular frequency of the discrete system
    spread: float  # omega_max / |omega| of the lowest computed mode that is not a zero (rigid-body) mode


def _null_space(G: sps.csr_matrix | np.ndarray, n_free: int) -> np.ndarray:
    """Orthonormal T (n_free x (n_free - m)) with G T = 0, from a full QR factorization of G^T.

    Rows of the identity give a T that is a signed permutation of the remaining coordinates, exactly."""
    Gd = np.atleast_2d(G.toarray() if sps.issparse(G) else np.asarray(G, float))
    m = Gd.shape[0]
    if Gd.ndim != 2 or Gd.shape[1] != n_free:
        raise ValueError(f"constraint Jacobian G must be (m x n_free) = (m x {n_free}), got {Gd.shape}")
    if m == 0:
        return np.eye(n_free)
    if not np.all(np.isfinite(Gd)):
        raise ValueError("constraint Jacobian G has non-finite entries")
    s = np.linalg.svd(Gd, compute_uv=False)
    rank = int(np.sum(s > max(Gd.shape) * np.finfo(float).eps * (s[0] if len(s) else 0.0)))
    if rank < m:
        raise ValueError(f"redundant constraints: G has {m} rows but rank {rank}; remove the {m - rank} "
                         f"dependent row(s)")
    if m >= n_free:
        raise ValueError(f"the {m} constraints leave no free motion of the {n_free} free DOFs")
    Q, _ = sla.qr(Gd.T, mode="full")
    return Q[:, m:]


def _largest(K, M, n: int, v0: np.ndarray) -> float:
    if n <= 2:
        return float(sla.eigh(_dense(K), _dense(M), eigvals_only=True)[-1])
    try:
        lam = spla.eigsh(K, k=1, M=M, which="LM", v0=v0, tol=1e-12, maxiter=100 * n,
                         return_eigenvectors=False)
    except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError) as err:
        raise RuntimeError(f"eigen analysis: the largest eigenvalue did not converge ({err})") from None
    return float(lam[0])


def _dense(A: sps.csc_matrix | np.ndarray) -> np.ndarray:
    return A.toarray() if sps.issparse(A) else np.asarray(A)


def _lowest(K, M, k: int, n: int, lam_max: float, v0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if k >= n - 1:  # ARPACK needs k < n - 1 or so: a problem this small is solved densely
        lam, vec = sla.eigh(_dense(K), _dense(M))
        return lam[:k], vec[:, :k]
    failures = []
    for shift in (SHIFT, 1e3 * SHIFT, 1e-3 * SHIFT):  # a sigma that hits an eigenvalue: try another one
        try:
            lam, vec = spla.eigsh(K, k=k, M=M, sigma=-shift * lam_max, which="LM", v0=v0,
                                  maxiter=100 * n)
        except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError, np.linalg.LinAlgError) as err:
            failures.append(f"sigma = -{shift:g} lambda_max: {err}")
            continue
        if np.all(np.isfinite(lam)) and np.all(np.isfinite(vec)):
            order = np.argsort(lam)
            return lam[order], vec[:, order]
        failures.append(f"sigma = -{shift:g} lambda_max: non-finite result")
    raise RuntimeError("eigen analysis: the shift-invert solve for the lowest modes failed: " + "; ".join(failures))


def natural_modes(asm: Assembly, k: int = 6, e: np.ndarray | None = None,
                  G: sps.csr_matrix | np.ndarray | None = None) -> Modes:
    """The lowest k natural modes and the highest natural frequency, linearized about e.

    K phi = omega^2 M phi on the free DOFs asm.free, with K = dQ_int/de at e (default: the reference
    configuration asm.e_ref, rigid bodies included; pass a solved static state for a prestressed structure) and M =
    asm.mass_matrix() restricted to the free DOFs. With G (m x n_free), the constraints G dq = 0 are
    eliminated: q = T z, (T^T K T) z = omega^2 (T^T M T) z, T an orthonormal basis of null(G); a G without
    full row rank raises ValueError ("redundant constraints", with its rank). Mode shapes are returned on
    all DOFs (zero at fixed DOFs), mass-normalized and with their largest-magnitude entry positive.
    Raises RuntimeError when a solver fails; never returns NaN."""
    if k < 1:
        raise ValueError(f"natural_modes: need k >= 1, got {k}")
    e = asm.e_ref if e is None else np.asarray(e, float)
    if e.shape != (asm.n_dof,) or not np.all(np.isfinite(e)):
        raise ValueError(f"natural_modes: e must be a finite vector of all {asm.n_dof} DOFs, got {e.shape}")
    if asm.n_free == 0:
        raise ValueError("natural_modes: every DOF is fixed, nothing can vibrate")
    _, K, _ = asm.internal(e)
    if not np.all(np.isfinite(K.data)):
        raise RuntimeError("natural_modes: the tangent stiffness has non-finite entries at e")
    K = ((K + K.T) * 0.5).tocsc()  # symmetric to roundoff (hyperelastic); make it exactly so for eigsh
    M = asm.mass_matrix()[asm.free][:, asm.free].tocsc()
    T = None
    if G is not None:
        T = _null_space(G, asm.n_free)
        K = T.T @ (K @ T)
        M = T.T @ (M @ T)
        K, M = (K + K.T) * 0.5, (M + M.T) * 0.5
    n = K.shape[0]
    k = min(k, n)
    v0 = np.random.default_rng(0).standard_normal(n)  # reproducible ARPACK runs
    lam_max = _largest(K, M, n, v0)
    if not np.isfinite(lam_max) or lam_max <= 0:
        raise RuntimeError(f"natural_modes: largest eigenvalue {lam_max} is not positive; K is not "
                           f"positive anywhere (check e and the element)")
    lam, vec = _lowest(K, M, k, n, lam_max, v0)
    Mv = M @ vec
    vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, Mv))
    Mv = M @ vec
    residual = np.linalg.norm(K @ vec - Mv * lam, axis=0) / (lam_max * np.linalg.norm(Mv, axis=0))
    if not np.all(residual <= RESIDUAL):
        raise RuntimeError(f"natural_modes: eigenpairs not converged (scaled residuals {residual})")
    full = np.zeros((k, asm.n_dof))
    full[:, asm.free] = (vec if T is None else T @ vec).T
    full *= np.sign(full[np.arange(k), np.argmax(np.abs(full), axis=1)])[:, None]
    omegas = np.sign(lam) * np.sqrt(np.abs(lam))
    omega_max = float(np.sqrt(lam_max))
    elastic = np.abs(lam) > ZERO * lam_max
    spread = omega_max / abs(omegas[elastic][0]) if elastic.any() else np.inf
    return Modes(omegas / (2 * np.pi), omegas, full, omega_max, float(spread))


class EigenStatistics(TypedDict):
    """``EigenResult.statistics()``: results.json ``solver`` of an eigen analysis."""

    converged: bool
    message: str
    seconds: float


@dataclass
class EigenResult:
    """An eigen analysis: the configuration linearized about, its modes (None when it failed: ``message`` says
    why) and the static solve that found the configuration (about = "static")."""

    converged: bool
    message: str
    e: np.ndarray  # the configuration linearized about
    modes: Modes | None = None  # None when the analysis failed
    static: StaticResult | None = None  # the static solve of about = "static"
    seconds: float = 0.0

    def statistics(self) -> EigenStatistics:
        """For results.json."""
        return {"converged": self.converged, "message": self.message, "seconds": self.seconds}


