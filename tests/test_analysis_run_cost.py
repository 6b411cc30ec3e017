"""The memory estimates the commands check before a run (``RunCost``), against what the runs allocate, and the
one-line refusal built from them (issue 14, item 4)."""

from __future__ import annotations

import math
import tracemalloc
import warnings
from collections.abc import Callable

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.analyses import decay, studies
from hooksim_core.analyses.capability_search import Criterion
from hooksim_core.cli import check_run_size
from hooksim_core.commands.seaway import _stats, seaway_cost
from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import build_model
from hooksim_core.progress import RunCost
from hooksim_core.waves.seaway import DEFAULT_WELCH_SEGMENT_S, SeaState, TimeGrid, _fft_length
from hooksim_core.waves.synthesis import BatchSynthesis


def _smallest_smooth_multiple_of_256(n: int) -> int:
    """The definition, by search."""
    m = -(-n // 256) * 256
    while True:
        r = m
        for p in (2, 3, 5):
            while r % p == 0:
                r //= p
        if r == 1:
            return m
        m += 256


def test_fft_length_is_the_smallest_5_smooth_multiple_of_256_and_quick_for_any_length():
    rng = np.random.default_rng(1)
    for n in [*range(1, 3000), *rng.integers(1, 10**8, 300).tolist()]:
        assert _fft_length.__wrapped__(n) == _smallest_smooth_multiple_of_256(n), n
    assert _fft_length(10**13 + 1) >= 10**13 + 1  # the estimate of a 1e12 s run asks for this


@pytest.fixture(scope="module")
def model_and_response():
    data, lift = case_study.load_descriptions(None, None)
    return build_model(data.vessel, lift), data.linear_response()


def _traced_peak(run: Callable[[], object]) -> int:
    """Peak of the memory ``run`` allocates through Python and numpy [bytes] (after a first call that fills
    the caches and compiles)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run()
        tracemalloc.start()
        try:
            base = tracemalloc.get_traced_memory()[0]
            run()
            return tracemalloc.get_traced_memory()[1] - base
        finally:
            tracemalloc.stop()


def _assert_estimates(estimate: RunCost, peak: int) -> None:
    """No more than 5 % below what the run allocates (numpy's part; pocketfft's work space is on top), and
    at most 60 % above (each worker's spectrum is counted as a full row)."""
    assert 0.95 * peak <= estimate.memory_bytes <= 1.6 * peak + 2**20, (estimate.memory_bytes, peak)


SEA = SeaState(2.0, 9.0, math.pi / 2, 5.0, 3.3)


@pytest.mark.parametrize(
    ("n", "duration_s", "record"), [(3, 10_000.0, True), (3, 10_000.0, False), (40, 2000.0, False)]
)
def test_run_seaway_cost(model_and_response, n, duration_s, record):
    model, response = model_and_response
    peak = _traced_peak(lambda: studies.run_seaway(model, response, SEA, range(n), duration_s, record=record))
    _assert_estimates(studies.run_seaway_cost(n, duration_s, record=record), peak)


def test_capability_cost(model_and_response):
    model, response = model_and_response
    criteria = [Criterion("relative", 0.2)]
    angles = np.radians([0.0, 90.0, 180.0])

    def run() -> object:
        return studies.capability(model, response, [9.0], angles, criteria, n_seeds=3, duration_s=10_000.0)

    _assert_estimates(studies.capability_cost(3, 3, 10_000.0), _traced_peak(run))


def test_daf_cost(model_and_response):
    model, response = model_and_response
    peak = _traced_peak(
        lambda: studies.daf_curve(model, response, 9.0, [1.0, 2.0], n_seeds=4, duration_s=10_000.0)
    )
    _assert_estimates(studies.daf_cost(1, 2, 4, 10_000.0), peak)


def test_free_decay_cost(model_and_response):
    model, _ = model_and_response
    peak = _traced_peak(lambda: decay.free_decay(model, 0.1, 0.0, 5000.0, 0.05))
    _assert_estimates(decay.free_decay_cost(5000.0, 0.05), peak)


@pytest.mark.parametrize(("seeds", "duration_s", "out"), [(4, 20_000.0, False), (1, 10_000.0, True)])
def test_seaway_command_cost(model_and_response, seeds, duration_s, out):
    """The arrays of ``hooksim seaway``: the elevation and its statistics, with --out the first realisation's
    signals and inputs (as cmd_seaway makes them)."""
    model, response = model_and_response
    grid = TimeGrid.for_duration(duration_s, 0.2)

    def run() -> None:
        synthesis = BatchSynthesis(response, SEA, model.vessel.length_pp_m, 0, grid)
        elevation = synthesis.elevation(range(seeds))
        _stats(elevation, grid.sample_dt_s, DEFAULT_WELCH_SEGMENT_S, SEA.hs_m)
        if out:
            synthesis.inputs([0])
            grid.times_s()

    _assert_estimates(seaway_cost(seeds, duration_s, 0.2, out), _traced_peak(run))


GIB = 2**30


def _linear_cost(seeds: int, duration_s: float) -> RunCost:
    """1 MiB per seed and second, 1 ms of wall time per seed and second."""
    return RunCost(seeds * int(duration_s) * 2**20, 1e-3 * seeds * duration_s)


def test_a_run_that_cannot_fit_is_one_line_naming_what_would_fit():
    with pytest.raises(InputError) as info:
        check_run_size(_linear_cost, 5, 10_000.0, available_bytes=10 * GIB)
    # 80 % of 10 GiB = 8192 MiB: 1638 s at 5 seeds, 0 seeds at 10000 s
    assert str(info.value) == (
        "--duration 10000 s with 5 seeds needs about 48.8 GiB of memory; this machine has 10 GiB available: "
        "at most --duration 1600 s at 5 seeds"
    )
    with pytest.raises(InputError) as info:
        check_run_size(_linear_cost, 5, 2000.0, available_bytes=10 * GIB)
    assert str(info.value).endswith("at most --duration 1600 s at 5 seeds (or --seeds 4 at this duration)")
    with pytest.raises(InputError) as info:
        check_run_size(_linear_cost, None, 1e12, available_bytes=10 * GIB)
    assert str(info.value).endswith("available: at most --duration 8100 s")
    with pytest.raises(InputError) as info:
        check_run_size(_linear_cost, 10**6, 10_000.0, available_bytes=10 * GIB)
    assert str(info.value).endswith("available: use a shorter --duration and fewer --seeds")


def test_a_run_that_fits_starts_and_a_long_one_is_announced(capsys):
    check_run_size(_linear_cost, 5, 100.0, available_bytes=10 * GIB)
    assert capsys.readouterr().err == ""
    check_run_size(lambda seeds, d: RunCost(0, 7200.0), 5, 100.0, available_bytes=10 * GIB)
    assert capsys.readouterr().err == (
        "hooksim: warning: this run takes roughly 2 h (estimated for two cores); Ctrl-C stops it\n"
    )
