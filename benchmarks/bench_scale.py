"""Scaling benchmark: the paper's rotor refined from 16 to 10 000 elements per shaft.

    python benchmarks/bench_scale.py [--max-elements 1024] [--threads single|default]
                                     [--busy] [--compare [--repeat N]] [--frf-points 2000]
                                     [--json FILE]

For every size (``geardyn.examples.saxena2017(n_elements=n)``, 5 DOF per node) it times

* assemble: ``geardyn.assemble`` (best of a few calls; peak traced memory of one call),
* modal 12: ``geardyn.modal(model, 12)``,
* Campbell 20 speeds: ``geardyn.campbell(model, 0..12 000 rpm, n_modes=12)``,
* direct FRF: ``geardyn.frf(..., method="direct")`` over ``--frf-points`` frequencies
  1..8000 Hz (the issue's table uses 2000; fewer points are timed and scaled to 2000, marked
  "~"),
* modal FRF: ``geardyn.frf(..., method="modal")`` (modes below 2 f_max + residual), 2000
  points,
* reduced FRF: ``geardyn.frf(..., method="reduced")`` (multi-point Krylov, rtol 1e-6),
  2000 points,
* default FRF: ``geardyn.frf(...)`` with its default method (``"auto"``: the cheapest of the
  three by its cost model whose accuracy is enough), 2000 points,

and prints the table and the exponents p of a least-squares fit time ~ DOF^p, over every size
and over the sizes with >= 2500 DOF.  Beside each size it prints, for the default, modal and
reduced FRFs, the method (modes kept, residual; expansion points and basis), the deviation
from the direct solve, max |H - H_direct| / max |H_direct| over the directly solved
frequencies (the issue asks for <= 1e-6), and the method's own error estimate (the
result's ``error_estimate``: same norm), and the process's
peak resident memory after that size (ru_maxrss: an upper bound of that size's peak, since the
sizes grow; the issue's modal(12) target is <= 1.5 GB at 100 k DOF).

``--train N`` also times ``geardyn.examples.gear_train(n_shafts=N)`` (16 elements per shaft):
default against direct FRF, 2000 points 1..8000 Hz, first shaft node 5 y -> last shaft node 4 y
(the issue asks for the default to be no slower for N = 10).

Threads: ``--threads single`` (default) limits every BLAS to one thread for the whole run
(threadpoolctl), ``default`` leaves BLAS as the environment and geardyn's own policy
(:mod:`geardyn.analysis._threads`) set it, ``unchanged`` also switches geardyn's policy off
(the behaviour the policy replaces).  ``--busy`` starts one busy-loop process per core
for the run (the machine loaded by "another process").  ``--compare`` runs the table twice
under that load, single-threaded and default, and prints the ratios default / single (the
acceptance asks for <= 1.5); ``--repeat N`` alternates N such pairs and prints each cell's
median ratio and range (one pair's cells spread widely on a loaded machine).  Always read the load average printed at the top: on a shared
machine absolute times move with it; ratios measured side by side move much less.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import multiprocessing
import os
import sys
import time
import tracemalloc

SIZES = (16, 64, 256, 1024, 2500, 4096, 10000)
COLUMNS = ("assemble", "modal12", "campbell20", "direct_frf", "modal_frf", "reduced_frf",
           "default_frf")
FRF_METHODS = (("modal_frf", "modal"), ("reduced_frf", "reduced"), ("default_frf", None))
FRF_POINTS = 2000
FIT_MIN_DOF = 2500


def _busy_loop():  # pragma: no cover - runs in a child process
    while True:
        pass


@contextlib.contextmanager
def busy_machine(n_processes: int):
    """``n_processes`` busy-loop processes for the duration of the block."""
    procs = [multiprocessing.Process(target=_busy_loop, daemon=True) for _ in range(n_processes)]
    for p in procs:
        p.start()
    try:
        yield
    finally:
        for p in procs:
            p.terminate()
            p.join()


@contextlib.contextmanager
def blas_threads(mode: str):
    if mode == "default":
        yield
        return
    if mode == "unchanged":  # geardyn's policy switched off: BLAS keeps all its threads
        from geardyn.analysis import _threads

        previous = _threads.set_blas_policy("unchanged")
        try:
            yield
        finally:
            _threads.set_blas_policy(previous)
        return
    from threadpoolctl import threadpool_limits

    import scipy.linalg  # noqa: F401  (load scipy's BLAS before the limits are set)
    import scipy.sparse.linalg  # noqa: F401

    with threadpool_limits(limits=1):
        yield


def _best(fn, repeat: int) -> float | str:
    """Best wall time [s] of ``repeat`` calls, or the first line of geardyn's refusal."""
    from geardyn.errors import GeardynError

    times = []
    for _ in range(repeat):
        try:
            t0 = time.perf_counter()
            fn()
        except GeardynError as exc:
            return f"refused: {str(exc).splitlines()[0][:70]}"
        times.append(time.perf_counter() - t0)
    return min(times)


def _timed(fn, repeat: int):
    """(best wall time [s] or refusal text as :func:`_best`, the last call's result or None)."""
    out = []
    t = _best(lambda: out.append(fn()), repeat)
    return t, (out[-1] if out else None)


def _deviation(H, H_ref, peak=None) -> float:
    """max |H - H_ref| / max |H_ref| (finite entries): the FRF error relative to its peak.

    ``peak``: the peak from the method's full 2000-point result when H_ref was solved at
    every k-th frequency only; that subset misses the lightly damped resonance peaks
    (half-power width ~0.3 Hz), and dividing by its own maximum inflated the paper's model's
    modal deviation from 4e-8 to 1.9e-6 with --frf-points 100."""
    import numpy as np

    ok = np.isfinite(H_ref) & np.isfinite(H)
    scale = np.abs(H_ref)[ok].max() if peak is None else peak
    return float(np.abs(H - H_ref)[ok].max() / scale)


def _peak_rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux


def _repeats(n_dof: int) -> int:
    return 5 if n_dof < 2000 else (2 if n_dof < 20000 else 1)


def measure(n_elements: int, frf_points: int) -> dict:
    """Times [s] of the table's columns for one size, and the assembly's peak memory [MB]."""
    import numpy as np

    import geardyn

    system = geardyn.examples.saxena2017(n_elements=n_elements)
    model = geardyn.assemble(system)  # warm-up (imports, caches)
    rep = _repeats(model.n_dof)
    row = {"n_elements": n_elements, "n_dof": model.n_dof}
    row["assemble"] = _best(lambda: geardyn.assemble(system), rep)
    tracemalloc.start()
    geardyn.assemble(system)
    row["assemble_peak_mb"] = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    _best(lambda: geardyn.modal(model, 12), 1)
    row["modal12"] = _best(lambda: geardyn.modal(model, 12), rep)
    speeds = np.linspace(0.0, 12000.0, 20)
    row["campbell20"] = _best(lambda: geardyn.campbell(model, speeds, n_modes=12), 1)
    node_in, node_out = round(5 * n_elements / 16), round(4 * n_elements / 16)
    inputs, outputs = ("driving", node_in, "y"), ("driving", node_out, "y")
    freqs = np.linspace(1.0, 8000.0, FRF_POINTS)
    sub = freqs[:: max(1, FRF_POINTS // frf_points)]
    t, direct = _timed(lambda: geardyn.frf(model, sub, inputs, outputs, method="direct"), 1)
    row["direct_frf"] = t * FRF_POINTS / sub.size if isinstance(t, float) else t
    row["direct_frf_scaled"] = sub.size < FRF_POINTS
    step = max(1, FRF_POINTS // frf_points)
    for column, method in FRF_METHODS:
        kw = {} if method is None else {"method": method}
        row[column], res = _timed(lambda: geardyn.frf(model, freqs, inputs, outputs, **kw), rep)
        name = column.removesuffix("_frf")
        row[f"{name}_method"] = _method_text(res)
        row[f"{name}_estimate"] = None if res is None else res.error_estimate
        if direct is not None and res is not None:
            H = np.asarray(res.H)
            row[f"{name}_vs_direct"] = _deviation(H[::step], np.asarray(direct.H),
                                                  np.abs(H[np.isfinite(H)]).max())
    row["peak_rss_mb"] = _peak_rss_mb()
    return row


def _method_text(res) -> str:
    if res is None:
        return "refused"
    if res.method == "reduced":
        return (f"reduced {len(res.expansion_frequencies_hz)} points, basis "
                f"{res.basis_size}")
    if res.method != "modal":
        return res.method
    return f"modal {res.n_modes} modes" + (" + residual" if res.residual else "")


def measure_train(n_shafts: int) -> dict:
    """Default against direct FRF of a gear train of ``n_shafts`` shafts in series."""
    import numpy as np

    import geardyn

    model = geardyn.assemble(geardyn.examples.gear_train(n_shafts=n_shafts))
    inputs, outputs = ("shaft 0", 5, "y"), (f"shaft {n_shafts - 1}", 4, "y")
    freqs = np.linspace(1.0, 8000.0, FRF_POINTS)
    geardyn.frf(model, freqs[:5], inputs, outputs)  # warm-up
    default_t, default = _timed(lambda: geardyn.frf(model, freqs, inputs, outputs), 3)
    direct_t, direct = _timed(lambda: geardyn.frf(model, freqs, inputs, outputs,
                                                  method="direct"), 3)
    reduced_t, reduced = _timed(lambda: geardyn.frf(model, freqs, inputs, outputs,
                                                    method="reduced"), 3)
    return {"n_shafts": n_shafts, "n_dof": model.n_dof, "default_frf": default_t,
            "direct_frf": direct_t, "default_method": _method_text(default),
            "default_vs_direct": _deviation(np.asarray(default.H), np.asarray(direct.H)),
            "reduced_frf": reduced_t, "reduced_method": _method_text(reduced),
            "reduced_estimate": None if reduced is None else reduced.error_estimate,
            "reduced_vs_direct": None if reduced is None else
            _deviation(np.asarray(reduced.H), np.asarray(direct.H))}


def fit_exponent(rows, column: str, min_dof: int = 0) -> float | None:
    """Slope of log(time) against log(DOF) by least squares (None with < 2 sizes)."""
    pts = [(math.log(r["n_dof"]), math.log(r[column])) for r in rows
           if r["n_dof"] >= min_dof and isinstance(r.get(column), float)]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx


def _fmt(seconds) -> str:
    if isinstance(seconds, str):
        return seconds
    return f"{1e3 * seconds:.1f} ms" if seconds < 1.0 else f"{seconds:.2f} s"


def print_table(rows, title: str):
    print(f"\n{title}")
    print("| elements per shaft | DOF | assemble (peak) | modal 12 | Campbell 20 speeds "
          "| direct FRF 2000 pts | modal FRF | reduced FRF | default FRF |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        mark = "~" if r["direct_frf_scaled"] else ""
        print(f"| {r['n_elements']} | {r['n_dof']} | {_fmt(r['assemble'])} "
              f"({r['assemble_peak_mb']:.0f} MB) | {_fmt(r['modal12'])} "
              f"| {_fmt(r['campbell20'])} | {mark}{_fmt(r['direct_frf'])} "
              f"| {_fmt(r['modal_frf'])} | {_fmt(r['reduced_frf'])} "
              f"| {_fmt(r['default_frf'])} |")
    for r in rows:
        parts = []
        for name in ("default", "modal", "reduced"):
            dev, est = r.get(f"{name}_vs_direct"), r.get(f"{name}_estimate")
            parts.append(f"{name} ({r.get(f'{name}_method', '?')}): deviation from direct "
                         f"{'n/a' if dev is None else f'{dev:.1e}'}, estimate "
                         f"{'n/a' if est is None else f'{est:.1e}'}")
        print(f"  {r['n_elements']} elements: " + "; ".join(parts)
              + f"; peak RSS so far {r.get('peak_rss_mb', float('nan')):.0f} MB")
    for label, lo in (("all sizes", 0), (f">= {FIT_MIN_DOF} DOF", FIT_MIN_DOF)):
        fits = {c: fit_exponent(rows, c, lo) for c in COLUMNS}
        text = ", ".join(f"{c} {p:.2f}" for c, p in fits.items() if p is not None)
        print(f"exponents p (time ~ DOF^p), {label}: {text or 'need >= 2 sizes'}")


def run(sizes, threads: str, frf_points: int, progress: bool = True) -> list[dict]:
    rows = []
    with blas_threads(threads):
        for n in sizes:
            rows.append(measure(n, frf_points))
            if progress:
                print(f"  done {n} elements ({rows[-1]['n_dof']} DOF)", file=sys.stderr,
                      flush=True)
    return rows


def print_ratios(singles, defaults):
    """Per size and column, the ratio default / single of each alternated pair of runs: the
    median, and the range when there are several pairs (one-shot cells on a loaded machine
    spread widely: assembly, which uses no BLAS, came out 0.5 to 2.9)."""
    print(f"\nratio default-threaded / single-threaded, both under the same load "
          f"({len(singles)} alternated pair(s) of runs; median [min..max]):")
    for i, first in enumerate(singles[0]):
        parts = []
        for c in COLUMNS:
            ratios = sorted(d[i][c] / s[i][c] for s, d in zip(singles, defaults)
                            if isinstance(s[i][c], float) and isinstance(d[i][c], float))
            if ratios:
                median = ratios[len(ratios) // 2] if len(ratios) % 2 else \
                    0.5 * (ratios[len(ratios) // 2 - 1] + ratios[len(ratios) // 2])
                spread = f" [{ratios[0]:.2f}..{ratios[-1]:.2f}]" if len(ratios) > 1 else ""
                parts.append(f"{c} {median:.2f}{spread}")
        print(f"  {first['n_elements']} elements: {', '.join(parts)}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-elements", type=int, default=SIZES[-1],
                        help="largest elements per shaft to run (default 10000)")
    parser.add_argument("--sizes", type=int, nargs="+", help="explicit elements per shaft")
    parser.add_argument("--threads", choices=("single", "default", "unchanged"),
                        default="single")
    parser.add_argument("--busy", action="store_true",
                        help="load every core with a busy-loop process during the run")
    parser.add_argument("--compare", action="store_true",
                        help="under load: single- vs default-threaded, and their ratios")
    parser.add_argument("--repeat", type=int, default=1, metavar="N",
                        help="with --compare: N alternated pairs of runs (median ratios)")
    parser.add_argument("--frf-points", type=int, default=FRF_POINTS,
                        help="direct-FRF points actually solved (scaled to 2000)")
    parser.add_argument("--train", type=int, metavar="N_SHAFTS",
                        help="also time default vs direct FRF of an N-shaft gear train")
    parser.add_argument("--json", help="write the rows to this file")
    args = parser.parse_args(argv)
    sizes = args.sizes or [n for n in SIZES if n <= args.max_elements]
    bad = [n for n in sizes if n < 2 or n % 2]
    if bad or not sizes:
        parser.error(f"sizes {bad or sizes}: elements per shaft must be even numbers >= 2")
    if not 1 <= args.frf_points <= FRF_POINTS:
        parser.error(f"--frf-points {args.frf_points}: must be 1..{FRF_POINTS}")
    print(f"load average {os.getloadavg()}, {os.cpu_count()} cores, python {sys.version.split()[0]}")
    out = {}
    if args.compare:
        if args.repeat < 1:
            parser.error(f"--repeat {args.repeat}: must be >= 1")
        singles, defaults = [], []
        with busy_machine(os.cpu_count() or 1):
            for _ in range(args.repeat):  # alternated, so that drifts of the load hit both
                singles.append(run(sizes, "single", args.frf_points))
                defaults.append(run(sizes, "default", args.frf_points))
        out["single"], out["default"] = singles, defaults
        print_table(singles[0], "single-threaded BLAS, machine loaded by busy loops (run 1)")
        print_table(defaults[0], "default BLAS threads, machine loaded by busy loops (run 1)")
        print_ratios(singles, defaults)
    else:
        ctx = busy_machine(os.cpu_count() or 1) if args.busy else contextlib.nullcontext()
        with ctx:
            out[args.threads] = run(sizes, args.threads, args.frf_points)
        print_table(out[args.threads], f"{args.threads}-threaded BLAS"
                    + (", machine loaded by busy loops" if args.busy else ""))
    if args.train:
        if args.train < 1:
            parser.error(f"--train {args.train}: the number of shafts must be >= 1")
        with blas_threads(args.threads):
            t = out["train"] = measure_train(args.train)
        print(f"\n{t['n_shafts']}-shaft gear train ({t['n_dof']} DOF), 2000 points: default FRF "
              f"({t['default_method']}) {_fmt(t['default_frf'])}, direct {_fmt(t['direct_frf'])}"
              f" (default / direct {t['default_frf'] / t['direct_frf']:.2f}); deviation "
              f"{t['default_vs_direct']:.1e}")
        if isinstance(t["reduced_frf"], float):
            print(f"  reduced ({t['reduced_method']}) {_fmt(t['reduced_frf'])} (reduced / "
                  f"direct {t['reduced_frf'] / t['direct_frf']:.2f}), deviation "
                  f"{t['reduced_vs_direct']:.1e}, estimate {t['reduced_estimate']:.1e}")
    print(f"load average after: {os.getloadavg()}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
