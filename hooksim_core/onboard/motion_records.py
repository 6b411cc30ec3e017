"""Records of the ship's motions at its CG, as a motion reference unit (MRU) gives them: the input of the
wave estimator (:mod:`hooksim_core.onboard.wave_estimation`).

- :class:`MotionRecord`: time, heave, roll, pitch and yaw samples (SI, the numerics' angles: roll and pitch
  of the Z-Y-X decomposition of the ship's attitude, REP-103, which is how ``ship/pose`` carries them; yaw
  ENU, counter-clockwise from East).
- :class:`SensorNoise`: the MRU noise model (white noise and a constant bias per channel).
- :func:`simulated_motions`: records of the coupled simulation (the nonlinear roll and load, the linear
  heave and pitch of the same synthesis) with sensor noise: what the estimator's tests and benchmark
  measure it on.
- :func:`read_motions_csv`: a record from a CSV file (columns ``time_s, heave_m, roll_rad, pitch_rad,
  yaw_rad``).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import (
    DEFAULT_DT_S,
    I_HEAVE,
    I_PITCH,
    I_YAW,
    O_PHI,
    BatchState,
    CoupledModel,
    integrate_rows,
)
from hooksim_core.model.linear import static_equilibrium
from hooksim_core.waves.linear_response import LinearResponse
from hooksim_core.waves.sea_state import EarthSeaState
from hooksim_core.waves.seaway import TimeGrid
from hooksim_core.waves.synthesis import BatchSynthesis, inputs_from_signals

MOTION_COLUMNS = ("time_s", "heave_m", "roll_rad", "pitch_rad", "yaw_rad")
# Energy fraction of the spectrum left out of simulated motions.  Far below the analyses' DEFAULT_TAIL: a
# lightly damped roll resonance below the spectral peak turns the low-frequency tail (1e-3 of m0 at 10 s)
# into several per cent of the roll variance, and an estimator validated on motions without it would learn
# the synthesis's cut instead of the sea.
MOTION_TAIL = 1e-7
SYSTEM_SEED_STEP = 100_003  # the k-th wave system of a record draws from seed + k * this


@dataclass(frozen=True, eq=False)
class MotionRecord:
    """Samples of the ship's motion at its CG.

    Attributes
    ----------
    time_s : np.ndarray, shape (n,)
        Sample times [s] (any origin; the estimator checks order, gaps and repeats).
    heave_m : np.ndarray, shape (n,)
        Vertical position of the CG [m], up positive (any mean).
    roll_rad, pitch_rad : np.ndarray, shape (n,)
        Roll and pitch [rad] of the Z-Y-X decomposition (REP-103: roll positive starboard down, pitch
        positive bow down).
    yaw_rad : np.ndarray, shape (n,)
        Heading of the ship's x axis, ENU (REP-103) [rad], any branch (unwrapped by the estimator).
    """

    time_s: npt.NDArray[np.float64]
    heave_m: npt.NDArray[np.float64]
    roll_rad: npt.NDArray[np.float64]
    pitch_rad: npt.NDArray[np.float64]
    yaw_rad: npt.NDArray[np.float64]

    def __post_init__(self) -> None:
        arrays = [np.asarray(getattr(self, name), dtype=np.float64) for name in MOTION_COLUMNS]
        if any(a.ndim != 1 for a in arrays) or len({a.size for a in arrays}) != 1:
            raise InputError(
                "a motion record needs five 1-D columns of equal length: " + ", ".join(MOTION_COLUMNS)
            )
        for name, a in zip(MOTION_COLUMNS, arrays, strict=True):
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return int(self.time_s.size)

    def between(self, start_s: float, end_s: float) -> MotionRecord:
        """The samples with start_s <= t < end_s [s]."""
        keep = (self.time_s >= start_s) & (self.time_s < end_s)
        return MotionRecord(*(getattr(self, name)[keep] for name in MOTION_COLUMNS))


@dataclass(frozen=True)
class SensorNoise:
    """An MRU's measurement errors, added by :func:`simulated_motions` and expected by the estimator.

    White noise with these standard deviations on every sample, plus a constant bias (a mounting or
    calibration offset, which the estimator's detrending removes).  The defaults are a modest MRU's: 5 cm
    heave, 0.01 deg roll and pitch.

    Attributes
    ----------
    heave_m, roll_rad, pitch_rad : float
        Standard deviations of the white noise [m, rad, rad], >= 0.
    roll_bias_rad, pitch_bias_rad : float
        Constant offsets [rad].
    """

    heave_m: float = 0.05
    roll_rad: float = math.radians(0.01)
    pitch_rad: float = math.radians(0.01)
    roll_bias_rad: float = math.radians(0.05)
    pitch_bias_rad: float = math.radians(-0.03)

    @property
    def std(self) -> npt.NDArray[np.float64]:
        """White-noise standard deviations of (heave, roll, pitch) [m, rad, rad], shape (3,)."""
        return np.array([self.heave_m, self.roll_rad, self.pitch_rad])


NO_NOISE = SensorNoise(0.0, 0.0, 0.0, 0.0, 0.0)


def simulated_motions(
    model: CoupledModel,
    response: LinearResponse,
    sea_state: EarthSeaState | Sequence[EarthSeaState],
    ship_yaw_rad: float,
    duration_s: float,
    seeds: Sequence[int],
    noise: SensorNoise = SensorNoise(),
    dt_s: float = DEFAULT_DT_S / 2,
    warmup_s: float = 900.0,
    noise_seed: int = 0,
) -> list[MotionRecord]:
    """MRU records of the ship in ``sea_state`` (one, or several systems, e.g. a wind sea and a swell, whose
    waves add), one record per seed: heave and pitch from the linear response, roll from the coupled
    (nonlinear) ship-and-load integration, yaw = ``ship_yaw_rad`` [rad] plus the yaw motion, sampled every
    ``dt_s`` [s] for ``duration_s`` [s] after a ``warmup_s`` start from rest (long: a lightly damped roll
    takes minutes to forget its start).

    All seeds are integrated together (one batch).  ``noise`` is added with its own random stream
    (``noise_seed`` and the seed).
    """
    systems = [sea_state] if isinstance(sea_state, EarthSeaState) else list(sea_state)
    seas = [sea for sea in (system.ship_frame(ship_yaw_rad) for system in systems) if sea is not None]
    if not seas:
        raise InputError("simulated motions need waves: some Hs must be > 0 m")
    warm_steps = math.ceil(warmup_s / dt_s)
    keep_steps = max(1, int(round(duration_s / dt_s)))
    grid = TimeGrid.for_duration((warm_steps + keep_steps) * dt_s, dt_s)
    realisations = [int(s) for s in seeds]
    length = model.vessel.length_pp_m
    per_seed = []
    for seed in realisations:
        # The systems' linear signals add (the equivalent wave's too, before it becomes a height and a crest).
        signals = sum(
            BatchSynthesis(
                response, sea, length, seed + SYSTEM_SEED_STEP * k, grid, tail=MOTION_TAIL
            ).signals([0])
            for k, sea in enumerate(seas)
        )
        inputs, _ = inputs_from_signals(np.asarray(signals), length, elevation=False)
        per_seed.append(inputs[:, :, 0].T)
    series = np.ascontiguousarray(np.stack(per_seed))
    rows = np.arange(len(realisations))
    y0 = np.zeros(6)
    y0[:3] = static_equilibrium(model)
    state = BatchState.start(np.tile(y0, (len(rows), 1)))
    if warm_steps:
        integrate_rows(model, series, rows, 0, warm_steps, dt_s, state)
    outputs = integrate_rows(model, series, rows, 2 * warm_steps, keep_steps, dt_s, state, record=True)
    assert outputs is not None  # record=True
    samples = 2 * (warm_steps + np.arange(keep_steps))  # output j is the state at step warm + j
    time_s = np.arange(keep_steps, dtype=np.float64) * dt_s
    records = []
    for lane, seed in enumerate(realisations):
        rng = np.random.default_rng([noise_seed, seed, 0x4D5255])  # "MRU"
        white = rng.standard_normal((3, keep_steps)) * noise.std[:, None]
        records.append(
            MotionRecord(
                time_s=time_s,
                heave_m=series[lane, I_HEAVE, samples] + white[0],
                roll_rad=outputs[lane, :, O_PHI] + noise.roll_bias_rad + white[1],
                pitch_rad=series[lane, I_PITCH, samples] + noise.pitch_bias_rad + white[2],
                yaw_rad=ship_yaw_rad + series[lane, I_YAW, samples],
            )
        )
    return records


def read_motions_csv(path: str | Path) -> MotionRecord:
    """A record from a CSV file with a header row naming at least the columns ``MOTION_COLUMNS`` (SI units:
    s, m, rad); other columns are ignored.  One-line InputError for a missing file, column or number."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as exc:
        raise InputError(f"cannot read motions {path}: {exc.strerror or exc}") from None
    if not rows:
        raise InputError(
            f"{path}: no samples (a header row {','.join(MOTION_COLUMNS)} and one row per sample)"
        )
    missing = [c for c in MOTION_COLUMNS if c not in rows[0]]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)} (need {', '.join(MOTION_COLUMNS)})")
    columns = []
    for name in MOTION_COLUMNS:
        try:
            columns.append(np.array([float(r[name]) for r in rows]))
        except (TypeError, ValueError):
            raise InputError(f"{path}: column {name} has a value that is not a number") from None
    return MotionRecord(*columns)
