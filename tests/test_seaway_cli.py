"""hooksim seaway: JSON per realisation and pooled, CSV, plot, help with units, bad input: no traceback."""

import csv
import json

import pytest
from cli_helpers import hooksim

from hooksim_core.cli import main
from hooksim_core.model.dynamics import INPUT_CHANNELS

BASE = ("seaway", "--hs", "2", "--tp", "9", "--heading-deg", "90", "--spreading", "10", "--gamma", "3.3")


def test_json_per_realisation_and_pooled(tmp_path):
    out, plot = tmp_path / "run.csv", tmp_path / "spectra.png"
    result = hooksim(
        *BASE, "--seeds", "3", "--duration", "3600", "--json", "--out", str(out), "--plot", str(plot)
    )
    summary = json.loads(result.stdout)
    assert len(summary["realisations"]) == 3
    for entry in summary["realisations"] + [summary["pooled"]]:
        assert set(entry) >= {"hs_realised_m", "tp_realised_s", "m0", "hs_target_m"}
        assert entry["hs_target_m"] == 2.0
        assert entry["hs_realised_m"] == pytest.approx(2.0, rel=0.03)
        assert entry["tp_realised_s"] == pytest.approx(9.0, rel=0.05)
        assert entry["hs_realised_m"] == pytest.approx(4 * entry["m0"] ** 0.5)
    assert [e["realisation"] for e in summary["realisations"]] == [0, 1, 2]
    assert summary["response"].startswith("hydro database hooksim_core/data/case_study_hydro.npz")
    with out.open() as handle:
        rows = list(csv.reader(handle))
    assert tuple(rows[0]) == ("time_s", "elevation_m") + INPUT_CHANNELS
    assert len(rows) == 1 + 2 * 18_000 + 1  # every dt/2 of one hour
    assert float(rows[2][0]) == pytest.approx(0.1)
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_text_output_and_significant_period():
    result = hooksim(
        "seaway", "--hs", "2", "--ts", "9.5", "--heading-deg", "0", "--seeds", "2", "--duration", "1200"
    )
    assert "pooled" in result.stdout and "long-crested" in result.stdout
    summary = json.loads(hooksim("seaway", "--hs", "2", "--ts", "9.5", "--heading-deg", "0", "--gamma", "3.3",
                                 "--seeds", "1", "--duration", "600", "--json").stdout)  # fmt: skip
    assert summary["sea_state"]["t1_s"] == pytest.approx(9.5)


def test_a_sea_beyond_the_response_database_warns_in_one_line():
    result = hooksim(
        "seaway", "--hs", "1", "--tp", "4", "--heading-deg", "90", "--seeds", "1", "--duration", "600"
    )
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hooksim: warning: ")
    assert "outside the frequency range 0.1 .. 2 rad/s of the response database" in lines[0]


def test_every_option_has_help_with_units():
    text = hooksim("seaway", "--help").stdout
    text = text[text.index("options:") :]  # past the usage line
    for option, unit in (("--hs", "[m]"), ("--tp", "[s]"), ("--ts", "[s]"), ("--heading-deg", "[deg]"),
                         ("--spreading", "[-]"), ("--gamma", "[-]"), ("--duration", "[s]"), ("--dt", "[s]"),
                         ("--welch-segment", "[s]")):  # fmt: skip
        assert option in text
        start = text.index("  " + option + " ")
        assert unit in " ".join(text[start : start + 400].split()), option
    assert "seaway" in hooksim("--help").stdout


@pytest.mark.parametrize(
    "change, message",
    [
        (("--hs", "0"), "significant wave height Hs = 0.0 m is out of range: must be > 0 [m]"),
        (("--hs", "nan"), "significant wave height Hs = nan m is not finite"),
        (("--tp", "-3"), "peak period Tp = -3.0 s is out of range: must be > 0 [s]"),
        (("--tp", "0.5"), "must be >= 1 [s]"),
        (("--hs", "12", "--tp", "6"), "sea state too steep"),
        (("--spreading", "-2"), "spreading exponent s = -2.0 is out of range: must be >= 0"),
        (("--gamma", "20"), "JONSWAP gamma must be in [1, 10]"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(change, message, capsys):
    args = list(BASE)
    for i in range(0, len(change), 2):
        args[args.index(change[i]) + 1] = change[i + 1]
    assert main([*args, "--duration", "600"]) == 2  # in-process: the same handler as the console script
    err = capsys.readouterr().err
    assert err.startswith("hooksim: error: ") and err.count("\n") == 1
    assert message in err


def test_bad_input_from_the_console_script():
    result = hooksim("seaway", "--hs", "-1", "--tp", "9", "--heading-deg", "0", check=False)
    assert result.returncode == 2
    assert (
        result.stderr
        == "hooksim: error: significant wave height Hs = -1.0 m is out of range: must be > 0 [m]\n"
    )
