"""The embedded case study (Hatecke et al., OMAE 2014; docs/case-study.md): the one module that knows which
files of ``hooksim_core/data`` make it up.

The vessel, the lift, the hull, the hydrodynamic database (Capytaine) and the linear response from it, and
the capability table the ROS advisor uses by default.  Commands and nodes use the case study when the user
names no vessel file (:func:`load_vessel_data`); the analyses take the response and the hull from their
caller and never look the case study up themselves.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.hydro import database
from hooksim_core.hydro.hull import Hull
from hooksim_core.io import hydro_npz, toml
from hooksim_core.io.capability_table import read_capability_table
from hooksim_core.io.offsets import load_hull
from hooksim_core.model.description import Lift, Vessel
from hooksim_core.waves.linear_response import LinearResponse, closed_form_response

# Package data on disk (never a zip: numba writes its kernel cache next to the modules, too).
DATA_DIR = Path(__file__).resolve().parent / "data"
VESSEL_FILE = "case_study_vessel.toml"
LIFT_FILE = "case_study_lift.toml"
HULL_FILE = "case_study_hull.offsets"  # the vessel file's [hull] offsets_file
HYDRO_DATABASE_FILE = "case_study_hydro.npz"
CAPABILITY_TABLE_FILE = "case_study_capability.json"


def _shown(name: str) -> str:
    """A data file's name in messages and reports: its place in the source tree."""
    return f"hooksim_core/data/{name}"


def vessel() -> Vessel:
    """The case-study ship (``hooksim_core/data/case_study_vessel.toml``)."""
    return toml.load_vessel(DATA_DIR / VESSEL_FILE, _shown(VESSEL_FILE))


def lift() -> Lift:
    """The case-study crane configuration (``hooksim_core/data/case_study_lift.toml``)."""
    return toml.load_lift(DATA_DIR / LIFT_FILE, _shown(LIFT_FILE))


def hull() -> Hull:
    """The case-study hull (``hooksim_core/data/case_study_hull.offsets``, made by
    ``tools/make_case_study_hull.py``)."""
    return load_hull(DATA_DIR / HULL_FILE, _shown(HULL_FILE))


def hydro_database() -> database.HydroDatabase:
    """The case-study ship's hydrodynamic database (``hooksim_core/data/case_study_hydro.npz``,
    docs/hydro.md)."""
    return hydro_npz.load_database(DATA_DIR / HYDRO_DATABASE_FILE, f"<embedded {HYDRO_DATABASE_FILE}>")


def linear_response(ship: Vessel | None = None) -> LinearResponse:
    """The linear response from the case-study database for the case-study vessel, or for ``ship`` (the same
    hull in another loading condition: the viscous roll damping is linearised with its values)."""
    return database.linear_response(hydro_database(), vessel() if ship is None else ship)


def capability_table_path() -> Path:
    """The case study's capability table (``hooksim_core/data/case_study_capability.json``, see the README
    there): what the ROS advisor uses by default."""
    return DATA_DIR / CAPABILITY_TABLE_FILE


def capability_table() -> CapabilityTable:
    """The case study's capability table, read."""
    return read_capability_table(capability_table_path())


@dataclass(frozen=True)
class VesselData:
    """A vessel with the hull and the linear response the analyses take with it.

    Attributes
    ----------
    vessel : Vessel
    is_case_study : bool
        True: the embedded case study, with its hull and the response from its shipped BEM database.
        False: a user's vessel file, with the hull its ``[hull] offsets_file`` names (None without one) and
        the closed-form box-hull response (a vessel file cannot name a hydrodynamic database yet).
    """

    vessel: Vessel
    is_case_study: bool

    def hull(self) -> Hull | None:
        """The hull for the righting lever in waves (None: the vessel file names none)."""
        return hull() if self.is_case_study else toml.vessel_hull(self.vessel)

    def linear_response(self) -> LinearResponse:
        """The ship's linear motions and exciting roll moment per unit wave."""
        if self.is_case_study:
            return linear_response(self.vessel)
        return closed_form_response(self.vessel)


def load_vessel_data(path: str | os.PathLike[str] | None) -> VesselData:
    """The vessel file at ``path`` (``hooksim-vessel/1``), or the case study when ``path`` is None."""
    if path is None:
        return VesselData(vessel(), is_case_study=True)
    return VesselData(toml.load_vessel(path), is_case_study=False)


def load_lift(path: str | os.PathLike[str] | None) -> Lift:
    """The lift file at ``path`` (``hooksim-lift/1``), or the case-study lift when ``path`` is None."""
    return lift() if path is None else toml.load_lift(path)


def load_descriptions(
    vessel_path: str | os.PathLike[str] | None, lift_path: str | os.PathLike[str] | None
) -> tuple[VesselData, Lift]:
    """The vessel and the lift of these files (None: the case study's), checked against each other."""
    data = load_vessel_data(vessel_path)
    chosen = load_lift(lift_path)
    toml.check_lift_fits_vessel(
        chosen, data.vessel, _shown(LIFT_FILE) if lift_path is None else lift_path, vessel_path
    )
    return data, chosen
