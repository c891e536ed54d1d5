"""Benchmark what a robot waits for: cold start, one-command latency, batched throughput; constrained and finetuned.

    python scripts/bench_latency.py --adapter models/adapters/smollm2-lora
    python scripts/bench_latency.py --methods constrained,constrained+lexicon,guided --input data/split/dev.jsonl
    python scripts/bench_latency.py --adapter A --methods constrained --n 50 --set merge_adapter=false
    python scripts/bench_latency.py --methods constrained --input data/split/dev.jsonl --cold 0 --map   # with maps
    python scripts/bench_latency.py --methods guided,guided-ungated,constrained --input data/split/dev.jsonl --cold 0

For each method, with its params.yaml ``infer.<method>`` options (then ``--set KEY=VALUE``):
- cold start: a fresh ``python`` subprocess, from its start to the first parsed command
  (imports, model and adapter load, grammar tokenizer, shared-prefix cache, one command; not
  the interpreter's exit); the median of ``--cold`` runs, with the parts the subprocess reports.
  The first run of an adapter merges it and caches the merge (robocmd.llm.models.merged_cache_dir),
  as any first start does; the runs after it load the merge;
- latency: the model loaded once, a few warm-up commands, then ``--n`` TRAINING commands
  one at a time (``parse``), p50 and p95 of the seconds each took;
- throughput: ``predict_many`` over the first ``--batch`` training commands at once, in the
  method's own batch_size, as commands per second.
``constrained+lexicon`` is constrained with ``draft_lexicon`` (grammar_nlu's parse as one more draft);
guided runs constrained with that draft, and selects; ``guided-ungated`` is guided with its decoder gate off
(robocmd/decoder_gate.py: the decoder on every command), so that the two are measured side by side in one run. Use dev or training commands, never test (the
lexicon was counted on train, so it drafts training commands too well: dev is the fair input).
Every figure carries its machine: the first line printed names the CPU, its features and the threads, with two
references measured in the same run (robocmd.machine): the model's matmul throughput at its own shapes (GFLOP/s)
and one decode pass of one command (one new token, the prompt cached). Latency is then given in seconds and in
decode-pass equivalents (seconds / decode pass), the figure that compares across CPUs. Prints one JSON object per
line: the machine, then one per method.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Run in the fresh subprocess: the time from the interpreter's start to the first parsed command.
COLD = """
import json, sys, time
t0 = time.perf_counter()
spawned = float(sys.argv[4])
from robocmd.parser import CommandParser
t1 = time.perf_counter()
parser = CommandParser(sys.argv[1], **json.loads(sys.argv[2]))
t2 = time.perf_counter()
command = parser.parse(sys.argv[3])
t3 = time.perf_counter()
print(json.dumps({"total_s": time.time() - spawned, "import_s": t1 - t0, "load_s": t2 - t1, "first_command_s": t3 - t2,
                  "command": command}))
"""


# Commands written for the warm-up, none of them timed.
WARM_UP = ["please move forward", "take the red cup from the shelf", "go to the living room"]


def options_for(method: str, params: dict, adapter: str | None, overrides: list[str], lexicon: str) -> dict:
    from robocmd import config

    options = config.parser_options(method, params)
    if adapter and method in ("finetuned", "hybrid", "constrained", "guided"):   # the methods that load an adapter
        options["adapter"] = adapter
    if method in ("grammar_nlu", "guided"):
        options["lexicon"] = lexicon
    if method != "grammar_nlu":   # the LLM methods' progress bar; grammar_nlu has none
        options["progress"] = False
    return config.apply_overrides(options, overrides, strict=False, source="--set")


def cold_start(method: str, options: dict, sentence: str, runs: int) -> dict:
    results = []
    for _ in range(runs):
        out = subprocess.run([sys.executable, "-c", COLD, method, json.dumps(options), sentence, repr(time.time())],
                             cwd=ROOT, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)},
                             check=True)
        results.append(json.loads(out.stdout.strip().splitlines()[-1]))
    best = sorted(results, key=lambda r: r["total_s"])[len(results) // 2]
    return {k: round(v, 2) if isinstance(v, float) else v for k, v in best.items() if k != "command"}


def machine_reference(params: dict, sentence: str) -> dict:
    """This machine and its two references, in the LLM methods' dtype (infer.constrained.dtype)."""
    import torch

    from robocmd.llm.models import configure_threads, load_model, resolve_dtype
    from robocmd.machine import decode_pass_seconds, describe, machine_info, matmul_reference

    options = params["infer"]["constrained"]
    configure_threads(options.get("threads"))
    dtype = resolve_dtype(getattr(torch, options["dtype"]))
    model, tokenizer = load_model(ROOT / options["base_model"], dtype=dtype)
    info = machine_info()
    return {"machine": describe(info), **info, "dtype": str(dtype).removeprefix("torch."),
            "matmul_gflops_train_shape": round(matmul_reference(dtype=dtype), 1),
            "matmul_gflops_decode_shape": round(matmul_reference(tokens=1, dtype=dtype), 1),
            "decode_pass_s": round(decode_pass_seconds(model, tokenizer, sentence), 4),
            # one pass over a 40-token draft: what checking guided's draft costs, in decode passes
            "draft_check_pass_s": round(decode_pass_seconds(model, tokenizer, sentence, new_tokens=40), 4)}


def main(argv: list[str] | None = None) -> None:
    from robocmd.corpus.jsonl import read_jsonl
    from robocmd.parser import CommandParser

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adapter", default="models/adapters/smollm2-lora", help="the LLM methods' adapter")
    ap.add_argument("--lexicon", default="data/lexicon.json", help="guided's grammar_nlu lexicon")
    ap.add_argument("--methods", default="constrained,finetuned")
    ap.add_argument("--input", type=Path, default=ROOT / "data/split/train.jsonl", help="training commands (never test)")
    ap.add_argument("--n", type=int, default=60, help="one-at-a-time commands timed (>= 50)")
    ap.add_argument("--batch", type=int, default=66, help="commands in the throughput run")
    ap.add_argument("--cold", type=int, default=3, help="cold-start subprocesses per method")
    ap.add_argument("--params", type=Path, default=ROOT / "params.yaml")
    ap.add_argument("--map", action="store_true", help="parse each timed command with its record's map")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an LLMOptions field, value as YAML")
    args = ap.parse_args(argv)

    from robocmd import config

    params = config.load(args.params)
    records = read_jsonl(args.input, required=("sentence",) + (("map",) if args.map else ()))
    sentences = [r["sentence"] for r in records]
    maps = [r["map"] if args.map else None for r in records]
    reference = machine_reference(params, sentences[0])
    print(json.dumps(reference), flush=True)
    for name in args.methods.split(","):
        method = {"constrained+lexicon": "constrained", "guided-ungated": "guided"}.get(name, name)
        options = options_for(method, params, args.adapter, args.set, args.lexicon)
        if name == "constrained+lexicon":  # grammar_nlu's parse as one more draft
            options["draft_lexicon"] = args.lexicon
        if name == "guided-ungated":  # the decoder on every command, as before the gate
            options["gate"] = {**options.get("gate", {}), "enabled": False}
        cold = cold_start(method, options, sentences[0], args.cold) if args.cold else None
        parser = CommandParser(method, **options)
        for s in WARM_UP:  # first-call allocations
            parser.parse(s)
        seconds = []
        for s, semantic_map in zip(sentences[:args.n], maps):
            start = time.perf_counter()
            parser.parse(s, semantic_map)
            seconds.append(time.perf_counter() - start)
        seconds.sort()
        batch = sentences[:args.batch]
        # a fresh parser: the last replies draft the command language's structure, and the timed ones would draft
        # themselves
        parser = CommandParser(method, **options)
        parser.predict_many(WARM_UP * 11)  # a whole batch of 33: first-call allocations at the batch's shapes
        start = time.perf_counter()
        parser.predict_many(batch, maps[:args.batch] if args.map else None)
        batched = time.perf_counter() - start
        print(json.dumps({
            "method": name, "map": args.map, "options": {k: v for k, v in options.items() if k != "progress"},
            "cold_start": cold,
            "latency": {"commands": len(seconds), "p50_s": round(statistics.median(seconds), 3),
                        "p50_decode_passes": round(statistics.median(seconds) / reference["decode_pass_s"], 2),
                        "p95_s": round(seconds[min(len(seconds) - 1, round(0.95 * (len(seconds) - 1)))], 3),
                        "max_s": round(seconds[-1], 3)},
            "throughput": {"commands": len(batch), "seconds": round(batched, 2),
                           "commands_per_s": round(len(batch) / batched, 2)},
        }), flush=True)


if __name__ == "__main__":
    main()
