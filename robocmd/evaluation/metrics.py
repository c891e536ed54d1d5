"""Scoring: exact match and JSON similarity (Jaccard over key-value pairs), as in the study.

Definitions (shared/design.md, made exact here):
- An output *succeeds* when its command is a member of the command language (robocmd.language.command);
  otherwise it *failed*: similarity 0, never an exact match.
- *Exact match*: the same frames in the same order, each with the same element names and the
  same normalized values (``normalize``: lower case, single spaces, no punctuation at the ends).
- *JSON similarity*: the Jaccard index |A & B| / |A | B| of the two commands' key-value pairs
  (``pairs``). Pairs are counted as a multiset, so a command that says "Taking" twice shares one
  pair with a command that says it once; with no repeats this is the plain set Jaccard. Two
  empty commands have similarity 1.

Two scales of JSON similarity, both reported:
- ``json_similarity``: the mean over ALL test commands, a failed output scoring 0 (shared/design.md).
- ``json_similarity_valid``: the mean over the SUCCESSFUL outputs only, the reference study's scale
  (its hybrid reports 0.881 with 24 % failed, which the all-outputs scale caps at 0.758). It rewards
  failing on hard commands, so compare methods on ``json_similarity``; use this one only against the study.

Grounding (shared/design.md; the command language's optional ``groundings``, which every metric
above ignores): ``grounding_accuracy``, over the gold elements whose head is grounded, the share whose
predicted element (same frame position, same element name) names the gold atom; ``grounded_em``, the
share of commands with exact frames and every gold grounding right. A prediction whose one value names several
things ("both mugs": a list of atoms, grammars/groundings.md) names a gold atom only when the gold names the same
one thing: never against HuRIC's one-atom golds. Where a map holds one fitting entity no list is ever made, so no
figure reads one.

The test split has 66 commands, so every rate also carries a seeded 95 % percentile-bootstrap
interval (``*_low``, ``*_high``; robocmd.evaluation.stats): a method is better than another only when
`robocmd compare` says so, not when its point figure is higher.
"""

from __future__ import annotations

import statistics
import string
from collections import Counter

from robocmd.evaluation.stats import bootstrap_interval
from robocmd.language.command import element_values, is_valid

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


def _grounded_values(reference: dict) -> list[tuple[int, str, int, str]]:
    """(frame position, element, value position, atom) of every grounded value of a command."""
    return [(i, element, k, atom) for i, links in enumerate(reference.get("groundings") or [])
            for element, atoms in links.items() for k, atom in enumerate(element_values(atoms))]


def grounding_hits(predicted: dict | None, reference: dict) -> tuple[int, int]:
    """(right, total) over the reference's grounded values: right when the predicted command's frame at
    the same position grounds the same element (same value position, for a list) with the same atom.
    A failed output (None or invalid) gets none right."""
    gold = _grounded_values(reference)
    if not is_valid(predicted):
        return 0, len(gold)
    said = _named_atoms(predicted)
    return sum(1 for i, e, k, atom in gold if said.get((i, e, k)) == {atom}), len(gold)


def _named_atoms(command: dict) -> dict[tuple[int, str, int], set[str]]:
    """(frame position, element, value position) -> the atoms a command names for that value: one, or, where one
    value names several things ("both mugs": a list of atoms for a one-value element), all of them. A gold atom
    is named only when it is the one atom said: a plural that names the gold thing and another does not name it
    (HuRIC's gold grounds each value with one atom, so a list is never right against it)."""
    out: dict[tuple[int, str, int], set[str]] = {}
    frames = command.get("frames") or []
    for i, links in enumerate(command.get("groundings") or []):
        elements = frames[i]["elements"] if i < len(frames) else {}
        for element, atoms in links.items():
            if isinstance(elements.get(element), str) and not isinstance(atoms, str):
                out[(i, element, 0)] = set(atoms)
            else:
                out.update({(i, element, k): {a} for k, a in enumerate(element_values(atoms))})
    return out


def grounding_accuracy(predicted: list[dict | None], references: list[dict]) -> float:
    """The share of the references' grounded values (over all commands) whose atom the prediction names.
    0.0 when the references ground nothing."""
    hits = [grounding_hits(p, r) for p, r in zip(predicted, references, strict=True)]
    total = sum(t for _, t in hits)
    return sum(h for h, _ in hits) / total if total else 0.0


def grounded_exact_match(predicted: dict | None, reference: dict) -> bool:
    """Frames exact and every gold grounding right (extra predicted groundings do not count against it)."""
    if not is_valid(predicted) or not exact_match(predicted, reference):
        return False
    right, total = grounding_hits(predicted, reference)
    return right == total


def grounded_em(predicted: list[dict | None], references: list[dict]) -> float:
    """The share of commands that are a ``grounded_exact_match``."""
    pairs_ = list(zip(predicted, references, strict=True))
    return sum(grounded_exact_match(p, r) for p, r in pairs_) / len(pairs_) if pairs_ else 0.0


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


def aggregate(scores: list[dict], resamples: int = 2000, seed: int = 0) -> dict:
    """The metrics of a method from its per-command scores; fractions in [0, 1].

    ``exact_match_low``/``_high`` and ``json_similarity_low``/``_high``: the 95 % percentile-bootstrap
    interval over commands (``resamples`` draws, seeded, so the same scores give the same interval).
    """
    n = len(scores)
    sims = [s["similarity"] for s in scores]
    exact = [1.0 if s["exact"] else 0.0 for s in scores]
    valid_sims = [s["similarity"] for s in scores if s["success"]]
    non_exact = [s for s in scores if not s["exact"]]
    q1, q2, q3 = quartiles(sims)
    share = (lambda k: sum(1 for s in scores if s[k]) / n) if n else (lambda k: 0.0)
    em_low, em_high = bootstrap_interval(exact, resamples=resamples, seed=seed) if n else (0.0, 0.0)
    sim_low, sim_high = bootstrap_interval(sims, resamples=resamples, seed=seed) if n else (0.0, 0.0)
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
        # the study's scale: successful outputs only (module docstring)
        "json_similarity_valid": sum(valid_sims) / len(valid_sims) if valid_sims else 0.0,
        "exact_match_low": em_low,
        "exact_match_high": em_high,
        "json_similarity_low": sim_low,
        "json_similarity_high": sim_high,
    }


HEADLINE_KEYS = {"em": "exact_match", "em_low": "exact_match_low", "em_high": "exact_match_high",
                 "sim": "json_similarity", "sim_low": "json_similarity_low", "sim_high": "json_similarity_high",
                 "sim_valid": "json_similarity_valid", "failed": "failed_rate"}


def headline(metrics: dict) -> dict:
    """The short view for `dvc metrics show`: eight figures, rounded to 4 decimals.

    Example: 45 of 66 commands exact, the other 21 at similarity 0.5, none failed:
        headline(aggregate(scores)) -> {"em": 0.6818, "em_low": 0.5754, "em_high": 0.7879, "sim": 0.8409,
                                        "sim_low": 0.7877, "sim_high": 0.8939, "sim_valid": 0.8409, "failed": 0.0}
    """
    missing = [key for key in HEADLINE_KEYS.values() if key not in metrics]
    if missing:
        raise ValueError(f"headline: metrics lack {', '.join(missing)}; compute them with robocmd.evaluation.metrics.aggregate")
    return {short: round(metrics[key], 4) for short, key in HEADLINE_KEYS.items()}


def outcome(score: dict) -> str:
    """One of exact / similar (>= 0.75) / dissimilar (< 0.75) / failed."""
    if not score["success"]:
        return "failed"
    if score["exact"]:
        return "exact"
    return "similar" if score["similarity"] >= 0.75 else "dissimilar"


PREDICTION_FIELDS = ("id", "sentence", "output", "command", "attempts")


def _confidence(prediction: dict, source: str) -> float | None:
    """A prediction's optional ``confidence`` in [0, 1] (for calibration); None when it has none."""
    value = prediction.get("confidence")
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
        raise ValueError(f"{source}: id {prediction['id']} has confidence {value!r}; write a number in [0, 1] or leave it out")
    return float(value)


def score_predictions(predictions: list[dict], references: list[dict], source: str = "predictions") -> list[dict]:
    """Per-command scores, in reference order. ``references`` are records with ``id`` and ``command``.

    Every reference must have exactly one prediction; anything else is an error naming the id.
    Each row: ``id``, ``success``, ``exact``, ``similarity``, ``attempts`` (how many were made) and
    ``confidence`` (the prediction's own, or None), so calibration can be computed from score rows.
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
                     "attempts": len(pred.get("attempts") or []), "confidence": _confidence(pred, source)})
    return rows
