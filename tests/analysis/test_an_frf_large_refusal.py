"""The modal FRF of a model too large for a dense solve: when its sparse modes are refused,
the refusal reaches the caller instead of a dense solve of every mode; the default
(method="auto") passes on to the next cheapest method and says so.

Found by benchmarks/bench_scale.py: at 1024 elements per shaft (10 250 DOF) the sparse solve of
the 30 modes below 2 f_max is refused (eigenvalue error estimate 1.1e-6 > 1e-6), and the
fallback meant for small models started a dense eigen-solve of the 20 500-state pencil (RSS
past 4 GB and still growing after minutes).  The test shrinks the size limit instead of
building such a model: the paper's model (170 DOF) stands in for a large one.
"""

from __future__ import annotations


import numpy as np
import pytest

import geardyn
from geardyn.analysis import AccuracyError, _eigen


def _refusing_sparse_solve(real_solve):
    def solve(mats, n_modes, method="auto", **kwargs):
        if method != "dense":
            raise AccuracyError("modal result refused: estimated relative eigenvalue error "
                                "1.1e-06 above 1e-06 (stand-in)", failure="error bound")
        solve.dense_calls += 1
        return real_solve(mats, n_modes, method, **kwargs)

    solve.dense_calls = 0
    return solve


def test_a_large_model_gets_the_refusal_not_a_dense_solve(monkeypatch):
    model = geardyn.assemble(geardyn.examples.saxena2017())
    solve = _refusing_sparse_solve(_eigen.solve)
    monkeypatch.setattr(_eigen, "solve", solve)
    monkeypatch.setattr(_eigen, "_DENSE_REFINE_MAX", model.n_dof - 1)
    with pytest.raises(AccuracyError, match="1.1e-06 above 1e-06"):
        geardyn.frf(model, np.linspace(1.0, 8000.0, 50), ("driving", 5, "y"),
                    ("driving", 4, "y"), method="modal")
    assert solve.dense_calls == 0


def test_the_default_passes_a_refused_modal_sum_on(monkeypatch):
    """method="auto" on the paper's model ranks modal first (cost model); refused, the next
    method (reduced) answers, and the result says why.  Expected values: the direct solve."""
    model = geardyn.assemble(geardyn.examples.saxena2017())
    f = np.linspace(20.0, 8000.0, 2000)
    monkeypatch.setattr(_eigen, "solve", _refusing_sparse_solve(_eigen.solve))
    monkeypatch.setattr(_eigen, "_DENSE_REFINE_MAX", model.n_dof - 1)
    res = geardyn.frf(model, f, ("driving", 5, "y"), ("driving", 4, "y"))
    assert res.method == "reduced" and "modal refused" in res.method_choice
    ref = geardyn.frf(model, f[::50], ("driving", 5, "y"), ("driving", 4, "y"),
                      method="direct")
    assert np.abs(res.H[::50] - ref.H).max() <= 1e-6 * np.abs(ref.H).max()


def test_a_small_model_still_falls_back_to_the_dense_solve(monkeypatch):
    """Unchanged below the limit: the refusal of the sparse path leads to the dense one."""
    model = geardyn.assemble(geardyn.examples.saxena2017())
    solve = _refusing_sparse_solve(_eigen.solve)
    monkeypatch.setattr(_eigen, "solve", solve)
    res = geardyn.frf(model, np.linspace(1.0, 8000.0, 50), ("driving", 5, "y"),
                      ("driving", 4, "y"), method="modal")
    assert solve.dense_calls == 1 and res.method == "modal"
