"""Warm-started eigen-solve for sweeps: each mode of the previous case refined by residual
inverse iteration from a start extrapolated to the new case.

In a sweep (the speeds of a Campbell diagram) the modes of one case differ little from those of
the case before.  The cold sparse path (:func:`geardyn.analysis._eigen.sparse_modes`) runs
ARPACK twice per case, for the right and for the left vectors, from a fixed start vector:
about two hundred applications of the shift-invert operator, most of the time of a small
model's Campbell diagram.  Here every mode r of the previous case, with eigenvalue tau_r and
vectors (u_r, v_r), is refined on its own:

* one complex sparse LU of P(tau_r) = K + tau_r C + tau_r^2 M at the mode's start tau_r (the
  sparsity pattern and its alignment are computed once per case, :class:`PencilPattern`);
* residual inverse iteration (Neumaier 1985, "Residual inverse iteration for the nonlinear
  eigenvalue problem") with that one LU: u <- u - P(tau)^-1 P(lambda) u and
  v <- v - P(tau)^-T P(lambda)^T v, normalised, which converges to the exact eigenvector of
  the eigenvalue nearest tau, linearly with a rate of order |lambda_r - tau| (plain inverse
  iteration u <- P(tau)^-1 P'(tau) u would converge to a vector that is only a first-order
  approximation of it, with backward errors stuck near 1e-10);
* the eigenvalue from the two-sided Rayleigh functional: the root of v^T P(lambda) u = 0
  nearest the current one (also before the first step, so that the first residual is taken
  at the start vectors' own value at the new matrices).

From the third case of a sweep on, the starts (tau_r and the vectors) are extrapolated linearly
in speed through the two cases before (:func:`_extrapolated`): the error of the start, and so
the number of steps, is then second order in the speed step.

The iteration converges with the LU of a nearby matrix too, only more slowly (its fixed point
is P(lambda) u = 0 of the new matrices whatever the LU), at a rate ~|lambda - tau| / gap.  With
extrapolated starts a new factor per mode and case at its start costs less than the steps a
factor kept from the case before needs (a 10 250-DOF model's 20-speed sweep: 8.1 s against
10.6 s; the same on small models).

A mode is accepted when the backward errors of u and v, computed with the full matrices, are
below _WARM_TOL and its eigenvalue error bound is below 1/POLISH_MARGIN of the threshold (or
at the rounding floor of the data, :func:`_converged`).  The case is accepted only when every
mode converged, every eigenvalue ended nearer its own start than any other start by a factor
1 / _MOVE_FRACTION (so no two modes converged to the same eigenvalue, and modes cannot have
swapped), and no oscillatory mode ended on the conjugate side.  Otherwise, and at least
every _COLD_EVERY cases (so that a mode that enters the wanted set from outside is found, as the
cold path would find it), the caller solves the case cold.  Whatever the path, the modes then
pass the same accuracy checks as every other result (:func:`geardyn.analysis._eigen._finish`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Backward error (||P(lambda) u|| over the size of the terms acting on u) below which a refined
# mode is accepted: far below the accuracy threshold (1e-8), so that a warm result equals a
# cold one (whose pairs have ~1e-16, or ~1e-12 far above the shift before polishing) to
# ~1e-11 relative in its eigenvalues; its vectors, whose
# error is this over the relative gap to the nearest mode, are biorthonormal to ~1e-8 (the
# threshold is 1e-6).
_WARM_TOL = 1e-12
# Residual inverse iteration steps per mode before the case is given to the cold path.
_MAX_STEPS = 8
# A mode's eigenvalue must end at most this fraction as far from its own start as from any
# other mode's start (see _moved_too_far); farther, and it may have been caught by the other
# mode's eigenvalue.
_MOVE_FRACTION = 0.5
# Moves below this (relative) always pass: a (near-)double eigenvalue, whose members are equal
# to ~1e-11 (the y and z modes of a symmetric rotor at rest), moves by its rounding when it is
# refined; modes that close are one cluster for the biorthonormalisation anyway (1e-7,
# geardyn.analysis._eigen._CLUSTER_TOL), whose checks refuse two copies of one vector.
_MOVE_FLOOR = 1e-8
# At least every this many consecutive warm cases, one is solved cold.
_COLD_EVERY = 16
# A mode not converged after this many steps gets a new factor at its current estimate.
_REFRESH_AT = 4
# Largest model factored in its own DOF order (see _refactor).
_NATURAL_ORDER_MAX = 2000


class PencilPattern:
    """The union sparsity pattern of M, C, K (CSC) with each matrix's entries aligned on it,
    so that P(tau) = K + tau C + tau^2 M is one vector operation per eigenvalue."""

    def __init__(self, M, C, K):
        from scipy import sparse

        union = (abs(M) + abs(C) + abs(K)).tocsc()
        union.sum_duplicates()
        union.sort_indices()
        self.n = union.shape[0]
        self.indices, self.indptr = union.indices, union.indptr
        cols = np.repeat(np.arange(self.n), np.diff(union.indptr))
        keys = cols.astype(np.int64) * self.n + union.indices
        self.parts = []
        for X in (M, C, K):
            X = sparse.coo_matrix(X)
            at = np.searchsorted(keys, X.col.astype(np.int64) * self.n + X.row)
            data = np.zeros(keys.size)
            np.add.at(data, at, X.data)
            self.parts.append(data)
        self._template = sparse.csc_matrix(
            (np.zeros(keys.size, dtype=complex), self.indices, self.indptr),
            shape=(self.n, self.n))

    def at(self, tau: complex):
        """P(tau) as a complex CSC matrix."""
        m, c, k = self.parts
        A = self._template.copy()
        A.data = k + tau * c + (tau * tau) * m
        return A


class _Pencil:
    """[M; C; K] of a case (and [M; C^T; K^T] for left vectors) stacked into one sparse
    matrix, so that each block of vectors meets one product that gives M x, C x and K x; the
    entrywise absolute values for the scale of the backward error, the local one of
    :mod:`geardyn.analysis._accuracy` (eta~ there)."""

    def __init__(self, mats):
        self.n = mats.n
        self._mats = mats
        self._stacks = {}
        self._abs = {}

    def _stack(self, transpose: bool):
        if transpose not in self._stacks:
            from scipy import sparse

            M, C, K = self._mats.M, self._mats.C, self._mats.K
            parts = (M, C.T, K.T) if transpose else (M, C, K)
            self._stacks[transpose] = sparse.vstack(parts, format="csr")
        return self._stacks[transpose]

    def products(self, X, transpose: bool = False) -> np.ndarray:
        """[M x; C x; K x] per column (3n rows; C^T, K^T with ``transpose``)."""
        return np.asarray(self._stack(transpose) @ X)

    def residual(self, lam, Y) -> np.ndarray:
        """P(lam_r) x_r per column, from the products Y of the x_r."""
        n = self.n
        return (lam ** 2)[None, :] * Y[:n] + lam[None, :] * Y[n:2 * n] + Y[2 * n:]

    def backward_errors(self, lam, X, Y, transpose: bool = False) -> np.ndarray:
        """Per column ||P(lam) x|| / ||(|lam|^2 |M| + |lam| |C| + |K|) |x||| (Y: the products
        of X); inf where not finite."""
        if transpose not in self._abs:
            self._abs[transpose] = abs(self._stack(transpose))
        n = self.n
        Z = np.asarray(self._abs[transpose] @ np.abs(X))
        al = np.abs(lam)[None, :]
        with np.errstate(all="ignore"):
            S = al ** 2 * Z[:n] + al * Z[n:2 * n] + Z[2 * n:]
            eta = np.linalg.norm(self.residual(lam, Y), axis=0) / np.linalg.norm(S, axis=0)
        return np.where(np.isfinite(eta), eta, np.inf)


def _rayleigh(n: int, lam, V, YU) -> np.ndarray:
    """Per column, the root of v^T P(x) u = 0 nearest ``lam`` (the two-sided Rayleigh
    functional; YU the products [M u; C u; K u]); ``lam`` where v^T M u = 0."""
    a = np.sum(V * YU[:n], axis=0)
    b = np.sum(V * YU[n:2 * n], axis=0)
    c = np.sum(V * YU[2 * n:], axis=0)
    with np.errstate(all="ignore"):
        disc = np.sqrt(b * b - 4 * a * c + 0j)
        roots = np.stack([(-b + disc) / (2 * a), (-b - disc) / (2 * a)])
    pick = np.argmin(np.abs(roots - lam[None, :]), axis=0)
    out = roots[pick, np.arange(lam.size)]
    return np.where((a != 0) & np.isfinite(out), out, lam)


def _refactor(pattern, lus, lam, cols):
    """New factors of P(lam_r) for the modes ``cols`` (in ``lus``, in place); None when one
    is exactly singular."""
    from scipy.sparse.linalg import splu

    pattern = pattern()
    # small models: the model's own (banded) DOF order, a third cheaper than minimum degree;
    # large ones: minimum degree (meshes between shafts put entries far off the band)
    ordering = "NATURAL" if pattern.n <= _NATURAL_ORDER_MAX else "MMD_AT_PLUS_A"
    for r in cols:
        try:
            lus[r] = splu(pattern.at(lam[r]), permc_spec=ordering)
        except RuntimeError:
            return None
    return lus


@dataclass(frozen=True)
class RefineState:
    """What a refined case hands to the next one, for its extrapolated start
    (:func:`_extrapolated`): the modes this case started from (those of the case before it,
    ``start`` = (lam, U, V)) and the speeds [rad/s] of that case and of this one."""

    start: tuple
    speeds: tuple[float, float]

    def reordered(self, order: np.ndarray) -> "RefineState":
        """The same state with its modes in ``order``."""
        lam, U, V = self.start
        return RefineState((lam[order], U[:, order], V[:, order]), self.speeds)


def _extrapolated(lam, U, V, previous: RefineState | None, speed: float):
    """Starts for the new case: linear extrapolation through this case's modes (lam, U, V)
    and the ones of the case before (``previous.start``), in speed when the speed changes
    (else one step of the same size), the vectors' phases aligned first; the modes unchanged
    when there is no case before.  A start is only a start: the iteration converges to the
    mode whatever it is, only faster from a better one (the error of a linear extrapolation
    is second order in the step)."""
    if previous is None or previous.start[0].shape != lam.shape:
        return lam, U, V
    (lam_b, U_b, V_b), (speed_b, speed_k) = previous.start, previous.speeds
    t = 1.0 if speed_k == speed_b else (speed - speed_k) / (speed_k - speed_b)
    if not (np.isfinite(t) and 0 < t <= 2 + 1e-9):  # (rounding of uneven steps: 2.0000000001)
        return lam, U, V
    predicted = lam + t * (lam - lam_b)
    if np.any((lam.imag > 0) & (predicted.imag <= 0)):
        # a heavily damped mode whose frequency falls: extrapolated across the real axis, its
        # start would lead to the conjugate eigenvalue (a true pair, so no test would see it)
        return lam, U, V

    def ahead(X, X_b):
        X_b = X_b / np.linalg.norm(X_b, axis=0)
        along = np.sum(X_b.conj() * X, axis=0)
        X_b = X_b * np.where(along != 0, along / np.abs(along), 1.0)[None, :]
        Y = X + t * (X - X_b)
        return Y / np.linalg.norm(Y, axis=0)

    return predicted, ahead(U, U_b), ahead(V, V_b)


def refine_spectrum(mats, lam0, U0, V0, symmetric: bool, previous: RefineState | None = None,
                    speed0: float | None = None):
    """(lam, U, V, state) of every mode of a previous case refined at the new matrices by
    residual inverse iteration (module docstring), or None when any mode fails to converge
    within _MAX_STEPS or the modes may have swapped.

    Parameters
    ----------
    mats : geardyn.analysis._inputs.Matrices
        M, C, K of the new case.
    lam0, U0, V0 : ndarray
        The previous case's eigenvalues (m,) [rad/s] and right and left vectors (n, m).
    symmetric : bool
        The pencil is symmetric (left vectors = right vectors).
    previous : RefineState, optional
        The state returned with the previous case, when it was refined too (its start
        extrapolates this one's).
    speed0 : float, optional
        The previous case's speed [rad/s] (default: the new case's); with ``previous``, the
        start is extrapolated in speed through the previous two cases.
    """
    speed = float(getattr(mats, "speed", 0.0))
    start, (lam, U, V) = _starts(lam0, U0, V0, previous, speed)
    real = start[0].imag == 0
    predicted = lam.copy()
    cache = []

    def pattern():  # built when a factor is first needed, once per case
        if not cache:
            cache.append(PencilPattern(mats.M, mats.C, mats.K))
        return cache[0]

    lus = _refactor(pattern, [None] * lam.size, lam, np.arange(lam.size))
    if lus is None:
        return None
    terms = _Pencil(mats)
    YU = terms.products(U)
    if symmetric:
        V, YV = U, YU
    else:
        YV = terms.products(V, True)
    # the first residual at the start vectors' own Rayleigh value at the new matrices
    # (Neumaier's order), not at tau, where P(tau)^-1 P(tau) u = u would leave only rounding
    lam = _rayleigh(terms.n, lam, V, YU)
    lam[real] = lam[real].real
    steps = np.zeros(lam.size, dtype=int)
    todo = np.arange(lam.size)
    while todo.size and steps[todo[0]] < _MAX_STEPS:
        _step(terms, lus, lam, (U, YU), (V, YV), todo, symmetric, real)
        steps[todo] += 1
        if not np.all(np.isfinite(lam[todo])):
            return None
        todo = todo[~_converged(terms, mats, lam, (U, YU), (V, YV), todo, symmetric)]
        if todo.size and steps[todo[0]] == _REFRESH_AT:
            # slow (a start far from the mode): a new factor at the current estimate makes
            # the rate ~|lambda - estimate|
            if _refactor(pattern, lus, lam, todo) is None:
                return None
    if todo.size or _moved_too_far(predicted, lam) or np.any(~real & (lam.imag <= 0)):
        return None  # (an oscillatory mode that ended on the conjugate side: not the mode)
    U[:, real], V[:, real] = _real_phase(U[:, real]), _real_phase(V[:, real])
    before = speed if speed0 is None else float(speed0)
    return lam, U, (U if symmetric else V), RefineState(start, (before, speed))


def _starts(lam0, U0, V0, previous: RefineState | None, speed: float):
    """(the modes as given, normalised: the next case's ``RefineState.start``; the starts of
    the iteration: those modes extrapolated to ``speed``, real ones kept real)."""
    lam0 = np.array(lam0, dtype=complex)
    real = lam0.imag == 0
    U = U0.astype(complex) / np.linalg.norm(U0, axis=0)
    V = V0.astype(complex) / np.linalg.norm(V0, axis=0)
    lam, Ue, Ve = _extrapolated(lam0, U, V, previous, speed)
    lam = lam.copy()
    Ue, Ve = Ue.copy(), Ve.copy()
    lam[real] = lam[real].real
    Ue[:, real], Ve[:, real] = _real_phase(Ue[:, real]), _real_phase(Ve[:, real])
    return (lam0, U, V), (lam, Ue, Ve)


def _converged(terms, mats, lam, right, left, cols, symmetric: bool) -> np.ndarray:
    """Per mode of ``cols``: converged, judged by the backward errors of u and v (<= _WARM_TOL)
    and the eigenvalue error bound (:func:`geardyn.analysis._accuracy.mode_accuracy`) below
    1/POLISH_MARGIN of the threshold, as the cold path's polishing asks, or at its floor (the
    backward error at the rounding of the data, DATA_EPS).  A mode of condition number 1e7 (a
    finely meshed shaft's) needs a backward error far below _WARM_TOL for the bound, and gets
    it in one more step.  (The backward errors alone, not the step's change of direction: that
    is ill-defined for a mode already converged, whose correction is all rounding, e.g. either
    member of a near-degenerate pair.)"""
    from ._accuracy import DATA_EPS, MAX_ERROR_BOUND, POLISH_MARGIN, mode_accuracy

    (U, YU), (V, YV) = right, left
    eta = terms.backward_errors(lam[cols], U[:, cols], YU[:, cols])
    if not symmetric:
        eta = np.maximum(eta, terms.backward_errors(lam[cols], V[:, cols], YV[:, cols], True))
    _, bound = mode_accuracy(mats, lam[cols], U[:, cols], V[:, cols], same_vectors=symmetric)
    return (eta <= _WARM_TOL) & ((bound <= MAX_ERROR_BOUND / POLISH_MARGIN) | (eta <= DATA_EPS))


def _step(terms, lus, lam, right, left, cols, symmetric: bool, real):
    """One residual inverse iteration step of the modes ``cols``: vectors, their products
    (``right`` = (U, YU), ``left`` = (V, YV)) and ``lam`` updated in place."""
    (U, YU), (V, YV) = right, left
    _correct(lus, U, cols, terms.residual(lam[cols], YU[:, cols]), "N")
    YU[:, cols] = terms.products(U[:, cols])
    if not symmetric:
        _correct(lus, V, cols, terms.residual(lam[cols], YV[:, cols]), "T")
        YV[:, cols] = terms.products(V[:, cols], True)
    new = _rayleigh(terms.n, lam[cols], V[:, cols], YU[:, cols])
    lam[cols] = np.where(real[cols], new.real + 0j, new)


def _correct(lus, X, cols, R, trans: str):
    """x <- (x - P(tau)^-1 r) / norm for the columns ``cols`` of X (in place), each with its
    own factor."""
    D = np.empty(R.shape, dtype=complex)
    for j, c in enumerate(cols):
        D[:, j] = lus[c].solve(R[:, j], trans=trans)
    Xc = X[:, cols] - D
    X[:, cols] = Xc / np.linalg.norm(Xc, axis=0)


def _real_phase(X: np.ndarray) -> np.ndarray:
    """Real vectors of real eigenvalues from complex ones (each column's phase taken off)."""
    if X.shape[1] == 0:
        return X
    big = X[np.argmax(np.abs(X), axis=0), np.arange(X.shape[1])]
    return (X * (np.abs(big) / big)[None, :]).real.astype(complex)


def _moved_too_far(tau: np.ndarray, lam: np.ndarray) -> bool:
    """Some eigenvalue ended farther from its own start than _MOVE_FRACTION x its distance to
    the nearest other start (conjugates included, its own excepted).  This lets two modes move
    apart, as a pair's forward and backward whirl do with speed, by up to their gap, and a mode
    move towards a neighbour by a third of theirs; it excludes two modes converged to one
    eigenvalue (each would have to be nearer its own start than the other's by that factor)
    and modes that swapped relative to their starts (with extrapolated starts, the predicted
    values).  Moves below _MOVE_FLOOR (relative) always pass: two modes that close which
    converged to one vector are refused by the biorthonormalisation of their cluster (its
    residual; a copy gave 4.7e6)."""
    starts = np.concatenate([tau, tau.conj()])
    for r in range(tau.size):
        others = np.delete(starts, [r, r + tau.size])  # itself and its own conjugate
        own = abs(lam[r] - tau[r])
        if others.size and own > _MOVE_FLOOR * abs(tau[r]) \
                and not own < _MOVE_FRACTION * np.min(np.abs(others - lam[r])):
            return True
    return False


def polish_modes(mats, lam, U, V, symmetric: bool, cols: np.ndarray):
    """(lam, U, V) with the modes ``cols`` refined by residual inverse iteration, each with a
    new factor at its own eigenvalue, or None when one does not converge or moves too far
    (:func:`_moved_too_far`).

    For the pairs of a cold solve whose residual is too large for their conditioning: ARPACK
    converges each Ritz value to a tolerance relative to the shift-inverted eigenvalue
    1 / (lambda - sigma), so the modes far above the shift, e.g. a slender shaft's torsion
    modes among its bending modes, come out with backward errors ~1e-12, which a condition
    number of ~1e5 turns into an eigenvalue error bound above the threshold; one or two
    steps at the mode's own eigenvalue bring the backward error to rounding level.  (With
    the factor at the eigenvalue itself the first correction is mostly rounding, which
    P(tau)^-1 turns into the eigenvector, as inverse iteration from a random start would; the
    result counts only by its backward error and bound, checked as for every mode.)"""
    cols = np.asarray(cols, dtype=int)
    found = refine_spectrum(mats, lam[cols], U[:, cols], V[:, cols], symmetric)
    if found is None:
        return None
    lam_new, U_new, V_new = np.array(lam, dtype=complex), U.astype(complex), V.astype(complex)
    lam_new[cols], U_new[:, cols] = found[0], found[1]
    V_new[:, cols] = found[2]
    if _moved_too_far(np.asarray(lam, dtype=complex), lam_new):
        return None
    return lam_new, U_new, (U_new if symmetric else V_new)
