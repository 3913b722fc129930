r"""Campbell diagram and critical speeds: complex modes swept over the spin speed.

Units: speeds in **rpm** (of the reference shaft) in and out, frequencies in **Hz** out.

Per-shaft speeds
    The paper's model is not rotating; here every shaft spins at its own speed.  The reference
    shaft turns at Omega (the sweep speed); the shaft speed ratios r_s = Omega_s / Omega are
    propagated along the gear meshes from the reference shaft.  A mesh between gear 1 (base
    radius r_b1, shaft a) and gear 2 (r_b2, shaft b) has zero compression for rigid rotations
    when r_b1 theta_a + r_b2 theta_b = 0 (:mod:`geardyn.elements.gear_mesh`: external gears,
    both rotations about +x), so Omega_b = -(r_b1 / r_b2) Omega_a: magnitude r_b1 / r_b2, the
    minus sign meaning that the driven shaft turns the other way.  A closed loop of meshes
    whose ratios disagree (for example three external gears in a ring) is refused.  A shaft not
    joined to the reference shaft by meshes turns at the reference speed (ratio 1), as in
    ``geardyn.modal``; ``speed_ratios`` overrides any of this.

    The gyroscopic matrix of a shaft (its elements, disks and gears) couples only DOFs of that
    shaft, so the effective matrix of M q'' + (C + Omega G_eff) q' + K q = f is
    G_eff = D G with D = diag(r of the DOF's shaft); this is checked on the assembled G.

Mode tracking
    At the first speed the ``n_modes`` lowest modes start the branches (sorted by damped
    frequency, so at 0 rpm they are ``geardyn.modal(system, n_modes)``).  At each next speed a
    larger pool of modes is solved (``n_modes + extra_modes``) and every branch takes the pool
    mode whose shape is closest to the branch's shape at the previous speed: the mass-weighted
    modal assurance criterion MAC = |u_a^H M u_b|^2 / ((u_a^H M u_a)(u_b^H M u_b)), assigned
    one-to-one (Hungarian algorithm, scipy ``linear_sum_assignment``), with a small frequency
    penalty only to break ties.  So branches cross when their shapes differ (a forward and a
    backward whirl mode, a torsional and a lateral mode) instead of being re-sorted by
    frequency.  At a veering (an avoided crossing of modes that couple) the shapes swap over a
    short speed range and the branch follows the shape.  Modes of equal eigenvalue (to 1e-6,
    e.g. an isotropic rotor's y/z pair at 0 rpm, whose basis the solver picks arbitrarily) are
    compared as a subspace: a candidate's MAC with each of them is its share in their span,
    and the frequency penalty decides who takes which.  ``tracking_mac`` holds the MAC of
    every step; a value well below 1 (say < 0.5) means the step was too large: refine the
    speed grid where it matters.

Whirl
    For every node with lateral DOFs, the complex amplitudes (Y, Z) of u_y, u_z give an
    elliptic orbit whose sense is sign(Im(Y conj Z)) (> 0: from +y towards +z, i.e. about +x),
    and 2 Im(Y conj Z) / (|Y|^2 + |Z|^2) is +1 for a circular orbit about +x, -1 for one about
    -x, 0 for a straight line.  The tilt of the node (slope (theta_z, -theta_y)) is treated the
    same way with (theta_y, theta_z).  Each term is multiplied by the sign of its shaft's speed
    ratio (forward means with that shaft's own spin) and weighted by the diagonal of M (a
    kinetic-energy weight), giving the whirl index

        w = sum_i m_i s_i 2 Im(a_i conj b_i) / sum_i m_i (|a_i|^2 + |b_i|^2)  in [-1, 1].

    The label is "forward" if w >= ``whirl_tol``, "backward" if w <= -``whirl_tol``, and "none"
    when |w| < ``whirl_tol`` (planar or mixed orbits, e.g. every mode of the non-rotating
    system, or shafts whirling in opposite senses) or when less than half of the mode's kinetic
    energy is lateral (torsional or axial modes).  At 0 rpm nothing spins, so every mode is
    "none" there (``whirl_index`` still gives the orbit sense; for an isotropic rotor's
    equal-frequency pairs it depends on the arbitrary basis the solver returns).

Critical speeds
    :meth:`CampbellResult.critical_speeds` finds where a tracked branch f(n) [Hz] crosses the
    excitation line f = h n / 60 (h = harmonic, n the reference shaft's rpm, or another shaft's
    speed with ``shaft=``), linearly interpolated between the two sweep speeds that bracket
    the crossing.

>>> import geardyn
>>> from geardyn.analysis.campbell import campbell
>>> res = campbell(geardyn.examples.saxena2017(), [0, 6000, 12000], n_modes=4)
>>> res.frequencies_hz.shape
(3, 4)
>>> dict(res.shaft_speed_ratios)
{'driving': 1.0, 'driven': -1.0}
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Callable, Mapping, NamedTuple

import numpy as np

from geardyn._arrays import readonly as _readonly
from geardyn._progress import check_progress, reporter
from geardyn.assembly import shaft_speed_ratios
from geardyn.results import ResultMixin, XVar, rpm_to_rad_s

from ._campbell_sweep import solve_speeds, worker_count
from ._threads import small_problem_blas
from .errors import AnalysisError

__all__ = ["campbell", "CampbellResult", "CriticalSpeed", "shaft_speed_ratios", "WHIRL_LABELS"]

WHIRL_LABELS = ("forward", "backward", "none")
_RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
_CLUSTER_TOL = 1e-6  # eigenvalues this close (relative) are one degenerate group for tracking


class CriticalSpeed(NamedTuple):
    """A crossing of a branch with an excitation line (:meth:`CampbellResult.critical_speeds`)."""

    speed_rpm: float  #: reference shaft speed [rpm]
    frequency_hz: float  #: frequency of the crossing [Hz] (= harmonic x shaft speed)
    mode: int  #: 0-based branch index
    whirl: str  #: "forward" | "backward" | "none" at the nearer sweep speed
    harmonic: float
    shaft: str  #: the shaft whose speed the harmonic multiplies

    @property
    def mode_index(self) -> int:
        """0-based branch index (= ``mode``)."""
        return self.mode

    @property
    def mode_number(self) -> int:
        """1-based branch number, as in the tables (``mode + 1``)."""
        return self.mode + 1


# ---------------------------------------------------------------- speed ratios


# ---------------------------------------------------------------- result


@dataclass(frozen=True, eq=False)
class CampbellResult(ResultMixin):
    """Result of :func:`campbell`.  Rows are speeds, columns tracked branches (0-based).

    Attributes
    ----------
    speeds_rpm : (n_speeds,)
        Reference shaft speeds [rpm], increasing.
    frequencies_hz : (n_speeds, n_modes)
        Damped frequencies Im(lambda)/2 pi [Hz] of every tracked branch.
    natural_frequencies_hz, damping_ratios : (n_speeds, n_modes)
        |lambda|/2 pi [Hz] and -Re(lambda)/|lambda|.
    eigenvalues : complex (n_speeds, n_modes)
        lambda [rad/s].
    whirl : str (n_speeds, n_modes)
        "forward", "backward" or "none" (rule in the module docstring).
    whirl_index : (n_speeds, n_modes)
        The amplitude-weighted orbit sense w in [-1, 1] behind ``whirl``.
    lateral_share : (n_speeds, n_modes)
        Share of each mode's kinetic energy in lateral motion (y, z, ry, rz).
    dominant_motion : str (n_speeds, n_modes)
        As ``ModalResult.dominant_motion``.
    tracking_mac : (n_speeds, n_modes)
        MAC between a branch's shape at this speed and at the previous one (1 at the first).
    shaft_speed_ratios : mapping shaft -> float
        Signed speed of each shaft per unit reference speed (negative: turns the other way).
    reference_shaft : str
    method : str
        The eigen-solver path of the last speed ("dense" | "sparse").
    whirl_tol : float
        Threshold on ``whirl_index`` below which a whirl is "none" [-].
    """

    speeds_rpm: np.ndarray
    frequencies_hz: np.ndarray
    natural_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    eigenvalues: np.ndarray
    whirl: np.ndarray
    whirl_index: np.ndarray
    lateral_share: np.ndarray
    dominant_motion: np.ndarray = field(repr=False)
    tracking_mac: np.ndarray = field(repr=False)
    shaft_speed_ratios: Mapping = field(default_factory=dict)
    reference_shaft: str = ""
    whirl_tol: float = 0.1
    method: str = "dense"

    def __post_init__(self):
        for name in ("speeds_rpm", "frequencies_hz", "natural_frequencies_hz", "damping_ratios",
                     "eigenvalues", "whirl", "whirl_index", "lateral_share", "dominant_motion",
                     "tracking_mac"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        object.__setattr__(self, "shaft_speed_ratios",
                           MappingProxyType(dict(self.shaft_speed_ratios)))

    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.shape[1])

    @property
    def n_speeds(self) -> int:
        return int(self.speeds_rpm.size)

    def critical_speeds(self, harmonic: float = 1.0, *, whirl: str | None = None,
                        shaft: str | None = None) -> tuple[CriticalSpeed, ...]:
        """Speeds [rpm of the reference shaft] where a branch crosses f = harmonic x shaft speed.

        ``shaft`` (default the reference shaft) is the shaft whose speed (|ratio| x reference
        speed) the harmonic multiplies, e.g. ``harmonic=z_1`` for the mesh frequency of a
        pinion with z_1 teeth.  ``whirl="forward"`` (or "backward", "none") keeps only the
        crossings of that whirl.  Linear interpolation between the bracketing sweep speeds;
        the whirl of a crossing is the label at the nearer of the two (the other one if the
        nearer is 0 rpm).  Sorted by speed.
        """
        if isinstance(harmonic, bool) or not isinstance(harmonic, (int, float, np.integer,
                                                                   np.floating)) \
                or not (math.isfinite(harmonic) and harmonic > 0):
            raise AnalysisError(f"harmonic={harmonic!r}: must be a finite number > 0")
        if whirl is not None and whirl not in WHIRL_LABELS:
            raise AnalysisError(f"whirl={whirl!r}: use one of {WHIRL_LABELS} or None")
        shaft = self.reference_shaft if shaft is None else shaft
        if shaft not in self.shaft_speed_ratios:
            raise AnalysisError(f"shaft={shaft!r}: unknown; shafts are "
                                f"{list(self.shaft_speed_ratios)}")
        scale = float(harmonic) * abs(self.shaft_speed_ratios[shaft]) / 60.0  # Hz per rpm
        n = self.speeds_rpm
        out = []
        for j in range(self.n_modes):
            f = self.frequencies_hz[:, j]
            g = f - scale * n
            for k in range(n.size):
                if g[k] == 0.0:
                    speed, near = float(n[k]), [k]
                elif k + 1 < n.size and g[k] * g[k + 1] < 0:
                    t = g[k] / (g[k] - g[k + 1])
                    speed = float(n[k] + t * (n[k + 1] - n[k]))
                    near = [k, k + 1] if t <= 0.5 else [k + 1, k]
                else:
                    continue
                # the label at the nearer bracketing speed, unless that is 0 rpm ("none")
                near = [i for i in near if n[i] > 0] or near
                label = str(self.whirl[near[0], j])
                if whirl is None or label == whirl:
                    out.append(CriticalSpeed(speed, scale * speed, j, label, float(harmonic),
                                             shaft))
        return tuple(sorted(out, key=lambda c: (c.speed_rpm, c.mode)))

    def to_dict(self) -> dict[str, list]:
        """Long table, one row per (speed, branch): plain lists (``pandas.DataFrame(d)`` works)."""
        ns, nm = self.frequencies_hz.shape
        rows = np.repeat(np.arange(ns), nm)
        cols = np.tile(np.arange(nm), ns)
        lam = self.eigenvalues[rows, cols]
        return {
            "speed_rpm": self.speeds_rpm[rows].tolist(),
            "mode": (cols + 1).tolist(),
            "frequency_hz": self.frequencies_hz[rows, cols].tolist(),
            "natural_frequency_hz": self.natural_frequencies_hz[rows, cols].tolist(),
            "damping_ratio": self.damping_ratios[rows, cols].tolist(),
            "eigenvalue_real": lam.real.tolist(),
            "eigenvalue_imag": lam.imag.tolist(),
            "whirl": self.whirl[rows, cols].tolist(),
            "whirl_index": self.whirl_index[rows, cols].tolist(),
            "lateral_share": self.lateral_share[rows, cols].tolist(),
            "dominant_motion": self.dominant_motion[rows, cols].tolist(),
            "tracking_mac": self.tracking_mac[rows, cols].tolist(),
        }

    def to_records(self) -> list[dict]:
        """One dict per (speed, branch), same keys as :meth:`to_dict`."""
        d = self.to_dict()
        return [{k: v[i] for k, v in d.items()} for i in range(len(d["mode"]))]

    def summary(self) -> str:
        """Readable table: every branch at the first and the last speed."""
        n0, n1 = self.speeds_rpm[0], self.speeds_rpm[-1]
        lines = [f"{self.n_modes} branches at {self.n_speeds} speeds {n0:g}..{n1:g} rpm of "
                 f"shaft {self.reference_shaft!r}"]
        for j in range(self.n_modes):
            lines.append(f"{j + 1:4d} {self.frequencies_hz[0, j]:12.3f} Hz -> "
                         f"{self.frequencies_hz[-1, j]:12.3f} Hz  {self.whirl[-1, j]:8s} "
                         f"{self.dominant_motion[0, j]}")
        return "\n".join(lines)

    # ------------------------------------------------ common result shape (geardyn.results)

    _PLOT = ("geardyn.plotting.campbell", "plot_campbell")
    _TABLE_INDEX = ("speed_rpm", "mode")

    @property
    def speeds_rad_s(self) -> np.ndarray:
        """``speeds_rpm`` in rad/s (the ``speed`` of ``geardyn.modal``)."""
        return rpm_to_rad_s(self.speeds_rpm)

    def _xarray_parts(self):
        sm = ("speed", "mode")
        lam = self.eigenvalues
        data_vars = {
            "frequency_hz": XVar(sm, self.frequencies_hz, "Hz", "damped natural frequency"),
            "natural_frequency_hz": XVar(sm, self.natural_frequencies_hz, "Hz",
                                         "undamped natural frequency"),
            "damping_ratio": XVar(sm, self.damping_ratios, "1", "damping ratio"),
            "eigenvalue_real": XVar(sm, lam.real, "rad/s", "real part of the eigenvalue"),
            "eigenvalue_imag": XVar(sm, lam.imag, "rad/s", "imaginary part of the eigenvalue"),
            "whirl": XVar(sm, self.whirl, "", "whirl: forward, backward or none"),
            "whirl_index": XVar(sm, self.whirl_index, "1", "orbit sense index in [-1, 1]"),
            "lateral_share": XVar(sm, self.lateral_share, "1",
                                  "lateral share of kinetic energy"),
            "dominant_motion": XVar(sm, self.dominant_motion, "", "dominant motion"),
            "tracking_mac": XVar(sm, self.tracking_mac, "1",
                                 "MAC with the branch's shape at the previous speed"),
            "speed_ratio": XVar(("shaft",), np.array(list(self.shaft_speed_ratios.values()),
                                                     dtype=float), "1",
                                "signed shaft speed per unit reference speed"),
        }
        coords = {
            "speed": XVar(("speed",), self.speeds_rpm, "rpm",
                          f"speed of the reference shaft {self.reference_shaft!r}"),
            "mode": XVar(("mode",), np.arange(1, self.n_modes + 1), "1",
                         "tracked branch number from 1"),
            "shaft": XVar(("shaft",), np.array(list(self.shaft_speed_ratios), dtype=str), "",
                          "shaft"),
        }
        attrs = {"reference_shaft": self.reference_shaft, "whirl_tol": self.whirl_tol,
                 "method": self.method}
        return data_vars, coords, attrs


# ---------------------------------------------------------------- per-speed quantities


class _Lateral(NamedTuple):
    pairs: list  # [(idx_a, idx_b, weight, sign)] per node and pair (y, z) or (ry, rz)
    lateral: np.ndarray  # indices of lateral DOFs


def _lateral_pairs(dof_map, M, ratios) -> _Lateral:
    index = {lab: i for i, lab in enumerate(dof_map.labels)}
    diag = np.asarray(M.diagonal(), dtype=float)
    pairs = []
    nodes = dict.fromkeys((s, n) for s, n, _ in dof_map.labels)
    for s, n in nodes:
        sign = 1.0 if ratios[s] > 0 else -1.0
        for a, b in (("y", "z"), ("ry", "rz")):
            ia, ib = index.get((s, n, a)), index.get((s, n, b))
            if ia is not None and ib is not None:
                pairs.append((ia, ib, 0.5 * (diag[ia] + diag[ib]), sign))
    lateral = np.array([i for i, lab in enumerate(dof_map.labels)
                        if lab[2] in ("y", "z", "ry", "rz")], dtype=int)
    return _Lateral(pairs, lateral)


def _whirl_index(U, lat: _Lateral) -> np.ndarray:
    if not lat.pairs or U.shape[1] == 0:
        return np.zeros(U.shape[1])
    ia, ib, w, s = (np.array(v) for v in zip(*lat.pairs))
    A, B = U[ia], U[ib]
    num = (w * s)[:, None] * 2.0 * np.imag(A * B.conj())
    den = w[:, None] * (np.abs(A) ** 2 + np.abs(B) ** 2)
    total = den.sum(axis=0)
    return np.where(total > 0, num.sum(axis=0) / np.where(total > 0, total, 1.0), 0.0)


def _labels(index, lateral_share, tol, speeds) -> np.ndarray:
    out = np.full(index.shape, "none", dtype="<U8")
    lateral = (lateral_share >= 0.5) & (speeds[:, None] > 0)
    out[lateral & (index >= tol)] = "forward"
    out[lateral & (index <= -tol)] = "backward"
    return out


def _clusters(lam, tol=_CLUSTER_TOL):
    """Groups of indices whose eigenvalues agree to ``tol`` (relative): degenerate modes."""
    order = np.argsort(lam.imag)
    groups, current = [], [order[0]] if lam.size else []
    for a, b in zip(order[:-1], order[1:]):
        if abs(lam[b] - lam[a]) <= tol * max(abs(lam[a]), abs(lam[b])):
            current.append(b)
        else:
            groups.append(current)
            current = [b]
    if current:
        groups.append(current)
    return groups


def _mac(M, A, B, lam_a) -> np.ndarray:
    """MAC of every column of B against every column of A (mass-weighted).

    Columns of A whose eigenvalues coincide (a degenerate pair, whose basis is arbitrary)
    share the subspace MAC ||P b||^2 / ||b||^2, P the M-orthogonal projection on their span.
    """
    MB = np.asarray(M @ B)
    nb = np.real(np.einsum("ij,ij->j", B.conj(), MB))
    out = np.zeros((A.shape[1], B.shape[1]))
    for group in _clusters(lam_a):
        Ag = A[:, group]
        gram = Ag.conj().T @ np.asarray(M @ Ag)
        try:
            R = np.linalg.cholesky(0.5 * (gram + gram.conj().T)).conj().T  # gram = R^H R
            proj = np.linalg.solve(R.conj().T, Ag.conj().T @ MB)  # Q^H M B, Q = Ag R^-1
        except np.linalg.LinAlgError:  # (numerically) parallel vectors: one at a time
            for i in group:
                a = A[:, i]
                na = np.real(a.conj() @ np.asarray(M @ a))
                out[i] = np.abs(a.conj() @ MB) ** 2 / np.where(na * nb > 0, na * nb, np.inf)
            continue
        value = np.sum(np.abs(proj) ** 2, axis=0) / np.where(nb > 0, nb, np.inf)
        out[group] = np.minimum(value, 1.0)
    return out


def _check_speeds(speeds_rpm) -> np.ndarray:
    try:
        n = np.atleast_1d(np.asarray(speeds_rpm, dtype=float))
    except (TypeError, ValueError):
        raise AnalysisError(f"speeds_rpm={speeds_rpm!r}: expected a 1-D array of speeds "
                            "in rpm") from None
    if n.ndim != 1 or n.size == 0:
        raise AnalysisError(f"speeds_rpm has shape {n.shape}: expected a non-empty 1-D array "
                            "of speeds in rpm")
    if not np.all(np.isfinite(n)):
        raise AnalysisError(f"speeds_rpm contains {float(n[~np.isfinite(n)][0])!r}: speeds must be "
                            "finite")
    if np.any(n < 0):
        raise AnalysisError(f"speeds_rpm contains {float(n[n < 0][0])!r}: speeds must be >= 0 rpm "
                            "(the sense of rotation is set by the speed ratios)")
    if n.size > 1 and np.any(np.diff(n) <= 0):
        k = int(np.flatnonzero(np.diff(n) <= 0)[0])
        raise AnalysisError(f"speeds_rpm must be strictly increasing: {float(n[k])!r} is followed "
                            f"by {float(n[k + 1])!r}")
    return n


class _Tracking:
    """The branches of a sweep, speed by speed: each takes the mode of the new speed whose
    shape is closest (MAC, one-to-one assignment, a small frequency penalty for ties)."""

    def __init__(self, n_speeds, n_modes, M, lat):
        self.M, self.lat, self.n_modes = M, lat, n_modes
        self.lam = np.zeros((n_speeds, n_modes), dtype=complex)
        self.windex = np.zeros((n_speeds, n_modes))
        self.lshare = np.zeros((n_speeds, n_modes))
        self.macs = np.ones((n_speeds, n_modes))
        self.motion = np.empty((n_speeds, n_modes), dtype=object)
        self.prev_U = None

    def step(self, k, res):
        """Assign the modes of ``res`` (speed k) to the branches and record them."""
        U = res.right_vectors
        pick = np.arange(self.n_modes) if self.prev_U is None else self._assign(k, res)
        Uk = U[:, pick]
        self.lam[k] = res.eigenvalues[pick]
        e = np.real(Uk.conj() * np.asarray(self.M @ Uk))
        total = e.sum(axis=0)
        safe = np.where(total > 0, total, 1.0)
        self.lshare[k] = np.where(total > 0, e[self.lat.lateral].sum(axis=0) / safe, 0.0)
        self.windex[k] = _whirl_index(Uk, self.lat)
        self.motion[k] = [res.dominant_motion[p] for p in pick]
        self.prev_U = Uk

    def _assign(self, k, res):
        from scipy.optimize import linear_sum_assignment

        mac = _mac(self.M, self.prev_U, res.right_vectors, self.lam[k - 1])
        f_prev = self.lam[k - 1].imag
        f_new = res.eigenvalues.imag
        scale = np.maximum(np.abs(f_prev), 1e-12 * max(np.abs(f_new).max(), 1.0))
        penalty = 1e-3 * np.abs(f_new[None, :] - f_prev[:, None]) / scale[:, None]
        rows, cols = linear_sum_assignment(-(mac - penalty))
        pick = np.empty(self.n_modes, dtype=int)
        pick[rows] = cols
        self.macs[k] = mac[np.arange(self.n_modes), pick]
        return pick


def _check_options(n_modes, extra_modes, whirl_tol, progress) -> tuple[int, int]:
    """(n_modes, extra_modes) checked, the default of extra_modes filled in."""
    from .modal import check_n_modes

    n_req = check_n_modes(n_modes)
    if n_req is None:
        raise AnalysisError("n_modes='all' is not supported by campbell; give a number")
    if extra_modes is None:
        extra_modes = max(4, n_req // 2)
    if isinstance(extra_modes, bool) or not isinstance(extra_modes, (int, np.integer)) \
            or extra_modes < 0:
        raise AnalysisError(f"extra_modes={extra_modes!r}: must be an int >= 0")
    if isinstance(whirl_tol, bool) or not isinstance(whirl_tol, (int, float)) \
            or not 0 < whirl_tol < 1:
        raise AnalysisError(f"whirl_tol={whirl_tol!r}: must be between 0 and 1")
    if check_progress(progress) is not None:
        raise AnalysisError(f"progress={progress!r}: {check_progress(progress)}")
    return n_req, int(extra_modes)


# ---------------------------------------------------------------- the sweep


def campbell(system, speeds_rpm, n_modes: int = 12, *, reference_shaft: str | None = None,
             speed_ratios: Mapping[str, float] | None = None, extra_modes: int | None = None,
             method: str = "auto", whirl_tol: float = 0.1,
             progress: bool | Callable[[int, int, str], Any] | None = None,
             workers: int | str = 1) -> CampbellResult:
    """Campbell diagram of ``system``: ``n_modes`` branches tracked over ``speeds_rpm``.

    Parameters
    ----------
    system : geardyn.model.System (or an ``AssembledSystem`` that carries its ``system``)
    speeds_rpm : 1-D array
        Speeds of the reference shaft [rpm], >= 0, strictly increasing.
    n_modes : int
        Number of branches (the lowest modes at the first speed).
    reference_shaft : str, optional
        The shaft whose speed ``speeds_rpm`` gives; default the first shaft of the system.
    speed_ratios : mapping shaft -> float, optional
        Override the speed ratios found from the gear meshes (signed; see the module docstring).
    extra_modes : int, optional
        Modes solved beyond ``n_modes`` at every speed so that branches can be followed when
        they move up (default max(4, n_modes // 2)).
    method : "auto" | "dense" | "sparse"
        Eigen-solver path of ``geardyn.modal``.
    whirl_tol : float
        |whirl index| below this is "none" (0 < whirl_tol < 1).
    progress : bool or callable(step, n_steps, message), optional
        True: a progress bar with the time left on standard error (plain lines when it is
        not a terminal); a callable is called after every speed; None or False (default):
        nothing (see :mod:`geardyn._progress`).
    workers : int or "auto"
        Processes that solve the speeds (default 1: this process).  With more, blocks of
        consecutive speeds are solved in worker processes and tracked here afterwards; the
        result equals the serial one to round-off (see
        :mod:`geardyn.analysis._campbell_sweep`).  "auto": up to 4, one per CPU, when speeds
        x DOF >= 80 000 (400 speeds of a 200-DOF model, 8 of a 10 000-DOF one), else 1.
        Scripts that use workers > 1 need the usual ``if __name__ == "__main__":`` guard
        (the workers are started by "spawn").

    Returns a :class:`CampbellResult`; frequencies in Hz, speeds in rpm.
    """
    from geardyn.operators import LinearModel, as_linear_model

    from .modal import frequency_fields

    n = _check_speeds(speeds_rpm)
    n_req, extra_modes = _check_options(n_modes, extra_modes, whirl_tol, progress)

    assembled = as_linear_model(system)
    model = assembled.system
    if isinstance(system, LinearModel) and model is None:
        raise AnalysisError("campbell needs the model's shafts and meshes: pass the "
                            "geardyn.model.System (or an AssembledSystem with .system)")
    if n_req > assembled.n_dof:  # before any array is sized by n_modes
        raise AnalysisError(f"n_modes={n_req}: the model has {assembled.n_dof} free DOFs, "
                            f"so at most {assembled.n_dof} modes")
    if reference_shaft is None:
        reference_shaft = model.shafts[0].name
    ratios = shaft_speed_ratios(model, reference_shaft, speed_ratios)
    effective = dataclasses.replace(assembled, speed_ratios=ratios)
    lat = _lateral_pairs(assembled.dof_map, assembled.M, ratios)
    M = assembled.M

    n_workers = worker_count(workers, n.size, assembled.n_dof)
    track = _Tracking(n.size, n_req, M, lat)
    # the tracking's small products (MAC, assignment) as the solves: single-threaded BLAS
    # (see ._threads: threaded BLAS on a busy 2-core machine made every speed 6x slower)
    with small_problem_blas(2 * assembled.n_dof), \
            reporter(progress, "campbell", "speeds") as report:
        modes = solve_speeds(effective, n, n_req + int(extra_modes), n_req, method, n_workers,
                             lambda done, total: report(done, total, f"{n[done - 1]:g} rpm"))
        for k, res in enumerate(modes):
            track.step(k, res)
    lam, windex, lshare, macs, motion = (track.lam, track.windex, track.lshare, track.macs,
                                         track.motion)

    return CampbellResult(
        speeds_rpm=n,
        **frequency_fields(lam),
        eigenvalues=lam,
        whirl=_labels(windex, lshare, whirl_tol, n),
        whirl_index=windex,
        lateral_share=lshare,
        dominant_motion=motion.astype(str),
        tracking_mac=macs,
        shaft_speed_ratios=ratios,
        reference_shaft=reference_shaft,
        whirl_tol=float(whirl_tol),
        method=modes[-1].method,
    )
