"""Progress of the long commands (geardyn._progress): a bar with the time left on a terminal,
plain lines on standard error otherwise, nothing with --quiet; Ctrl-C exits 130 and leaves
no output file."""

from __future__ import annotations

import os
import pty
import select
import signal
import subprocess
import sys
import time

import pytest

import geardyn
from geardyn._progress import check_progress, format_duration, reporter
from geardyn.analysis.campbell import campbell

CAMPBELL = ("campbell", "saxena2017", "--speeds", "0:3000:8", "--modes", "3")
NOW = {"GEARDYN_PROGRESS_DELAY": "0", "GEARDYN_PROGRESS_LINES_DELAY": "0",
       "GEARDYN_PROGRESS_INTERVAL": "0"}  # show progress at once (the defaults wait 1-5 s)


def _geardyn(*args) -> list[str]:
    """The command line of the geardyn CLI run by this interpreter."""
    return [sys.executable, "-c", "import sys; from geardyn.cli import main; main()",
            *map(str, args)]


def _run_on_a_terminal(*args) -> tuple[int, str]:
    """Run geardyn with standard error on a pseudo-terminal; (exit status, what it showed)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen(_geardyn(*args), stdout=subprocess.DEVNULL, stderr=slave,
                            env=os.environ | NOW)
    os.close(slave)
    shown = b""
    while True:
        ready, _, _ = select.select([master], [], [], 60)
        if not ready:
            break
        try:
            chunk = os.read(master, 4096)
        except OSError:  # the child closed the terminal (Linux: EIO)
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    return proc.wait(timeout=60), shown.decode(errors="replace")


@pytest.mark.slow
def test_a_terminal_shows_a_bar_with_the_time_left_and_quiet_shows_nothing():
    """On a pseudo-terminal tqdm draws 'campbell: ... 8/8 [elapsed<left, rate]'; --quiet
    leaves the terminal empty (the table goes to stdout, not the terminal here)."""
    code, shown = _run_on_a_terminal(*CAMPBELL)
    assert code == 0, shown
    assert "campbell" in shown and "8/8" in shown, shown
    assert "<" in shown and "speeds/s" in shown, shown  # tqdm's [elapsed<remaining, rate]
    code, shown = _run_on_a_terminal(*CAMPBELL, "--quiet")
    assert code == 0 and shown == "", shown


def test_off_a_terminal_progress_is_plain_lines_with_the_time_left(run, monkeypatch):
    """Standard error not a terminal (click's runner): one line per step here (no delay, no
    interval), with the count, the speed and the time left; the last says done."""
    for name, value in NOW.items():
        monkeypatch.setenv(name, value)
    result = run(*CAMPBELL)
    assert result.exit_code == 0, result.stderr
    lines = [x for x in result.stderr.splitlines() if x.startswith("campbell: ")]
    assert len(lines) == 8
    assert lines[0].startswith("campbell: 1/8 speeds (12%), 0 rpm;") and "left" in lines[0]
    assert lines[-1].startswith("campbell: 8/8 speeds (100%), 3000 rpm; done in")
    quiet = run(*CAMPBELL, "--quiet")
    assert quiet.exit_code == 0 and "campbell: " not in quiet.stderr


def test_a_short_run_shows_no_lines_by_default(run, monkeypatch):
    """With the default delay (5 s off a terminal) a run of a second prints no progress."""
    for name in NOW:
        monkeypatch.delenv(name, raising=False)
    result = run(*CAMPBELL)
    assert result.exit_code == 0 and "campbell: " not in result.stderr


def test_the_python_api_is_silent_by_default_and_shows_lines_with_progress_true(
        capsys, monkeypatch):
    """campbell(...) prints nothing; progress=True prints the lines on stderr; a callable is
    called once per speed; anything else is refused naming the accepted values."""
    for name, value in NOW.items():
        monkeypatch.setenv(name, value)
    system = geardyn.examples.saxena2017()
    campbell(system, [0, 1000, 2000], 2)
    assert capsys.readouterr().err == ""
    campbell(system, [0, 1000, 2000], 2, progress=True)
    assert capsys.readouterr().err.count("campbell: ") == 3
    calls = []
    campbell(system, [0, 1000], 2, progress=lambda *a: calls.append(a))
    assert calls == [(1, 2, "0 rpm"), (2, 2, "1000 rpm")]
    with pytest.raises(geardyn.errors.GeardynError, match="True, False, None or callable"):
        campbell(system, [0, 1000], 2, progress=3)


def test_reporter_helpers():
    """format_duration: s, min s, h min; check_progress accepts bools, None and callables;
    a callable reporter passes the steps through."""
    assert [format_duration(t) for t in (7.2, 108, 7500)] == ["7 s", "1 min 48 s",
                                                             "2 h 05 min"]
    assert check_progress(True) is None and check_progress(None) is None
    assert check_progress(print) is None and "callable" in check_progress("yes")
    seen = []
    with reporter(lambda *a: seen.append(a), "x") as report:
        report(1, 2, "a")
    assert seen == [(1, 2, "a")]


def test_ctrl_c_exits_130_and_leaves_no_partial_file(tmp_path):
    """SIGINT in the middle of a long Campbell sweep (1500 speeds, about a minute, on worker
    processes by default): exit status 130 (128 + SIGINT), one line, and no --csv file or
    temporary file."""
    out = tmp_path / "campbell.csv"
    proc = subprocess.Popen(_geardyn("campbell", "two-stage-reducer", "--speeds", "0:3000:1500",
                                     "--csv", out),
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=os.environ | NOW, text=True)
    first = proc.stderr.readline()  # the first progress line: the sweep is running
    # (per speed in one process, per block of 50 with worker processes: --workers auto)
    assert first.startswith("campbell: ") and "/1500 speeds" in first, first
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, rest = proc.communicate(timeout=60)
    assert proc.returncode == 130, rest
    assert rest.strip().splitlines()[-1] == "geardyn: interrupted"
    assert list(tmp_path.iterdir()) == []
