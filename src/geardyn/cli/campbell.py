"""``geardyn campbell MODEL --speeds START:STOP:COUNT``: the Campbell diagram, its whirl
and the critical speeds, as a table, JSON, CSV or a plot."""

from __future__ import annotations

import math

import click

from geardyn.cli._common import (
    _parse_range,
    MAX_MODES,
    MAX_SPEEDS,
    _check_outputs,
    _fmt,
    _json,
    _load,
    _table,
    _write_csv,
    _write_outputs,
    output_options,
    progress_of,
    set_option,
    text_output,
    zero_round_off,
)
from geardyn.cli._errors import InputError


def _parse_workers(text: str):
    """--workers: "auto" or an integer >= 1."""
    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise InputError(f"--workers {text}: expected an integer >= 1 or auto")
    return value


def _parse_speeds(text: str):
    """START:STOP:COUNT [rpm] -> evenly spaced speeds."""
    return _parse_range(text, "--speeds", "rpm", MAX_SPEEDS,
                        "expected START:STOP:COUNT in rpm, e.g. 0:10000:21")


@click.command()
@click.argument("model")
@click.option("--speeds", "speeds_text", required=True, metavar="START:STOP:COUNT",
              help=f"Speeds of the reference shaft in rpm, evenly spaced, e.g. 0:10000:21 "
                   f"(COUNT 2..{MAX_SPEEDS:_}).")
@click.option("--modes", "n_modes", type=click.IntRange(1, MAX_MODES), default=12,
              show_default=True,
              help=f"Number of tracked branches (the lowest modes at the first speed), "
                   f"1..{MAX_MODES:_}.")
@click.option("--reference", "reference_shaft", metavar="SHAFT", default=None,
              help="Shaft whose speed --speeds gives (default: the first shaft); the others "
                   "turn at the ratios of the gear meshes.")
@click.option("--harmonic", "harmonics", type=float, multiple=True, metavar="H",
              help="Excitation line f = H x reference shaft speed for the critical speeds and "
                   "the plot (repeatable; default 1); H must be an order the model has: k x a "
                   "shaft's speed (k <= 10) or k x a mesh frequency (k <= 5). Every mesh "
                   "frequency (from the gears' teeth) is drawn and checked anyway.")
@click.option("--shaft-order", "shaft_harmonics", type=click.IntRange(1, 10), multiple=True,
              metavar="K", help="Also draw K x the speed of every shaft (repeatable).")
@click.option("--workers", "workers", default="auto", metavar="N|auto", show_default=True,
              callback=lambda ctx, param, value: _parse_workers(value),
              help="Processes that solve the speeds: an integer >= 1, or auto (one per CPU, "
                   "up to 4, when speeds x DOF >= 80 000, e.g. 400 speeds of a 200-DOF model; else "
                   "1). The result is the same.")
@output_options(csv="Write one row per speed and branch: speed_rpm, mode, frequency_hz, "
                    "damping_ratio, whirl, whirl_index (the keys of CampbellResult.to_dict).",
                plot="Plot the Campbell diagram to an image",
                json="Print {model, reference_shaft, shaft_speed_ratios, speeds_rpm, modes: "
                     "[{mode, frequency_hz, damping_ratio, whirl}], critical_speeds}.")
@set_option
def campbell(model, speeds_text, n_modes, reference_shaft, harmonics, shaft_harmonics,
             workers, csv_path, plot_path, as_json, quiet, sets):
    """Campbell diagram of MODEL: damped frequencies [Hz] of the tracked modes against the
    reference shaft speed [rpm], their whirl (forward/backward/none) and the critical
    speeds where a branch crosses H x shaft speed."""
    from geardyn.analysis.campbell import campbell as campbell_sweep

    speeds = _parse_speeds(speeds_text)
    harmonics = harmonics or (1.0,)
    for h in harmonics:
        if not (math.isfinite(h) and h > 0):
            raise InputError(f"--harmonic {h:g}: must be > 0")
    show_text = text_output(as_json, csv_path)
    csv_file, plot_file = _check_outputs(csv_path, plot_path, model=model)
    mf = _load(model, sets)
    orders = _orders(mf.system, reference_shaft, harmonics, shaft_harmonics)
    res = campbell_sweep(mf.system, speeds, n_modes, reference_shaft=reference_shaft,
                         progress=progress_of(quiet), workers=workers)
    lines = list(harmonics) + [o.order for o in orders
                               if not any(math.isclose(o.order, h) for h in harmonics)]
    crit = [c for h in lines for c in res.critical_speeds(h)]
    if as_json:
        click.echo(_json(_campbell_json(mf, res, crit)))
    elif show_text:
        _print_campbell(mf, res, crit, harmonics)

    def draw():
        from geardyn.plotting.campbell import plot_campbell

        fig, ax, _ = plot_campbell(res, harmonics=harmonics, orders=orders)
        ax.set_title(f"{mf.system.name}: Campbell diagram")
        return fig

    _write_outputs(csv_file, lambda staged, path: _campbell_csv(staged, path, res),
                   plot_file, draw, echo=show_text)


def _orders(system, reference_shaft, harmonics, shaft_harmonics):
    """The mesh-frequency lines of every mesh and the --shaft-order lines; refuse a --harmonic
    that no shaft or mesh of the model has (e.g. 61 on a 28-tooth pair)."""
    from geardyn.analysis.orders import (describe_order, excitation_orders, known_orders,
                                         shaft_orders, unknown_teeth)

    if reference_shaft is not None and reference_shaft not in system.shaft_by_name:
        return ()  # the sweep refuses the unknown shaft with its own message
    unknown = unknown_teeth(system)
    for h in harmonics:
        if describe_order(system, h, reference_shaft) is not None:
            continue
        have = ", ".join(f"{o.order:g} ({o.label})" for o in known_orders(
            system, reference_shaft) if o.harmonic == 1)
        if not unknown:
            raise InputError(f"--harmonic {h:g}: no shaft or mesh of the model excites order "
                             f"{h:g} of the reference shaft; its orders are {have} and their "
                             "harmonics (shaft k <= 10, mesh k <= 5)")
        click.echo(f"note: --harmonic {h:g} is not an order of a shaft of the model ({have} "
                   f"and harmonics k <= 10); the tooth counts of mesh(es) {', '.join(unknown)} "
                   "are unknown (give the gears' n_teeth), so it is drawn as given", err=True)
    return (excitation_orders(system, reference_shaft)
            + shaft_orders(system, reference_shaft, shaft_harmonics))


def _campbell_json(mf, res, crit) -> dict:
    modes = [{"mode": j + 1, "frequency_hz": res.frequencies_hz[:, j].tolist(),
              "damping_ratio": zero_round_off(res.damping_ratios[:, j].tolist()),
              "whirl": res.whirl[:, j].tolist(),
              "dominant_motion": str(res.dominant_motion[0, j])}
             for j in range(res.n_modes)]
    return {"model": mf.system.name, "source": mf.source,
            "reference_shaft": res.reference_shaft,
            "shaft_speed_ratios": dict(res.shaft_speed_ratios),
            "speeds_rpm": res.speeds_rpm.tolist(), "modes": modes,
            "critical_speeds": [{"harmonic": c.harmonic, "mode": c.mode + 1,
                                 "whirl": c.whirl, "speed_rpm": c.speed_rpm,
                                 "frequency_hz": c.frequency_hz}
                                for c in crit]}


def _print_campbell(mf, res, crit, harmonics):
    n0, n1 = res.speeds_rpm[0], res.speeds_rpm[-1]
    click.echo(f"model {mf.system.name} ({mf.source}): {res.n_modes} modes at "
               f"{res.n_speeds} speeds {n0:g}..{n1:g} rpm of shaft {res.reference_shaft!r}")
    click.echo("shaft speed ratios: " + ", ".join(
        f"{s} {_fmt(r)}" for s, r in res.shaft_speed_ratios.items())
        + " (negative: turns the other way)")
    rows = [(j + 1, f"{res.frequencies_hz[0, j]:.2f}", f"{res.frequencies_hz[-1, j]:.2f}",
             res.whirl[-1, j], res.dominant_motion[0, j]) for j in range(res.n_modes)]
    click.echo(_table(("mode", f"at {n0:g} rpm [Hz]", f"at {n1:g} rpm [Hz]",
                       f"whirl at {n1:g} rpm", f"motion at {n0:g} rpm"), rows, n_right=3))
    if crit:
        click.echo(_table(("harmonic", "mode", "speed [rpm]", "frequency [Hz]", "whirl"),
                          [(f"{c.harmonic:g}x", c.mode + 1, f"{c.speed_rpm:.1f}",
                            f"{c.frequency_hz:.2f}", c.whirl) for c in crit], n_right=4))
    else:
        click.echo("critical speeds: none in "
                   f"{n0:g}..{n1:g} rpm for harmonic(s) "
                   + ", ".join(f"{h:g}x" for h in harmonics))


def _campbell_csv(staged, path, res):
    """One row per (speed, branch), speeds outermost."""
    zeta = zero_round_off(res.damping_ratios)
    rows = [(rpm, j + 1, res.frequencies_hz[k, j], zeta[k, j], res.whirl[k, j],
             res.whirl_index[k, j])
            for k, rpm in enumerate(res.speeds_rpm) for j in range(res.n_modes)]
    _write_csv(staged, path, ["speed_rpm", "mode", "frequency_hz", "damping_ratio", "whirl",
                              "whirl_index"], zip(*rows))
