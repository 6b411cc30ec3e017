"""Sea-state scenarios and a wave-radar measurement model (noise, bias, latency, dropouts); no ROS.

The ROS sea-state source (``hooksim_ros/nodes/sea_state.py``) publishes ``sea_state/estimate`` from a
:class:`Scenario` or from the simulator's true sea state, passed through :class:`RadarModel` and a
:class:`DelayLine`.

Scenario file format (CSV, UTF-8; ``#`` starts a comment; a header line names the columns)::

    time_s, hs_m, tp_s, direction_from_enu_deg[, spreading_exponent][, jonswap_gamma]
    0,      0.8,  7.0,  -75
    3600,   1.7,  8.2,  -75

- ``time_s``: time since the start of the scenario [s], strictly ascending, first row at 0.
- ``hs_m``: significant wave height [m] >= 0; ``tp_s``: peak period [s] > 0.
- ``direction_from_enu_deg``: mean direction the waves come FROM [deg], ENU (REP-103): counter-clockwise
  from East (from the South = -90).
- ``spreading_exponent`` (cos-2s, default 10) and ``jonswap_gamma`` (default 3.3), optional.

Between rows the values are linear in time (the direction along the shorter arc); before the first row
and after the last the first and last rows hold.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections import deque
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError, read_text
from hooksim_core.waves.headings import wrap_pi
from hooksim_core.waves.sea_state import ONBOARD_GAMMA, ONBOARD_SPREADING_EXPONENT, EarthSeaState

REQUIRED_COLUMNS = ("time_s", "hs_m", "tp_s", "direction_from_enu_deg")
OPTIONAL_COLUMNS = ("spreading_exponent", "jonswap_gamma")
T = TypeVar("T")

# The built-in demo: two hours in which a wind sea from the south-south-east builds up from 0.8 m to 3.0 m
# and lengthens from Tp 7 to 9.6 s, veering a little.  For a ship heading East (yaw 0) the waves meet it
# about 15 deg forward of the starboard beam (encounter angle about 105 deg).
DEMO_SCENARIO_CSV = """\
# hooksim demo scenario: the weather builds up over two hours (hooksim_core.onboard.sea_state_source)
time_s, hs_m, tp_s, direction_from_enu_deg, spreading_exponent, jonswap_gamma
0,      0.8,  7.0,  -80, 10, 3.3
1800,   1.2,  7.5,  -78, 10, 3.3
3600,   1.7,  8.2,  -75, 10, 3.3
4500,   2.1,  8.6,  -74, 10, 3.3
5400,   2.5,  9.0,  -72, 10, 3.3
7200,   3.0,  9.6,  -70, 10, 3.3
"""


@dataclass(frozen=True)
class Scenario:
    """A sea state over time (rows of the scenario file; see the module docstring).

    Attributes
    ----------
    name : str
    time_s : np.ndarray, shape (n,)
        Strictly ascending times from the scenario start [s], time_s[0] = 0.
    hs_m, tp_s : np.ndarray, shape (n,)
    direction_from_rad : np.ndarray, shape (n,)
        Unwrapped (consecutive rows differ by at most pi) [rad].
    spreading_exponent, gamma : np.ndarray, shape (n,)
        The columns ``spreading_exponent`` and ``jonswap_gamma``.
    """

    name: str
    time_s: npt.NDArray[np.float64]
    hs_m: npt.NDArray[np.float64]
    tp_s: npt.NDArray[np.float64]
    direction_from_rad: npt.NDArray[np.float64]
    spreading_exponent: npt.NDArray[np.float64]
    gamma: npt.NDArray[np.float64]

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def at(self, t_s: float) -> EarthSeaState:
        """The sea state ``t_s`` seconds after the scenario start (not stamped)."""

        def interp(values: npt.NDArray[np.float64]) -> float:
            return float(np.interp(t_s, self.time_s, values))

        return EarthSeaState(
            hs_m=interp(self.hs_m),
            tp_s=interp(self.tp_s),
            direction_from_rad=wrap_pi(interp(self.direction_from_rad)),
            spreading_exponent=interp(self.spreading_exponent),
            gamma=interp(self.gamma),
        )


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """A :class:`Scenario` from the CSV text of a scenario file; InputError naming ``source``, line and
    column for anything wrong."""
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())]
    rows = [(n, line.split("#", 1)[0]) for n, line in lines]
    rows = [(n, line) for n, line in rows if line.strip()]
    if not rows:
        raise InputError(f"{source}: empty scenario (expected a header line {', '.join(REQUIRED_COLUMNS)})")
    header_line, header_text = rows[0]
    header = [h.strip() for h in next(csv.reader(io.StringIO(header_text)))]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    unknown = [c for c in header if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if missing or unknown:
        raise InputError(
            f"{source}:{header_line}: header must name {', '.join(REQUIRED_COLUMNS)} "
            f"(optional: {', '.join(OPTIONAL_COLUMNS)}); "
            f"missing {missing or 'none'}, unknown {unknown or 'none'}"
        )
    columns: dict[str, list[float]] = {c: [] for c in header}
    for n, line in rows[1:]:
        cells = [c.strip() for c in next(csv.reader(io.StringIO(line)))]
        if len(cells) != len(header):
            raise InputError(
                f"{source}:{n}: {len(cells)} values, expected {len(header)} ({', '.join(header)})"
            )
        for name, cell in zip(header, cells, strict=True):
            try:
                value = float(cell)
            except ValueError:
                raise InputError(f"{source}:{n}: {name} = {cell!r} is not a number") from None
            if not math.isfinite(value):
                raise InputError(f"{source}:{n}: {name} = {cell!r} must be finite")
            columns[name].append(value)
    if not columns["time_s"]:
        raise InputError(f"{source}: no rows after the header")
    t = np.array(columns["time_s"])
    checks = (
        ("time_s", t[0] == 0.0, "the first row must be at time_s = 0"),
        ("time_s", bool(np.all(np.diff(t) > 0)), "time_s must be strictly ascending"),
        ("hs_m", min(columns["hs_m"]) >= 0.0, "hs_m must be >= 0 [m]"),
        ("tp_s", min(columns["tp_s"]) > 0.0, "tp_s must be > 0 [s]"),
        ("spreading_exponent", min(columns.get("spreading_exponent", [1.0])) >= 0.0, "must be >= 0"),
        ("jonswap_gamma", min(columns.get("jonswap_gamma", [1.0])) >= 1.0, "must be >= 1"),
    )
    for name, ok, why in checks:
        if not ok:
            raise InputError(f"{source}: {name}: {why}")
    direction = np.unwrap(np.radians(columns["direction_from_enu_deg"]))
    n = len(t)
    return Scenario(
        name=os.path.basename(source),
        time_s=t,
        hs_m=np.array(columns["hs_m"]),
        tp_s=np.array(columns["tp_s"]),
        direction_from_rad=direction,
        spreading_exponent=np.array(columns.get("spreading_exponent", [ONBOARD_SPREADING_EXPONENT] * n)),
        gamma=np.array(columns.get("jonswap_gamma", [ONBOARD_GAMMA] * n)),
    )


def read_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario CSV file (module docstring)."""
    name = os.fspath(path)
    return parse_scenario(read_text(Path(name).read_bytes, name, "a scenario file"), name)


def demo_scenario() -> Scenario:
    """The built-in two-hour demo scenario (``DEMO_SCENARIO_CSV``)."""
    return parse_scenario(DEMO_SCENARIO_CSV, "demo")


def load_scenario(name: str) -> Scenario:
    """``"demo"`` (or ``""``) for the built-in scenario, else a scenario file path."""
    return demo_scenario() if name in ("", "demo") else read_scenario(name)


@dataclass(frozen=True)
class RadarModel:
    """Errors of a wave radar's sea-state estimate.

    Attributes
    ----------
    hs_noise_fraction : float
        Standard deviation of the Hs error as a fraction of Hs [-], >= 0.
    tp_noise_s : float
        Standard deviation of the Tp error [s], >= 0.
    direction_noise_rad : float
        Standard deviation of the direction error [rad], >= 0.
    hs_bias_m, tp_bias_s, direction_bias_rad : float
        Constant errors added [m, s, rad].
    dropout_probability : float
        Probability that an estimate is lost [-], in [0, 1].
    """

    hs_noise_fraction: float = 0.0
    tp_noise_s: float = 0.0
    direction_noise_rad: float = 0.0
    hs_bias_m: float = 0.0
    tp_bias_s: float = 0.0
    direction_bias_rad: float = 0.0
    dropout_probability: float = 0.0

    def __post_init__(self) -> None:
        for name in ("hs_noise_fraction", "tp_noise_s", "direction_noise_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InputError(f"radar model: {name} must be finite and >= 0, got {value!r}")
        for name in ("hs_bias_m", "tp_bias_s", "direction_bias_rad"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"radar model: {name} must be finite, got {getattr(self, name)!r}")
        if not 0.0 <= self.dropout_probability <= 1.0:
            raise InputError(
                f"radar model: dropout_probability must be in [0, 1], got {self.dropout_probability!r}"
            )

    def measure(self, true: EarthSeaState, rng: np.random.Generator) -> EarthSeaState | None:
        """One estimate of ``true``; None when it drops out.  Hs is kept >= 0 and Tp >= 0.1 s (a radar does
        not report impossible values; invalid estimates are tested by publishing them directly)."""
        if self.dropout_probability > 0.0 and rng.random() < self.dropout_probability:
            return None
        e_hs, e_tp, e_dir = rng.standard_normal(3)
        hs = true.hs_m * (1.0 + self.hs_noise_fraction * e_hs) + self.hs_bias_m
        tp = true.tp_s + self.tp_noise_s * e_tp + self.tp_bias_s
        direction = true.direction_from_rad + self.direction_noise_rad * e_dir + self.direction_bias_rad
        return replace(true, hs_m=max(hs, 0.0), tp_s=max(tp, 0.1), direction_from_rad=wrap_pi(direction))


class DelayLine(Generic[T]):
    """Holds values (of type T) for ``latency_s`` before they come out (first in, first out).

    ``push(t, value)`` at time t; ``pop_due(now)`` returns the (t, value) pairs with t + latency <= now.
    """

    def __init__(self, latency_s: float) -> None:
        if not (math.isfinite(latency_s) and latency_s >= 0.0):
            raise InputError(f"latency must be finite and >= 0 s, got {latency_s!r}")
        self.latency_s = float(latency_s)
        self._queue: deque[tuple[float, T]] = deque()

    def __len__(self) -> int:
        return len(self._queue)

    def push(self, t_s: float, value: T) -> None:
        self._queue.append((t_s, value))

    def pop_due(self, now_s: float) -> list[tuple[float, T]]:
        out = []
        while self._queue and self._queue[0][0] + self.latency_s <= now_s:
            out.append(self._queue.popleft())
        return out
