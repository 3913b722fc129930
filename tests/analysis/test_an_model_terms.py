"""A numerical failure deep in a solver is explained in terms of the model (issue 11, item 4):
the issue's 30 m shaft diameter (meant as mm), built in Python where it is legal, failed with
"N^T C N singular ... use frf(..., method='direct')" and nothing about the shaft; the message
now names the field, its value and the likely unit slip (geardyn.limits.PLAUSIBLE)."""

from __future__ import annotations

import dataclasses
import warnings

import pytest

import geardyn
from geardyn.analysis._accuracy import implausible_values
from geardyn.analysis.errors import AnalysisError


def _with_diameter(system, diameter):
    shaft = system.shafts[0]
    section = dataclasses.replace(shaft.sections[0], outer_diameter=diameter)
    return system.replace(shafts=(dataclasses.replace(shaft, sections=(section,)),)
                          + system.shafts[1:])


def test_realistic_model_has_no_implausible_values():
    assert implausible_values(geardyn.examples.saxena2017()) == []


def test_solver_failure_names_the_implausible_field():
    system = _with_diameter(geardyn.examples.saxena2017(), 30.0)
    assert implausible_values(system)[0].startswith("shafts.0.sections.0.outer_diameter = 30:")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the rigid-body search's convergence warning
        with pytest.raises(AnalysisError) as info:
            geardyn.modal(system, 4)
    message = str(info.value)
    assert "shafts.0.sections.0.outer_diameter = 30" in message
    assert "shaft diameter of 30 m" in message and "unit slip" in message


def _driving_cut_into(n):
    """The paper's model with only the driving shaft's section cut into ``n`` elements (what
    ``--set shafts.0.sections.0.n_elements=N`` does: its gear and bearing stay at nodes 8, 16)."""
    system = geardyn.examples.saxena2017()
    shaft = system.shafts[0]
    section = dataclasses.replace(shaft.sections[0], n_elements=n)
    return system.replace(shafts=(dataclasses.replace(shaft, sections=(section,)),)
                          + system.shafts[1:])


def test_short_elements_are_named_with_their_ratio_and_the_fix():
    """Issue 8: 1600 elements of 0.157 mm on the 36.6 mm driving shaft are refused (estimated
    eigenvalue error ~5e-5 > 1e-6, a measured figure, not asserted); the refusal now names the
    section, the element length/diameter l/d = 0.25113 / 1600 / 0.036584 = 0.0043 (the
    example's geometry, geardyn.papers.saxena2017.rotor.DRIVING) and the fix: at most
    floor(0.25113 / (0.1 x 0.036584)) = 68 elements."""
    from geardyn.analysis import AccuracyError

    with pytest.raises(AccuracyError) as info:
        geardyn.modal(_driving_cut_into(1600), 12)
    message = str(info.value)
    ratio = 0.25113 / 1600 / 0.036584
    assert f"shafts.0.sections.0.n_elements = 1600 (shaft 'driving')" in message
    assert f"{ratio:.2g} x the 36.6 mm diameter" in message and f"{ratio:.2g}" == "0.0043"
    assert "Timoshenko element" in message and "at most 68 on that section" in message
    assert "no single out-of-scale element" not in message


def test_no_short_element_cause_for_the_papers_mesh_or_the_advised_one():
    """l/d = 0.25113 / 16 / 0.036584 = 0.43 (the paper's mesh) and 0.10 (the advised 68
    elements) are above SHORT_ELEMENT_RATIO: nothing to name, and 68 elements solve."""
    from geardyn.analysis._accuracy import short_elements

    assert short_elements(geardyn.examples.saxena2017()) is None
    assert short_elements(_driving_cut_into(68)) is None
    assert short_elements(_driving_cut_into(1600)) is not None
    assert geardyn.modal(_driving_cut_into(68), 12).eigenvalue_error_bound < 1e-6


def test_cli_refusal_of_short_elements_is_one_line_naming_the_field():
    from click.testing import CliRunner

    from geardyn.cli import main

    out = CliRunner().invoke(main, ["modal", "saxena2017", "-q", "--set",
                                    "shafts.0.sections.0.n_elements=1600"])
    assert out.exit_code == 2
    lines = [line for line in out.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("geardyn: error: modal result refused")
    assert "shafts.0.sections.0.n_elements = 1600" in lines[0] and "fewer elements" in lines[0]
