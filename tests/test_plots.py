"""The plot files: CSV shapes DVC can draw for every method, hand-counted; PNGs that exist."""

import pytest

from robocmd.evaluation.plots import (
    outcome_counts,
    reliability_rows,
    write_outcomes,
    write_plots,
    write_reliability,
    write_similarity,
)


def score(sim, success=True, confidence=None):
    return {"success": success, "exact": success and sim == 1.0, "similarity": sim if success else 0.0,
            "confidence": confidence}


SCORES = {
    # exact, similar (0.8 >= 0.75), dissimilar (0.5), failed
    "a": [score(1.0, confidence=0.9), score(0.8, confidence=0.95), score(0.5, confidence=0.2), score(0.0, success=False)],
    # two exact, one dissimilar, one failed; no confidences at all
    "b": [score(1.0), score(1.0), score(0.25), score(0.0, success=False)],
}


def test_outcome_counts():
    assert outcome_counts(SCORES["a"]) == {"exact": 1, "similar": 1, "dissimilar": 1, "failed": 1}
    assert outcome_counts(SCORES["b"]) == {"exact": 2, "similar": 0, "dissimilar": 1, "failed": 1}


def test_similarity_csv_has_a_column_per_method(tmp_path):
    write_similarity(SCORES, tmp_path / "similarity.csv")
    # each curve sorted high to low; x = i / 4
    assert (tmp_path / "similarity.csv").read_text().splitlines() == [
        "share_of_commands,a,b", "0.25,1.0,1.0", "0.5,0.8,1.0", "0.75,0.5,0.25", "1.0,0.0,0.0"]


def test_similarity_csv_keeps_a_column_for_a_method_not_scored_yet(tmp_path):
    # dvc.yaml names every method of evaluate.methods; "c" has no predictions yet: an empty column
    write_similarity({"a": SCORES["a"]}, tmp_path / "similarity.csv", methods=["c", "a"])
    assert (tmp_path / "similarity.csv").read_text().splitlines() == [
        "share_of_commands,c,a", "0.25,,1.0", "0.5,,0.8", "0.75,,0.5", "1.0,,0.0"]


def test_outcomes_csv_counts_per_method(tmp_path):
    write_outcomes(SCORES, tmp_path / "outcomes.csv")
    assert (tmp_path / "outcomes.csv").read_text().splitlines() == [
        "method,exact,similar,dissimilar,failed", "a,1,1,1,1", "b,2,0,1,1"]


def test_reliability_rows_known_answer():
    # method a: 0.2 alone in [0.2, 0.3), not exact; 0.9 (exact) and 0.95 (not) in [0.9, 1.0]: mean 0.925, accuracy 0.5.
    # its failed output has no confidence and is left out; method b has none, so it has no rows
    assert reliability_rows(SCORES) == [
        {"method": "a", "bin_lower": 0.2, "bin_upper": 0.3, "bin_center": 0.2, "accuracy": 0.0, "count": 1},
        {"method": "a", "bin_lower": 0.9, "bin_upper": 1.0, "bin_center": 0.925, "accuracy": 0.5, "count": 2},
    ]


def test_write_reliability_csv_and_png(tmp_path):
    write_reliability(SCORES, tmp_path / "reliability.csv")
    assert (tmp_path / "reliability.csv").read_text().splitlines() == [
        "method,bin_lower,bin_upper,bin_center,accuracy,count", "a,0.2,0.3,0.2,0.0,1", "a,0.9,1.0,0.925,0.5,2"]
    assert (tmp_path / "reliability.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_write_reliability_without_confidences_writes_the_header_only(tmp_path):
    write_reliability({"b": SCORES["b"]}, tmp_path / "reliability.csv")
    assert (tmp_path / "reliability.csv").read_text() == "method,bin_lower,bin_upper,bin_center,accuracy,count\n"
    assert (tmp_path / "reliability.png").is_file()


@pytest.mark.parametrize("scores_by_method", [SCORES, {}])
def test_write_plots_writes_every_file(tmp_path, scores_by_method):
    write_plots(scores_by_method, tmp_path)
    for name in ("similarity", "outcomes", "reliability"):
        assert (tmp_path / f"{name}.csv").is_file()
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
