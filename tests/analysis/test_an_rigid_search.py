"""The rigid-body search on small models with soft supports: it runs to its 60-step cap, but
its basis is the exact (kinematic) one, so it stays quiet; a basis that is really off still
warns.

Where the figures come from: with k_b = 1e3 N/m the paper's rotor has flexible modes at
~20 rad/s against a default shift of 376 rad/s, so the a-priori stopping test
(s^2 / (omega_1^2 + s^2))^k < 1e-15 needs ~12 000 steps; the basis found after 60 steps lies
2.0e-11 (M-norm) from the kinematic torsion mode.  A shift of 2 pi x 50 kHz (first flexible
mode 573 Hz) leaves it 2.3e-3 away.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import geardyn
from geardyn.analysis import AnalysisError, _eigen
from geardyn.analysis._inputs import system_matrices
from geardyn.model import Bearing, Material, Shaft, ShaftSection, System

STEEL = Material(youngs_modulus=2.1e11, poisson_ratio=0.3, density=7800.0)


def soft_paper_model(k_b: float = 1e3):
    s = geardyn.examples.saxena2017()
    bearings = tuple(dataclasses.replace(b, k_yy=k_b, k_zz=k_b) for b in s.bearings)
    return geardyn.assemble(s.replace(bearings=bearings))


def no_rigid_soft_support():
    """One shaft, a stiff bearing that also holds its torsion and axial motion, a 1e3 N/m one:
    K has no null space, the lowest mode (~2 rad/s) lies far below the shift (~5e3 rad/s)."""
    shaft = Shaft("s0", (ShaftSection(0.0817, 0.1114, n_elements=8),), STEEL)
    k = 1.1e9
    stiff = Bearing("s0", 0, k, k, c_yy=1e-2 * k, c_zz=1e-2 * k, k_xx=k, k_torsion=1e-3 * k)
    soft = Bearing("s0", 8, 1e3, 1e3, k_xx=1e3, k_torsion=1.0)
    return geardyn.assemble(System(shafts=(shaft,), bearings=(stiff, soft)))


def _m_distance(model, N, exact):
    outside = N - exact @ (exact.T @ (model.M @ N))
    return np.sqrt(np.einsum("ij,ij->j", outside, model.M @ outside)).max()


def test_soft_bearings_search_hits_its_cap_but_is_confirmed_and_quiet(monkeypatch):
    m = soft_paper_model()
    s = _eigen.default_shift(m)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.iterative_rigid_modes(m, s, 1e-3)
    exact = _eigen.kinematic_rigid_modes(m)
    assert N.shape[1] == exact.shape[1] == 1
    assert _m_distance(m, N, exact) < 1e-10  # measured 2.0e-11
    # the cap was reached: without the a-posteriori confirmation, and with no first-flexible
    # estimate to search again below, it warns
    monkeypatch.setattr(_eigen, "_rigid_basis_confirmed", lambda *a: False)
    monkeypatch.setattr(_eigen, "first_flexible_estimate", lambda *a: None)
    with pytest.warns(RuntimeWarning, match="cap of 60 steps"):
        _eigen.iterative_rigid_modes(m, s, 1e-3)


def test_soft_bearings_modal_is_quiet():
    """modal() keeps the iterative basis, so its result is the one that
    test_an_accuracy.py::test_soft_bearings_1e3_are_accurate checks against the oracle (1e-9);
    it no longer warns.  (Solving on the kinematic basis instead would move the eigenvalue
    error estimate from 4.9e-7 to 1.5e-6, over its 1e-6 threshold: rounding-level changes of
    the basis move that estimate, which is why small models keep the iterative basis.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        res = geardyn.modal(soft_paper_model(), 12)
    assert res.n_rigid_body == 1


def test_a_model_without_rigid_modes_is_quiet():
    """r = 0 agrees with the zero-stiffness count: nothing is left to converge."""
    m = no_rigid_soft_support()
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.iterative_rigid_modes(m, _eigen.default_shift(m), 1e-3)
    assert N.shape == (m.n_dof, 0)


def test_a_basis_that_is_off_is_searched_again_or_warns(monkeypatch):
    """Shift 2 pi x 50 kHz on the paper model: the search stalls 2.3e-3 off the kinematic
    basis; searched again at 0.2 x the first-flexible estimate it converges to it (expected:
    the kinematic basis, exact to rounding), quietly; without an estimate it warns."""
    m = geardyn.assemble(geardyn.examples.saxena2017())
    exact = _eigen.kinematic_rigid_modes(m)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.iterative_rigid_modes(m, 2 * np.pi * 5e4, 1e-3)
    assert _m_distance(m, N, exact) < 1e-10
    monkeypatch.setattr(_eigen, "first_flexible_estimate", lambda *a: None)
    with pytest.warns(RuntimeWarning, match="not converged"):
        N = _eigen.iterative_rigid_modes(m, 2 * np.pi * 5e4, 1e-3)
    assert _m_distance(m, N, exact) > 1e-6


def test_without_the_system_an_unconverged_search_still_warns(monkeypatch):
    """A model from bare matrices has no kinematics to confirm against: the search is made
    again below the first flexible mode (quiet when that converges), and warns when it cannot
    be."""
    m = soft_paper_model()
    bare = type(m).from_matrices(m.M, m.C, m.K)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        _eigen.iterative_rigid_modes(bare, _eigen.default_shift(bare), 1e-3)
    monkeypatch.setattr(_eigen, "first_flexible_estimate", lambda *a: None)
    with pytest.warns(RuntimeWarning, match="not converged"):
        _eigen.iterative_rigid_modes(bare, _eigen.default_shift(bare), 1e-3)


def test_a_coupling_joins_the_kinematic_rotation_of_its_shafts():
    """The two-stage reducer (motor - coupling - input - 23/61 - intermediate - 25/73 -
    output): one free rotation of the whole train, the coupled shafts at one speed.  Before,
    the kinematics joined shafts by meshes only, found no candidate (the coupling resists the
    relative rotation) and the unconverged search (factor 0.978 at 6521 rad/s) warned."""
    m = geardyn.assemble(geardyn.examples.two_stage_reducer())
    exact = _eigen.kinematic_rigid_modes(m)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.iterative_rigid_modes(m, _eigen.default_shift(m), 1e-3)
    assert exact.shape == N.shape == (m.n_dof, 1)
    assert _m_distance(m, N, exact) < 1e-10  # measured 2.5e-14


def rocking_on_a_soft_support():
    """A case of the property strategy's slow profile (its floats, not rounded): an 89 mm x
    0.28 m shaft on a 1e3 N/m (cross-coupled) and a 1e8 N/m bearing, next to a 4.3 mm x 1 m
    one on 1e6 N/m (damped, cross-coupled) and 7.5e7 N/m, 98 elements each, at 3000 rad/s.
    Every DOF of both is held by a bearing (k_xx, k_torsion, k_yy, k_zz), so K has no null
    space; the thick shaft's y and z rocking about its stiff bearing (14.7 rad/s, undamped
    symmetric part) has a diagonally scaled Rayleigh quotient of 9.3e-11, below the
    zero-stiffness count's 1e-10 cut, so the count says 2."""
    def bearing(shaft, node, k, c, cross):
        return Bearing(shaft, node, k, k, c_yy=c, c_zz=c, k_yz=cross * k, k_zy=-cross * k,
                       k_xx=k, k_torsion=1e-3 * k)

    steel = Material(2.1e11, 0.3, 7850.0)  # the property strategy's
    thick = Shaft("s0", (ShaftSection(0.27941902120819967, 0.08885971845451796,
                                      n_elements=98),), steel)
    slender = Shaft("s1", (ShaftSection(1.0, 0.004320993595625368, n_elements=98),), steel)
    return System(shafts=(thick, slender),
                  bearings=(bearing("s0", 0, 1e3, 0.1, 0.3), bearing("s0", 98, 1e8, 0.0, 0.0),
                            bearing("s1", 0, 1e6, 1e4, 0.3),
                            bearing("s1", 98, 74847484.63866362, 0.0, 0.0)))


def test_soft_modes_below_the_counts_cut_are_not_missing_rigid_modes(monkeypatch):
    """The search finds 0 rigid modes (the rocking pair has stiffness energy 4.6e-11 of
    |x|^T |K| |x|, 46 000 x the rigid test's 1e-12), the count 2: it was refused as
    'rigid-body detection is ambiguous'.  The two rocking Ritz vectors explain the count, so 0
    stands, quietly.  Expected: 0 (no DOF is free: the lowest eigenvalue of the undamped
    symmetric pencil, by a dense symmetric eigh, is 14.7^2 (rad/s)^2 > 0), and a count
    of 3 is still refused."""
    from scipy.linalg import eigh

    from geardyn.analysis._inputs import system_matrices

    mats = system_matrices(rocking_on_a_soft_support(), 3000.0)
    s = _eigen.default_shift(mats)
    ksym = ((mats.K + mats.K.T) * 0.5).tocsc()
    assert _eigen.zero_stiffness_count(ksym) == 2  # the premise
    d = 1.0 / np.sqrt(mats.M.diagonal())
    lowest = eigh(d[:, None] * ksym.toarray() * d[None, :],
                  d[:, None] * mats.M.toarray() * d[None, :], eigvals_only=True,
                  subset_by_index=[0, 0])[0]
    assert np.sqrt(lowest) == pytest.approx(14.71, abs=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.iterative_rigid_modes(mats, s, 1e-3)
    assert N.shape == (mats.n, 0)
    monkeypatch.setattr(_eigen, "zero_stiffness_count", lambda K: 3)
    monkeypatch.setattr(_eigen, "_RIGID_BLOCK_MAX", 16)  # the refusal after a short widening
    with pytest.raises(geardyn.analysis.AnalysisError, match="ambiguous"):
        _eigen.iterative_rigid_modes(mats, s, 1e-3)


def _free_beside_supported():
    """Found by the slow property profile (seed 22, shrunk): a free 0.51 m x 10 mm shaft of 75
    elements beside a 0.26 m x 21.4 mm one on two cross-coupled bearings (k_yz = -k_zy = 0.3 k)."""
    steel = Material(2.1e11, 0.3, 7850.0)
    s0 = Shaft("s0", (ShaftSection(0.5099290892128707, 0.009999769744141627, n_elements=75),),
               steel)
    s1 = Shaft("s1", (ShaftSection(0.2598804958030793, 0.02142563895438168, n_elements=75),),
               steel)

    def bearing(node, k):
        return Bearing("s1", node, k, k, k_yz=0.3 * k, k_zy=-0.3 * k, k_xx=k,
                       k_torsion=1e-3 * k)

    return System(shafts=(s0, s1), bearings=(bearing(0, 73043504.04123257),
                                             bearing(75, 10689276.651123961)))


def test_an_unconverged_rigid_search_is_made_again_below_the_first_flexible_mode():
    """The default shift (6883 rad/s) lies above the free shaft's first flexible mode (~1100
    rad/s): the search stalled at its cap and its basis carried 6 % motion of the supported
    shaft, so the modes were refused for a non-symmetric stiffness acting on a rigid-body
    motion.  Searched again at 0.2 x the first-flexible estimate, the basis is the free shaft's
    six rigid motions (expected: exactly zero motion of the supported shaft, to rounding), with
    no warning; at 3000 rad/s the gyroscopic coupling of the free shaft's tilts gives the
    documented refusal (partly damped rigid-body modes), not the wrong one."""
    system = _free_beside_supported()
    mats = system_matrices(system, 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        N = _eigen.rigid_body_modes(mats, _eigen.default_shift(mats), 1e-3)
    on_s1 = np.array([label[0] == "s1" for label in mats.dof_map.labels])
    assert N.shape[1] == 6
    assert np.abs(N[on_s1]).max() <= 1e-9 * np.abs(N).max()
    with pytest.raises(AnalysisError, match="partly damped"):
        geardyn.modal(system, 12, speed=3000.0)
