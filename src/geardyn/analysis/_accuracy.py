"""Accuracy of computed eigenpairs: backward errors, condition numbers, thresholds, causes.

For an eigenpair (lambda, u) of P(lambda) = lambda^2 M + lambda C + K with left vector v
(v^T P(lambda) = 0) the figures are (Tisseur 2000, "Backward error and condition of polynomial
eigenvalue problems"):

* backward error  eta_r = ||P(lambda_r) u_r||_2 / ((|lambda_r|^2 ||M||_F + |lambda_r| ||C||_F
  + ||K||_F) ||u_r||_2), and the same for v_r with P^T; ``eigen_residual`` is the largest of them
  over the computed modes (rigid-body shapes excluded: they are checked by their own test);
* condition   kappa_r = |v_r|^T (|lambda_r|^2 |M| + |lambda_r| |C| + |K|) |u_r|
  / (|lambda_r| |v_r^T (2 lambda_r M + C) u_r|), the componentwise condition number (relative
  perturbations of each entry of M, C, K: the model of their rounding, and far less pessimistic
  than the normwise one when stiffness spans many decades, e.g. 1e3 N/m bearings under 1e12 N/m
  shaft elements);
* error bound  max_r of a first-order bound of the relative error |d lambda_r| / |lambda_r|
  that also counts the rounding of M, C, K themselves (DATA_EPS): the larger of
  kappa_r * max(eta~_r, DATA_EPS), with the local backward error
  eta~_r = ||P(lambda_r) u_r|| / ||(|lambda_r|^2 |M| + |lambda_r| |C| + |K|) |u_r|||, and
  (max(|v_r|^T |P(lambda_r) u_r|, |P(lambda_r)^T v_r|^T |u_r|) + DATA_EPS |v_r|^T (...) |u_r|)
  / (|lambda_r| |v_r^T (2 lambda_r M + C) u_r|), the residual weighted by the other vector.
  The first alone assumes the residual spread over the DOFs like the terms acting on u; where
  it sits in DOFs of small stiffness that the mode moves (the slow property suite's 1-element
  shaft under a 2 kg, 1 kg m^2 disk: a tilting pair at 55 rad/s, equal in exact arithmetic),
  the second is the one that holds (2.9e-7, the measured error, where the first said 5.4e-9).

Frobenius norms are used for the matrices in eta (cheap for sparse, >= the 2-norm), so eta is
slightly smaller than with 2-norms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._derived import derived_matrices, frobenius_norms, magnitudes
from .errors import AccuracyError

#: Largest accepted eigen backward error (LAPACK and ARPACK give 1e-17..1e-14 on
#: well-scaled models, up to ~1e-8 with masses over 10 decades, e.g. a 1.6e-6 kg shaft under
#: a 10 kg disk, whose eigenvalues still match closed forms to 1e-6).
MAX_EIGEN_RESIDUAL = 1e-8
#: Largest accepted biorthonormality residual max|Phi^T A Psi - I| (and the B one).
MAX_BIORTHONORMALITY = 1e-6
#: Largest accepted first-order relative error bound of an eigenvalue.
MAX_ERROR_BOUND = 1e-6
#: A result that fails the checks has its modes above 1 / this of a threshold refined (the
#: margin keeps the result clear of the threshold, so that the neighbouring cases of a sweep
#: pass too); a warm-started mode is refined until it is below it.
POLISH_MARGIN = 100.0
#: Relative rounding assumed in the assembled matrices (a few units of double precision).
DATA_EPS = 4.0 * np.finfo(float).eps


@dataclass(frozen=True)
class Accuracy:
    """Accuracy figures of a computed spectrum (see the module docstring for definitions)."""

    eigen_residual: float  # max backward error over right and left vectors
    error_bound: float  # max estimated relative eigenvalue error
    biorthonormality: tuple[float, float]  # (max|Phi^T A Psi - I|, max|Phi^T B Psi - L|/max|l|)

    def failure(self) -> str | None:
        """Which test fails, in words, or None when every figure is within its threshold."""
        ra, rb = self.biorthonormality
        if not self.eigen_residual <= MAX_EIGEN_RESIDUAL:
            return (f"eigen residual {self.eigen_residual:.1e} above {MAX_EIGEN_RESIDUAL:.0e}")
        if not max(ra, rb) <= MAX_BIORTHONORMALITY:
            return (f"biorthonormality residual {max(ra, rb):.1e} above "
                    f"{MAX_BIORTHONORMALITY:.0e}")
        if not self.error_bound <= MAX_ERROR_BOUND:
            return (f"estimated relative eigenvalue error {self.error_bound:.1e} above "
                    f"{MAX_ERROR_BOUND:.0e} (ill-conditioned)")
        return None


def matrix_norms(mats) -> tuple[float, float, float]:
    """Frobenius norms of M, C, K (once per model: :mod:`._derived`)."""
    return frobenius_norms(mats)


def stacked_matrices(mats, transpose: bool):
    """[M; C; K] and [|M|; |C|; |K|] (with C^T, K^T for the left vectors) as single sparse
    matrices, so that each block of vectors meets one sparse product, not three."""
    import scipy.sparse as sp

    def build():
        aM, aC, aK = magnitudes(mats)
        if transpose:
            C, K, aC, aK = mats.C.T, mats.K.T, aC.T, aK.T
        else:
            C, K = mats.C, mats.K
        return (sp.vstack([mats.M, C, K], format="csr"),
                sp.vstack([aM, aC, aK], format="csr"))

    return derived_matrices(mats, f"stacked_{transpose}", build)


def _residual_terms(mats, lam, X, transpose: bool):
    """(P(lam) x, (|lam|^2 |M| + |lam| |C| + |K|) |x|, M x, C x) per column x: the residual and
    the scale of the terms acting on x (a mode of a slender part next to stiff ones meets only
    its own part's stiffness)."""
    n = X.shape[0]
    plain, absolute = stacked_matrices(mats, transpose)
    Y = np.asarray(plain @ X)
    Z = np.asarray(absolute @ np.abs(X))
    MX, CX = Y[:n], Y[n:2 * n]
    al = np.abs(lam)[None, :]
    R = (lam ** 2)[None, :] * MX + lam[None, :] * CX + Y[2 * n:]
    S = al ** 2 * Z[:n] + al * Z[n:2 * n] + Z[2 * n:]
    return R, S, MX, CX


def mode_accuracy(mats, lam, U, V, same_vectors: bool) -> tuple[np.ndarray, np.ndarray]:
    """Per mode: backward error eta_r (worst of right and left) and relative error bound (see
    the module docstring).  Both are independent of the vectors' scaling.  Non-finite values
    (overflowing models) become inf."""
    nm, nc, nk = matrix_norms(mats)
    absl = np.abs(lam)
    with np.errstate(all="ignore"):
        scale = absl ** 2 * nm + absl * nc + nk
        R, S, MU, CU = _residual_terms(mats, lam, U, False)
        r, local = np.linalg.norm(R, axis=0), np.linalg.norm(S, axis=0)
        eta = r / (scale * np.linalg.norm(U, axis=0))
        eta_local = r / local
        weighted = np.sum(np.abs(V) * np.abs(R), axis=0)  # |v|^T |P u|
        if not same_vectors:
            Rv, Sv, _, _ = _residual_terms(mats, lam, V, True)
            r = np.linalg.norm(Rv, axis=0)
            eta = np.maximum(eta, r / (scale * np.linalg.norm(V, axis=0)))
            eta_local = np.maximum(eta_local, r / np.linalg.norm(Sv, axis=0))
            weighted = np.maximum(weighted, np.sum(np.abs(U) * np.abs(Rv), axis=0))
        deriv = np.abs(np.sum(V * (2 * lam[None, :] * MU + CU), axis=0))
        energy = np.sum(np.abs(V) * S, axis=0)  # |v|^T (|l|^2 |M| + |l| |C| + |K|) |u|
        bound = np.maximum(energy * np.maximum(eta_local, DATA_EPS),
                           weighted + DATA_EPS * energy) / (absl * deriv)
    eta = np.where(np.isfinite(eta), eta, np.inf)
    bound = np.where(np.isfinite(bound), bound, np.inf)
    return eta, bound


def eigen_accuracy(mats, lam, U, V, same_vectors: bool) -> tuple[float, float]:
    """(max backward error, max relative error bound) over the pairs (lam, U, V)."""
    if lam.size == 0:
        return 0.0, 0.0
    eta, bound = mode_accuracy(mats, lam, U, V, same_vectors)
    return float(eta.max()), float(bound.max())


# ----------------------------------------------------------------------------------------------
# likely cause, in model terms


def _label(mats, i: int) -> str:
    try:
        shaft, node, dof = mats.dof_map.labels[i]
    except (AttributeError, IndexError, TypeError, ValueError):
        return f"dof {i}"
    return f"{shaft} node {node} {dof}"


def _bearing_at(mats, i: int, field_prefix: str) -> str | None:
    """'bearings[j] (c_yy = ...)' for the bearing acting on dof i with the largest such term."""
    system = getattr(mats, "system", None)
    try:
        shaft, node, dof = mats.dof_map.labels[i]
    except (AttributeError, IndexError, TypeError, ValueError):
        return None
    fields = {"y": ("yy", "yz", "zy"), "z": ("zz", "zy", "yz"), "x": ("xx",),
              "rx": ("torsion",), "ry": ("tilt",), "rz": ("tilt",)}.get(dof, ())
    best = None
    for j, b in enumerate(getattr(system, "bearings", ()) or ()):
        if getattr(b, "shaft", None) != shaft or getattr(b, "node", None) != node:
            continue
        for f in fields:
            value = abs(float(getattr(b, f"{field_prefix}_{f}", 0.0)))
            if best is None or value > best[0]:
                best = (value, f"bearings[{j}] ({field_prefix}_{f} = {value:.3g})")
    return best[1] if best else None


def _number_leaves(node, path=""):
    """(dotted path, number) of every number of a model-file document."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _number_leaves(value, f"{path}.{key}" if path else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _number_leaves(value, f"{path}.{i}")
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, float(node)


def implausible_values(system) -> list[str]:
    """The values of ``system`` outside what machines have (:data:`geardyn.limits.PLAUSIBLE`),
    each as ``"path = value: reason"`` with its model-file path (a 30 m shaft diameter, a
    unit slip in Python, is legal there but makes the matrices span too many decades)."""
    if system is None or not hasattr(system, "shafts"):
        return []
    from geardyn.io.writer import to_document
    from geardyn.limits import plausibility

    try:
        document = to_document(system)
    except Exception:  # pragma: no cover - a model the writer cannot express: no hint
        return []
    found = []
    for path, value in _number_leaves(document):
        verdict = plausibility(path, value)
        if verdict is not None:
            found.append(f"{path} = {value:g}: {verdict[1].split('; ')[0]}")
    return found


#: Element length / outer diameter below which a refusal names the shaft's mesh as the likely
#: cause.  So short a Timoshenko element carries a bending mode's motion through shear terms
#: (~ kappa G A / l) that are ~(d / l)^2 larger than the energy they store and cancel in
#: rounding; the error bound of a shaft's slow modes grows about as (d / l)^3.5 (the paper's
#: model with the driving shaft cut into 100 ... 1600 elements, its bearing and gear left at
#: nodes 16 and 8: 2.3e-9 at l/d = 0.069, 2.8e-7 at 0.017, 3.2e-6 at 0.0086, 5.0e-5 at 0.0043).
SHORT_ELEMENT_RATIO = 0.02
#: The element length / diameter the advice asks for (bound ~1e-9 in the case above).
ADVISED_ELEMENT_RATIO = 0.1


def short_elements(system) -> str | None:
    """The shaft section whose elements are shortest relative to its outer diameter, in model
    terms with the fix, when that ratio is below :data:`SHORT_ELEMENT_RATIO`; else None."""
    worst = None
    for i, shaft in enumerate(getattr(system, "shafts", ()) or ()):
        for j, sec in enumerate(shaft.sections):
            ratio = sec.length / sec.n_elements / sec.outer_diameter
            if ratio < SHORT_ELEMENT_RATIO and (worst is None or ratio < worst[0]):
                worst = (ratio, i, j, shaft.name, sec)
    if worst is None:
        return None
    ratio, i, j, name, sec = worst
    most = max(1, int(sec.length / (ADVISED_ELEMENT_RATIO * sec.outer_diameter)))
    return (f"shafts.{i}.sections.{j}.n_elements = {sec.n_elements} (shaft {name!r}): elements "
            f"{1e3 * sec.length / sec.n_elements:.3g} mm long, {ratio:.2g} x the "
            f"{1e3 * sec.outer_diameter:.3g} mm diameter, far below what a Timoshenko element "
            f"needs for good conditioning (its shear terms, ~(d/l)^2 larger than the bending "
            f"energy they carry, cancel in rounding); use fewer elements (at most {most} on "
            f"that section: length >= {ADVISED_ELEMENT_RATIO:g} x diameter)")


def likely_cause(mats) -> str:
    """The model values no machine has (if any), then shaft elements too short for their
    diameter (if any), then the DOF whose damping, stiffness or mass is most out of scale,
    named in model terms."""
    system = getattr(mats, "system", None)
    odd = implausible_values(system)
    numeric = _numeric_cause(mats)
    mesh = short_elements(system)
    if mesh is not None:
        numeric = mesh if numeric == _NO_SINGLE_CAUSE else f"{mesh}; and {numeric}"
    if odd:
        return (f"{'; '.join(odd[:3])}{' ...' if len(odd) > 3 else ''} (a unit slip? the API "
                f"takes SI units); and {numeric}")
    return numeric


_NO_SINGLE_CAUSE = ("no single out-of-scale element found; the spectrum is ill-conditioned as "
                    "a whole")


def _numeric_cause(mats) -> str:
    """The DOF whose damping, stiffness or mass is most out of scale, named in model terms."""
    k = np.abs(mats.K.diagonal())
    m = np.abs(mats.M.diagonal())
    c = np.abs(mats.C.diagonal())
    with np.errstate(divide="ignore", invalid="ignore"):
        wk = np.sqrt(k / m)  # rad/s, per-DOF stiffness frequency
        zeta = c / (2.0 * np.sqrt(np.maximum(k, 0.0) * m))
    zeta = np.where(np.isfinite(zeta), zeta, 0.0)
    good = np.isfinite(wk) & (wk > 0)
    spread = wk[good].max() / wk[good].min() if np.any(good) else 1.0
    mass_spread = m.max() / m[m > 0].min() if np.any(m > 0) else 1.0
    if zeta.max() > 1e3:
        i = int(np.argmax(zeta))
        where = _bearing_at(mats, i, "c") or f"damping at {_label(mats, i)}"
        return (f"{where} is {zeta[i]:.1e} times critical for that DOF: overdamped motions "
                f"at -c/m dwarf the vibration modes and make the eigenproblem ill-conditioned")
    if mass_spread > 1e10:
        i = int(np.argmax(m))
        return (f"the mass/inertia at {_label(mats, i)} ({m[i]:.3g}) is {mass_spread:.1e} times "
                f"the smallest one: the mass matrix is numerically singular")
    if spread > 1e5:
        i = int(np.argmin(np.where(good, wk, np.inf)))
        where = _bearing_at(mats, i, "k") or f"stiffness at {_label(mats, i)}"
        return (f"{where}: the DOF stiffness-to-mass frequencies span {spread:.1e} (a very soft "
                f"support or a very slender shaft next to very stiff parts)")
    return _NO_SINGLE_CAUSE


def refuse(mats, failure: str, tried: str) -> AccuracyError:
    """The typed error for a result geardyn cannot stand behind."""
    cause = likely_cause(mats)
    return AccuracyError(f"modal result refused: {failure} after {tried}; likely cause: "
                         f"{cause}; for responses use frf(..., method='direct') (CLI: geardyn "
                         f"frf --method direct)", failure=failure, cause=cause)
