"""How robocmd.text.speech_act sorts the split: the share of each part flagged (not "request"), per kind.

    python scripts/check_speech_acts.py                  # train and dev parts
    python scripts/check_speech_acts.py --misses train   # also the train non-commands of the
                                                                      # four new categories it lets through
    python scripts/check_speech_acts.py --test           # the test parts (once, at the end)

Commands must all be "request" (every flagged command is printed: each one is a command the robot
would refuse); each non-command category's line says how many of its sentences were flagged and as
what. Reads data/split/ (stage split).
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.corpus.noncommands import CATEGORIES
from robocmd.text.normalize import normalize
from robocmd.text.speech_act import classify

SPLIT = Path("data/split")
NEW_CATEGORIES = ("prohibition", "report", "question_about_action", "mention")


def shares(rows: list[dict]) -> tuple[int, Counter]:
    kinds = Counter(r["act"].kind for r in rows if r["act"].kind != "request")
    return sum(kinds.values()), kinds


def line(name: str, rows: list[dict]) -> str:
    flagged, kinds = shares(rows)
    share = flagged / len(rows) if rows else 0.0
    per_kind = ", ".join(f"{k} {n}" for k, n in kinds.most_common())
    return f"  {name:28s} {flagged:4d} / {len(rows):4d} = {share:.3f}   {per_kind}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--test", action="store_true", help="the test parts instead of train and dev")
    parser.add_argument("--misses", choices=("train", "dev", "test"), help="print the new categories' sentences let through")
    args = parser.parse_args()
    parts = ("test",) if args.test else ("train", "dev")
    for part in parts:
        commands = read_jsonl(SPLIT / f"{part}.jsonl", required=("id", "sentence"))
        noncommands = read_jsonl(SPLIT / f"noncommands_{part}.jsonl", required=("id", "sentence", "category"))
        for r in commands + noncommands:
            r["act"] = classify(normalize(r["sentence"]).words)
        print(f"{part}:")
        print(line("HuRIC commands", commands))
        for r in commands:
            if r["act"].kind != "request":
                print(f"    FLAGGED COMMAND {r['id']}: {r['sentence']!r} -> {r['act'].kind} ({r['act'].cue!r})")
        for category in CATEGORIES:
            print(line(category, [r for r in noncommands if r["category"] == category]))
        print(line("four new categories", [r for r in noncommands if r["category"] in NEW_CATEGORIES]))
        print(line("ten old categories", [r for r in noncommands if r["category"] not in NEW_CATEGORIES]))
        if args.misses == part:
            for r in noncommands:
                if r["category"] in NEW_CATEGORIES and r["act"].kind == "request":
                    print(f"    missed {r['category']}: {r['sentence']!r} (cue {r['act'].cue!r})")


if __name__ == "__main__":
    main()
