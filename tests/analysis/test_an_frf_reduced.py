"""Tests of the reduced (multi-point Krylov) FRF, geardyn.frf(..., method="reduced").

References are independent computations of the same matrices: the dense eigen-solve of every
mode (n_modes="all", which treats the rigid-body mode analytically, so it is exact from 1 Hz)
and the direct sparse solve (one LU per frequency; from 20 Hz, below which the rigid torsion
mode makes K - omega^2 M so ill-conditioned that the direct solve itself loses digits).
The references are not exact either: on the paper's model the every-mode sum and the direct
solve differ by up to 5e-9 from 20 Hz, and at 1 Hz the every-mode sum and the reduced model
(which interpolates the refined full solve there) by 1.1e-8.  So a deviation below
REF_FLOOR = 2e-8 says nothing; the estimate is tested against deviations above it (loose
rtol), where it must be an upper bound.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AnalysisError
from geardyn.analysis import _frf_reduced
from geardyn.analysis.errors import AccuracyError, ReductionError

REF_FLOOR = 2e-8
IN = [("driving", 5, "y"), ("driving", 8, "rx")]
OUTS = [("driving", 4, "y"), ("driven", 8, "y"), ("driving", 8, "rx")]


def deviation(H, ref):
    """max |H - ref| over frequency relative to max |ref|, largest over the pairs: the norm
    of the method's error estimate."""
    return float((np.abs(H - ref).max(axis=0) / np.abs(ref).max(axis=0)).max())


@pytest.fixture(scope="module")
def paper():
    return geardyn.assemble(geardyn.examples.saxena2017())


@pytest.fixture(scope="module")
def refined():
    """The paper's rotor with 64 elements per shaft (650 DOF)."""
    return geardyn.assemble(geardyn.examples.saxena2017(n_elements=64))


def test_paper_model_equals_every_mode_sum(paper):
    """Reference: the modal sum over every mode (dense eigen-solve), exact from 1 Hz."""
    f = np.linspace(1.0, 8000.0, 800)
    red = geardyn.frf(paper, f, IN, OUTS, method="reduced")
    ref = geardyn.frf(paper, f, IN, OUTS, n_modes="all")
    dev = deviation(red.H, ref.H)
    assert red.method == "reduced" and red.error_estimate <= 1e-6
    assert dev <= 1e-6
    assert dev <= red.error_estimate + REF_FLOOR
    assert red.basis_size < paper.n_dof and len(red.expansion_frequencies_hz) >= 3
    assert all(1.0 <= p <= 8000.0 for p in red.expansion_frequencies_hz)


def test_refined_model_equals_direct_solve(refined):
    """Reference: the direct solve at every 5th frequency, from 20 Hz (see the module)."""
    f = np.linspace(20.0, 8000.0, 1000)
    ins, outs = [("driving", 20, "y"), ("driving", 32, "rx")], [("driven", 16, "y"),
                                                                  ("driving", 32, "rx")]
    red = geardyn.frf(refined, f, ins, outs, method="reduced")
    ref = geardyn.frf(refined, f[::5], ins, outs, method="direct")
    dev = deviation(red.H[::5], ref.H)
    assert dev <= 1e-6
    # factor 10 and 1e-8: the direct solve's own accuracy near the rigid mode (a refinement
    # step moves it by ~1e-8 at 20 Hz here)
    assert dev <= 10 * red.error_estimate + 1e-8


@pytest.mark.parametrize("rtol", [1e-2, 1e-3, 1e-4])
def test_estimate_bounds_the_error_of_a_loose_model(paper, rtol):
    """With a loose rtol the model stops early and its error is well above the references'
    floor: there the estimate must bound it (reference: every mode, dense)."""
    f = np.linspace(1.0, 8000.0, 500)
    ref = geardyn.frf(paper, f, IN, OUTS, n_modes="all")
    red = geardyn.frf(paper, f, IN, OUTS, method="reduced", rtol=rtol)
    assert red.error_estimate <= rtol
    assert deviation(red.H, ref.H) <= red.error_estimate + REF_FLOOR


def test_refined_2570_dof_model_equals_direct_solve():
    """The paper's rotor at 256 elements per shaft (2570 DOF), 2000 points: reduced against
    the direct solve at every 50th frequency (from 20 Hz), relative to the reduced FRF's own
    peak over all 2000 points (the subset misses the resonance peaks).  The default takes
    the reduced method here (cost model) and gives the same."""
    model = geardyn.assemble(geardyn.examples.saxena2017(n_elements=256))
    f = np.linspace(20.0, 8000.0, 2000)
    ins, outs = [("driving", 80, "y")], [("driving", 64, "y"), ("driven", 128, "y")]
    red = geardyn.frf(model, f, ins, outs, method="reduced")
    ref = geardyn.frf(model, f[::50], ins, outs, method="direct")
    peak = np.abs(red.H).max(axis=0)
    dev = float((np.abs(red.H[::50] - ref.H).max(axis=0) / peak).max())
    assert dev <= 1e-6 and dev <= red.error_estimate + REF_FLOOR
    default = geardyn.frf(model, f, ins, outs)
    assert default.method == "reduced" and np.array_equal(default.H, red.H)


def test_tight_rtol(paper):
    """rtol = 1e-9: the reduced model agrees with the direct solve (from 20 Hz) to 1e-9, and
    takes at least the basis of the default."""
    f = np.linspace(20.0, 8000.0, 500)
    ref = geardyn.frf(paper, f[::4], IN, OUTS, method="direct")
    tight = geardyn.frf(paper, f, IN, OUTS, method="reduced", rtol=1e-9)
    default = geardyn.frf(paper, f, IN, OUTS, method="reduced")
    assert tight.error_estimate <= 1e-9 and deviation(tight.H[::4], ref.H) <= 1e-9
    assert tight.basis_size >= default.basis_size


def cross_coupled_paper_model():
    """The paper's model with fluid-film-like cross-coupled bearings k_yz = -k_zy = 0.3 k_yy:
    K is not symmetric."""
    base = geardyn.examples.saxena2017()
    bearings = tuple(dataclasses.replace(b, k_yz=0.3 * b.k_yy, k_zy=-0.3 * b.k_yy)
                     for b in base.bearings)
    return geardyn.assemble(base.replace(bearings=bearings))


def test_non_symmetric_and_gyroscopic():
    """K not symmetric (cross-coupled bearings) and C with the gyroscopic term at 12 000 rpm:
    the one-sided projection still matches the moments.  Reference: every mode (dense)."""
    model = cross_coupled_paper_model()
    f = np.linspace(1.0, 8000.0, 600)
    outs = OUTS + [("driving", 4, "z")]
    red = geardyn.frf(model, f, IN, outs, method="reduced", speed_rpm=12000.0)
    ref = geardyn.frf(model, f, IN, outs, n_modes="all", speed_rpm=12000.0)
    assert deviation(red.H, ref.H) <= 1e-6
    assert deviation(red.H, ref.H) <= red.error_estimate + REF_FLOOR
    # the coupling is there: y input moves z (zero without cross-coupling and spin)
    assert np.abs(red.pair(("driving", 4, "z"), IN[0])).max() > 1e-3 * np.abs(
        red.pair(("driving", 4, "y"), IN[0])).max()


@pytest.mark.parametrize("kind", ["mobility", "accelerance"])
def test_kinds(paper, kind):
    """i omega H and -omega^2 H (closed form from the receptance), each within its own
    estimate of the reference (every mode, dense): the estimate is on the quantity returned."""
    f = np.linspace(1.0, 8000.0, 400)
    red = geardyn.frf(paper, f, IN, OUTS, method="reduced", kind=kind)
    ref = geardyn.frf(paper, f, IN, OUTS, n_modes="all", kind=kind)
    assert red.kind == kind and red.units == ref.units
    assert deviation(red.H, ref.H) <= min(1e-6, red.error_estimate + REF_FLOOR)


def test_several_inputs_equal_one_at_a_time(paper):
    """Linearity: each input column alone gives the same column (within the tolerance)."""
    f = np.linspace(20.0, 8000.0, 300)
    both = geardyn.frf(paper, f, IN, OUTS, method="reduced")
    for k, inp in enumerate(IN):
        one = geardyn.frf(paper, f, inp, OUTS, method="reduced")
        assert deviation(both.H[:, :, k:k + 1], one.H) <= 2e-6


def test_unreachable_tolerance_is_refused(paper, monkeypatch):
    """Two expansion points cannot resolve 22 modes over 1..8000 Hz: refused, typed."""
    monkeypatch.setattr(_frf_reduced, "_INITIAL_POINTS", 2)
    monkeypatch.setattr(_frf_reduced, "_MAX_POINTS", 2)
    with pytest.raises(ReductionError) as info:
        geardyn.frf(paper, np.linspace(1.0, 8000.0, 200), IN, OUTS, method="reduced")
    err = info.value
    assert isinstance(err, AccuracyError) and err.field == "rtol" and err.value == 1e-6
    assert "method='direct'" in str(err)


def test_rtol_below_double_precision_is_refused(paper):
    """rtol = 1e-15 is below what double precision can verify: refused, not returned."""
    with pytest.raises(ReductionError, match="rtol=1e-15: below 1e-12") as info:
        geardyn.frf(paper, np.linspace(20.0, 8000.0, 200), IN, OUTS, method="reduced",
                    rtol=1e-15)
    assert info.value.field == "rtol"


def test_checks_that_keep_failing_end_in_a_refusal(paper, monkeypatch):
    """Every check against the full solve fails (stand-in: they report 1.0): the checked
    frequencies become points until nothing new is learnt or the point budget is spent, then
    the method refuses rather than return an unverified FRF."""
    real = _frf_reduced._check
    monkeypatch.setattr(_frf_reduced, "_check", lambda *a: [(f, 1.0) for f, _ in real(*a)])
    with pytest.raises(ReductionError, match="estimated relative error 1.0e\\+00"):
        geardyn.frf(paper, np.linspace(20.0, 8000.0, 100), IN, OUTS, method="reduced")


@pytest.mark.parametrize("rtol", [0.0, -1e-6, 1.0, float("nan"), True, "1e-6"])
def test_bad_rtol_is_refused(paper, rtol):
    with pytest.raises(AnalysisError, match="rtol"):
        geardyn.frf(paper, [10.0, 20.0], IN, OUTS, method="reduced", rtol=rtol)


def test_zero_hz_with_a_rigid_mode_is_refused(paper):
    """K is singular (free rotation of the train): H(0) is infinite; modal gives it."""
    with pytest.raises(AnalysisError, match="0.0.*method='modal'"):
        geardyn.frf(paper, [0.0, 100.0], IN, OUTS, method="reduced")


def test_result_reports_the_method_and_estimate(paper):
    res = geardyn.frf(paper, np.linspace(20.0, 4000.0, 100), IN[0], OUTS[0], method="reduced")
    d = res.to_dict()
    assert d["method"] == "reduced" and d["error_estimate"] == res.error_estimate
    assert "reduced" in res.summary() and "estimated error" in res.summary()
    assert res.n_modes is None and not res.complete


def test_one_frequency(paper):
    """A single frequency is its own expansion point: the full solve there (reference: the
    direct solve)."""
    red = geardyn.frf(paper, [1234.5], IN, OUTS, method="reduced")
    ref = geardyn.frf(paper, [1234.5], IN, OUTS, method="direct")
    assert deviation(red.H, ref.H) <= 1e-9


# ------------------------------------------- the modal sum's truncation estimate, method="auto"


@pytest.mark.parametrize("kind", ["receptance", "accelerance"])
def test_modal_truncation_estimate_bounds_its_error(paper, kind):
    """The truncated modal sum (modes below 2 f_max + residual) is checked against a full
    solve at the top of the band; its error grows with frequency, so that is its maximum.
    Reference: the direct solve over 20..8000 Hz (the accelerance weighs the top: 1e-5)."""
    f = np.linspace(20.0, 8000.0, 400)
    m = geardyn.frf(paper, f, IN, OUTS, method="modal", kind=kind)
    d = geardyn.frf(paper, f, IN, OUTS, method="direct", kind=kind)
    dev = deviation(m.H, d.H)
    assert not m.complete and dev > 10 * REF_FLOOR  # a real truncation error to bound
    assert dev <= 1.01 * m.error_estimate + REF_FLOOR


def test_modal_estimate_inf_when_modes_inside_the_band_are_omitted(paper):
    """14 modes reach 6.4 kHz: over a band to 8 kHz the omitted ones resonate inside it."""
    m = geardyn.frf(paper, np.linspace(20.0, 8000.0, 100), IN, OUTS, method="modal",
                    n_modes=14)
    assert m.error_estimate == float("inf") and m.to_dict()["error_estimate"] == "inf"


def test_modal_with_every_mode_has_no_estimate(paper):
    m = geardyn.frf(paper, [100.0, 200.0], IN, OUTS, n_modes="all")
    assert m.complete and m.error_estimate is None and m.method == "modal"


def test_auto_takes_the_modal_sum_when_it_is_cheapest_and_accurate(paper):
    """Paper's model, receptance, 2000 points: the cost model ranks modal first (within its
    25 % preference) and its truncation estimate (1e-7) is below rtol."""
    res = geardyn.frf(paper, np.linspace(1.0, 8000.0, 2000), IN[0], OUTS[0])
    assert res.method == "modal" and res.error_estimate <= 1e-6
    assert res.method_choice.startswith("auto: modal (estimated modal")


def test_auto_passes_on_a_modal_sum_above_rtol(paper):
    """Accelerance: the truncated modal sum is 1e-5 off at the top of the band (see
    test_modal_truncation_estimate_bounds_its_error), so the default takes the reduced
    method and meets rtol against the direct solve."""
    f = np.linspace(20.0, 8000.0, 2000)
    res = geardyn.frf(paper, f, IN, OUTS, kind="accelerance")
    assert res.method == "reduced" and "modal's estimated error" in res.method_choice
    d = geardyn.frf(paper, f[::20], IN, OUTS, method="direct", kind="accelerance")
    assert deviation(res.H[::20], d.H) <= 1e-6


def test_auto_with_a_mode_count_is_modal(paper):
    res = geardyn.frf(paper, [100.0, 200.0], IN, OUTS, n_modes=20)
    assert res.method == "modal" and res.n_modes == 20


def test_cost_model_choices():
    """The documented choices of the cost model (sizes of bench_scale.py's models: the paper's
    rotor at 16 and 1024 elements per shaft, 2000 points, one input and output)."""
    from geardyn.analysis import _frf_choice

    assert _frf_choice.ranked(_frf_choice.costs(170, 2000, 1, 1, 30, 2.0))[0] == "modal"
    assert _frf_choice.ranked(_frf_choice.costs(10250, 2000, 1, 1, 30, 2.0))[0] == "reduced"
    # 10-shaft train (850 DOF, 212 modes below 2 f_max): the modal sum is the dearest
    assert _frf_choice.ranked(_frf_choice.costs(850, 2000, 1, 1, 212, 2.0))[-1] == "modal"
    # one frequency: one LU is the whole direct solve
    assert _frf_choice.ranked(_frf_choice.costs(10250, 1, 1, 1, 30, 2.0))[0] == "direct"


def test_massless_dofs_refused_by_reduced_and_modal_auto_goes_direct():
    """A spring chain with two massless DOFs: the mass-orthonormal basis cannot hold their
    motion, so the reduced model misses the full solve at its checks and refuses; the modal
    solve refuses the singular mass too; the default ends at the direct solve, which is the
    reference (np.linalg.solve of the 8 x 8 dynamic stiffness, written out here)."""
    from geardyn.assembly import AssembledSystem

    n = 8
    K = 1e6 * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    M = np.diag([1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0])
    C = 1e-4 * K
    system = AssembledSystem.from_matrices(M, C, K)
    f = np.linspace(1.0, 300.0, 200)
    with pytest.raises(ReductionError):
        geardyn.frf(system, f, ("a", 0, "y"), ("a", 4, "y"), method="reduced")
    res = geardyn.frf(system, f, ("a", 0, "y"), ("a", 4, "y"))
    assert res.method == "direct" and "reduced refused" in res.method_choice
    w = 2 * np.pi * f
    ref = np.array([np.linalg.solve(K - wk**2 * M + 1j * wk * C, np.eye(n)[:, 0])[4]
                    for wk in w])
    assert np.abs(res.H[:, 0, 0] - ref).max() <= 1e-10 * np.abs(ref).max()


def test_pairs_coupled_only_by_rounding_do_not_block_the_reduced_model(paper):
    """Torsion (rx) and lateral z are uncoupled at rest on the paper's model: the z -> rx
    pairs are rounding (7e-23 rad/N in the direct solve, ~1e-17 of the largest pair in the
    reduced model).  Found by running the reduced method on random DOFs: it was refused
    (estimated error 1.0, then 1.7e-5) for those pairs.  Now they are judged against 1e-7 of
    the largest pair; the coupled pairs still match every mode's sum (dense) to 1e-6."""
    ins = [("driven", 4, "rx"), ("driven", 0, "z")]
    outs = [("driven", 4, "rx"), ("driven", 0, "z"), ("driven", 11, "rx")]
    f = np.linspace(5.0, 6000.0, 600)
    red = geardyn.frf(paper, f, ins, outs, method="reduced")
    ref = geardyn.frf(paper, f, ins, outs, n_modes="all")
    for o, i in [(0, 0), (1, 1), (2, 0)]:  # the coupled pairs
        assert deviation(red.H[:, o:o + 1, i:i + 1], ref.H[:, o:o + 1, i:i + 1]) <= 1e-6
    assert np.abs(red.H[:, 0, 1]).max() <= 1e-12 * np.abs(red.H[:, 0, 0]).max()


@pytest.mark.parametrize("case", ["two_stage_accelerance", "refined_spinning_torsion"])
def test_random_pick_regressions(case):
    """Two cases of a run over random DOF picks (4 models, 40 cases) against the direct solve
    (from 20 Hz).  two_stage_accelerance: returned with its estimate 8.1e-6 above rtol and a
    true error of 1.2e-5 (the largest change sat on an expansion point, so no point was
    added); refined_spinning_torsion: refused over 1.6e-4, the previous model's error at the
    new point itself, where the new one interpolates (checked: 6.6e-10)."""
    if case == "two_stage_accelerance":
        model = geardyn.assemble(geardyn.examples.two_stage_reducer())
        pick = [("motor", 5, "x"), ("input", 5, "y"), ("input", 3, "ry")]
        kw = dict(kind="accelerance", speed_rpm=0.0)
    else:
        model = geardyn.assemble(geardyn.examples.saxena2017(n_elements=64))
        pick = [("driving", 2, "rx"), ("driven", 33, "rx"), ("driving", 64, "y")]
        kw = dict(kind="receptance", speed_rpm=3000.0)
    f = np.linspace(20.0, 8000.0, 500)
    red = geardyn.frf(model, f, pick[:2], pick, method="reduced", **kw)
    ref = geardyn.frf(model, f, pick[:2], pick, method="direct", **kw)
    scale = _frf_reduced._pair_scales(ref.H, ref.units)
    assert red.error_estimate <= 1e-6
    assert float((np.abs(red.H - ref.H) / scale).max()) <= 1e-6
