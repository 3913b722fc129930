"""Campbell benchmark: a 1500-speed sweep of a three-shaft gear train, its time and the cost
per speed.

    python benchmarks/bench_campbell.py [--model two-stage-reducer|gear-train-3]
                                        [--speeds 1500] [--modes 12] [--max-rpm 3000]
                                        [--compare 60] [--json FILE]

Models: ``two-stage-reducer`` (the packaged 23/61 x 25/73 reducer: motor, input,
intermediate and output shafts, tabulated bearings; the default) and ``gear-train-3``
(:func:`geardyn.examples.gear_train` with ``n_shafts=3``: three shafts in series, 255 DOF).

Target (2-core machine): 1500 speeds in <= 30 s.  Printed: a cold sweep of ``--cold`` speeds
(every speed by ARPACK from scratch, the floor), then the 1500 speeds serially (each speed
warm-started from the previous one's modes, :mod:`geardyn.analysis._eigen_warm`) and on
``--workers`` processes (default auto), each with its ratio to the cold cost per speed.  ``--compare N`` also times N speeds with
geardyn's BLAS policy off (``unchanged``: BLAS threads as the environment gives them), the
setting under which the 1500-speed sweep of the issue took 7.5 minutes; the sweep runs its
eigen-solves and its mode tracking with single-threaded BLAS (``geardyn.analysis._threads``).
The machine's load average is printed with the figures: the machine is shared, and every
figure scales with it.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

TARGET_S = 30.0


def _system(name: str):
    import geardyn

    if name == "two-stage-reducer":
        return geardyn.examples.two_stage_reducer()
    if name == "gear-train-3":
        return geardyn.examples.gear_train(n_shafts=3)
    raise SystemExit(f"--model {name!r}: use two-stage-reducer or gear-train-3")


def _sweep(system, n_speeds: int, n_modes: int, max_rpm: float, progress: bool,
           workers=1, warm: bool = True) -> dict:
    """One timed sweep; ``warm=False`` solves every speed cold (ARPACK from scratch, the
    path before the warm start: the floor this run is compared with)."""
    from geardyn.analysis import _eigen_warm
    from geardyn.analysis.campbell import campbell

    speeds = np.linspace(0.0, max_rpm, n_speeds)
    cold_every = _eigen_warm._COLD_EVERY
    _eigen_warm._COLD_EVERY = cold_every if warm else 0  # 0: no case is refined warm
    try:
        t0 = time.perf_counter()
        res = campbell(system, speeds, n_modes, progress=progress, workers=workers)
        elapsed = time.perf_counter() - t0
    finally:
        _eigen_warm._COLD_EVERY = cold_every
    return {"speeds": n_speeds, "seconds": elapsed, "ms_per_speed": 1e3 * elapsed / n_speeds,
            "method": res.method, "min_tracking_mac": float(res.tracking_mac.min()),
            "workers": workers, "warm": warm, "eigenvalues": res.eigenvalues}


def _workers(text: str, n_speeds: int, n_dof: int):
    from geardyn.analysis._campbell_sweep import worker_count

    return worker_count(text if text == "auto" else int(text), n_speeds, n_dof)


def _compare(system, n_speeds: int, n_modes: int, max_rpm: float) -> dict:
    """The same sweep (n_speeds) with the BLAS policy off, then on again."""
    from geardyn.analysis._threads import set_blas_policy

    previous = set_blas_policy("unchanged")
    try:
        off = _sweep(system, n_speeds, n_modes, max_rpm, progress=False)
    finally:
        set_blas_policy(previous)
    on = _sweep(system, n_speeds, n_modes, max_rpm, progress=False)
    return {"policy_unchanged": off, "policy_single": on,
            "speed_up": off["seconds"] / on["seconds"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="two-stage-reducer")
    parser.add_argument("--speeds", type=int, default=1500)
    parser.add_argument("--modes", type=int, default=12)
    parser.add_argument("--max-rpm", type=float, default=3000.0)
    parser.add_argument("--compare", type=int, default=0, metavar="N",
                        help="also time N speeds with the BLAS policy off and on")
    parser.add_argument("--cold", type=int, default=150, metavar="N",
                        help="speeds of the cold comparison sweep (default 150)")
    parser.add_argument("--workers", default="auto",
                        help="worker processes of the second sweep (default auto)")
    parser.add_argument("--json", default=None, metavar="FILE")
    args = parser.parse_args(argv)

    from geardyn.assembly import assemble

    system = _system(args.model)
    n_dof = assemble(system).n_dof
    load = os.getloadavg()
    print(f"model {args.model}: {n_dof} DOF, {args.modes} branches, {args.speeds} speeds "
          f"0..{args.max_rpm:g} rpm; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
          f"on {os.cpu_count()} cores")
    out = {"model": args.model, "n_dof": n_dof, "n_modes": args.modes,
           "load_average": list(load), "cores": os.cpu_count()}
    if args.compare:
        out["compare"] = cmp = _compare(system, args.compare, args.modes, args.max_rpm)
        print(f"{args.compare} speeds: BLAS policy unchanged "
              f"{cmp['policy_unchanged']['ms_per_speed']:.1f} ms/speed, single-threaded "
              f"{cmp['policy_single']['ms_per_speed']:.1f} ms/speed "
              f"(x{cmp['speed_up']:.1f})")
    cold = _sweep(system, args.cold, args.modes, args.max_rpm, progress=False, warm=False)
    print(f"cold (every speed by ARPACK from scratch): {args.cold} speeds, "
          f"{cold['ms_per_speed']:.1f} ms per speed")
    runs = [("serial", 1), (f"workers={args.workers}", _workers(args.workers, args.speeds, n_dof))]
    for label, workers in runs if runs[1][1] != 1 else runs[:1]:
        run = _sweep(system, args.speeds, args.modes, args.max_rpm,
                     progress=sys.stderr.isatty(), workers=workers)
        verdict = "meets" if run["seconds"] <= TARGET_S else "misses"
        print(f"campbell {label}: {run['speeds']} speeds in {run['seconds']:.1f} s, "
              f"{run['ms_per_speed']:.1f} ms per speed (x{cold['ms_per_speed'] / run['ms_per_speed']:.2f}"
              f" vs cold; {run['method']} solves; lowest tracking MAC "
              f"{run['min_tracking_mac']:.3f}); {verdict} the {TARGET_S:g} s target")
        out[label] = {k: v for k, v in run.items() if k != "eigenvalues"}
        out[label]["speed_up_vs_cold"] = cold["ms_per_speed"] / run["ms_per_speed"]
    out["cold"] = {k: v for k, v in cold.items() if k != "eigenvalues"}
    out["load_average_after"] = list(os.getloadavg())
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
