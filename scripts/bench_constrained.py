"""Benchmark the constrained decoder: grammar build per command; decode time with and without the grammar.

    python scripts/bench_constrained.py                                   # base model, 16 commands
    python scripts/bench_constrained.py --adapter models/adapters/smollm2-lora --n 66 --rounds 3

Three decodes of the same commands in the same batches, through the one loop of
robocmd.decoding.generate: constrained with fast-forward of forced tokens (the method), constrained
step by step (every token a forward pass), and unconstrained. The order rotates each round,
so drift on a shared CPU cancels. Prints seconds, forward passes and tokens per command of
each, and the share of time spent on masks. Grammar build target: <= 20 ms per command.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from robocmd.config import BASE_MODEL_DIR
from robocmd.corpus.jsonl import read_jsonl
from robocmd.decoding.command_grammar import build_grammar, new_matcher
from robocmd.llm.constrained import load_constrained

MODES = ("fast_forward", "step_by_step", "unconstrained")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base-model", default=BASE_MODEL_DIR)
    ap.add_argument("--adapter", default=None)
    ap.add_argument("--split", type=Path, default=Path("data/split/train.jsonl"))
    ap.add_argument("--n", type=int, default=16, help="commands decoded (the grammar build uses the whole split)")
    ap.add_argument("--batch-size", type=int, default=33)
    ap.add_argument("--max-new-tokens", type=int, default=80)
    ap.add_argument("--threads", type=int, default=None, help="torch intra-op threads (null: one per core)")
    ap.add_argument("--rounds", type=int, default=2, help="each round decodes the commands all three ways")
    args = ap.parse_args()

    sentences = [r["sentence"] for r in read_jsonl(args.split, required=("sentence",))]
    method = load_constrained(base_model=args.base_model, adapter=args.adapter, batch_size=args.batch_size,
                              max_new_tokens=args.max_new_tokens, threads=args.threads, progress=False)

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
    method.generate(todo[:1])  # warm-up: first-call allocations
    seconds = {m: 0.0 for m in MODES}
    for rnd in range(args.rounds):
        for mode in MODES[rnd % 3:] + MODES[:rnd % 3]:
            before = dict(method.stats)
            start = time.perf_counter()
            generations, _ = method.generate(todo, constrained=mode != "unconstrained",
                                             fast_forward=mode == "fast_forward")
            seconds[mode] += time.perf_counter() - start
            tokens = sum(g.new_tokens for g in generations) / len(todo)
            steps = method.stats["steps"] - before["steps"]
            mask = method.stats["mask_seconds"] - before["mask_seconds"]
            print(f"round {rnd + 1} {mode}: {time.perf_counter() - start:.2f} s, {tokens:.1f} tokens per command, "
                  f"{steps if mode != 'unconstrained' else '-'} constrained forward passes, mask {mask:.2f} s", flush=True)
    base = seconds["unconstrained"]
    print(f"decode: {len(todo)} commands x {args.rounds} rounds, batch {args.batch_size}; seconds "
          + ", ".join(f"{m} {seconds[m]:.2f} ({seconds[m] / base:.2f}x unconstrained)" for m in MODES))


if __name__ == "__main__":
    main()
