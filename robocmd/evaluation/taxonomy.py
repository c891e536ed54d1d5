"""Error taxonomy: why a predicted command is not an exact match of the gold.

Each wrong command gets one category, the first of ``CATEGORIES`` that fits (so the counts add up to the
errors):
- ``failed``: no valid command came out;
- ``annotation inconsistency``: the gold is its alike group's minority reading (robocmd.evaluation.inconsistency):
  no method that reads words and map can be right on it and on its twin;
- ``Taking vs Bringing``: the frames differ, and only by Taking <-> Bringing;
- ``frame``: another frame, or a frame missing or extra;
- ``pronoun, me/you``: the frames are right and an element that differs holds a pronoun ("me", "it") in the
  gold or the prediction;
- ``attachment``: the frames are right and a phrase sits in another element: one side's value is two of the
  other side's values joined ("the book on the table" against "the book" + "on the table");
- ``element name``: the frames and the values are right, under another element name (Goal for Beneficiary);
- ``element missing or extra``: the frames are right and an element is missing or extra;
- ``span boundary``: the same elements, and a value that differs overlaps the gold's (words added or cut);
- ``other``: the same elements with values that share no word.
"""

from __future__ import annotations

from collections import Counter

from robocmd.evaluation.inconsistency import ceiling, unavoidable_ids
from robocmd.evaluation.metrics import exact_match, normalize
from robocmd.language.command import element_values, is_valid

CATEGORIES = ("failed", "annotation inconsistency", "Taking vs Bringing", "frame", "pronoun, me/you",
              "attachment", "element name", "element missing or extra", "span boundary", "other")
PRONOUNS = frozenset({"me", "you", "it", "them", "him", "her", "us", "myself", "yourself", "itself", "mine", "yours"})
DEMONSTRATIVES = frozenset({"this", "that", "these", "those", "here", "there"})  # a pronoun when it is the whole value
_SWAP = {"Taking": "Bringing", "Bringing": "Taking"}


def _values(frame: dict) -> list[tuple[str, str]]:
    return [(e, normalize(v)) for e, value in frame["elements"].items() for v in element_values(value)]


def _frames_category(predicted: dict, gold: dict) -> str | None:
    said = [f["frame"] for f in predicted["frames"]]
    meant = [f["frame"] for f in gold["frames"]]
    if said == meant:
        return None
    if len(said) == len(meant) and [_SWAP.get(f, f) if f != m else f for f, m in zip(said, meant)] == meant:
        return "Taking vs Bringing"
    return "frame"


def _frame_category(said: list[tuple[str, str]], meant: list[tuple[str, str]]) -> str | None:
    """The category of one frame whose name is right; None when its elements are right."""
    if sorted(said) == sorted(meant):
        return None
    differ = set(said) ^ set(meant)
    if any(PRONOUNS & set(value.split()) or value in DEMONSTRATIVES for _, value in differ):
        return "pronoun, me/you"
    said_texts, meant_texts = {v for _, v in said}, {v for _, v in meant}
    for one, other in ((said_texts, meant_texts), (meant_texts, said_texts)):
        if any(f"{a} {b}" in one for a in other for b in other if a != b):
            return "attachment"
    if sorted(v for _, v in said) == sorted(v for _, v in meant):
        return "element name"
    if Counter(e for e, _ in said) != Counter(e for e, _ in meant):
        return "element missing or extra"
    for element in {e for e, _ in differ}:
        a = {w for e, v in said if e == element for w in v.split()}
        b = {w for e, v in meant if e == element for w in v.split()}
        if a & b:
            return "span boundary"
    return "other"


def categorize(predicted: dict | None, gold: dict, inconsistent: bool = False) -> str | None:
    """The category of one command's error, or None when it is an exact match.

    Example:
        >>> gold = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "on the table"}}]}
        >>> categorize({"frames": [{"frame": "Bringing", "elements": {"Theme": "the book on the table"}}]}, gold)
        'attachment'
    """
    if not is_valid(predicted):
        return "failed"
    if exact_match(predicted, gold):
        return None
    if inconsistent:
        return "annotation inconsistency"
    category = _frames_category(predicted, gold)
    if category:
        return category
    ranks = [_frame_category(_values(p), _values(g)) for p, g in zip(predicted["frames"], gold["frames"])]
    found = [c for c in ranks if c]
    return min(found, key=CATEGORIES.index) if found else "other"


def taxonomy(predictions: dict[str, dict | None], golds: dict[str, dict], inconsistent: set[str] = frozenset()) -> dict:
    """Counts per category over the commands of ``golds`` (id -> gold command); ``predictions``: id -> predicted
    command (None for a failed output). Every gold id must have a prediction."""
    missing = sorted(set(golds) - set(predictions))
    if missing:
        raise ValueError(f"taxonomy: {len(missing)} commands have no prediction (first: {missing[:3]}); "
                         "give the predictions of every command scored")
    counts = Counter()
    examples: dict[str, list[str]] = {}
    for cid, gold in golds.items():
        category = categorize(predictions[cid], gold, cid in inconsistent)
        if category:
            counts[category] += 1
            examples.setdefault(category, []).append(cid)
    errors = sum(counts.values())
    return {"commands": len(golds), "errors": errors, "exact_match": round(1 - errors / len(golds), 4),
            "categories": {c: {"errors": counts[c], "share": round(counts[c] / errors, 3) if errors else 0.0,
                               "ids": examples.get(c, [])} for c in CATEGORIES}}


def error_report(records: list[dict], answers: dict[str, dict[str, dict | None]]) -> dict:
    """{"ceiling": the annotation-inconsistency figures of ``records``, "methods": each method's ``taxonomy``}.

    ``records``: the commands counted (the corpus without its test split); ``answers``: per method, id -> predicted
    command. Each method is counted on its ids among the records; a method with none of them is left out.
    """
    bound = ceiling(records)
    inconsistent, golds = unavoidable_ids(bound["groups"]), {r["id"]: r["command"] for r in records}
    methods = {}
    for name, said in answers.items():
        counted = {i: golds[i] for i in said if i in golds}
        if counted:
            methods[name] = taxonomy(said, counted, inconsistent)
    return {"ceiling": bound, "methods": methods}
