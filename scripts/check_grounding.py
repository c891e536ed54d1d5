"""The grounder alone, on GOLD frames (gold spans): how often it names the gold atom, and why not.

    python scripts/check_grounding.py                # data/split/train.jsonl
    python scripts/check_grounding.py --split dev    # tune on train, confirm on dev; test only to report

Needs data/split/<split>.jsonl (`python stages/convert.py && python stages/split.py`). Prints the
grounding accuracy over the gold elements with a grounded head (robocmd.evaluation.metrics.grounding_accuracy),
the same over those whose gold atom is in the command's map (the ones a map-based grounder can name:
HuRIC grounds pronouns to atoms of their own, such as it_1484050913165), the failures per kind, and
examples. A failure's kind is the first that applies: pronoun, me/you, not in map (the gold atom is
not in the map), same type (the map has two entities of the gold one's type), multi-word (the gold
entity's names have several words), no lexical match (the rest).
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

from robocmd.corpus.huric import gold_command
from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import grounding_accuracy
from robocmd.grounding.ground import ROBOT_WORDS, SPEAKER_WORDS, _entity_names, ground, read_mention
from robocmd.language.command import element_values
from robocmd.language.semantic_map import SemanticMap

KINDS = ("pronoun", "me/you", "not in map", "same type", "multi-word", "no lexical match")


def failure_kind(value: str, atom: str, semantic_map: SemanticMap) -> str:
    mention = read_mention(value)
    if mention.pronoun:
        return "pronoun"
    if len(mention.head) == 1 and mention.head[0] in SPEAKER_WORDS | ROBOT_WORDS:
        return "me/you"
    entity = semantic_map.entity(atom)
    if entity is None:
        return "not in map"
    if sum(1 for e in semantic_map.entities if e.type == entity.type) > 1:
        return "same type"
    if any(" " in name for name in _entity_names(entity)):
        return "multi-word"
    return "no lexical match"


def check(records: list[dict]) -> dict:
    golds, preds, failures = [], [], []
    reachable = [0, 0]  # right, total over gold atoms in the map
    for record in records:
        gold = gold_command(record, grounded=True)
        semantic_map = SemanticMap.from_json(record["map"])
        predicted = {"frames": gold["frames"], "groundings": ground(gold, record["tokens"], semantic_map)}
        golds.append(gold)
        preds.append(predicted)
        for i, links in enumerate(gold["groundings"]):
            for element, atoms in links.items():
                said = element_values(predicted["groundings"][i].get(element) or [])
                values = element_values(gold["frames"][i]["elements"][element])
                for k, atom in enumerate(element_values(atoms)):
                    right = k < len(said) and said[k] == atom
                    if semantic_map.entity(atom) is not None:
                        reachable[0] += right
                        reachable[1] += 1
                    if not right:
                        failures.append({"id": record["id"], "sentence": record["sentence"], "element": element,
                                         "value": values[k], "gold": atom, "predicted": said[k] if k < len(said) else None,
                                         "kind": failure_kind(values[k], atom, semantic_map)})
    return {"accuracy": grounding_accuracy(preds, golds), "total": sum(len(element_values(a)) for g in golds
                                                                      for links in g["groundings"] for a in links.values()),
            "reachable_accuracy": reachable[0] / reachable[1] if reachable[1] else 0.0, "reachable": reachable[1],
            "failures": failures}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", default="train", choices=("train", "dev", "test"))
    ap.add_argument("--split-dir", type=Path, default=Path("data/split"))
    ap.add_argument("--examples", type=int, default=10)
    args = ap.parse_args(argv)
    path = args.split_dir / f"{args.split}.jsonl"
    if not path.is_file():
        print(f"check_grounding: {path} is missing; run `python stages/convert.py && python stages/split.py`",
              file=sys.stderr)
        return 1
    records = read_jsonl(path, required=("id", "tokens", "frames", "map"))
    result = check(records)
    failures = result["failures"]
    print(f"{args.split}: {len(records)} commands, {result['total']} gold elements with a grounded head")
    print(f"grounding accuracy (gold spans): {result['accuracy']:.3f}")
    print(f"  on the {result['reachable']} whose gold atom is in the map: {result['reachable_accuracy']:.3f}")
    counts = Counter(f["kind"] for f in failures)
    print(f"failures: {len(failures)}: " + ", ".join(f"{kind} {counts[kind]}" for kind in KINDS))
    for f in failures[: args.examples]:
        print(f"  [{f['kind']}] {f['id']} {f['sentence']!r}: {f['element']} {f['value']!r} "
              f"-> {f['predicted']} (gold {f['gold']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
