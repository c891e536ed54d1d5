"""DVC stage `probe_sets`: the probe sets from the splits -> data/probes/{clarify,determiners}/<split>.jsonl.

    python stages/probe_sets.py

Clarification (maps made ambiguous or incomplete, and answers to the question) and the determiners (maps where two
entities fit, and "a", "both", "the closest" said), per split: robocmd.evaluation.probe_sets says how each case is
made. Train and dev choose designs; test only reports. Seeded: the same sets on every run.
"""

from __future__ import annotations

import json

from _params import ROOT

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl, write_jsonl
from robocmd.evaluation.probe_sets import clarify_cases, determiner_cases
from robocmd.grounding.type_vocabulary import read_type_vocabulary

SPLITS = ("train", "dev", "test")
OUT = ROOT / "data/probes"


def main() -> None:
    # an absent thing is one no entity names by the parser's type vocabulary either (the lexicon stage's)
    vocabulary = read_type_vocabulary(json.loads((ROOT / config.LEXICON_FILE).read_text(encoding="utf-8")))
    for split in SPLITS:
        records = read_jsonl(ROOT / f"data/split/{split}.jsonl", required=("id", "tokens", "frames", "map"))
        for name, cases in (("clarify", clarify_cases(records, split, vocabulary)),
                            ("determiners", determiner_cases(records, split))):
            write_jsonl(OUT / name / f"{split}.jsonl", cases)
            kinds = sorted({c["kind"] for c in cases})
            print(f"probe_sets: {name} {split}: {len(cases)} cases ("
                  + ", ".join(f"{k} {sum(c['kind'] == k for c in cases)}" for k in kinds) + ")")


if __name__ == "__main__":
    main()
