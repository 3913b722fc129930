"""Reduced FRF of a large model by multi-point (rational) Krylov moment matching.

The receptance is H(s) = B_o^T P(s)^-1 B_i with P(s) = K + s C + s^2 M at s = i omega
(C includes the gyroscopic term at the model's speed; nothing needs to be symmetric).

Moments.  About an expansion point s_j = i omega_j, with d = s - s_j and
P(s) = P_j + d P'_j + d^2 M (P'_j = C + 2 s_j M),

    P(s)^-1 B_i = sum_k d^k Y_k,   P_j Y_0 = B_i,   P_j Y_1 = -P'_j Y_0,
                                   P_j Y_k = -(P'_j Y_(k-1) + M Y_(k-2)),

one sparse LU of P_j and one solve per moment (the second-order Krylov space of Bai & Su's
SOAR, without its linearisation).

Projection.  V (real, orthonormal) spans the real and imaginary parts of Y_0..Y_(q-1) at every
point (so the conjugate points -i omega_j are matched too and the reduced matrices stay real).
The one-sided (Galerkin) projection K_r = V^T K V, C_r, M_r, H_r(s) = B_o^T V P_r(s)^-1 V^T B_i
matches q moments at every s_j whatever the symmetry of P: if P(s_j)^-1 B_i = V y exactly then
V^T P(s_j) V y = V^T B_i, so H_r(s_j) = H(s_j), and likewise for the derivatives.

Evaluation.  The reduced model is linearised (state [q; s q / w0], w0 the band's top, which
balances the two rows) to s E - A and brought to triangular form by one complex QZ,
A = Q AA Z^H, E = Q BB Z^H; every frequency is then a back-substitution with
s BB - AA, vectorised over the frequencies: O(n_f r^2), no per-frequency factorisation.

Error estimate.  Points are added greedily.  The difference between the reduced FRFs of two
successive point sets, normwise per (output, input) pair, estimates the error of the coarser
one; when it is below ``rtol`` the finer one is kept, and the full system is solved at the
frequency of largest disagreement (a direct check; that frequency becomes a new point if the
check fails).  The reported estimate is the larger of the two figures: it bounds the error of
the coarser model, which the finer one improves on.  Between checks it is an estimate, not a
proof; the tests compare it with the direct solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ReductionError

DEFAULT_RTOL = 1e-6
MIN_RTOL = 1e-12  # the projection and its checks are accurate to ~1e-13 at best
MOMENTS = 3  # moments per point: a solve is ~ 1/7 of an LU, so several per LU are cheap
_RANK_TOL = 1e-10  # M-norm of a new direction, relative: below it, rounding (see _extend)
_RANK_TOL_CHECK = 1e-14  # the same for the moments at a frequency whose check failed
_INITIAL_POINTS = 3
_MAX_POINTS = 96
_CHECK_TRIES = 4  # candidate frequencies tried per check before giving up on a reliable one
_RIGID_REL = 1e3 * np.finfo(float).eps  # omega^2 / omega_max^2 below this: rigid, to rounding
_SCALE_FLOOR = 1e-8  # a pair's scale is at least this times the largest pair of its units
_GLOBAL_FLOOR = 1e-7  # ... and this times the largest pair: rounding leaves 1e-17..5e-14
# of it in a structurally zero pair (see _pair_scales), which must stay below rtol * floor


@dataclass(frozen=True)
class ReducedFrf:
    """Receptance of the reduced model and how it was obtained."""

    H: np.ndarray  # (n_frequencies, n_outputs, n_inputs)
    error_estimate: float
    expansion_hz: tuple
    basis_size: int
    checked_error: float  # deviation from the full solve at the last checked frequencies
    checked_hz: tuple  # every frequency checked


class _Factor:
    """LU of P(i omega) and the moment block of the inputs there."""

    def __init__(self, mats, omega: float, B: np.ndarray, q: int):
        from scipy.sparse.linalg import splu

        s = 1j * omega
        P = (mats.K + s * mats.C + (s * s) * mats.M).tocsc()
        try:
            lu = splu(P)
        except RuntimeError:
            raise ReductionError(
                f"reduced FRF: the dynamic stiffness is singular at {omega / (2 * np.pi)!r} Hz "
                f"(an undamped resonance or a rigid-body mode at 0 Hz); use method='modal'",
                field="frequencies_hz", value=omega / (2 * np.pi),
                rule="K - omega^2 M + i omega C must be regular") from None
        P1 = mats.C + (2 * s) * mats.M
        Y0 = lu.solve(B.astype(complex))
        # one step of iterative refinement: near a rigid-body mode (low frequencies) P_j is
        # ill-conditioned and the check against the full solve must not measure its rounding
        Y = [Y0 + lu.solve(B - P @ Y0)]
        self.correction = Y[0] - Y0  # what the refinement changed: the solve's own error
        for k in range(1, q):
            rhs = P1 @ Y[-1] + (mats.M @ Y[-2] if k >= 2 else 0)
            Y.append(-lu.solve(np.asarray(rhs)))
        self.omega, self.Y = omega, np.hstack(Y)


def _extend(V: np.ndarray, Z: np.ndarray, M, tol: float = _RANK_TOL) -> np.ndarray:
    """V (M-orthonormal) with the new directions of the complex block Z (real and imaginary
    parts), M-orthonormal too.  The mass inner product, not the Euclidean one: it weighs
    translations and rotations physically and gives rough, stiff rounding directions little
    weight, so they fall below _RANK_TOL and stay out of the basis."""
    new = []
    for z in np.hstack([Z.real, Z.imag]).T:
        nrm0 = np.sqrt(z @ (M @ z))
        if nrm0 == 0:
            continue
        z = z / nrm0
        for _ in range(2):  # classical Gram-Schmidt twice: orthogonal to rounding
            z = z - V @ (V.T @ (M @ z))
            z = z - sum(u * (u @ (M @ z)) for u in new) if new else z
        nrm = np.sqrt(z @ (M @ z))  # from the remainder itself: accurate however small
        if nrm > tol:
            new.append(z / nrm)
    return np.hstack([V, np.array(new).T]) if new else V


class _Reduced:
    """The Galerkin-projected model on V in the coordinates of its own undamped modes,
    triangularised once for all frequencies.

    V^T M V = L L^T is Cholesky-factored and the symmetric part of V^T K V diagonalised in the
    L-orthonormal basis Phi (Phi^T M_r Phi = I, Phi^T K_s Phi = Omega^2).  The state
    x = [Omega' q; s q] (Omega' = max(Omega, floor), a per-mode scaling) gives
    s x = A x + b with A = [[0, Omega'], [-K~ Omega'^-1, -C~]]: every row and column is on the
    scale of its own mode, so the backward error of the Schur form, ~ eps * max Omega, stays
    small for the in-band modes even when the basis holds a few very stiff directions (a global
    scaling would leave ~ eps * Omega_max^2 / omega_band).  Then A = U T U^H (complex Schur) and
    every frequency is a back-substitution with s I - T.
    """

    def __init__(self, mats, V: np.ndarray, o, i, w_floor: float):
        from scipy.linalg import eigh, schur

        Kr, Cr, Mr = (V.T @ np.asarray(X @ V) for X in (mats.K, mats.C, mats.M))
        try:
            lam2, Phi = eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))  # Mr = I up to rounding
        except np.linalg.LinAlgError:
            raise ReductionError(
                "reduced FRF refused: the projected mass matrix is not positive definite "
                "(massless DOFs?); use method='direct'", field="system.M",
                rule="must be positive definite on the Krylov basis") from None
        om = np.maximum(np.sqrt(np.abs(lam2)), w_floor)
        Kt, Ct = Phi.T @ Kr @ Phi, Phi.T @ Cr @ Phi
        # Rigid-body modes of the basis: their stiffness is rounding, eps |K| |V|^2, which at
        # low frequencies is not small against omega^2 (2e-8 at 1 Hz on the paper's rotor
        # refined to 256 elements per shaft, 6e-13 without); K N = 0 = N^T K makes it 0
        rigid = np.abs(lam2) <= _RIGID_REL * np.abs(lam2).max()
        Kt[rigid, :] = 0.0
        Kt[:, rigid] = 0.0
        r = om.size
        A = np.block([[np.zeros((r, r)), np.diag(om)], [-Kt / om[None, :], -Ct]])
        T, U = schur(A, output="complex")
        VP = V @ Phi
        b = np.vstack([np.zeros((r, i.size)), VP[i].T])
        self.T, self.g = T, U.conj().T @ b  # (2r, 2r), (2r, m)
        self.c = (VP[o] / om[None, :]) @ U[:r]  # output rows read q = Omega'^-1 (Omega' q)

    def evaluate(self, w: np.ndarray) -> np.ndarray:
        """H_r(i w), shape (n_frequencies, n_outputs, n_inputs)."""
        n2, m = self.T.shape[0], self.g.shape[1]
        s = np.repeat(1j * w, m)  # column f*m + k: frequency f, input k
        X = np.empty((n2, s.size), dtype=complex)
        T = self.T
        with np.errstate(divide="ignore", invalid="ignore"):
            for k in range(n2 - 1, -1, -1):  # back-substitution, all frequencies at once
                rhs = np.tile(self.g[k], w.size)
                if k < n2 - 1:
                    rhs = rhs + T[k, k + 1:] @ X[k + 1:]
                X[k] = rhs / (s - T[k, k])
        return (self.c @ X).reshape(-1, w.size, m).transpose(1, 0, 2)


def _pair_scales(H: np.ndarray, units) -> np.ndarray:
    """max over frequency of |H| per pair, floored at _SCALE_FLOOR of its unit's largest pair
    and at _GLOBAL_FLOOR of the largest pair of any unit: a pair coupled only by rounding
    (7e-23 rad/N from z to torsion on the paper's model in the direct solve, 4e-18 in the
    reduced model, beside 0.23 rad/(N m); 3e-10 from ry to y in accelerance near the 675 Hz
    mode, beside 7.3e3) must not demand digits it does not have.  A real coupling is far
    above the floor (it scales like sqrt(|H_oo| |H_ii|)); below it a pair is judged in
    absolute terms, rtol * _GLOBAL_FLOOR of the largest."""
    peak = np.abs(H).max(axis=0)
    floor = np.full_like(peak, _GLOBAL_FLOOR * peak.max())
    for u in {x for row in units for x in row}:
        mask = np.array([[x == u for x in row] for row in units])
        floor[mask] = np.maximum(floor[mask], _SCALE_FLOOR * peak[mask].max())
    return np.maximum(np.maximum(peak, floor), np.finfo(float).tiny)


def _deviation(H, H_ref, scale) -> np.ndarray:
    """Per frequency: max over pairs of |H - H_ref| / scale."""
    return (np.abs(H - H_ref) / scale).reshape(H.shape[0], -1).max(axis=1)


def _new_points(eps: np.ndarray, w: np.ndarray, points: list, rtol: float) -> list:
    """In every interval between points (and beyond the end ones) whose estimate exceeds
    rtol, a new point at its largest estimate: adaptive bisection of the band."""
    edges = np.sort(points)
    cut = np.searchsorted(edges, w)
    taken = np.isin(w, edges)  # a point already: its neighbour, not it, is the next one
    out = []
    for k in np.unique(cut):
        idx = np.flatnonzero((cut == k) & ~taken)
        if idx.size == 0:
            continue
        j = idx[np.argmax(eps[idx])]
        if eps[j] > rtol:
            out.append(float(w[j]))
    return out


def reduced_frf(mats, w: np.ndarray, o: np.ndarray, i: np.ndarray, units, weight=None,
                rtol: float = DEFAULT_RTOL, moments: int = MOMENTS) -> ReducedFrf:
    """weight(omega) * receptance over ``w`` [rad/s] within ``rtol`` (estimated), or
    :class:`ReductionError`.

    Parameters
    ----------
    mats : LinearModel
        The model at its speed.
    w : ndarray
        Angular frequencies [rad/s], >= 0 (0 only when K is regular).
    o, i : ndarray of int
        Output and input DOF indices.
    units : tuple of tuple of str
        Unit of each (output, input) pair (pairs are compared only within a unit).
    weight : ndarray, optional
        Complex factor per frequency (1, i omega or -omega^2 for receptance, mobility,
        accelerance): the error is estimated on the quantity returned.
    rtol : float
        Requested relative error, normwise over the band per pair.
    moments : int
        Moments matched per expansion point.
    """
    if rtol < MIN_RTOL:
        raise ReductionError(f"rtol={rtol!r}: below {MIN_RTOL:g}, what the reduced FRF can "
                             f"verify in double precision; use method='direct'",
                             field="rtol", value=rtol, rule=f"must be >= {MIN_RTOL:g}")
    B = np.zeros((mats.n, i.size))
    B[i, np.arange(i.size)] = 1.0
    lo, hi = float(w.min()), float(w.max())
    points = list(np.linspace(lo, hi, _INITIAL_POINTS)) if hi > lo else [hi]
    factors = {p: _Factor(mats, p, B, moments) for p in points}
    V = np.zeros((mats.n, 0))
    for p in points:
        V = _extend(V, factors[p].Y, mats.M)
    w0 = 1e-3 * hi if hi > 0 else 1.0  # floor of the per-mode scaling (rigid modes)
    weight = np.ones(w.size) if weight is None else np.asarray(weight)

    def evaluate(V):
        return _Reduced(mats, V, o, i, w0).evaluate(w) * weight[:, None, None]

    H = evaluate(V)
    eps, estimate = np.zeros(w.size), 0.0  # no coarser model yet
    new = [0.5 * (a + b) for a, b in zip(points[:-1], points[1:])]
    checked_hz, checked_err = [], 0.0
    interpolated = list(points)  # points whose moments entered the basis
    while True:
        from_check = not new
        if from_check:  # converged by the estimate: check against the full solve
            checks = _check(mats, w, H, eps, o, i, B, units, moments, weight, rtol)
            checked_hz += [c.omega / (2 * np.pi) for c, _ in checks]
            checked_err = max([0.0] + [e for _, e in checks])  # of the model as it is now
            new = [c.omega for c, e in checks if e > rtol]
            if not new and estimate <= rtol:
                break
            if not new:  # checks pass, estimate does not, and no frequency is left to add
                raise _refusal(max(estimate, checked_err), rtol, len(points), V.shape[1])
            factors.update({c.omega: c for c, e in checks})  # their LUs become points
        if len(points) + len(new) > _MAX_POINTS:
            raise _refusal(max(estimate, checked_err), rtol, len(points), V.shape[1])
        size = V.shape[1]
        for p in new:
            if p not in factors:
                factors[p] = _Factor(mats, p, B, moments)
            before = V.shape[1]
            # a failed check: even a remainder below _RANK_TOL matters there (a lightly
            # damped resonance amplifies it: 4.6e-5 at the paper's 675 Hz mode)
            V = _extend(V, factors[p].Y, mats.M, _RANK_TOL_CHECK if from_check else _RANK_TOL)
            if V.shape[1] > before:
                interpolated.append(p)
        points += [p for p in new if p not in points]
        if V.shape[1] == size:  # the basis already holds the new points' moments
            if from_check:  # ... and still misses the check: only rounding is left
                raise _refusal(max(estimate, checked_err), rtol, len(points), V.shape[1])
            estimate, new = 0.0, []  # H would not change: go and check it
            continue
        H_new = evaluate(V)
        eps = _deviation(H, H_new, _pair_scales(H_new, units))
        # where the new model interpolates, the change is the old model's error, not its
        # own (the checks still see those frequencies)
        eps[np.isin(w, interpolated)] = 0.0
        estimate, H = float(eps.max()), H_new
        new = _new_points(eps, w, points, rtol)
    return ReducedFrf(H=H, error_estimate=max(estimate, checked_err),
                      expansion_hz=tuple(sorted(p / (2 * np.pi) for p in points)),
                      basis_size=int(V.shape[1]), checked_error=checked_err,
                      checked_hz=tuple(checked_hz))


def _check(mats, w, H, eps, o, i, B, units, moments, weight, rtol) -> list:
    """(factor, deviation of H from the full solve) at the frequency of the last estimate's
    maximum and at the largest response (where a resonance amplifies a basis error most).
    Expansion points are not skipped: one whose moments were already in the basis to
    _RANK_TOL adds no vectors, and at a lightly damped resonance that remainder still costs
    2e-7 (the paper's rotor at 1024 elements per shaft, 573 Hz).

    A full solve whose refinement step moved it by more than rtol / 10 (near a rigid-body
    mode at low frequency: K - omega^2 M is ill-conditioned there, and the reduced model,
    with its rigid modes exact, is the more accurate of the two) cannot check anything:
    such a frequency is skipped for the next candidate.
    """
    scale = _pair_scales(H, units)
    free = np.ones(w.size, dtype=bool)  # not checked yet in this round
    peak = (np.abs(H) / scale).reshape(w.size, -1).max(axis=1)
    out = []
    for score in (eps, peak):
        doubtful = None
        for j in np.argsort(np.where(free, score, -np.inf))[::-1][:_CHECK_TRIES]:
            if not free[j]:
                break
            f = _Factor(mats, float(w[j]), B, moments)
            unc = float(np.max(np.abs(weight[j] * f.correction[o, :i.size]) / scale))
            dev = float(_deviation(H[j:j + 1], weight[j] * f.Y[o, :i.size][None], scale)[0])
            if unc > 0.1 * rtol:
                doubtful = (f, dev + 10 * unc)  # the solve's error may be this large
                continue
            out.append((f, dev))
            free[j] = False
            doubtful = None
            break
        if doubtful is not None:  # no reliable full solve: count its doubt as error
            out.append(doubtful)
    return out


def _refusal(estimate, rtol, n_points, r) -> ReductionError:
    return ReductionError(
        f"reduced FRF refused: estimated relative error {estimate:.1e} above rtol={rtol:g} "
        f"after {n_points} expansion points (basis of {r} vectors); use method='direct' "
        f"or a larger rtol", field="rtol", value=rtol,
        rule=f"the reduced model reached {estimate:.1e}")
