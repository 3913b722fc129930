"""Which modes are "the lowest n": the smallest |lambda|, on both paths, whatever the damping.

Regression of a case found by the random-system strategy of tests/property (slow profile): one
slender shaft on a cross-coupled bearing and a heavily damped one (c/k = 1e-2 s), speed 300
rad/s.  The default shift s = 11 507 rad/s is ten times the first frequency (it is 1 % of a loose
upper bound), and both paths ranked modes by the distance to -s: the 12th mode kept was the one
at |lambda| = 28 921 rad/s (zeta = 0.072), nearer -s than the lighter one at 28 771 rad/s
(zeta = 0.056), which was dropped, silently.

Expected values: the independent dense oracle of tests/property/oracle.py (QZ on geardyn's
assembled M, C, K, refined by dense shift-invert).  ARPACK's start vector is fixed in geardyn,
but scipy's ARPACK keeps internal state between calls, so the modal solve runs after a few
unrelated ``eigs`` calls (the reported failure was attributed to that state).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sparse
import scipy.sparse.linalg as sla

import geardyn
from geardyn.analysis import _eigen
from geardyn.analysis._inputs import system_matrices
from geardyn.model import Bearing, Material, Shaft, ShaftSection, System

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "property"))
import oracle  # noqa: E402

STEEL = Material(2.1e11, 0.3, 7850.0)
SPEED = 300.0


def damped_cross_coupled_shaft():
    """The exact system the property strategy drew (its floats, not rounded)."""
    k0, k1 = 235461.74115611528, 741861.085792819
    shaft = Shaft("s0", (ShaftSection(0.1868996724182242, 3.1622776601683794e-3,
                                      n_elements=53),), STEEL)
    b0 = Bearing("s0", 0, k0, k0, c_yy=1e-4 * k0, c_zz=1e-4 * k0, k_yz=0.3 * k0,
                 k_zy=-0.3 * k0, k_xx=k0, k_torsion=1e-3 * k0)
    b1 = Bearing("s0", 53, k1, k1, c_yy=1e-2 * k1, c_zz=1e-2 * k1, k_xx=k1,
                 k_torsion=1e-3 * k1)
    return System(shafts=(shaft,), bearings=(b0, b1))


@pytest.fixture(scope="module")
def case():
    system = damped_cross_coupled_shaft()
    mats = system_matrices(system, SPEED)
    with oracle.single_thread_blas():
        lam = oracle.oracle_eigenvalues(mats)
        lam = oracle.refined_eigenvalues(mats, lam, 1.0, 4e4)
    lowest = lam[lam.imag > 1e-9 * np.abs(lam)]
    lowest = lowest[np.argsort(np.abs(lowest))][:12]
    return system, mats, lowest


def _move_arpack_state():
    A = sparse.random(60, 60, density=0.2, random_state=3) + sparse.eye(60)
    for k in (2, 3, 5, 4):
        sla.eigs(A, k=k)


def test_modal_keeps_the_twelve_lowest_modes_of_the_oracle(case):
    system, mats, lowest = case
    assert _eigen.default_shift(mats) > 10 * np.abs(lowest[1])  # the premise: a large shift
    _move_arpack_state()
    res = geardyn.modal(system, 12, speed=SPEED)
    # the same 12 eigenvalues (pairwise, both ways), to the oracle's 1e-8 floor
    assert oracle.match_error(res.eigenvalues, lowest) < 1e-8
    assert oracle.match_error(lowest, res.eigenvalues) < 1e-8
    # the dropped one of the defect: |lambda| = 28 771 rad/s, zeta = 0.056 (oracle)
    assert np.isclose(np.abs(res.eigenvalues).max(), np.abs(lowest).max(), rtol=1e-8)


def test_sparse_path_selects_the_same_modes_as_the_dense_one(case):
    """ARPACK finds the modes nearest its shift; it widens its count until those include every
    mode up to the 12th lowest |lambda| (the sparse result here fails its biorthonormality
    check and is refined densely, so the selection is tested on sparse_modes itself)."""
    _system, mats, lowest = case
    s = _eigen.default_shift(mats)
    N = _eigen.rigid_body_modes(mats, s, 1e-3)
    kind, _ = _eigen.classify_rigid(mats, N)
    _move_arpack_state()
    lam = _eigen.sparse_modes(mats, N, kind, -s, 12, 1e-3, s)[0]
    osc = lam[lam.imag > 0]
    assert osc.size == 12
    assert oracle.match_error(osc, lowest) < 1e-8
    assert oracle.match_error(lowest, osc) < 1e-8
