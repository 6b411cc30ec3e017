"""``hooksim hydro``: info, plot, import, help texts, errors, and running without Capytaine."""

import json
import subprocess
import sys

import numpy as np
import pytest
from cli_helpers import in_process

from hooksim_core import case_study
from hooksim_core.io.hydro_npz import load_database


def hooksim(capsys, *args: str, check: bool = True) -> tuple[int, str, str]:
    return in_process(capsys, *args, check=check)


# In a fresh interpreter with the hydro extra hidden: the core imports and `hydro info` works.
WITHOUT_EXTRA = """
import json, sys
for m in ("capytaine", "xarray", "netCDF4", "h5netcdf"):
    sys.modules[m] = None
import hooksim_core.hydro.database, hooksim_core.io.capytaine, hooksim_core.io.wamit
from hooksim_core.cli import main
code = main(["hydro", "info", "--json"])
print("exit", code)
"""


def test_info_json_and_the_core_work_without_capytaine():
    result = subprocess.run(
        [sys.executable, "-c", WITHOUT_EXTRA], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr
    text, _, tail = result.stdout.rpartition("exit")
    assert tail.strip() == "0"
    info = json.loads(text)
    assert info["heave_rao_low_freq"] == pytest.approx(1.0, abs=0.005)
    assert info["roll_natural_rad_s"] == pytest.approx(0.397, rel=0.02)
    assert 2.0 < info["roll_peak_beam_deg_per_m"] < 10.0
    assert info["n_heading"] == 24 and info["heading_deg"][6] == 90.0
    assert info["water_depth_m"] is None
    assert info["provenance"]["tool"] == "capytaine"


def test_info_text(capsys):
    out = hooksim(capsys, "hydro", "info")[1]
    assert "roll natural frequency" in out and "rad/s" in out and "command: hooksim hydro compute" in out


def test_compute_without_capytaine_says_how_to_install(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "capytaine", None)
    code, _, err = hooksim(capsys, "hydro", "compute", "--out", str(tmp_path / "x.npz"), check=False)
    assert code == 2
    assert "pip install 'hooksim[hydro]'" in err


def test_plot_writes_a_png(capsys, tmp_path):
    out = tmp_path / "rao.png"
    hooksim(capsys, "hydro", "plot", "--out", str(out), "--headings-deg", "0,90,180")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20_000


def test_import_wamit_files(capsys, tmp_path):
    from test_hydro_wamit import write_wamit

    full = case_study.hydro_database()
    db = full.replace(
        omega_rad_s=full.omega_rad_s[::10],
        added_mass=full.added_mass[::10],
        radiation_damping=full.radiation_damping[::10],
        excitation=full.excitation[::10],
    )
    write_wamit(db, tmp_path / "ship", origin=(0.0, 0.0, 0.5), ulen=2.0)
    out = tmp_path / "imported.npz"
    hooksim(
        capsys,
        "hydro",
        "import",
        "--wamit",
        str(tmp_path / "ship"),
        "--out",
        str(out),
        "--origin-m",
        "0",
        "0",
        "0.5",
        "--ulen",
        "2",
    )
    back = load_database(out)
    assert np.allclose(back.added_mass, db.added_mass, rtol=2e-6, atol=2e-6 * np.abs(db.added_mass).max())
    assert np.allclose(back.excitation, db.excitation, rtol=0, atol=2e-6 * np.abs(db.excitation).max())
    assert back.provenance["file_format"] == "WAMIT .1/.3/.hst"


def test_help_texts_give_units(capsys):
    for command in ("compute", "info", "plot", "import"):
        text = hooksim(capsys, "hydro", command, "--help")[1]
        assert f"usage: hooksim hydro {command}" in text
    compute = hooksim(capsys, "hydro", "compute", "--help")[1]
    for option, unit in (("--omega-min", "[rad/s]"), ("--headings-deg", "[deg]"), ("--panel-size-m", "[m]")):
        assert option in compute and unit in compute


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("hydro", "info", "--db", "/nonexistent/db.npz"), "/nonexistent/db.npz: file not found"),
        (
            ("hydro", "import", "--wamit", "/nonexistent/ship", "--out", "x.npz"),
            "/nonexistent/ship.1: file not found",
        ),
        (("hydro", "plot", "--out", "x.png", "--headings-deg", "0:360:0"), "step must be > 0"),
    ],
)
def test_bad_input_gives_one_line_errors(capsys, args, message):
    code, _, err = hooksim(capsys, *args, check=False)
    assert code == 2
    assert message in err


def test_import_capytaine_netcdf(capsys, tmp_path):
    cpt = pytest.importorskip("capytaine")
    pytest.importorskip("netCDF4")
    from hooksim_core.io.capytaine import dataset_from_database

    db = case_study.hydro_database()
    ds = dataset_from_database(db, cg_m=(1.0, 0.0, -0.5)).drop_vars("center_of_mass")
    cpt.export_dataset(str(tmp_path / "ship.nc"), ds)
    out = tmp_path / "from_nc.npz"
    code, _, err = hooksim(
        capsys, "hydro", "import", "--capytaine", str(tmp_path / "ship.nc"), "--out", str(out), check=False
    )
    assert code == 2 and "center_of_mass" in err
    hooksim(
        capsys,
        "hydro",
        "import",
        "--capytaine",
        str(tmp_path / "ship.nc"),
        "--out",
        str(out),
        "--cg-m",
        "1",
        "0",
        "-0.5",
    )
    back = load_database(out)
    assert np.allclose(back.excitation, db.excitation, rtol=0, atol=1e-9 * np.abs(db.excitation).max())
