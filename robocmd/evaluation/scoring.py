"""Score prediction files against the reference split (the `evaluate` stage, `robocmd score`, `robocmd compare`).

Beside accuracy on the test split, a method is judged on trust (shared/design.md):
- ``false_action_rate``: non-commands (the non-command set's test part) that got at least one frame;
- ``false_abstain_rate``: HuRIC test commands answered with no frames on purpose (abstained or unsure;
  a failed output is counted in ``failed_rate`` instead);
- ``exact_match_typed``: exact match on the as-typed variant of the test split;
- ``exact_match_wrapped``: exact match on the wrapped variant (robocmd.corpus.wrapping: "hey robot, ... thanks");
- ``false_action_by_category``: the false-action rate of each non-command category of the test part;
- ``ece``: the expected calibration error of the confidence against exact match on the test split.

With the robot's map (the ``test_map`` set: the test split, each command parsed with its record's map), a
method is also judged on what it acts on (``map``): ``exact_match`` of its frames (a method that reads the
map, grammar_nlu, may choose other frames with it), and against the gold atoms (robocmd.evaluation.metrics)
``grounding_accuracy`` and ``grounded_em``.
"""

from __future__ import annotations

from pathlib import Path

from robocmd.corpus.huric import gold_command
from robocmd.corpus.jsonl import read_jsonl
from robocmd.corpus.noncommands import CATEGORIES
from robocmd.evaluation.metrics import PREDICTION_FIELDS, aggregate, grounded_em, grounding_accuracy, score_predictions
from robocmd.evaluation.metrics import headline as accuracy_headline
from robocmd.evaluation.stats import expected_calibration_error, reliability_bins
from robocmd.language.results import is_failure


def load_references(path: str | Path) -> list[dict]:
    """Reference records (``id``, ``command``) from a split file such as data/split/test.jsonl."""
    return read_jsonl(path, required=("id", "command"))


def score_file(predictions_path: str | Path, references: list[dict], **aggregate_options) -> tuple[dict, list[dict]]:
    """(metrics, per-command scores) of one predictions file."""
    predictions = read_jsonl(predictions_path, required=PREDICTION_FIELDS)
    scores = score_predictions(predictions, references, source=str(predictions_path))
    return aggregate(scores, **aggregate_options), scores


def grounded_reference(record: dict) -> dict:
    """The gold command with its gold groundings: from the record's annotated frames (stage convert's
    element atoms) when it has them, else its ``command`` as written (which may carry ``groundings``)."""
    return gold_command(record, grounded=True) if record.get("frames") else record["command"]


def map_figures(predictions: list[dict], records: list[dict], **aggregate_options) -> tuple[dict, list[dict]]:
    """(figures, per-command scores) of the predictions made with maps: exact match on frames (with its
    interval), grounding accuracy and grounded exact match against the gold atoms."""
    scores = score_predictions(predictions, records, source="test_map")
    frames = aggregate(scores, **aggregate_options)
    by_id = {p["id"]: p.get("command") for p in predictions}
    said = [by_id[r["id"]] for r in records]
    gold = [grounded_reference(r) for r in records]
    figures = {"exact_match": frames["exact_match"], "exact_match_low": frames["exact_match_low"],
               "exact_match_high": frames["exact_match_high"], "grounding_accuracy": grounding_accuracy(said, gold),
               "grounded_em": grounded_em(said, gold), "n": len(records)}
    return figures, scores


def prediction_row(record: dict, result: dict) -> dict:
    """One line of a predictions file: the record's id and sentence, the result, and ``command: null``
    for a failure, so that the metrics count a fallback as a failed output rather than an answer."""
    return {"id": record["id"], "sentence": record["sentence"], **result,
            "command": None if is_failure(result) else result["command"]}


def acts(prediction: dict) -> bool:
    """Whether the robot would act: a valid command with at least one frame."""
    command = prediction.get("command")
    return bool(command and command.get("frames"))


def chose_no_frames(prediction: dict) -> bool:
    """An answer of no frames on purpose (abstain, unsure, refused input); a failed output (command null) is not."""
    command = prediction.get("command")
    return command is not None and not command.get("frames")


def rate(predicate, predictions: list[dict]) -> float:
    return sum(1 for p in predictions if predicate(p)) / len(predictions) if predictions else 0.0


def calibration(scores: list[dict], bins: int = 10) -> tuple[float | None, list[dict]]:
    """(ECE, reliability bins) of the scores' confidences against exact match; (None, []) without confidences."""
    rows = [s for s in scores if s.get("confidence") is not None]
    if not rows or len(rows) < len(scores):
        return None, []
    confidences = [s["confidence"] for s in rows]
    correct = [bool(s["exact"]) for s in rows]
    return expected_calibration_error(confidences, correct, bins), reliability_bins(confidences, correct, bins)


def evaluate_method(pred_dir: Path, split_dir: Path, resamples: int = 2000, seed: int = 0,
                    bins: int = 10) -> tuple[dict, dict[str, list[dict]]]:
    """(details, per-command scores by set) of one method's predictions directory (stage infer@<method>)."""
    test_refs = load_references(split_dir / "test.jsonl")
    test, test_scores = score_file(pred_dir / "test.jsonl", test_refs, resamples=resamples, seed=seed)
    typed, typed_scores = score_file(pred_dir / "typed.jsonl", test_refs, resamples=resamples, seed=seed)
    wrapped, wrapped_scores = score_file(pred_dir / "wrapped.jsonl", test_refs, resamples=resamples, seed=seed)
    # dev: the part every choice is made on; beside test so that a seed sweep shows the spread on both
    dev, _ = score_file(pred_dir / "dev.jsonl", load_references(split_dir / "dev.jsonl"), resamples=resamples, seed=seed)
    map_records = read_jsonl(split_dir / "test.jsonl", required=("id", "command"))
    with_map, map_scores = map_figures(read_jsonl(pred_dir / "test_map.jsonl", required=PREDICTION_FIELDS), map_records,
                                       resamples=resamples, seed=seed)
    noncommands = read_jsonl(pred_dir / "noncommands.jsonl", required=PREDICTION_FIELDS)
    categories = {r["id"]: r["category"] for r in read_jsonl(split_dir / "noncommands_test.jsonl", required=("id", "category"))}
    test_predictions = read_jsonl(pred_dir / "test.jsonl", required=PREDICTION_FIELDS)
    ece, reliability = calibration(test_scores, bins)
    trust = {
        "false_action_rate": rate(acts, noncommands),
        "false_abstain_rate": rate(chose_no_frames, test_predictions),
        "exact_match_typed": typed["exact_match"],
        "exact_match_wrapped": wrapped["exact_match"],
        "false_action_by_category": false_action_by_category(noncommands, categories),
        "ece": ece,
        "n_noncommands": len(noncommands),
    }
    details = {"test": test, "dev": dev, "typed": typed, "wrapped": wrapped, "map": with_map, "trust": trust, "reliability": reliability}
    nc_scores = [{"id": p["id"], "category": categories.get(p["id"]), "acts": acts(p), "confidence": p.get("confidence")}
                 for p in noncommands]
    return details, {"test": test_scores, "typed": typed_scores, "wrapped": wrapped_scores, "test_map": map_scores,
                     "noncommands": nc_scores}


def false_action_by_category(noncommands: list[dict], categories: dict[str, str]) -> dict[str, float]:
    """The false-action rate of each category (robocmd.corpus.noncommands.CATEGORIES order), from predictions and id -> category.

    Example: two "prohibition" predictions, one with a frame -> {"prohibition": 0.5}
    """
    missing = sorted({p["id"] for p in noncommands} - set(categories))
    if missing:
        raise ValueError(f"non-command ids {missing[:5]} have no category in the split; rerun the split and infer stages")
    by_category: dict[str, list[dict]] = {}
    for p in noncommands:
        by_category.setdefault(categories[p["id"]], []).append(p)
    return {c: rate(acts, by_category[c]) for c in CATEGORIES if c in by_category}


def headline(details: dict) -> dict[str, float | None]:
    """The figures of `dvc metrics show`, by name (report stage: one file per figure, one column per method)."""
    trust = details["trust"]
    r = (lambda v: None if v is None else round(v, 4))
    return {**accuracy_headline(details["test"]), "em_typed": r(trust["exact_match_typed"]),
            "em_wrapped": r(trust["exact_match_wrapped"]),
            "em_map": r(details["map"]["exact_match"]), "grounding_accuracy": r(details["map"]["grounding_accuracy"]),
            "grounded_em": r(details["map"]["grounded_em"]),
            "false_action": r(trust["false_action_rate"]), "false_abstain": r(trust["false_abstain_rate"]),
            "ece": r(trust["ece"]),
            "false_action_by_category": {c: r(v) for c, v in trust["false_action_by_category"].items()}}
