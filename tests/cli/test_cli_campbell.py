"""geardyn campbell: the table, critical speeds, --json, --csv, --plot, and bad input (exit 2,
one line, no partial output)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from click.testing import CliRunner

from geardyn.analysis.campbell import campbell
from geardyn.cli import main
from geardyn.examples import saxena2017

SPEEDS = "0:60000:7"  # 10000 rpm steps: the 1x crossings of the paper model (34-41 krpm) inside


def run(*args):
    try:
        runner = CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart by itself
        runner = CliRunner()
    return runner.invoke(main, [str(a) for a in args])


def one_error_line(result) -> str:
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("geardyn: error: ") and "Traceback" not in result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def api():
    """The same sweep through the API: what every CLI output is compared with."""
    return campbell(saxena2017(), np.linspace(0, 60000, 7), 4)


def test_campbell_prints_branches_and_critical_speeds(api):
    """Header with the speed ratios (driven -1: same base radii, counter-rotating), one row per
    branch with the first/last-speed frequency of the API result, then the 1x crossings."""
    result = run("campbell", "saxena2017", "--speeds", SPEEDS, "--modes", "4")
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert "4 modes at 7 speeds 0..60000 rpm of shaft 'driving'" in lines[0]
    assert "driving 1, driven -1" in lines[1]
    rows = lines[4:8]
    assert [float(r.split()[1]) for r in rows] == pytest.approx(api.frequencies_hz[0], abs=0.006)
    assert [float(r.split()[2]) for r in rows] == pytest.approx(api.frequencies_hz[-1], abs=0.006)
    crit = api.critical_speeds()
    assert len(crit) == 4  # every one of the 4 branches (573-678 Hz) crosses 1x below 60000 rpm
    text = result.stdout[result.stdout.index("harmonic"):]
    for c in crit:
        assert f"{c.speed_rpm:.1f}" in text


def test_campbell_json_matches_the_api(api):
    """--json: speeds, per-branch frequency lists, whirl labels and critical speeds equal the
    API's (and the 2x line of --harmonic 2 adds its crossings)."""
    result = run("campbell", "saxena2017", "--speeds", SPEEDS, "--modes", "4", "--json",
                 "--harmonic", "1", "--harmonic", "2")
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["speeds_rpm"] == api.speeds_rpm.tolist()
    assert data["shaft_speed_ratios"] == {"driving": 1.0, "driven": -1.0}
    assert data["modes"][2]["frequency_hz"] == pytest.approx(api.frequencies_hz[:, 2].tolist(),
                                                             rel=1e-9)
    assert data["modes"][1]["whirl"] == api.whirl[:, 1].tolist()
    speeds = sorted(c["speed_rpm"] for c in data["critical_speeds"] if c["harmonic"] == 1.0)
    assert speeds == pytest.approx([c.speed_rpm for c in api.critical_speeds()], rel=1e-9)
    assert any(c["harmonic"] == 2.0 for c in data["critical_speeds"])


def test_campbell_writes_csv_and_plot(tmp_path, api):
    """--csv: one row per speed and branch (7 x 4 = 28) with the API's frequencies and
    whirl; --plot: a PNG (its magic number)."""
    csv_path, png = tmp_path / "c.csv", tmp_path / "c.png"
    result = run("campbell", "saxena2017", "--speeds", SPEEDS, "--modes", "4",
                 "--csv", csv_path, "--plot", png)
    assert result.exit_code == 0, result.stderr
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 28
    assert list(rows[0]) == ["speed_rpm", "mode", "frequency_hz", "damping_ratio", "whirl",
                             "whirl_index"]
    last = [r for r in rows if float(r["speed_rpm"]) == 60000.0]
    assert [float(r["frequency_hz"]) for r in last] == pytest.approx(api.frequencies_hz[-1])
    assert [r["whirl"] for r in last] == api.whirl[-1].tolist()
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in result.stdout


def test_reference_shaft_option():
    """--reference driven: ratios seen from the driven shaft (driving -1)."""
    result = run("campbell", "saxena2017", "--speeds", "0:1000:2", "--modes", "2", "--json",
                 "--reference", "driven")
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["reference_shaft"] == "driven"
    assert data["shaft_speed_ratios"] == {"driving": -1.0, "driven": 1.0}


@pytest.mark.parametrize("speeds, message", [
    ("0:10000", "expected START:STOP:COUNT"),
    ("a:b:c", "expected START:STOP:COUNT"),
    ("-100:1000:3", "need 0 <= START < STOP"),
    ("nan:1000:3", "need 0 <= START < STOP"),
    ("1000:0:3", "need 0 <= START < STOP"),
    ("0:1000:1", "COUNT must be >= 2"),
    ("0:1000:2.5", "expected START:STOP:COUNT"),
])
def test_bad_speeds_exit_2_with_one_line(speeds, message):
    """Malformed, negative, NaN, reversed or empty ranges: exit 2, one line naming --speeds."""
    line = one_error_line(run("campbell", "saxena2017", "--speeds", speeds))
    assert "--speeds" in line and message in line


def test_bad_reference_harmonic_and_output_exit_2(tmp_path):
    """Unknown --reference shaft (the analysis' AnalysisError through the error boundary),
    --harmonic 0, a --plot of unknown format: exit 2, one line, no file written."""
    line = one_error_line(run("campbell", "saxena2017", "--speeds", "0:1000:2",
                              "--reference", "idler"))
    assert "reference_shaft='idler': unknown shaft" in line
    line = one_error_line(run("campbell", "saxena2017", "--speeds", "0:1000:2",
                              "--harmonic", "0"))
    assert "--harmonic" in line
    line = one_error_line(run("campbell", "saxena2017", "--speeds", "0:1000:2",
                              "--csv", tmp_path / "c.csv", "--plot", tmp_path / "c.xyz"))
    assert "unknown image format" in line
    assert list(tmp_path.iterdir()) == []
    line = one_error_line(run("campbell", "no-such-model", "--speeds", "0:1000:2"))
    assert "no-such-model" in line


@pytest.mark.parametrize("value", ["0", "-2", "two", "1.5"])
def test_workers_must_be_a_positive_integer_or_auto(value):
    line = one_error_line(run("campbell", "saxena2017", "--speeds", SPEEDS, "--workers", value))
    assert f"--workers {value}" in line


def test_workers_give_the_serial_answer():
    """Two worker processes (two blocks of speeds) print the same JSON as one process (the
    numbers to 1e-9: each block's first speed is solved cold there, warm here)."""
    speeds = "0:60000:60"
    one = json.loads(run("campbell", "saxena2017", "--speeds", speeds, "--workers", "1",
                         "--json").stdout)
    two = json.loads(run("campbell", "saxena2017", "--speeds", speeds, "--workers", "2",
                         "--json").stdout)
    f1 = [m["frequency_hz"] for m in one["modes"]]
    f2 = [m["frequency_hz"] for m in two["modes"]]
    np.testing.assert_allclose(f2, f1, rtol=1e-9)
    c1, c2 = one["critical_speeds"], two["critical_speeds"]
    assert [{k: v for k, v in c.items() if not isinstance(v, float)} for c in c1] == \
        [{k: v for k, v in c.items() if not isinstance(v, float)} for c in c2]
    for key in ("speed_rpm", "frequency_hz"):
        np.testing.assert_allclose([c[key] for c in c2], [c[key] for c in c1], rtol=1e-9)
