"""Benchmark maps of a robot's size: one grounded grammar_nlu parse with HuRIC's own map, and with it grown to 1k-10k.

    python scripts/bench_map_scale.py                       # 1,000 2,000 5,000 10,000 entities, 5 dev commands
    python scripts/bench_map_scale.py --sizes 1000 2000 --repeats 3
    python scripts/bench_map_scale.py --baseline /tmp/old --sizes 10000   # beside another checkout's code, one run

For each command (the first --commands of data/split/dev.jsonl whose gold frames ground an element), in one run:
the parse with the command's own HuRIC map, then with that map plus N entities copied from HuRIC's maps (their
types and names, new atoms), spread at random at a constant density around it (one entity per --area square
units: a house, not a heap). The map is read and indexed once (SemanticMap.from_json; robocmd.grounding.map_index)
and the same object is given to every parse, as a robot gives its map; the first parse's extra time (the index)
is printed apart. With --baseline DIR (a checkout of other code, such as `git worktree add DIR HEAD`), both codes
run in one run, each in a process of its own, alternating twice, and the least per command and size of each is
printed side by side, with their ratio (this code / the baseline's). Figures printed, never asserted: the least of --repeats parses (ms; other processes only add time), the time the map adds
over HuRIC's own, and that time over N log N (flat when the growth is N log N or less).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import statistics
import subprocess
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
    ap.add_argument("--baseline", type=Path, help="another checkout: its code timed beside this one, in one run")
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # a --baseline child: timings as JSON
    args = ap.parse_args(argv)
    if args.baseline:
        return side_by_side(args)
    if not args.json:
        print(describe())
    corpus = read_jsonl(Path("data/huric.jsonl"))
    pool = [e for r in corpus for e in r["map"]["entities"]]
    dev = [r for r in read_jsonl(Path("data/split/dev.jsonl")) if any(e.get("atom") for f in r["frames"]
                                                                      for e in f["elements"])][: args.commands]
    parser = CommandParser.from_params("grammar_nlu", args.params)
    rows = {n: [] for n in args.sizes}
    timings: dict[str, float] = {}
    say = (lambda *a, **k: None) if args.json else print
    say(f"{len(dev)} dev commands, {args.repeats} repeats each; entity pool: {len(pool)} HuRIC entities")
    for k, record in enumerate(dev):
        own = SemanticMap.from_json(record["map"])
        timed(parser, record["sentence"], own, 1)  # warm: the grammar and its tables load on the first parse
        _, base, answer = timed(parser, record["sentence"], own, args.repeats)
        timings[f"{k} own"] = base
        line = [f"{record['sentence']!r}: own map ({len(own.entities)}) {base:.1f} ms"]
        for n in args.sizes:
            start = time.perf_counter()
            big = SemanticMap.from_json(json.loads(json.dumps(grown(record["map"], n, pool, args.area, seed=k))))
            read_ms = (time.perf_counter() - start) * 1000
            first, ms, result = timed(parser, record["sentence"], big, args.repeats)
            rows[n].append((ms - base, first - ms, read_ms))
            timings[f"{k} {n}"] = ms
            line.append(f"{n}: {ms:.1f} ms ({'executable' if result['executable'] else 'asks'})")
        say("  " + "; ".join(line) + f"; grounded {answer['command']['groundings']}")
    if args.json:
        print(json.dumps(timings))
        return 0
    print("\nentities | added per parse, median over commands (ms) | added / (N log2 N) x 1e6 | "
          "index on first parse (ms) | reading the map's JSON (ms)")
    for n in args.sizes:
        added = statistics.median(a for a, _, _ in rows[n])
        index = statistics.median(i for _, i, _ in rows[n])
        read = statistics.median(r for _, _, r in rows[n])
        print(f"{n:>8} | {added:>8.2f} | {added / (n * math.log2(n)) * 1e6:>8.3f} | {index:>8.1f} | {read:>8.1f}")
    return 0


def side_by_side(args) -> int:
    """This code and the --baseline checkout's, each in its own process, alternating twice; the least of each."""
    print(describe())
    child = [sys.executable, str(Path(__file__).resolve()), "--json", "--commands", str(args.commands), "--repeats",
             str(args.repeats), "--area", str(args.area), "--params", str(args.params.resolve()),
             "--sizes", *map(str, args.sizes)]
    codes = {"baseline": str(args.baseline.resolve()), "this": str(Path(__file__).resolve().parents[1])}
    best: dict[str, dict[str, float]] = {name: {} for name in codes}
    for _ in range(2):
        for name, root in codes.items():
            env = {**os.environ, "PYTHONPATH": root}  # its robocmd first on the path
            out = subprocess.run(child, env=env, cwd=Path.cwd(), capture_output=True, text=True, check=True).stdout
            for key, ms in json.loads(out.strip().splitlines()[-1]).items():
                best[name][key] = min(ms, best[name].get(key, ms))
    print(f"one grounded grammar_nlu parse, least of 2 x {args.repeats} (ms): baseline {codes['baseline']} | "
          "this code | ratio")
    for key in best["this"]:
        old, new = best["baseline"].get(key), best["this"][key]
        print(f"  command {key:>12}: {old:8.2f} | {new:8.2f} | {new / old:.2f}" if old else f"  {key}: {new:.2f}")
    for size in ["own", *map(str, args.sizes)]:
        keys = [k for k in best["this"] if k.endswith(f" {size}") and k in best["baseline"]]
        old = statistics.median(best["baseline"][k] for k in keys)
        new = statistics.median(best["this"][k] for k in keys)
        print(f"median over commands, {size} map: {old:.2f} | {new:.2f} | {new / old:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
