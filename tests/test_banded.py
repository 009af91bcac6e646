"""Band LU of assembled tangents (ancfgen/solvers/banded.py) against dense solves, and the static solver's fallback to
the sparse LU when a load Jacobian reaches outside the band."""

import numpy as np
import scipy.sparse as sps

from ancfgen.solvers.banded import BandedPattern
from ancfgen.solvers.static import StaticSettings, _factor


def band_matrix(n: int, kl: int, ku: int, seed: int = 0) -> sps.csr_matrix:
    rng = np.random.default_rng(seed)
    A = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - kl), min(n, i + ku + 1)):
            A[i, j] = rng.standard_normal()
    A += 4 * (kl + ku + 1) * np.eye(n)  # well conditioned
    return sps.csr_matrix(A)


def test_band_lu_solves_like_a_dense_solve():
    A = band_matrix(40, 3, 5)
    pattern = BandedPattern.of(A.shape[0], A.indptr, A.indices)
    assert pattern is not None and (pattern.kl, pattern.ku) == (3, 5)
    b = np.arange(40.0)
    extra = sps.csr_matrix(([0.5, -0.25], ([2, 7], [4, 6])), shape=A.shape)  # inside the band
    assert pattern.holds(extra)
    x = pattern.factor(A.data, extra).solve(b)
    np.testing.assert_allclose(x, np.linalg.solve((A + extra).toarray(), b), rtol=1e-12, atol=1e-12)
    x_abs = np.linspace(-1, 1, 40)
    np.testing.assert_allclose(pattern.abs_matvec(A.data, x_abs), abs(A) @ np.abs(x_abs), rtol=1e-14)


class _BandAssembly:
    """What _factor asks of an Assembly: the CSR matrix of the values."""

    def __init__(self, A: sps.csr_matrix):
        self.A = A

    def tangent_matrix(self, values: np.ndarray) -> sps.csr_matrix:
        return sps.csr_matrix((values, self.A.indices, self.A.indptr), shape=self.A.shape)


def test_static_factor_falls_back_to_sparse_lu_outside_the_band():
    A = band_matrix(40, 2, 2, seed=1)
    far = sps.csr_matrix(([1.5], ([0], [30])), shape=A.shape)  # a Jacobian entry far outside the band
    pattern = BandedPattern.of(A.shape[0], A.indptr, A.indices)
    assert pattern is not None and not pattern.holds(far)
    b = np.ones(40)
    solve, absmul = _factor(_BandAssembly(A), pattern, A.data, far, StaticSettings())
    np.testing.assert_allclose(solve(b), np.linalg.solve((A + far).toarray(), b), rtol=1e-12)
    np.testing.assert_allclose(absmul(b), abs(A + far) @ b, rtol=1e-14)
