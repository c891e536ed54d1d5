"""DVC stage `probes`: the standing probes -> metrics/probes.json (counts; robocmd.evaluation.probes says each).

    python stages/probes.py                 # the figures; docs_tables writes the pages' tables from them
    python stages/probes.py --misses 20     # and the first 20 misses of the grounder and of the round trip per split

- clarify: data/probes/clarify/ through CommandParser (params.yaml's infer.grammar_nlu, the lexicon stage's type
  vocabulary) with each case's map, then every answer through parser.clarify; train+dev (design) and test (report);
- determiners: data/probes/determiners/ end to end, and the grounder alone on the cases' gold frames (gold_spans);
- grounding: the grounder alone on the gold frames of each split, and of train + dev pooled (the designs' figure);
- realizer: each gold command realized without its sentence and parsed back by grammar_nlu (the lexicon, default
  NLUParams, no map), per split.
"""

from __future__ import annotations

import argparse
import json

from _params import PARAMS, ROOT

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.evaluation.probes import (
    clarify_counts,
    determiner_counts,
    frame_names,
    gold_results,
    grounding_counts,
    grounding_failures,
    round_trip_counts,
)
from robocmd.grounding.type_vocabulary import read_type_vocabulary
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import GrammarNLU
from robocmd.parser import CommandParser

GROUPS = {"train+dev": ("train", "dev"), "test": ("test",)}   # train and dev choose designs; test only reports
SPLITS = ("train", "dev", "test")
OUTPUT = ROOT / "metrics/probes.json"


def cases(name: str, splits: tuple[str, ...]) -> list[dict]:
    return [c for split in splits for c in read_jsonl(ROOT / f"data/probes/{name}/{split}.jsonl")]


def predicted(parser: CommandParser, group: list[dict]) -> list[dict]:
    return parser.predict_many([c["sentence"] for c in group], [SemanticMap.from_json(c["map"]) for c in group])


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--misses", type=int, default=0, help="misses listed per split (grounder, round trip)")
    misses = ap.parse_args(argv).misses
    parser = CommandParser.from_params("grammar_nlu", PARAMS, strict=True)
    lexicon = json.loads((ROOT / config.LEXICON_FILE).read_text(encoding="utf-8"))
    vocabulary = read_type_vocabulary(lexicon)
    records = {s: read_jsonl(ROOT / f"data/split/{s}.jsonl", required=("id", "tokens", "frames", "map", "command"))
               for s in SPLITS}
    figures: dict[str, dict] = {"clarify": {}, "determiners": {}, "determiners_gold_spans": {}, "grounding": {},
                                "realizer": {}}
    for group, splits in GROUPS.items():
        found = cases("clarify", splits)
        figures["clarify"][group] = clarify_counts(found, predicted(parser, found), parser.clarify)
        found = cases("determiners", splits)
        figures["determiners"][group] = determiner_counts(found, predicted(parser, found))
        figures["determiners_gold_spans"][group] = determiner_counts(found, gold_results(found))
    for name, splits in (("train", ("train",)), ("dev", ("dev",)), ("train+dev", ("train", "dev")), ("test", ("test",))):
        pooled = [r for s in splits for r in records[s]]
        figures["grounding"][name] = grounding_counts(pooled, vocabulary)
        for f in grounding_failures(pooled, vocabulary)[1][:misses] if name in SPLITS else ():
            print(f"  grounding {name} [{f['kind']}] {f['id']} {f['sentence']!r}: {f['element']} {f['value']!r} "
                  f"-> {f['predicted']} (gold {f['gold']})")
    nlu = GrammarNLU.from_lexicon(lexicon)
    for split in SPLITS:
        figures["realizer"][split], missed = round_trip_counts(records[split], lambda said: nlu.predict(said)["command"])
        for record, said, back in missed[:misses]:
            print(f"  round trip {split} {record['id']}: {record['sentence']!r}\n    said {said!r}\n"
                  f"    gold {frame_names(record['command'])}  back {frame_names(back)}  {json.dumps(back['frames'])}")
    write_json(OUTPUT, figures)
    c, g, r = figures["clarify"]["train+dev"], figures["grounding"]["train+dev"], figures["realizer"]
    print(f"probes: clarify train+dev asks {c.get('asks', 0)} of {c.get('ambiguous', 0)}; grounding train+dev "
          f"{g['in_map_right']} of {g['in_map']} in the map; round trip "
          + ", ".join(f"{s} {r[s]['right']} of {r[s]['commands']}" for s in SPLITS) + f" -> {OUTPUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
