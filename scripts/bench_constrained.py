"""Benchmark the constrained decoder: grammar build per command, decode time constrained / unconstrained.

    PYTHONPATH=. python scripts/bench_constrained.py                                   # base model, 16 commands
    PYTHONPATH=. python scripts/bench_constrained.py --adapter models/adapters/sft --n 66 --rounds 3

Both decodes run on the same prompts, in the same batches, with the same number of generation
steps (the unconstrained run is held to the constrained run's step count with min/max_new_tokens),
alternating which goes first each round, so the ratio measures only what the grammar costs per
step. Targets (issue 6): ratio <= 1.15, grammar build <= 20 ms per command.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from robocmd.constrained import build_grammar, load_constrained, new_matcher
from robocmd.jsonl import read_jsonl


def timed(method, batch: list[str], unconstrained_steps: int | None = None):
    """(seconds, processor) of one batch; unconstrained when given its step count."""
    start = time.perf_counter()
    if unconstrained_steps is None:
        _, proc = method.generate(batch)
    else:
        _, proc = method.generate(batch, constrained=False, min_new_tokens=unconstrained_steps,
                                  max_new_tokens=unconstrained_steps)
    return time.perf_counter() - start, proc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base-model", default="models/base")
    ap.add_argument("--adapter", default=None)
    ap.add_argument("--split", type=Path, default=Path("data/split/test.jsonl"))
    ap.add_argument("--n", type=int, default=16, help="commands decoded (the grammar build uses the whole split)")
    ap.add_argument("--batch-size", type=int, default=8)
    ap.add_argument("--max-new-tokens", type=int, default=160)
    ap.add_argument("--threads", type=int, default=1, help="torch intra-op threads (1 or 2 on this machine)")
    ap.add_argument("--rounds", type=int, default=2, help="each round decodes every batch both ways")
    args = ap.parse_args()

    sentences = [r["sentence"] for r in read_jsonl(args.split, required=("sentence",))]
    method = load_constrained(base_model=args.base_model, adapter=args.adapter, batch_size=args.batch_size,
                              max_new_tokens=args.max_new_tokens, threads=args.threads)

    # grammar build = text generation + llguidance compile, per command (one warm-up first)
    new_matcher(method.lltok, build_grammar(sentences[0]))
    build_ms = []
    for s in sentences:
        start = time.perf_counter()
        new_matcher(method.lltok, build_grammar(s))
        build_ms.append(1000 * (time.perf_counter() - start))
    build_ms.sort()
    print(f"grammar build: {len(build_ms)} commands, median {statistics.median(build_ms):.1f} ms, "
          f"p90 {build_ms[int(0.9 * (len(build_ms) - 1))]:.1f} ms, max {build_ms[-1]:.1f} ms  (target <= 20 ms)")

    todo = sentences[:args.n]
    batches = [todo[i:i + args.batch_size] for i in range(0, len(todo), args.batch_size)]
    method.generate(batches[0][:1], max_new_tokens=4)  # warm-up: first-call allocations
    round_ratios, total_c, total_u, batch_steps, mask_s = [], 0.0, 0.0, 0, 0.0
    steps: dict[int, int] = {}  # generation steps per batch; greedy, so the same every round
    for rnd in range(args.rounds):
        t_c = t_u = 0.0
        for b, batch in enumerate(batches):
            if rnd % 2 == 0:  # odd rounds run the unconstrained decode first, so drift cancels
                dc, proc = timed(method, batch)
                steps[b] = proc.steps
                du, _ = timed(method, batch, steps[b])
            else:
                du, _ = timed(method, batch, steps[b])
                dc, proc = timed(method, batch)
            t_c, t_u = t_c + dc, t_u + du
            batch_steps += proc.steps
            mask_s += proc.mask_seconds
        round_ratios.append(t_c / t_u)
        total_c, total_u = total_c + t_c, total_u + t_u
        print(f"round {rnd + 1}: constrained {t_c:.2f} s, unconstrained {t_u:.2f} s, ratio {t_c / t_u:.3f}", flush=True)
    ratio = total_c / total_u
    spread = (max(round_ratios) - min(round_ratios)) / 2 if len(round_ratios) > 1 else float("nan")
    print(f"decode: {len(todo)} commands x {args.rounds} rounds, batch {args.batch_size}, threads {args.threads}; "
          f"ratio constrained/unconstrained {ratio:.3f} (+/- {spread:.3f} across rounds; target <= 1.15); "
          f"mask+unpack {1000 * mask_s / max(1, batch_steps):.2f} ms per batch step, "
          f"{100 * mask_s / total_c:.1f} % of constrained time")


if __name__ == "__main__":
    main()
