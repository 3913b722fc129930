"""The eigen-solves of a Campbell sweep, in this process or split over worker processes.

Each speed is one eigen-problem; consecutive speeds share what does not change (the default
shift, the rigid-body basis when K keeps its null space) and each starts from the previous
speed's modes (``geardyn.modal(..., reuse=previous)``, :mod:`._eigen_warm`).  The speeds are
independent otherwise, so with ``workers > 1`` equal contiguous blocks of speeds (at most
_BLOCK each, at least one per worker) are solved in
worker processes (a ``multiprocessing`` pool with the "spawn" start method: no fork of a
process whose BLAS runs threads; Ctrl-C stops the workers too), each block starting cold at
its first speed, and the modes are
tracked afterwards in this process, in speed order.  The result equals the serial one to
round-off (a block's first speed is solved cold instead of warm).

``solve_block`` is the pure, picklable unit of work: (model, speeds) in, the modes that the
tracking needs out.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .errors import AnalysisError, TooFewModesError

# Most speeds per block handed to a worker: small enough for steady progress, large enough that
# each block's cold first speed and its transfer stay a small share of the work.  The speeds
# are split into equal blocks, as many as needed for that but at least one per worker.
_BLOCK = 50
# Most worker processes the default ``workers="auto"`` starts, and the least work (speeds x
# DOF) worth starting them for: a worker takes ~1 s to start (it imports numpy, scipy,
# geardyn), about 400 speeds of a 200-DOF model or 8 of a 10 000-DOF one.
_AUTO_MAX_WORKERS = 4
_AUTO_MIN_WORK = 80_000
_AUTO_MIN_SPEEDS = 8


@dataclass(frozen=True)
class SpeedModes:
    """What the tracking needs of the modes at one speed."""

    eigenvalues: np.ndarray
    right_vectors: np.ndarray
    dominant_motion: tuple
    method: str


def solve_block(model, speeds_rpm: np.ndarray, n_pool: int, n_req: int, method: str,
                report=None) -> list[SpeedModes]:
    """The modes of ``model`` at each of ``speeds_rpm`` (in order, each warm-started from the
    one before), ``n_pool`` per speed (``n_req`` when the model has too few for the pool).

    Parameters
    ----------
    model : geardyn.operators.LinearModel
        The assembled model with its shaft speed ratios.
    speeds_rpm : ndarray
        Speeds of the reference shaft [rpm].
    n_pool : int
        Modes solved per speed.
    n_req : int
        Branches tracked (the least acceptable number of modes).
    method : str
        Eigen-solver path of ``geardyn.modal``.
    report : callable, optional
        Called with no argument after each speed (progress of a serial sweep).
    """
    from geardyn.results import rpm_to_rad_s

    from .modal import modal

    out, previous = [], None
    for rpm in speeds_rpm:
        while True:
            try:
                previous = modal(model, n_pool, speed=float(rpm_to_rad_s(rpm)), method=method,
                                 reuse=previous)
                break
            except TooFewModesError:
                if n_pool > n_req:
                    n_pool = n_req  # a small model: no spare modes to pool
                    continue
                raise
        if previous.right_vectors.shape[1] < n_req:
            raise AnalysisError(f"at {rpm:g} rpm only {previous.right_vectors.shape[1]} modes "
                                f"were found; n_modes={n_req} is too many")
        out.append(SpeedModes(previous.eigenvalues, previous.right_vectors,
                              previous.dominant_motion, previous.method))
        if report is not None:
            report()
    return out


def worker_count(workers, n_speeds: int, n_dof: int) -> int:
    """The number of processes for ``workers`` (an int >= 1 or "auto": one per CPU up to
    _AUTO_MAX_WORKERS when the sweep is worth it, n_speeds x n_dof >= _AUTO_MIN_WORK)."""
    if isinstance(workers, str) and workers == "auto":
        if n_speeds * n_dof < _AUTO_MIN_WORK or n_speeds < _AUTO_MIN_SPEEDS:
            return 1
        return max(1, min(_AUTO_MAX_WORKERS, os.cpu_count() or 1,
                          n_speeds // _AUTO_MIN_SPEEDS))
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise AnalysisError(f"workers={workers!r}: must be an int >= 1 or 'auto'")
    return int(workers)


def solve_speeds(model, speeds_rpm: np.ndarray, n_pool: int, n_req: int, method: str,
                 workers: int, report) -> list[SpeedModes]:
    """:func:`solve_block` over all speeds: here (``workers == 1``) or in blocks of at most
    _BLOCK speeds on ``workers`` processes; ``report(done, total)`` after each speed or
    block."""
    total = speeds_rpm.size
    if workers == 1:
        done = [0]

        def tick():
            done[0] += 1
            report(done[0], total)

        return solve_block(model, speeds_rpm, n_pool, n_req, method, tick)
    from multiprocessing import get_context

    # equal contiguous blocks, at least one per worker and at most _BLOCK speeds each
    blocks_of = np.array_split(np.arange(total), max(min(workers, total), -(-total // _BLOCK)))
    starts = [int(b[0]) for b in blocks_of]
    tasks = [(int(b[0]), model, speeds_rpm[b[0]:b[-1] + 1], n_pool, n_req, method)
             for b in blocks_of]
    blocks, done = {}, 0
    # workers ignore SIGINT: Ctrl-C reaches this process, which stops them all (terminate)
    pool = get_context("spawn").Pool(workers, initializer=_ignore_sigint)
    try:
        for a, block in pool.imap_unordered(_solve_task, tasks):
            blocks[a] = block
            done += len(block)
            report(done, total)
        pool.close()
    except BaseException:  # an error in a block, or Ctrl-C: nothing more is computed
        pool.terminate()
        raise
    finally:
        pool.join()
    return [modes for a in starts for modes in blocks[a]]


def _solve_task(task):
    """(first index, :func:`solve_block` of the block) for a worker process."""
    a, *arguments = task
    return a, solve_block(*arguments)


def _ignore_sigint():
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
