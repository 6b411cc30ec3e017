"""hooksim simulate / rao / capability / daf from the command line, and their bad input."""

import functools
import json

import pytest
from cli_helpers import hooksim as run_hooksim

from hooksim_core.io.capability_table import read_capability_table

hooksim = functools.partial(run_hooksim, timeout=600.0)  # the capability runs take longer


def test_simulate_json_and_csv(tmp_path):
    out = tmp_path / "run.csv"
    summary = json.loads(
        hooksim(
            "simulate",
            "--hs",
            "1",
            "--tp",
            "9",
            "--heading-deg",
            "90",
            "--seeds",
            "1",
            "--duration",
            "300",
            "--json",
            "--out",
            str(out),
            "--quiet",
        ).stdout
    )
    pooled = summary["pooled"]
    for key in ("rms_velocity_relative_m_s", "rms_velocity_absolute_m_s", "max_roll_deg", "max_abs_alpha_deg",
                "max_abs_beta_deg", "max_rope_tension_n", "max_bending_moment_nm"):  # fmt: skip
        assert pooled[key] > 0
    assert summary["simulated_s"] >= 300 and summary["wall_s"] > 0
    assert out.read_text().splitlines()[0].startswith("time_s,wave_elevation_m,phi_rad")


def test_rao_peaks():
    summary = json.loads(hooksim("rao", "--json", "--tugger-damping", "0.05").stdout)
    assert summary["peaks_without_load_rad_s"] == pytest.approx([0.397], abs=0.005)
    assert summary["peaks_with_load_rad_s"] == pytest.approx([0.368, 0.59], abs=0.01)


def test_capability_writes_the_table(tmp_path):
    table = tmp_path / "table.json"
    summary = json.loads(
        hooksim(
            "capability",
            "--tp",
            "9.5",
            "--headings-deg",
            "0:360:180",
            "--seeds",
            "1",
            "--duration",
            "300",
            "--json",
            "--out",
            str(table),
            "--quiet",
        ).stdout
    )
    assert len(summary["limiting_hs_m"]) == 2 and len(summary["limiting_hs_m"][0][0]) == 2
    assert summary["simulations"] > 0 and summary["simulated_s"] > 0
    loaded = read_capability_table(table)
    assert loaded.criteria == (("relative", 0.2), ("absolute", 0.2))


def test_daf_json():
    summary = json.loads(
        hooksim("daf", "--tp", "9.5", "--hs", "0.5,1", "--seeds", "1", "--duration", "300", "--json").stdout
    )
    assert summary["daf"]["9.5"][1] > summary["daf"]["9.5"][0] > 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("capability", "--criterion", "sideways:0.2"), "unknown criterion"),
        (("capability", "--criterion", "relative:-1"), "must be a finite number > 0"),
        (("capability", "--headings-deg", "360:360:10"), "empty"),
        (("capability", "--tp", "x"), "give numbers"),
        (("simulate", "--hs", "-1", "--tp", "9", "--heading-deg", "90"), "--hs: must be in (0, 30] [m]"),
        (("simulate", "--hs", "20", "--tp", "5", "--heading-deg", "90"), "breaking"),
        (
            ("simulate", "--hs", "1", "--tp", "9", "--heading-deg", "90", "--seeds", "2", "--out", "x.csv"),
            "holds one realisation",
        ),  # fmt: skip
        (("rao", "--tugger-damping", "5"), "--tugger-damping: must be in [0, 2] [-]"),
    ],
)
def test_bad_input_is_a_message(args, message):
    result = hooksim(*args, check=False)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_a_plot_that_cannot_be_written_is_a_one_line_error(tmp_path):
    """No folder, or a suffix matplotlib does not know: exit 2 naming the path (plots.save_figure)."""
    for path in (tmp_path / "missing" / "rao.png", tmp_path / "rao.unknownext"):
        result = hooksim("rao", "--plot", str(path), check=False)
        assert result.returncode == 2, result.stderr
        assert f"hooksim: error: {path}: cannot write the plot" in result.stderr
        assert "Traceback" not in result.stderr


def test_an_output_file_that_cannot_be_written_is_a_one_line_error(tmp_path):
    path = tmp_path / "missing" / "run.csv"
    args = ("simulate", "--hs", "1", "--tp", "9", "--heading-deg", "90", "--seeds", "1", "--duration", "60")
    result = hooksim(*args, "--quiet", "--out", str(path), check=False)
    assert result.returncode == 2, result.stderr
    assert result.stderr.splitlines()[-1] == f"hooksim: error: {path}: No such file or directory"
    assert "Traceback" not in result.stderr
