"""The sea state over a log of the ship's motions (``hooksim estimate``): windows of ``window_s`` ending
every ``step_s``, each estimated by :func:`~hooksim_core.onboard.wave_estimation.estimate_sea_state` for the
lift in force, and compared with the true sea state where the log has it (a simulator's ``sea_state/true``).

- :func:`window_ends`: the window ends of a log, from the first full window to the end;
- :func:`estimate_log`: one :class:`WindowEstimate` per window;
- :func:`window_summary` (JSON-ready, SI), :func:`window_line` (one line of text), :func:`plot_estimates`.

Directions: ENU "from" [rad] (REP-103, counter-clockwise from East, what ``hooksim_msgs/SeaState`` carries)
and, for people, nautical "from" [deg] (clockwise from North, 0 .. 360).
"""

from __future__ import annotations

import bisect
import datetime
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.description import LiftConfig
from hooksim_core.model.dynamics import CoupledModel
from hooksim_core.onboard.motion_records import MotionRecord
from hooksim_core.onboard.wave_estimation import EstimatorSettings, WaveEstimate, estimate_sea_state
from hooksim_core.waves.headings import wrap_pi
from hooksim_core.waves.linear_response import LinearResponse
from hooksim_core.waves.sea_state import EarthSeaState, Uncertainty

LIFT_FROM_LOG = "lift/config"  # WindowEstimate.lift_source: the configuration the log holds
LIFT_DEFAULT = "default"  # ... or the vessel's default lift (the log holds none yet)
ERROR_KEYS = ("hs_percent", "tp_percent", "direction_deg")  # truth_errors' keys


@dataclass(frozen=True)
class StampedLift:
    """A lift configuration from the log, in force from ``stamp_s`` [s] on."""

    stamp_s: float
    config: LiftConfig


@dataclass(frozen=True, eq=False)
class WindowEstimate:
    """The estimate of one window [start_s, end_s) of the log.

    Attributes
    ----------
    start_s, end_s : float
        The window [s], on the log's clock.
    samples : int
        Motion samples in the window [-].
    lift : LiftConfig
        The lift the estimate's model has; ``lift_source`` says where it comes from (``LIFT_FROM_LOG`` or
        ``LIFT_DEFAULT``).
    estimate : WaveEstimate
    truth : EarthSeaState or None
        The true sea state in force at ``end_s`` (None: the log has none).
    """

    start_s: float
    end_s: float
    samples: int
    lift: LiftConfig
    lift_source: str
    estimate: WaveEstimate
    truth: EarthSeaState | None = None


def window_ends(time_s: npt.NDArray[np.float64], window_s: float, step_s: float) -> npt.NDArray[np.float64]:
    """The ends [s] of windows of ``window_s`` [s] every ``step_s`` [s]: the first where the first full
    window ends, the last at or before the log's end (its last stamp plus one sample interval).
    InputError when the log is shorter than one window."""
    finite = np.sort(time_s[np.isfinite(time_s)])
    if finite.size < 2:
        raise InputError(f"the log has {finite.size} sample(s) with a finite stamp: nothing to estimate")
    interval = float(np.median(np.diff(finite)))
    span = float(finite[-1] - finite[0]) + interval
    if window_s > span * (1.0 + 1e-9):
        raise InputError(
            f"a window of {window_s:g} s is longer than the log ({span:.0f} s of samples): "
            "choose a shorter window"
        )
    n = math.floor((span - window_s) / step_s * (1.0 + 1e-9)) + 1
    return finite[0] + window_s + step_s * np.arange(n)


def lift_in_force(lifts: Sequence[StampedLift], start_s: float, end_s: float) -> StampedLift | None:
    """The configuration in force at the window's start (the last stamped at or before ``start_s``), else
    the first that arrives inside the window (a log that starts with the lift published just after the
    first pose), else None.  ``lifts`` in stamp order."""
    stamps = [lift.stamp_s for lift in lifts]
    before = bisect.bisect_right(stamps, start_s)
    if before:
        return lifts[before - 1]
    if lifts and stamps[0] < end_s:
        return lifts[0]
    return None


def truth_at(truths: Sequence[EarthSeaState], time_s: float) -> EarthSeaState | None:
    """The last of ``truths`` (in stamp order) stamped at or before ``time_s`` [s], None if none is."""
    at = bisect.bisect_right([sea.stamp_s for sea in truths], time_s)
    return truths[at - 1] if at else None


def estimate_log(
    record: MotionRecord,
    ends_s: npt.NDArray[np.float64],
    window_s: float,
    model_of: Callable[[LiftConfig], CoupledModel],
    response: LinearResponse,
    default_lift: LiftConfig,
    lifts: Sequence[StampedLift] = (),
    truths: Sequence[EarthSeaState] = (),
    settings: EstimatorSettings | None = None,
    progress: Callable[[float], None] | None = None,
) -> list[WindowEstimate]:
    """One estimate per window [end - window_s, end) of ``record`` (``ends_s`` [s], from
    :func:`window_ends`), with the model of the lift in force (:func:`lift_in_force` of ``lifts``, else
    ``default_lift``) and the truth at the window's end (:func:`truth_at`).  ``model_of`` is called once
    per distinct configuration; ``progress`` with the fraction done."""
    models: dict[LiftConfig, CoupledModel] = {}
    results = []
    for i, end in enumerate(ends_s):
        start = float(end) - window_s
        stamped = lift_in_force(lifts, start, float(end))
        config = default_lift if stamped is None else stamped.config
        if config not in models:
            models[config] = model_of(config)
        window = record.between(start, float(end))
        results.append(
            WindowEstimate(
                start_s=start,
                end_s=float(end),
                samples=len(window),
                lift=config,
                lift_source=LIFT_DEFAULT if stamped is None else LIFT_FROM_LOG,
                estimate=estimate_sea_state(window, models[config], response, settings),
                truth=truth_at(truths, float(end)),
            )
        )
        if progress is not None:
            progress((i + 1) / len(ends_s))
    return results


# ------------------------------------------------------------------------------------------ reporting


def nautical_from_deg(direction_from_rad: float) -> float:
    """The nautical "from" direction [deg], clockwise from North in [0, 360), of an ENU "from" [rad]."""
    return math.degrees(math.pi / 2.0 - direction_from_rad) % 360.0


def truth_errors(estimate: EarthSeaState, truth: EarthSeaState) -> dict[str, float]:
    """Estimate minus truth: Hs and Tp [% of the truth], the mean direction [deg] (wrapped to +-180)."""
    return {
        "hs_percent": 100.0 * (estimate.hs_m - truth.hs_m) / truth.hs_m if truth.hs_m > 0 else math.nan,
        "tp_percent": 100.0 * (estimate.tp_s - truth.tp_s) / truth.tp_s,
        "direction_deg": math.degrees(wrap_pi(estimate.direction_from_rad - truth.direction_from_rad)),
    }


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _sea_fields(sea: EarthSeaState, sigma: Uncertainty | None) -> dict[str, Any]:
    fields: dict[str, Any] = {
        "hs_m": sea.hs_m,
        "tp_s": sea.tp_s,
        "direction_from_rad": wrap_pi(sea.direction_from_rad),
        "direction_from_deg": math.degrees(wrap_pi(sea.direction_from_rad)),
        "nautical_from_deg": nautical_from_deg(sea.direction_from_rad),
        "spreading_exponent": sea.spreading_exponent,
        "gamma": sea.gamma,
    }
    if sigma is not None:
        fields["sigma"] = {
            "hs_m": sigma.hs_m,
            "tp_s": sigma.tp_s,
            "direction_rad": sigma.direction_rad,
            "direction_deg": math.degrees(sigma.direction_rad),
            "spreading_exponent": sigma.spreading_exponent,
            "gamma": sigma.gamma,
        }
    return _json_ready(fields)


def _json_ready(value: Any) -> Any:
    """NaN and inf as None (JSON has no NaN), recursively."""
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, float):
        return _finite_or_none(value)
    return value


def window_summary(window: WindowEstimate) -> dict[str, Any]:
    """The window's estimate as JSON-ready SI fields: ``time_s`` (the window's end), ``start_s``,
    ``samples``, ``quality``, ``usable``, ``reason``, ``misfit``, ``mean_yaw_rad``, ``estimate`` (Hs, Tp,
    directions, s, gamma and their ``sigma``; None when refused), ``systems`` (each fitted wave system
    when there are two), ``lift`` (the configuration and its ``source``), ``truth`` and ``error`` (None
    without a truth)."""
    estimate = window.estimate
    sea = estimate.sea_state
    summary: dict[str, Any] = {
        "time_s": window.end_s,
        "start_s": window.start_s,
        "samples": window.samples,
        "quality": estimate.quality,
        "usable": estimate.usable,
        "reason": estimate.reason,
        "misfit": _finite_or_none(estimate.misfit),
        "mean_yaw_rad": _finite_or_none(estimate.mean_yaw_rad),
        "estimate": None if sea is None else _sea_fields(sea, estimate.uncertainty),
        "systems": [_sea_fields(s, s.uncertainty) for s in estimate.systems]
        if len(estimate.systems) > 1
        else [],
        "lift": {**window.lift.to_dict(), "source": window.lift_source},
        "truth": None if window.truth is None else _sea_fields(window.truth, None),
        "error": None
        if window.truth is None or sea is None
        else _json_ready(truth_errors(sea, window.truth)),
    }
    return summary


DATE_CLOCK_S = 10 * 365 * 86400.0  # stamps from here on (1980) are dates: before, a simulation clock


def clock_text(t_s: float) -> str:
    """A stamp for people: ``2026-12-17 08:18:45Z`` for a date (UTC), ``6200 s`` for a simulation clock."""
    if t_s < DATE_CLOCK_S:
        return f"{t_s:.0f} s"
    return f"{datetime.datetime.fromtimestamp(t_s, tz=datetime.UTC):%Y-%m-%d %H:%M:%S}Z"


def window_line(window: WindowEstimate) -> str:
    """One line of text: the window's end (:func:`clock_text`), the quality, and the estimate with its
    standard deviations (or the reason there is none), then the truth and the errors where the log has a
    truth."""
    estimate = window.estimate
    sea, sigma = estimate.sea_state, estimate.uncertainty
    head = f"{clock_text(window.end_s):>11}  {estimate.quality:<9}"
    if sea is None or sigma is None:
        return f"{head}  {estimate.reason}"
    line = (
        f"{head}  Hs {sea.hs_m:5.2f} +- {sigma.hs_m:4.2f} m  Tp {sea.tp_s:5.1f} +- {sigma.tp_s:4.2f} s  "
        f"from {nautical_from_deg(sea.direction_from_rad):3.0f} +- {math.degrees(sigma.direction_rad):2.0f} "
        f"deg N ({math.degrees(wrap_pi(sea.direction_from_rad)):4.0f} ENU)  "
        f"s {sea.spreading_exponent:4.1f} +- {sigma.spreading_exponent:3.1f}  "
        f"gamma {sea.gamma:3.1f} +- {sigma.gamma:3.1f}  misfit {estimate.misfit:.2f}"
    )
    if window.truth is not None:
        truth, error = window.truth, truth_errors(sea, window.truth)
        line += (
            f"  | truth Hs {truth.hs_m:.2f} m Tp {truth.tp_s:.1f} s from "
            f"{nautical_from_deg(truth.direction_from_rad):3.0f} deg N: dHs {error['hs_percent']:+.1f} % "
            f"dTp {error['tp_percent']:+.1f} % ddir {error['direction_deg']:+.0f} deg"
        )
    return line


# ------------------------------------------------------------------------------------------ the plot

_SPECTRUM_PANELS = (  # (channel index, title, unit of the density, factor from SI)
    (0, "heave", "m$^2$ s/rad", 1.0),
    (1, "roll", "deg$^2$ s/rad", math.degrees(1.0) ** 2),
    (2, "pitch", "deg$^2$ s/rad", math.degrees(1.0) ** 2),
)


def plot_estimates(
    path: str | os.PathLike[str],
    windows: Sequence[WindowEstimate],
    spectra_of: WindowEstimate | None,
    title: str,
) -> None:
    """Write a PNG: (top) the measured and fitted auto-spectra of heave, roll and pitch of ``spectra_of``;
    (below) Hs, Tp and the nautical "from" direction of every window against time with their +-2 sigma
    bands, and the truth where the log has it.  Windows without numbers are marked on the time axis."""
    from matplotlib.gridspec import GridSpec

    from hooksim_core.analyses.plots import pyplot, save_figure

    plt = pyplot()
    fig = plt.figure(figsize=(13, 12), layout="constrained")
    grid = GridSpec(4, 3, figure=fig, height_ratios=(1.1, 1, 1, 1))
    fig.suptitle(title)
    spectra = None if spectra_of is None else spectra_of.estimate.spectra
    for column, (channel, name, unit, factor) in enumerate(_SPECTRUM_PANELS):
        ax = fig.add_subplot(grid[0, column])
        if spectra is None or spectra_of is None:
            if column == 1:
                ax.text(0.5, 0.5, "no window has spectra", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        omega = spectra.omega_rad_s
        ax.plot(
            omega, factor * spectra.measured[:, channel, channel].real, "o-", ms=3, lw=1, label="measured"
        )
        ax.plot(omega, factor * spectra.fitted[:, channel, channel].real, lw=2, label="fitted")
        ax.set_title(f"{name}, window ending {clock_text(spectra_of.end_s)}")
        ax.set_xlabel("frequency $\\omega$ [rad/s]")
        ax.set_ylabel(f"auto-spectrum [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right")

    # The time axis: the log's clock, or for dates minutes from the first window's start.
    origin = windows[0].start_s if windows and windows[0].start_s >= DATE_CLOCK_S else 0.0
    unit_s, time_label = (60.0, f"min after {clock_text(origin)}") if origin else (1.0, "s")

    def axis_time(w: WindowEstimate) -> float:
        return (w.end_s - origin) / unit_s

    time_s = np.array([axis_time(w) for w in windows])
    with_numbers = [
        w for w in windows if w.estimate.sea_state is not None and w.estimate.uncertainty is not None
    ]
    t = np.array([axis_time(w) for w in with_numbers])
    usable = np.array([w.estimate.usable for w in with_numbers], dtype=bool)
    truths = [w for w in windows if w.truth is not None]
    t_truth = np.array([axis_time(w) for w in truths])

    def values(get: Callable[[EarthSeaState], float], of: Sequence[WindowEstimate], truth: bool) -> Any:
        return np.array([get(w.truth if truth else w.estimate.sea_state) for w in of])  # type: ignore[arg-type]

    def unwrapped_deg(direction: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return np.degrees(np.unwrap(np.radians(direction)))

    rows = (
        ("Hs [m]", lambda s: s.hs_m, lambda u: u.hs_m, False),
        ("Tp [s]", lambda s: s.tp_s, lambda u: u.tp_s, False),
        (
            'direction "from" [deg, nautical:\nclockwise from North]',
            lambda s: nautical_from_deg(s.direction_from_rad),
            lambda u: math.degrees(u.direction_rad),
            True,
        ),
    )
    axes: list[Any] = []
    for row, (label, value, sigma, angle) in enumerate(rows, start=1):
        ax = fig.add_subplot(grid[row, :], sharex=axes[0] if axes else None)
        axes.append(ax)
        if with_numbers:
            y = values(value, with_numbers, False)
            s = np.array([sigma(w.estimate.uncertainty) for w in with_numbers])
            if angle:
                y = unwrapped_deg(y)
            ax.fill_between(t, y - 2 * s, y + 2 * s, alpha=0.25, color="C0", lw=0, label="estimate +-2 sigma")
            ax.plot(t, y, ".-", color="C0", lw=1.5, ms=5, label="estimate")
            if not usable.all():
                ax.plot(t[~usable], y[~usable], "o", mfc="none", color="C3", ms=7, label="flagged (misfit)")
        if truths:
            y_truth = values(value, truths, True)
            if angle:
                y_truth = unwrapped_deg(y_truth)
                if with_numbers:  # the truth on the same branch as the estimates
                    y_truth += 360.0 * np.round((np.median(y) - np.median(y_truth)) / 360.0)
            ax.plot(t_truth, y_truth, "--", color="k", lw=1.5, label="truth (sea_state/true)")
        refused = [axis_time(w) for w in windows if w.estimate.sea_state is None]
        if refused:
            ax.plot(
                refused,
                np.zeros(len(refused)),
                "x",
                color="C3",
                transform=ax.get_xaxis_transform(),
                clip_on=False,
                label="no estimate",
            )
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if row == 1:
            ax.legend(loc="upper left", ncols=5, fontsize="small")
    axes[-1].set_xlabel(f"end of the window [{time_label}]")
    if time_s.size:
        pad = max(1.0 / unit_s, 0.02 * float(np.ptp(time_s)))
        axes[-1].set_xlim(float(time_s.min()) - pad, float(time_s.max()) + pad)
    save_figure(fig, path)
