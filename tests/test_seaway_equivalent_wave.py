"""The equivalent wave: exact for a pure wave of the ship length; synthesised coefficients == fitted ones."""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.waves.equivalent_wave import (
    atan2,
    centreline_stations,
    coefficient_transfer,
    fit_equivalent_wave,
    fit_matrix,
    height_and_crest,
)
from hooksim_core.waves.linear_response import closed_form_response
from hooksim_core.waves.seaway import SeaState, TimeGrid, batch_components
from hooksim_core.waves.synthesis import S_A, S_B, BatchSynthesis, StreamingSynthesis, signal_coefficients

L = 150.0


@pytest.mark.parametrize("stations", ["default", "uneven"])
def test_pure_wave_of_the_ship_length_gives_its_height_and_crest(stations):
    x = (
        centreline_stations(L)
        if stations == "default"
        else np.sort(np.random.default_rng(1).uniform(-75, 75, 17))
    )
    k = 2 * math.pi / L
    heights = np.array([0.0, 0.5, 3.0, 7.0])
    crests = np.array([0.0, 1e-9, 40.0, 75.0, 149.999999])
    h, c = np.meshgrid(heights, crests, indexing="ij")
    zeta = 0.3 + 0.5 * h[..., None] * np.cos(k * (x - c[..., None]))  # (4, 5, n): any leading axes
    height, crest = fit_equivalent_wave(zeta, x, L)
    assert height.shape == crest.shape == (4, 5)
    np.testing.assert_allclose(height, h, atol=1e-12)
    wrapped = np.angle(np.exp(1j * k * (crest - c))) / k  # crest difference modulo L
    np.testing.assert_allclose(wrapped[1:], 0.0, atol=1e-9)  # (no crest for a zero height)
    assert np.all((crest >= 0) & (crest < L))


def test_default_stations_make_an_orthogonal_projection():
    x = centreline_stations(L)
    assert len(x) == 21 and x[0] == pytest.approx(-L / 2 + L / 42) and x[-1] == pytest.approx(L / 2 - L / 42)
    k = 2 * math.pi / L
    expected = np.stack([np.ones(21), 2 * np.cos(k * x), 2 * np.sin(k * x)]) / 21
    np.testing.assert_allclose(fit_matrix(x, L), expected, atol=1e-14)
    with pytest.raises(InputError, match="rank < 3"):
        fit_matrix(np.array([0.0, L, 2 * L]), L)


def test_coefficient_synthesis_equals_fitting_synthesised_elevations():
    sea = SeaState(3.0, 10.0, math.radians(150.0), 5.0, gamma=2.0)
    grid = TimeGrid.for_duration(400.0, 0.2)
    components = batch_components(sea, 11, 0, grid)
    x = centreline_stations(L)
    t = grid.times_s()[::7]
    zeta = components.elevation(x[None, :], 0.0, t[:, None])  # (n_t, 21) by direct summation
    height, crest = fit_equivalent_wave(zeta, x, L)
    # (a) the transfer functions of the coefficients, summed over components
    g = coefficient_transfer(components.omega_rad_s, components.direction_rad, x, L)
    phasor = components.complex_amplitude * np.exp(-1j * np.outer(t, components.omega_rad_s))
    h2, c2 = height_and_crest((phasor * g[0]).sum(-1).real, (phasor * g[1]).sum(-1).real, L)
    np.testing.assert_allclose(h2, height, atol=1e-10)
    np.testing.assert_allclose(np.angle(np.exp(2j * math.pi * (c2 - crest) / L)), 0.0, atol=1e-9)
    # (b) the synthesis channels, FFT and streaming
    response = closed_form_response(case_study.vessel())
    np.testing.assert_allclose(
        signal_coefficients(response, components, L)[[S_A, S_B]],
        g * components.complex_amplitude,
        rtol=1e-10,
        atol=1e-15,
    )
    fft_inputs, _ = BatchSynthesis(response, sea, L, 11, grid).inputs([0])
    stream_inputs, _ = StreamingSynthesis(response, [components], L).evaluate(t)
    for inputs in (fft_inputs[::7, :, 0], stream_inputs[:, :, 0]):
        np.testing.assert_allclose(inputs[:, 16], height, atol=1e-10)
        np.testing.assert_allclose(
            np.angle(np.exp(2j * math.pi * (inputs[:, 17] - crest) / L)), 0.0, atol=1e-9
        )


def test_the_vectorisable_atan2_matches_the_c_library():
    rng = np.random.default_rng(3)
    y = np.concatenate([rng.standard_normal(100_000), [0.0, 0.0, 1.0, -1.0, 1e-300, 5.0, -5.0, 0.0]])
    x = np.concatenate([rng.standard_normal(100_000), [0.0, -1.0, 0.0, 0.0, -1e300, 5.0, -5.0, 2.0]])
    ours = np.array([atan2(a, b) for a, b in zip(y[-8:], x[-8:], strict=True)])
    np.testing.assert_allclose(ours, np.arctan2(y[-8:], x[-8:]), rtol=0, atol=5e-16)
    _, crest = height_and_crest(x, y, 2 * math.pi)  # crest = atan2 mod 2 pi for L = 2 pi
    reference = np.mod(np.arctan2(y, x), 2 * math.pi)
    assert np.max(np.abs(np.angle(np.exp(1j * (crest - reference))))) < 2e-15
    assert np.all((crest >= 0) & (crest < 2 * math.pi))
