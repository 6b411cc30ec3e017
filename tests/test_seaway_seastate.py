"""SeaState validation: every bad value is refused with its value and the allowed range; the earth-frame
EarthSeaState and its ship-frame SeaState."""

import math

import numpy as np
import pytest

from hooksim_core.errors import InputError
from hooksim_core.waves.sea_state import EarthSeaState
from hooksim_core.waves.seaway import SeaState, TimeGrid
from hooksim_core.waves.spectra import SpectrumTable, jonswap_spectrum, period_from_tp


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"hs_m": 0.0}, r"significant wave height Hs = 0.0 m is out of range: must be > 0 \[m\]"),
        ({"hs_m": -1.0}, r"Hs = -1.0 m is out of range: must be > 0 \[m\]"),
        ({"hs_m": math.nan}, r"significant wave height Hs = nan m is not finite"),
        ({"tp_s": 0.0}, r"peak period Tp = 0.0 s is out of range: must be > 0 \[s\]"),
        ({"tp_s": -9.0}, r"peak period Tp = -9.0 s is out of range: must be > 0 \[s\]"),
        ({"tp_s": 0.5, "hs_m": 0.01}, r"peak period Tp = 0.5 s is out of range: must be >= 1 \[s\]"),
        ({"tp_s": math.nan}, r"peak period Tp = nan s is not finite"),
        ({"tp_s": math.inf}, r"peak period Tp = inf s is not finite"),
        (
            {"hs_m": 10.0, "tp_s": 5.0},
            r"too steep: Hs = 10 m with Tp = 5 s gives Hs / lambda_p = 0.256 .* <= 1/7",
        ),
        ({"spreading_exponent": -1.0}, r"spreading exponent s = -1.0 is out of range: must be >= 0"),
        ({"spreading_exponent": math.nan}, r"spreading exponent s = nan is out of range"),
        ({"encounter_angle_rad": math.nan}, r"mean wave direction .* = nan rad is not finite"),
        ({"gamma": 0.5}, r"JONSWAP gamma must be in \[1, 10\] \[-\], got 0.5"),
        ({"gamma": math.nan}, r"JONSWAP gamma = nan - is not finite"),
        (
            {"spectrum": "bretschneider"},
            r"spectrum = 'bretschneider': must be one of jonswap, pierson_moskowitz",
        ),
        ({"spectrum": "pierson_moskowitz", "gamma": 3.3}, r"the Pierson-Moskowitz spectrum has gamma = 1"),
        ({"spreading_function": "cos4"}, r"spreading_function = 'cos4': must be one of cos2s, cosn"),
    ],
)
def test_bad_sea_states_are_refused_with_value_and_range(kwargs, message):
    base = {"hs_m": 2.0, "tp_s": 9.0, "encounter_angle_rad": 0.5, "spreading_exponent": 10.0}
    with pytest.raises(InputError, match=message):
        SeaState(**(base | kwargs))


def test_steepness_limit_is_at_one_seventh():
    tp = 8.0
    wavelength = 9.80665 * tp**2 / (2 * math.pi)
    SeaState(wavelength / 7 * 0.999, tp, 0.0, None)
    with pytest.raises(InputError, match="too steep"):
        SeaState(wavelength / 7 * 1.001, tp, 0.0, None)


def test_long_crested_forms_and_defaults():
    for spreading in (None, math.inf):
        sea = SeaState(2.0, 9.0, 1.0, spreading)
        assert sea.long_crested and sea.spreading_exponent is None
    sea = SeaState(2.0, 9.0, 1.0, 0.0)  # cos-2s with s = 0: isotropic, allowed
    assert not sea.long_crested
    assert SeaState(2.0, 9.0, 0.0, 5.0).gamma_used == 1.0  # Tp/sqrt(Hs) = 6.4 >= 5
    assert SeaState(4.0, 7.0, 0.0, 5.0).gamma_used == 5.0  # 3.5 -> 5
    assert SeaState(2.0, 9.0, 0.0, 5.0, spectrum="pierson_moskowitz").gamma_used == 1.0


def test_from_significant_period_and_from_table():
    sea = SeaState.from_significant_period(2.0, 9.5, math.radians(90), 10.0, gamma=3.3)
    assert period_from_tp(sea.tp_s, "t1", 3.3) == pytest.approx(9.5)
    w = np.linspace(0.1, 6.0, 600)
    table = SpectrumTable(w, jonswap_spectrum(w, 1.5, 8.0, 2.0), name="buoy")
    sea = SeaState.from_table(table, 0.0, None)
    assert sea.hs_m == pytest.approx(1.5, rel=2e-3) and sea.m0_m2 == pytest.approx(table.moment(0))
    lo, hi = sea.band()  # the table's support: from the point before its first positive value
    assert w[0] <= lo < 0.3 and hi == w[-1]
    with pytest.raises(InputError, match="does not match the spectrum table"):
        SeaState(2.0, sea.tp_s, 0.0, None, spectrum=table)
    with pytest.raises(InputError, match="gamma applies to the JONSWAP spectrum only"):
        SeaState(sea.hs_m, sea.tp_s, 0.0, None, gamma=3.3, spectrum=table)


def test_time_grid_rule():
    grid = TimeGrid.for_duration(10_000.0, 0.2)
    assert grid.n_steps == 50_000 and grid.n_samples == 100_001
    assert grid.n_fft >= grid.n_samples and grid.n_fft % 2 == 0
    n = grid.n_fft
    for p in (2, 3, 5):
        while n % p == 0:
            n //= p
    assert n == 1  # 5-smooth
    assert grid.period_s > grid.duration_s  # the signal does not repeat within the run
    assert grid.d_omega_rad_s == pytest.approx(2 * math.pi / grid.period_s)
    with pytest.raises(InputError, match="must both be > 0"):
        TimeGrid.for_duration(-1.0, 0.2)


def test_earth_sea_state_in_the_ship_frame():
    """Calm water is None; the direction FROM (ENU) becomes an encounter angle; the message's spreading
    convention (0 or >= 1000: long-crested); invalid values are InputErrors."""
    assert EarthSeaState(0.0, 8.0, 0.0).ship_frame(0.0) is None
    # Waves from the South on a ship heading East: beam seas from starboard.
    beam = EarthSeaState(1.0, 8.0, -math.pi / 2, spreading_exponent=12.5, gamma=2.0).ship_frame(0.0)
    assert beam.encounter_angle_rad == pytest.approx(math.pi / 2)
    assert (beam.hs_m, beam.tp_s, beam.spreading_exponent, beam.gamma) == (1.0, 8.0, 12.5, 2.0)
    # The same waves on a ship heading North: following seas.
    north = EarthSeaState(1.0, 8.0, -math.pi / 2).ship_frame(math.pi / 2)
    assert north.encounter_angle_rad == pytest.approx(0.0)
    for s in (0.0, 1000.0, 5000.0):
        assert EarthSeaState(1.0, 8.0, 0.0, spreading_exponent=s).ship_frame(0.0).long_crested
    with pytest.raises(InputError, match="must be finite"):
        EarthSeaState(1.0, math.nan, 0.0).ship_frame(0.0)
    with pytest.raises(InputError, match="must be finite"):
        EarthSeaState(1.0, 8.0, 0.0).ship_frame(math.inf)
    with pytest.raises(InputError, match=">= 0 m"):
        EarthSeaState(-1.0, 8.0, 0.0).ship_frame(0.0)
    with pytest.raises(InputError, match="steep"):
        EarthSeaState(10.0, 3.0, 0.0).ship_frame(0.0)
