"""The knobs of a planning study on the command line: each reaches the analysis (the result moves the way the
physics says, and equals the API with the same setting) and is recorded in the table's provenance."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from cli_helpers import in_process

from hooksim_core import case_study
from hooksim_core.analyses.capability_search import Criterion
from hooksim_core.analyses.studies import capability
from hooksim_core.vessel_data import ResponseSettings

SMALL = ("--tp", "9.5", "--headings-deg", "90,150", "--seeds", "3", "--duration", "400", "--quiet")


def hooksim_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    return json.loads(in_process(capsys, *args, "--json", check=True)[1])


def limits(summary: dict) -> np.ndarray:
    return np.array(summary["limiting_hs_m"], dtype=float)


def test_every_seed_pooling_is_stricter_than_the_pooled_rms(capsys):
    pooled = hooksim_json(capsys, "capability", *SMALL)
    every = hooksim_json(capsys, "capability", *SMALL, "--pooling", "every-seed")
    assert every["provenance"]["pooling"] == "every-seed" and pooled["provenance"]["pooling"] == "rms"
    # The largest of the seeds' RMS is at least their pooled RMS: the limit can only come down.
    assert np.all(limits(every) <= limits(pooled) + 0.01)
    assert np.any(limits(every) < limits(pooled) - 0.005)


def test_the_response_knobs_reach_the_database_response_and_match_the_api(capsys):
    args = (
        "--roll-linearisation-deg",
        "2",
        "--response-refinement",
        "2",
        "--response-interpolation",
        "linear",
    )
    cli = hooksim_json(capsys, "capability", *SMALL, *args, "--lever", "calm")
    provenance = cli["provenance"]
    assert provenance["roll_linearisation_deg"] == pytest.approx(2.0)
    assert provenance["frequency_refinement"] == 2 and provenance["interpolation"] == "linear"

    settings = ResponseSettings(
        roll_linearisation_rad=math.radians(2.0), frequency_refinement=2, interpolation="linear"
    )
    data, lift = case_study.load_descriptions(None, None, response=settings, lever="calm")
    api = capability(
        data.model(lift),
        data.linear_response(),
        [9.5],
        np.radians([90.0, 150.0]),
        [Criterion("relative", 0.2), Criterion("absolute", 0.2)],
        n_seeds=3,
        duration_s=400.0,
    )
    assert np.array_equal(limits(cli), np.round(api.table.limiting_hs_m, 4))  # the summary's 0.1 mm
    default = hooksim_json(capsys, "capability", *SMALL, "--lever", "calm")
    assert not np.array_equal(limits(cli), limits(default))


def test_less_roll_damping_at_a_smaller_linearisation_amplitude_means_more_roll(capsys):
    """d_Q linearised at 1 deg instead of 10 deg: less damping in the database's RAOs, a larger roll peak."""
    peaks = {}
    for amplitude in ("1", "10"):
        summary = hooksim_json(
            capsys, "hydro", "info", "--roll-linearisation-deg", amplitude
        )  # the database's own roll RAO: the same linearisation as the response
        peaks[amplitude] = summary["roll_peak_beam_deg_per_m"]
    assert peaks["1"] > 1.2 * peaks["10"]


def test_the_warm_up_is_the_one_asked_for(capsys):
    short = hooksim_json(
        capsys, "simulate", "--hs", "1", "--tp", "9", "--heading-deg", "90", "--seeds", "1",
        "--duration", "300", "--warmup-s", "0", "--quiet",
    )  # fmt: skip
    long = hooksim_json(
        capsys, "simulate", "--hs", "1", "--tp", "9", "--heading-deg", "90", "--seeds", "1",
        "--duration", "300", "--warmup-s", "600", "--quiet",
    )  # fmt: skip
    # Warm-up rounded up to whole 30 s chunks, integrated but not in the statistics.
    assert long["simulated_s"] - short["simulated_s"] == pytest.approx(600.0)
    assert long["pooled"] != short["pooled"]
