"""Independent dense state-space oracle for geardyn's modal and FRF results.

It uses only geardyn's assembled M, C, K (``geardyn.analysis._inputs.system_matrices``) and
none of geardyn's solvers: the first-order pencil of the paper (Eqs. 16-23)

    lambda A psi = B psi,  A = [[0, M], [M, C]],  B = [[M, 0], [0, -K]],

after a diagonal scaling that makes the oracle itself accurate: q = Dq q~ with
Dq = diag(M)^-1/2 (unit mass diagonal) and lambda = w0 mu with w0 = sqrt(median K~_ii) (unit
stiffness scale), solved by scipy.linalg.eig (QZ) on the generalized pencil.

QZ is normwise backward stable: its absolute error is ~eps x the largest scaled stiffness, so a
slow mode of a slender part next to a 1e11 N/m bearing comes out 1e-6 .. 1e-3 off (measured
against a 40-digit mpmath eigen-solution, tests/property/test_oracle.py).
``refined_eigenvalues`` removes that error by dense shift-invert next to the values compared.
"""

from __future__ import annotations

import contextlib
import warnings

import numpy as np
import scipy.linalg as sl


@contextlib.contextmanager
def single_thread_blas():
    """One BLAS thread: the oracle's many small LUs wait ~100x longer for descheduled OpenBLAS
    workers than they compute when other processes load the cores (threadpoolctl is in the
    test extra; without it nothing changes)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def scaled_pencil(mats):
    """(A, B, w0) of the scaled problem; eigenvalues of (B, A) times w0 are those of the model."""
    M, C, K = mats.M.toarray(), mats.C.toarray(), mats.K.toarray()
    d = 1.0 / np.sqrt(np.diag(M))
    M, C, K = (d[:, None] * X * d[None, :] for X in (M, C, K))
    kd = np.abs(np.diag(K))
    w0 = float(np.sqrt(np.median(kd[kd > 0]))) if np.any(kd > 0) else 1.0
    n = M.shape[0]
    Z = np.zeros((n, n))
    A = np.block([[Z, M], [M, C / w0]])
    B = np.block([[M, Z], [Z, -K / w0 ** 2]])
    return A, B, w0


def oracle_eigenvalues(mats) -> np.ndarray:
    """Every finite state-space eigenvalue [rad/s]."""
    A, B, w0 = scaled_pencil(mats)
    lam = sl.eig(B, A, right=False, check_finite=False) * w0
    return lam[np.isfinite(lam)]


#: Largest estimated relative error of a kept shift-invert value: 100x below the 1e-8 floor of
#: the property test's comparison, so the oracle's own error never decides it.
_KEEP = 1e-10


def refined_eigenvalues(mats, lam: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """``lam`` (QZ's values) with its members lo <= |lambda| <= hi recomputed by dense
    shift-invert: eig of T = (B - sigma A)^-1 A for shifts sigma next to them.

    Why: the eigenvalue mu = 1 / (lambda - sigma) of T has an absolute error of about
    eps ||T||, so lambda an error of about eps ||T|| |lambda - sigma|^2 -- tiny near sigma
    whatever the rest of the spectrum (a 1e11 N/m bearing's stiffness no longer sets the error
    of a slender part's mode), and clusters come out as well as the shift is close.  A value is
    kept when 10 eps ||T||_F |lambda - sigma|^2 <= _KEEP |lambda|; shifts are placed
    (1 % of |lambda| off QZ's value) until every band member of QZ has a kept value within
    1 % of it.  A band member that no shift confirms keeps QZ's value (it can then only make
    the comparison fail, never hide a missing mode) -- unless it lies well inside the disc
    around its own shift where that shift computes every eigenvalue to _KEEP: then no
    eigenvalue is there, and the value is QZ's displaced copy of a kept one (a soft-support
    pair next to a 5e10 N/m bearing came out of QZ 1.8 % off with one BLAS thread, 0.005 %
    with several; tests/property/test_oracle.py)."""
    upper = lam.imag >= -1e-9 * np.abs(lam)  # conjugates of the stored members are not compared
    band = (np.abs(lam) >= lo) & (np.abs(lam) <= hi) & upper
    A, B, w0 = scaled_pencil(mats)
    kept: list[complex] = []
    unconfirmed = []
    for l0 in lam[band][np.argsort(np.abs(lam[band]))]:
        if _confirmed(l0, kept):
            continue
        found, trusted = _shift_invert(A, B, w0, l0)
        kept.extend(v for v in found if not _confirmed(v, kept, 1e-10))
        if not _confirmed(l0, kept) and not _SHIFT_OFFSET * abs(l0) < 0.5 * trusted:
            unconfirmed.append(l0)
    return np.concatenate([lam[~band], np.array(kept, dtype=complex),
                           np.array(unconfirmed, dtype=complex)])


def _confirmed(l0, kept, rel: float = 1e-2) -> bool:
    return bool(kept) and float(np.min(np.abs(np.array(kept) - l0))) <= rel * abs(l0)


#: A shift is placed this fraction of |lambda| off the value it refines.
_SHIFT_OFFSET = 0.01


def _shift_invert(A, B, w0: float, center: complex) -> tuple[np.ndarray, float]:
    """Eigenvalues [rad/s] of the scaled pencil computed accurately by one shift next to
    ``center``, with sigma 1 % of |center| off it (at 45 deg, off the real axis), and the
    radius [rad/s] of the disc around sigma within which every eigenvalue is computed to
    _KEEP (the error estimate below, with |lambda| ~ |center|)."""
    sigma = center / w0 * (1.0 + _SHIFT_OFFSET * np.exp(0.25j * np.pi))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        T = sl.lu_solve(sl.lu_factor(B - sigma * A, check_finite=False), A + 0j,
                        check_finite=False)
    mu = sl.eigvals(T, overwrite_a=False, check_finite=False)
    mu = mu[np.abs(mu) > 0]
    lam = sigma + 1.0 / mu
    error = 10 * np.finfo(float).eps * np.linalg.norm(T) * np.abs(lam - sigma) ** 2
    good = (error <= _KEEP * np.abs(lam)) & (lam.imag >= -1e-9 * np.abs(lam))
    trusted = np.sqrt(_KEEP * abs(center / w0) / (10 * np.finfo(float).eps * np.linalg.norm(T)))
    return lam[good] * w0, float(trusted * w0)


def flexible(lam: np.ndarray, rigid_cut: float) -> np.ndarray:
    """Oscillatory members (Im > 0) and real ones, without lambda ~ 0 (rigid-body modes)."""
    keep = (np.abs(lam) > rigid_cut) & (lam.imag >= -1e-9 * np.abs(lam))
    return lam[keep]


def match_error(found: np.ndarray, reference: np.ndarray) -> float:
    """Largest relative distance of each found eigenvalue to its nearest reference one."""
    if found.size == 0:
        return 0.0
    d = np.abs(found[:, None] - reference[None, :]).min(axis=1) / np.abs(found)
    return float(d.max())


def direct_receptance(mats, w: np.ndarray, o: int, i: int) -> np.ndarray:
    """H_oi(omega) = [(K - omega^2 M + i omega C)^-1]_oi by dense LU, one frequency at a time."""
    M, C, K = mats.M.toarray(), mats.C.toarray(), mats.K.toarray()
    e = np.zeros(M.shape[0])
    e[i] = 1.0
    return np.array([np.linalg.solve(K - wk * wk * M + 1j * wk * C, e)[o] for wk in w])
