"""The limiting-Hs search: convergence on smooth responses, bracketing failures, criteria parsing."""

import math

import numpy as np
import pytest

from hooksim_core.analyses.capability_search import Criterion, next_wave_height, pooled_rms, velocity_rms
from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import N_STATS, S_COUNT, S_SUM_V_REL, S_SUMSQ_V_REL


def search(response, limit=0.2, tol=0.01):
    hs, values = [], []
    for _ in range(30):
        outcome = next_wave_height(hs, values, limit, tol)
        if outcome.next_hs_m is None:
            return outcome, len(hs)
        hs.append(outcome.next_hs_m)
        values.append(response(outcome.next_hs_m))
    raise AssertionError(f"no convergence: {list(zip(hs, values, strict=True))}")


@pytest.mark.parametrize("exponent", [0.7, 1.0, 1.3])
@pytest.mark.parametrize("scale", [0.02, 0.1, 0.5])
def test_power_law_responses_converge_in_few_evaluations(exponent, scale):
    outcome, evaluations = search(lambda hs: scale * hs**exponent)
    exact = (0.2 / scale) ** (1 / exponent)
    if exact < 0.1 or exact >= 10.0:
        assert outcome.limiting_hs_m is None
        assert outcome.message == ("limit below 0.1 m" if exact < 0.1 else "limit above 10 m")
        return
    assert outcome.message == "converged"
    assert outcome.limiting_hs_m == pytest.approx(exact, abs=0.01)
    assert evaluations <= 5


def test_a_bent_response_still_converges():
    # Quadratic roll damping and a stiffening GZ bend the RMS below proportionality at large Hs.
    def response(hs):
        return 0.08 * hs / (1 + 0.15 * hs) + 0.002 * np.sin(3 * hs)

    outcome, evaluations = search(response)
    hs = np.linspace(0.1, 10, 200001)
    exact = hs[np.argmax(response(hs) > 0.2)]
    assert outcome.limiting_hs_m == pytest.approx(exact, abs=0.01)
    assert evaluations <= 7


def test_limits_outside_the_range_are_reported_not_raised():
    assert search(lambda hs: 10.0 * hs)[0].message == "limit below 0.1 m"
    assert search(lambda hs: 0.001 * hs)[0].message == "limit above 10 m"
    assert search(lambda hs: 0.0 * hs)[0].message == "limit above 10 m"


def test_criteria_are_parsed_with_clear_errors():
    assert Criterion.parse("relative:0.2") == Criterion("relative", 0.2)
    for text, message in [
        ("sideways:0.2", "unknown criterion"),
        ("relative", "unknown criterion"),
        ("absolute:fast", "is not a number"),
        ("absolute:-1", "must be a finite number > 0"),
        ("absolute:nan", "must be a finite number > 0"),
    ]:
        with pytest.raises(InputError, match=message):
            Criterion.parse(text)


def test_velocity_rms_from_statistics():
    rng = np.random.default_rng(3)
    v = rng.normal(0.1, 0.3, size=(5000, 3))
    stats = np.zeros(N_STATS)
    stats[S_SUM_V_REL : S_SUM_V_REL + 3], stats[S_SUMSQ_V_REL : S_SUMSQ_V_REL + 3] = v.sum(0), (v**2).sum(0)
    stats[S_COUNT] = len(v)
    assert velocity_rms(stats, "relative") == pytest.approx(math.sqrt(v.var(axis=0).sum()), rel=1e-9)
    assert pooled_rms(np.array([0.1, 0.2])) == pytest.approx(math.sqrt((0.01 + 0.04) / 2))


@pytest.mark.parametrize(("breaks_above_m", "slope"), [(3.0, 0.05), (1.5, 0.1)])
def test_a_diverged_run_counts_as_too_high(breaks_above_m, slope):
    """Above ``breaks_above_m`` the integrator diverges (inf): the limit is there, below the 4 m and 2 m that
    the finite values alone would give (a divergence counted as meeting the criterion would end at the top
    of the range instead)."""
    outcome, _ = search(lambda hs: math.inf if hs > breaks_above_m else slope * hs)
    assert outcome.message == "converged"
    assert outcome.limiting_hs_m == pytest.approx(breaks_above_m, abs=0.011)
