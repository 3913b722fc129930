"""Complex modal analysis of a geared rotor (paper Eqs. 16-23).

>>> import geardyn
>>> res = geardyn.modal(geardyn.examples.saxena2017(), 12)
>>> f, zeta = res                    # damped frequencies [Hz], damping ratios
>>> res.n_rigid_body                 # the torsional rigid-body mode of the gear pair
1
>>> res.dominant_motion[8][:26]      # mode 9 is the mesh mode
'torsional (driving+driven)'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping

import numpy as np

from geardyn.results import ResultMixin, XVar, rad_s_to_rpm, reference_speed

from . import _eigen
from ._derived import derived
from ._inputs import DOF_NAMES, Matrices, shaft_node_count, system_matrices
from ._threads import small_problem_blas
from .errors import AnalysisError

__all__ = ["modal", "ModalResult", "MOTIONS"]

MOTIONS = ("lateral", "torsional", "axial")
_MOTION_OF_DOF = {"x": "axial", "rx": "torsional", "y": "lateral", "z": "lateral",
                  "ry": "lateral", "rz": "lateral"}


def _motion_groups(dof_map) -> dict[tuple[str, str], np.ndarray]:
    groups: dict[tuple[str, str], list[int]] = {}
    for i, (shaft, _node, dof) in enumerate(dof_map.labels):
        groups.setdefault((shaft, _MOTION_OF_DOF[dof]), []).append(i)
    return {k: np.asarray(v) for k, v in groups.items()}


def _energy_shares(M, U, groups) -> dict[tuple[str, str], np.ndarray]:
    """Share of each mode's kinetic energy, Re(conj(u_g) . (M u)_g) / Re(u^H M u).

    Kinetic, not strain energy: M has no coupling between shafts or between lateral, torsional
    and axial DOFs of a shaft, so the shares are a clean partition; the mesh stiffness couples
    lateral and torsional DOFs of both shafts, which would make strain-energy shares ambiguous.
    """
    if U.shape[1] == 0:
        return {k: np.zeros(0) for k in groups}
    e = np.real(U.conj() * np.asarray(M @ U))
    total = e.sum(axis=0)
    return {k: e[idx].sum(axis=0) / total for k, idx in groups.items()}


def _describe(shares: Mapping[tuple[str, str], np.ndarray], j: int) -> str:
    return _descriptions(shares, j + 1)[j]


def _descriptions(shares: Mapping[tuple[str, str], np.ndarray], count: int) -> tuple:
    """The dominant motion of each of the first ``count`` modes, e.g. "torsional
    (driving+driven)", with a secondary motion holding >= 20 % appended."""
    by_motion = {m: sum((v[:count] for (s, mm), v in shares.items() if mm == m),
                        np.zeros(count)) for m in MOTIONS}
    out = []
    for j in range(count):
        energy = {m: float(by_motion[m][j]) for m in MOTIONS}
        ranked = sorted(energy, key=energy.get, reverse=True)
        main = ranked[0]
        shafts = [s for (s, mm), v in shares.items() if mm == main and v[j] >= 0.1 * energy[main]]
        text = f"{main} ({'+'.join(shafts)})"
        if energy[ranked[1]] >= 0.2:
            text += f" with {ranked[1]} {100 * energy[ranked[1]]:.0f} %"
        out.append(text)
    return tuple(out)


@dataclass(frozen=True, eq=False)
class ModalResult(ResultMixin):
    """Result of :func:`modal`.  Modes are indexed from 0 in arrays and ``mode_shape``; the
    tables of ``to_dict``/``to_records`` also carry the 1-based ``mode`` number of the paper.

    Attributes
    ----------
    eigenvalues : complex (m,)
        State-space eigenvalues lambda_r [rad/s] with Im > 0, one per reported mode, in
        ascending order of damped frequency.  The conjugates are implied.
    frequencies_hz : (m,)
        Damped natural frequencies Im(lambda)/2 pi [Hz] (what the paper's tables report).
    natural_frequencies_hz : (m,)
        Undamped natural frequencies |lambda|/2 pi [Hz].
    damping_ratios : (m,)
        -Re(lambda)/|lambda| [-].
    right_vectors, left_vectors : complex (n_dof, m)
        Displacement parts u_r, v_r of psi_r = {lambda u; u}, phi_r = {lambda v; v},
        biorthonormalised: v_r^T (2 lambda_r M + C) u_r = 1 (Phi^T A Psi = I, Phi^T B Psi = Lambda).
        Equal when C + speed*G is symmetric.  Units: m (or rad) per sqrt(kg m^2/s) ... i.e. only
        the products u v^T [m/(N s)] are physical.
    overdamped_eigenvalues : real (p,)
        Real negative eigenvalues [rad/s] of overdamped motions found in the same search; not
        counted in ``n_modes`` and not in ``frequencies_hz``.  Their vectors are
        ``overdamped_right_vectors`` / ``overdamped_left_vectors``.
    n_rigid_body : int
        Number of rigid-body modes (null space of K), reported apart, never as frequencies.
    rigid_body_shapes : real (n_dof, n_rigid_body)
        M-orthonormal rigid-body shapes (N^T M N = I).
    rigid_body_damped : bool
        True when damping acts on the rigid-body motion (then lambda = 0 is semisimple).
    rigid_body_motion : tuple of str
        A description per rigid-body shape, e.g. "torsional (driving+driven)".
    biorthonormality_residuals : (float, float)
        max|Phi^T A Psi - I| and max|Phi^T B Psi - Lambda| / max|lambda| over the computed set
        (stored modes, their conjugates and the overdamped modes).
    eigen_residual : float
        max_r ||(lambda_r^2 M + lambda_r C + K) u_r||_2 / ((|lambda_r|^2 ||M||_F
        + |lambda_r| ||C||_F + ||K||_F) ||u_r||_2), and the same for the left vectors with
        C^T, K^T: the largest backward error over the computed modes (overdamped included).
    eigenvalue_error_bound : float
        Largest first-order estimate of the relative error |d lambda| / |lambda| (componentwise
        condition number times max(backward error, rounding of M, C, K); see
        ``geardyn.analysis._accuracy``).  geardyn refuses (``AccuracyError``) results with
        eigen_residual > 1e-8, a biorthonormality residual > 1e-6 or this bound > 1e-6.
    energy_shares : mapping (shaft, motion) -> (m,) array
        Share of each mode's kinetic energy in motion "lateral" (y, z, ry, rz), "torsional" (rx)
        or "axial" (x) of each shaft; sums to 1 over keys for every mode.
    dominant_motion : tuple of str
        E.g. "torsional (driving+driven)" for the mesh mode; a secondary motion holding >= 20 %
        of the energy is appended ("... with lateral 35 %").
    overdamped_right_vectors, overdamped_left_vectors : real (n_dof, p)
        The vectors of the overdamped motions.
    dof_map : geardyn.assembly.DofMap
        The free DOFs' labels (shaft, node, dof).
    speed : float
        Spin speed of the reference shaft [rad/s].
    method : str
        "dense" or "sparse".
    shift : complex
        The solver's shift [rad/s].
    system : geardyn.model.System or None
        The system, when known.
    linear_model : geardyn.operators.LinearModel
        The assembled model at ``speed`` that the modes belong to.
    spectrum : the solver's raw output (``geardyn.analysis._eigen.Spectrum``), which
        :meth:`frf` reuses.

    Unpacks as ``frequencies_hz, damping_ratios = result``.  Arrays are read-only.
    """

    eigenvalues: np.ndarray
    frequencies_hz: np.ndarray
    natural_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    right_vectors: np.ndarray = field(repr=False)
    left_vectors: np.ndarray = field(repr=False)
    overdamped_eigenvalues: np.ndarray
    overdamped_right_vectors: np.ndarray = field(repr=False)
    overdamped_left_vectors: np.ndarray = field(repr=False)
    n_rigid_body: int
    rigid_body_shapes: np.ndarray = field(repr=False)
    rigid_body_damped: bool
    rigid_body_motion: tuple
    biorthonormality_residuals: tuple
    eigen_residual: float
    eigenvalue_error_bound: float
    energy_shares: Mapping = field(repr=False)
    dominant_motion: tuple = field(repr=False)
    dof_map: Any = field(repr=False)
    speed: float = 0.0
    method: str = "dense"
    shift: complex = 0.0
    system: Any = field(default=None, repr=False, compare=False)
    spectrum: Any = field(default=None, repr=False, compare=False)
    linear_model: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        for name in ("eigenvalues", "frequencies_hz", "natural_frequencies_hz", "damping_ratios",
                     "right_vectors", "left_vectors", "overdamped_eigenvalues",
                     "overdamped_right_vectors", "overdamped_left_vectors", "rigid_body_shapes"):
            getattr(self, name).flags.writeable = False
        for v in self.energy_shares.values():
            v.flags.writeable = False

    @property
    def n_modes(self) -> int:
        return int(self.eigenvalues.size)

    def __iter__(self):
        return iter((self.frequencies_hz, self.damping_ratios))

    def __len__(self) -> int:
        return 2

    def _check_index(self, mode_index) -> int:
        if isinstance(mode_index, bool) or not isinstance(mode_index, (int, np.integer)):
            raise AnalysisError(f"mode_index={mode_index!r}: must be an int")
        if not -self.n_modes <= mode_index < self.n_modes:
            raise AnalysisError(
                f"mode_index={mode_index}: out of range for {self.n_modes} modes (0-based)"
            )
        return int(mode_index) % self.n_modes

    def _shape_over_nodes(self, vec: np.ndarray, shaft: str, dof: str) -> np.ndarray:
        if shaft not in {lab[0] for lab in self.dof_map.labels}:
            raise AnalysisError(f"shaft={shaft!r}: unknown; known: {list(self.dof_map.shaft_names)}")
        if dof not in DOF_NAMES:
            raise AnalysisError(f"dof={dof!r}: use one of {DOF_NAMES}")
        out = np.zeros(shaft_node_count(self.dof_map, shaft, self.system), dtype=vec.dtype)
        for i, (s, node, d) in enumerate(self.dof_map.labels):
            if s == shaft and d == dof:
                out[node] = vec[i]
        return out

    def mode_shape(self, mode_index: int, shaft: str, dof: str, *, normalize: bool = True):
        """Complex shape of mode ``mode_index`` (0-based) along ``shaft`` for ``dof`` ("x", "y",
        "z", "rx", "ry", "rz"), one value per node; restrained nodes give 0.

        ``normalize=True`` divides the whole mode by its translational entry of largest modulus
        (so that entry is 1 + 0j and shapes of different shafts/dofs stay comparable);
        ``normalize=False`` gives the biorthonormalised u_r.
        """
        j = self._check_index(mode_index)
        u = self.right_vectors[:, j]
        if normalize:
            trans = np.array([lab[2] in ("x", "y", "z") for lab in self.dof_map.labels])
            pool = u[trans] if np.any(trans) and np.abs(u[trans]).max() > 0 else u
            u = u / pool[np.argmax(np.abs(pool))]
        return self._shape_over_nodes(u, shaft, dof)

    def rigid_body_shape(self, index: int, shaft: str, dof: str) -> np.ndarray:
        """Real rigid-body shape ``index`` (0-based) along ``shaft`` for ``dof``, M-normalised."""
        if not 0 <= index < self.n_rigid_body:
            raise AnalysisError(f"index={index!r}: there are {self.n_rigid_body} rigid-body modes")
        return self._shape_over_nodes(self.rigid_body_shapes[:, index], shaft, dof)

    def energy_share(self, mode_index: int) -> dict[tuple[str, str], float]:
        """{(shaft, motion): share} of the kinetic energy of one mode (0-based index)."""
        j = self._check_index(mode_index)
        return {k: float(v[j]) for k, v in self.energy_shares.items()}

    def frf(self, frequencies_hz, inputs, outputs, kind: str = "receptance", *,
            residual: bool = True):
        """FRFs by modal superposition from these modes: :func:`geardyn.analysis.frf.frf_from_modes`."""
        from .frf import frf_from_modes

        return frf_from_modes(self, frequencies_hz, inputs, outputs, kind, residual=residual)

    def to_dict(self) -> dict[str, list]:
        """Column-oriented table of the reported modes (plain lists; ``pandas.DataFrame(d)`` works)."""
        lam = self.eigenvalues
        d = {
            "mode": list(range(1, self.n_modes + 1)),
            "frequency_hz": self.frequencies_hz.tolist(),
            "natural_frequency_hz": self.natural_frequencies_hz.tolist(),
            "damping_ratio": self.damping_ratios.tolist(),
            "eigenvalue_real": lam.real.tolist(),
            "eigenvalue_imag": lam.imag.tolist(),
            "dominant_motion": list(self.dominant_motion),
        }
        for (shaft, motion), v in self.energy_shares.items():
            d[f"share_{shaft}_{motion}"] = v.tolist()
        return d

    def to_records(self) -> list[dict]:
        """One dict per reported mode (same keys as :meth:`to_dict`)."""
        d = self.to_dict()
        return [{k: v[j] for k, v in d.items()} for j in range(self.n_modes)]

    def to_pandas(self):
        """The :meth:`to_dict` table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_pandas() needs pandas; use to_dict() or to_records()") from None
        return pd.DataFrame(self.to_dict()).set_index("mode")

    def summary(self) -> str:
        """A readable table of the modes."""
        lines = [f"{self.n_modes} modes ({self.method}), {self.n_rigid_body} rigid-body, "
                 f"speed {self.speed:g} rad/s"]
        for j in range(self.n_modes):
            lines.append(f"{j + 1:4d} {self.frequencies_hz[j]:12.3f} Hz  zeta "
                         f"{self.damping_ratios[j]:.2e}  {self.dominant_motion[j]}")
        return "\n".join(lines)

    # ------------------------------------------------ common result shape (geardyn.results)

    _PLOT = ("geardyn.plotting.modes", "plot_mode_shape")
    _TABLE_INDEX = ("mode",)

    @property
    def speed_rpm(self) -> float:
        """``speed`` in rpm: the reference shaft's spin speed (``speed`` is in rad/s)."""
        return float(rad_s_to_rpm(self.speed))

    def plot(self, mode_index: int | None = None, **kwargs):
        """Shape of mode ``mode_index`` (0-based; or ``mode=`` its 1-based number) along the
        shafts, lateral by default (``plane="torsion"``, ``"axial"``):
        :func:`geardyn.plotting.modes.plot_mode_shape` (keywords passed on)."""
        if self.system is None:
            kwargs.setdefault("shafts", tuple(self.dof_map.shaft_names))
        if mode_index is None and "mode" not in kwargs:
            mode_index = 0
        return super().plot(mode_index, **kwargs)

    def _xarray_parts(self):
        lam, m = self.eigenvalues, ("mode",)
        shafts = tuple(dict.fromkeys(s for s, _ in self.energy_shares))
        share = np.zeros((len(shafts), len(MOTIONS), self.n_modes))
        for (shaft, motion), v in self.energy_shares.items():
            share[shafts.index(shaft), MOTIONS.index(motion)] = v
        data_vars = {
            "frequency_hz": XVar(m, self.frequencies_hz, "Hz", "damped natural frequency"),
            "natural_frequency_hz": XVar(m, self.natural_frequencies_hz, "Hz",
                                         "undamped natural frequency"),
            "damping_ratio": XVar(m, self.damping_ratios, "1", "damping ratio"),
            "eigenvalue_real": XVar(m, lam.real, "rad/s", "real part of the eigenvalue"),
            "eigenvalue_imag": XVar(m, lam.imag, "rad/s", "imaginary part of the eigenvalue"),
            "dominant_motion": XVar(m, np.array(self.dominant_motion, dtype=str), "",
                                    "dominant motion"),
            "energy_share": XVar(("shaft", "motion", "mode"), share, "1",
                                 "share of the mode's kinetic energy"),
        }
        coords = {
            "mode": XVar(m, np.arange(1, self.n_modes + 1), "1",
                         "mode number from 1, ascending damped frequency"),
            "shaft": XVar(("shaft",), np.array(shafts, dtype=str), "", "shaft"),
            "motion": XVar(("motion",), np.array(MOTIONS), "", "kind of motion"),
        }
        attrs = {"speed_rad_s": float(self.speed), "speed_rpm": self.speed_rpm,
                 "method": self.method, "n_rigid_body": self.n_rigid_body}
        return data_vars, coords, attrs


def _rigid_motion(M, N, groups) -> tuple:
    shares = _energy_shares(M, N.astype(complex), groups)
    return _descriptions(shares, N.shape[1])


def frequency_fields(lam: np.ndarray) -> dict[str, np.ndarray]:
    """Damped Im(λ)/2π and undamped |λ|/2π frequencies [Hz] and damping ratios −Re(λ)/|λ|."""
    absl = np.abs(lam)
    return {"frequencies_hz": lam.imag / (2 * np.pi),
            "natural_frequencies_hz": absl / (2 * np.pi),
            "damping_ratios": -lam.real / absl}


def result_from_spectrum(sp: _eigen.Spectrum, mats: Matrices) -> ModalResult:
    osc = sp.lam.imag > 0
    order = np.argsort(sp.lam[osc].imag, kind="stable")
    lam = sp.lam[osc][order]
    U, V = sp.U[:, osc][:, order], sp.V[:, osc][:, order]
    groups = derived(mats, "motion_groups", lambda: _motion_groups(mats.dof_map))
    shares = _energy_shares(mats.M, U, groups)
    return ModalResult(
        eigenvalues=lam,
        **frequency_fields(lam),
        right_vectors=U,
        left_vectors=V,
        overdamped_eigenvalues=sp.lam[~osc].real,
        overdamped_right_vectors=sp.U[:, ~osc].real,
        overdamped_left_vectors=sp.V[:, ~osc].real,
        n_rigid_body=int(sp.rigid.shape[1]),
        rigid_body_shapes=sp.rigid,
        rigid_body_damped=sp.rigid_kind == "damped",
        rigid_body_motion=_rigid_motion(mats.M, sp.rigid, groups),
        biorthonormality_residuals=sp.residuals,
        eigen_residual=sp.accuracy.eigen_residual,
        eigenvalue_error_bound=sp.accuracy.error_bound,
        energy_shares=MappingProxyType(shares),
        dominant_motion=_descriptions(shares, lam.size),
        dof_map=mats.dof_map,
        speed=mats.speed,
        method=sp.method,
        shift=sp.shift,
        system=mats.system,
        spectrum=sp,
        linear_model=mats,
    )


def check_n_modes(n_modes, argname: str = "n_modes"):
    if isinstance(n_modes, str) and n_modes == "all":
        return None
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)):
        raise AnalysisError(f"{argname}={n_modes!r}: must be a positive int or 'all'")
    if n_modes < 1:
        raise AnalysisError(f"{argname}={n_modes!r}: must be >= 1")
    return int(n_modes)


def modal(system, n_modes: int | str = 12, *, speed: float | None = None, method: str = "auto",
          target_hz: float | None = None, shift: float | None = None,
          rigid_tol: float = 1e-3, speed_rpm: float | None = None,
          reuse: "ModalResult | None" = None) -> ModalResult:
    """Complex modes of M q'' + (C + speed G) q' + K q = f.

    Parameters
    ----------
    system : geardyn.model.System or geardyn.assembly.AssembledSystem
        Assembled here if it is a ``System``.
    n_modes : int or "all"
        Number of oscillatory (Im lambda > 0) flexible modes to report: the ones of lowest
        undamped natural frequency |lambda| (or nearest ``target_hz``).  Rigid-body and
        overdamped modes are reported apart and not counted.
    speed : float, optional
        Spin speed Omega [rad/s] of the reference (first) shaft (default 0); every other
        shaft turns at its gear ratio (``AssembledSystem.speed_ratios``; the driven shaft of
        a pair turns the other way).  ``geardyn.campbell`` sweeps it and can change the
        reference.
    speed_rpm : float, optional
        The same speed in rpm (Omega = speed_rpm * 2 pi / 60), as ``geardyn.campbell`` takes
        it; give ``speed`` or ``speed_rpm``, not both.  The result has both.
    method : "auto" | "dense" | "sparse"
        "dense": every eigenvalue of the standard state-space form by LAPACK (exact, O(n^3)).
        "sparse": ARPACK shift-invert on (S - sigma I)^-1, one sparse LU of
        K + sigma C + sigma^2 M, real arithmetic for the lowest modes.  "auto" takes the
        sparse path unless the system is small (<= 60 dofs) or n_modes >= a third of the modes.
    target_hz : float, optional
        Report the modes whose natural frequency is nearest this [Hz] (complex shift).
    shift : float, optional
        Magnitude s [rad/s] of the real shift sigma = -s; default 1 % of sqrt(min K_ii/M_ii).
    rigid_tol : float
        A mode is rigid when its frequency is below rigid_tol * s [rad/s].
    reuse : ModalResult, optional
        The result of a previous case of a sweep over the same assembled model (e.g.
        ``modal(model.at(k_mesh=k), 12, reuse=previous)``).  What does not change between the
        cases is taken from it instead of recomputed: the rigid-body basis, when
        :meth:`geardyn.operators.LinearModel.same_null_space_as` proves that K has the same
        null space (otherwise it is searched for again); and on the sparse path its modes
        start the eigen-solve (each refined by residual inverse iteration,
        :mod:`geardyn.analysis._eigen_warm`, with ARPACK as the fallback).  The result is the
        one a fresh call gives, to round-off, and passes the same accuracy checks.

    Overdamped (real) eigenvalues found among the lowest are returned in
    ``overdamped_eigenvalues``; if fewer than ``n_modes`` oscillatory modes exist the call fails.
    """
    n_req = check_n_modes(n_modes)
    if target_hz is not None and not (np.isfinite(target_hz) and target_hz >= 0):
        raise AnalysisError(f"target_hz={target_hz!r}: must be a finite frequency >= 0 Hz")
    if not (np.isfinite(rigid_tol) and rigid_tol > 0):
        raise AnalysisError(f"rigid_tol={rigid_tol!r}: must be > 0")
    # neither given: the model's own speed (a LinearModel made with at(speed=...); else 0)
    speed = None if speed is None and speed_rpm is None else \
        reference_speed(speed, speed_rpm, "modal")
    mats = system_matrices(system, speed)
    rigid = _reusable_rigid_modes(reuse, mats)
    with small_problem_blas(2 * mats.n):
        sp = _eigen.solve(mats, n_req, method, shift=shift, target_hz=target_hz,
                          rigid_tol=rigid_tol, rigid=rigid,
                          warm=None if reuse is None else reuse.spectrum)
        return result_from_spectrum(sp, mats)


def _reusable_rigid_modes(reuse, mats) -> np.ndarray | None:
    """The rigid-body basis of ``reuse`` when it is certainly that of ``mats`` too, else None."""
    if reuse is None:
        return None
    if not isinstance(reuse, ModalResult):
        raise AnalysisError(f"reuse={reuse!r}: must be a ModalResult of a previous case, not "
                            f"{type(reuse).__name__}")
    previous = reuse.linear_model
    if previous is None or not mats.same_null_space_as(previous):
        return None
    return reuse.rigid_body_shapes
