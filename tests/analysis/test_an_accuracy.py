"""Regression tests of issue 8's numerical defects: non-symmetric stiffness, rigid-body
detection across stiffness scales, accuracy figures and their enforcement.

Expected values come from the independent dense oracle of tests/property/oracle.py (QZ on the
diagonally scaled state-space pencil of geardyn's own assembled matrices) or from closed forms.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AccuracyError, AnalysisError
from geardyn.analysis import _eigen
from geardyn.analysis._inputs import system_matrices
from geardyn.model import Bearing, Disk, Material, Shaft, ShaftSection, System

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "property"))
import oracle  # noqa: E402

STEEL = Material(2.1e11, 0.3, 7850.0)


def with_bearings(system, which=None, **changes):
    bs = [dataclasses.replace(b, **changes) if which is None or j == which else b
          for j, b in enumerate(system.bearings)]
    return system.replace(bearings=tuple(bs))


@pytest.fixture(scope="module")
def cross_coupled():
    """The paper's system with k_yz = 3e8, k_zy = -3e8 N/m on bearing 0 (K non-symmetric)."""
    return with_bearings(geardyn.examples.saxena2017(), 0, k_yz=3e8, k_zy=-3e8)


@pytest.fixture(scope="module")
def cross_coupled_oracle(cross_coupled):
    mats = system_matrices(cross_coupled)
    # the rigid torsional mode is a Jordan block at 0 that QZ splits to ~4e-3 rad/s; the lowest
    # flexible mode is at 3.6e3 rad/s, so a 1 rad/s cut separates them
    lam = oracle.flexible(oracle.oracle_eigenvalues(mats), 1.0)
    osc = lam[lam.imag > 0]
    return osc[np.argsort(np.abs(osc))]


@pytest.mark.parametrize("n_modes", [12, 169])
def test_cross_coupled_modes_equal_the_oracle_whatever_the_mode_count(
        cross_coupled, cross_coupled_oracle, n_modes):
    """Issue 8 acceptance: 12 (sparse) and 169 (dense) modes equal the oracle to 1e-8 relative;
    mode 2 is the unstable 675.57 Hz mode with zeta = -0.0027 (the oracle's value)."""
    res = geardyn.modal(cross_coupled, n_modes)
    ref = cross_coupled_oracle[:n_modes]
    ref = ref[np.argsort(ref.imag)]
    np.testing.assert_allclose(res.eigenvalues, ref, rtol=1e-8)
    assert res.frequencies_hz[1] == pytest.approx(675.57, abs=0.005)
    assert res.damping_ratios[1] == pytest.approx(-0.002742, abs=2e-6)
    assert res.damping_ratios.min() < 0  # reported unstable
    assert res.eigen_residual < 1e-12 and res.eigenvalue_error_bound < 1e-8
    assert max(res.biorthonormality_residuals) < 1e-9
    # left vectors are not the right ones: K is not symmetric
    assert np.abs(res.left_vectors - res.right_vectors).max() > 1e-3 * np.abs(res.right_vectors).max()


def test_cross_coupled_cli_169_modes_reports_the_unstable_mode():
    """The command of issue 8 gives 675.57 Hz with zeta -2.742e-03, as --modes 12 does."""
    from click.testing import CliRunner

    from geardyn.cli import main as cli

    out = CliRunner().invoke(cli, ["modal", "saxena2017", "--modes", "169", "--set",
                                   "bearings.0.k_yz=3e8", "--set", "bearings.0.k_zy=-3e8"])
    assert out.exit_code == 0, out.output
    row = out.output.splitlines()[4].split()
    assert row[:4] == ["2", "675.57", "675.57", "-2.742e-03"]


def test_cross_coupled_frf_equals_the_direct_solve(cross_coupled):
    """Modal FRF vs the direct solve, normwise over 10-8000 Hz: with every mode 1e-6 (issue 8
    acceptance; 1.5e-9 measured).  The default (modes below 2 fmax plus the omitted modes'
    Taylor terms to second order about the shift) carries their truncation error: 6.7e-7
    measured (3.8e-6 with the static residual flexibility alone), within the issue's 1e-6."""
    f = np.linspace(10.0, 8000.0, 400)
    pair = (("driving", 5, "y"), ("driving", 4, "y"))
    direct = geardyn.frf(cross_coupled, f, pair[0], pair[1], method="direct")
    scale = np.abs(direct.H).max()
    full = geardyn.frf(cross_coupled, f, pair[0], pair[1], n_modes="all")
    assert np.abs(full.H - direct.H).max() / scale < 1e-6
    default = geardyn.frf(cross_coupled, f, pair[0], pair[1])
    assert np.abs(default.H - direct.H).max() / scale < 1e-6
    assert default.eigen_residual < 1e-12 and default.biorthonormality_residuals[0] < 1e-9


def test_is_symmetric_sees_the_cross_coupling(cross_coupled):
    assert not _eigen.is_symmetric(system_matrices(cross_coupled).K)
    assert _eigen.is_symmetric(system_matrices(geardyn.examples.saxena2017()).K)


# ------------------------------------------------------------------------------ rigid bodies


def two_free_shafts():
    soft = Shaft("soft", (ShaftSection(1.0, 0.010),), STEEL)
    stiff = Shaft("stiff", (ShaftSection(0.0316, 0.100),), STEEL)
    return System(shafts=(soft, stiff))


def test_two_free_shafts_of_very_different_stiffness_have_twelve_rigid_modes():
    """6 rigid-body motions per free shaft (closed form); before the scale-aware test the stiff
    shaft's came out as 'modes' at 0.0023 and 0.29 Hz."""
    res = geardyn.modal(two_free_shafts(), "all")
    assert res.n_rigid_body == 12
    assert res.frequencies_hz.min() > 10.0
    mats = system_matrices(two_free_shafts())
    assert _eigen.zero_stiffness_count(mats.K) == 12
    N = res.rigid_body_shapes
    np.testing.assert_allclose(N.T @ (mats.M @ N), np.eye(12), atol=1e-10)


def test_zero_stiffness_count_of_the_paper_model_is_its_torsional_rigid_mode():
    assert _eigen.zero_stiffness_count(system_matrices(geardyn.examples.saxena2017()).K) == 1


# ------------------------------------------------------------------------------ hard cases


def assert_matches_oracle(system, n_modes, rtol):
    """Every reported eigenvalue within rtol of the oracle's, or within 10 x the error bound
    geardyn reports (the oracle, QZ in double precision, has an error of the same order)."""
    res = geardyn.modal(system, n_modes)
    lam = oracle.oracle_eigenvalues(system_matrices(system))
    assert res.eigenvalue_error_bound <= 1e-6
    assert oracle.match_error(res.eigenvalues, lam) < max(rtol, 10 * res.eigenvalue_error_bound)
    return res


def test_soft_bearings_1e3_are_accurate():
    """k_b = 1e3 N/m (biorthonormality 2e-2 before): now within the thresholds and equal to
    the oracle to 1e-9."""
    system = with_bearings(geardyn.examples.saxena2017(), k_yy=1e3, k_zz=1e3)
    res = assert_matches_oracle(system, 12, 1e-9)
    assert max(res.biorthonormality_residuals) < 1e-6


def test_heavy_bearing_damping_1e8_is_accurate():
    """c_b = 1e8 N s/m (biorthonormality 1.1e-4 before)."""
    system = with_bearings(geardyn.examples.saxena2017(), c_yy=1e8, c_zz=1e8)
    res = assert_matches_oracle(system, 12, 1e-9)
    assert max(res.biorthonormality_residuals) < 1e-6


@pytest.mark.parametrize("changes, which", [(dict(c_yy=1e20, c_zz=1e20), None),
                                            (dict(c_yy=1e30), 1)])
def test_absurd_bearing_damping_is_refused_naming_the_bearing(changes, which):
    """c_b = 1e20 gave frequencies 60-90 % off, c_yy = 1e200 modes at 5e90 Hz: now a typed
    refusal whose message names a bearing damping term (1e200 itself is now refused by the
    model's magnitude bounds; 1e30 N s/m is the largest damping they admit)."""
    system = with_bearings(geardyn.examples.saxena2017(), which, **changes)
    with pytest.raises(AccuracyError, match=r"bearings\[\d\] \(c_yy = 1e\+\d+\)") as info:
        geardyn.modal(system, 12)
    assert isinstance(info.value, AnalysisError)
    assert "critical" in info.value.cause


def test_absurd_bearing_damping_cli_is_a_clean_refusal():
    from click.testing import CliRunner

    from geardyn.cli import main as cli

    out = CliRunner().invoke(cli, ["modal", "saxena2017", "--json", "--set",
                                   "bearings.1.c_yy=1e30"])
    assert out.exit_code == 2
    assert "bearings[1]" in out.output and "Traceback" not in out.output


def test_huge_disk_mass_is_accurate_or_refused():
    """Masses >= 1e16 kg gave 'LinAlgError ... B is not positive definite': the model now
    refuses them (ModelError); the largest mass it admits, 1e9 kg, gives the oracle's answer
    or a typed refusal naming the mass."""
    from geardyn.model import ModelError

    base = geardyn.examples.saxena2017()
    with pytest.raises(ModelError):
        dataclasses.replace(base.gears[0], mass=1e16)
    gears = [dataclasses.replace(g, mass=1e9) if j == 0 else g for j, g in enumerate(base.gears)]
    system = base.replace(gears=tuple(gears))
    try:
        res = geardyn.modal(system, 12)
    except AccuracyError as exc:
        assert "mass" in str(exc)
        return
    lam = oracle.oracle_eigenvalues(system_matrices(system))
    assert oracle.match_error(res.eigenvalues, lam) < max(1e-6, 10 * res.eigenvalue_error_bound)


def slender_shaft(n_elements=150, diameter=0.004, length=3.0):
    shaft = Shaft("s", (ShaftSection(length, diameter, n_elements=n_elements),), STEEL)
    bearings = (Bearing("s", 0, 1e9, 1e9, c_yy=50.0, c_zz=50.0),
                Bearing("s", n_elements, 1e9, 1e9, c_yy=50.0, c_zz=50.0))
    disk = Disk("s", n_elements // 3, 2.0, 0.01, 0.005)
    return System(shafts=(shaft,), bearings=bearings, disks=(disk,))


def test_slender_shaft_on_the_sparse_path_is_accurate():
    """Slender shafts on the sparse path (biorthonormality ~1 before)."""
    system = slender_shaft()
    res = assert_matches_oracle(system, 20, 1e-8)
    assert res.method == "sparse"
    assert max(res.biorthonormality_residuals) < 1e-6


def test_accuracy_fields_on_the_paper_model():
    res = geardyn.modal(geardyn.examples.saxena2017(), 12)
    assert 0 < res.eigen_residual < 1e-13
    assert 0 < res.eigenvalue_error_bound < 1e-10
    fr = geardyn.frf(res, [100.0, 200.0], ("driving", 5, "y"), ("driving", 4, "y"))
    assert fr.eigen_residual == res.eigen_residual
    assert geardyn.frf(geardyn.examples.saxena2017(), [100.0], ("driving", 5, "y"),
                       ("driving", 4, "y"), method="direct").eigen_residual is None


def test_rigid_search_on_a_finely_meshed_shaft_stops_and_trusts_its_gap():
    """A fuzzed model file (driving shaft n_elements 16 -> 1600) made the rigid-body search
    double its block up to n = 8090 columns (dense QR, minutes): the scaled-K count says 3
    zero-stiffness directions because the lowest flexible eigenvalue of D K D falls like
    h^4 below its cut.  Expected: the one rigid mode of the mesh-coupled train (rotation of
    both shafts in the gear ratio; closed form), found with a block of at most 16 columns."""
    base = geardyn.examples.saxena2017()
    shaft = base.shafts[0]
    sections = tuple(dataclasses.replace(sec, n_elements=1600) for sec in shaft.sections)
    system = base.replace(shafts=(dataclasses.replace(shaft, sections=sections),
                                  *base.shafts[1:]))
    mats = system_matrices(system)
    Ksym = mats.K
    assert _eigen.zero_stiffness_count(Ksym) > 1  # the heuristic's known blind spot
    N = _eigen.rigid_body_modes(mats, _eigen.default_shift(mats), 1e-3)
    assert N.shape[1] == 1
    residual = np.abs(mats.K @ N).max() / abs(mats.K).max()
    assert residual < 1e-9


def heavily_damped_soft_support():
    """A stiff 82 mm shaft on a 1.1e9 N/m bearing damped at 1.1e7 N s/m and a 1e3 N/m one:
    it has a flexible mode at 2.2594 rad/s (oracle), below rigid_tol x shift = 5.1 rad/s."""
    shaft = Shaft("s0", (ShaftSection(0.0816748253798768, 0.11141834634233755,
                                      n_elements=8),), STEEL)
    k = 1123373381.434426
    stiff = Bearing("s0", 0, k, k, c_yy=1e-2 * k, c_zz=1e-2 * k, k_yz=0.3 * k, k_zy=-0.3 * k,
                    k_xx=k, k_torsion=1e-3 * k)
    soft = Bearing("s0", 8, 1e3, 1e3, k_xx=1e3, k_torsion=1.0)
    return System(shafts=(shaft,), bearings=(stiff, soft))


def test_a_slow_mode_without_rigid_body_modes_is_kept_or_refused():
    """Found by the property suite: the 2.2594 rad/s mode was dropped as 'rigid' (lambda ~ 0)
    although K has no null space, and the modal FRF with every mode was 0.5 % (at other
    frequencies 40x) off the direct solve (40-digit mpmath solve of the same matrices).
    Now the mode is kept; its vectors fail the biorthonormality test, so the result is
    refused rather than returned without it."""
    system = heavily_damped_soft_support()
    try:
        res = geardyn.modal(system, "all", speed=300.0)
    except AccuracyError as exc:
        assert "biorthonormality" in exc.failure
        return
    assert np.abs(res.eigenvalues - 2.25940132j).min() < 1e-6 * 2.26


def test_a_singular_shifted_matrix_is_explained_in_model_terms():
    """Issue 8 item 7: 'try another shift' named nothing a CLI user can set.  A matrix with an
    empty row (a DOF with neither stiffness nor mass) is exactly singular for any shift."""
    from scipy.sparse import csc_matrix

    A = csc_matrix(np.diag([1.0, 0.0, 2.0]))
    with pytest.raises(AnalysisError, match="neither stiffness nor mass") as info:
        _eigen._splu(A)
    assert "masses and inertias" in str(info.value)


def test_a_slow_soft_support_mode_is_not_counted_as_rigid():
    """Found by the slow property profile: a 183 mm shaft on a 1e3 N/m bearing (and a 1e10 N/m
    one) beside a slender shaft, 86 elements each, has a pendulum mode of ~4 rad/s, under the
    absolute rigid cut rigid_tol x shift (shift ~4000 rad/s): the search flagged 2 'rigid'
    modes where K has none (scaled-K count 0) and refused as 'ambiguous'.  Expected: no
    rigid-body mode (every shaft is supported; the count), so the result is either computed or
    refused for its accuracy, never for rigid-body ambiguity."""
    def bearing(shaft, node, k, c, kt, kyz=0.0):
        return Bearing(shaft, node, k, k, c_yy=c, c_zz=c, k_yz=kyz, k_zy=-kyz, k_xx=k,
                       k_torsion=kt)

    system = System(
        shafts=(Shaft("s0", (ShaftSection(1.0, 0.18280299523774754, n_elements=86),), STEEL),
                Shaft("s1", (ShaftSection(1.0, 0.016519349899514486, n_elements=86),), STEEL)),
        bearings=(bearing("s0", 0, 1e3, 10.0, 1.0), bearing("s0", 86, 1e10, 0.0, 1e7),
                  bearing("s1", 0, 6.85e7, 6.85e3, 6.85e4),
                  bearing("s1", 86, 9.79e6, 979.0, 9.79e3, kyz=2.94e6)))
    mats = system_matrices(system)
    N = _eigen.rigid_body_modes(mats, _eigen.default_shift(mats), 1e-3)
    assert N.shape[1] == 0


def test_error_bound_holds_where_the_residual_sits_in_soft_dofs():
    """Found by the slow property profile (seed 1, shrunk): a 31.6 mm x 3.16 mm steel shaft of
    one element under a 2.08 kg disk with 1 kg m^2 polar and 0.0316 kg m^2 diametral inertia,
    1.2e7 N/m bearings (one damped, c = 1e-4 k), at rest.  Its disk-tilting pair at 55 rad/s is
    a double eigenvalue; the dense path returned one member 2.9e-7 off with an error bound of
    5.4e-9 (the residual sits in DOFs whose stiffness terms are small, so the norm-based bound
    kappa x eta~ missed it).  Expected value: mpmath 1.3, ``mp.eig`` at 40 digits of the
    state-space matrix A^-1 B of geardyn's own assembled M, C, K: -0.0011647694778247510297
    + 55.029577675346479277j (twice).  Every mode must be within its bound of it."""
    steel = Material(2.1e11, 0.3, 7850.0)
    k = 12448087.656769862
    shaft = Shaft("s0", (ShaftSection(0.03162277660168381, 0.0031622776601683794,
                                      n_elements=1),), steel)
    bearings = (Bearing("s0", 0, k, k, k_xx=k, k_torsion=1e-3 * k),
                Bearing("s0", 1, k, k, c_yy=1e-4 * k, c_zz=1e-4 * k, k_xx=k,
                        k_torsion=1e-3 * k))
    system = System(shafts=(shaft,), bearings=bearings,
                    disks=(Disk("s0", 0, 2.0811782804682033, 1.0, 0.03162277660168381),))
    res = geardyn.modal(system, "all", speed=0.0)
    exact = -0.0011647694778247510297 + 55.029577675346479277j
    pair = res.eigenvalues[np.abs(res.eigenvalues - exact) < 1e-3 * abs(exact)]
    assert pair.size == 2
    from geardyn.analysis._accuracy import mode_accuracy

    sp = res.spectrum
    _, bound = mode_accuracy(system_matrices(system, 0.0), sp.lam, sp.U, sp.V, False)
    for lam, b in zip(sp.lam, bound):
        if abs(lam - exact) < 1e-3 * abs(exact):
            assert abs(lam - exact) / abs(exact) <= b
