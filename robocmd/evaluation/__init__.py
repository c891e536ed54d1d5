"""Scoring predictions: metrics, intervals, comparisons, calibration thresholds, plots."""
