"""Scoring: exact match and JSON similarity (Jaccard over key-value pairs), as in the study.

Definitions (shared/design.md, made exact here):
- An output *succeeds* when its command is a member of the command language (robocmd.command);
  otherwise it *failed*: similarity 0, never an exact match.
- *Exact match*: the same frames in the same order, each with the same element names and the
  same normalized values (``normalize``: lower case, single spaces, no punctuation at the ends).
- *JSON similarity*: the Jaccard index |A & B| / |A | B| of the two commands' key-value pairs
  (``pairs``). Pairs are counted as a multiset, so a command that says "Taking" twice shares one
  pair with a command that says it once; with no repeats this is the plain set Jaccard. Two
  empty commands have similarity 1.
"""

from __future__ import annotations

import statistics
import string
from collections import Counter

from robocmd.command import element_values, is_valid

_PUNCTUATION = string.punctuation + string.whitespace


def normalize(value: str) -> str:
    """Example: normalize(" To the  Kitchen. ") == "to the kitchen" """
    return " ".join(value.lower().split()).strip(_PUNCTUATION)


def pairs(command: dict) -> Counter:
    """The key-value pairs of a command, as a multiset.

    Example:
        {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}]}
        -> {"frame=Bringing": 1, "Bringing.Theme=the book": 1, "Bringing.Goal=to the kitchen": 1}
    """
    out: Counter = Counter()
    for frame in command["frames"]:
        name = frame["frame"]
        out[f"frame={name}"] += 1
        for element, value in frame["elements"].items():
            for v in element_values(value):
                out[f"{name}.{element}={normalize(v)}"] += 1
    return out


def similarity(predicted: dict, reference: dict) -> float:
    """Multiset Jaccard index of ``pairs``; 1.0 when both commands are empty."""
    a, b = pairs(predicted), pairs(reference)
    union = sum((a | b).values())
    return 1.0 if union == 0 else sum((a & b).values()) / union


def _normalized_frames(command: dict) -> list:
    return [(f["frame"], sorted((e, [normalize(v) for v in element_values(val)]) for e, val in f["elements"].items()))
            for f in command["frames"]]


def exact_match(predicted: dict, reference: dict) -> bool:
    return _normalized_frames(predicted) == _normalized_frames(reference)


def score_one(predicted: dict | None, reference: dict) -> dict:
    """Scores of one output: ``success``, ``exact``, ``similarity``."""
    if not is_valid(predicted):
        return {"success": False, "exact": False, "similarity": 0.0}
    return {"success": True, "exact": exact_match(predicted, reference), "similarity": similarity(predicted, reference)}


def quartiles(values: list[float]) -> tuple[float, float, float]:
    """Q1, median, Q3 by linear interpolation between order statistics (numpy's default)."""
    if not values:
        return (0.0, 0.0, 0.0)
    if len(values) == 1:
        return (values[0],) * 3
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return (q1, q2, q3)


def aggregate(scores: list[dict]) -> dict:
    """The metrics of a method from its per-command scores; fractions in [0, 1]."""
    n = len(scores)
    sims = [s["similarity"] for s in scores]
    non_exact = [s for s in scores if not s["exact"]]
    q1, q2, q3 = quartiles(sims)
    share = (lambda k: sum(1 for s in scores if s[k]) / n) if n else (lambda k: 0.0)
    return {
        "n": n,
        "exact_match": share("exact"),
        "json_similarity": sum(sims) / n if n else 0.0,
        "success_rate": share("success"),
        "failed_rate": 1.0 - share("success") if n else 0.0,
        # of the outputs that are not exact, the share that is still close (similarity >= 0.75)
        "non_em_similarity_ge_075": (sum(1 for s in non_exact if s["similarity"] >= 0.75) / len(non_exact)) if non_exact else 0.0,
        "similarity_q1": q1,
        "similarity_median": q2,
        "similarity_q3": q3,
    }


def outcome(score: dict) -> str:
    """One of exact / similar (>= 0.75) / dissimilar (< 0.75) / failed."""
    if not score["success"]:
        return "failed"
    if score["exact"]:
        return "exact"
    return "similar" if score["similarity"] >= 0.75 else "dissimilar"


PREDICTION_FIELDS = ("id", "sentence", "output", "command", "attempts")


def score_predictions(predictions: list[dict], references: list[dict], source: str = "predictions") -> list[dict]:
    """Per-command scores, in reference order. ``references`` are records with ``id`` and ``command``.

    Every reference must have exactly one prediction; anything else is an error naming the id.
    """
    by_id: dict[str, dict] = {}
    for p in predictions:
        if p["id"] in by_id:
            raise ValueError(f"{source}: id {p['id']} is predicted twice; keep one line per test command")
        by_id[p["id"]] = p
    wanted = {r["id"] for r in references}
    extra = sorted(set(by_id) - wanted)
    if extra:
        raise ValueError(f"{source}: ids {extra[:5]} are not in the reference split; predict the test split only")
    missing = [r["id"] for r in references if r["id"] not in by_id]
    if missing:
        raise ValueError(f"{source}: no prediction for ids {missing[:5]} ({len(missing)} in all); rerun the method's infer stage")
    rows = []
    for ref in references:
        pred = by_id[ref["id"]]
        rows.append({"id": ref["id"], **score_one(pred.get("command"), ref["command"]),
                     "attempts": len(pred.get("attempts") or [])})
    return rows
