"""What the solvers derive from a model's matrices alone, computed once per model.

A :class:`geardyn.operators.LinearModel` never changes after it is made (``at`` makes a new
one), so the entrywise magnitudes |M|, |C|, |K| of the accuracy figures, the Frobenius norms,
whether K is symmetric, its symmetric part and the zero-stiffness count are kept with the
model (weakly: they go with it) instead of being recomputed by every modal or FRF call on it.
Profiled on the paper's model they were a third of ``modal(12)`` outside the ARPACK run.
Objects that cannot be weakly referenced get the value computed afresh every time.
"""

from __future__ import annotations

import weakref

import numpy as np

_store: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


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


def magnitudes(mats):
    """(|M|, |C|, |K|): the entrywise absolute values, sparse."""
    return derived(mats, "magnitudes", lambda: (abs(mats.M), abs(mats.C), abs(mats.K)))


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
    return derived(mats, "k_sym", lambda: mats.K if k_symmetric(mats)
                   else ((mats.K + mats.K.T) * 0.5).tocsr())
