"""Synthesis: the regular-wave limit, FFT path == streaming path, chunks, and the integrator's layout."""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import (
    I_DDHEAVE,
    I_DHEAVE,
    I_HEAVE,
    I_ROLL_MOMENT,
    I_WAVE_CREST,
    I_WAVE_HEIGHT,
    INPUT_CHANNELS,
    N_INPUTS,
    STATUS_OK,
    BatchState,
    build_model,
    integrate,
    integrate_rows,
)
from hooksim_core.waves.linear_response import closed_form_response
from hooksim_core.waves.seaway import SeaState, TimeGrid, WaveComponents
from hooksim_core.waves.synthesis import (
    N_SIGNALS,
    S_ELEVATION,
    SIGNALS,
    BatchSynthesis,
    StreamingSynthesis,
    fft_signals,
    iter_input_chunks,
)

L = 150.0


@pytest.fixture(scope="module")
def response():
    return closed_form_response(case_study.vessel())


def expected_regular(response, omega, mu, amplitude, phase, t):
    """Every signal of one regular wave, from the RAO: Re{H D A e^{-i omega t}}, D = 1, -i omega, -omega^2."""
    h = response.evaluate(omega, mu)
    a = amplitude * np.exp(1j * phase)
    e = np.exp(-1j * omega * t)
    out = {}
    for c, name in enumerate(SIGNALS[:5]):
        out[name] = (h[c] * a * e).real
        out[SIGNALS[5 + c]] = (-1j * omega * h[c] * a * e).real
        out[SIGNALS[10 + c]] = (-(omega**2) * h[c] * a * e).real
    out["roll_moment_exciting_nm"] = (h[5] * a * e).real
    out["elevation_m"] = (a * e).real
    return out, h


@pytest.mark.parametrize("mu_deg", [0.0, 60.0, 90.0, 180.0, 250.0])
def test_regular_wave_reproduces_the_rao_amplitude_and_phase(response, mu_deg):
    grid = TimeGrid.for_duration(200.0, 0.2)
    omega = 390 * grid.d_omega_rad_s  # on the FFT grid, near 0.6 rad/s
    mu, amplitude, phase = math.radians(mu_deg), 1.3, 0.7
    one = WaveComponents([omega], [mu], [amplitude], [phase])
    t = grid.times_s()
    expected, h = expected_regular(response, omega, mu, amplitude, phase, t)
    streamed = StreamingSynthesis(response, [one], L).signals(t)[:, :, 0]
    fft = fft_signals(response, [one], L, grid)[0, :, : grid.n_samples].T
    for s, name in enumerate(SIGNALS):
        if name not in expected:
            continue
        scale = np.abs(expected[name]).max() + 1e-300
        np.testing.assert_allclose(streamed[:, s], expected[name], atol=1e-12 * scale, err_msg=name)
        np.testing.assert_allclose(fft[:, s], expected[name], atol=1e-12 * scale, err_msg=name)
    # amplitude and phase of heave, its rate and acceleration exactly as the RAO says
    for s, factor in ((0, 1), (5, -1j * omega), (10, -(omega**2))):
        for dof in range(5):
            c = factor * h[dof] * amplitude * np.exp(1j * phase)
            # x(t) = |c| cos(arg c - omega t): the maximum |c| at t = arg c / omega (mod period)
            np.testing.assert_allclose(
                fft[:, s + dof], np.abs(c) * np.cos(np.angle(c) - omega * t), atol=1e-12 * (abs(c) + 1e-300)
            )
    np.testing.assert_allclose(fft[:, S_ELEVATION], amplitude * np.cos(phase - omega * t), atol=1e-12)


def test_fft_path_equals_streaming_path_on_the_same_components(response):
    sea = SeaState(2.5, 8.0, math.radians(120.0), 8.0, gamma=3.3)
    grid = TimeGrid.for_duration(900.0, 0.2)
    synthesis = BatchSynthesis(response, sea, L, 17, grid)
    realisations = [0, 4]
    fft_inputs, fft_elevation = synthesis.inputs(realisations)
    stream = StreamingSynthesis(response, [synthesis.components(r) for r in realisations], L)
    stream_inputs, stream_elevation = stream.evaluate(grid.times_s())
    assert fft_inputs.shape == stream_inputs.shape == (grid.n_samples, N_INPUTS, 2)
    for c, name in enumerate(INPUT_CHANNELS):
        a, b = fft_inputs[:, c], stream_inputs[:, c]
        if c == I_WAVE_CREST:  # a position modulo L: compare on the circle
            a, b = np.exp(2j * math.pi * a / L), np.exp(2j * math.pi * b / L)
        scale = np.abs(fft_inputs[:, c]).max()
        np.testing.assert_allclose(a, b, atol=1e-11 * scale, err_msg=name)
    np.testing.assert_allclose(fft_elevation, stream_elevation, atol=1e-12)
    assert np.abs(fft_inputs[:, I_ROLL_MOMENT]).max() > 1e6  # the comparison saw real signals
    # the heave acceleration (the righting term's zeta'') is the second derivative of heave
    heave = fft_inputs[:, I_HEAVE, 0]
    h = grid.sample_dt_s
    fd = (heave[2:] - 2 * heave[1:-1] + heave[:-2]) / h**2
    assert np.abs(fd - fft_inputs[1:-1, I_DDHEAVE, 0]).max() < 2e-3 * np.abs(fd).max()
    vel = (heave[2:] - heave[:-2]) / (2 * h)
    assert np.abs(vel - fft_inputs[1:-1, I_DHEAVE, 0]).max() < 2e-3 * np.abs(vel).max()


def test_chunks_concatenate_to_the_whole_run_with_one_sample_overlap(response):
    sea = SeaState(2.0, 9.0, math.radians(90.0), 10.0, gamma=3.3)
    grid = TimeGrid.for_duration(100.0, 0.2)
    synthesis = BatchSynthesis(response, sea, L, 5, grid)
    realisations = [2, 0, 7, 3, 1]
    whole, elevation = synthesis.inputs(realisations)
    chunks = list(synthesis.iter_chunks(realisations, chunk_s=30.0, block=2))
    assert [c.block for c in chunks] == [0] * 4 + [1] * 4 + [2] * 4
    assert [c.t0_s for c in chunks[:4]] == pytest.approx([0.0, 30.0, 60.0, 90.0])
    assert [c.inputs.shape[0] for c in chunks[:4]] == [301, 301, 301, 101]
    assert [c.final for c in chunks[:4]] == [False, False, False, True]
    for b in range(3):
        mine = [c for c in chunks if c.block == b]
        lanes = mine[0].realisations
        assert np.array_equal(lanes, realisations[2 * b : 2 * b + 2])
        for first, second in zip(mine, mine[1:], strict=False):
            assert np.array_equal(first.inputs[-1], second.inputs[0])  # the integrator's convention
        joined = np.concatenate([mine[0].inputs] + [c.inputs[1:] for c in mine[1:]])
        assert np.array_equal(joined, whole[:, :, 2 * b : 2 * b + 2])
        joined_elevation = np.concatenate([mine[0].elevation_m] + [c.elevation_m[1:] for c in mine[1:]])
        assert np.array_equal(joined_elevation, elevation[:, 2 * b : 2 * b + 2])
        assert all(c.inputs.flags.c_contiguous for c in mine)
    no_elevation = next(iter(synthesis.iter_chunks([0], elevation=False)))
    assert no_elevation.elevation_m is None
    with pytest.raises(InputError, match="chunk length"):
        next(iter(synthesis.iter_chunks([0], chunk_s=0.0)))


def test_one_chunk_drives_the_integrator(response):
    """The layout is what integrate() reads: beam seas Hs 2 m, Tp 9 s, the case-study ship and lift."""
    vessel = case_study.vessel()
    model = build_model(vessel, case_study.lift())
    sea = SeaState(2.0, 9.0, math.radians(90.0), 10.0, gamma=3.3)
    dt = 0.2
    chunk = next(iter_input_chunks(response, sea, vessel.length_pp_m, 3, range(4), 600.0, dt, chunk_s=600.0))
    assert chunk.inputs.shape == (6001, N_INPUTS, 4) and chunk.final  # 3000 steps, sampled at dt/2
    assert np.all(chunk.inputs[:, I_WAVE_HEIGHT] >= 0)
    assert np.all((chunk.inputs[:, I_WAVE_CREST] >= 0) & (chunk.inputs[:, I_WAVE_CREST] < vessel.length_pp_m))
    state = BatchState.start(np.zeros((4, 6)))
    out = integrate(model, chunk.inputs, dt, state)
    assert np.all(state.status == STATUS_OK) and np.all(np.isfinite(state.y))
    roll = out[:, 500:, 0]  # after the start-up transient
    assert 0.001 < np.std(roll) < math.radians(5.0)  # beam seas excite roll, moderately
    assert state.time_s == pytest.approx(600.0)


def test_integrating_from_channel_series_equals_integrating_chunks_to_the_bit(response):
    """integrate_rows on fft_channel_series (what the capability search runs) against integrate on the
    chunks of iter_chunks: the same inputs, the same states, statistics and outputs, bit for bit; lanes
    may share a row at different scales, partial blocks included, split into two calls at any sample."""
    vessel = case_study.vessel()
    model = build_model(vessel, case_study.lift())
    sea = SeaState(2.0, 9.0, math.radians(80.0), 10.0, gamma=3.3)
    dt = 0.2
    grid = TimeGrid.for_duration(300.0, dt)
    synthesis = BatchSynthesis(response, sea, vessel.length_pp_m, 4, grid)
    series = synthesis.channel_series(range(3))
    assert series.shape == (3, N_INPUTS, grid.n_fft) and series.flags.c_contiguous
    whole, _ = synthesis.inputs(range(3))
    assert np.array_equal(series[:, :, : grid.n_samples], whole.transpose(2, 1, 0))

    rows = np.array([0, 1, 2] * 6 + [1])  # 19 lanes: a full block of 16 and a partial one
    scale = np.linspace(0.5, 2.0, len(rows))
    chunked = BatchState.start(np.zeros((len(rows), 6)))
    recorded = []
    for chunk in synthesis.iter_chunks(range(3), chunk_s=60.0, block=3, elevation=False):
        inputs = np.ascontiguousarray(chunk.inputs[:, :, rows])
        accumulate = chunk.t0_s >= 60.0
        recorded.append(integrate(model, inputs, dt, chunked, accumulate=accumulate, input_scale=scale))
    direct = BatchState.start(np.zeros((len(rows), 6)))
    first = integrate_rows(model, series, rows, 0, 300, dt, direct, record=True, input_scale=scale)
    rest = integrate_rows(
        model,
        series,
        rows,
        600,
        grid.n_steps - 300,
        dt,
        direct,
        record=True,
        accumulate=True,
        input_scale=scale,
    )
    assert np.all(chunked.status == STATUS_OK)
    assert np.array_equal(direct.y, chunked.y) and np.array_equal(direct.stats, chunked.stats)
    assert np.array_equal(np.concatenate([first, rest], axis=1), np.concatenate(recorded, axis=1))
    assert direct.time_s == pytest.approx(300.0)
    with pytest.raises(InputError, match="samples"):
        integrate_rows(model, series, rows, 0, grid.n_fft, dt, BatchState.start(np.zeros((len(rows), 6))))
    with pytest.raises(InputError, match="rows must"):
        integrate_rows(model, series, rows + 3, 0, 10, dt, BatchState.start(np.zeros((len(rows), 6))))
    with pytest.raises(InputError, match="series must be"):
        integrate_rows(model, series[:, :5], rows, 0, 10, dt, BatchState.start(np.zeros((len(rows), 6))))


def test_bad_calls_are_refused(response):
    grid = TimeGrid.for_duration(60.0, 0.2)
    off_grid = WaveComponents([1.234567], [0.0], [1.0], [0.0])
    with pytest.raises(InputError, match="on the grid"):
        fft_signals(response, [off_grid], L, grid)
    sea = SeaState(2.0, 9.0, 0.0, None)
    with pytest.raises(InputError, match="realisations must be"):
        BatchSynthesis(response, sea, L, 0, grid).signals([-1])
    with pytest.raises(InputError, match="amplitudes"):
        BatchSynthesis(response, sea, L, 0, grid, amplitudes="random")
    assert N_SIGNALS == 19
