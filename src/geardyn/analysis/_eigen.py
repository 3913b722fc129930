"""State-space eigen-solvers (dense LAPACK and sparse shift-invert ARPACK) and rigid-body handling.

Notation (paper Eqs. 16-23): w = {q'; q}, A = [[0, M], [M, C]], B = [[M, 0], [0, -K]],
lambda A psi = B psi, lambda A^T phi = B^T phi, psi = {lambda u; u}, phi = {lambda v; v}.
Only displacement parts u, v are stored.  With these, phi_r^T A psi_s = v_r^T((l_r + l_s) M + C) u_s
and phi_r^T B psi_s = l_r l_s v_r^T M u_s - v_r^T K u_s, so biorthonormality is checked from
n x m products without ever forming the 2n x 2n matrices.

Only one member of each complex-conjugate pair (Im > 0) is stored, plus real (overdamped)
eigenvalues; the conjugate of a stored pair is (conj l, conj u, conj v) because M, C, K are real.

Rigid-body modes (K q = 0) are found first as an M-orthonormal basis N of the null space of K.
* "undamped": C N = 0 and N^T C = 0.  Then lambda = 0 is defective in state space (a Jordan
  block per mode), but the rigid motion decouples exactly, so the flexible modes are solved on
  the M-orthogonal complement of N and the rigid part of the receptance is -N N^T / omega^2.
* "damped": N^T C N is non-singular.  Then lambda = 0 is semisimple, with u = N, v = N (N^T C N)^-T,
  and contributes N (N^T C N)^-1 N^T / (i omega); its partner eigenvalues (-c/m) are ordinary
  real modes.
Anything in between is refused (use the direct FRF).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._accuracy import Accuracy, mode_accuracy, refuse, stacked_matrices
from ._derived import (derived, derived_matrices, is_symmetric,  # noqa: F401 (is_symmetric)
                       k_symmetric, k_symmetric_part, magnitudes, shifted_pencil)
from ._inputs import Matrices
from ._threads import dense_lapack_blas
from .errors import AnalysisError, TooFewModesError

# Largest system refined by the dense path when the sparse result fails its accuracy checks.
_DENSE_REFINE_MAX = 3000
# Real eigenvalues are those with |Im| below this fraction of |lambda|.
_REAL_TOL = 1e-10
# Eigenvalues closer than this (relative) are biorthonormalised together as one cluster.
_CLUSTER_TOL = 1e-7
# A direction is rigid when its stiffness energy is below this fraction of |x|^T |K| |x|
# (~5000 x rounding: a null vector of any part, however stiff, computes to ~1e-15).
_RIGID_REL = 1e-12
# Eigenvalue threshold of the diagonally scaled K (unit diagonal) in the zero-stiffness count.
_RIGID_COUNT_TOL = 1e-10
# The rigid-body search widens its block at most to this many columns (dense QR and Ritz
# steps on n x b blocks), and trusts its own count over the scaled-K count when the lowest
# flexible Ritz value is this many times the rigid cut (rigid_tol s)^2 (a frequency gap of 100).
_RIGID_BLOCK_MAX = 256
_RIGID_GAP = 1e4


@dataclass(frozen=True)
class Spectrum:
    """Internal result of an eigen-solve (displacement parts only; see module docstring)."""

    lam: np.ndarray  # (m,) complex, Im > 0 (oscillatory) or Im == 0 (overdamped), sorted by |lam|
    U: np.ndarray  # (n, m) right displacement vectors
    V: np.ndarray  # (n, m) left displacement vectors
    rigid: np.ndarray  # (n, r) M-orthonormal rigid-body shapes
    rigid_kind: str  # "none" | "undamped" | "damped"
    rigid_cinv: np.ndarray | None  # (r, r) (N^T C N)^-1 in the damped case
    shift: complex  # shift sigma used by the solver, rad/s (also the residual anchor)
    method: str  # "dense" | "sparse"
    complete: bool  # every flexible state-space eigenvalue is present
    residuals: tuple[float, float]  # (max|Phi^T A Psi - I|, max|Phi^T B Psi - Lambda| / max|lambda|)
    lu: Any = None  # SuperLU of K + sigma C + sigma^2 M (sparse path), reused for the residual
    accuracy: Accuracy | None = None  # eigen residual, error bound, biorthonormality
    # consecutive cases of a sweep solved warm (from the previous case's modes) up to this one,
    # and what the next one extrapolates its start from (._eigen_warm.RefineState)
    warm_cases: int = 0
    refine_state: Any = None
    speed: float = 0.0  # the reference shaft's speed of the matrices solved [rad/s]


# Above this many DOF the default shift is capped by the first-flexible-mode estimate and the
# rigid-body modes come from the kinematics.  Up to it (the paper's model has 170 DOF), a sparse
# result that fails its checks is refined densely (_DENSE_REFINE_MAX), the dense result does not
# depend on the shift, and results stay exactly those of the simple bound and the iterative
# rigid-body search (whose accuracy figures the tests pin down to their rounding).
_LARGE_MODEL_DOF = 3000
# The default shift is at most this fraction of the estimated first flexible frequency.
_SHIFT_FRACTION = 0.2
# Inverse-iteration steps of that estimate, and the block size it starts with.
_ESTIMATE_STEPS = 4
_ESTIMATE_BLOCK = 8


def default_shift(mats: Matrices) -> float:
    """A small real shift s [rad/s], well below the first flexible natural frequency.

    s = min(1 % of sqrt(min K_ii / M_ii), 0.2 x an estimate of the first flexible frequency);
    the estimate is made for models of more than _LARGE_MODEL_DOF DOF only (see there).
    sqrt(K_ii/M_ii) is the Rayleigh quotient of a unit vector, hence an upper bound of the
    lowest natural frequency; but it grows with mesh refinement (K_ii ~ 1/l, M_ii ~ l for an
    element of length l) and passes the first flexible mode of the paper's rotor beyond ~1000
    elements per shaft, where shift-invert loses its selectivity.  The estimate
    (:func:`first_flexible_estimate`, a few inverse-iteration steps) is a Ritz value, an upper
    bound that converges quickly from above, so 0.2 x it stays below the true frequency.
    """
    dk = mats.K.diagonal()
    dm = mats.M.diagonal()
    ok = (dk > 0) & (dm > 0)
    if not np.any(ok):
        return 1.0
    upper = 0.01 * float(np.sqrt(np.min(dk[ok] / dm[ok])))
    if mats.n <= _LARGE_MODEL_DOF:
        return upper
    estimate = first_flexible_estimate(mats, 1e-3 * upper)
    if estimate is None:
        return upper
    return min(upper, _SHIFT_FRACTION * estimate)


def first_flexible_estimate(mats: Matrices, s0: float) -> float | None:
    """Estimate [rad/s] of the lowest flexible natural frequency of the undamped (K_sym, M).

    Block inverse iteration on (K + s0^2 M)^-1 M for _ESTIMATE_STEPS steps from a fixed start,
    s0 far below every flexible frequency; the Ritz vectors that are rigid (:func:`_rigid_flags`)
    are set aside and the lowest other Ritz value is the estimate (>= the true value).  The block
    is doubled while every Ritz vector is rigid.  None when the pencil is not definite enough
    to tell (the caller keeps its bound).
    """
    from scipy.linalg import qr

    M, n = mats.M, mats.n
    Ksym, absK = k_symmetric_part(mats), _abs_ksym(mats)
    try:
        lu = _splu(Ksym + (s0 * s0) * M)
    except AnalysisError:
        return None
    b = min(n, _ESTIMATE_BLOCK)
    rng = np.random.default_rng(2024)
    while True:
        X = rng.standard_normal((n, b))
        for _ in range(_ESTIMATE_STEPS):
            X, _r = qr(lu.solve(np.asarray(M @ X)), mode="economic")
        theta, X = _ritz(X, Ksym, M)
        if theta is None:
            return None
        flexible = ~_rigid_flags(X, Ksym, absK, theta, (1e-3 * s0) ** 2)
        if np.any(flexible):
            return float(np.sqrt(max(theta[flexible].min(), 0.0)))
        if b == n:
            return None
        b = min(n, 2 * b)


def _splu(A):
    from scipy.sparse.linalg import splu

    try:
        return splu(A.tocsc())
    except RuntimeError as exc:  # exactly singular
        raise AnalysisError(
            f"the shifted system matrix K + s C + s^2 M is singular ({exc}): some motion of the "
            f"model has neither stiffness nor mass (a free part whose masses or inertias are "
            f"zero) or the stiffness is negative; check the zero masses and inertias of gears "
            f"and disks and any negative bearing coefficients (in Python, "
            f"modal(..., shift=...) moves the shift, which helps only if it hit an eigenvalue)"
        ) from None


def _abs_ksym(mats):
    """|K_sym| (once per model)."""
    return derived_matrices(mats, "abs_k_sym", lambda: abs(k_symmetric_part(mats)))


def _rigid_flags(X, K, absK, theta, thr):
    """Which M-orthonormal Ritz vectors are rigid: omega^2 < thr (the absolute test of
    ``rigid_tol``) or stiffness energy below _RIGID_REL of |x|^T |K| |x|, the energy the same
    motion would store if no term of K cancelled.  The relative test is what separates a null
    vector of a very stiff part (rounding leaves omega^2 ~ eps k/m, far above thr) from a
    flexible mode of a soft one."""
    A = np.abs(X)
    scale = np.einsum("ij,ij->j", A, np.asarray(absK @ A))
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(theta) / scale
    return (theta < thr) | (rel < _RIGID_REL) | (scale == 0)


def rigid_body_modes(mats: Matrices, s: float, rigid_tol: float):
    """M-orthonormal basis of null(K): for models above _LARGE_MODEL_DOF DOF from the
    kinematics when they explain every zero-stiffness direction (:func:`kinematic_rigid_modes`),
    else by subspace iteration (:func:`iterative_rigid_modes`).

    The basis depends on the model, ``s`` and ``rigid_tol`` only (the iteration starts from a
    fixed seed), so it is found once per model and those two values (:mod:`._derived`):
    the next modal or FRF call on the same model gets the same array back (read-only)."""
    def search():
        N = kinematic_rigid_modes(mats) if mats.n > _LARGE_MODEL_DOF else None
        N = iterative_rigid_modes(mats, s, rigid_tol) if N is None else N
        N.flags.writeable = False
        return N

    return derived(mats, ("rigid_body_modes", float(s), float(rigid_tol)), search)


# A kinematic candidate c is a null vector of K when |K c| <= this x |K| |c| (entrywise max):
# the sums of a dozen terms of K c cancel to ~1e-15 of their size in rounding.
_KINEMATIC_TOL = 1e-11


def kinematic_rigid_modes(mats: Matrices) -> np.ndarray | None:
    """The rigid-body modes known from the model's kinematics, M-orthonormal, or None.

    Candidates: the free rotation of every group of shafts joined by meshes and couplings
    (theta_x of each shaft proportional to its speed ratio,
    :func:`geardyn.assembly.shaft_speed_ratios`, so no mesh or coupling is strained) and the free axial translation of every shaft (spur meshes carry no
    axial force).  A candidate is kept when K and K^T annihilate it (a grounded DOF, a
    torsional bearing or a restraint leaves a residual); the set is returned only when it
    accounts for every zero-stiffness direction (:func:`zero_stiffness_count`), otherwise None
    and the caller searches iteratively.  None also for models without their ``system``.
    """
    system = getattr(mats, "system", None)
    dof_map = getattr(mats, "dof_map", None)
    if system is None or dof_map is None:
        return None
    cands = [c for c in _kinematic_candidates(system, dof_map, mats.n)
             if _annihilated(mats.K, c)]
    expected = zero_stiffness_count(k_symmetric_part(mats))
    if expected is None or expected != len(cands):
        return None
    if not cands:
        return np.zeros((mats.n, 0))
    X = np.column_stack(cands)
    G = X.T @ np.asarray(mats.M @ X)
    try:
        L = np.linalg.cholesky(0.5 * (G + G.T))
    except np.linalg.LinAlgError:
        return None
    return np.linalg.solve(L, X.T).T  # X L^-T: N^T M N = I


def _kinematic_candidates(system, dof_map, n: int):
    """Rigid rotations of the mesh-connected shaft groups, then axial translations."""
    from geardyn.assembly import shaft_speed_ratios
    from geardyn.model import ModelError

    shaft_of = np.array([label[0] for label in dof_map.labels], dtype=object)
    dof_of = np.array([label[2] for label in dof_map.labels], dtype=object)
    done: set[str] = set()
    for shaft in system.shafts:
        if shaft.name in done:
            continue
        group = _mesh_group(system, shaft.name)
        done |= group
        try:
            ratios = shaft_speed_ratios(system, shaft.name)
        except ModelError:  # the meshes of this group lock it: no free rotation
            continue
        c = np.zeros(n)
        for name in group:
            c[(shaft_of == name) & (dof_of == "rx")] = ratios[name]
        if np.any(c):
            yield c
    for shaft in system.shafts:
        c = ((shaft_of == shaft.name) & (dof_of == "x")).astype(float)
        if np.any(c):
            yield c


def _mesh_group(system, start: str) -> set[str]:
    """Names of the shafts joined to ``start`` through meshes and couplings (``start``
    included): the shafts that turn together, at their speed ratios."""
    gears = system.gear_by_name
    links = [(gears[m.gear_1].shaft, gears[m.gear_2].shaft) for m in system.meshes]
    links += [(c.shaft_1, c.shaft_2) for c in getattr(system, "couplings", ())]
    group, grown = {start}, True
    while grown:
        grown = False
        for a, b in links:
            if (a in group) != (b in group):
                group |= {a, b}
                grown = True
    return group


def _annihilated(K, c: np.ndarray) -> bool:
    scale = np.abs(np.asarray(abs(K) @ np.abs(c))).max()
    if scale == 0.0:
        return True
    return bool(np.abs(np.asarray(K @ c)).max() <= _KINEMATIC_TOL * scale
                and np.abs(np.asarray(K.T @ c)).max() <= _KINEMATIC_TOL * scale)


def iterative_rigid_modes(mats: Matrices, s: float, rigid_tol: float):
    """M-orthonormal basis of null(K) by subspace iteration on (K + s^2 M)^-1 M.

    Null vectors are amplified by 1/s^2 per step against 1/(omega^2 + s^2) for flexible
    modes, so a few steps suffice; a Ritz vector is rigid by :func:`_rigid_flags`.  The count
    is checked against the number of zero-stiffness directions (:func:`zero_stiffness_count`);
    a block that holds only rigid vectors, or fewer than that count, is doubled, at most to
    _RIGID_BLOCK_MAX columns.

    The count is a heuristic of the diagonally scaled K and under-resolves finely meshed
    shafts (the lowest flexible eigenvalue of D K D falls like the fourth power of the element
    length, below the count's cut at ~1000 elements per shaft).  When the converged block has
    room to spare and its lowest flexible Ritz value lies far above the rigid cut
    (_RIGID_GAP x (rigid_tol s)^2), no null vector can be hiding (it would dominate the
    iteration), so the iteration's count stands; a disagreement without that gap is refused.
    If the final block reaches its cap unconverged (a shift too close to the first flexible
    mode) and its basis is not confirmed a posteriori (:func:`_rigid_basis_confirmed`), the
    search is made again with the shift 0.2 x an estimate of the first flexible frequency
    (:func:`first_flexible_estimate`; the rigid cut rigid_tol x s kept in rad/s); if that does
    not converge either, the first basis is used and a RuntimeWarning says so.  (Found by the
    slow property profile: a free 0.51 m x 10 mm shaft beside a stiff supported one, default
    shift 6883 rad/s against a first flexible mode near 1100 rad/s; the unconverged basis
    carried 6 % of the other shaft's motion, and the modes were refused for a non-symmetric
    stiffness acting on a rigid-body motion that was not rigid.)
    """
    N, ok, gap = _rigid_search(mats, s, rigid_tol)
    if ok:
        return N
    estimate = first_flexible_estimate(mats, 1e-3 * s)
    if estimate is not None and 0.0 < _SHIFT_FRACTION * estimate < s:
        s2 = _SHIFT_FRACTION * estimate
        N2, ok2, _ = _rigid_search(mats, s2, rigid_tol * s / s2)
        if ok2:
            return N2
    _warn_unconverged(gap, s)
    return N


def _rigid_search(mats: Matrices, s: float, rigid_tol: float):
    """(basis, converged or confirmed, last contamination factor) of the subspace iteration
    of :func:`iterative_rigid_modes` at shift ``s``."""
    from scipy.linalg import qr

    M, K = mats.M, mats.K
    n = mats.n
    Ksym, absK = k_symmetric_part(mats), _abs_ksym(mats)
    lu = _splu(K + (s * s) * M)
    thr = (rigid_tol * s) ** 2
    expected = zero_stiffness_count(k_symmetric_part(mats))
    b = min(n, max(8, (expected or 0) + 4))
    rng = np.random.default_rng(12345)
    while True:
        X = rng.standard_normal((n, b))
        prev, converged = -1, False
        for it in range(60):
            X = lu.solve(np.asarray(M @ X))
            X, _ = qr(X, mode="economic")
            theta, X = _ritz(X, Ksym, M)
            if theta is None:
                raise refuse(mats, "the projected mass matrix is not positive definite",
                             "the rigid-body search")
            rigid = _rigid_flags(X, Ksym, absK, theta, thr)
            r = int(rigid.sum())
            # contamination of the rigid vectors by the lowest flexible Ritz vector after `it` steps
            low = theta[~rigid].min() if r < b else 0.0
            gap = s * s / (max(low, 0.0) + s * s) if r < b else 1.0
            if it >= 3 and r == prev and gap ** (it + 1) < 1e-15:
                converged = True
                break
            prev = r
        separated = r < b and low > _RIGID_GAP * thr
        explained = expected is not None and r < min(expected, b) \
            and _soft_directions_explain_count(X, Ksym, theta, rigid, expected)
        if (r < b and (expected is None or r >= expected or explained)) \
                or b >= min(n, _RIGID_BLOCK_MAX) or (separated and b >= 2 * ((expected or 0) + 4)):
            break
        b = min(n, 2 * b)  # every Ritz vector was rigid, or some were missed: widen the block
    N = _reconciled_basis(X, Ksym, absK, theta, rigid, expected, separated or explained)
    ok = converged or _rigid_basis_confirmed(mats, N, r if explained else expected)
    return N, ok, gap


def _soft_directions_explain_count(X, Ksym, theta, rigid, expected: int) -> bool:
    """Whether the zero-stiffness count's directions beyond the r rigid vectors are soft
    flexible ones of the block: Ritz vectors that failed the rigid tests (their stiffness
    energy is above _RIGID_REL of |x|^T |K| |x|, far above rounding) but whose Rayleigh
    quotient of the diagonally scaled K is below the count's cut _RIGID_COUNT_TOL (a 14.7 rad/s
    rocking mode of a 89 mm shaft pivoting about a 1e8 N/m bearing on a 1e3 N/m one: 9.3e-11).
    True when exactly ``expected - r`` such vectors exist and, with the rigid ones, span a
    subspace whose largest scaled Rayleigh quotient is below the cut: then the count has its
    ``expected`` directions and no null vector can be missing (it would be one more below the
    cut, by Courant-Fischer, and the count would be larger)."""
    from scipy.linalg import eigh

    w = np.abs(Ksym.diagonal())
    w = np.where(w == 0, 1.0, w)  # zero_stiffness_count's D^-2
    with np.errstate(divide="ignore", invalid="ignore"):
        q = theta / np.einsum("ij,ij->j", X, w[:, None] * X)
    soft = ~rigid & (q < _RIGID_COUNT_TOL)
    if int(rigid.sum() + soft.sum()) != expected:
        return False
    S = X[:, rigid | soft]
    H = S.T @ np.asarray(Ksym @ S)
    G = S.T @ (w[:, None] * S)
    try:
        top = eigh(0.5 * (H + H.T), 0.5 * (G + G.T), eigvals_only=True)[-1]
    except np.linalg.LinAlgError:
        return False
    return bool(top < _RIGID_COUNT_TOL)


def _reconciled_basis(X, Ksym, absK, theta, rigid, expected, separated):
    """The rigid columns of the converged block X, reconciled with the count ``expected`` of
    zero-stiffness directions (None: no count).  More flagged vectors than the count: the extra
    ones passed only the absolute test (omega < rigid_tol s), i.e. slow flexible modes of a soft
    support under a large shift, so the relative test alone decides.  A disagreement that
    remains without a clear frequency gap or soft directions that explain the count
    (``separated``, :func:`_soft_directions_explain_count`) is refused."""
    r = int(rigid.sum())
    if expected is not None and r > expected:
        strict = _rigid_flags(X, Ksym, absK, theta, 0.0)
        if int(strict.sum()) == expected:
            rigid, r = strict, expected
    if expected is not None and r != expected and not separated:
        raise AnalysisError(
            f"rigid-body detection is ambiguous: {r} rigid-body modes found but K has "
            f"{expected} zero-stiffness directions (relative to each DOF's own stiffness); a "
            f"part of the model is supported by a stiffness ~1e-12 of its own"
        )
    return X[:, rigid]


# An unconverged rigid basis N is confirmed when it lies within this M-norm distance of the
# exact kinematic basis: a basis error d moves a modal FRF by O(d) and the flexible
# frequencies by O(d^2), so 1e-9 stays below the 1e-8 the FRFs are checked to.
_RIGID_CONFIRM_TOL = 1e-9


def _rigid_basis_confirmed(mats: Matrices, N: np.ndarray, expected: int | None) -> bool:
    """Whether the basis of a search that hit its step cap is right all the same.

    The a-priori stopping test compares the shift with the lowest flexible Ritz value; with
    soft supports (flexible modes far below the shift) it cannot be met in 60 steps although
    the Ritz step has long isolated the null space.  N is confirmed a posteriori when its size
    equals the independent zero-stiffness count and, if it is not empty, it spans the
    kinematic rigid modes (:func:`kinematic_rigid_modes`, exact null vectors from the speed
    ratios) to _RIGID_CONFIRM_TOL.  The result is N either way; this only decides the warning.
    """
    if expected is None or N.shape[1] != expected:
        return False
    if expected == 0:
        return True
    exact = kinematic_rigid_modes(mats)
    if exact is None or exact.shape[1] != expected:
        return False
    outside = N - exact @ (exact.T @ np.asarray(mats.M @ N))  # both are M-orthonormal
    distance = np.sqrt(np.abs(np.einsum("ij,ij->j", outside, np.asarray(mats.M @ outside))))
    return bool(distance.max() <= _RIGID_CONFIRM_TOL)


def _warn_unconverged(gap: float, s: float):
    import warnings

    warnings.warn(f"rigid-body search: subspace iteration stopped at its cap of 60 steps, not "
                  f"converged (per-step contamination factor {gap:.3g} at shift {s:.4g} rad/s; "
                  f"a shift below the first flexible frequency converges in a few steps)",
                  RuntimeWarning, stacklevel=3)


def _ritz(X, Ksym, M):
    """Ritz values and M-orthonormal Ritz vectors of (K_sym, M) on span X; the projected
    pencil is scaled by its mass diagonal so masses over many decades keep it definite."""
    from scipy.linalg import eigh

    KX = np.asarray(Ksym @ X)
    Mr = X.T @ np.asarray(M @ X)
    d = 1.0 / np.sqrt(np.abs(np.diag(Mr)))
    Kr = 0.5 * (X.T @ KX + KX.T @ X)
    try:
        theta, Z = eigh(d[:, None] * Kr * d[None, :], d[:, None] * Mr * d[None, :])
    except np.linalg.LinAlgError:
        return None, None
    return theta, X @ (d[:, None] * Z)


def zero_stiffness_count(Ksym) -> int | None:
    """Number of zero-stiffness directions of K: eigenvalues below _RIGID_REL of the diagonally
    scaled D K D (D = diag(K)^-1/2, so every DOF has unit stiffness and a null direction of a
    stiff part counts like one of a soft part), by Sylvester inertia of an LDL^T with diagonal
    pivots.  None when the factorisation had to pivot off the diagonal (no reliable count)."""
    from scipy.sparse import diags
    from scipy.sparse.linalg import splu

    d = np.abs(Ksym.diagonal())
    zero_rows = d == 0
    d = np.where(zero_rows, 1.0, 1.0 / np.sqrt(np.where(zero_rows, 1.0, d)))
    D = diags(d)
    Kt = (D @ Ksym @ D).tocsc()
    shifted = (Kt - diags(np.full(Kt.shape[0], _RIGID_COUNT_TOL))).tocsc()
    try:
        lu = splu(shifted, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                  options={"SymmetricMode": True})
    except RuntimeError:
        return None
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    return int(np.sum(lu.U.diagonal() < 0))


def classify_rigid(mats: Matrices, N: np.ndarray):
    """'none' | 'undamped' | 'damped', and (N^T C N)^-1 for 'damped'."""
    if N.shape[1] == 0:
        return "none", None
    K = mats.K
    _, absC, absK = magnitudes(mats)
    KtN = np.asarray(K.T @ N)
    if np.abs(KtN).max() > 1e-8 * np.abs(np.asarray(absK @ np.abs(N))).max():
        raise AnalysisError(
            "a rigid-body shape of K (K N = 0) is not a left null vector (N^T K != 0): the "
            "non-symmetric stiffness terms act on a rigid-body motion; modal superposition is "
            "not supported for this system, use frf(..., method='direct')"
        )
    C = mats.C
    cscale = absC.max() if C.nnz else 0.0
    if cscale == 0.0:
        return "undamped", None
    # rounding noise of the shapes (e.g. 1e-17 on lateral DOFs of a torsional shape) must not
    # meet the bearing damping of those DOFs
    Nc = np.where(np.abs(N) <= 1e-12 * np.abs(N).max(axis=0), 0.0, N)
    CN = np.asarray(C @ Nc)
    NtC = np.asarray(C.T @ Nc)
    # relative to the damping each shape meets (|C| |N|), not to max|C|: a slender free shaft's
    # gyroscopic coupling is tiny next to a stiff shaft's but still moves its rigid modes
    tol = 1e-8 * np.abs(np.asarray(absC @ np.abs(Nc))).max(axis=0)
    if np.all(np.abs(CN).max(axis=0) <= tol) and np.all(np.abs(NtC).max(axis=0) <= tol):
        return "undamped", None
    NCN = N.T @ CN
    if np.linalg.cond(NCN) > 1e10:
        from ._accuracy import likely_cause

        raise AnalysisError(
            "rigid-body modes are partly damped (N^T C N singular); modal superposition is "
            "not supported for this system, use frf(..., method='direct'); likely cause: "
            f"{likely_cause(mats)}"
        )
    return "damped", np.linalg.inv(NCN)


def _classified(mats: Matrices, N: np.ndarray):
    """:func:`classify_rigid`, once per model and basis (the basis compared by identity: the
    cached rigid-body basis of :func:`rigid_body_modes` is the same array every call)."""
    seen = derived(mats, "classified", dict)
    entry = seen.get(id(N))
    if entry is None or entry[0] is not N:
        kind, cinv = classify_rigid(mats, N)
        if cinv is not None:
            cinv.flags.writeable = False
        entry = seen[id(N)] = (N, kind, cinv)
    return entry[1], entry[2]


def _complement(mats: Matrices, N: np.ndarray):
    """Orthonormal basis Q of the M-orthogonal complement of N (dense n x (n - r))."""
    from scipy.linalg import null_space

    return null_space(np.asarray(mats.M @ N).T)


# ----------------------------------------------------------------------------------------------
# normalisation


def _ldlt_root(W: np.ndarray) -> np.ndarray:
    """R with R R^T = W for complex symmetric W (unpivoted LDL^T; clusters are tiny)."""
    m = W.shape[0]
    L = np.eye(m, dtype=complex)
    d = np.zeros(m, dtype=complex)
    A = W.astype(complex).copy()
    for j in range(m):
        d[j] = A[j, j] - np.sum(L[j, :j] ** 2 * d[:j])
        for i in range(j + 1, m):
            L[i, j] = (A[i, j] - np.sum(L[i, :j] * L[j, :j] * d[:j])) / d[j]
    return L * np.sqrt(d)[None, :]


def _clusters(lam: np.ndarray, tol: np.ndarray | None = None,
              coupled: np.ndarray | None = None) -> list[np.ndarray]:
    """Groups of eigenvalues that rounding cannot separate, as neighbours in the sort order:
    relative gap below max(_CLUSTER_TOL, 100 x the mode's relative error bound ``tol``), or
    ``coupled[k]`` (the vectors of sorted neighbours k, k+1 are not biorthogonal).  Such
    vectors span an invariant subspace together (e.g. the y and z members of a symmetric
    rotor's overdamped pairs) and are biorthonormalised as one block."""
    tol = np.full(lam.size, _CLUSTER_TOL) if tol is None else np.maximum(_CLUSTER_TOL, 100 * tol)
    order = _cluster_order(lam)
    groups, cur = [], [order[0]]
    for k, (a, b) in enumerate(zip(order[:-1], order[1:])):
        close = abs(lam[b] - lam[a]) <= max(tol[a], tol[b]) * max(abs(lam[a]), abs(lam[b]))
        if close or (coupled is not None and coupled[k]):
            cur.append(b)
        else:
            groups.append(np.array(cur))
            cur = [b]
    groups.append(np.array(cur))
    return groups


def _cluster_order(lam):
    return np.argsort(lam.imag + 1e-3 * lam.real, kind="stable")


def _neighbour_coupling(lam, U, V, MU, CU) -> np.ndarray:
    """|W_ab| / sqrt(|W_aa W_bb|) > 1e-8 for sorted neighbours a, b (W = Phi^T A Psi)."""
    o = _cluster_order(lam)
    if o.size < 2:
        return np.zeros(0, dtype=bool)
    a, b = o[:-1], o[1:]

    def w(i, j):
        return np.abs((lam[i] + lam[j]) * np.sum(V[:, i] * MU[:, j], axis=0)
                      + np.sum(V[:, i] * CU[:, j], axis=0))

    diag_a, diag_b = w(a, a), w(b, b)
    with np.errstate(all="ignore"):
        return np.maximum(w(a, b), w(b, a)) > 1e-8 * np.sqrt(diag_a * diag_b)


def biorthonormalise(mats: Matrices, lam, U, V, symmetric: bool, tol=None):
    """Scale (and within clusters of equal eigenvalues, combine) vectors so that Phi^T A Psi = I.
    ``tol``: per-mode relative error bounds widening the clusters (see :func:`_clusters`)."""
    if lam.size == 0:
        return U, V
    M, C = mats.M, mats.C
    U = U / np.linalg.norm(U, axis=0)
    V = U.copy() if symmetric else V / np.linalg.norm(V, axis=0)
    MU = np.asarray(M @ U)
    CU = np.asarray(C @ U)
    for g in _clusters(lam, tol, _neighbour_coupling(lam, U, V, MU, CU)):
        Vg, Ug = V[:, g], U[:, g]
        W = (lam[g][:, None] + lam[g][None, :]) * (Vg.T @ MU[:, g]) + Vg.T @ CU[:, g]
        if symmetric and g.size == 1:  # the 1 x 1 LDL^T root is sqrt(W)
            U[:, g] = Ug / np.sqrt(W[0, 0])
            V[:, g] = U[:, g]
        elif symmetric:
            R = _ldlt_root(W)
            Ug = np.linalg.solve(R, Ug.T).T  # U R^-T
            U[:, g] = Ug
            V[:, g] = Ug
        elif g.size == 1:
            root = np.sqrt(W[0, 0])
            U[:, g] = Ug / root
            V[:, g] = Vg / root
        else:
            V[:, g] = np.linalg.solve(W, Vg.T).T  # V W^-T
    return U, V


def biorthonormality_residuals(mats: Matrices, lam, U, V) -> tuple[float, float]:
    """(max|Phi^T A Psi - I|, max|Phi^T B Psi - Lambda| / max|lambda|) over the computed set
    (stored modes, their conjugates, overdamped modes)."""
    if lam.size == 0:
        return 0.0, 0.0
    osc = lam.imag > 0
    L = np.concatenate([lam, lam[osc].conj()])
    Va = np.concatenate([V, V[:, osc].conj()], axis=1)
    # M, C, K are real: X conj(u) = conj(X u), so one stacked product with the stored vectors
    n = U.shape[0]
    Y = np.asarray(stacked_matrices(mats, False)[0] @ U)
    Y = np.concatenate([Y, Y[:, osc].conj()], axis=1)
    VM, VC, VK = Va.T @ Y[:n], Va.T @ Y[n:2 * n], Va.T @ Y[2 * n:]
    WA = (L[:, None] + L[None, :]) * VM + VC
    WB = (L[:, None] * L[None, :]) * VM - VK
    ra = np.abs(WA - np.eye(L.size)).max()
    rb = np.abs(WB - np.diag(L)).max() / np.abs(L).max()
    return float(ra), float(rb)


def _zero_cut(kind: str, rigid_tol: float, s: float) -> float:
    """|lambda| below which a computed eigenvalue is a rigid-body lambda = 0, not a mode.

    Only damped rigid modes stay in the solved problem (undamped ones are projected out or
    deflated), so only then is anything dropped.  Otherwise every eigenvalue is a mode,
    however slow: a heavily damped soft support (c = 1e7 N s/m next to k = 1e3 N/m) has
    modes at 2 rad/s or at 1e-4 rad/s, far below rigid_tol x s, and dropping them left
    the modal FRF 0.5 % (and at other frequencies 40x) off the direct solve."""
    return rigid_tol * s if kind == "damped" else 0.0


def _split(lam, U, V, rigid_cut, complete_pairs=False):
    """One member per conjugate pair (Im > 0; a lone Im < 0 member is conjugated), real ones,
    lambda ~ 0 dropped, sorted by |lambda| (the undamped natural frequency), the order in
    which both paths keep the lowest modes.  Not by the distance to the shift -s: s can exceed
    the first frequency tenfold (it is 1 % of a loose upper bound), and then a heavily damped
    mode lies nearer -s than a lighter one of lower |lambda|, which was kept in its place."""
    real = np.abs(lam.imag) <= _REAL_TOL * np.abs(lam)
    lam = np.where(real, lam.real + 0j, lam)
    lone = np.zeros(lam.size, dtype=bool) if complete_pairs else _lone_lower(lam, U, real)
    lam = np.where(lone, lam.conj(), lam)
    U = np.where(lone[None, :], U.conj(), U)
    if V is not None:
        V = np.where(lone[None, :], V.conj(), V)
    keep = ((lam.imag > 0) | real) & (np.abs(lam) > rigid_cut)
    lam, U = lam[keep], U[:, keep]
    V = V[:, keep] if V is not None else None
    order = np.argsort(np.abs(lam), kind="stable")
    return lam[order], U[:, order], (V[:, order] if V is not None else None)


def _lone_lower(lam, U, real):
    """Im < 0 eigenvalues whose conjugate partner is missing (ARPACK can cut a pair at k).

    A partner is an Im > 0 eigenvalue within _CLUSTER_TOL of the conjugate whose vector is
    parallel to the conjugate vector (a repeated eigenvalue has independent vectors); all
    pairs are tested at once from one Gram matrix."""
    lone = np.zeros(lam.size, dtype=bool)
    upper = np.flatnonzero((lam.imag > 0) & ~real)
    lower = np.flatnonzero((lam.imag < 0) & ~real)
    if lower.size == 0:
        return lone
    near = np.abs(lam[upper][None, :] - lam[lower].conj()[:, None]) \
        <= _CLUSTER_TOL * np.abs(lam[lower])[:, None]
    A = U[:, lower].conj()
    B = U[:, upper]
    gram = np.abs(B.conj().T @ A).T ** 2  # |vdot(u_p, conj u_j)|^2, (lower, upper)
    norms_a = np.einsum("ij,ij->j", A.conj(), A).real
    norms_b = np.einsum("ij,ij->j", B.conj(), B).real
    parallel = gram >= (1 - 1e-6) * norms_a[:, None] * norms_b[None, :]
    lone[lower] = ~np.any(near & parallel, axis=1)
    return lone


# ----------------------------------------------------------------------------------------------
# dense path


def _modal_basis(M, K, symmetric_k: bool):
    """Phi with Phi^T M Phi = I and Phi^T K_sym Phi = diag(w2) by a symmetric eigh of the
    diagonally scaled pencil (unit mass diagonal: masses over many decades, e.g. 1e16 kg next
    to 1 kg, keep a well-conditioned Cholesky).  K enters through its symmetric part only; the
    caller projects the full K."""
    from scipy.linalg import eigh

    dm = np.diag(M).copy()
    if not np.all(dm > 0):
        i = int(np.argmin(dm))
        raise AnalysisError(f"mass matrix is not positive definite: free DOF {i} has mass/inertia "
                            f"{dm[i]!r} (a DOF without inertia?)")
    d = 1.0 / np.sqrt(dm)
    Ks = K if symmetric_k else 0.5 * (K + K.T)
    try:
        w2, Phi = eigh(d[:, None] * Ks * d[None, :], d[:, None] * M * d[None, :])
    except np.linalg.LinAlgError:
        raise AnalysisError("mass matrix is not positive definite (numerically singular after "
                            "scaling by its diagonal)") from None
    return w2, d[:, None] * Phi


def dense_modes(mats: Matrices, N, kind, s, rigid_tol, symmetric_k: bool = True,
                symmetric: bool | None = None) -> tuple:
    """Every state-space eigenvalue by LAPACK, in balanced undamped-modal coordinates.

    q = Phi eta with K_sym Phi = M Phi W^2, Phi^T M Phi = I (K_sym the symmetric part of K;
    symmetric eigh, robust for singular K), then the first-order form of
    eta'' + C^ eta' + K^ eta = 0 (C^ = Phi^T C Phi, K^ = Phi^T K Phi = W^2 for symmetric K) in
    y = {eta'; D eta}, D = |W|: T = [[-C^, -K^ D^-1], [D, 0]].  For symmetric K, T is a
    skew-symmetric matrix plus the (small) damping, so its eigenvectors are well conditioned
    even when the frequencies spread over decades; this is the standard form with M^-1, never
    the singular-K pencil.  Undamped rigid modes are projected out first (M-orthogonal
    complement of N); damped ones keep D = s on their rows.  Left vectors come from LAPACK's
    own left eigenvectors of T whenever the pencil is not symmetric.
    """
    from scipy.linalg import eig

    if symmetric is None:
        symmetric = mats.c_symmetric and symmetric_k
    M = mats.M.toarray()
    C = mats.C.toarray()
    K = mats.K.toarray()
    if kind == "undamped":
        Q = _complement(mats, N)
        M, C, K = Q.T @ M @ Q, Q.T @ C @ Q, Q.T @ K @ Q
    else:
        Q = None
    with dense_lapack_blas(M.shape[0]):  # the threading policy's one multi-threaded case
        w2, Phi = _modal_basis(M, K, symmetric_k)
    n = w2.size
    w = np.sqrt(np.abs(w2))
    D = np.where(w > rigid_tol * s, w, s)
    Ch = Phi.T @ C @ Phi
    T = np.zeros((2 * n, 2 * n))
    T[:n, :n] = -Ch
    T[:n, n:] = np.diag(-(w2 / D)) if symmetric_k else -(Phi.T @ K @ Phi) / D[None, :]
    T[n:, :n] = np.diag(D)
    with dense_lapack_blas(2 * n):
        if symmetric:
            lam, vr = eig(T, overwrite_a=True, check_finite=False)
            vl = None
        else:
            lam, vl, vr = eig(T, left=True, overwrite_a=True, check_finite=False)
    V = None
    if vl is not None:
        # conj(vl) = z with z^T T = lambda z^T; its top half is the modal left vector v^
        V = Phi @ vl[:n].conj()
    U = Phi @ (vr[n:] / D[:, None])
    lam, U, V = _split(lam, U, V, _zero_cut(kind, rigid_tol, s),
                       complete_pairs=True)  # real LAPACK
    if Q is not None:
        U = Q @ U
        V = Q @ V if V is not None else None
    return lam, U, V


# ----------------------------------------------------------------------------------------------
# sparse path


#: State dimension up to which the shift-invert operator is formed as a dense matrix: on the
#: paper's model (340 states) ARPACK's steps take 18 instead of 45 us each, which outweighs the
#: 2n solves that form it; the dense product costs (2n)^2 and loses to the sparse one above.
_DENSE_OPERATOR_MAX = 600


def _shift_invert_operator(mats: Matrices, N, kind, sg, s, lu, transpose: bool):
    """(S - sigma I)^-1 as a LinearOperator, or its transpose (the left problem: the same
    quadratic pencil with C^T, K^T, solved with the same LU by ``trans='T'``)."""
    import scipy.sparse as sparse

    M, n = mats.M, mats.n
    C = mats.C.T if transpose else mats.C
    trans = "T" if transpose else "N"
    deflate = kind == "undamped"
    MN = np.asarray(M @ N) if deflate else None

    def project(x):  # I - N N^T M: also right for left vectors, since v^T M N = 0 for them
        return x - N @ (MN.T @ x) if deflate else x

    # Balance the state as {q'/ws; q}: unscaled, the velocity half is |lambda| times larger than
    # the displacement half and ARPACK's vectors come out with backward errors ~1e-10, not 1e-15.
    ws = max(100.0 * s, abs(sg))

    dtype = complex if np.iscomplexobj(sg) else float
    v0 = np.ones(2 * n, dtype=dtype)
    v0[n:] = project(np.linspace(1.0, 2.0, n))
    v0[:n] = project(np.linspace(2.0, 1.0, n))
    if 2 * n <= _DENSE_OPERATOR_MAX:
        # the operator as one dense matrix (2n solves with the LU at once): each of ARPACK's
        # ~100 steps is then one matrix-vector product instead of ten small calls
        T = _dense_operator(M, C, lu, trans, N if deflate else None, MN, sg, ws, dtype)
        return _bare_operator(T.dot, n, dtype), v0
    # -[M, C + sigma M] as one matrix: one sparse product per ARPACK step instead of two
    rhs = (-sparse.hstack([M, C + sg * M], format="csr")).tocsr()

    def apply(b):
        b1, b2 = project(b[:n]) * ws, project(b[n:])
        x2 = project(lu.solve(np.asarray(rhs @ np.concatenate([b1, b2])), trans=trans))
        return np.concatenate([(b2 + sg * x2) / ws, x2])

    return _bare_operator(lambda b: apply(np.asarray(b).reshape(-1)), n, dtype), v0


def _bare_operator(matvec, n: int, dtype):
    """A LinearOperator whose ``matvec`` is ``matvec`` itself: ARPACK calls it once per step
    with a vector of the right shape, so LinearOperator's checks and reshapes (a third of a
    dense step at the paper's size) are skipped."""
    from scipy.sparse.linalg import LinearOperator

    op = LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=dtype)
    op.matvec = matvec
    return op


def _dense_operator(M, C, lu, trans, N, MN, sg, ws, dtype):
    """The matrix of ``apply`` in :func:`_shift_invert_operator`, formed by blocks.

    With the projector P = I - N (M N)^T (identity without deflation) and Cs = C + sigma M:
    X2 = P L^-1 [-ws M P, -Cs P] (one solve with 2n right-hand sides; M P = M - MN MN^T) and
    the operator is [[(sigma X2 + [0, P]) / ws], [X2]]: the same map, column for column.
    """
    n = M.shape[0]
    F = np.empty((n, 2 * n), dtype=dtype, order="F")  # SuperLU solves Fortran-ordered blocks
    Md = M.toarray()
    F[:, :n] = (-ws) * Md
    F[:, n:] = -(C.toarray() + sg * Md)
    if N is not None:  # F P, column block by column block
        F[:, :n] += (ws * MN) @ MN.T
        F[:, n:] -= (F[:, n:] @ N) @ MN.T
    T = np.empty((2 * n, 2 * n), dtype=dtype, order="F")
    X2 = T[n:]
    X2[...] = lu.solve(F, trans=trans)
    if N is not None:
        X2 -= N @ (MN.T @ X2)
    np.multiply(X2, sg / ws, out=T[:n])
    idx = np.arange(n)
    T[idx, n + idx] += 1.0 / ws
    if N is not None:
        T[:n, n:] -= (N / ws) @ MN.T
    return T


#: ARPACK's relative tolerance on the Ritz values of the shift-invert operator.  1e-13 instead
#: of machine precision saves a restart (the paper's 31-mode FRF: 31 -> 25 ms) and leaves the
#: eigen residuals at ~3e-16 (their threshold is 1e-8); the Ritz vectors converge well past
#: ARPACK's estimate.
_ARPACK_TOL = 1e-13


def _ncv(k: int, n: int) -> int:
    """ARPACK's subspace size for k eigenvalues of the 2n-state operator."""
    return min(2 * n, max(2 * k + 1, 20))


def _k_margin(k_wanted: int) -> int:
    """Eigenvalues asked of ARPACK beyond the 2 k_wanted of the wanted pairs: 2, so that a pair
    cut at k still has its last wanted member (:func:`_lone_lower`), and k_wanted / 8 for
    overdamped modes among the lowest and for modes just above the last one kept (ARPACK's
    search disc around the shift must reach past it: the paper's 32nd mode is 317 rad/s above
    its 31st, within the 376 rad/s shift, so 2 alone doubles the count).  The former
    k_wanted / 4 cost the paper's 31-mode FRF a quarter of its time."""
    return 2 + k_wanted // 8


def _arpack(op, v0, k: int, n: int):
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigs

    try:
        return eigs(op, k=k, ncv=_ncv(k, n), which="LM", tol=_ARPACK_TOL, v0=v0,
                    maxiter=50 * 2 * n)
    except (ArpackNoConvergence, ArpackError):
        return None


def sparse_modes(mats: Matrices, N, kind, sigma, k_wanted, rigid_tol, s, target=None):
    """The k_wanted lowest oscillatory modes (smallest |lambda|; with ``target``, those nearest
    it) by ARPACK on (S - sigma I)^-1, which finds the ones nearest sigma: its count grows until
    the disc around sigma it searched holds every |lambda| up to the last mode kept.

    (S - sigma I) x = b reduces to one n x n solve with P(sigma) = K + sigma C + sigma^2 M:
    P x2 = -M b1 - (C + sigma M) b2, x1 = b2 + sigma x2.  A real sigma keeps ARPACK in real
    arithmetic.  Undamped rigid modes are deflated by the M-orthogonal projector I - N N^T M.
    Returns (lam, U, lu, k) or None when ARPACK cannot deliver (caller falls back to dense);
    k is the ARPACK count that delivered, reused for the left vectors.
    """
    n = mats.n
    complex_shift = np.iscomplexobj(sigma) and sigma.imag != 0
    sg = sigma if complex_shift else float(np.real(sigma))
    lu = _splu(shifted_pencil(mats, sg))
    op, v0 = _shift_invert_operator(mats, N, kind, sg, s, lu, transpose=False)
    extra = N.shape[1] if kind == "damped" else 0
    per_mode = 1 if complex_shift else 2
    k = per_mode * k_wanted + extra + _k_margin(k_wanted)
    while True:
        if k >= 2 * n - 1:
            return None
        found = _arpack(op, v0, k, n)
        if found is None:
            return None
        mu, X = found
        ok = np.abs(mu) > 0
        lam = sg + 1.0 / mu[ok]
        radius = 1.0 / np.abs(mu[ok]).min()  # ARPACK found every lambda with |lambda - sg| < it
        lam, U, _ = _split(lam, X[n:, ok], None, _zero_cut(kind, rigid_tol, s))
        if target is not None:
            lam, U = _nearest(lam, U, target)
        osc = np.flatnonzero(lam.imag > 0)
        if osc.size >= k_wanted:
            last = osc[k_wanted - 1]
            if target is not None or _all_below_found(lam[last], sg, radius):
                return lam[: last + 1], U[:, : last + 1], lu, k
        k = 2 * k


def _all_below_found(lam_last, sg, radius: float) -> bool:
    """Whether every eigenvalue with |lambda| <= |lam_last| is among ARPACK's, i.e. in the disc
    |lambda - sg| < radius that it searched: |lambda - sg| <= |lambda| + |sg| (with a margin of
    1e-8 relative for the rounding of the values)."""
    return bool((abs(lam_last) + abs(sg)) * (1.0 + 1e-8) < radius)


def _nearest(lam, U, target):
    order = np.argsort(np.abs(np.abs(lam) - target), kind="stable")
    return lam[order], U[:, order]


def sparse_left_vectors(mats: Matrices, N, kind, sigma, s, lu, k, lam, rigid_tol):
    """Left vectors of the modes ``lam`` as an eigenproblem of their own: ARPACK on the
    transposed shift-invert operator (same LU, ``trans='T'``), with the k of the right run, and
    each right eigenvalue matched to the nearest unused left one.  None when some right
    eigenvalue has no left partner within 1e-6 relative (the caller refines)."""
    n = mats.n
    complex_shift = np.iscomplexobj(sigma) and sigma.imag != 0
    sg = sigma if complex_shift else float(np.real(sigma))
    op, v0 = _shift_invert_operator(mats, N, kind, sg, s, lu, transpose=True)
    found = _arpack(op, v0, min(k + 2, 2 * n - 2), n)
    if found is None:
        return None
    mu, X = found
    ok = np.abs(mu) > 0
    lam_l, V_l, _ = _split(sg + 1.0 / mu[ok], X[n:, ok], None, _zero_cut(kind, rigid_tol, s))
    dist = np.abs(lam[:, None] - lam_l[None, :]) / np.abs(lam)[:, None]
    V = np.empty((n, lam.size), dtype=complex)
    used = np.zeros(lam_l.size, dtype=bool)
    done = np.zeros(lam.size, dtype=bool)
    for flat in np.argsort(dist, axis=None, kind="stable"):
        i, j = divmod(int(flat), lam_l.size)
        if dist[i, j] > 1e-6:
            return None
        if used[j] or done[i]:
            continue
        V[:, i], used[j], done[i] = V_l[:, j], True, True
        if done.all():
            return V
    return None


# ----------------------------------------------------------------------------------------------
# driver


def solve(mats: Matrices, n_modes, method: str = "auto", *, shift=None, target_hz=None,
          rigid_tol: float = 1e-3, rigid: np.ndarray | None = None,
          warm: Spectrum | None = None) -> Spectrum:
    """Rigid-body modes, then the lowest ``n_modes`` oscillatory modes (or all, ``n_modes=None``).

    "lowest" means smallest |lambda| (undamped natural frequency) for both paths; the sparse
    path, which finds the modes nearest its shift -s, widens its search until that is certain.

    The result is checked against the thresholds of :mod:`._accuracy` (eigen residual,
    biorthonormality, eigenvalue error bound).  A sparse result that fails has its modes
    above 1/POLISH_MARGIN of a threshold polished (:func:`_polished_spectrum`), then is
    recomputed by the dense path (n <= _DENSE_REFINE_MAX); a result that still fails raises
    :class:`AccuracyError` naming the likely cause.

    ``rigid``: an M-orthonormal basis of null(K) known already (e.g. from the previous case
    of a sweep whose K has the same null space); the rigid-body search is then skipped.
    ``warm``: the spectrum of the previous case of a sweep; on the sparse path each of its
    modes is refined at the new matrices (:mod:`._eigen_warm`), and the cold ARPACK runs are
    made only when that fails, its result fails the accuracy checks, or every _COLD_EVERY
    cases.
        """
    s = default_shift(mats) if shift is None else float(shift)
    if not (np.isfinite(s) and s > 0):
        raise AnalysisError(f"shift={shift!r}: must be a positive finite number in rad/s")
    if method not in ("auto", "dense", "sparse"):
        raise AnalysisError(f"method={method!r}: use 'auto', 'dense' or 'sparse'")
    N = rigid_body_modes(mats, s, rigid_tol) if rigid is None else rigid
    kind, cinv = _classified(mats, N)
    n_flex = mats.n - (N.shape[1] if kind == "undamped" else 0)
    if n_modes is not None and n_modes > n_flex:
        raise TooFewModesError(
            f"n_modes={n_modes}: only {n_flex} flexible modes exist "
            f"({mats.n} free dofs, {N.shape[1]} rigid-body)", n_modes=n_modes, available=n_flex
        )
    if method == "auto":
        small = mats.n <= 60 or n_modes is None or 3 * n_modes >= n_flex
        method = "dense" if small else "sparse"
    if method == "sparse" and n_modes is None:
        raise AnalysisError("n_modes='all' needs method='dense' (ARPACK cannot return every mode)")
    symmetric_k = k_symmetric(mats)
    problem = _Problem(mats, N, kind, s, rigid_tol, n_modes, target_hz, symmetric_k,
                       mats.c_symmetric and symmetric_k)
    tried = []
    if method == "sparse":
        if warm is not None and target_hz is None:
            warmed = _warm_spectrum(problem, warm)
            if warmed is not None and warmed[0][-1].failure() is not None:
                warmed = _polished_spectrum(problem, warmed[0])[0], warmed[1]
            if warmed is not None and warmed[0][-1].failure() is None:
                return _spectrum(problem, warmed[0], cinv, "sparse",
                                 warm=(warm.warm_cases + 1, warmed[1]))
        found = _sparse_spectrum(problem)
        tried.append("the sparse solve")
        if found is not None and found[-1].failure() is not None:
            found, polished = _polished_spectrum(problem, found)
            tried.extend(polished)
        if found is not None and found[-1].failure() is None:
            return _spectrum(problem, found, cinv, "sparse")
        if mats.n > _DENSE_REFINE_MAX:
            raise refuse(mats, found[-1].failure() if found else "ARPACK did not converge",
                         " and ".join(tried))
    found = _dense_spectrum(problem)
    tried.append("the dense solve")
    failure = found[-1].failure()
    if failure is not None:
        raise refuse(mats, failure, " and ".join(tried))
    return _spectrum(problem, found, cinv, "dense")


@dataclass(frozen=True)
class _Problem:
    mats: Matrices
    N: np.ndarray
    kind: str
    s: float
    rigid_tol: float
    n_modes: int | None
    target_hz: float | None
    symmetric_k: bool
    symmetric: bool  # the pencil (C and K symmetric): left vectors = right vectors


def _finish(p: _Problem, lam, U, V):
    """Biorthonormalise and measure: (lam, U, V, Accuracy)."""
    if lam.size == 0:
        return lam, U, V, Accuracy(0.0, 0.0, (0.0, 0.0))
    with np.errstate(all="ignore"):  # overflowing models are refused by the figures, silently
        eta, bound = mode_accuracy(p.mats, lam, U, V, same_vectors=p.symmetric)
        U, V = biorthonormalise(p.mats, lam, U.astype(complex), V.astype(complex), p.symmetric,
                                tol=np.where(np.isfinite(bound), bound, 0.0))
        res = biorthonormality_residuals(p.mats, lam, U, V)
    res = tuple(float(x) if np.isfinite(x) else np.inf for x in res)
    acc = Accuracy(eigen_residual=float(eta.max()), error_bound=float(bound.max()),
                   biorthonormality=res)
    return lam, U, V, acc


def _sparse_spectrum(p: _Problem):
    """(lam, U, V, lu, sigma, complete, accuracy) of the sparse path, or None."""
    sigma = -p.s
    target = None
    if p.target_hz is not None:
        target = 2 * np.pi * float(p.target_hz)
        sigma = complex(-p.s, target)
    result = sparse_modes(p.mats, p.N, p.kind, sigma, p.n_modes, p.rigid_tol, p.s, target)
    if result is None:
        return None
    lam, U, lu, k = result
    if p.symmetric:
        V = U
    else:
        V = sparse_left_vectors(p.mats, p.N, p.kind, sigma, p.s, lu, k, lam, p.rigid_tol)
        if V is None:
            return None
    lam, U, V, acc = _finish(p, lam, U, V)
    return lam, U, V, lu, sigma, False, acc


def _warm_spectrum(p: _Problem, warm: Spectrum):
    """The sparse path's (lam, U, V, lu, sigma, complete, accuracy) from the modes of
    ``warm``, each refined at the new matrices (see :mod:`._eigen_warm`), or None."""
    from ._eigen_warm import _COLD_EVERY, refine_spectrum

    mats = p.mats
    if warm.method != "sparse" or warm.U.shape[0] != mats.n or warm.warm_cases >= _COLD_EVERY \
            or int(np.sum(warm.lam.imag > 0)) != p.n_modes or warm.rigid_kind != p.kind:
        return None
    found = refine_spectrum(mats, warm.lam, warm.U, warm.V, p.symmetric, warm.refine_state,
                            speed0=warm.speed)
    if found is None:
        return None
    lam, U, V, state = found
    order = np.argsort(np.abs(lam), kind="stable")  # the cold path's order (_split)
    state = state.reordered(order)
    lam, U, V, acc = _finish(p, lam[order], U[:, order], V[:, order])
    return (lam, U, V, None, -p.s, False, acc), state


def _polished_spectrum(p: _Problem, found):
    """(found, what was tried): a sparse result that failed its checks with its modes whose
    error bound or backward error is over 1/POLISH_MARGIN of its threshold refined at their
    own eigenvalues (:func:`._eigen_warm.polish_modes`), when that converges; else ``found``
    unchanged.  The modes keep their order (each moves by less than a third of the distance to
    its neighbours, :func:`._eigen_warm._moved_too_far`)."""
    from ._accuracy import MAX_EIGEN_RESIDUAL, MAX_ERROR_BOUND, POLISH_MARGIN
    from ._eigen_warm import polish_modes

    lam, U, V, lu, sigma, complete, _ = found
    with np.errstate(all="ignore"):
        eta, bound = mode_accuracy(p.mats, lam, U, V, same_vectors=p.symmetric)
    bad = np.flatnonzero(~((bound <= MAX_ERROR_BOUND / POLISH_MARGIN)
                           & (eta <= MAX_EIGEN_RESIDUAL / POLISH_MARGIN)))
    if bad.size == 0 or not np.all(np.isfinite(lam)):
        return found, []
    tried = [f"refining {bad.size} of its modes by residual inverse iteration"]
    polished = polish_modes(p.mats, lam, U, V, p.symmetric, bad)
    if polished is None:
        return found, tried
    lam, U, V, acc = _finish(p, *polished)
    return (lam, U, V, lu, sigma, complete, acc), tried


def _dense_spectrum(p: _Problem):
    """(lam, U, V, None, sigma, complete, accuracy) of the dense path."""
    lam, U, V = dense_modes(p.mats, p.N, p.kind, p.s, p.rigid_tol, p.symmetric_k, p.symmetric)
    complete = True
    if p.target_hz is not None:
        order = np.argsort(np.abs(np.abs(lam) - 2 * np.pi * float(p.target_hz)), kind="stable")
        lam, U = lam[order], U[:, order]
        V = V[:, order] if V is not None else None
    if p.n_modes is not None:
        osc = np.flatnonzero(lam.imag > 0)
        if osc.size < p.n_modes:
            raise AnalysisError(
                f"n_modes={p.n_modes}: only {osc.size} oscillatory modes exist "
                f"({int(np.sum(lam.imag == 0))} overdamped)"
            )
        last = osc[p.n_modes - 1]
        complete = last + 1 == lam.size
        lam, U = lam[: last + 1], U[:, : last + 1]
        V = V[:, : last + 1] if V is not None else None
    if V is None:
        V = U
    lam, U, V, acc = _finish(p, lam, U, V)
    return lam, U, V, None, -p.s, complete, acc


def _spectrum(p: _Problem, found, cinv, method: str, warm=(0, None)) -> Spectrum:
    lam, U, V, lu, sigma, complete, acc = found
    return Spectrum(lam=lam, U=U, V=V, rigid=p.N, rigid_kind=p.kind, rigid_cinv=cinv,
                    shift=sigma, method=method, complete=complete,
                    residuals=acc.biorthonormality, lu=lu, accuracy=acc,
                    warm_cases=warm[0], refine_state=warm[1],
                    speed=float(getattr(p.mats, "speed", 0.0)))
