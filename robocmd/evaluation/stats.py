"""Uncertainty for small test splits: bootstrap intervals, the exact McNemar test, calibration.

Why: the test split has 66 commands, so one command moves exact match by 1.5 points and the
95 % interval of an exact match near 0.7 is about +-0.11 wide. A method that beats another by
three commands may only be luckier. These helpers say how sure a figure is:

- ``bootstrap_interval``: percentile bootstrap of any statistic of one method's per-command values.
- ``paired_bootstrap``: the difference of two methods scored on the same commands. Resampling the
  commands jointly keeps what the two methods share (the easy and the hard commands), so the
  interval of the difference is much narrower than the two separate intervals suggest.
- ``mcnemar_exact``: the exact test for paired right/wrong outcomes; it looks only at the commands
  where the two methods disagree.
- ``expected_calibration_error`` / ``reliability_bins``: whether a method's confidence means what
  it says (of the outputs given confidence 0.8, about 80 % should be right).

Pure Python with ``random.Random(seed)``: the same seed gives the same interval on every machine.
Percentiles interpolate linearly between order statistics (numpy's default, as in metrics.quartiles).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence


def mean(values: Sequence[float]) -> float:
    """Example: mean([1, 0, 1, 1]) == 0.75"""
    return sum(values) / len(values)


def percentile(sorted_values: Sequence[float], q: float) -> float:
    """The q-quantile (0 <= q <= 1) of already sorted values, interpolating between order statistics.

    Example: percentile([0, 10, 20, 30], 0.5) == 15.0   (position 0.5 * 3 = 1.5, halfway from 10 to 20)
    """
    if not sorted_values:
        raise ValueError("percentile of no values; pass at least one value")
    position = q * (len(sorted_values) - 1)
    low = math.floor(position)
    high = min(low + 1, len(sorted_values) - 1)
    return sorted_values[low] + (position - low) * (sorted_values[high] - sorted_values[low])


def bootstrap_interval(values: Sequence[float], statistic: Callable[[Sequence[float]], float] = mean,
                       resamples: int = 2000, seed: int = 0, level: float = 0.95) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` over ``values``.

    Draws ``resamples`` samples of len(values) with replacement, computes the statistic of each, and
    returns the (1 - level) / 2 and (1 + level) / 2 percentiles of those.

    Example: bootstrap_interval([1, 1, 1]) == (1.0, 1.0); for 45 ones in 66 values, about (0.58, 0.79).
    """
    if not values:
        raise ValueError("bootstrap_interval: no values to resample; score at least one command")
    if resamples < 1:
        raise ValueError(f"bootstrap_interval: resamples={resamples}; use 1000 or more")
    if not 0 < level < 1:
        raise ValueError(f"bootstrap_interval: level={level}; give a fraction such as 0.95")
    rng = random.Random(seed)
    values = list(values)
    n = len(values)
    stats = sorted(statistic(rng.choices(values, k=n)) for _ in range(resamples))
    return percentile(stats, (1 - level) / 2), percentile(stats, (1 + level) / 2)


def paired_bootstrap(a: Sequence[float], b: Sequence[float], resamples: int = 2000, seed: int = 0,
                     level: float = 0.95) -> dict:
    """The difference of means b - a over paired per-command values, with its bootstrap interval.

    Each resample draws command indices with replacement and takes both methods' values at those
    indices, which is the same as bootstrapping the per-command differences b[i] - a[i].

    Example: paired_bootstrap([0, 0, 1], [1, 0, 1]) -> {"diff": 0.333.., "low": 0.0, "high": 1.0}
    """
    if len(a) != len(b):
        raise ValueError(f"paired_bootstrap: {len(a)} values for A but {len(b)} for B; "
                         "score both methods on the same commands")
    differences = [y - x for x, y in zip(a, b)]
    low, high = bootstrap_interval(differences, mean, resamples=resamples, seed=seed, level=level)
    return {"diff": mean(differences), "low": low, "high": high}


def mcnemar_exact(b: int, c: int) -> float:
    """Two-sided exact McNemar p-value from the discordant pair counts.

    ``b``: commands A gets right and B wrong; ``c``: B right and A wrong. Under "no difference"
    each discordant command is a fair coin, so X ~ Bin(b + c, 1/2) and p = min(1, 2 P(X <= min(b, c))).

    Example: mcnemar_exact(0, 5) == 2 * (1 / 32) == 0.0625
    """
    if b < 0 or c < 0 or int(b) != b or int(c) != c:
        raise ValueError(f"mcnemar_exact: counts must be whole numbers >= 0, got b={b}, c={c}")
    n = int(b + c)
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, k) for k in range(int(min(b, c)) + 1))
    return min(1.0, 2 * tail / 2 ** n)


def _bin_index(confidence: float, bins: int) -> int:
    """The equal-width bin [i/bins, (i+1)/bins) that holds ``confidence``; the last bin also holds 1.0.

    Checked against the bounds themselves, so 0.57 lands in [0.57, 0.58) although 0.57 * 100 < 57.
    """
    i = min(int(confidence * bins), bins - 1)
    if i + 1 < bins and (i + 1) / bins <= confidence:
        i += 1
    elif i > 0 and i / bins > confidence:
        i -= 1
    return i


def _check_calibration_input(confidences: Sequence[float], correct: Sequence[bool], bins: int) -> None:
    if len(confidences) != len(correct):
        raise ValueError(f"calibration: {len(confidences)} confidences but {len(correct)} outcomes; pass one of each per output")
    if bins < 1:
        raise ValueError(f"calibration: bins={bins}; use 10")
    for i, conf in enumerate(confidences):
        if conf is None or not 0.0 <= conf <= 1.0:
            raise ValueError(f"calibration: confidence {conf!r} of output {i} is not in [0, 1]; "
                             "drop outputs without a confidence first")


def reliability_bins(confidences: Sequence[float], correct: Sequence[bool], bins: int = 10) -> list[dict]:
    """Equal-width confidence bins over [0, 1], each with ``lower``, ``upper``, ``count``, and the
    bin's mean ``confidence`` and ``accuracy`` (both None for an empty bin). The last bin includes 1.0.

    Example: reliability_bins([0.9, 0.95, 0.2], [True, False, False], bins=2)
        -> [{"lower": 0.0, "upper": 0.5, "count": 1, "confidence": 0.2, "accuracy": 0.0},
            {"lower": 0.5, "upper": 1.0, "count": 2, "confidence": 0.925, "accuracy": 0.5}]
    """
    _check_calibration_input(confidences, correct, bins)
    members: list[list[tuple[float, bool]]] = [[] for _ in range(bins)]
    for conf, ok in zip(confidences, correct):
        members[_bin_index(conf, bins)].append((conf, bool(ok)))
    out = []
    for i, group in enumerate(members):
        count = len(group)
        out.append({"lower": i / bins, "upper": (i + 1) / bins, "count": count,
                    "confidence": sum(c for c, _ in group) / count if count else None,
                    "accuracy": sum(1 for _, ok in group if ok) / count if count else None})
    return out


def expected_calibration_error(confidences: Sequence[float], correct: Sequence[bool], bins: int = 10) -> float:
    """ECE = sum over bins of count / n * |accuracy - mean confidence|; 0.0 for no outputs.

    Example: expected_calibration_error([0.9, 0.95, 0.2], [True, False, False], bins=2)
        == 1/3 * |0 - 0.2| + 2/3 * |0.5 - 0.925| == 0.35
    """
    table = reliability_bins(confidences, correct, bins)
    n = len(confidences)
    return sum(b["count"] / n * abs(b["accuracy"] - b["confidence"]) for b in table if b["count"]) if n else 0.0
