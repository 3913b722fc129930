"""The oracle itself against a 40-digit eigen-solution, on the case that showed QZ's limit.

A 1 m x 3.16 mm shaft in 3 elements on a 1e10 N/m and a 1.34e6 N/m bearing, both
cross-coupled (k_yz = -k_zy = 0.3 k), at rest: its two lowest pairs are circulatory splittings
+-eps + i omega of the y/z frequencies.  QZ on the scaled pencil alone put them 3.3e-6 and
9.6e-7 off (its error is normwise, ~eps x the 1e10 N/m bearing's scaled stiffness), while
geardyn was 1e-13 off; the refinement of oracle.refined_eigenvalues removes that error.

Expected values: mpmath 1.3.0, ``mp.eig`` at 40 significant digits of the companion matrix
[[0, I], [-M^-1 K, -M^-1 C]] of geardyn's assembled M, C, K (system_matrices), rounded to
double.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from geardyn.analysis._inputs import system_matrices
from geardyn.model import Bearing, Disk, Material, Shaft, ShaftSection, System

sys.path.insert(0, str(Path(__file__).resolve().parent))
import oracle  # noqa: E402

EXACT = np.array([-8.427095459429042e-05 + 40.38853891420037j,
                  8.427095459429042e-05 + 40.38853891420037j,
                  -1.3739612559977366e-03 + 163.3237369217394j,
                  1.3739612559977366e-03 + 163.3237369217394j,
                  0.00957779969364507 + 403.0893826370577j])


def circulatory_slender_shaft():
    steel = Material(2.1e11, 0.3, 7850.0)
    shaft = Shaft("s0", (ShaftSection(1.0, 10 ** -2.5, n_elements=3),), steel)

    def bearing(node, k):
        return Bearing("s0", node, k, k, k_yz=0.3 * k, k_zy=-0.3 * k, k_xx=k,
                       k_torsion=1e-3 * k)

    return System(shafts=(shaft,), bearings=(bearing(0, 1e10), bearing(3, 1344095.5837945438)))


def test_refined_oracle_equals_the_40_digit_solution():
    mats = system_matrices(circulatory_slender_shaft())
    with oracle.single_thread_blas():
        lam = oracle.oracle_eigenvalues(mats)
        lam = oracle.refined_eigenvalues(mats, lam, 10.0, 500.0)
    upper = lam[lam.imag > 0]
    for exact in EXACT:
        nearest = upper[np.argmin(np.abs(upper - exact))]
        assert abs(nearest - exact) < 1e-11 * abs(exact), (nearest, exact)


def soft_support_next_to_a_stiff_bearing():
    """A case of the property strategy (CI set): a 73 mm x 10 mm shaft in 36 elements with a
    disk, on a 1714 N/m and a cross-coupled 4.95e10 N/m bearing, at rest.  Its lowest pair
    (8.118771 rad/s, twice: y and z) came out of QZ at 8.11872 and 8.26681 rad/s with one BLAS
    thread (8.11836 with several): the 1.8 % displaced value was kept as an unconfirmed
    oracle mode, and geardyn's right answer failed the property test."""
    steel = Material(2.1e11, 0.3, 7850.0)
    shaft = Shaft("s0", (ShaftSection(0.07302787238751926, 0.01, n_elements=36),), steel)
    k0, k1 = 1714.034152465495, 49524206758.39911
    soft = Bearing("s0", 0, k0, k0, c_yy=1e-4 * k0, c_zz=1e-4 * k0, k_xx=k0,
                   k_torsion=1e-3 * k0)
    stiff = Bearing("s0", 36, k1, k1, c_yy=1e-4 * k1, c_zz=1e-4 * k1, k_yz=0.3 * k1,
                    k_zy=-0.3 * k1, k_xx=k1, k_torsion=1e-3 * k1)
    disk = Disk("s0", 28, 0.25208847182413985, 0.9999997255105045, 0.13838708904890482)
    return System(shafts=(shaft,), bearings=(soft, stiff), disks=(disk,))


def test_a_displaced_qz_value_next_to_a_kept_one_is_dropped():
    """QZ's values with the lowest pair replaced by the one-thread values (one of them 1.8 %
    off): the refined set has the pair at 8.118771 rad/s and nothing within 1 % of 8.2668.
    Expected: a dense shift-invert at 8.1 rad/s (its error estimate 7e-12 relative) finds
    exactly two eigenvalues with Im > 0 within 10 % of 8.1 rad/s, both at 8.118771."""
    mats = system_matrices(soft_support_next_to_a_stiff_bearing())
    with oracle.single_thread_blas():
        lam = oracle.oracle_eigenvalues(mats)
        A, B, w0 = oracle.scaled_pencil(mats)
        found, _ = oracle._shift_invert(A, B, w0, 8.1j)
    truth = found[(np.abs(found - 8.1j) < 0.81) & (found.imag > 0)]
    assert truth.size == 2 and np.allclose(truth, -0.003292 + 8.118771j, atol=1e-6)
    slow = np.abs(lam) < 20.0
    qz = np.array([-0.00329233 + 8.11871556j, -0.00329224 + 8.26681431j])
    lam = np.concatenate([lam[~slow], qz, qz.conj()])
    with oracle.single_thread_blas():
        refined = oracle.refined_eigenvalues(mats, lam, 1.0, 20.0)
    near = refined[(np.abs(refined) < 20.0) & (refined.imag > 0)]
    assert np.abs(near - qz[1]).min() > 0.01 * abs(qz[1])
    # shifts at different points agree to 8e-10 here; the property test compares to 1e-8
    assert oracle.match_error(truth, near) < 1e-8 and oracle.match_error(near, truth) < 1e-8
