"""The capability advisor's decisions (hooksim_core.onboard.advisor), table-driven, without ROS."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.errors import InputError
from hooksim_core.model.description import LiftConfig
from hooksim_core.onboard.advisor import (
    GO,
    NO_GO,
    UNKNOWN,
    AdvisorSettings,
    PendingEstimates,
    advise,
    limits_over_angles,
    prepare_table,
)
from hooksim_core.waves.headings import encounter_angle_rad
from hooksim_core.waves.sea_state import EarthSeaState, Uncertainty

D = math.radians
NOW = 10_000.0
# Ship heading East (yaw 0): waves from the West (180 deg ENU) are following seas (mu = 0), from the South
# (-90) beam seas from starboard (mu = 90), from the East (0) head seas (mu = 180).
FROM_FOR_MU = {0: 180.0, 90: -90.0, 180: 0.0, 270: 90.0}


def make_table() -> CapabilityTable:
    """Two criteria, Tp 6/8/10 s, mu 0/90/180/270 deg.

    relative: 3.0 m following, 2.0 m beam from starboard, 2.5 m head, 2.2 m beam from port (all periods),
              but at Tp 10 s beam from port "limit below 0.1 m".
    absolute: 3.5 m everywhere except "limit above 10 m" at Tp 6 s following, and a cell with no limit and
              no note at Tp 10 s head seas.
    """
    periods = np.array([6.0, 8.0, 10.0])
    angles = np.radians([0.0, 90.0, 180.0, 270.0])
    relative = np.tile([3.0, 2.0, 2.5, 2.2], (3, 1))
    absolute = np.full((3, 4), 3.5)
    notes = [[[""] * 4 for _ in range(3)] for _ in range(2)]
    relative[2, 3] = math.nan
    notes[0][2][3] = "limit below 0.1 m"
    absolute[0, 0] = math.nan
    notes[1][0][0] = "limit above 10 m"
    absolute[2, 2] = math.nan
    return CapabilityTable(
        criteria=(("relative", 0.2), ("absolute", 0.2)),
        peak_period_s=periods,
        encounter_angle_rad=angles,
        limiting_hs_m=np.stack([relative, absolute]),
        notes=tuple(tuple(tuple(row) for row in c) for c in notes),
    )


PREPARED = prepare_table(make_table())


def estimate(
    hs: float = 1.0,
    tp: float = 8.0,
    mu_deg: int = 90,
    age_s: float = 10.0,
    sigma_hs: float | None = None,
    quality: str = "ok",
) -> EarthSeaState:
    """An estimate; ``sigma_hs`` [m]: its Hs standard deviation (None: no uncertainty given)."""
    nan = math.nan
    uncertainty = None if sigma_hs is None else Uncertainty(sigma_hs, 0.1, 0.05, nan, nan)
    return EarthSeaState(
        hs, tp, D(FROM_FOR_MU[mu_deg]), stamp_s=NOW - age_s, uncertainty=uncertainty, quality=quality
    )


# (id, estimate, previous status, settings, expected status, governing criterion, words in the reason)
CASES = [
    ("within", estimate(1.0), UNKNOWN, {}, GO, "relative", ["GO: Hs 1.00 m within limit 2.00 m"]),
    ("above", estimate(2.4), GO, {}, NO_GO, "relative", ["exceeds limit 2.00 m", "criterion 'relative'"]),
    ("head-seas", estimate(2.3, mu_deg=180), UNKNOWN, {}, GO, "relative", ["limit 2.50 m"]),
    ("stale", estimate(1.0, age_s=301.0), GO, {}, UNKNOWN, "", ["stale", "301 s old", "limit 300 s"]),
    ("stale-param", estimate(1.0, age_s=61.0), GO, {"stale_after_s": 60.0}, UNKNOWN, "", ["stale"]),
    ("fresh-enough", estimate(1.0, age_s=299.0), GO, {}, GO, "relative", []),
    ("nan-hs", estimate(math.nan), GO, {}, UNKNOWN, "", ["not finite"]),
    ("inf-tp", estimate(1.0, tp=math.inf), GO, {}, UNKNOWN, "", ["not finite"]),
    ("negative-hs", estimate(-0.5), GO, {}, UNKNOWN, "", ["negative Hs", "-0.5 m"]),
    ("zero-tp", estimate(1.0, tp=0.0), GO, {}, UNKNOWN, "", ["Tp 0 s"]),
    ("tp-above-table", estimate(1.0, tp=10.5), GO, {}, UNKNOWN, "", ["Tp 10.50 s is outside", "6 to 10 s"]),
    ("tp-below-table", estimate(1.0, tp=5.9), GO, {}, UNKNOWN, "", ["outside"]),
    ("tp-on-edge", estimate(1.0, tp=6.0), UNKNOWN, {}, GO, "relative", []),
    ("future", estimate(1.0, age_s=-60.0), GO, {}, UNKNOWN, "", ["future"]),
    (
        "limit-below",
        estimate(0.05, tp=10.0, mu_deg=270),
        GO,
        {},
        NO_GO,
        "relative",
        ["no limit", "limit below 0.1 m", "Tp 10 s, mu 270 deg"],
    ),
    # Between Tp 8 and 10 s the "limit below" cell at 10 s carries weight: still NO_GO.
    ("limit-below-nearby", estimate(0.05, tp=9.0, mu_deg=270), GO, {}, NO_GO, "relative", ["limit below"]),
    ("limit-below-no-weight", estimate(1.0, tp=8.0, mu_deg=270), UNKNOWN, {}, GO, "relative", []),
    # "limit above 10 m" counts as 10 m: the relative criterion (3.0 m) governs.
    ("limit-above", estimate(2.5, tp=6.0, mu_deg=0), UNKNOWN, {}, GO, "relative", ["limit 3.00 m"]),
    ("no-limit-no-note", estimate(1.0, tp=10.0, mu_deg=180), GO, {}, UNKNOWN, "", ["no limit for absolute"]),
    # Hysteresis 0.1 m around alpha * limit = 2.0 m.
    ("hyst-go-holds", estimate(1.95), GO, {}, GO, "relative", []),
    ("hyst-go-holds-at-limit", estimate(2.0), GO, {}, GO, "relative", []),
    ("hyst-nogo-holds", estimate(1.95), NO_GO, {}, NO_GO, "relative", ["hysteresis margin 0.1 m"]),
    ("hyst-from-unknown", estimate(1.95), UNKNOWN, {}, NO_GO, "relative", ["hysteresis"]),
    ("hyst-back-to-go", estimate(1.89), NO_GO, {}, GO, "relative", []),
    ("hyst-zero", estimate(1.99), NO_GO, {"hysteresis_m": 0.0}, GO, "relative", []),
    ("hyst-wide", estimate(1.6), NO_GO, {"hysteresis_m": 0.5}, NO_GO, "relative", ["margin 0.5 m"]),
    # alpha 0.9: allowed 1.8 m.
    (
        "alpha",
        estimate(1.85),
        GO,
        {"alpha_factor": 0.9},
        NO_GO,
        "relative",
        ["alpha 0.9 x limit 2.00 m = 1.80"],
    ),
    ("alpha-ok", estimate(1.75), GO, {"alpha_factor": 0.9}, GO, "relative", []),
    # The upper bound Hs + k sigma (k = 1 by default) against alpha * limit = 2.0 m.
    (
        "sigma-within",
        estimate(1.4, sigma_hs=0.12),
        UNKNOWN,
        {},
        GO,
        "relative",
        ["GO: Hs 1.40 + 1 x 0.12 m = 1.52 m within limit 2.00 m", "utilisation 76%"],
    ),
    ("sigma-exceeds", estimate(1.9, sigma_hs=0.15), GO, {}, NO_GO, "relative", ["= 2.05 m exceeds limit"]),
    ("sigma-k0", estimate(1.9, sigma_hs=0.15), GO, {"hs_sigma_factor": 0.0}, GO, "relative", ["Hs 1.90 m"]),
    ("sigma-k2", estimate(1.5, sigma_hs=0.2), UNKNOWN, {"hs_sigma_factor": 2.0}, NO_GO, "relative", ["2 x"]),
    ("sigma-hysteresis", estimate(1.8, sigma_hs=0.15), NO_GO, {}, NO_GO, "relative", ["1.95 m is below"]),
    ("sigma-not-given", estimate(1.95, sigma_hs=math.nan), GO, {}, GO, "relative", ["Hs 1.95 m within"]),
    ("sigma-negative", estimate(1.0, sigma_hs=-0.1), GO, {}, UNKNOWN, "", ["standard deviation", "-0.1"]),
    ("sigma-inf", estimate(1.0, sigma_hs=math.inf), GO, {}, UNKNOWN, "", ["standard deviation"]),
    ("misfit", estimate(1.0, quality="misfit"), GO, {}, UNKNOWN, "", ["flagged 'misfit'"]),
    ("misfit-sigma", estimate(1.0, sigma_hs=0.1, quality="misfit"), GO, {}, UNKNOWN, "", ["'misfit'"]),
    ("too-calm", estimate(0.1, quality="too_calm"), GO, {}, UNKNOWN, "", ["'too_calm'"]),
]


@pytest.mark.parametrize(
    ("est", "previous", "settings", "status", "governing", "words"),
    [case[1:] for case in CASES],
    ids=[case[0] for case in CASES],
)
def test_decisions(est, previous, settings, status, governing, words) -> None:
    advice = advise(PREPARED, est, 0.0, NOW, AdvisorSettings(**settings), previous)
    assert advice.status == status, advice.reason
    assert advice.governing_criterion == governing, advice.reason
    for word in words:
        assert word in advice.reason
    assert advice.reason.startswith({GO: "GO", NO_GO: "NO_GO", UNKNOWN: "not GO"}[status])


def test_no_estimate_no_heading_no_table() -> None:
    assert advise(PREPARED, None, 0.0, NOW).status == UNKNOWN
    assert "no sea-state estimate" in advise(PREPARED, None, 0.0, NOW).reason
    no_yaw = advise(PREPARED, estimate(), None, NOW)
    assert no_yaw.status == UNKNOWN and "no ship heading" in no_yaw.reason
    nan_yaw = advise(PREPARED, estimate(), math.nan, NOW)
    assert nan_yaw.status == UNKNOWN
    no_table = advise(None, estimate(), 0.0, NOW, table_problem="computing the table: 40 %")
    assert no_table.status == UNKNOWN and no_table.reason == "not GO: computing the table: 40 %"


def test_numbers_of_a_go_advice() -> None:
    advice = advise(PREPARED, estimate(1.5, tp=7.0), 0.0, NOW, AdvisorSettings(alpha_factor=0.8))
    assert advice.criteria == ("relative", "absolute")
    assert advice.limiting_hs_m == pytest.approx((2.0, 3.5))
    assert advice.utilisation == pytest.approx(1.5 / (0.8 * 2.0))
    assert advice.encounter_angle_rad == pytest.approx(D(90))
    assert (advice.hs_m, advice.tp_s) == (1.5, 7.0)
    # Largest governing limit: following seas (3.0 m); yaw that gives mu = 0 with waves from the South.
    assert advice.best_encounter_angle_rad == pytest.approx(0.0)
    assert advice.best_limiting_hs_m == pytest.approx(3.0)
    assert advice.best_ship_yaw_rad == pytest.approx(D(90))  # heading North: waves from astern
    assert encounter_angle_rad(D(-90), advice.best_ship_yaw_rad) == pytest.approx(0.0, abs=1e-9)


def test_no_go_names_the_better_heading() -> None:
    advice = advise(PREPARED, estimate(2.4), 0.0, NOW, previous_status=GO)
    assert advice.status == NO_GO
    assert "best heading: ship yaw 90 deg ENU (encounter angle 0 deg), limit 3.00 m" in advice.reason


def test_encounter_angle_follows_the_ship_yaw() -> None:
    """Waves from the South: heading East is beam from starboard (2.0 m), heading West beam from port."""
    east = advise(PREPARED, estimate(1.0, mu_deg=90), 0.0, NOW)
    west = advise(PREPARED, estimate(1.0, mu_deg=90), math.pi, NOW)
    assert east.encounter_angle_rad == pytest.approx(D(90))
    assert west.encounter_angle_rad == pytest.approx(D(270))
    assert east.limiting_hs_m[0] == pytest.approx(2.0)
    assert west.limiting_hs_m[0] == pytest.approx(2.2)


def test_best_heading_prefers_the_nearest_of_equal_limits() -> None:
    flat = CapabilityTable(
        criteria=(("relative", 0.2),),
        peak_period_s=np.array([5.0, 15.0]),
        encounter_angle_rad=np.radians([0.0, 90.0, 180.0, 270.0]),
        limiting_hs_m=np.full((1, 2, 4), 2.0),
    )
    advice = advise(prepare_table(flat), estimate(1.0, mu_deg=90), 0.3, NOW)
    assert advice.best_encounter_angle_rad == pytest.approx(advice.encounter_angle_rad)
    assert advice.best_ship_yaw_rad == pytest.approx(0.3)


def test_interpolation_agrees_with_the_table() -> None:
    table = case_study.capability_table()
    prepared = prepare_table(table)
    rng = np.random.default_rng(8)
    for _ in range(50):
        tp = rng.uniform(table.peak_period_s[0], table.peak_period_s[-1])
        mu = rng.uniform(-1.0, 7.0)
        ours = limits_over_angles(prepared, tp, np.array([mu]))[:, 0]
        assert ours == pytest.approx(table.hs_limits(tp, mu), abs=1e-12)
    assert limits_over_angles(prepared, 3.0, np.array([0.0])) is None


def test_the_shipped_case_study_table_is_computed_and_beam_seas_govern() -> None:
    """The advisor's default table: computed by hooksim capability for the case-study lift, limits smallest
    in beam seas and falling with the period towards the roll resonance (Figs. 6 and 7)."""
    table = case_study.capability_table()
    assert table.provenance["command"] == "hooksim capability" and "placeholder" not in table.provenance
    assert table.provenance["seeds"] == 5 and table.provenance["duration_s"] == 10_000.0
    assert table.provenance["lever"] == "waves"  # the default, as the simulator and the onboard tables use it
    assert table.lift_config is not None and table.lift_config.rope_length_m == 31.0
    mu = np.degrees(table.encounter_angle_rad)
    beam, head = list(mu).index(90.0), list(mu).index(180.0)
    for limits in table.limiting_hs_m:  # per criterion (Tp, mu)
        assert np.all(np.isfinite(limits[1:]))
        assert np.all(limits[1:, beam] < limits[1:, head])  # Tp 5 s head seas: "limit above 10 m"
        assert np.all(np.diff(limits[:6, beam]) < 0)  # Tp 5 .. 10 s
        assert 0.4 < np.nanmin(limits) and np.max(limits[1:]) < 5.0


@pytest.mark.parametrize(
    "bad",
    [
        {"stale_after_s": 0.0},
        {"stale_after_s": math.inf},
        {"hysteresis_m": -0.1},
        {"alpha_factor": 0.0},
        {"alpha_factor": 1.2},
        {"alpha_factor": math.nan},
        {"heading_step_deg": 0.0},
        {"hs_sigma_factor": -1.0},
        {"hs_sigma_factor": math.nan},
    ],
)
def test_settings_are_validated(bad) -> None:
    with pytest.raises(InputError, match=next(iter(bad))):
        AdvisorSettings(**bad)


def test_lift_config_comparison_and_description() -> None:
    a = LiftConfig((-46.0, 1.0, 50.1), 31.0, 85_000.0)
    assert a.same_as(replace(a))
    assert a.same_as(replace(a, rope_length_m=31.04))
    assert not a.same_as(replace(a, rope_length_m=25.0))
    assert not a.same_as(replace(a, crane_tip_ship_m=(-46.0, 1.0, 45.0)))
    assert not a.same_as(replace(a, load_mass_kg=90_000.0))
    assert a.describe() == "tip (-46.0, 1.0, 50.1) m, rope 31.0 m, load 85.0 t"
    assert a.valid and not replace(a, rope_length_m=0.0).valid and not replace(a, load_mass_kg=math.nan).valid
    assert LiftConfig.from_dict(a.to_dict()) == a
    with pytest.raises(InputError, match="a lift configuration must be"):
        LiftConfig.from_dict({"rope_length_m": 31.0, "load_mass_kg": 1.0})
    with pytest.raises(InputError, match="a lift configuration must be"):
        LiftConfig.from_dict({**a.to_dict(), "crane_tip_ship_m": [1.0, 2.0]})


def test_advice_is_a_value() -> None:
    a = advise(PREPARED, estimate(1.0), 0.0, NOW)
    assert a == replace(a)
    assert a.status_name == "GO"


def test_an_estimate_waits_for_the_poses_of_its_heading_window() -> None:
    """Answered in arrival order once a pose stamped at or after it has come, or after the wait."""
    first = EarthSeaState(1.0, 8.0, 0.0, stamp_s=100.0)
    second = EarthSeaState(1.2, 8.0, 0.0, stamp_s=160.0)
    pending = PendingEstimates(wait_s=2.0)
    pending.add(first, received_s=10.0)
    pending.add(second, received_s=10.1)
    assert pending.ready(newest_pose_s=99.0, now_s=10.2) == []  # the poses up to 100 s are on their way
    assert pending.ready(newest_pose_s=100.0, now_s=10.3) == [first]
    assert pending.ready(newest_pose_s=150.0, now_s=11.0) == [] and len(pending) == 1
    assert pending.ready(newest_pose_s=150.0, now_s=12.1) == [second]  # the poses stopped: waited 2 s
    assert len(pending) == 0


def test_a_late_estimate_holds_back_the_ones_after_it() -> None:
    """Answers keep the estimates' order (the hysteresis depends on it)."""
    late, early = EarthSeaState(1.0, 8.0, 0.0, stamp_s=200.0), EarthSeaState(1.2, 8.0, 0.0, stamp_s=100.0)
    pending = PendingEstimates(wait_s=2.0)
    pending.add(late, received_s=0.0)
    pending.add(early, received_s=0.0)
    assert pending.ready(newest_pose_s=150.0, now_s=0.5) == []
    assert pending.ready(newest_pose_s=200.0, now_s=0.6) == [late, early]
