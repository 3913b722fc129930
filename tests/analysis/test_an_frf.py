"""Tests of geardyn.frf: modal superposition vs direct solve, truncation with residual
flexibility, rigid-body contribution, kinds and units, bad-input refusals."""

from __future__ import annotations

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AnalysisError
from geardyn.assembly import AssembledSystem


def make_system(M, C, K, G=None, labels=None):
    """AssembledSystem from hand-made matrices; default labels: one 'y' dof per node of 'a'."""
    return AssembledSystem.from_matrices(M, C, K, G, labels)


def rel_err(H, ref):
    """max |H - ref| over frequency, relative to max |ref|, per (output, input) pair."""
    return float((np.abs(H - ref).max(axis=0) / np.abs(ref).max(axis=0)).max())


@pytest.fixture(scope="module")
def paper():
    return geardyn.assemble(geardyn.examples.saxena2017())


IN = ("driving", 5, "y")
OUTS = [("driving", 4, "y"), ("driven", 8, "y"), ("driving", 8, "rx")]


def test_all_modes_equals_direct_paper_model(paper):
    # reference: the direct sparse solve of (K - w^2 M + i w C) x = f, same model.
    # From 20 Hz: below, the rigid torsional mode makes K - w^2 M so ill-conditioned that the
    # direct solve itself loses digits (the modal form treats the rigid part analytically).
    f = np.linspace(20.0, 8000.0, 300)
    m = geardyn.frf(paper, f, IN, OUTS, n_modes="all")
    d = geardyn.frf(paper, f, IN, OUTS, method="direct")
    assert m.complete and m.n_rigid_body == 1 and not m.residual
    assert rel_err(m.H, d.H) < 1e-8


def test_all_modes_equals_direct_gyroscopic():
    rng = np.random.default_rng(11)
    n = 30
    R = rng.standard_normal((n, n))
    K = 1e6 * (R @ R.T + n * np.eye(n))
    M = np.diag(rng.uniform(0.5, 2, n))
    C = 1e-4 * K
    S = rng.standard_normal((n, n))
    G = S - S.T
    system = make_system(M, C, K, G)
    f = np.linspace(0.0, 2000.0, 200)
    dofs = [("a", 0, "y"), ("a", 7, "y")]
    m = geardyn.frf(system, f, dofs, dofs, n_modes="all", speed=50.0)
    d = geardyn.frf(system, f, dofs, dofs, method="direct", speed=50.0)
    assert rel_err(m.H, d.H) < 1e-8
    # gyroscopic coupling breaks reciprocity H_01 = H_10 of the undamped-symmetric case
    assert np.abs(m.H[:, 0, 1] - m.H[:, 1, 0]).max() > 1e-6 * np.abs(m.H[:, 0, 1]).max()


def test_truncated_with_residual_is_close_to_direct(paper):
    f = np.linspace(20.0, 8000.0, 400)
    d = geardyn.frf(paper, f, IN, OUTS, method="direct")
    default = geardyn.frf(paper, f, IN, OUTS, method="modal")  # below 2 f_max + residual
    assert not default.complete and default.residual
    assert default.max_mode_frequency_hz >= 2 * 8000.0 * 0.9
    assert rel_err(default.H, d.H) < 1e-4
    # 14 modes reach 6.4 kHz: over 20-4000 Hz the omitted ones are quasi-static
    f4, d4 = f[f <= 4000.0], d.H[f <= 4000.0]
    few = geardyn.frf(paper, f4, IN, OUTS, n_modes=14)
    bare = geardyn.frf(paper, f4, IN, OUTS, n_modes=14, residual=False)
    assert few.n_modes == 14 and few.residual and not bare.residual
    assert rel_err(few.H, d4) < 0.5 * rel_err(bare.H, d4)  # the residual helps


def test_kinds_and_units(paper):
    f = np.linspace(0.0, 6000.0, 50)
    ins = [IN, ("driving", 8, "rx")]
    r = geardyn.frf(paper, f, ins, OUTS)
    mob = geardyn.frf(paper, f, ins, OUTS, kind="mobility")
    acc = geardyn.frf(paper, f, ins, OUTS, kind="accelerance")
    w = 2 * np.pi * f
    ok = f > 0
    np.testing.assert_allclose(mob.H[ok], 1j * w[ok, None, None] * r.H[ok], rtol=1e-12)
    np.testing.assert_allclose(acc.H[ok], -(w[ok, None, None] ** 2) * r.H[ok], rtol=1e-12)
    assert r.units[0][0] == "m/N" and r.units[2][1] == "rad/(N m)" and r.units[0][1] == "m/(N m)"
    assert mob.units[0][0] == "m/s/N" and acc.units[2][0] == "rad/s^2/N"
    assert r.H.shape == (50, 3, 2)


def test_single_tuple_and_unpacking(paper):
    f = np.linspace(100.0, 8000.0, 20)
    res = geardyn.frf(paper, f, IN, ("driving", 4, "y"))
    freqs, H = res
    assert H.shape == (20, 1, 1) and freqs is res.frequencies_hz
    np.testing.assert_array_equal(res.pair(("driving", 4, "y"), IN), H[:, 0, 0])
    d = res.to_dict()
    assert d["frequency_hz"][0] == 100.0
    assert len(d["H[driving/4/y<-driving/5/y]"]) == 20
    assert d["units[driving/4/y<-driving/5/y]"] == "m/N"


# ---------------------------------------------------------------------------- rigid-body part


def free_free(c_ground=0.0):
    m1, m2, k, c = 2.0, 3.0, 1e5, 5.0
    M = np.diag([m1, m2])
    K = k * np.array([[1, -1], [-1, 1]])
    C = c * np.array([[1, -1], [-1, 1]]) + np.diag([c_ground, 0.0])
    return make_system(M, C, K), (M, C, K)


@pytest.mark.parametrize("c_ground", [0.0, 4.0])
def test_free_free_rigid_contribution_closed_form(c_ground):
    # reference: the 2x2 inverse of K - w^2 M + i w C written out (closed form)
    system, (M, C, K) = free_free(c_ground)
    f = np.linspace(0.5, 100.0, 200)
    dofs = [("a", 0, "y"), ("a", 1, "y")]
    w = 2 * np.pi * f
    Z = K[None] - w[:, None, None] ** 2 * M[None] + 1j * w[:, None, None] * C[None]
    det = Z[:, 0, 0] * Z[:, 1, 1] - Z[:, 0, 1] * Z[:, 1, 0]
    ref = np.stack([np.stack([Z[:, 1, 1], -Z[:, 0, 1]], -1),
                    np.stack([-Z[:, 1, 0], Z[:, 0, 0]], -1)], -2) / det[:, None, None]
    for n_modes in ("all", 1, None):
        res = geardyn.frf(system, f, dofs, dofs, method="modal", n_modes=n_modes)
        assert res.n_rigid_body == 1
        assert rel_err(res.H, ref) < 1e-9


def test_zero_hz_with_rigid_mode():
    system, _ = free_free()
    dofs = [("a", 0, "y")]
    r = geardyn.frf(system, [0.0, 10.0], dofs, dofs)
    assert np.isinf(r.H[0, 0, 0]) and np.isfinite(r.H[1, 0, 0])
    a = geardyn.frf(system, [0.0, 10.0], dofs, dofs, kind="accelerance")
    # at 0 Hz the accelerance is the rigid-body part N N^T = 1/(m1 + m2)
    np.testing.assert_allclose(a.H[0, 0, 0], 1 / 5.0, rtol=1e-10)
    assert not np.any(np.isnan(r.H))


# ---------------------------------------------------------------------------- refusals


@pytest.mark.parametrize("inputs, match", [
    (("nope", 4, "y"), "unknown shaft 'nope'"),
    (("driving", 99, "y"), "node 99"),
    (("driving", 4, "w"), "unknown dof 'w'"),
    (("driving", 4, "x"), "restrained"),
    ([("driving", 4)], "expected a tuple"),
    ([], "at least one DOF"),
])
def test_bad_dofs(paper, inputs, match):
    with pytest.raises(AnalysisError, match=match):
        geardyn.frf(paper, [100.0], inputs, IN)


def test_bad_output_names_the_argument(paper):
    with pytest.raises(AnalysisError, match="outputs entry"):
        geardyn.frf(paper, [100.0], IN, ("nope", 1, "y"))


@pytest.mark.parametrize("freqs, match", [([10.0, np.nan], "nan"), ([-1.0, 5.0], "-1.0"),
                                           ([np.inf], "inf"), ([], "non-empty")])
def test_bad_frequencies(paper, freqs, match):
    with pytest.raises(AnalysisError, match=match):
        geardyn.frf(paper, freqs, IN, IN)


@pytest.mark.parametrize("freqs, match", [
    ([1 + 1j], "frequencies_hz contains (1+1j): frequencies must be real numbers in Hz, "
               "not complex"),
    (np.array([10.0 + 0j]), "contains (10+0j)"),  # not silently truncated to 10 Hz
    ([10.0, "20"], "contains '20'"), ([True], "contains True"), ([10.0, None], "contains None"),
    ([10.0, [20.0, 30.0]], "contains [20.0, 30.0]"),
])
def test_frequencies_that_are_not_real_numbers(paper, freqs, match):
    """Complex, string, bool or nested values: AnalysisError naming frequencies_hz and the value
    (not a TypeError, nor a complex array cast to its real part)."""
    with pytest.raises(AnalysisError) as info:
        geardyn.frf(paper, freqs, IN, IN)
    assert match in str(info.value)


@pytest.mark.parametrize("kwargs, match", [({"n_modes": 0}, "n_modes=0"),
                                           ({"n_modes": 10_000}, "n_modes=10000"),
                                           ({"kind": "velocity"}, "kind='velocity'"),
                                           ({"method": "fast"}, "method='fast'")])
def test_bad_options(paper, kwargs, match):
    with pytest.raises(AnalysisError, match=match):
        geardyn.frf(paper, [100.0], IN, IN, **kwargs)


def test_frf_from_modal_result_and_from_system():
    # expected: the same FRF computed from the assembled system with the same modes
    system = geardyn.examples.saxena2017()
    f = np.linspace(10.0, 3000.0, 50)
    modes = geardyn.modal(system, 12)  # a System is assembled inside
    a = geardyn.frf(modes, f, IN, IN)
    b = geardyn.frf(system, f, IN, IN, n_modes=12)
    assert a.n_modes == b.n_modes == 12
    np.testing.assert_allclose(a.H, b.H, rtol=1e-9)
    with pytest.raises(AnalysisError, match="n_modes=5"):
        geardyn.frf(modes, f, IN, IN, n_modes=5)


def test_direct_refuses_zero_hz_with_rigid_mode(paper):
    with pytest.raises(AnalysisError, match="contains 0.0"):
        geardyn.frf(paper, [0.0, 100.0], IN, IN, method="direct")
    system, _ = free_free()
    with pytest.raises(AnalysisError, match="contains 0.0"):
        geardyn.frf(system, [0.0], ("a", 0, "y"), ("a", 0, "y"), method="direct")


def test_second_order_residual_beats_the_static_one(paper, monkeypatch):
    """The omitted modes' Taylor series about the shift (frf._residual): the error at the top
    of the band falls like (w / w_omitted)^4 with the second-order terms instead of ^2 with
    the static residual flexibility alone -- measured against the direct solve."""
    import importlib

    frf_module = importlib.import_module("geardyn.analysis.frf")
    f = np.linspace(20.0, 8000.0, 400)
    d = geardyn.frf(paper, f, IN, OUTS, method="direct").H
    errors = {}
    for order in (0, 2):
        monkeypatch.setattr(frf_module, "RESIDUAL_ORDER", order)
        h = geardyn.frf(paper, f, IN, OUTS, method="modal").H
        errors[order] = np.abs(h - d).max() / np.abs(d).max()
    assert errors[2] < errors[0] / 4
    assert errors[2] < 1e-6
