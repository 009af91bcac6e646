"""What a singular tangent leaves free: its zero-energy modes, named by node and coordinate.

Called on the failure path only (a solver that found a singular tangent), so it may take a dense eigen
decomposition of small systems: the symmetric part's eigenvectors with the smallest eigenvalues span the null
space. Larger ones take ARPACK's six eigenpairs nearest a small negative shift (K + sigma I is regular; the
largest eigenvalue bounded by Gershgorin's row sums). Each
coordinate's share of the null space is the diagonal of its projector, sum_k v_ik^2 (independent of the basis
chosen within it); the coordinates holding most of it are the ones to hold.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

DENSE_LIMIT = 500  # free coordinates up to which the dense eigen decomposition is used (~0.1 s at the limit)
NULL_TOLERANCE = 1e-10  # |lambda| / max |lambda| below which an eigenvalue counts as zero
SHARE = 0.05  # a coordinate is named when its share of the null space is at least this fraction of the largest


def null_space(K: sps.csr_matrix) -> tuple[np.ndarray, float]:
    """(V, ratio): an orthonormal basis V (n x k, k >= 1) of the symmetric part's eigenvectors whose eigenvalues
    are zero to NULL_TOLERANCE (at least the smallest one), and its smallest |lambda| / max |lambda|."""
    A = K.tocsr()
    A = (A + A.T) * 0.5
    n = A.shape[0]
    if n <= DENSE_LIMIT:
        lam, vec = np.linalg.eigh(A.toarray())
        top = float(np.abs(lam).max())
    else:
        top = float(abs(A).sum(axis=1).max())  # >= max |lambda| (Gershgorin)
        lam, vec = spla.eigsh(A.tocsc(), k=min(6, n - 2), sigma=-1e-8 * top, which="LM")
    top = top or 1.0
    order = np.argsort(np.abs(lam))
    zero = [int(j) for j in order if abs(lam[j]) <= NULL_TOLERANCE * top] or [int(order[0])]
    return vec[:, zero], float(abs(lam[order[0]]) / top)


def _ranges(indices: list[int]) -> str:
    """Sorted indices as ranges: [0, 1, 2, 5] -> "0-2, 5"."""
    runs: list[list[int]] = []
    for i in sorted(indices):
        if runs and i == runs[-1][1] + 1:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in runs)


def describe_null_space(K: sps.csr_matrix, name: Callable[[int], tuple[str, int, str]]) -> str:
    """The zero-energy modes of the tangent K in words: "1 zero-energy mode in node 0 coordinates r_x.y, r_y.x"
    (one node), "... in r_x.y of nodes 0-32" (several); ``name(i)`` gives the (place, index, coordinate) of free
    coordinate i, e.g. ("node", 0, "r_x.y"). Empty when the decomposition fails (the caller keeps its message)."""
    try:
        V, ratio = null_space(K)
    except (ValueError, RuntimeError, np.linalg.LinAlgError, spla.ArpackError):
        return ""
    share = (V**2).sum(axis=1)
    named = [name(int(i)) for i in np.flatnonzero(share >= SHARE * share.max())]
    places = {(place, index) for place, index, _ in named}
    if len(places) == 1:
        (place, index), = places
        where = f"{place} {index} coordinates {', '.join(c for _, _, c in named)}"
    else:
        groups: dict[tuple[str, str], list[int]] = {}
        for place, index, coordinate in named:
            groups.setdefault((coordinate, place), []).append(index)
        where = "; ".join(f"{coordinate} of {place}{'s' if len(ix) > 1 else ''} {_ranges(ix)}"
                          for (coordinate, place), ix in groups.items())
    k = V.shape[1]
    what = (f"{k} zero-energy mode{'s' if k > 1 else ''}" if ratio <= NULL_TOLERANCE
            else f"a nearly zero-energy mode (|lambda_min| / |lambda_max| = {ratio:.1e})")
    return f"{what} in {where}"
