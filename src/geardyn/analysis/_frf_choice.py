"""The cost model behind ``geardyn.frf(..., method="auto")``: which of modal, reduced and
direct is cheapest for a problem.

Estimated wall times [s] on one core of the 2-core development machine, from the sizes alone
(deterministic: the choice never depends on the machine's load).  The constants were fitted
to single-threaded timings of the paper's rotor at 16, 256 and 1024 elements per shaft
(170, 2570 and 10 250 DOF) and of a 10-shaft gear train (850 DOF); only their ratios matter.

* One complex sparse LU of K - omega^2 M + i omega C: ``LU_FIXED + LU_PER_DOF * n`` (banded
  FE pattern: linear in n); one solve with it: ``SOLVE_PER_DOF * n`` per right-hand side.
* direct: one LU and m solves per frequency.
* modal: the sparse eigen-solve of the k modes below cutoff * f_max (ARPACK with
  ~2k Lanczos vectors of length n, then dense work on k x k blocks: ``MODAL_NK * n k +
  MODAL_K3 * k^3 + MODAL_FIXED``), the sum over n_f x k terms per pair, and one LU for the
  truncation check.
* reduced: ~ 4 + k_band / 4 expansion points (k_band: modes below f_max), each one LU and
  moments + 1 solves per input, a basis of r ~ 1.3 k_band + 6 m + 6 vectors, ~4 rounds of a
  complex Schur form of the 2r-state model (``SCHUR * (2r)^3``) and a back-substitution
  over the frequencies (``BACKSUB * (2r)^2 n_f m``), and ~3 check solves.

Modal is preferred when its estimate is within ``MODAL_MARGIN`` (25 %) of the cheapest or
below ``MODAL_SMALL`` (0.1 s, where fixed overheads dominate the estimates and the choice
saves the user nothing): the estimates are no better than that, and the modal sum is the
paper's method (Eq. 25), whose result also says which modes it summed and how accurate they
are.  The default takes the cheapest whose accuracy is
enough: a truncated modal sum must have an
estimated error <= rtol (else the next method is taken); the reduced method refuses by itself
when it cannot reach rtol; the direct solve is exact.
"""

from __future__ import annotations

import math

LU_FIXED = 3e-4
LU_PER_DOF = 1.0e-6
SOLVE_PER_DOF = 1.0e-7
MODAL_FIXED = 1.6e-2
MODAL_NK = 4.4e-6
MODAL_K3 = 3.9e-7
MODAL_SUM = 1e-8  # per frequency, mode and pair
SCHUR = 6e-9
BACKSUB = 5e-10
ROUNDS = 4
MODAL_MARGIN = 1.25
MODAL_SMALL = 0.1


def _lu(n: int) -> float:
    return LU_FIXED + LU_PER_DOF * n


def costs(n: int, n_f: int, m: int, p: int, k_cut: int, cutoff_factor: float) -> dict:
    """Estimated seconds of each method: {"modal": ..., "reduced": ..., "direct": ...}.

    Parameters
    ----------
    n : int
        DOF count.
    n_f : int
        Number of frequencies.
    m, p : int
        Number of inputs and outputs.
    k_cut : int
        Modes below cutoff_factor * f_max (what the default modal sum keeps).
    cutoff_factor : float
        The modal sum's cutoff factor; modes below f_max are estimated as
        k_cut / sqrt(cutoff_factor) (bending modes thin out with frequency, ~ sqrt(f)).
    """
    solve = SOLVE_PER_DOF * n
    direct = n_f * (_lu(n) + m * solve)
    k = max(k_cut, 1)
    modal = (MODAL_FIXED + MODAL_NK * n * k + MODAL_K3 * k**3 + MODAL_SUM * n_f * 2 * k * m * p
             + _lu(n))
    k_band = k_cut / math.sqrt(max(cutoff_factor, 1.0))
    points = 4 + k_band / 4
    r = min(n, 1.3 * k_band + 6 * m + 6)
    reduced = ((points + 3) * (_lu(n) + 4 * m * solve)
               + ROUNDS * (SCHUR * (2 * r) ** 3 + BACKSUB * (2 * r) ** 2 * n_f * m))
    return {"modal": modal, "reduced": reduced, "direct": direct}


def ranked(estimates: dict) -> list:
    """Method names, cheapest first (modal first within MODAL_MARGIN of the cheapest or
    below MODAL_SMALL)."""
    order = sorted(estimates, key=estimates.get)
    if "modal" in estimates and estimates["modal"] <= max(MODAL_MARGIN * estimates[order[0]],
                                                          MODAL_SMALL):
        order.remove("modal")
        order.insert(0, "modal")
    return order
