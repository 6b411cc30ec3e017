"""Seeded realisations: discretised m0, realised Hs and Tp, reproducibility, independence of seeds."""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.waves.linear_response import closed_form_response
from hooksim_core.waves.seaway import (
    SeaState,
    TimeGrid,
    batch_components,
    peak_period,
    realised_hs,
    realised_spectrum,
    streaming_components,
)
from hooksim_core.waves.synthesis import BatchSynthesis, StreamingSynthesis

THREE_HOURS_S = 10_800.0
LENGTH_M = 150.0


@pytest.fixture(scope="module")
def response():
    return closed_form_response(case_study.vessel())


@pytest.fixture(scope="module")
def beam_sea():
    return SeaState(2.0, 9.0, math.radians(90.0), 10.0, gamma=3.3)


@pytest.mark.parametrize(
    "sea",
    [
        SeaState(2.0, 9.0, 0.0, 10.0, gamma=3.3),
        SeaState(4.0, 12.0, 1.0, None),  # gamma from Tp / sqrt(Hs)
        SeaState(1.0, 5.0, 2.0, 2.0, spectrum="pierson_moskowitz", spreading_function="cosn"),
    ],
)
def test_discretised_m0_equals_the_continuous_integral(sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    batch = batch_components(sea, 1, 0, grid)
    assert batch.m0_m2 == pytest.approx(sea.m0_m2, rel=5e-3)
    assert batch.m0_m2 == pytest.approx(sea.m0_m2, rel=1.5e-3)  # what the 1e-3 tail rule promises
    stream = streaming_components(sea, 1, 0)
    assert stream.m0_m2 == pytest.approx(sea.m0_m2, rel=5e-3)
    assert len(stream) == 300 and np.all(np.diff(stream.omega_rad_s) > 0)


def test_realised_hs_over_20_seeds_of_3_hours(response, beam_sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    hs = {}
    for amplitudes in ("deterministic", "rayleigh"):
        synthesis = BatchSynthesis(response, beam_sea, LENGTH_M, 0, grid, amplitudes)
        hs[amplitudes] = np.array([realised_hs(synthesis.elevation([r]))[0] for r in range(20)])
        assert hs[amplitudes].mean() == pytest.approx(beam_sea.hs_m, rel=0.02)
    # deterministic amplitudes: m0 over the whole period is exact; the run is 1 % shorter than the period
    assert np.std(hs["deterministic"]) / beam_sea.hs_m < 0.005
    # Rayleigh amplitudes scatter like a measured 3-h record (about 1 / sqrt(effective components))
    assert 0.005 < np.std(hs["rayleigh"]) / beam_sea.hs_m < 0.05


def test_peak_period_recovered_within_the_frequency_resolution(response, beam_sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    elevation = BatchSynthesis(response, beam_sea, LENGTH_M, 3, grid).elevation(range(10))
    segment_s = 300.0
    omega, density = realised_spectrum(elevation, grid.sample_dt_s, segment_s)
    assert omega[1] - omega[0] == pytest.approx(2 * math.pi / segment_s, rel=1e-3)
    omega_peak = 2 * math.pi / peak_period(omega, density)
    assert np.all(np.abs(omega_peak - beam_sea.peak_frequency_rad_s) <= omega[1] - omega[0])
    # and the realised spectrum integrates to the realised variance (Welch: up to the window weighting)
    m0 = np.trapezoid(density, omega, axis=-1)
    np.testing.assert_allclose(m0, np.var(elevation, axis=-1), rtol=0.03)


def test_same_seed_is_bit_identical_alone_in_a_batch_in_any_order_and_threading(response, beam_sea):
    grid = TimeGrid.for_duration(600.0, 0.2)
    synthesis = BatchSynthesis(response, beam_sea, LENGTH_M, 42, grid)
    batch = synthesis.signals([3, 5, 7], threads=2)
    alone = synthesis.signals([5], threads=1)
    reordered = synthesis.signals([7, 5, 3], threads=1)
    assert np.array_equal(batch[1], alone[0])
    assert np.array_equal(batch[::-1], reordered)
    again = BatchSynthesis(response, beam_sea, LENGTH_M, 42, grid).signals([5])
    assert np.array_equal(again, alone)
    stream_batch = StreamingSynthesis.from_sea_state(response, beam_sea, LENGTH_M, 42, [3, 5])
    stream_alone = StreamingSynthesis.from_sea_state(response, beam_sea, LENGTH_M, 42, [5])
    t = np.linspace(0.0, 100.0, 11)
    assert np.array_equal(stream_batch.signals(t)[:, :, 1], stream_alone.signals(t)[:, :, 0])


def test_different_seeds_and_realisations_are_uncorrelated(response, beam_sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    a = BatchSynthesis(response, beam_sea, LENGTH_M, 1, grid).elevation([0, 1])
    b = BatchSynthesis(response, beam_sea, LENGTH_M, 2, grid).elevation([0])
    for x, y in ((a[0], a[1]), (a[0], b[0]), (a[1], b[0])):
        assert abs(np.corrcoef(x, y)[0, 1]) < 0.05
    assert not np.array_equal(a[0], b[0])


def test_directions_follow_the_spreading(beam_sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    c = batch_components(beam_sea, 9, 0, grid)
    delta = c.direction_rad - beam_sea.encounter_angle_rad
    s = beam_sea.spreading_exponent
    assert np.mean(np.cos(delta)) == pytest.approx(s / (s + 1), abs=0.01)  # first moment of cos-2s
    long = batch_components(SeaState(2.0, 9.0, 0.3, None, gamma=3.3), 9, 0, grid)
    assert np.all(long.direction_rad == 0.3)
    assert np.array_equal(long.phase_rad, c.phase_rad)  # the phases do not depend on the spreading


def test_rayleigh_amplitudes_have_the_spectral_mean_square(beam_sea):
    grid = TimeGrid.for_duration(THREE_HOURS_S, 0.2)
    det = batch_components(beam_sea, 5, 0, grid)
    ray = [batch_components(beam_sea, 5, r, grid, amplitudes="rayleigh") for r in range(10)]
    ratio = np.mean([r.amplitude_m**2 for r in ray], axis=0) / det.amplitude_m**2
    assert ratio.mean() == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("seed, realisation", [(-1, 0), (0, -2), (1.5, 0), (True, 0)])
def test_bad_seeds_are_refused(beam_sea, seed, realisation):
    grid = TimeGrid.for_duration(60.0, 0.2)
    with pytest.raises(InputError, match="must be an integer >= 0"):
        batch_components(beam_sea, seed, realisation, grid)
