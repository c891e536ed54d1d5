"""Where end-to-end grounding accuracy is lost: the gold grounded values of a predictions file, by what went wrong.

    python scripts/grounding_errors.py data/cv_pooled/guided_map.jsonl --reference data/huric.jsonl
    python scripts/grounding_errors.py data/predictions/guided/test_map.jsonl --reference data/split/test.jsonl

Each gold grounded value (robocmd.evaluation.metrics.grounding_hits: the frame at the same position, the same
element, the same value position) is, in this order: right; not in the map (HuRIC's own pronoun atoms, which no
map lists); missing (the prediction has no such element there: a frame or element error); another span (the
element is there with other words); or the grounder's (the same words, another atom). Reporting only: it
chooses nothing.
"""

from __future__ import annotations

import argparse
from collections import Counter

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import _grounded_values
from robocmd.evaluation.scoring import grounded_reference
from robocmd.language.command import element_values

KINDS = ("right", "not in map", "missing", "another span", "grounder")


def value_at(command: dict, frame: int, element: str, k: int) -> str | None:
    frames = command.get("frames") or []
    if frame >= len(frames) or element not in frames[frame]["elements"]:
        return None
    values = element_values(frames[frame]["elements"][element])
    return values[k] if k < len(values) else None


def kinds(prediction: dict, reference: dict) -> Counter:
    command = prediction.get("command") or {"frames": []}
    said = {(i, e, k): a for i, e, k, a in _grounded_values(command)}
    atoms = {e["atom"] for e in (reference.get("map") or {}).get("entities", [])}
    out: Counter = Counter()
    gold = grounded_reference(reference)
    for i, element, k, atom in _grounded_values(gold):
        if said.get((i, element, k)) == atom:
            out["right"] += 1
        elif atom not in atoms:
            out["not in map"] += 1
        elif (value := value_at(command, i, element, k)) is None:
            out["missing"] += 1
        elif value != value_at(gold, i, element, k):
            out["another span"] += 1
        else:
            out["grounder"] += 1
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("predictions")
    ap.add_argument("--reference", default="data/huric.jsonl", help="the records (with map and command)")
    args = ap.parse_args()
    references = {r["id"]: r for r in read_jsonl(args.reference, required=("id", "command"))}
    total: Counter = Counter()
    for p in read_jsonl(args.predictions, required=("id",)):
        total += kinds(p, references[p["id"]])
    n = sum(total.values())
    print(f"{args.predictions}: {n} gold grounded values")
    for kind in KINDS:
        print(f"  {kind:13s} {total[kind]:5d}  {total[kind] / n:.3f}")
    reachable = n - total["not in map"]
    print(f"  grounding accuracy {total['right'] / n:.3f}; with every frame and span right and the grounder as it is, "
          f"at most {(total['right'] + total['missing'] + total['another span']) / n:.3f}; "
          f"ceiling for any map-based grounder {reachable / n:.3f}")


if __name__ == "__main__":
    main()
