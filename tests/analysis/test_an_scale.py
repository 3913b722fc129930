"""Scale: the default shift, kinematic rigid-body modes, reuse across speeds, the fixed-order
direct FRF, the threading policy, and the gear-train generator (issue 9).

Sizes up to 256 elements per shaft run in the ordinary suite; larger ones are ``slow``, and
4096 / 10 000 elements (the benchmark's largest, minutes on the 2-core machine) run only with
GEARDYN_LARGE_TESTS=1.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import geardyn
from geardyn.analysis import _eigen, _threads
from geardyn.model import ModelError

LARGE = pytest.mark.skipif(os.environ.get("GEARDYN_LARGE_TESTS") != "1",
                           reason="minutes on 2 cores; set GEARDYN_LARGE_TESTS=1")

# Computed by the code before this change (commit 6a29ce2, "eigen: drop the dense shift-invert
# operator"): the paper's model (16 elements per shaft) and a refined one (64), modal(12).
BEFORE_MODAL = {
    16: [-0.8056964644539448 + 3602.72883837921j, -1.1652785088465976 + 4232.310867709694j,
         -1.176415823216189 + 4245.080065710626j, -1.1871802860122784 + 4257.479174393324j,
         -89.57966846753976 + 20379.406269018215j, -89.57966846821523 + 20379.406269018993j,
         -94.38674896558092 + 20686.096258462836j, -94.38674896665748 + 20686.096258465026j,
         -104.51890747849717 + 28859.83460718807j, -583.1809748666005 + 36585.935770296426j,
         -587.325488170693 + 36704.57502825983j, -594.0725163804015 + 36841.49425520634j],
    64: [-0.8056855886809444 + 3602.7142521422875j, -1.1652521443691057 + 4232.281933386236j,
         -1.1763893256878646 + 4245.051155821788j, -1.1871536475478024 + 4257.450280921697j,
         -89.51195517031636 + 20373.63398982886j, -89.51195516681378 + 20373.63398984024j,
         -94.31110814671615 + 20680.02331653071j, -94.31110814282079 + 20680.023316549297j,
         -104.45502636159301 + 28846.754698064866j, -580.5278940493275 + 36541.158449074406j,
         -584.6502912128043 + 36659.62980876191j, -591.3615845830134 + 36796.292812678555j],
}
FRF_HZ = [10.0, 300.0, 573.0, 1500.0, 4000.0]
# the same commit: default (modal + residual) and direct FRF, driving node 5 y -> node 4 y
BEFORE_FRF = [1.290278029938219e-08 - 1.5610428611908723e-13j,
              1.640779672036764e-08 - 7.005957100152793e-12j,
              3.815707078397229e-06 - 1.2413864679982593e-06j,
              -2.638792089025763e-10 - 6.359678659551874e-12j,
              -1.499339682047354e-09 - 7.363488121319999e-11j]
BEFORE_DIRECT = [1.2902780303341844e-08 - 1.561021177942445e-13j,
                 1.64077964572786e-08 - 7.006478149407986e-12j,
                 3.815707078484201e-06 - 1.2413864719901225e-06j,
                 -2.6384487164279514e-10 - 6.434250857436489e-12j,
                 -1.4970115276490836e-09 - 7.527296333859086e-11j]


def _model(n_elements):
    return geardyn.assemble(geardyn.examples.saxena2017(n_elements=n_elements))


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b) / np.abs(b)))


# ---------------------------------------------------------------- results unchanged


@pytest.mark.parametrize("n_elements", [16, 64])
def test_modal_frequencies_unchanged(n_elements):
    res = geardyn.modal(_model(n_elements), 12)
    assert _rel(res.eigenvalues, BEFORE_MODAL[n_elements]) <= 1e-10


def test_paper_frfs_unchanged():
    m = _model(16)
    args = (m, FRF_HZ, ("driving", 5, "y"), ("driving", 4, "y"))
    assert _rel(geardyn.frf(*args).H.ravel(), BEFORE_FRF) <= 1e-8
    assert _rel(geardyn.frf(*args, method="direct").H.ravel(), BEFORE_DIRECT) <= 1e-8


def test_direct_frf_fixed_order_equals_a_fresh_lu_per_frequency():
    """The reused column order changes only rounding: compare with scipy's own splu."""
    from scipy.sparse.linalg import splu

    m = _model(64)
    i, o = m.dof_map.index("driving", 20, "y"), m.dof_map.index("driving", 16, "z")
    f = np.array([5.0, 573.0, 2500.0, 7000.0])
    H = geardyn.frf(m, f, ("driving", 20, "y"), ("driving", 16, "z"), method="direct").H
    for k, w in enumerate(2 * np.pi * f):
        e = np.zeros(m.n_dof, dtype=complex)
        e[i] = 1.0
        x = splu((m.K - w * w * m.M + 1j * w * m.C).tocsc()).solve(e)
        assert abs(H[k, 0, 0] - x[o]) <= 1e-10 * abs(x[o])


@pytest.mark.slow
def test_refined_large_model_modes_unchanged_by_new_shift_and_kinematic_rigid_modes():
    """Above 3000 DOF the shift is capped and the rigid modes come from the kinematics; the
    frequencies equal those of the former rule (1 % bound, iterative rigid modes), which is
    still below the first flexible mode at 512 elements (~290 Hz < 573 Hz).  Refined models
    are less well conditioned: the solver's own error bound (~1e-8 at 10 000 DOF) is the
    tolerance where it exceeds 1e-10."""
    m = _model(512)
    dk, dm = m.K.diagonal(), m.M.diagonal()
    old_shift = 0.01 * float(np.sqrt(np.min(dk / dm)))
    old = _eigen.solve(m, 12, shift=old_shift,
                       rigid=_eigen.iterative_rigid_modes(m, old_shift, 1e-3))
    new = _eigen.solve(m, 12)
    assert new.shift != old.shift  # the new rule did act
    tol = max(1e-10, old.accuracy.error_bound + new.accuracy.error_bound)
    assert _rel(new.lam, old.lam) <= tol


# ---------------------------------------------------------------- the default shift


def _first_flexible(m):
    return 2 * np.pi * geardyn.modal(m, 1).natural_frequencies_hz[0]


@pytest.mark.parametrize("n_elements", [16, 64, 256])
def test_default_shift_below_first_flexible_mode(n_elements):
    m = _model(n_elements)
    assert _eigen.default_shift(m) < 0.5 * _first_flexible(m)


@pytest.mark.slow
@pytest.mark.parametrize("n_elements", [1024, 2500])
def test_default_shift_below_first_flexible_mode_refined(n_elements):
    m = _model(n_elements)
    s, f1 = _eigen.default_shift(m), _first_flexible(m)
    assert s < 0.5 * f1
    # the former rule would have put it at 0.7 and 1.09 x f1 (issue 9): the cap is what acts
    assert s == pytest.approx(0.2 * f1, rel=1e-3)


@LARGE
@pytest.mark.parametrize("n_elements", [4096, 10000])
def test_default_shift_below_first_flexible_mode_largest(n_elements):
    m = _model(n_elements)
    assert _eigen.default_shift(m) < 0.5 * _first_flexible(m)


def test_first_flexible_estimate_is_an_upper_bound_close_to_the_mode():
    """A Ritz value of the undamped pencil: >= the undamped first frequency, within 1 %."""
    from scipy.linalg import eigh

    m = _model(16)
    w2 = eigh(m.K.toarray(), m.M.toarray(), eigvals_only=True)
    w1 = np.sqrt(w2[w2 > 1e-6 * w2.max() * 1e-6][0])  # first non-rigid (rigid: ~1e-9 rad^2/s^2)
    est = _eigen.first_flexible_estimate(m, 1.0)
    assert w1 * (1 - 1e-9) <= est <= 1.01 * w1


# ---------------------------------------------------------------- kinematic rigid-body modes


def _same_span(A, B, M):
    """Both M-orthonormal: the singular values of A^T M B are all 1 iff the spans agree."""
    assert A.shape == B.shape
    sv = np.linalg.svd(A.T @ np.asarray(M @ B), compute_uv=False)
    return float(np.max(np.abs(sv - 1.0)))


@pytest.mark.parametrize("system", [
    geardyn.examples.saxena2017(),
    geardyn.examples.gear_train(n_shafts=4, n_elements=9),
    geardyn.examples.gear_train(n_shafts=3, n_elements=9, axial="free"),
], ids=["paper", "train4", "train3-axial-free"])
def test_kinematic_rigid_modes_equal_iterative_ones(system):
    m = geardyn.assemble(system)
    Nk = _eigen.kinematic_rigid_modes(m)
    Ni = _eigen.iterative_rigid_modes(m, _eigen.default_shift(m), 1e-3)
    assert Nk is not None
    assert _same_span(Nk, Ni, m.M) < 1e-8
    assert np.allclose(Nk.T @ (m.M @ Nk), np.eye(Nk.shape[1]), atol=1e-12)


def test_kinematic_rotation_follows_the_speed_ratios():
    """theta_x of shaft i / theta_x of shaft 0 = (-R_OUT / R_IN)^i (module docstring)."""
    import importlib

    gt = importlib.import_module("geardyn.examples.gear_train")  # the module, not the function
    m = geardyn.assemble(gt.gear_train(n_shafts=3, n_elements=6))
    N = _eigen.kinematic_rigid_modes(m)[:, 0]
    theta = [N[m.dof_map.index(f"shaft {i}", 2, "rx")] for i in range(3)]
    ratio = -gt.R_OUT / gt.R_IN
    assert np.allclose(np.array(theta) / theta[0], [1.0, ratio, ratio**2], rtol=1e-12)


def test_kinematics_give_way_when_a_bearing_grounds_the_torsion():
    """A torsional bearing removes the rotation: no kinematic candidate survives, and the
    count agrees (zero rigid-body modes)."""
    import dataclasses

    s = geardyn.examples.saxena2017()
    b = dataclasses.replace(s.bearings[0], k_torsion=1e4)
    m = geardyn.assemble(s.replace(bearings=(b,) + s.bearings[1:]))
    assert _eigen.kinematic_rigid_modes(m).shape == (m.n_dof, 0)


def test_kinematics_unknown_without_the_system():
    m = _model(16)
    bare = type(m).from_matrices(m.M, m.C, m.K)
    assert _eigen.kinematic_rigid_modes(bare) is None


def test_unconverged_rigid_search_warns(monkeypatch):
    """A shift far above the first flexible mode (573 Hz) cannot converge in 60 steps; with no
    first-flexible estimate to search again below (test_an_rigid_search.py has the search
    that recovers), it warns."""
    m = _model(16)
    monkeypatch.setattr(_eigen, "first_flexible_estimate", lambda *a: None)
    with pytest.warns(RuntimeWarning, match="not converged"):
        _eigen.iterative_rigid_modes(m, 2 * np.pi * 5e4, 1e-3)


# ---------------------------------------------------------------- Campbell reuse


def test_campbell_equals_fresh_modal_calls_per_speed():
    """Reusing the shift and the rigid basis across speeds changes nothing (1e-10)."""
    m = _model(16)
    rpm = [0.0, 6000.0, 12000.0]
    c = geardyn.campbell(m, rpm, n_modes=4)
    for k, n in enumerate(rpm):
        fresh = geardyn.modal(m, 6, speed_rpm=n).eigenvalues
        for lam in c.eigenvalues[k]:
            assert np.min(np.abs(fresh - lam) / np.abs(lam)) <= 1e-10


# ---------------------------------------------------------------- threading policy


def test_policy_switch_and_refusal():
    previous = _threads.set_blas_policy("unchanged")
    try:
        assert _threads.blas_policy() == "unchanged"
        with pytest.raises(ValueError, match="policy='many'"):
            _threads.set_blas_policy("many")
    finally:
        _threads.set_blas_policy(previous)
    assert _threads.blas_policy() == previous


SCRIPT = """
import os
from threadpoolctl import threadpool_info
from geardyn.analysis._threads import small_problem_blas, dense_lapack_blas
def blas():
    return sorted({d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"})
with small_problem_blas(10 ** 6):
    inside = blas()
    with dense_lapack_blas(2000):
        dense = blas()
print(inside, dense, blas())
"""


def test_single_policy_limits_large_problems_too_in_a_fresh_process():
    pytest.importorskip("threadpoolctl")
    env = dict(os.environ, OPENBLAS_NUM_THREADS="2", OMP_NUM_THREADS="2")
    env.pop("GEARDYN_BLAS_THREADS", None)
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                         env=env, check=True).stdout.split("] [")
    inside, dense, after = (s.strip(" []\n").split(",") for s in out)
    assert [int(x) for x in inside] == [1]  # a 10^6-state problem: single-threaded
    assert [int(x) for x in dense] == [2]  # large dense LAPACK: the environment's 2 threads
    assert [int(x) for x in after] == [2]


def test_environment_variable_selects_the_former_size_rule():
    pytest.importorskip("threadpoolctl")
    env = dict(os.environ, OPENBLAS_NUM_THREADS="2", GEARDYN_BLAS_THREADS="size")
    code = "from geardyn.analysis._threads import blas_policy\nprint(blas_policy())\n" + SCRIPT
    text = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, check=True).stdout
    assert text.splitlines()[0] == "size"
    assert text.splitlines()[1].startswith("[2]")  # large: left multi-threaded


# ---------------------------------------------------------------- the gear-train generator


def test_gear_train_layout_and_rigid_modes():
    train = geardyn.examples.gear_train(n_shafts=5, n_elements=6)
    assert len(train.shafts) == 5 and len(train.meshes) == 4 and len(train.gears) == 8
    res = geardyn.modal(train, 4)
    assert res.n_rigid_body == 1  # one free rotation of the whole train
    free = geardyn.modal(geardyn.examples.gear_train(n_shafts=2, n_elements=6, axial="free"), 4)
    assert free.n_rigid_body == 3  # plus one axial translation per shaft


@pytest.mark.parametrize("kwargs, field", [(dict(n_shafts=0), "n_shafts"),
                                           (dict(n_elements=2), "n_elements"),
                                           (dict(n_elements=True), "n_elements"),
                                           (dict(axial="loose"), "axial")])
def test_gear_train_refuses_bad_input(kwargs, field):
    with pytest.raises(ModelError, match=f"gear_train.{field}"):
        geardyn.examples.gear_train(**kwargs)


def test_benchmark_runs_the_smallest_size(capsys):
    """The benchmark's table and fit at one tiny size (a smoke test of its plumbing)."""
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "benchmarks"))
    try:
        import bench_scale
    finally:
        sys.path.pop(0)
    rows = [{"n_dof": 100, "assemble": 1.0}, {"n_dof": 1000, "assemble": 10.0}]
    assert bench_scale.fit_exponent(rows, "assemble") == pytest.approx(1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        assert bench_scale.main(["--sizes", "4", "--frf-points", "20"]) == 0
    assert "| 4 | 50 |" in capsys.readouterr().out


def test_benchmark_ratios_are_medians_of_alternated_pairs(capsys):
    """--compare --repeat: per cell the median of the pairs' ratios and their range."""
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "benchmarks"))
    try:
        import bench_scale
    finally:
        sys.path.pop(0)

    def row(t):
        return {"n_elements": 16, **{c: t for c in bench_scale.COLUMNS}}

    bench_scale.print_ratios([[row(1.0)], [row(1.0)], [row(1.0)]],
                             [[row(3.0)], [row(1.2)], [row(1.1)]])
    out = capsys.readouterr().out
    assert "3 alternated pair(s)" in out and "assemble 1.20 [1.10..3.00]" in out
