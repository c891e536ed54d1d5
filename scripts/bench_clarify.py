"""Benchmark ``CommandParser.clarify``: milliseconds per answer, on the constructed dev cases (issue 28's target: 5 ms).

    .venv/bin/python stages/probe_sets.py && python scripts/bench_clarify.py
    python scripts/bench_clarify.py --split train --repeats 5

Each ambiguous or absent case of data/probes/clarify/<split>.jsonl is parsed once (grammar_nlu, params.yaml) with its
map, read and indexed once as a robot does; then every answer of the case is taken --repeats times, timed one by
one. Printed, never asserted: the CPU, the mean, median, 95th percentile and maximum ms per answer, per kind.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.language.semantic_map import SemanticMap
from robocmd.machine import describe
from robocmd.parser import CommandParser


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", default="dev")
    ap.add_argument("--set-dir", type=Path, default=Path("data/probes/clarify"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    args = ap.parse_args(argv)
    path = args.set_dir / f"{args.split}.jsonl"
    if not path.is_file():
        print(f"bench_clarify: {path} is missing; run `python stages/probe_sets.py` (stage probe_sets)", file=sys.stderr)
        return 1
    print(describe())
    cases = [c for c in read_jsonl(path) if c.get("follow_ups")]
    parser = CommandParser.from_params("grammar_nlu", args.params)
    maps = [SemanticMap.from_json(c["map"]) for c in cases]
    results = parser.predict_many([c["sentence"] for c in cases], maps)
    times: dict[str, list[float]] = defaultdict(list)
    for case, semantic_map, result in zip(cases, maps, results):
        if not result.get("clarification"):
            continue
        for follow in case["follow_ups"]:
            for _ in range(args.repeats):
                start = time.perf_counter()
                parser.clarify(result, follow["answer"], semantic_map)
                times[follow["kind"]].append((time.perf_counter() - start) * 1000)
    every = sorted(t for ts in times.values() for t in ts)
    if not every:
        print("bench_clarify: no case asked a question", file=sys.stderr)
        return 1

    def line(name: str, ts: list[float]) -> str:
        ts = sorted(ts)
        return (f"{name:>14}: {len(ts):>5} answers, mean {statistics.mean(ts):.3f} ms, median {statistics.median(ts):.3f}, "
                f"p95 {ts[int(0.95 * (len(ts) - 1))]:.3f}, max {ts[-1]:.3f}")

    print(f"{args.split}: {len(cases)} cases with answers, {args.repeats} repeats")
    print(line("every answer", every))
    for kind in sorted(times):
        print(line(kind, times[kind]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
