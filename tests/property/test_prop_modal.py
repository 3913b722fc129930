"""Property tests: random valid systems vs the independent dense oracle (oracle.py).

Systems: 1-3 shafts, 1 to 60 elements in total (200 in the slow profile), diameters and lengths (stiffness) over 10
decades, free or on bearings (stiffness 1e3-1e11 N/m, cross-coupled k_yz != k_zy optional,
damping optional), disks, gyroscopic C (speed != 0).  Every result is either refused with the
typed AccuracyError or agrees with the oracle: every reported eigenvalue within
max(1e-8, 10 x geardyn's own error bound) of the oracle's (the oracle, QZ in double precision
on the same matrices, has an error of the same order as geardyn's bound), and the modal FRF
with every mode within 1e-6 of a direct dense solve (normwise).

Profiles: GEARDYN_HYPOTHESIS=slow runs 10x the examples (hours on a loaded 2-core machine:
~12 s per example at nice 15); GEARDYN_PROPERTY_REPORT=FILE keeps the outcome counts in FILE
after every example; GEARDYN_PROPERTY_EXAMPLES=N sets the example count (with pytest's
--hypothesis-seed, a long run splits into independent shards, one per core).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings, strategies as st

import geardyn
from geardyn.analysis import AccuracyError, AnalysisError
from geardyn.analysis._inputs import system_matrices
from geardyn.model import Bearing, Disk, Material, Shaft, ShaftSection, System

sys.path.insert(0, str(Path(__file__).resolve().parent))
import oracle  # noqa: E402

# explicit settings (not load_profile): other suites keep their own hypothesis defaults
PROFILE = os.environ.get("GEARDYN_HYPOTHESIS", "ci")
settings.register_profile("geardyn-modal-ci", max_examples=200, deadline=None, derandomize=True,
                          database=None, phases=[Phase.explicit, Phase.reuse, Phase.generate],
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("geardyn-modal-slow", max_examples=2000, deadline=None,
                          database=None, phases=[Phase.explicit, Phase.reuse, Phase.generate],
                          suppress_health_check=[HealthCheck.too_slow])
# the oracle is a dense QZ of 12 x elements states: 200 elements (2400 states) only when slow
MAX_ELEMENTS = 200 if PROFILE == "slow" else 60
BASE = settings.get_profile("geardyn-modal-slow" if PROFILE == "slow" else "geardyn-modal-ci")
if os.environ.get("GEARDYN_PROPERTY_EXAMPLES"):
    BASE = settings(BASE, max_examples=int(os.environ["GEARDYN_PROPERTY_EXAMPLES"]))

STEEL = Material(2.1e11, 0.3, 7850.0)
OUTCOMES: dict[str, int] = {}


@st.composite
def systems(draw):
    n_shafts = draw(st.integers(1, 3))
    # mostly small systems (the oracle is an O(n^3) QZ), some up to 200 elements in total
    total = draw(st.one_of(*[st.integers(1, 8)] * 7, st.integers(1, MAX_ELEMENTS)))
    counts = [max(1, total // n_shafts)] * n_shafts
    shafts, bearings, disks = [], [], []
    for j, ne in enumerate(counts):
        length = 10 ** draw(st.floats(-1.5, 0.5))
        diameter = 10 ** draw(st.floats(-2.5, -0.7))
        name = f"s{j}"
        shafts.append(Shaft(name, (ShaftSection(length, diameter, n_elements=ne),), STEEL))
        if draw(st.booleans()):
            disks.append(Disk(name, draw(st.integers(0, ne)), 10 ** draw(st.floats(-1, 2)),
                              10 ** draw(st.floats(-3, 0)), 10 ** draw(st.floats(-3, 0))))
        if draw(st.integers(0, 3)) == 0:
            continue  # a free shaft (6 rigid-body modes)
        for node in (0, ne):
            k = 10 ** draw(st.floats(3, 11))
            c = draw(st.sampled_from([0.0, 1e-4 * k, 1e-2 * k]))
            cross = draw(st.sampled_from([0.0, 0.0, 0.3]))
            bearings.append(Bearing(name, node, k, k, c_yy=c, c_zz=c, k_yz=cross * k,
                                    k_zy=-cross * k, k_xx=k, k_torsion=1e-3 * k))
    system = System(shafts=tuple(shafts), bearings=tuple(bearings), disks=tuple(disks))
    speed = draw(st.sampled_from([0.0, 0.0, 300.0, 3000.0]))
    return system, speed


def _note(outcome: str):
    """Count an outcome; with GEARDYN_PROPERTY_REPORT=FILE also keep the counts in FILE (JSON)
    after every example, so that a long slow-profile run cut short still says how far it got
    (the teardown prints them only at the end)."""
    OUTCOMES[outcome] = OUTCOMES.get(outcome, 0) + 1
    report = os.environ.get("GEARDYN_PROPERTY_REPORT")
    if report:
        Path(report).write_text(json.dumps(dict(sorted(OUTCOMES.items())), indent=2))


@settings(BASE)
@given(systems())
def test_modes_and_frf_equal_the_oracle_or_are_refused(case):
    system, speed = case
    mats = system_matrices(system, speed)
    n_req = "all" if mats.n <= 60 else min(12, mats.n // 4)
    try:
        res = geardyn.modal(system, n_req, speed=speed)
    except AccuracyError:
        _note("refused: accuracy")
        return
    except AnalysisError as exc:  # documented limitation, a clean typed refusal
        assert "partly damped" in str(exc)
        _note("refused: gyroscopic rigid-body modes")
        return
    absg = np.abs(res.eigenvalues)
    reported = np.abs(np.concatenate([res.eigenvalues, res.overdamped_eigenvalues + 0j]))
    with oracle.single_thread_blas():
        lam = oracle.oracle_eigenvalues(mats)
        lam = oracle.refined_eigenvalues(mats, lam, 0.5 * reported.min(), 1.01 * reported.max())
    tol = max(1e-8, 10 * res.eigenvalue_error_bound)
    assert oracle.match_error(res.eigenvalues, lam) < tol
    if res.overdamped_eigenvalues.size:
        assert oracle.match_error(res.overdamped_eigenvalues + 0j, lam) < tol
    # the reported modes are the lowest ones: no oracle mode within their range is missing
    # (below half the lowest one the oracle's rigid-body Jordan blocks, split by QZ to
    # ~sqrt(eps) w0, are indistinguishable from modes; the rigid count is tested apart)
    ref = oracle.flexible(lam, 0.5 * absg.min())
    ref = ref[ref.imag > 1e-9 * np.abs(ref)]
    below = ref[np.abs(ref) < 0.999 * absg.max()]
    assert oracle.match_error(below, res.eigenvalues) < tol
    _note("accepted")
    if mats.n <= 60:
        _check_frf(system, speed, mats, res)


def _check_frf(system, speed, mats, res):
    shaft = system.shafts[0].name
    node = system.shafts[0].n_elements
    f = np.abs(res.frequencies_hz).max() * np.array([0.3, 0.77, 1.3]) + 1.0
    try:
        fr = geardyn.frf(system, f, (shaft, 0, "y"), (shaft, node, "y"), n_modes="all",
                         speed=speed)
    except AnalysisError:
        return
    o = mats.dof_map.index(shaft, node, "y")
    i = mats.dof_map.index(shaft, 0, "y")
    direct = oracle.direct_receptance(mats, 2 * np.pi * f, o, i)
    assert np.abs(fr.H[:, 0, 0] - direct).max() <= 1e-6 * np.abs(direct).max() + 1e-300


def teardown_module():
    print(f"\nproperty outcomes: {OUTCOMES}")
