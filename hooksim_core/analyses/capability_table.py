"""The capability table: limiting Hs per criterion, peak period and encounter angle, as a versioned file.

Written by ``hooksim capability --out TABLE`` and read by the ROS capability advisor.  Format
``hooksim-capability/1``, a JSON object (UTF-8):

    {
      "format": "hooksim-capability/1",
      "vessel": "<vessel name>", "lift": "<lift name>",
      "lift_config": {"crane_tip_ship_m": [x, y, z], "rope_length_m": l, "load_mass_kg": m},
      "criteria": [{"name": "relative", "limit_m_s": 0.2}, ...],
      "peak_period_s": [T_1, ...],                 # ascending, JONSWAP peak periods Tp [s]
      "encounter_angle_deg": [mu_1, ...],          # ascending in [0, 360): 0 = waves from astern,
                                                   # 90 = beam waves from starboard, 180 = head seas
      "limiting_hs_m": [[[...]]],                  # [criterion][period][angle] [m]; null where not found
      "notes": [[[...]]],                          # same shape: "" or e.g. "limit below 0.1 m"
      "provenance": {...}                          # command, seeds, duration_s, dt_s, date, hooksim version
    }

A cell with a note has no limit: "limit below 0.1 m" means the criterion fails even in the smallest sea
searched (treat as 0), "limit above 10 m" that it holds in the largest (treat as the search's upper end).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError, read_text
from hooksim_core.model.description import LiftConfig

FORMAT = "hooksim-capability/1"


@dataclass(frozen=True)
class CapabilityTable:
    """Limiting significant wave heights on a (criterion, peak period, encounter angle) grid.

    Attributes
    ----------
    criteria : tuple of (name, limit_m_s)
    peak_period_s : np.ndarray, shape (n_T,)
        Ascending peak periods Tp [s].
    encounter_angle_rad : np.ndarray, shape (n_mu,)
        Ascending encounter angles in [0, 2 pi) [rad] (convention of docs/conventions.md).
    limiting_hs_m : np.ndarray, shape (n_criteria, n_T, n_mu)
        Limiting Hs [m]; NaN where the search found none (see ``notes``).
    notes : tuple of tuple of tuple of str, shape (n_criteria, n_T, n_mu)
        "" or why a cell has no limit (empty tuple: no notes).
    vessel, lift : str
    lift_config : LiftConfig or None
        The lift configuration the table was computed for; None: the table holds for any.
    provenance : dict
    """

    criteria: tuple[tuple[str, float], ...]
    peak_period_s: npt.NDArray[np.float64]
    encounter_angle_rad: npt.NDArray[np.float64]
    limiting_hs_m: npt.NDArray[np.float64]
    notes: tuple = ()
    vessel: str = ""
    lift: str = ""
    lift_config: LiftConfig | None = None
    provenance: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = (len(self.criteria), len(self.peak_period_s), len(self.encounter_angle_rad))
        if self.limiting_hs_m.shape != n:
            raise InputError(
                f"capability table: limiting_hs_m has shape {self.limiting_hs_m.shape}, expected {n}"
            )
        if len(self.peak_period_s) == 0 or len(self.encounter_angle_rad) == 0 or not self.criteria:
            raise InputError("capability table: needs at least one criterion, period and encounter angle")
        if np.any(np.diff(self.peak_period_s) <= 0) or np.any(np.diff(self.encounter_angle_rad) <= 0):
            raise InputError("capability table: periods and encounter angles must be strictly ascending")
        mu = self.encounter_angle_rad
        if mu[0] < 0 or mu[-1] >= 2 * math.pi:
            raise InputError("capability table: encounter angles must lie in [0, 360) deg")

    def hs_limits(self, peak_period_s: float, encounter_angle_rad: float) -> npt.NDArray[np.float64] | None:
        """Limiting Hs [m] per criterion at one (Tp, mu), shape (n_criteria,).

        Linear in Tp, linear and periodic in mu (the angles are taken as covering the full circle).
        None when Tp lies outside the table's periods (no extrapolation: the advisor must not say GO).
        NaN where a neighbouring cell has no limit.
        """
        periods = self.peak_period_s
        if not (math.isfinite(peak_period_s) and periods[0] <= peak_period_s <= periods[-1]):
            return None
        i = min(int(np.searchsorted(periods, peak_period_s, side="right")) - 1, len(periods) - 2)
        i = max(i, 0)
        if len(periods) == 1:
            weights_t = [(0, 1.0)]
        else:
            ft = (peak_period_s - periods[i]) / (periods[i + 1] - periods[i])
            weights_t = [(i, 1.0 - ft), (i + 1, ft)]
        mu = np.mod(encounter_angle_rad, 2 * math.pi)
        angles = self.encounter_angle_rad
        extended = np.concatenate([angles, [angles[0] + 2 * math.pi]])
        j = int(np.searchsorted(extended, mu, side="right")) - 1
        if j < 0:  # below the first angle: between the last one (minus 2 pi) and the first
            j, mu = len(angles) - 1, mu + 2 * math.pi
        j = min(j, len(angles) - 1)
        fm = (mu - extended[j]) / (extended[j + 1] - extended[j])
        weights_m = [(j, 1.0 - fm), ((j + 1) % len(angles), fm)]
        result = np.zeros(len(self.criteria))
        for ti, wt in weights_t:
            for mi, wm in weights_m:
                if wt * wm != 0.0:
                    result += wt * wm * self.limiting_hs_m[:, ti, mi]
        return result

    def to_json(self) -> dict:
        limits = [
            [[None if math.isnan(v) else float(v) for v in row] for row in c] for c in self.limiting_hs_m
        ]
        notes = self.notes or np.full(self.limiting_hs_m.shape, "").tolist()
        return {
            "format": FORMAT,
            "vessel": self.vessel,
            "lift": self.lift,
            "lift_config": {} if self.lift_config is None else self.lift_config.to_dict(),
            "criteria": [{"name": n, "limit_m_s": lim} for n, lim in self.criteria],
            "peak_period_s": [float(t) for t in self.peak_period_s],
            "encounter_angle_deg": [math.degrees(float(m)) for m in self.encounter_angle_rad],
            "limiting_hs_m": limits,
            "notes": [[list(row) for row in c] for c in notes],  # [criterion][period][angle]
            "provenance": self.provenance,
        }


def write_capability_table(table: CapabilityTable, path: str | os.PathLike[str]) -> None:
    """Write ``table`` as a ``hooksim-capability/1`` JSON file."""
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(table.to_json(), handle, indent=1, allow_nan=False)
        handle.write("\n")


def read_capability_table(path: str | os.PathLike[str]) -> CapabilityTable:
    """Read and validate a ``hooksim-capability/1`` file; every problem is an InputError naming the file."""
    name = os.fspath(path)
    text = read_text(Path(name).read_bytes, name, "a capability table")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{name}: not a capability table (invalid JSON: {exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise InputError(f"{name}: format is {found!r}, expected {FORMAT!r}")
    try:
        criteria = tuple((str(c["name"]), float(c["limit_m_s"])) for c in data["criteria"])
        periods = np.array(data["peak_period_s"], dtype=float)
        angles = np.radians(np.array(data["encounter_angle_deg"], dtype=float))
        limits = np.array(
            [
                [[math.nan if v is None else float(v) for v in row] for row in c]
                for c in data["limiting_hs_m"]
            ],
            dtype=float,
        )
        notes = tuple(tuple(tuple(str(x) for x in row) for row in c) for c in data.get("notes", []))
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"{name}: malformed capability table ({type(exc).__name__}: {exc})") from None
    if not (np.all(np.isfinite(periods)) and np.all(np.isfinite(angles))):
        raise InputError(f"{name}: periods and angles must be finite numbers")
    if np.any(limits[np.isfinite(limits)] < 0):
        raise InputError(f"{name}: limiting_hs_m must be >= 0 [m]")
    try:
        config = data.get("lift_config") or None
        lift_config = None if config is None else LiftConfig.from_dict(config)
        return CapabilityTable(
            criteria=criteria,
            peak_period_s=periods,
            encounter_angle_rad=angles,
            limiting_hs_m=limits,
            notes=notes,
            vessel=str(data.get("vessel", "")),
            lift=str(data.get("lift", "")),
            lift_config=lift_config,
            provenance=dict(data.get("provenance", {})),
        )
    except InputError as exc:
        raise InputError(f"{name}: {exc}") from None
