"""The command line of the core: hooksim --help/--version, eigen, decay, and bad input without tracebacks."""

import csv
import json

import pytest
from cli_helpers import hooksim


def test_help_and_version():
    assert "eigen" in hooksim("--help").stdout
    assert hooksim("--version").stdout.startswith("hooksim ")
    for command in ("eigen", "decay", "demo"):
        assert "usage: hooksim " + command in hooksim(command, "--help").stdout


def test_eigen_json_has_the_paper_frequencies():
    summary = json.loads(hooksim("eigen", "--json").stdout)
    assert summary["with_load"] == pytest.approx([0.368, 0.563, 0.588], abs=0.002)
    assert summary["without_load"] == pytest.approx([0.397], abs=0.002)
    assert summary["pendulum"] == pytest.approx(0.5624, abs=1e-4)
    assert summary["eq22"] == pytest.approx([0.368, 0.588], abs=0.002)


def test_decay_json_and_csv(tmp_path):
    out = tmp_path / "decay.csv"
    summary = json.loads(hooksim("decay", "--phi0-deg", "5", "--no-load", "--json", "--out", str(out)).stdout)
    assert summary["roll_period_s"] == pytest.approx(2 * 3.14159265 / 0.397, rel=0.01)
    assert 0.15 < summary["log_decrement"] < 0.4  # 3 % of critical (2 pi 0.03 = 0.19) plus the quadratic part
    with out.open() as handle:
        rows = list(csv.reader(handle))
    assert rows[0][:3] == ["time_s", "phi_rad", "alpha_rad"]
    assert len(rows) == summary["samples"] + 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("decay", "--lift", "/nonexistent/lift.toml"), "/nonexistent/lift.toml: file not found"),
        (("decay", "--duration", "-3"), "must be > 0"),
        (("decay", "--phi0-deg", "nan"), "must be finite"),
        (("decay", "--phi0-deg", "80", "--duration", "60"), "heel exceeded the righting-lever table"),
    ],
)
def test_bad_input_gives_a_message_not_a_traceback(args, message):
    result = hooksim(*args, check=False)
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr
