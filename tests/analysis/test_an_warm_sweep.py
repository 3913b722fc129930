"""Warm-started sweeps (modal(..., reuse=previous), analysis._eigen_warm) and Campbell diagrams
solved in worker processes (analysis._campbell_sweep).

The reference in every test is the cold solve of the same matrices (ARPACK shift-invert from a
fixed start vector, then the same accuracy checks): an independent computation of the same
eigenpairs, by another algorithm (on the fine mesh its torsion modes are polished by the same
residual inverse iteration, from ARPACK's values).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AnalysisError
from geardyn.analysis._eigen_warm import _COLD_EVERY
from geardyn.analysis.campbell import campbell
from geardyn.assembly import assemble

RPM = 2 * np.pi / 60


@pytest.fixture(scope="module")
def reducer():
    """The packaged 23/61 x 25/73 reducer: tabulated, cross-coupled bearings (a non-symmetric
    K that changes with speed) and gyroscopic C."""
    return assemble(geardyn.examples.two_stage_reducer())


def _mac(a, b):
    """The modal assurance criterion of each column of a with the same column of b."""
    return np.abs(np.sum(a.conj() * b, axis=0)) ** 2 / (
        np.sum(np.abs(a) ** 2, axis=0) * np.sum(np.abs(b) ** 2, axis=0))


def _chain(model, speeds_rpm, n_modes=18):
    out, previous = [], None
    for rpm in speeds_rpm:
        previous = geardyn.modal(model, n_modes, speed=rpm * RPM, reuse=previous)
        out.append(previous)
    return out


def test_warm_chain_equals_cold_solves_on_a_non_symmetric_model(reducer):
    """2 rpm steps at 400-440 rpm: most cases are refined warm, and every one equals the cold
    solve of its own speed (eigenvalues to 1e-10, the vectors' MAC to 1 - 1e-10), with backward
    errors below 1e-10 and biorthonormality residuals below 1e-7 (the threshold is 1e-6)."""
    speeds = 400.0 + 2.0 * np.arange(21)
    chain = _chain(reducer, speeds)
    warm = [r.spectrum.warm_cases > 0 for r in chain]
    assert sum(warm) >= 15  # the first is cold; the 17th is cold by rule
    for rpm, res in zip(speeds, chain):
        fresh = geardyn.modal(reducer, 18, speed=rpm * RPM)
        np.testing.assert_allclose(res.eigenvalues, fresh.eigenvalues, rtol=1e-10)
        assert _mac(res.right_vectors, fresh.right_vectors).min() > 1 - 1e-10
        assert res.eigen_residual < 1e-10
        # warm vectors stop at backward errors <= _WARM_TOL: biorthonormal to ~1e-8 (cold ~1e-10)
        assert max(res.biorthonormality_residuals) < 1e-7


def test_a_cold_solve_at_least_every_cold_every_cases(reducer):
    """The rule that lets a mode entering the wanted set from outside be found: after
    _COLD_EVERY consecutive warm cases the next one is solved cold (warm_cases back to 0),
    while one case earlier a warm refinement is still allowed.  The counts are set on the
    previous result, so the test does not hang on how many cases happen to refine warm."""
    b = 1001.0 * RPM
    _, second = _chain(reducer, [999.0, 1000.0])
    assert second.spectrum.warm_cases == 1  # 1 rpm apart: refined warm

    def aged(result, count):
        return dataclasses.replace(result, spectrum=dataclasses.replace(result.spectrum,
                                                                        warm_cases=count))

    late = geardyn.modal(reducer, 18, speed=b, reuse=aged(second, _COLD_EVERY - 1))
    assert late.spectrum.warm_cases == _COLD_EVERY
    due = geardyn.modal(reducer, 18, speed=b, reuse=aged(second, _COLD_EVERY))
    assert due.spectrum.warm_cases == 0 and due.spectrum.refine_state is None
    np.testing.assert_allclose(late.eigenvalues, due.eigenvalues, rtol=1e-10)


def test_degenerate_pairs_at_rest_fall_back_to_cold_and_stay_right():
    """At 0 rpm the paper rotor's y and z modes are near-equal pairs whose basis the solver
    picks arbitrarily; a small speed splits them and turns their vectors into whirling
    combinations, which residual inverse iteration with one factor per member cannot sort
    out: at 1 rpm those modes stay at backward errors ~1e-8 for _MAX_STEPS steps, and the
    cold solve answers; once split, the pairs move apart and are refined warm.  Every result
    equals a fresh cold solve of its own speed (eigenvalues to 1e-10, MAC to 1 - 1e-10)."""
    system = geardyn.examples.saxena2017()
    model = assemble(system)
    speeds = [0.0, 1.0, 2.0, 3.0]
    chain = _chain(model, speeds, n_modes=12)
    assert [r.spectrum.warm_cases for r in chain][:2] == [0, 0]
    assert chain[-1].spectrum.warm_cases > 0
    for rpm, res in zip(speeds, chain):
        fresh = geardyn.modal(model, 12, speed=rpm * RPM)
        np.testing.assert_allclose(res.eigenvalues, fresh.eigenvalues, rtol=1e-10)
        assert _mac(res.right_vectors, fresh.right_vectors).min() > 1 - 1e-10


def test_two_modes_caught_by_one_eigenvalue_are_refused():
    """The swap guard alone (_moved_too_far): two starts 1 apart that both end at the same
    value are refused, as is a mode that ends nearer another's start; two modes moving apart
    by up to their gap are accepted."""
    from geardyn.analysis._eigen_warm import _moved_too_far

    tau = np.array([10.0 + 100j, 11.0 + 100j, 30.0 + 200j])
    assert _moved_too_far(tau, np.array([10.5 + 100j, 10.5 + 100j, 30 + 200j]))
    assert _moved_too_far(tau, np.array([10.0 + 100j, 10.2 + 100j, 30 + 200j]) + [0.8, 0, 0])
    assert not _moved_too_far(tau, np.array([9.5 + 100j, 11.5 + 100j, 30 + 200j]))
    double = np.array([1.0 + 1000j, 1.0 + 1000j])  # equal starts: rounding moves pass
    assert not _moved_too_far(double, double + np.array([1e-9, -1e-9]))
    assert _moved_too_far(double, double + np.array([1e-3, -1e-3]))


def test_campbell_in_two_worker_processes_equals_the_serial_sweep(reducer):
    """60 speeds = two blocks of 30 (split evenly): the same branches as the serial sweep
    (each block's first speed is solved cold there, warm here: round-off apart)."""
    speeds = np.linspace(0.0, 1200.0, 60)
    serial = campbell(geardyn.examples.two_stage_reducer(), speeds, 6)
    parallel = campbell(geardyn.examples.two_stage_reducer(), speeds, 6, workers=2)
    np.testing.assert_allclose(parallel.eigenvalues, serial.eigenvalues, rtol=1e-10)
    np.testing.assert_array_equal(parallel.whirl, serial.whirl)


@pytest.mark.parametrize("workers", [0, -1, 1.5, "many", True])
def test_bad_worker_counts_are_refused(workers):
    with pytest.raises(AnalysisError, match="workers="):
        campbell(geardyn.examples.saxena2017(), [0.0, 100.0], 4, workers=workers)


def test_auto_worker_count_follows_the_work(monkeypatch):
    """"auto" starts workers when speeds x DOF >= 80 000 (a worker's ~1 s start-up is then a
    small share), one per CPU up to 4 and at most one per 8 speeds."""
    from geardyn.analysis import _campbell_sweep as sweep

    monkeypatch.setattr(sweep.os, "cpu_count", lambda: 8)
    assert sweep.worker_count("auto", 20, 186) == 1  # 3 720: a small model's short sweep
    assert sweep.worker_count("auto", 1500, 186) == 4
    assert sweep.worker_count("auto", 20, 10250) == 2  # 8 speeds per worker at least
    assert sweep.worker_count("auto", 4, 100_000) == 1
    assert sweep.worker_count(3, 20, 186) == 3  # an explicit count is kept


def test_starts_are_extrapolated_linearly_in_speed():
    """_extrapolated: eigenvalues through the two previous cases to the new speed (a line is
    reproduced exactly), vectors phase-aligned before (a vector that only changed its phase
    extrapolates to itself), and the plain previous modes when the step is not forward."""
    from geardyn.analysis._eigen_warm import RefineState, _extrapolated

    rng = np.random.default_rng(0)
    u = rng.standard_normal((6, 1)) + 1j * rng.standard_normal((6, 1))
    u /= np.linalg.norm(u)
    lam_b, lam_k = np.array([1.0 + 10j]), np.array([1.5 + 11j])
    state = RefineState((lam_b, u * 1j, u * 1j), (10.0, 20.0))
    lam, U, V = _extrapolated(lam_k, u, u, state, 40.0)  # two steps ahead
    np.testing.assert_allclose(lam, [2.5 + 13j], rtol=1e-15)
    assert abs(abs(np.vdot(U[:, 0], u[:, 0])) - 1) < 1e-14
    lam2, U2, _ = _extrapolated(lam_k, u, u, state, 15.0)  # backwards: no extrapolation
    assert lam2 is lam_k and U2 is u


@pytest.mark.slow
def test_warm_sweep_of_a_fine_mesh_equals_cold_solves():
    """The paper rotor at 1024 elements per shaft (10 250 DOF), 18 modes at 6000..6600 rpm: the
    speeds after the first are refined warm (the third and fourth from extrapolated starts),
    and each equals the cold ARPACK solve of its own speed within the two results' own error
    bounds (their sum, ~1.6e-8 at this mesh; measured 1.5e-10)."""
    model = assemble(geardyn.examples.saxena2017(n_elements=1024))
    speeds = [6000.0, 6200.0, 6400.0, 6600.0]
    chain = _chain(model, speeds)
    assert [r.spectrum.warm_cases for r in chain] == [0, 1, 2, 3]
    for rpm, res in zip(speeds, chain):
        fresh = geardyn.modal(model, 18, speed=rpm * RPM)
        tol = res.eigenvalue_error_bound + fresh.eigenvalue_error_bound
        assert np.max(np.abs(res.eigenvalues - fresh.eigenvalues) / np.abs(fresh.eigenvalues)) \
            <= tol


@pytest.mark.parametrize("total, workers, sizes", [
    (9, 4, [3, 2, 2, 2]), (10, 4, [3, 3, 2, 2]), (101, 2, [34, 34, 33]), (20, 2, [10, 10]),
    (3, 4, [1, 1, 1])])
def test_speeds_are_split_into_equal_blocks_one_per_worker_at_least(monkeypatch, total, workers,
                                                                    sizes):
    """Blocks of at most _BLOCK (50) speeds, at least one per worker, sizes differing by one at
    most, in speed order (the pool is replaced by a serial map of the same tasks)."""
    from geardyn.analysis import _campbell_sweep as sweep

    class SerialPool:
        def __init__(self, *args, **kwargs):
            pass

        def imap_unordered(self, fn, tasks):
            return map(fn, tasks)

        def close(self):
            pass

        def join(self):
            pass

    class Context:
        Pool = SerialPool

    import multiprocessing

    monkeypatch.setattr(multiprocessing, "get_context", lambda method: Context)
    seen = []
    monkeypatch.setattr(sweep, "solve_block", lambda model, speeds, *rest: seen.append(
        speeds.tolist()) or [float(x) for x in speeds])
    speeds = np.arange(float(total))
    out = sweep.solve_speeds(None, speeds, 18, 12, "auto", workers, lambda done, total: None)
    assert [len(b) for b in seen] == sizes
    assert out == speeds.tolist()


def test_no_start_is_extrapolated_across_the_real_axis():
    """A heavily damped mode whose frequency falls would be extrapolated below the real axis,
    and its start would lead to the conjugate eigenvalue (found by the review of this code on a
    3-DOF pencil); the modes are then not extrapolated at all."""
    from geardyn.analysis._eigen_warm import RefineState, _extrapolated

    u = np.ones((3, 1), dtype=complex) / np.sqrt(3)
    lam_b, lam_k = np.array([-1.0 + 0.3j]), np.array([-1.1 + 0.1j])
    state = RefineState((lam_b, u, u), (0.0, 1.0))
    lam, U, _ = _extrapolated(lam_k, u, u, state, 2.0)  # would be -1.2 - 0.1j
    assert lam is lam_k and U is u
