"""Build the determiner cases from the corpus (issue 40): maps where two entities fit the words, and what the words say.

    python scripts/build_determiner_set.py              # data/determiners/{train,dev,test}.jsonl from data/split/
    python scripts/eval_determiners.py                  # the figures (train and dev choose; test only reports)

For each gold element of a split on which scripts/build_clarify_set.py builds its twins (a gold element linked to a
thing of the map, grounded right on the gold spans), whose value is a bare definite ("the vase": "the" and the
head phrase, nothing after it, its last word not a plural: "the plates" is already "every one") in a frame with no Source, Location or Ground (a landmark there would pick one),
the map gets a twin of the gold entity (same type and names, a new atom, far from every entity:
build_clarify_set._twin), and the sentence one of four rewrites of the value:
- ``indefinite``: "a vase" / "an apple": expect an action, grounded to one of the two;
- ``plural``: "both vases": expect both atoms, a list;
- ``superlative``: "the closest vase" and "the farthest vase", only where the map holds one robot: expect the
  one nearer (farther from) the robot;
- ``definite``: "the vase", unchanged: expect a question, as before.
The gold frames carry the rewritten value, so the cases serve the grounder alone (--spans gold) and end to end.
Deterministic: every case is a function of its record.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from build_clarify_set import _map_with, _twin, targets

from robocmd.corpus.jsonl import read_jsonl
from robocmd.grounding.mention import read_mention
from robocmd.grounding.relations import distance
from robocmd.grounding.words import is_robot, singular, words
from robocmd.language.semantic_map import SemanticMap

WHERE = ("Source", "Location", "Ground")


def plural(word: str) -> str:
    """Example: plural("glass") == "glasses", plural("battery") == "batteries", plural("mug") == "mugs"."""
    if word.endswith(("s", "x", "z", "ch", "sh")):
        return word + "es"
    if word.endswith("y") and word[-2:-1] not in tuple("aeiou"):
        return word[:-1] + "ies"
    return word + "s"


def build(records: list[dict], split: str) -> list[dict]:
    cases = []
    for record in records:
        semantic_map = SemanticMap.from_json(record["map"])
        robots = [e for e in semantic_map.entities if is_robot(e)]
        for gold, i, element, k, value, entity, right in targets(record, semantic_map):
            said = words(value)
            mention = read_mention(value)
            # a plural already ("the plates", "the keys") has no singular to rewrite: left out
            if not right or said != ["the", *mention.head] or mention.rest or singular(said[-1]) != said[-1] or isinstance(
                    gold["frames"][i]["elements"][element], list) or set(WHERE) & set(gold["frames"][i]["elements"]):
                continue
            found = re.search(r"(?<![a-z])" + re.escape(value) + r"(?![a-z])", record["sentence"], flags=re.IGNORECASE)
            if found is None:
                continue
            twin = _twin(entity, semantic_map, 1)
            raw_map = _map_with(record["map"], [twin])
            head = " ".join(mention.head)
            last = mention.head[-1]
            variants = [("indefinite", f"{'an' if head[0] in 'aeiou' else 'a'} {head}", "one"),
                        ("plural", "both " + " ".join([*mention.head[:-1], plural(last)]), "both"),
                        ("definite", f"the {head}", "ask")]
            if len(robots) == 1:
                twin_entity = SemanticMap.from_json({"entities": [twin]}).entities[0]
                near = sorted([entity, twin_entity], key=lambda e: distance(e, robots[0]))
                if distance(near[0], robots[0]) != distance(near[1], robots[0]):
                    variants += [("superlative", f"the closest {head}", near[0].atom),
                                 ("superlative", f"the farthest {head}", near[1].atom)]
            for kind, new_value, expect in variants:
                sentence = record["sentence"][: found.start()] + new_value + record["sentence"][found.end():]
                frames = json.loads(json.dumps(gold["frames"]))
                frames[i]["elements"][element] = new_value
                cases.append({"split": split, "id": record["id"], "kind": kind, "sentence": sentence,
                              "gold": {"frames": frames}, "map": raw_map,
                              "target": {"frame": i, "element": element, "index": k, "value": new_value,
                                         "atom": entity.atom},
                              "twin": twin["atom"], "expect": expect})
    for n, case in enumerate(cases):
        case["case"] = f"{split}-{n}"
    return cases


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split-dir", type=Path, default=Path("data/split"))
    ap.add_argument("--out", type=Path, default=Path("data/determiners"))
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for split in ("train", "dev", "test"):
        path = args.split_dir / f"{split}.jsonl"
        if not path.is_file():
            print(f"build_determiner_set: {path} is missing; run `python stages/convert.py && python stages/split.py`",
                  file=sys.stderr)
            return 1
        cases = build(read_jsonl(path), split)
        (args.out / f"{split}.jsonl").write_text("".join(json.dumps(c) + "\n" for c in cases), encoding="utf-8")
        kinds: dict[str, int] = {}
        for c in cases:
            kinds[c["kind"]] = kinds.get(c["kind"], 0) + 1
        print(f"{split}: {len(cases)} cases ({', '.join(f'{k} {v}' for k, v in sorted(kinds.items()))}) "
              f"-> {args.out / (split + '.jsonl')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
