"""Confidence calibration: one function, used by the parser, guided, the threshold fit and the CV report.

A method's raw confidence (a probability-like score in [0, 1]) is mapped to ``raw ** power``. The power is
fitted on dev commands against exact match (robocmd.evaluation.thresholds.fit_power), so that a confidence of 0.6 is
right about 60 % of the time; a power above 1 corrects an over-confident method.
"""

from __future__ import annotations


def calibrated(raw: float | None, power: float) -> float | None:
    """``raw ** power``, with ``raw`` clipped to [0, 1]; no confidence (None) stays None."""
    if raw is None:
        return None
    return min(1.0, max(0.0, float(raw))) ** power
