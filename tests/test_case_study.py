"""hooksim_core.case_study: the embedded case study's files, and a vessel file's data beside it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.hydro.database import linear_response
from hooksim_core.vessel_data import EstimatedResponseWarning, ResponseSettings
from hooksim_core.waves.linear_response import closed_form_response

REPO = Path(__file__).resolve().parent.parent
VESSEL_TEXT = (case_study.DATA_DIR / case_study.VESSEL_FILE).read_text(encoding="utf-8")


def test_the_data_files_are_the_package_data() -> None:
    assert case_study.DATA_DIR == REPO / "hooksim_core" / "data"
    for name in (
        case_study.VESSEL_FILE,
        case_study.LIFT_FILE,
        case_study.HULL_FILE,
        case_study.HYDRO_DATABASE_FILE,
        case_study.CAPABILITY_TABLE_FILE,
    ):
        assert (case_study.DATA_DIR / name).is_file(), name


def test_the_vessel_file_names_its_hull_and_its_database() -> None:
    vessel = case_study.vessel()
    assert vessel.hull_file == case_study.DATA_DIR / case_study.HULL_FILE
    assert vessel.hydro_database_file == case_study.DATA_DIR / case_study.HYDRO_DATABASE_FILE


def test_sources_name_the_files_as_in_the_source_tree() -> None:
    assert case_study.hull().source == "hooksim_core/data/case_study_hull.offsets"
    assert case_study.hydro_database().source == "<embedded case_study_hydro.npz>"
    assert case_study.linear_response().source.startswith("hydro database ")
    assert case_study.linear_response().source.split()[2].endswith("hooksim_core/data/case_study_hydro.npz")


def test_the_response_is_the_databases_for_the_vessel() -> None:
    expected = linear_response(case_study.hydro_database(), case_study.vessel())
    got = case_study.load_vessel_data(None).linear_response()
    np.testing.assert_array_equal(got.transfer, expected.transfer)
    np.testing.assert_array_equal(got.omega_rad_s, expected.omega_rad_s)


def test_none_is_the_case_study() -> None:
    data, lift = case_study.load_descriptions(None, None)
    assert data.vessel.name == case_study.vessel().name
    assert lift.name == case_study.lift().name
    assert data.hull().source == case_study.hull().source


def test_a_vessel_file_has_its_own_files_whatever_its_name_says(tmp_path: Path) -> None:
    """A copy of the case-study vessel file is a user's file: the hull and the database it names, found
    next to it; without a database it is refused unless the estimate is asked for."""
    (tmp_path / "hull.offsets").write_bytes((case_study.DATA_DIR / case_study.HULL_FILE).read_bytes())
    path = tmp_path / "ship.toml"
    text = VESSEL_TEXT.replace('"case_study_hull.offsets"', '"hull.offsets"')
    path.write_text(text.replace('"case_study_hydro.npz"', '"ship.npz"'), encoding="utf-8")
    data = case_study.load_vessel_data(path)
    assert data.vessel.name == case_study.vessel().name
    assert data.hull().source == str(tmp_path / "hull.offsets")
    with pytest.raises(InputError, match="ship.npz: file not found"):
        data.linear_response()
    estimate = case_study.load_vessel_data(path, response=ResponseSettings(kind="estimate"))
    with pytest.warns(EstimatedResponseWarning):
        response = estimate.linear_response()
    np.testing.assert_array_equal(response.transfer, closed_form_response(data.vessel).transfer)


def test_a_vessel_file_without_hull(tmp_path: Path) -> None:
    path = tmp_path / "ship.toml"
    text = VESSEL_TEXT.replace("[hull]", "").replace('offsets_file = "case_study_hull.offsets"', "")
    path.write_text(text, encoding="utf-8")
    assert case_study.load_vessel_data(path).hull() is None


def test_a_lift_below_the_keel_names_the_lift_file(tmp_path: Path) -> None:
    path = tmp_path / "lift.toml"
    text = (case_study.DATA_DIR / case_study.LIFT_FILE).read_text(encoding="utf-8")
    path.write_text(
        text.replace("crane_tip_ship_m = [-46.0, 1.0, 50.1]", "crane_tip_ship_m = [-46.0, 1.0, -20.0]")
    )
    with pytest.raises(InputError, match="lift.toml: crane_tip_ship_m"):
        case_study.load_descriptions(None, path)


def test_the_capability_table_is_the_case_studys() -> None:
    table = case_study.capability_table()
    assert table.vessel == case_study.vessel().name and table.lift == case_study.lift().name
