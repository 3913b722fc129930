"""Frequency response functions by modal superposition (paper Eq. 25) or by a direct solve.

Receptance H(omega) = (K - omega^2 M + i omega C)^-1 restricted to the output rows and input
columns.  Modal form, over the 2N state-space modes (both members of each conjugate pair):

    H(omega) = sum_r u_r v_r^T / (i omega - lambda_r)  + rigid-body part  [+ residual]

* Rigid-body part: undamped rigid modes (Jordan block at lambda = 0) give -N N^T / omega^2;
  damped ones give N (N^T C N)^-1 N^T / (i omega).  At 0 Hz these entries are infinite
  (receptance, mobility) and are returned as complex infinity, never nan.
* Truncation: with fewer than all modes, the omitted modes are represented by the first terms
  of their Taylor series about the solver's small real shift sigma (sigma, not 0, because K is
  singular when rigid-body modes exist): R_0 = H(sigma) - sum_kept u v^T/(sigma - lambda) -
  rigid(sigma) is the classic residual flexibility, and R_1, R_2 (from derivatives of
  H(s) = (K + s C + s^2 M)^-1 at sigma, one extra solve each) add their damping and inertia
  (:func:`_residual`).  Exact at sigma; the error grows like (omega / omega_omitted)^4.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from geardyn.dofs import ROTATION_DOFS as _ROT
from geardyn.results import ResultMixin, XVar, rad_s_to_rpm, reference_speed

from . import _eigen
from . import _frf_choice, _frf_reduced
from ._frf_reduced import DEFAULT_RTOL, reduced_frf
from ._inputs import _is_real, as_dof_list, check_frequencies, dof_indices, system_matrices
from ._threads import small_problem_blas
from .errors import AnalysisError
from .modal import ModalResult, check_n_modes

__all__ = ["frf", "frf_from_modes", "FrfResult", "KINDS"]

KINDS = ("receptance", "mobility", "accelerance")
METHODS = ("auto", "modal", "reduced", "direct")
_CHUNK = 4096  # frequencies per block of the modal sum


def _unit(kind: str, out_dof: str, in_dof: str) -> str:
    num = "rad" if out_dof in _ROT else "m"
    den = "(N m)" if in_dof in _ROT else "N"
    tail = {"receptance": "", "mobility": "/s", "accelerance": "/s^2"}[kind]
    return f"{num}{tail}/{den}"


@dataclass(frozen=True, eq=False)
class FrfResult(ResultMixin):
    """Result of :func:`frf`.  Unpacks as ``frequencies_hz, H = result``.

    Attributes
    ----------
    H : complex (n_frequencies, n_outputs, n_inputs)
        H[k, o, i] = response of ``outputs[o]`` to a unit harmonic load at ``inputs[i]`` at
        ``frequencies_hz[k]``.  Units in ``units`` (receptance m/N, rad/N, m/(N m), rad/(N m);
        mobility adds /s, accelerance /s^2).
    frequencies_hz : (n_frequencies,)
        Frequencies [Hz].
    inputs, outputs : tuple of (shaft, node, dof)
        The load and response DOFs.
    kind : str
        "receptance", "mobility" or "accelerance".
    method : str
        The method used: "modal", "reduced" or "direct".
    units : tuple of str
        The unit of each (output, input) column, e.g. "m/N".
    n_modes : int or None
        Oscillatory modes kept in the modal sum (None for the direct solve).
    max_mode_frequency_hz : float or None
        Highest natural frequency kept.
    residual : bool
        Whether the residual flexibility of the omitted modes was added.
    complete : bool
        True when every mode was kept (modal result exact up to rounding) or method="direct".
    n_rigid_body : int or None
        Rigid-body modes of the system (None for the direct solve, which does not look).
    speed, speed_rpm : float
        Spin speed of the reference shaft [rad/s] and the same in rpm.
    eigen_residual, eigenvalue_error_bound, biorthonormality_residuals : float, float, tuple
        Accuracy of the modes summed (see :class:`geardyn.ModalResult`); None otherwise.
    error_estimate : float or None
        Estimated error: max over frequency of |H - H_exact| relative to the largest |H| of
        the pair, largest over the pairs.  "reduced": the difference between the last two
        reduced models or the deviation from full solves at check frequencies, whichever is
        larger.  Truncated "modal": the deviation from a full solve at the top of the band,
        where the omitted modes weigh most (inf when modes inside the band were omitted).
        None when every mode was kept (see the eigen accuracy fields) and for "direct"
        (exact up to rounding).
    expansion_frequencies_hz : tuple of float or None
        "reduced": the expansion points of the Krylov basis [Hz].
    basis_size : int or None
        "reduced": vectors in the projection basis.
    method_choice : str or None
        With method="auto": the method taken, the estimated cost of each and why any cheaper
        one was passed over (None when the method was named).
    """

    H: np.ndarray = field(repr=False)
    frequencies_hz: np.ndarray = field(repr=False)
    inputs: tuple
    outputs: tuple
    kind: str
    method: str
    units: tuple = field(repr=False)
    n_modes: int | None = None
    max_mode_frequency_hz: float | None = None
    residual: bool = False
    complete: bool = True
    n_rigid_body: int | None = 0  # None for method="direct" (not computed)
    speed: float = 0.0
    eigen_residual: float | None = None
    eigenvalue_error_bound: float | None = None
    biorthonormality_residuals: tuple | None = None
    error_estimate: float | None = None
    expansion_frequencies_hz: tuple | None = None
    basis_size: int | None = None
    method_choice: str | None = None

    def __post_init__(self):
        self.H.flags.writeable = False
        self.frequencies_hz.flags.writeable = False

    def __iter__(self):
        return iter((self.frequencies_hz, self.H))

    def __len__(self) -> int:
        return 2

    def pair(self, output, input) -> np.ndarray:  # noqa: A002 - mirrors the call's names
        """The 1-D FRF for one (output, input) DOF pair."""
        try:
            o = self.outputs.index(tuple(output))
            i = self.inputs.index(tuple(input))
        except ValueError:
            raise AnalysisError(f"pair({output!r}, {input!r}): not among this result's "
                                f"outputs {self.outputs} / inputs {self.inputs}") from None
        return self.H[:, o, i]

    def to_dict(self) -> dict:
        """{"frequency_hz": [...], "H[out<-in]": [[real, imag], ...] per pair, "units[out<-in]",
        plus "kind", "method", "method_choice", "error_estimate" and "speed_rpm"}: plain
        lists and numbers (JSON-ready; an infinite estimate is the string "inf")."""
        est = self.error_estimate
        d: dict = {"frequency_hz": self.frequencies_hz.tolist(), "kind": self.kind,
                   "method": self.method, "method_choice": self.method_choice,
                   "error_estimate": est if est is None or np.isfinite(est) else "inf",
                   "speed_rpm": self.speed_rpm}
        name = "/".join
        for o, out in enumerate(self.outputs):
            for i, inp in enumerate(self.inputs):
                key = f"H[{name(map(str, out))}<-{name(map(str, inp))}]"
                d[key] = np.stack([self.H[:, o, i].real, self.H[:, o, i].imag], 1).tolist()
                d[f"units[{name(map(str, out))}<-{name(map(str, inp))}]"] = self.units[o][i]
        return d


    # ------------------------------------------------ common result shape (geardyn.results)

    _PLOT = ("geardyn.plotting.frf", "plot_frf")
    _TABLE_INDEX = ("frequency_hz",)

    @property
    def speed_rpm(self) -> float:
        """``speed`` in rpm: the reference shaft's spin speed (``speed`` is in rad/s)."""
        return float(rad_s_to_rpm(self.speed))

    def _pair_names(self) -> list[tuple[int, int, str]]:
        name = "/".join
        return [(o, i, f"{name(map(str, out))}<-{name(map(str, inp))}")
                for o, out in enumerate(self.outputs) for i, inp in enumerate(self.inputs)]

    def _table(self) -> dict:
        """frequency_hz and one complex column per (output <- input) pair."""
        d: dict = {"frequency_hz": self.frequencies_hz}
        for o, i, pair in self._pair_names():
            d[f"H[{pair}]"] = self.H[:, o, i]
        return d

    def summary(self) -> str:
        """The computation and the largest finite |H| of every pair."""
        f = self.frequencies_hz
        how = (f"{self.method}, {self.n_modes} modes" if self.method == "modal"
               else self.method) + (" + residual" if self.residual else "")
        if self.method == "reduced":
            how += (f", {len(self.expansion_frequencies_hz)} expansion points, basis "
                    f"{self.basis_size}")
        if self.error_estimate is not None:
            how += f", estimated error {self.error_estimate:.1e}"
        lines = [f"{self.kind} FRF ({how}), {f.size} frequencies {f.min():g}..{f.max():g} Hz, "
                 f"speed {self.speed_rpm:g} rpm"]
        for o, i, pair in self._pair_names():
            h = np.abs(self.H[:, o, i])
            ok = np.isfinite(h)
            if not ok.any():
                lines.append(f"  {pair}: no finite value")
                continue
            k = np.flatnonzero(ok)[np.argmax(h[ok])]
            lines.append(f"  {pair}: max |H| {h[k]:.4e} {self.units[o][i]} at {f[k]:g} Hz")
        return "\n".join(lines)

    def _xarray_parts(self):
        units = {u for row in self.units for u in row}
        foi = ("frequency", "output", "input")
        data_vars = {
            "H": XVar(foi, self.H, units.pop() if len(units) == 1 else "see variable 'unit'",
                      f"{self.kind} (complex)"),
            "unit": XVar(("output", "input"), np.array(self.units, dtype=str), "",
                         "unit of H for each output/input pair"),
        }
        coords = {
            "frequency": XVar(("frequency",), self.frequencies_hz, "Hz", "frequency"),
            "output": XVar(("output",), np.array(["/".join(map(str, d)) for d in self.outputs]),
                           "", "output DOF shaft/node/dof"),
            "input": XVar(("input",), np.array(["/".join(map(str, d)) for d in self.inputs]),
                          "", "input DOF shaft/node/dof"),
        }
        attrs = {"kind": self.kind, "method": self.method, "speed_rad_s": float(self.speed),
                 "speed_rpm": self.speed_rpm, "residual": int(self.residual),
                 "complete": int(self.complete)}
        if self.n_modes is not None:
            attrs["n_modes"] = self.n_modes
        if self.error_estimate is not None:
            attrs["error_estimate"] = float(self.error_estimate)
        return data_vars, coords, attrs


# ----------------------------------------------------------------------------------------------


def _kind_factor(kind: str, w: np.ndarray) -> np.ndarray:
    if kind == "receptance":
        return np.ones_like(w, dtype=complex)
    if kind == "mobility":
        return 1j * w
    return -(w**2) + 0j


def _rigid_coefficients(kind: str, w: np.ndarray, rigid_kind: str):
    """Frequency factor of the rigid part (kind included) and, where it is unbounded at
    omega = 0, the direction of its limit omega -> 0+ (-1 or -1j; None when bounded)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if rigid_kind == "undamped":  # g(omega) / (i omega)^2
            c = {"receptance": -1.0 / w**2, "mobility": -1j / w,
                 "accelerance": np.ones_like(w)}[kind]
            limit = {"receptance": -1.0, "mobility": -1j}.get(kind)
        else:  # g(omega) / (i omega)
            c = {"receptance": -1j / w, "mobility": np.ones_like(w), "accelerance": 1j * w}[kind]
            limit = -1j if kind == "receptance" else None
    c = np.array(np.broadcast_to(c, w.shape), dtype=complex)
    if limit is not None:
        c[w == 0] = np.nan  # filled in by _add_rigid
    return c, limit


def _rigid_matrix(sp: _eigen.Spectrum, o, i) -> np.ndarray:
    N = sp.rigid
    if N.shape[1] == 0:
        return np.zeros((o.size, i.size))
    R = N[o] @ (N[i].T if sp.rigid_kind == "undamped" else sp.rigid_cinv @ N[i].T)
    R[np.abs(R) <= 1e-12 * np.abs(N).max() ** 2] = 0.0  # rounding, not rigid participation
    return R


def _add_rigid(H, coefficients, R):
    """H += c(omega) R without inf * 0 = nan: entries without rigid participation stay finite
    at 0 Hz, the others become a signed real or imaginary infinity."""
    c, limit = coefficients
    nz = R != 0
    if not np.any(nz):
        return
    fin = np.isfinite(c)
    sub = H[:, nz]
    sub[fin] += c[fin, None] * R[nz][None, :]
    if not np.all(fin):
        value = np.zeros(int(nz.sum()), dtype=complex)
        part = value.real if limit == -1.0 else value.imag  # views: no inf * 0j products
        part[:] = -np.inf * np.sign(R[nz])
        sub[~fin] = value[None, :]
    H[:, nz] = sub


def _modal_frf(mats, sp, w, o, i, kind, residual, units):
    """(H, estimated truncation error or None when every mode is kept)."""
    lam = sp.lam
    osc = lam.imag > 0
    no, ni = o.size, i.size
    coef = (sp.U[o][:, None, :] * sp.V[i][None, :, :]).reshape(no * ni, -1)  # (no*ni, m)
    H = np.empty((w.size, no * ni), dtype=complex)
    lam_c, coef_c = lam[osc].conj(), coef[:, osc].conj().T
    for k in range(0, w.size, _CHUNK):  # chunks bound the (n_freq x n_modes) temporaries
        iw = 1j * w[k:k + _CHUNK, None]
        H[k:k + _CHUNK] = (1.0 / (iw - lam[None, :])) @ coef.T + (1.0 / (iw - lam_c[None, :])) @ coef_c
    H = H.reshape(w.size, no, ni)
    if residual and not sp.complete:
        sigma = float(np.real(sp.shift))
        for k, R in enumerate(_residual(mats, sp, o, i, coef, osc)):
            H += ((1j * w - sigma) ** k)[:, None, None] * R[None, :, :]
    H *= _kind_factor(kind, w)[:, None, None]
    _add_rigid(H, _rigid_coefficients(kind, w, sp.rigid_kind), _rigid_matrix(sp, o, i))
    if sp.complete or w.max() == 0:
        return H, None
    if not sp.lam.size or np.abs(sp.lam).max() <= w.max():
        return H, float("inf")  # modes omitted inside the band: no bound from the top
    return H, _truncation_estimate(mats, H, w, o, i, kind, units)


def _truncation_estimate(mats, H, w, o, i, kind, units) -> float:
    """Error of a truncated modal sum: its deviation from the full solve at the top of the
    band, in the norm of the reduced method's estimate (per pair, relative to the pair's
    largest |H|).

    The omitted modes lie above the kept ones and their sum minus its Taylor terms about the
    shift grows with omega (like (omega / omega_omitted)^4 with the residual, ^2 without), and
    so do the mobility and accelerance factors: the largest truncation error of the band is
    at its top, where one sparse solve (with a refinement step) measures it.
    """
    from scipy.sparse.linalg import splu

    j = int(np.argmax(w))
    s = 1j * w[j]
    P = (mats.K + s * mats.C + (s * s) * mats.M).tocsc()
    E = np.zeros((mats.n, i.size), dtype=complex)
    E[i, np.arange(i.size)] = 1.0
    try:
        lu = splu(P)
    except RuntimeError:  # an undamped resonance exactly at the top: nothing to compare
        return float("inf")
    x = lu.solve(E)
    x = x + lu.solve(E - P @ x)
    exact = x[o] * _kind_factor(kind, w[j:j + 1])[0]
    scale = _frf_reduced._pair_scales(np.where(np.isfinite(H), H, 0.0), units)
    return float((np.abs(H[j] - exact) / scale).max())


#: Terms of the Taylor expansion of the omitted modes about sigma (0: static correction only).
RESIDUAL_ORDER = 2


def _residual(mats, sp, o, i, coef, osc, order: int | None = None) -> list[np.ndarray]:
    """R_0 .. R_order with  sum_omitted u v^T / (i w - lambda) ~ sum_k (i w - sigma)^k R_k.

    1/(i w - lambda) = sum_k (-1)^k (i w - sigma)^k / (sigma - lambda)^(k+1), so
    R_k = (-1)^k S_k(omitted), S_k = sum u v^T / (sigma - lambda)^(k+1).  Over all modes S_k is
    (-1)^k H^(k)(sigma) / k! for H(s) = P(s)^-1, P = K + s C + s^2 M: S_0 = H, S_1 = H P' H,
    S_2 = H P' H P' H - H M H (P' = C + 2 sigma M) -- one solve each with the factorisation at
    sigma; in general S_k = P^-1 (P' S_(k-1) - M S_(k-2)).  The kept modes' and the rigid part's
    own S_k are subtracted.  R_0 alone is the
    classic residual flexibility (error ~ (w / w_omitted)^2); R_1, R_2 add the residual
    damping and inertia of the omitted modes, so the error falls to ~ (w / w_omitted)^4.
    """
    order = RESIDUAL_ORDER if order is None else order
    sigma = float(np.real(sp.shift))
    lu = sp.lu
    if lu is None or np.iscomplexobj(sp.shift) and np.imag(sp.shift) != 0:
        lu = _eigen._splu(mats.K + sigma * mats.C + sigma * sigma * mats.M)
    E = np.zeros((mats.n, i.size))
    E[i, np.arange(i.size)] = 1.0
    P1 = mats.C + (2.0 * sigma) * mats.M
    X = [lu.solve(E)]  # S_k E = X_k = P^-1 (P' X_(k-1) - M X_(k-2)), the Taylor recursion
    for k in range(1, order + 1):
        rhs = np.asarray(P1 @ X[k - 1])
        if k >= 2:
            rhs = rhs - np.asarray(mats.M @ X[k - 2])
        X.append(lu.solve(rhs))
    R = _rigid_matrix(sp, o, i)
    out = []
    for k, Xk in enumerate(X):
        kept = (coef @ (1.0 / (sigma - sp.lam) ** (k + 1))
                + coef[:, osc].conj() @ (1.0 / (sigma - sp.lam[osc].conj()) ** (k + 1)))
        rigid = (k + 1) * R / sigma ** (k + 2) if sp.rigid_kind == "undamped" else R / sigma ** (k + 1)
        out.append((-1) ** k * (Xk[o] - kept.reshape(o.size, i.size) - rigid))
    return out


def _direct_frf(mats, w, o, i, kind):
    """H(w) by one sparse LU of K - w^2 M + i w C per frequency, all inputs at once.  The
    fill-reducing column ordering of the first factorisation is kept for every frequency
    (:class:`_DynamicStiffness`): the pattern does not change, so neither does a good order."""
    _refuse_zero_hz(mats, w, "direct")
    E = np.zeros((mats.n, i.size), dtype=complex)
    E[i, np.arange(i.size)] = 1.0
    H = np.empty((w.size, o.size, i.size), dtype=complex)
    dyn = _DynamicStiffness(mats.M, mats.C, mats.K)
    for k, wk in enumerate(w):
        try:
            H[k] = dyn.solve(wk, E, o)
        except RuntimeError:
            raise AnalysisError(
                f"frequencies_hz contains {wk / (2 * np.pi)!r}: the dynamic stiffness is singular "
                f"there (rigid-body mode at 0 Hz or an undamped resonance); use method='modal'"
            ) from None
    H *= _kind_factor(kind, w)[:, None, None]
    return H


def _refuse_zero_hz(mats, w, method: str):
    """0 Hz with a rigid-body mode: K is singular, the response unbounded; only the modal
    form, which treats the rigid part analytically, returns it (as ±inf)."""
    if np.any(w == 0):
        s = _eigen.default_shift(mats)
        if _eigen.rigid_body_modes(mats, s, 1e-3).shape[1]:
            raise AnalysisError(f"frequencies_hz contains 0.0: K is singular (rigid-body mode), "
                                f"the {method} solve is undefined there; start above 0 Hz "
                                f"(CLI: --fmin) or use method='modal', which gives ±inf there")


def _reduced_result(request, rtol: float) -> FrfResult:
    mats, w = request.model, request.w
    _refuse_zero_hz(mats, w, "reduced")
    kind = request.common["kind"]
    red = reduced_frf(mats, w, request.o, request.i, request.common["units"],
                      _kind_factor(kind, w), rtol=rtol)
    return request.result(red.H, method="reduced", complete=False, n_rigid_body=None,
                          error_estimate=red.error_estimate,
                          expansion_frequencies_hz=red.expansion_hz,
                          basis_size=red.basis_size)


def _run(name, request, rtol, n_modes, residual, cutoff_factor, modal_method, count):
    mats, w = request.model, request.w
    if name == "direct":
        return request.result(_direct_frf(mats, w, request.o, request.i,
                                          request.common["kind"]),
                              method="direct", n_rigid_body=None)
    if name == "reduced":
        return _reduced_result(request, rtol)
    sp = _default_spectrum(mats, w, n_modes, cutoff_factor, modal_method, count)
    return _modal_result(request, sp, residual)


def _auto_result(request, rtol, n_modes, residual, cutoff_factor, modal_method) -> FrfResult:
    """method="auto": the methods cheapest first (:mod:`._frf_choice`), the first whose
    accuracy is enough; a truncated modal sum above rtol is kept only if nothing else works."""
    mats, w = request.model, request.w
    if n_modes is not None:  # a mode count asks for the modal sum
        order, count, costs = ["modal"], ..., {}
    else:
        count = _modes_below_cutoff(mats, w, cutoff_factor)
        costs = _frf_choice.costs(mats.n, w.size, request.i.size, request.o.size,
                                  count if count is not None else 12, cutoff_factor)
        order = _frf_choice.ranked(costs)
    notes, fallback, error = [], None, None
    for name in order:
        try:
            res = _run(name, request, rtol, n_modes, residual, cutoff_factor, modal_method,
                       count)
        except AnalysisError as exc:  # refused (accuracy, 0 Hz, singular): the next one
            notes.append(f"{name} refused: {str(exc)[:80]}")
            error = error or exc
            continue
        if name == "modal" and not (res.error_estimate is None or res.error_estimate <= rtol):
            notes.append(f"modal's estimated error {res.error_estimate:.1e} > rtol={rtol:g}")
            fallback = res
            continue
        return dataclasses.replace(res, method_choice=_choice_text(name, costs, notes))
    if fallback is not None:  # e.g. 0 Hz, where only the modal sum has a value (±inf)
        return dataclasses.replace(fallback, method_choice=_choice_text(
            "modal", costs, notes + ["no other method applies: the modal sum, above rtol"]))
    raise error


def _choice_text(name, costs, notes) -> str:
    est = ", ".join(f"{k} {v:.2g} s" for k, v in costs.items())
    return "; ".join([f"auto: {name}" + (f" (estimated {est})" if est else "")] + notes)


class _DynamicStiffness:
    """K - w^2 M + i w C on the union pattern of K, M, C (CSC, sorted), with the column
    order of SuperLU's COLAMD from the first frequency reused for the next ones."""

    def __init__(self, M, C, K):
        import scipy.sparse as sp

        n = M.shape[0]
        pattern = (abs(sp.csc_array(K)) + abs(sp.csc_array(M)) + abs(sp.csc_array(C))).tocsc()
        pattern.sort_indices()
        self.indices, self.indptr, self.n = pattern.indices, pattern.indptr, n
        cols = np.repeat(np.arange(n), np.diff(pattern.indptr))
        keys = cols.astype(np.int64) * n + pattern.indices  # ascending: CSC with sorted rows
        self.data = [self._on_pattern(X, keys) for X in (K, M, C)]
        self.perm_c = None  # column order of the first factorisation
        self.order = None  # the matrix's columns in that order

    def _on_pattern(self, X, keys):
        """Values of X at the pattern's entries, in the pattern's storage order."""
        X = X.tocoo()
        data = np.zeros(keys.size, dtype=float)
        np.add.at(data, np.searchsorted(keys, X.col.astype(np.int64) * self.n + X.row), X.data)
        return data

    def matrix(self, wk):
        import scipy.sparse as sp

        Kd, Md, Cd = self.data
        return sp.csc_array((Kd - (wk * wk) * Md + (1j * wk) * Cd, self.indices, self.indptr),
                            shape=(self.n, self.n))

    def solve(self, wk, E, o):
        from scipy.sparse.linalg import splu

        A = self.matrix(wk)
        if self.perm_c is None:
            lu = splu(A)
            self.perm_c = lu.perm_c
            self.order = np.argsort(self.perm_c)
            return lu.solve(E)[o]
        # A[:, order] y = E  <=>  x = y[perm_c]   (A Pc = A[:, argsort(perm_c)])
        lu = splu(A[:, self.order], permc_spec="NATURAL")
        return lu.solve(E)[self.perm_c[o]]


def _count_modes_below(mats, omega_c: float) -> int | None:
    """Undamped modes with omega < omega_c by Sylvester inertia of K - omega_c^2 M.

    An LDL^T with symmetric pivoting only (SuperLU, diagonal pivots, symmetric ordering) has
    U's diagonal = D, whose negative entries count the eigenvalues below.  None when SuperLU
    had to pivot off the diagonal.
    """
    from scipy.sparse.linalg import splu

    try:
        lu = splu((mats.K - omega_c**2 * mats.M).tocsc(), permc_spec="MMD_AT_PLUS_A",
                  diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    except RuntimeError:
        return None
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    return int(np.sum(lu.U.diagonal() < 0))


def frf(system, frequencies_hz, inputs, outputs, method: str = "auto",
        kind: str = "receptance", *, n_modes: int | str | None = None, residual: bool = True,
        cutoff_factor: float = 2.0, speed: float | None = None, modal_method: str = "auto",
        speed_rpm: float | None = None, rtol: float = DEFAULT_RTOL) -> FrfResult:
    """FRF matrix between ``inputs`` and ``outputs`` DOFs, e.g. ``("driving", 4, "y")``.

    Parameters
    ----------
    system : System, AssembledSystem, or a ModalResult of :func:`geardyn.modal`
        With a ModalResult its modes are reused as they are (plus the residual flexibility
        of the others, which assumes the omitted modes lie above the frequency band).
    frequencies_hz : array_like
        Frequencies [Hz], >= 0.
    inputs, outputs : tuple or list of tuples
        A DOF ``(shaft, node, dof)`` or a list of them: where the unit harmonic loads act
        and where the response is read.
    method : {"auto", "modal", "reduced", "direct"}
        "modal": superposition, Eq. 25; "direct": a sparse solve of
        (K - omega^2 M + i omega C) x = f per frequency, input columns only (exact but slow);
        "reduced": multi-point Krylov moment matching (a projection on the responses and
        their frequency derivatives at a few expansion frequencies in the band, added until
        the error estimate is below ``rtol``; :mod:`geardyn.analysis._frf_reduced`), for
        large models: a few sparse factorisations instead of one per frequency.  Refused
        (:class:`~geardyn.analysis.errors.ReductionError`) when it cannot reach ``rtol``.
        "auto" (default): the cheapest of the three for the problem by a cost model of
        the DOF count, the modes below ``cutoff_factor * max(frequencies_hz)``, the number of
        frequencies and of inputs (:mod:`geardyn.analysis._frf_choice`; the modal sum is
        preferred within 25 % or below 0.1 s), provided its accuracy is enough: a truncated modal sum whose
        estimated error exceeds ``rtol``, or a method that refuses, passes to the next
        cheapest (the direct solve is exact).  Only when no other method applies (0 Hz with a
        rigid-body mode) is a modal sum above ``rtol`` returned.  The result's ``method``
        says which was used, ``error_estimate`` its estimated error and ``method_choice``
        why.  With ``n_modes`` or a ModalResult, "auto" is "modal".  For 2000 frequencies:
        the paper's model gets the modal sum, a 10 000-DOF rotor and a 10-shaft train (212
        modes below 2 f_max, where the modal sum costs more than the direct solve) the
        reduced method; a few frequencies of a large model get the direct solve.
    kind : {"receptance", "mobility", "accelerance"}
        H [m/N], i omega H or -omega^2 H (default "receptance").
    n_modes : int, "all" or None
        Oscillatory modes kept.  None (default): every mode with undamped natural frequency
        below ``cutoff_factor * max(frequencies_hz)``, plus the residual flexibility of the rest.
        "all": every mode (dense eigen-solve), equal to the direct solve up to rounding.
    residual : bool
        Add the residual flexibility of omitted modes (ignored when all modes are kept).
    speed : float, optional
        Spin speed [rad/s] of the reference shaft, multiplying G (default 0; with a
        ModalResult, its speed).
    speed_rpm : float, optional
        The same speed in rpm (as ``geardyn.campbell``); give ``speed`` or ``speed_rpm``,
        not both.  The result has both.
    modal_method : {"auto", "dense", "sparse"}
        Passed to the eigen-solver (:func:`geardyn.modal`'s ``method``).
    cutoff_factor : float
        With ``n_modes=None``: modes below ``cutoff_factor * max(frequencies_hz)`` are kept
        (default 2).
    rtol : float
        method="reduced" or "auto": the error allowed, relative to each pair's largest |H|
        over the frequencies (default 1e-6; >= 1e-12 for "reduced").
    """
    if method not in METHODS:
        raise AnalysisError(f"method={method!r}: use one of {METHODS}")
    if not (_is_real(rtol) and 0 < rtol < 1):
        raise AnalysisError(f"rtol={rtol!r}: must be a number with 0 < rtol < 1",
                            field="rtol", value=rtol, rule="0 < rtol < 1")
    # neither given: the model's own speed (a LinearModel made with at(speed=...); else 0)
    speed = None if speed is None and speed_rpm is None else \
        reference_speed(speed, speed_rpm, "frf")
    if isinstance(system, ModalResult):
        if n_modes is not None:
            raise AnalysisError(f"n_modes={n_modes!r}: not allowed with a ModalResult "
                                "(its modes are used as they are)")
        if speed not in (None, 0.0, system.speed):
            raise AnalysisError(f"speed={speed!r}: the ModalResult was computed at "
                                f"speed={system.speed!r}")
        if method in ("modal", "auto"):  # auto: the modes given are what there is to use
            return frf_from_modes(system, frequencies_hz, inputs, outputs, kind,
                                  residual=residual)
        speed = system.speed  # the direct solve at the modes' speed, not at 0
        system = system.linear_model
    request = _request(system, frequencies_hz, inputs, outputs, kind, speed)
    mats, w = request.model, request.w
    with small_problem_blas(2 * mats.n):
        if method == "auto":
            return _auto_result(request, rtol, n_modes, residual, cutoff_factor, modal_method)
        if method == "direct":
            return request.result(_direct_frf(mats, w, request.o, request.i, kind),
                                  method="direct", n_rigid_body=None)
        if method == "reduced":
            return _reduced_result(request, rtol)
        sp = _default_spectrum(mats, w, n_modes, cutoff_factor, modal_method)
        return _modal_result(request, sp, residual)


def frf_from_modes(modes: ModalResult, frequencies_hz, inputs, outputs,
                   kind: str = "receptance", *, residual: bool = True) -> FrfResult:
    """FRFs by modal superposition (Eq. 25) from the modes of :func:`geardyn.modal`.

    The modes are used as they are, plus (``residual=True``) the residual flexibility of the
    others, which assumes the omitted modes lie above the frequency band.  Also available as
    :meth:`geardyn.analysis.modal.ModalResult.frf`.
    """
    if not isinstance(modes, ModalResult):
        raise AnalysisError(f"modes={modes!r}: must be a ModalResult of geardyn.modal, not "
                            f"{type(modes).__name__}")
    request = _request(modes.linear_model, frequencies_hz, inputs, outputs, kind, modes.speed)
    with small_problem_blas(2 * request.model.n):
        return _modal_result(request, modes.spectrum, residual)


@dataclass(frozen=True)
class _Request:
    """Checked arguments of one FRF computation."""

    model: object
    w: np.ndarray
    o: np.ndarray
    i: np.ndarray
    common: dict

    def result(self, H, **fields) -> FrfResult:
        return FrfResult(H=H, **self.common, **fields)


def _request(system, frequencies_hz, inputs, outputs, kind, speed) -> _Request:
    if kind not in KINDS:
        raise AnalysisError(f"kind={kind!r}: use one of {KINDS}")
    f = check_frequencies(frequencies_hz)
    ins = as_dof_list(inputs, "inputs")
    outs = as_dof_list(outputs, "outputs")
    mats = system_matrices(system, speed)
    units = tuple(tuple(_unit(kind, a[2], b[2]) for b in ins) for a in outs)
    return _Request(model=mats, w=2 * np.pi * f, o=dof_indices(mats.dof_map, outs, "outputs"),
                    i=dof_indices(mats.dof_map, ins, "inputs"),
                    common=dict(frequencies_hz=f, inputs=tuple(ins), outputs=tuple(outs),
                                kind=kind, units=units, speed=float(mats.speed)))


def _modes_below_cutoff(mats, w, cutoff_factor) -> int | None:
    """Modes below cutoff_factor * max(w) (None when the inertia count failed)."""
    if not (np.isfinite(cutoff_factor) and cutoff_factor > 0):
        raise AnalysisError(f"cutoff_factor={cutoff_factor!r}: must be > 0")
    return _count_modes_below(mats, cutoff_factor * w.max()) if w.max() > 0 else 1


def _default_spectrum(mats, w, n_modes, cutoff_factor, modal_method,
                      count=...) -> _eigen.Spectrum:
    """The modes an FRF over ``w`` keeps: all below cutoff_factor * max(w), or ``n_modes``
    (``count``: that number of modes when already known)."""
    if n_modes is not None:
        return _eigen.solve(mats, check_n_modes(n_modes), modal_method)
    if count is ...:
        count = _modes_below_cutoff(mats, w, cutoff_factor)
    n_req = min(max(1, count if count is not None else 12), mats.n)
    if modal_method == "dense" or (modal_method == "auto" and (mats.n <= 60 or 3 * n_req >= mats.n)):
        return _eigen.solve(mats, None, "dense")  # the dense solve yields every mode: keep all
    try:
        return _whole_clusters(mats, n_req, modal_method)
    except AnalysisError:
        # the inertia count includes rigid modes and may exceed the oscillatory modes; but a
        # model too large for the dense refinement is too large for a dense solve of every
        # mode (a 2n x 2n complex matrix: 6.7 GB and hours at 10 250 DOF), so its refusal stands
        if mats.n > _eigen._DENSE_REFINE_MAX:
            raise
        return _eigen.solve(mats, None, "dense")


def _whole_clusters(mats, n_req: int, modal_method: str, rtol: float = 1e-6) -> _eigen.Spectrum:
    """The lowest ``n_req`` oscillatory modes, plus the rest of a repeated eigenvalue they cut.

    Within a (nearly) repeated eigenvalue the solver may return any combination of the
    eigenvectors; keeping only some of them would make the truncated sum depend on that
    arbitrary choice (the paper's identical shafts have such pairs).  So a few more modes are
    solved for and the cut is moved past the end of the cluster (|lambda| within ``rtol``).
    """
    extra = 1  # one more mode tells whether the last one kept starts a cluster
    while True:
        sp = _eigen.solve(mats, min(n_req + extra, mats.n), modal_method)
        osc = np.flatnonzero(sp.lam.imag > 0)
        cut = osc[min(n_req, osc.size) - 1] + 1
        while cut < sp.lam.size and abs(sp.lam[cut] - sp.lam[cut - 1]) <= rtol * abs(sp.lam[cut]):
            cut += 1
        if cut < sp.lam.size or sp.complete:
            break
        extra *= 2  # the cluster reaches past what was solved for
    return dataclasses.replace(sp, lam=sp.lam[:cut], U=sp.U[:, :cut], V=sp.V[:, :cut],
                               complete=sp.complete and cut == sp.lam.size)


def _modal_result(request: _Request, sp: _eigen.Spectrum, residual: bool) -> FrfResult:
    H, estimate = _modal_frf(request.model, sp, request.w, request.o, request.i,
                             request.common["kind"], residual, request.common["units"])
    lam_osc = sp.lam[sp.lam.imag > 0]
    return request.result(H, method="modal", n_modes=int(lam_osc.size),
                          max_mode_frequency_hz=float(np.abs(sp.lam).max() / (2 * np.pi))
                          if sp.lam.size else None,
                          residual=bool(residual and not sp.complete), complete=sp.complete,
                          n_rigid_body=int(sp.rigid.shape[1]), error_estimate=estimate,
                          **_accuracy_fields(sp))


def _accuracy_fields(sp: _eigen.Spectrum) -> dict:
    acc = sp.accuracy
    return {"eigen_residual": acc.eigen_residual, "eigenvalue_error_bound": acc.error_bound,
            "biorthonormality_residuals": acc.biorthonormality}
