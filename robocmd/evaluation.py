"""Score prediction files against the reference split (the `evaluate` stage and `robocmd score`)."""

from __future__ import annotations

from pathlib import Path

from robocmd.jsonl import read_jsonl
from robocmd.metrics import PREDICTION_FIELDS, aggregate, score_predictions


def load_references(path: str | Path) -> list[dict]:
    """Reference records (``id``, ``command``) from a split file such as data/split/test.jsonl."""
    return read_jsonl(path, required=("id", "command"))


def score_file(predictions_path: str | Path, references: list[dict]) -> tuple[dict, list[dict]]:
    """(metrics, per-command scores) of one predictions file."""
    predictions = read_jsonl(predictions_path, required=PREDICTION_FIELDS)
    scores = score_predictions(predictions, references, source=str(predictions_path))
    return aggregate(scores), scores
