"""Polishing: the modes of a sparse result that fail their accuracy checks are refined by
residual inverse iteration at their own eigenvalues (``_eigen._polished_spectrum``) before the
result is refused.

Found in issue 9's benchmark: the paper's model at 1024 elements per shaft (10 250 DOF) had
``modal(18)`` (a Campbell diagram's 12 branches and their pool) refused, estimated relative
eigenvalue error 1.1e-6 > 1e-6.  The cause was not conditioning but ARPACK's tolerance: it is
relative to the shift-inverted eigenvalue 1 / (lambda - sigma), so the torsion modes at
~6.4 kHz, far above the shift, came out with local backward errors ~5e-12 where the bending
modes had 1e-14; their condition number ~2e5 turned that into the bound.
"""

from __future__ import annotations

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AccuracyError, _eigen
from geardyn.analysis._accuracy import MAX_ERROR_BOUND, mode_accuracy
from geardyn.analysis._eigen_warm import polish_modes
from geardyn.analysis._inputs import system_matrices


def _relative(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)) / np.abs(np.asarray(b))


def test_polish_restores_perturbed_modes_to_the_cold_solution():
    """Expected values: the cold sparse solution of the paper's model itself (backward errors
    ~1e-16).  Two of its modes, their right and left vectors perturbed by 1e-5 noise and their
    eigenvalues by 1e-6, come back to it within the solver's own error bound, with backward
    errors at rounding level; the other modes are untouched."""
    mats = system_matrices(geardyn.examples.saxena2017(), 300.0)
    sp = _eigen.solve(mats, 12, method="sparse")
    rng = np.random.default_rng(3)
    lam, U, V = sp.lam.copy(), sp.U.copy(), sp.V.copy()
    cols = np.array([4, 9])
    for X in (U, V):
        X[:, cols] += 1e-5 * np.abs(X[:, cols]).max() * rng.standard_normal((X.shape[0], 2))
    lam[cols] *= 1 + 1e-6
    polished = polish_modes(mats, lam, U, V, False, cols)
    assert polished is not None
    lam2, U2, V2 = polished
    assert _relative(lam2[cols], sp.lam[cols]).max() <= max(1e-12, sp.accuracy.error_bound)
    untouched = np.setdiff1d(np.arange(lam.size), cols)
    assert np.array_equal(lam2[untouched], lam[untouched])
    eta, _ = mode_accuracy(mats, lam2, U2, V2, same_vectors=False)
    assert eta[cols].max() <= 1e-14


def test_polish_finds_the_mode_at_its_own_eigenvalue_from_a_wrong_start():
    """Mode 8 started from mode 9's vectors (its own eigenvalue kept): the factor at its own
    eigenvalue makes the iteration find mode 8 again (the first correction, rounding amplified
    by P(lambda_8)^-1, points along mode 8), never a copy of mode 9, which would be refused by
    the swap guard.  Expected values: the cold solve's own modes."""
    mats = system_matrices(geardyn.examples.saxena2017(), 0.0)
    sp = _eigen.solve(mats, 12, method="sparse")
    U, V = sp.U.copy(), sp.V.copy()
    U[:, 8], V[:, 8] = sp.U[:, 9], sp.V[:, 9]
    polished = polish_modes(mats, sp.lam.copy(), U, V, False, np.array([8]))
    assert polished is not None
    assert _relative(polished[0][8], sp.lam[8]) <= 1e-10
    mac = abs(np.vdot(polished[1][:, 8], sp.U[:, 8])) ** 2 / (
        np.vdot(polished[1][:, 8], polished[1][:, 8]).real * np.vdot(sp.U[:, 8], sp.U[:, 8]).real)
    assert mac > 1 - 1e-10


@pytest.mark.slow
def test_fine_mesh_pool_of_a_campbell_diagram_is_accepted_after_polishing(monkeypatch):
    """The issue 9 case (10 250 DOF, 18 modes).  Without polishing it is refused; with it every
    mode passes and the polished ones equal an independent solve: ARPACK with a complex shift
    at each polished mode's own frequency (``target_hz``), where that mode is the dominant one
    of the shift-inverted operator, within the two results' own error bounds."""
    model = geardyn.assemble(geardyn.examples.saxena2017(n_elements=1024))
    plain = _eigen._polished_spectrum
    monkeypatch.setattr(_eigen, "_polished_spectrum", lambda p, found: (found, []))
    with pytest.raises(AccuracyError, match="estimated relative eigenvalue error"):
        geardyn.modal(model, 18)
    monkeypatch.setattr(_eigen, "_polished_spectrum", plain)
    res = geardyn.modal(model, 18)
    assert res.eigenvalue_error_bound <= MAX_ERROR_BOUND
    mats = system_matrices(model, 0.0)
    _, bound = mode_accuracy(mats, res.spectrum.lam, res.spectrum.U, res.spectrum.V, False)
    torsion = np.flatnonzero(np.abs(res.spectrum.lam) / (2 * np.pi) > 6300)[:2]  # 6.41, 6.45 kHz
    for j in torsion:
        lam = res.spectrum.lam[j]
        ref = geardyn.modal(model, 1, target_hz=abs(lam) / (2 * np.pi))
        tol = 10 * (bound[j] + ref.eigenvalue_error_bound)
        assert _relative(lam, ref.eigenvalues[0]) <= tol


@pytest.mark.slow
def test_polishing_keeps_the_double_eigenvalues_of_a_finer_mesh():
    """At 2500 elements per shaft (25 010 DOF) the y and z bending pairs at rest are equal to
    ~1e-11 and every mode of the 18 is above 1/100 of the threshold, so all are polished; the
    members of a pair, refined each at its own eigenvalue, move by rounding only and both stay
    (the swap guard's floor, _eigen_warm._MOVE_FLOOR).  Expected values: the cold solve's own
    eigenvalues, which polishing may move only within their error bound."""
    model = geardyn.assemble(geardyn.examples.saxena2017(n_elements=2500))
    seen = []  # the unpolished eigenvalues
    plain = _eigen._polished_spectrum

    def spy(p, found):
        seen.append(found[0].copy())
        return plain(p, found)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(_eigen, "_polished_spectrum", spy)
        res = geardyn.modal(model, 18)
    assert len(seen) == 1
    assert res.eigenvalue_error_bound <= MAX_ERROR_BOUND
    assert _relative(res.spectrum.lam, seen[0]).max() <= 1e-6
    pairs = np.abs(np.diff(res.spectrum.lam)) <= 1e-9 * np.abs(res.spectrum.lam[1:])
    assert pairs.sum() >= 2  # the two y/z bending pairs near 3.24 and 3.29 kHz are kept
