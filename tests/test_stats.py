"""Known answers for the statistics, each derived by hand in the comment beside it."""

import math

import pytest

from robocmd.evaluation.stats import (
    bootstrap_interval,
    expected_calibration_error,
    mcnemar_exact,
    mean,
    paired_bootstrap,
    percentile,
    reliability_bins,
)

# 66 commands, 45 right: the shape of a real method on the test split
SPLIT = [1] * 45 + [0] * 21


@pytest.mark.parametrize("q, expected", [
    (0.0, 0.0), (1.0, 30.0),
    (0.5, 15.0),   # position 0.5 * 3 = 1.5: halfway between 10 and 20
    (0.25, 7.5),   # position 0.75: three quarters of the way from 0 to 10
])
def test_percentile(q, expected):
    assert percentile([0, 10, 20, 30], q) == pytest.approx(expected)


@pytest.mark.parametrize("b, c, expected", [
    (0, 5, 2 * (1 / 32)),            # n = 5: P(X <= 0) = 1/32
    (5, 0, 2 * (1 / 32)),            # symmetric in b and c
    (1, 9, 2 * (11 / 1024)),         # n = 10: P(X <= 1) = (C(10,0) + C(10,1)) / 2^10 = 11/1024 -> 0.021484375
    (2, 8, 2 * (56 / 1024)),         # P(X <= 2) = (1 + 10 + 45) / 1024 -> 0.109375
    (3, 3, 1.0),                     # n = 6: 2 * P(X <= 3) = 2 * 42/64 > 1, capped at 1
    (0, 1, 1.0),                     # one discordant command proves nothing: 2 * 1/2
    (0, 0, 1.0),                     # no discordant command at all
])
def test_mcnemar_exact(b, c, expected):
    assert mcnemar_exact(b, c) == pytest.approx(expected)


def test_mcnemar_exact_is_exact():
    assert mcnemar_exact(1, 9) == 0.021484375  # 22/1024 is exact in binary floating point


@pytest.mark.parametrize("b, c", [(-1, 3), (1.5, 2)])
def test_mcnemar_rejects_bad_counts(b, c):
    with pytest.raises(ValueError, match="whole numbers"):
        mcnemar_exact(b, c)


def test_bootstrap_is_deterministic_for_a_seed():
    assert bootstrap_interval(SPLIT, seed=3) == bootstrap_interval(SPLIT, seed=3)
    assert bootstrap_interval(SPLIT, seed=3) != bootstrap_interval(SPLIT, seed=4)


def test_bootstrap_contains_the_mean_and_constant_sample_has_zero_width():
    low, high = bootstrap_interval(SPLIT)
    assert low < 45 / 66 < high
    assert bootstrap_interval([0.5] * 7) == (0.5, 0.5)


def test_bootstrap_matches_the_normal_approximation():
    """p = 45/66 = 0.682: the normal 95 % half-width is 1.96 * sqrt(p (1 - p) / 66) = 1.96 * 0.0573 = 0.112;
    the bootstrap of a proportion should agree within 0.02."""
    low, high = bootstrap_interval(SPLIT, resamples=2000, seed=0)
    p = 45 / 66
    assert (high - low) / 2 == pytest.approx(1.96 * math.sqrt(p * (1 - p) / 66), abs=0.02)


def test_bootstrap_of_another_statistic_and_level():
    # max of two draws from [0, 1] is 0 only when both draws are 0: probability 1/4 > 2.5 %, so low = 0, high = 1
    assert bootstrap_interval([0, 1], statistic=max) == (0, 1)
    low90, high90 = bootstrap_interval(SPLIT, level=0.90)
    low99, high99 = bootstrap_interval(SPLIT, level=0.99)
    assert low99 < low90 and high90 < high99


def test_bootstrap_rejects_no_values():
    with pytest.raises(ValueError, match="no values"):
        bootstrap_interval([])


def test_paired_bootstrap_known_cases():
    # identical methods: every per-command difference is 0
    assert paired_bootstrap(SPLIT, SPLIT) == {"diff": 0.0, "low": 0.0, "high": 0.0}
    # differences [1, 0, 0]: diff 1/3; a resample of 3 is all zeros with probability 8/27 and all ones with
    # 1/27, both above 2.5 %, so the interval runs from 0 to 1
    assert paired_bootstrap([0, 0, 1], [1, 0, 1]) == {"diff": pytest.approx(1 / 3), "low": 0.0, "high": 1.0}


def test_paired_bootstrap_keeps_what_the_methods_share():
    """B = A plus three more right commands. No per-command difference is negative, so the paired
    interval cannot go below 0, while the two separate intervals overlap almost entirely."""
    better = [1] * 48 + [0] * 18
    result = paired_bootstrap(SPLIT, better)
    assert result["diff"] == pytest.approx(3 / 66)
    assert result["low"] >= 0.0 and result["high"] > result["diff"]
    low_b, _ = bootstrap_interval(better)
    _, high_a = bootstrap_interval(SPLIT)
    assert low_b < high_a


def test_paired_bootstrap_needs_pairs():
    with pytest.raises(ValueError, match="same commands"):
        paired_bootstrap([1, 0], [1])


def test_reliability_bins_known_answer():
    # 0.2 -> [0, 0.5); 0.9 and 0.95 -> [0.5, 1.0]: mean confidence 0.925, one of two right
    assert reliability_bins([0.9, 0.95, 0.2], [True, False, False], bins=2) == [
        {"lower": 0.0, "upper": 0.5, "count": 1, "confidence": 0.2, "accuracy": 0.0},
        {"lower": 0.5, "upper": 1.0, "count": 2, "confidence": pytest.approx(0.925), "accuracy": 0.5},
    ]


@pytest.mark.parametrize("confidence, bins, index", [
    (0.0, 10, 0), (1.0, 10, 9),   # the last bin includes 1.0
    (0.1, 10, 1),                 # a lower bound belongs to its own bin
    (0.57, 100, 57),              # 0.57 * 100 = 56.99999999999999, still bin [0.57, 0.58)
])
def test_reliability_bin_edges(confidence, bins, index):
    table = reliability_bins([confidence], [True], bins=bins)
    assert [b["count"] for b in table].index(1) == index
    assert table[index - 1 if index else index + 1]["confidence"] is None  # an empty bin has no mean


@pytest.mark.parametrize("confidences, correct, expected", [
    # one bin [0.2, 0.3): confidence 0.25, accuracy 1/4: perfectly calibrated
    ([0.25] * 4, [True, False, False, False], 0.0),
    # always sure, right half the time: |0.5 - 1.0| = 0.5
    ([1.0] * 4, [True, True, False, False], 0.5),
    # bins=10: 0.2 in [0.2, 0.3) (acc 0), 0.9 and 0.95 in [0.9, 1.0] (conf 0.925, acc 0.5):
    # 1/3 * 0.2 + 2/3 * 0.425 = 0.35
    ([0.9, 0.95, 0.2], [True, False, False], 0.35),
    ([], [], 0.0),
])
def test_expected_calibration_error(confidences, correct, expected):
    assert expected_calibration_error(confidences, correct) == pytest.approx(expected)


@pytest.mark.parametrize("confidences, correct, message", [
    ([0.5, None], [True, False], "not in \\[0, 1\\]"), ([1.2], [True], "output 0"), ([0.5], [], "one of each")])
def test_calibration_rejects_bad_input(confidences, correct, message):
    with pytest.raises(ValueError, match=message):
        expected_calibration_error(confidences, correct)


def test_mean():
    assert mean([1, 0, 1, 1]) == 0.75
