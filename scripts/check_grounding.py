"""The grounder alone, on GOLD frames (gold spans): how often it names the gold atom, and why not.

    python scripts/check_grounding.py                # data/split/train.jsonl
    python scripts/check_grounding.py --split dev    # tune on train, confirm on dev; test only to report
    python scripts/check_grounding.py --split train dev --lexicon none   # train + dev pooled; no type vocabulary

Needs data/split/<split>.jsonl (`python stages/convert.py && python stages/split.py`). Prints the
grounding accuracy over the gold elements with a grounded head (robocmd.evaluation.metrics.grounding_accuracy),
the same over those whose gold atom is in the command's map (the ones a map-based grounder can name:
HuRIC grounds pronouns to atoms of their own, such as it_1484050913165), the failures per kind, and
examples, and the wrong atoms: gold elements grounded to an atom other than the gold one (a miss that asks is
not wrong; one that names another entity is). The type vocabulary is the lexicon's (--lexicon, data/lexicon.json:
counted on the training split), as the parser reads it. A failure's kind is the first that applies: pronoun, me/you, not in map (the gold atom is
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
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.type_vocabulary import read_type_vocabulary
from robocmd.language.command import element_values
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.lexicon import load_lexicon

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


def check(records: list[dict], vocabulary: dict[str, set[str]] | None = None) -> dict:
    golds, preds, failures = [], [], []
    reachable = [0, 0]  # right, total over gold atoms in the map
    for record in records:
        gold = gold_command(record, grounded=True)
        semantic_map = SemanticMap.from_json(record["map"])
        use_vocabulary(semantic_map, vocabulary)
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
            "failures": failures, "wrong": sum(1 for f in failures if f["predicted"] is not None)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", nargs="+", default=["train"], choices=("train", "dev", "test"),
                    help="one split, or several pooled")
    ap.add_argument("--split-dir", type=Path, default=Path("data/split"))
    ap.add_argument("--examples", type=int, default=10)
    ap.add_argument("--lexicon", default="data/lexicon.json",
                    help="the lexicon whose type_vocabulary the grounder reads (stage lexicon's), or 'none'")
    args = ap.parse_args(argv)
    records = []
    for split in args.split:
        path = args.split_dir / f"{split}.jsonl"
        if not path.is_file():
            print(f"check_grounding: {path} is missing; run `python stages/convert.py && python stages/split.py`",
                  file=sys.stderr)
            return 1
        records += read_jsonl(path, required=("id", "tokens", "frames", "map"))
    vocabulary = None
    if args.lexicon != "none":
        if not Path(args.lexicon).is_file():
            print(f"check_grounding: {args.lexicon} is missing; run `python stages/lexicon.py`, or give "
                  "--lexicon none", file=sys.stderr)
            return 1
        vocabulary = read_type_vocabulary(load_lexicon(args.lexicon))
    result = check(records, vocabulary)
    failures = result["failures"]
    print(f"{' + '.join(args.split)}: {len(records)} commands, {result['total']} gold elements with a grounded head")
    print(f"grounding accuracy (gold spans): {result['accuracy']:.3f}")
    print(f"  on the {result['reachable']} whose gold atom is in the map: {result['reachable_accuracy']:.3f}")
    print(f"wrong atoms (grounded to an atom other than the gold one): {result['wrong']}")
    counts = Counter(f["kind"] for f in failures)
    print(f"failures: {len(failures)}: " + ", ".join(f"{kind} {counts[kind]}" for kind in KINDS))
    for f in failures[: args.examples]:
        print(f"  [{f['kind']}] {f['id']} {f['sentence']!r}: {f['element']} {f['value']!r} "
              f"-> {f['predicted']} (gold {f['gold']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
