"""Benchmark batched LLM inference: commands per second, and feedback rounds per command.

    python scripts/bench_infer.py --method finetuned --adapter models/adapters/smollm2-lora
    python scripts/bench_infer.py --method hybrid --adapter models/adapters/smollm2-lora --batch-sizes 32
    python scripts/bench_infer.py --method finetuned --adapter A --set dtype=float32 --set share_prefix=false

Each configuration loads the model once, warms up on a few commands, then times
``predict_many`` over the test split (repeated up to ``--commands``), ``--repeats`` times;
the figure reported is the median, with min and max to show the noise of a shared CPU.
Prints one JSON object per configuration.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter
from pathlib import Path

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl
from robocmd.parser import CommandParser


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="finetuned", choices=["zero_shot", "finetuned", "hybrid", "constrained"])
    ap.add_argument("--base-model", default=config.BASE_MODEL_DIR)
    ap.add_argument("--adapter")
    ap.add_argument("--input", type=Path, default=Path("data/split/test.jsonl"))
    ap.add_argument("--commands", type=int, default=66, help="commands per timed run (the test split is repeated)")
    ap.add_argument("--batch-sizes", default="32", help="comma-separated, e.g. 1,8,32")
    ap.add_argument("--threads", type=int, default=None, help="torch intra-op threads (default: one per core)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="any other robocmd.llm.methods.LLMOptions field, value as YAML (e.g. dtype=float32)")
    args = ap.parse_args(argv)

    sentences = [r["sentence"] for r in read_jsonl(args.input, required=("sentence",))]
    sentences = (sentences * (args.commands // len(sentences) + 1))[:args.commands]
    options = config.apply_overrides({"base_model": args.base_model, "threads": args.threads, "progress": False},
                                     args.set, strict=False, source="--set")
    if args.adapter:
        options["adapter"] = args.adapter
    for batch_size in (int(b) for b in args.batch_sizes.split(",")):
        parser = CommandParser(args.method, **{**options, "batch_size": batch_size})
        parser.predict_many(sentences[:min(4, len(sentences))])  # warm-up: first-call allocations
        seconds, results = [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            results = parser.predict_many(sentences)
            seconds.append(time.perf_counter() - start)
        rounds = Counter(sum(1 for a in r["attempts"] if a["kind"] == "feedback") for r in results)
        tokens = [sum(a.get("new_tokens") or 0 for a in r["attempts"]) for r in results]
        median = statistics.median(seconds)
        print(json.dumps({
            "method": args.method, "batch_size": batch_size, "commands": len(sentences), "threads": args.threads,
            "options": {k: v for k, v in options.items() if k != "progress"}, "seconds_median": round(median, 2), "seconds_min": round(min(seconds), 2),
            "seconds_max": round(max(seconds), 2), "commands_per_s": round(len(sentences) / median, 2),
            "commands_per_s_best": round(len(sentences) / min(seconds), 2),
            "new_tokens_per_command": round(sum(tokens) / len(tokens), 1),
            "feedback_rounds_per_command": {str(k): v for k, v in sorted(rounds.items())},
            "mean_feedback_rounds": round(sum(k * v for k, v in rounds.items()) / len(results), 3),
            "fallback_empty": sum(1 for r in results if r["attempts"][-1]["kind"] in ("fallback", "guard")),
        }), flush=True)


if __name__ == "__main__":
    main()
