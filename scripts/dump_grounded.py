"""Dump what the parser and the grounder answer on HuRIC, to compare two versions of the code line by line.

    python scripts/dump_grounded.py --out /tmp/new.json                      # dev and test, grammar_nlu
    python scripts/dump_grounded.py --splits train dev test --out /tmp/new.json
    python scripts/dump_grounded.py --compare /tmp/old.json /tmp/new.json    # the differences, if any

Per record of each split: grammar_nlu's command (frames, and groundings with the map) through CommandParser
with params.yaml's settings, without the map and with the record's own map; and the grounder alone on the gold
frames (gold spans) with that map. Run it in a worktree of the older commit (`git worktree add /tmp/base
<commit>`, with a link to this checkout's data/) and here, then --compare: issue 28's "no existing figure
moves" check (tests/test_clarify_unchanged.py keeps the test split's answers as a fixture).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from robocmd.corpus.huric import gold_command
from robocmd.corpus.jsonl import read_jsonl
from robocmd.grounding.choice import ground
from robocmd.parser import CommandParser

OLD_KEYS = ("output", "command", "confidence", "attempts", "normalized", "stripped", "raw_confidence", "speech_act")


def dump(splits: list[str], split_dir: Path, params: Path) -> dict:
    parser = CommandParser.from_params("grammar_nlu", params, strict=True)
    out = {}
    for split in splits:
        records = read_jsonl(split_dir / f"{split}.jsonl")
        sentences = [r["sentence"] for r in records]
        plain = parser.predict_many(sentences)  # the whole result: every key must stay as it was
        mapped = parser.predict_many(sentences, [r["map"] for r in records])
        for record, a, b in zip(records, plain, mapped):
            gold = gold_command(record, grounded=True)
            # with a map, the keys a result had before issue 28 (it adds references, clarification, executable)
            out[f"{split}/{record['id']}"] = {"no_map": a, "map": {k: b[k] for k in OLD_KEYS if k in b},
                                              "gold_spans": ground(gold, record["tokens"], record["map"])}
    return out


def compare(old: dict, new: dict) -> list[str]:
    """One line per key and part that differs; [] when the two dumps agree."""
    lines = [f"{key}: only in one dump" for key in sorted(set(old) ^ set(new))]
    for key in sorted(set(old) & set(new)):
        for part in old[key]:
            if old[key][part] != new[key].get(part):
                lines.append(f"{key} {part}: {json.dumps(old[key][part])} -> {json.dumps(new[key].get(part))}")
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--splits", nargs="+", default=["dev", "test"])
    ap.add_argument("--split-dir", type=Path, default=Path("data/split"))
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--out", type=Path)
    ap.add_argument("--compare", nargs=2, type=Path, metavar=("OLD", "NEW"))
    args = ap.parse_args(argv)
    if args.compare:
        old, new = (json.loads(p.read_text()) for p in args.compare)
        lines = compare(old, new)
        print("\n".join(lines) if lines else f"identical: {len(old)} records, every part")
        return 1 if lines else 0
    if not args.out:
        ap.error("give --out FILE (or --compare OLD NEW)")
    args.out.write_text(json.dumps(dump(args.splits, args.split_dir, args.params), sort_keys=True))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
