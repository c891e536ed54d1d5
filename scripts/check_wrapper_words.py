"""Which politeness, address and filler words does HuRIC ever annotate? The corpus check behind robocmd.text.wrappers.

    python scripts/check_wrapper_words.py [data/huric.jsonl]

For each candidate word and the place where a wrapper would stand (leading, after a leading
"can / could / would / will you", trailing), it prints how often the word stands there in the
656 HuRIC commands and how often it is then inside a gold element span or a lexical unit (a
frame's own word). Only a word that HuRIC never annotates in that place may be stripped there:
``robocmd.text.wrappers`` strips exactly the rows with 0 in the "annotated" column.
"""

from __future__ import annotations

import sys
from collections import Counter

from robocmd.corpus.jsonl import read_jsonl
from robocmd.text.wrappers import kept, strip_record

LEADING = ("please", "robot", "hey", "hi", "hello", "ok", "okay", "so", "now", "excuse", "me", "sorry", "oh", "well")
MODALS = ("can", "could", "would", "will", "may")
TRAILING = ("please", "thanks", "thank", "you", "now")


def annotated_positions(record: dict) -> set[int]:
    """1-based token ids inside any gold element span or lexical unit of the record."""
    ids: set[int] = set()
    for frame in record["frames"]:
        ids.update(frame["lexical_unit"]["tokens"])
        for element in frame["elements"]:
            ids.update(element["tokens"])
    return ids


def leading_run(words: list[str]) -> int:
    """How many words at the start are candidate leading wrappers."""
    i = 0
    while i < len(words) and words[i] in LEADING:
        i += 1
    return i


def main(path: str) -> None:
    records = read_jsonl(path, required=("sentence", "frames"))
    seen: Counter = Counter()       # (place, word) -> occurrences
    inside: Counter = Counter()     # (place, word) -> occurrences inside an annotated span
    anywhere: Counter = Counter()   # word -> occurrences anywhere
    anywhere_inside: Counter = Counter()
    for record in records:
        words = record["sentence"].split()
        spans = annotated_positions(record)

        def note(place: str, index: int) -> None:
            seen[place, words[index]] += 1
            inside[place, words[index]] += (index + 1) in spans

        for i, word in enumerate(words):
            anywhere[word] += 1
            anywhere_inside[word] += (i + 1) in spans
        lead = leading_run(words)
        for i in range(lead):
            note("leading", i)
        j = lead
        if j + 1 < len(words) and words[j] in MODALS and words[j + 1] == "you":
            note("leading modal + you", j)
            note("leading modal + you", j + 1)
            if j + 2 < len(words) and words[j + 2] == "please":
                note("leading modal + you", j + 2)
        end = len(words)
        while end > lead + 1 and words[end - 1] in TRAILING and not (words[end - 1] == "you" and words[end - 2] != "thank"):
            end -= 1
            note("trailing", end)
    print(f"{len(records)} HuRIC commands\n")
    print(f"{'place':22s} {'word':10s} {'there':>6s} {'annotated':>9s}   {'anywhere':>8s} {'annotated':>9s}")
    for (place, word), n in sorted(seen.items()):
        print(f"{place:22s} {word:10s} {n:6d} {inside[place, word]:9d}   {anywhere[word]:8d} {anywhere_inside[word]:9d}")
    # what robocmd.text.wrappers strips, word by word, and whether any of it is annotated (strip_record refuses then)
    stripped: Counter = Counter()
    refused = []
    for record in records:
        words = record["sentence"].split()
        keep = set(kept(words))
        stripped.update(w for i, w in enumerate(words) if i not in keep)
        try:
            strip_record(record)
        except ValueError as err:
            refused.append(str(err))
    changed = sum(1 for r in records if len(kept(r["sentence"].split())) < len(r["sentence"].split()))
    print(f"\nrobocmd.text.wrappers strips words from {changed} commands: "
          + ", ".join(f"{w} {n}" for w, n in stripped.most_common()))
    print(f"annotated words it would strip: {len(refused)}")
    for line in refused:
        print("  " + line)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "data/huric.jsonl")
