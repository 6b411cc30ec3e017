"""A vessel with what every analysis and node takes with it: its linear response and its righting lever.

The one place where the choices of ``--hydro``, ``--response``, ``--lever`` and the response's knobs become
the :class:`~hooksim_core.waves.linear_response.LinearResponse` and the
:class:`~hooksim_core.model.dynamics.CoupledModel` a run uses, so that a command, the simulator node and the
advisor's tables cannot differ in how they build them (docs/hydro.md, "Which response a run uses"):

- response "database": the hydrodynamic database (``hooksim-hydro/1``) the vessel file names in
  ``[hydrodynamics] database_file`` (or ``--hydro``), with the viscous roll damping linearised at
  ``roll_linearisation_rad`` and the database's frequencies refined ``frequency_refinement`` times and
  interpolated ``interpolation`` in frequency;
- response "estimate": the closed-form box-hull estimate, only when asked for, with a warning on every run;
- lever "waves": the righting lever in the equivalent wave from the hull the vessel file names in
  ``[hull] offsets_file``; "calm": the vessel's calm-water GZ curve.

A choice that the vessel cannot honour (no database, no hull) is an error naming the fix, never a silent
fallback.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Literal

from hooksim_core.errors import InputError
from hooksim_core.hydro.database import (
    INTERPOLATIONS,
    ROLL_AMPLITUDE_DEFAULT_RAD,
    HydroDatabase,
    Interpolation,
    linear_response,
    refined_omega,
)
from hooksim_core.hydro.hull import Hull
from hooksim_core.hydro.hydrostatics import ModelKwargs
from hooksim_core.io import hydro_npz, toml
from hooksim_core.model.description import Lift, Vessel
from hooksim_core.model.dynamics import CoupledModel, build_model
from hooksim_core.waves.linear_response import LinearResponse, closed_form_response

ResponseKind = Literal["database", "estimate"]
RESPONSE_KINDS: tuple[ResponseKind, ...] = ("database", "estimate")
Lever = Literal["waves", "calm"]
LEVERS: tuple[Lever, ...] = ("waves", "calm")
DEFAULT_FREQUENCY_REFINEMENT = (
    4  # the roll resonance in sway and yaw is sharp: 4 points per database interval
)
MAX_FREQUENCY_REFINEMENT = 64
MAX_ROLL_LINEARISATION_RAD = math.radians(45.0)


class EstimatedResponseWarning(UserWarning):
    """A run uses the closed-form response estimate instead of a hydrodynamic database."""


@dataclass(frozen=True)
class ResponseSettings:
    """How the ship's linear response is made (docs/hydro.md).

    Attributes
    ----------
    kind : "database" or "estimate"
        From the hydrodynamic database the vessel names, or the closed-form box-hull estimate.
    roll_linearisation_rad : float
        Roll amplitude at which the quadratic roll damping d_Q is linearised for the database's RAOs [rad],
        in (0, 45 deg].
    frequency_refinement : int
        The database's frequency intervals are each split into this many [-], 1 .. 64 (1: its own grid).
    interpolation : "cubic" or "linear"
        Interpolation of A, B and X in frequency between the database's frequencies.

    The last three apply to the database only; the estimate has its own fixed grid.
    """

    kind: ResponseKind = "database"
    roll_linearisation_rad: float = ROLL_AMPLITUDE_DEFAULT_RAD
    frequency_refinement: int = DEFAULT_FREQUENCY_REFINEMENT
    interpolation: Interpolation = "cubic"

    def __post_init__(self) -> None:
        if self.kind not in RESPONSE_KINDS:
            raise InputError(f"response {self.kind!r}: must be one of {', '.join(RESPONSE_KINDS)}")
        if not 0.0 < self.roll_linearisation_rad <= MAX_ROLL_LINEARISATION_RAD:
            raise InputError(
                f"roll linearisation amplitude {math.degrees(self.roll_linearisation_rad):g} deg: must be in "
                f"(0, {math.degrees(MAX_ROLL_LINEARISATION_RAD):g}] [deg]"
            )
        if not 1 <= self.frequency_refinement <= MAX_FREQUENCY_REFINEMENT:
            raise InputError(
                f"frequency refinement {self.frequency_refinement}: must be in "
                f"[1, {MAX_FREQUENCY_REFINEMENT}] [-]"
            )
        if self.interpolation not in INTERPOLATIONS:
            raise InputError(
                f"interpolation {self.interpolation!r}: must be one of {', '.join(INTERPOLATIONS)}"
            )


def shown_path(path: Path) -> str:
    """A file's name in messages and provenance: relative to the working folder when it lies below it."""
    relative = os.path.relpath(path)
    return str(path) if relative.startswith("..") else relative


def file_sha256(path: Path) -> str:
    """The SHA-256 of a file's bytes (hex), which identifies a database in a table's provenance."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


@dataclass(frozen=True)
class VesselData:
    """A vessel and the choices that make its linear response and its model (module docstring).

    Attributes
    ----------
    vessel : Vessel
        Its ``hydro_database_file`` and ``hull_file`` name the files the choices below read.
    response : ResponseSettings
    lever : "waves" or "calm"
    """

    vessel: Vessel
    response: ResponseSettings = field(default_factory=ResponseSettings)
    lever: Lever = "waves"

    def __post_init__(self) -> None:
        if self.lever not in LEVERS:
            raise InputError(f"lever {self.lever!r}: must be one of {', '.join(LEVERS)}")

    def hull(self) -> Hull | None:
        """The hull the vessel file names (None: it names none)."""
        path = self.vessel.hull_file
        return None if path is None else toml.vessel_hull(self.vessel, shown_path(path))

    def _database_path(self) -> Path:
        path = self.vessel.hydro_database_file
        if path is None:
            raise InputError(
                f"vessel {self.vessel.name!r} names no hydrodynamic database: add [hydrodynamics] "
                "database_file to the vessel file (hooksim hydro import --write-vessel does), give --hydro "
                "DB.npz, or --response estimate for the rough closed-form box-hull estimate"
            )
        if not path.is_file():
            raise InputError(
                f"{shown_path(path)}: file not found: the hydrodynamic database of vessel "
                f"{self.vessel.name!r} (a vessel file's hydrodynamics.database_file is relative to the "
                "vessel file's folder)"
            )
        return path

    def hydro_database(self) -> HydroDatabase:
        """The hydrodynamic database the vessel names, read (error if it names none)."""
        path = self._database_path()
        return hydro_npz.load_database(path, shown_path(path))

    @cached_property
    def _linear_response(self) -> LinearResponse:
        settings = self.response
        if settings.kind == "estimate":
            return closed_form_response(self.vessel)
        db = self.hydro_database()
        return linear_response(
            db,
            self.vessel,
            refined_omega(db, settings.frequency_refinement),
            roll_amplitude_rad=settings.roll_linearisation_rad,
            interpolation=settings.interpolation,
        )

    def linear_response(self) -> LinearResponse:
        """The ship's linear motions and exciting roll moment per unit wave (computed once).  With the
        estimate, a warning every time a run asks for it."""
        if self.response.kind == "estimate":
            warnings.warn(
                f"vessel {self.vessel.name!r}: the response is the closed-form box-hull ESTIMATE, not a "
                "hydrodynamic database; limits from it can be tens of percent off (docs/hydro.md)",
                EstimatedResponseWarning,
                stacklevel=2,
            )
        return self._linear_response

    @cached_property
    def _lever_kwargs(self) -> ModelKwargs | dict[str, Any]:
        if self.lever == "calm":
            return {}
        hull = self.hull()
        if hull is None:
            raise InputError(
                f"vessel {self.vessel.name!r} names no hull ([hull] offsets_file): the righting lever in "
                "waves needs it; give --lever calm (ROS: parameter lever:=calm) for the calm-water GZ curve"
            )
        from hooksim_core.hydro.lever_cache import cached_lever_table

        return cached_lever_table(hull, self.vessel).model_kwargs()

    def lever_kwargs(self) -> ModelKwargs | dict[str, Any]:
        """``build_model`` arguments for the righting lever: the equivalent-wave table (from the on-disk
        cache of ``hydro.lever_cache`` or built, about 2 s; computed once) or none (calm-water GZ curve)."""
        return self._lever_kwargs

    def model(self, lift: Lift) -> CoupledModel:
        """The coupled ship-and-load model of ``lift`` with this vessel's righting lever."""
        return build_model(self.vessel, lift, **self.lever_kwargs())

    def provenance(self) -> dict[str, Any]:
        """What a table or a result records about the response and the lever (JSON-ready)."""
        settings = self.response
        record: dict[str, Any] = {"response_kind": settings.kind}
        if settings.kind == "database":
            path = self._database_path()
            record.update(
                hydro_database=shown_path(path),
                hydro_database_sha256=file_sha256(path),
                roll_linearisation_deg=math.degrees(settings.roll_linearisation_rad),
                frequency_refinement=settings.frequency_refinement,
                interpolation=settings.interpolation,
            )
        record["lever"] = self.lever
        if self.lever == "waves" and self.vessel.hull_file is not None:
            record["hull_file"] = shown_path(self.vessel.hull_file)
        return record

    def describe(self, lever: bool = True) -> str:
        """One line saying which response and (with ``lever``) which righting lever a run uses (printed by
        every command that simulates)."""
        settings = self.response
        if settings.kind == "estimate":
            response = f"closed-form box-hull ESTIMATE for {self.vessel.name!r} (no hydrodynamic database)"
        else:
            path = self._database_path()
            response = (
                f"hydro database {shown_path(path)} (sha256 {file_sha256(path)[:12]}), d_Q linearised at "
                f"{math.degrees(settings.roll_linearisation_rad):g} deg, {settings.interpolation} in omega "
                f"x{settings.frequency_refinement}"
            )
        if not lever:
            return f"response: {response}"
        if self.lever == "calm":
            righting = "calm-water GZ curve"
        else:
            hull = "" if self.vessel.hull_file is None else f" of {shown_path(self.vessel.hull_file)}"
            righting = f"in the equivalent wave (hull{hull})"
        return f"response: {response}; righting lever: {righting}"


def with_database(vessel: Vessel, path: str | os.PathLike[str] | None) -> Vessel:
    """``vessel`` with ``path`` as its hydrodynamic database (``--hydro``; None: unchanged)."""
    if path is None:
        return vessel
    return dataclasses.replace(vessel, hydro_database_file=Path(path))
