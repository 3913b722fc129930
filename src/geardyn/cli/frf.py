"""``geardyn frf MODEL --input ... --output ...``: receptance FRFs, summarised by their
peaks, as CSV or a plot."""

from __future__ import annotations

import math

import click

from geardyn.cli._common import (
    MAX_FREQUENCY_HZ,
    MAX_POINTS,
    STDOUT,
    _check_uff,
    _check_outputs,
    _echo_written,
    _json,
    _load,
    _parse_dof,
    _save_figure,
    _write_csv,
    _write_outputs,
    kind_option,
    output_options,
    set_option,
    speed_option,
    text_output,
)
from geardyn.cli._errors import InputError

KINDS = ("receptance", "mobility", "accelerance")


def _peaks(f, mag, count=5):
    """Frequencies and magnitudes of the largest local maxima of |H| (by frequency)."""
    import numpy as np

    if mag.size < 3:
        return []
    inner = np.flatnonzero((mag[1:-1] > mag[:-2]) & (mag[1:-1] >= mag[2:])) + 1
    top = sorted(inner, key=lambda i: mag[i], reverse=True)[:count]
    return [(float(f[i]), float(mag[i])) for i in sorted(top)]


@click.command()
@click.argument("model")
@click.option("--input", "inputs", multiple=True, required=True, metavar="SHAFT:NODE:DOF",
              help="Excited DOF, e.g. driving:4:y (repeatable). DOFs: x y z rx ry rz.")
@click.option("--output", "outputs", multiple=True, required=True, metavar="SHAFT:NODE:DOF",
              help="Response DOF, e.g. driving:5:y (repeatable).")
@click.option("--fmin", type=float, default=0.0, show_default=True, help="Lowest frequency [Hz].")
@click.option("--fmax", type=float, default=8000.0, show_default=True,
              help="Highest frequency [Hz].")
@click.option("--points", type=click.IntRange(2, MAX_POINTS), default=2000, show_default=True,
              help=f"Number of frequencies, evenly spaced (2..{MAX_POINTS:_}).")
@click.option("--method", type=click.Choice(["auto", "modal", "reduced", "direct"]),
              default="auto", show_default=True,
              help="Modal superposition, a reduced (Krylov) model, a direct solve per "
                   "frequency, or auto: the cheapest of them that is accurate to 1e-6 "
                   "(geardyn.frf's method).")
@kind_option(KINDS, "receptance", "Displacement (receptance, m/N), velocity (mobility, "
                                  "m/(N s)) or acceleration (accelerance, m/(N s^2)) per force.")
@speed_option
@output_options(csv="Write frequency_hz, then per output/input pair the real and imaginary "
                    "part, magnitude and phase [deg] of H, named after FrfResult.to_dict's "
                    "H[OUT<-IN] key: H[OUT<-IN].real, .imag, .magnitude, .phase_deg (units "
                    "m/N, rad/N ... by the DOFs); --columns polar: abs:OUT/IN and "
                    "phase_deg:OUT/IN only.",
                plot="Plot |H| to an image",
                json="Print FrfResult.to_dict() with the model: {model, kind, method, "
                     "speed_rpm, frequency_hz, H[OUT<-IN]: [[real, imag], ...], "
                     "units[OUT<-IN]}.")
@click.option("--columns", type=click.Choice(["full", "polar"]), default="full",
              show_default=True,
              help="CSV columns per pair: full (real, imag, magnitude, phase_deg) or "
                   "polar (abs, phase_deg: the layout before geardyn 0.2).")
@click.option("--uff", "uff_path", metavar="FILE",
              help="Write the FRFs as a Universal File: one dataset 58 per output/input pair "
                   "(node id 1000*(shaft index+1)+node, directions x..rz = 1..6) and the node "
                   "geometry; needs pyuff. UFF cannot hold the infinite 0 Hz values of a "
                   "rigid-body mode: then use --fmin > 0.")
@set_option
def frf(model, inputs, outputs, fmin, fmax, points, method, kind, speed_rpm, csv_path,
        plot_path, as_json, quiet, columns, uff_path, sets):
    """FRFs of MODEL between --input and --output DOFs (a summary of the peaks)."""
    import numpy as np

    import geardyn
    from geardyn.assembly import assemble

    show_text = text_output(as_json, csv_path)
    ins = [_parse_dof(t, "--input") for t in inputs]
    outs = [_parse_dof(t, "--output") for t in outputs]
    _check_band(fmin, fmax)
    csv_file, plot_file = _check_outputs(csv_path, plot_path, uff_path, model=model)
    uff_file = _check_uff(uff_path)
    mf = _load(model, sets)
    assembled = assemble(mf.system)
    _check_dofs(assembled, (("--input", inputs, ins), ("--output", outputs, outs)))
    f = np.linspace(fmin, fmax, points)
    res = geardyn.frf(assembled, f, ins, outs, method=method, kind=kind,
                      speed_rpm=speed_rpm or 0.0)
    pairs = _Pairs(res, ins, outs)
    if as_json:
        click.echo(_json({"model": mf.system.name, "source": mf.source} | res.to_dict()))
    elif show_text:
        _print_peaks(mf, res, f, pairs, res.method)

    def draw():
        from geardyn.plotting.frf import plot_frf

        fig, ax, _ = plot_frf(f, res.H, labels=[f"{o} / {i}" for o, i in pairs.names],
                              unit=pairs.units[0] if len(set(pairs.units)) == 1 else "")
        ax.set_title(f"{mf.system.name}: {kind}")
        return fig

    from geardyn.io import StagedFiles

    def write_csv(staged, path):
        _frf_csv(staged, path, f, pairs, columns)

    if csv_file == STDOUT:
        _write_outputs(STDOUT, write_csv, None, None, echo=False)
    # as _write_outputs, with the UFF file staged too: a failure in any leaves none
    with StagedFiles() as staged:
        if csv_file is not None and csv_file != STDOUT:
            write_csv(staged, csv_file)
        if plot_file is not None:
            _save_figure(staged, draw(), plot_file)
        if uff_file is not None:
            from geardyn.io.uff import write_frf_uff

            write_frf_uff(res, uff_file, system=mf.system, staged=staged)
    if show_text:
        _echo_written(csv_file, plot_file, uff_file)


def _check_band(fmin, fmax):
    if not (math.isfinite(fmin) and math.isfinite(fmax) and 0 <= fmin < fmax):
        raise InputError(f"--fmin {fmin:g} --fmax {fmax:g}: need 0 <= fmin < fmax")
    if fmax > MAX_FREQUENCY_HZ:  # (2 pi f)^2 M would overflow to inf: rows of NaN
        raise InputError(f"--fmax {fmax:g}: must be <= {MAX_FREQUENCY_HZ:g} Hz "
                         "(geardyn.limits.MAX_FREQUENCY_HZ)")


class _Pairs:
    """The output/input pairs of an FRF: names OUT, IN (SHAFT:NODE:DOF), units, columns."""

    def __init__(self, res, ins, outs):
        self.names = [(":".join(map(str, o)), ":".join(map(str, i))) for o in outs for i in ins]
        self.keys = ["/".join(map(str, o)) + "<-" + "/".join(map(str, i))
                     for o in outs for i in ins]
        self.units = [res.units[a][b] for a in range(len(outs)) for b in range(len(ins))] \
            if getattr(res, "units", None) else ["m/N"] * len(self.names)
        self.columns = [res.H[:, a, b] for a in range(len(outs)) for b in range(len(ins))]


def _print_peaks(mf, res, f, pairs, method):
    import numpy as np

    click.echo(f"model {mf.system.name} ({mf.source}): {getattr(res, 'kind', 'receptance')} "
               f"FRF, {f.size} frequencies {f[0]:g}..{f[-1]:g} Hz, method {method}"
               + (f", speed {res.speed_rpm:g} rpm" if res.speed_rpm else ""))
    for (o, i), unit, h in zip(pairs.names, pairs.units, pairs.columns):
        peaks = _peaks(f, np.abs(h))
        text = ", ".join(f"{fp:.1f} Hz ({m:.3e})" for fp, m in peaks) or "none"
        click.echo(f"H {o} / {i} [{unit}]: peaks at {text}")


def _frf_csv(staged, path, f, pairs, columns):
    """polar: abs:OUT/IN, phase_deg:OUT/IN; full: H[OUT<-IN].real/.imag/.magnitude/.phase_deg
    (the key of FrfResult.to_dict)."""
    import numpy as np

    header, cols = ["frequency_hz"], [f]
    for (o, i), key, h in zip(pairs.names, pairs.keys, pairs.columns):
        phase = np.degrees(np.angle(h))
        if columns == "full":
            header += [f"H[{key}].{part}" for part in ("real", "imag", "magnitude", "phase_deg")]
            cols += [h.real, h.imag, np.abs(h), phase]
        else:
            header += [f"abs:{o}/{i}", f"phase_deg:{o}/{i}"]
            cols += [np.abs(h), phase]
    _write_csv(staged, path, header, cols)


def _check_dofs(assembled, groups):
    """Each (option, texts, dofs) of ``groups``: every DOF is one of the assembled model's."""
    for option, texts, dofs in groups:
        for text, dof in zip(texts, dofs):
            try:
                assembled.dof_map.index(*dof)
            except ValueError as e:
                raise InputError(f"{option} {text}: {e}") from None
