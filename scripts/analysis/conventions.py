"""Constructions that HuRIC annotates two ways, beyond the twins of robocmd.evaluation.inconsistency.

    .venv/bin/python scripts/analysis/conventions.py

The twins rule compares whole commands (the same shape of words and map). Two constructions differ in commands
that are not twins, so it misses them; each is found by a rule on the gold alone:
- the addressee of a later clause: a request "can/could/may/would/will you ..." whose first frame has that "you"
  as an element, and a later frame of a kind that takes "you" elsewhere in the corpus ("could you go to the
  kitchen and TAKE the plate"): is the same "you" token an element of that later frame too, or not?
- a locating relative clause ("the tv THAT IS on the table"): is it inside its head's element, or cut off?

Where a construction is annotated both ways, the words tell the two apart nowhere (the prints show the
commands), so a method that reads words gets at most the larger side right; the smaller side is unavoidable.
Prints, per construction, each way with its count, subsets and commands, over all 656 and over the 590 train and
dev commands.
"""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl

ROOT = Path(__file__).resolve().parents[2]
RELATIVE = re.compile(r"\b(that|which) (is|are)\b")
MODAL_YOU = re.compile(r"\b(can|could|may|would|will) you\b")


def addressee_ways(records: list[dict]) -> dict[str, list[dict]]:
    takes_you = {f["frame"] for r in records for f in r["frames"] if any(e["text"].lower() == "you" for e in f["elements"])}
    ways = defaultdict(list)
    for record in records:
        first, *later = record["frames"] or [None]
        you = next((e["tokens"] for e in (first or {}).get("elements", []) if e["text"].lower() == "you"), None)
        if not you or not MODAL_YOU.search(record["sentence"]):
            continue
        for frame in later:
            if frame["frame"] in takes_you:  # the first later frame that could take it
                repeated = any(e["tokens"] == you for e in frame["elements"])  # the same "you" token
                ways["repeated" if repeated else "not repeated"].append(record)
                break
    return ways


def relative_clause_ways(records: list[dict]) -> dict[str, list[dict]]:
    ways = defaultdict(list)
    for record in records:
        if RELATIVE.search(record["sentence"]):
            inside = any(RELATIVE.search(e["text"]) for f in record["frames"] for e in f["elements"])
            ways["inside its head's element" if inside else "cut off"].append(record)
    return ways


def main() -> None:
    records = read_jsonl(ROOT / "data/huric.jsonl", required=("id", "sentence", "frames"))
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    total = {"all 656": 0, "590 train and dev": 0}
    for name, find in (("the addressee of a later clause", addressee_ways),
                       ("a locating relative clause", relative_clause_ways)):
        ways = find(records)
        print(f"{name}:")
        for way, found in sorted(ways.items(), key=lambda kv: -len(kv[1])):
            subsets = sorted({r.get("subset", "?") for r in found})
            print(f"  {way}: {len(found)} ({', '.join(subsets)})")
            for record in found:
                print(f"    {record['id']}{' (test)' if record['id'] in test else ''}: {record['sentence']}")
        if len(ways) > 1:
            smaller = min(ways.values(), key=len)
            total["all 656"] += len(smaller)
            total["590 train and dev"] += sum(r["id"] not in test for r in smaller)
    for over, n in total.items():
        print(f"unavoidable beyond the twins, over {over}: {n}")


if __name__ == "__main__":
    main()
