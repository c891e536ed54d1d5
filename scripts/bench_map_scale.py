"""Benchmark maps of a robot's size: one grounded grammar_nlu parse with HuRIC's own map, and with it grown to 1k-10k.

    python scripts/bench_map_scale.py                       # 1,000 2,000 5,000 10,000 entities, 5 dev commands
    python scripts/bench_map_scale.py --sizes 1000 2000 --repeats 3

For each command (the first --commands of data/split/dev.jsonl whose gold frames ground an element), in one run:
the parse with the command's own HuRIC map, then with that map plus N entities copied from HuRIC's maps (their
types and names, new atoms), spread at random at a constant density around it (one entity per --area square
units: a house, not a heap). The map is read and indexed once (SemanticMap.from_json; robocmd.grounding.map_index)
and the same object is given to every parse, as a robot gives its map; the first parse's extra time (the index)
is printed apart. Figures printed, never asserted: the least of --repeats parses (ms; other processes only add time), the time the map adds
over HuRIC's own, and that time over N log N (flat when the growth is N log N or less).
"""

from __future__ import annotations

import argparse
import json
import math
import random
import statistics
import sys
import time
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.language.semantic_map import SemanticMap
from robocmd.machine import describe
from robocmd.parser import CommandParser


def grown(raw_map: dict, n: int, pool: list[dict], area: float, seed: int) -> dict:
    """HuRIC's map plus ``n`` entities drawn from ``pool``, uniform over a square of n * area units around it."""
    rng = random.Random(seed)
    xs = [e["coordinates"]["x"] for e in raw_map["entities"]] or [0.0]
    ys = [e["coordinates"]["y"] for e in raw_map["entities"]] or [0.0]
    side = math.sqrt(n * area)
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    extra = []
    for k in range(n):
        like = rng.choice(pool)
        extra.append({**like, "atom": f"{like['atom'].rsplit('_', 1)[0]}_9{k:09d}",
                      "coordinates": {"x": round(cx + rng.uniform(-side / 2, side / 2), 2),
                                      "y": round(cy + rng.uniform(-side / 2, side / 2), 2), "z": 0.0}})
    return {"entities": [*raw_map["entities"], *extra]}


def timed(parser: CommandParser, sentence: str, semantic_map: SemanticMap, repeats: int) -> tuple[float, float, dict]:
    """(first parse ms: the index is built there, the least ms of the next ``repeats``, the last result). The least,
    not the median: on a shared machine the other processes only ever add time."""
    start = time.perf_counter()
    result = parser.predict_many([sentence], [semantic_map])[0]
    first = (time.perf_counter() - start) * 1000
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = parser.predict_many([sentence], [semantic_map])[0]
        times.append((time.perf_counter() - start) * 1000)
    return first, min(times), result


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000, 5000, 10000])
    ap.add_argument("--commands", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--area", type=float, default=4.0, help="square map units per added entity (default 4)")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    args = ap.parse_args(argv)
    print(describe())
    corpus = read_jsonl(Path("data/huric.jsonl"))
    pool = [e for r in corpus for e in r["map"]["entities"]]
    dev = [r for r in read_jsonl(Path("data/split/dev.jsonl")) if any(e.get("atom") for f in r["frames"]
                                                                      for e in f["elements"])][: args.commands]
    parser = CommandParser.from_params("grammar_nlu", args.params)
    rows = {n: [] for n in args.sizes}
    print(f"{len(dev)} dev commands, {args.repeats} repeats each; entity pool: {len(pool)} HuRIC entities")
    for k, record in enumerate(dev):
        own = SemanticMap.from_json(record["map"])
        timed(parser, record["sentence"], own, 1)  # warm: the grammar and its tables load on the first parse
        _, base, answer = timed(parser, record["sentence"], own, args.repeats)
        line = [f"{record['sentence']!r}: own map ({len(own.entities)}) {base:.1f} ms"]
        for n in args.sizes:
            start = time.perf_counter()
            big = SemanticMap.from_json(json.loads(json.dumps(grown(record["map"], n, pool, args.area, seed=k))))
            read_ms = (time.perf_counter() - start) * 1000
            first, ms, result = timed(parser, record["sentence"], big, args.repeats)
            rows[n].append((ms - base, first - ms, read_ms))
            line.append(f"{n}: {ms:.1f} ms ({'executable' if result['executable'] else 'asks'})")
        print("  " + "; ".join(line) + f"; grounded {answer['command']['groundings']}")
    print("\nentities | added per parse, median over commands (ms) | added / (N log2 N) x 1e6 | "
          "index on first parse (ms) | reading the map's JSON (ms)")
    for n in args.sizes:
        added = statistics.median(a for a, _, _ in rows[n])
        index = statistics.median(i for _, i, _ in rows[n])
        read = statistics.median(r for _, _, r in rows[n])
        print(f"{n:>8} | {added:>8.2f} | {added / (n * math.log2(n)) * 1e6:>8.3f} | {index:>8.1f} | {read:>8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
