"""Throughput of the grammar NLU on one core (figures printed, never asserted).

    python scripts/bench_nlu.py --lexicon data/lexicon.json --input data/split/test.jsonl --repeat 3
Pin to one core with `taskset -c 0` for the figure the issue asks for. The per-sentence memo
is off unless --memo (a repeated sentence would otherwise be a dictionary lookup), so every
command of every repeat is parsed; the figure is the best of the repeats (the least disturbed
by other processes on a shared machine), with the median beside it.
"""

from __future__ import annotations

import argparse
import statistics
import time

from robocmd.corpus.jsonl import read_jsonl
from robocmd.nlu.grammar_nlu import load_grammar_nlu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lexicon", default="data/lexicon.json")
    ap.add_argument("--input", default="data/split/test.jsonl", help="JSONL with a `sentence` field")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--memo", action="store_true", help="keep the per-sentence memo on (repeats become lookups)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    nlu = load_grammar_nlu(args.lexicon, **({} if args.memo else {"memo_size": 0}))
    load_s = time.perf_counter() - t0
    sentences = [r["sentence"] for r in read_jsonl(args.input, required=("sentence",))]
    nlu.predict(sentences[0])  # warm up
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        results = nlu.predict_many(sentences)
        times.append(time.perf_counter() - t0)
    n = len(sentences)
    best, median = min(times), statistics.median(times)
    empty = sum(1 for r in results if not r["command"]["frames"])
    print(f"load {load_s:.2f} s; {n} commands x {args.repeat}: best {n / best:.1f} commands/s "
          f"({1000 * best / n:.2f} ms each), median {n / median:.1f} commands/s; {empty}/{n} empty commands"
          f"{' (memo on)' if args.memo else ''}")

if __name__ == "__main__":
    main()
