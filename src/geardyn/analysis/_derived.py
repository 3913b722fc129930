"""What the solvers derive from a model's matrices alone, computed once per model.

A :class:`geardyn.operators.LinearModel` never changes after it is made (``at`` makes a new
one), so the entrywise magnitudes |M|, |C|, |K| of the accuracy figures, the Frobenius norms,
whether K is symmetric, its symmetric part, the pattern of K + sigma C + sigma^2 M and the
rigid-body basis (``_eigen.rigid_body_modes``) are kept with the model (weakly: they go with
it) instead of being recomputed by every modal or FRF call on it.
Profiled on the paper's model they were a third of ``modal(12)`` outside the ARPACK run.
Derived matrices (as large as M, C, K together) are kept only for models up to
:data:`KEEP_MATRICES_MAX_DOF` DOF, where the per-call overhead matters and the memory does not;
above, they are formed per call and freed as before.  Objects that cannot be weakly referenced
get the value computed afresh every time.
"""

from __future__ import annotations

import weakref

import numpy as np

_store: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()

#: Largest model (DOF) whose derived matrices are kept with it (see the module docstring).
KEEP_MATRICES_MAX_DOF = 20000


def derived(mats, name, compute):
    """``compute()`` for ``mats``, computed on the first request for ``name`` (any hashable
    key) only."""
    try:
        slot = _store.get(mats)
        if slot is None:
            slot = _store[mats] = {}
    except TypeError:  # not hashable or not weakly referenceable: no cache
        return compute()
    if name not in slot:
        slot[name] = compute()
    return slot[name]


def derived_matrices(mats, name, compute):
    """:func:`derived` for matrices: kept only up to :data:`KEEP_MATRICES_MAX_DOF` DOF."""
    if mats.n > KEEP_MATRICES_MAX_DOF:
        return compute()
    return derived(mats, name, compute)


def magnitudes(mats):
    """(|M|, |C|, |K|): the entrywise absolute values, sparse."""
    return derived_matrices(mats, "magnitudes",
                            lambda: (abs(mats.M), abs(mats.C), abs(mats.K)))


def _fro(X) -> float:
    """Frobenius norm of a sparse matrix without overflow for entries near 1e200."""
    big = float(np.abs(X.data).max()) if X.nnz else 0.0
    return big * float(np.linalg.norm(X.data / big)) if big > 0 else 0.0


def frobenius_norms(mats) -> tuple[float, float, float]:
    """(||M||_F, ||C||_F, ||K||_F)."""
    return derived(mats, "norms", lambda: (_fro(mats.M), _fro(mats.C), _fro(mats.K)))


def is_symmetric(A, rtol: float = 1e-13) -> bool:
    """max|A - A^T| <= rtol * max|A| (sparse A)."""
    asym = abs(A - A.T)
    scale = abs(A).max() if A.nnz else 0.0
    return bool(asym.nnz == 0 or asym.max() <= rtol * scale)


def k_symmetric(mats) -> bool:
    """Whether K is symmetric to round-off (:func:`is_symmetric`)."""
    return derived(mats, "k_symmetric", lambda: is_symmetric(mats.K))


def k_symmetric_part(mats):
    """K when it is symmetric, else (K + K^T) / 2 (CSR)."""
    return derived_matrices(mats, "k_sym", lambda: mats.K if k_symmetric(mats)
                            else ((mats.K + mats.K.T) * 0.5).tocsr())


def _pencil_pattern(mats):
    """The union pattern of K, C, M (CSC, sorted) and the three matrices' values on it."""
    import scipy.sparse as sp

    n = mats.n
    pattern = (abs(sp.csc_array(mats.K)) + abs(sp.csc_array(mats.C))
               + abs(sp.csc_array(mats.M))).tocsc()
    pattern.sort_indices()
    cols = np.repeat(np.arange(n, dtype=np.int64), np.diff(pattern.indptr))
    keys = cols * n + pattern.indices  # ascending: CSC with sorted rows

    def on_pattern(X):
        X = X.tocoo()
        data = np.zeros(keys.size, dtype=float)
        np.add.at(data, np.searchsorted(keys, X.col.astype(np.int64) * n + X.row), X.data)
        return data

    return pattern.indices, pattern.indptr, on_pattern(mats.K), on_pattern(mats.C), \
        on_pattern(mats.M)


def shifted_pencil(mats, sigma):
    """P(sigma) = K + sigma C + sigma^2 M as a CSC matrix, from values kept on the union
    pattern (no sparse additions per call) up to :data:`KEEP_MATRICES_MAX_DOF` DOF."""
    import scipy.sparse as sp

    if mats.n > KEEP_MATRICES_MAX_DOF:
        return (mats.K + sigma * mats.C + (sigma * sigma) * mats.M).tocsc()
    indices, indptr, Kd, Cd, Md = derived(mats, "pencil_pattern", lambda: _pencil_pattern(mats))
    return sp.csc_array((Kd + sigma * Cd + (sigma * sigma) * Md, indices, indptr),
                        shape=(mats.n, mats.n))
