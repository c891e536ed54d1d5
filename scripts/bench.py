"""The benchmarks, one subcommand each; what they share (commands, method loading, warm-up, timings, the machine's
references, JSON rows) is robocmd/benchmark.py. Figures are printed, never asserted.

    .venv/bin/python scripts/bench.py latency --methods guided,constrained --input data/split/dev.jsonl --cold 0
    .venv/bin/python scripts/bench.py infer --method hybrid --adapter models/adapters/smollm2-lora --batch-sizes 32
    .venv/bin/python scripts/bench.py constrained --adapter models/adapters/smollm2-lora --n 66
    taskset -c 0 .venv/bin/python scripts/bench.py nlu --repeat 3
    .venv/bin/python scripts/bench.py normalize
    .venv/bin/python scripts/bench.py map-scale --sizes 1000 10000 --baseline /tmp/before
    .venv/bin/python scripts/bench.py clarify --split dev
    .venv/bin/python scripts/bench.py train-cpu --steps 4 --precision fp32 bf16

Each subcommand's --help says what it measures; docs/speed.md gives the figures and the commands that made them.
Use dev or training commands, never test, where a method was tuned or counted on train (the lexicon drafts training
commands too well: dev is the fair input).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import random
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

from robocmd import config

# The harness is imported inside each benchmark: map-scale --baseline runs this file on another checkout's robocmd,
# which may predate robocmd/benchmark.py, so map-scale reads only modules every checkout has (side_by_side, which
# runs in this checkout alone, uses the harness).

ROOT = Path(__file__).resolve().parent.parent

def latency(args) -> None:
    """What a robot waits for, per method (params.yaml's infer.<method>, then --set): cold start (a fresh python, to
    the first parsed command: imports, model and adapter load, grammar tokenizer, one command; the first run of an
    adapter merges it and caches the merge); latency (--n commands one at a time after a warm-up: p50, p95, and p50
    in decode passes of this machine); throughput (predict_many over --batch commands, commands per second).
    constrained+lexicon drafts with grammar_nlu's parse; guided-ungated is guided with its decoder gate off. Prints
    the machine and its references, then one JSON row per method."""
    from robocmd.benchmark import cold_start, commands, emit, method_options, one_at_a_time, reference, timed, warm_up
    from robocmd.parser import CommandParser

    params = config.load(args.params)
    records = commands(args.input, ("sentence",) + (("map",) if args.map else ()))
    sentences = [r["sentence"] for r in records]
    maps = [r["map"] if args.map else None for r in records]
    machine = reference(params, sentences[0])
    emit(machine)
    for name in args.methods.split(","):
        method = {"constrained+lexicon": "constrained", "guided-ungated": "guided"}.get(name, name)
        options = method_options(method, params, args.adapter, args.set, args.lexicon)
        if name == "constrained+lexicon":
            options["draft_lexicon"] = args.lexicon
        if name == "guided-ungated":  # the decoder on every command, as before the gate
            options["gate"] = {**options.get("gate", {}), "enabled": False}
        cold = cold_start(method, options, sentences[0], args.cold, ROOT) if args.cold else None
        parser = CommandParser(method, **options)
        one_by_one = one_at_a_time(parser.parse, sentences[:args.n], maps, machine["decode_pass_s"])
        # a fresh parser for the batch: the last replies draft the command language's structure, and the timed ones
        # would draft themselves; warmed on a whole batch of 33 at the batch's shapes
        parser = CommandParser(method, **options)
        warm_up(parser.predict_many, times=11)
        batch = sentences[:args.batch]
        batched = timed(lambda: parser.predict_many(batch, maps[:args.batch] if args.map else None), 1)[0][0]
        emit({"method": name, "map": args.map, "options": {k: v for k, v in options.items() if k != "progress"},
              "cold_start": cold, "latency": one_by_one,
              "throughput": {"commands": len(batch), "seconds": round(batched, 2),
                             "commands_per_s": round(len(batch) / batched, 2)}})


def infer(args) -> None:
    """Batched LLM inference: predict_many over --commands of --input (repeated to fill them), --repeats times per
    batch size after a warm-up; the median seconds with min and max, commands per second, new tokens and feedback
    rounds per command. One JSON row per batch size."""
    from robocmd.benchmark import commands, decoding_figures, emit, timed
    from robocmd.parser import CommandParser

    sentences = [r["sentence"] for r in commands(args.input)]
    sentences = (sentences * (args.commands // len(sentences) + 1))[:args.commands]
    options = config.apply_overrides({"base_model": args.base_model, "threads": args.threads, "progress": False},
                                     args.set, strict=False, source="--set")
    if args.adapter:
        options["adapter"] = args.adapter
    for batch_size in (int(b) for b in args.batch_sizes.split(",")):
        parser = CommandParser(args.method, **{**options, "batch_size": batch_size})
        parser.predict_many(sentences[:min(4, len(sentences))])
        seconds, results = timed(lambda: parser.predict_many(sentences), args.repeats)
        median = statistics.median(seconds)
        emit({"method": args.method, "batch_size": batch_size, "commands": len(sentences), "threads": args.threads,
              "options": {k: v for k, v in options.items() if k != "progress"}, "seconds_median": round(median, 2),
              "seconds_min": round(min(seconds), 2), "seconds_max": round(max(seconds), 2),
              "commands_per_s": round(len(sentences) / median, 2),
              "commands_per_s_best": round(len(sentences) / min(seconds), 2), **decoding_figures(results)})


DECODE_MODES = ("fast_forward", "step_by_step", "unconstrained")


def constrained(args) -> None:
    """The constrained decoder: the grammar build per command (text and llguidance compile; target <= 20 ms), then
    --n commands decoded three ways in the same batches (fast-forward of forced tokens, as the method; step by step;
    unconstrained), the order rotating each round so that a shared CPU's drift cancels: seconds, tokens, forward
    passes and the time on masks."""
    from robocmd.benchmark import commands, timed
    from robocmd.decoding.command_grammar import build_grammar, new_matcher
    from robocmd.llm.constrained import load_constrained

    sentences = [r["sentence"] for r in commands(args.input)]
    method = load_constrained(base_model=args.base_model, adapter=args.adapter, batch_size=args.batch_size,
                              max_new_tokens=args.max_new_tokens, threads=args.threads, progress=False)
    new_matcher(method.lltok, build_grammar(sentences[0]))
    build = sorted(1000 * timed(lambda: new_matcher(method.lltok, build_grammar(s)), 1)[0][0] for s in sentences)
    print(f"grammar build: {len(build)} commands, median {statistics.median(build):.1f} ms, "
          f"p90 {build[int(0.9 * (len(build) - 1))]:.1f} ms, max {build[-1]:.1f} ms  (target <= 20 ms)")
    todo = sentences[:args.n]
    method.generate(todo[:1])
    seconds = dict.fromkeys(DECODE_MODES, 0.0)
    for rnd in range(args.rounds):
        for mode in DECODE_MODES[rnd % 3:] + DECODE_MODES[:rnd % 3]:
            before = dict(method.stats)
            spent, (generations, _) = timed(lambda: method.generate(todo, constrained=mode != "unconstrained",
                                                                    fast_forward=mode == "fast_forward"), 1)
            seconds[mode] += spent[0]
            steps = method.stats["steps"] - before["steps"]
            print(f"round {rnd + 1} {mode}: {spent[0]:.2f} s, {sum(g.new_tokens for g in generations) / len(todo):.1f} "
                  f"tokens per command, {steps if mode != 'unconstrained' else '-'} constrained forward passes, "
                  f"mask {method.stats['mask_seconds'] - before['mask_seconds']:.2f} s", flush=True)
    base = seconds["unconstrained"]
    print(f"decode: {len(todo)} commands x {args.rounds} rounds, batch {args.batch_size}; seconds "
          + ", ".join(f"{m} {seconds[m]:.2f} ({seconds[m] / base:.2f}x unconstrained)" for m in DECODE_MODES))


def nlu(args) -> None:
    """Throughput of the grammar NLU (pin it to one core with taskset -c 0): every command of --input parsed --repeat
    times, the per-sentence memo off unless --memo; the best of the repeats, the median beside it."""
    from robocmd.benchmark import commands, timed
    from robocmd.nlu.grammar_nlu import load_grammar_nlu

    loading, parser = timed(lambda: load_grammar_nlu(args.lexicon, **({} if args.memo else {"memo_size": 0})), 1)
    sentences = [r["sentence"] for r in commands(args.input)]
    parser.predict(sentences[0])
    seconds, results = timed(lambda: parser.predict_many(sentences), args.repeat)
    n, best, median = len(sentences), min(seconds), statistics.median(seconds)
    empty = sum(1 for r in results if not r["command"]["frames"])
    print(f"load {loading[0]:.2f} s; {n} commands x {args.repeat}: best {n / best:.1f} commands/s "
          f"({1000 * best / n:.2f} ms each), median {n / median:.1f} commands/s; {empty}/{n} empty commands"
          f"{' (memo on)' if args.memo else ''}")


def normalize(args) -> None:
    """robocmd.text.normalize: microseconds per call on the HuRIC sentences (--huric, else $HURIC_DIR) and their
    typed variant, 20 rounds."""
    import warnings

    from robocmd.benchmark import timed
    from robocmd.corpus.huric import read_corpus
    from robocmd.text.normalize import as_typed
    from robocmd.text.normalize import normalize as normalized

    warnings.simplefilter("ignore")  # the corpus's known semanticHead warnings are not news here
    sentences = [r["sentence"] for r in read_corpus(args.huric or os.environ.get("HURIC_DIR", "../shared/huric/en"))]
    for name, inputs in (("HuRIC sentences", sentences), ("as_typed(HuRIC)", [as_typed(s) for s in sentences])):
        spent = timed(lambda: [normalized(s) for _ in range(20) for s in inputs], 1)[0][0]
        print(f"normalize on {len(inputs)} {name}: {spent / (20 * len(inputs)) * 1e6:.1f} us per call")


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


def map_scale(args) -> None:
    """Maps of a robot's size: one grounded grammar_nlu parse of each of --commands dev commands (gold frames that
    ground an element) with its own HuRIC map, then with N entities of HuRIC's maps added (new atoms, one per --area
    square units around it). The map is read and indexed once and given to every parse, as a robot does; the least
    of --repeats parses (ms), what the map adds over HuRIC's own, that over N log N, the index's first parse and the
    JSON read. With --baseline DIR (another checkout) both codes run, each in a process of its own, alternating
    twice, side by side with their ratio."""
    from robocmd.corpus.jsonl import read_jsonl
    from robocmd.language.semantic_map import SemanticMap
    from robocmd.machine import describe
    from robocmd.parser import CommandParser

    if args.baseline:
        return side_by_side(args)
    say = (lambda *a, **k: None) if args.json else print
    say(describe())
    pool = [e for r in read_jsonl(ROOT / "data/huric.jsonl") for e in r["map"]["entities"]]
    dev = [r for r in read_jsonl(ROOT / "data/split/dev.jsonl")
           if any(e.get("atom") for f in r["frames"] for e in f["elements"])][: args.commands]
    parser = CommandParser.from_params("grammar_nlu", args.params)

    def ms(run) -> tuple[float, object]:
        start = time.perf_counter()
        result = run()
        return (time.perf_counter() - start) * 1000, result

    def parse(record, semantic_map, repeats):
        """(first parse ms: the index is built there, the least ms of the next ``repeats``, the last result). The
        least, not the median: on a shared machine the other processes only ever add time."""
        runs = [ms(lambda: parser.predict_many([record["sentence"]], [semantic_map])[0]) for _ in range(1 + repeats)]
        return runs[0][0], min(t for t, _ in runs[1:]), runs[-1][1]

    rows, timings = {n: [] for n in args.sizes}, {}
    say(f"{len(dev)} dev commands, {args.repeats} repeats each; entity pool: {len(pool)} HuRIC entities")
    for k, record in enumerate(dev):
        own = SemanticMap.from_json(record["map"])
        parse(record, own, 1)  # warm: the grammar and its tables load on the first parse
        _, base, answer = parse(record, own, args.repeats)
        timings[f"{k} own"] = base
        line = [f"{record['sentence']!r}: own map ({len(own.entities)}) {base:.1f} ms"]
        for n in args.sizes:
            reading, big = ms(lambda: SemanticMap.from_json(json.loads(json.dumps(
                grown(record["map"], n, pool, args.area, seed=k)))))
            first, least, result = parse(record, big, args.repeats)
            rows[n].append((least - base, first - least, reading))
            timings[f"{k} {n}"] = least
            line.append(f"{n}: {least:.1f} ms ({'executable' if result['executable'] else 'asks'})")
        say("  " + "; ".join(line) + f"; grounded {answer['command']['groundings']}")
    if args.json:
        return print(json.dumps(timings))
    print("\nentities | added per parse, median over commands (ms) | added / (N log2 N) x 1e6 | "
          "index on first parse (ms) | reading the map's JSON (ms)")
    for n in args.sizes:
        added, index, read = (statistics.median(row[i] for row in rows[n]) for i in range(3))
        print(f"{n:>8} | {added:>8.2f} | {added / (n * math.log2(n)) * 1e6:>8.3f} | {index:>8.1f} | {read:>8.1f}")


def side_by_side(args) -> None:
    """This code and the --baseline checkout's, each in its own process, alternating twice; the least of each."""
    from robocmd.benchmark import least_of_codes
    from robocmd.machine import describe

    print(describe())
    child = [sys.executable, str(Path(__file__).resolve()), "map-scale", "--json", "--commands", str(args.commands),
             "--repeats", str(args.repeats), "--area", str(args.area), "--params", str(args.params.resolve()),
             "--sizes", *map(str, args.sizes)]
    codes = {"baseline": str(args.baseline.resolve()), "this": str(ROOT)}
    best = least_of_codes(child, codes, rounds=2)
    print(f"one grounded grammar_nlu parse, least of 2 x {args.repeats} (ms): baseline {codes['baseline']} | "
          "this code | ratio")
    for key in best["this"]:
        old, new = best["baseline"].get(key), best["this"][key]
        print(f"  command {key:>12}: {old:8.2f} | {new:8.2f} | {new / old:.2f}" if old else f"  {key}: {new:.2f}")
    for size in ["own", *map(str, args.sizes)]:
        keys = [k for k in best["this"] if k.endswith(f" {size}") and k in best["baseline"]]
        old, new = (statistics.median(best[name][k] for k in keys) for name in ("baseline", "this"))
        print(f"median over commands, {size} map: {old:.2f} | {new:.2f} | {new / old:.2f}")


def clarify(args) -> None:
    """CommandParser.clarify, ms per answer: each case of data/probes/<split> with answers (stage probe_sets) parsed
    once with its map (grammar_nlu, params.yaml), then each answer taken --repeats times, timed one by one; the mean,
    median, 95th percentile and maximum, over every answer and per kind (issue 28's target: 5 ms)."""
    from robocmd.benchmark import commands, machine_line, summary, timed
    from robocmd.language.semantic_map import SemanticMap
    from robocmd.parser import CommandParser

    cases = [c for c in commands(args.set_dir / f"{args.split}.jsonl", (), "probe_sets") if c.get("follow_ups")]
    print(machine_line())
    parser = CommandParser.from_params("grammar_nlu", args.params)
    maps = [SemanticMap.from_json(c["map"]) for c in cases]
    results = parser.predict_many([c["sentence"] for c in cases], maps)
    times: dict[str, list[float]] = defaultdict(list)
    for case, semantic_map, result in zip(cases, maps, results):
        for follow in case["follow_ups"] if result.get("clarification") else ():
            times[follow["kind"]] += timed(lambda: parser.clarify(result, follow["answer"], semantic_map), args.repeats)[0]
    if not times:
        raise SystemExit("bench clarify: no case asked a question")
    print(f"{args.split}: {len(cases)} cases with answers, {args.repeats} repeats")
    for kind, seconds in [("every answer", [t for ts in times.values() for t in ts]), *sorted(times.items())]:
        s = summary(seconds, 1000)
        print(f"{kind:>14}: {s['n']:>5} answers, mean {s['mean']:.3f} ms, median {s['p50']:.3f}, p95 {s['p95']:.3f}, "
              f"max {s['max']:.3f}")


def train_cpu(args) -> None:
    """CPU training speed: a token account of the run's epoch plan (params.yaml's train section: padded and
    padding-free, prompt and reply, the non-commands' share), then each setting on the same first --steps batches,
    interleaved --rounds times: padded or padding-free batches (--layout), TRL's loss or the completion loss (--loss:
    the LM head on reply positions only; the losses must agree), fp32 or bf16 autocast (--precision), threads. The
    median s/step, tokens/s, and the achieved FLOP/s (6 x non-embedding parameters x tokens) as a share of the
    model's matmul throughput on this machine."""
    from dataclasses import replace

    import torch

    from robocmd.benchmark import commands, compare_settings, machine_line, plan_account
    from robocmd.llm.training import build_trainer
    from robocmd.machine import matmul_reference
    from robocmd.options import train_config

    def records() -> list[dict]:
        return [r for name in ("data/split/train.jsonl", "data/split/noncommands_train.jsonl") for r in commands(name)]

    print(f"machine: {machine_line()}; matmul reference (576 x 1536, 256 tokens): fp32 {matmul_reference():.1f} GFLOP/s"
          + (f", bf16 {matmul_reference(dtype=torch.bfloat16):.1f} GFLOP/s" if "bf16" in args.precision else ""),
          flush=True)
    plan_config = replace(train_config(config.load(), base_model=args.base_model), precision="fp32")
    trainers = {layout: build_trainer(replace(plan_config, padding_free=layout == "free"), records(),
                                      Path("/tmp/robocmd-bench-ckpt")) for layout in args.layout}
    print(plan_account(trainers[args.layout[0]].train_dataset, records(), plan_config))
    data = {layout: list(itertools.islice(iter(t.get_train_dataloader()), args.steps + 1)) for layout, t in trainers.items()}
    settings = list(itertools.product(args.layout, args.loss, args.threads or [torch.get_num_threads()], args.precision))
    compare_settings(trainers, data, settings, args.rounds)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    subs = ap.add_subparsers(dest="bench", required=True)

    def sub(name, run, **defaults):
        p = subs.add_parser(name, help=" ".join(run.__doc__.split(":")[0].split()), description=run.__doc__)
        p.set_defaults(run=run)
        if "input" in defaults:
            p.add_argument("--input", type=Path, default=ROOT / defaults["input"], help="JSONL with a sentence field")
        if "params" in defaults:
            p.add_argument("--params", type=Path, default=ROOT / "params.yaml")
        if "adapter" in defaults:
            p.add_argument("--adapter", default=defaults["adapter"], help="the LLM methods' adapter")
        if "base_model" in defaults:
            p.add_argument("--base-model", default=config.BASE_MODEL_DIR)
        if "threads" in defaults:
            p.add_argument("--threads", type=int, default=None, help="torch intra-op threads (default: one per core)")
        if "set" in defaults:
            p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                           help="an option of the method (LLMOptions), value as YAML (e.g. dtype=float32)")
        return p

    p = sub("latency", latency, input="data/split/train.jsonl", params=1, adapter="models/adapters/smollm2-lora", set=1)
    p.add_argument("--lexicon", default=config.LEXICON_FILE, help="guided's grammar_nlu lexicon")
    p.add_argument("--methods", default="constrained,finetuned")
    p.add_argument("--n", type=int, default=60, help="one-at-a-time commands timed (>= 50)")
    p.add_argument("--batch", type=int, default=66, help="commands in the throughput run")
    p.add_argument("--cold", type=int, default=3, help="cold-start subprocesses per method")
    p.add_argument("--map", action="store_true", help="parse each timed command with its record's map")
    p = sub("infer", infer, input="data/split/test.jsonl", adapter=None, base_model=1, threads=1, set=1)
    p.add_argument("--method", default="finetuned", choices=["zero_shot", "finetuned", "hybrid", "constrained"])
    p.add_argument("--commands", type=int, default=66, help="commands per timed run (the input is repeated)")
    p.add_argument("--batch-sizes", default="32", help="comma-separated, e.g. 1,8,32")
    p.add_argument("--repeats", type=int, default=3)
    p = sub("constrained", constrained, input="data/split/train.jsonl", adapter=None, base_model=1, threads=1)
    p.add_argument("--n", type=int, default=16, help="commands decoded (the grammar build uses the whole input)")
    p.add_argument("--batch-size", type=int, default=33)
    p.add_argument("--max-new-tokens", type=int, default=80)
    p.add_argument("--rounds", type=int, default=2, help="each round decodes the commands all three ways")
    p = sub("nlu", nlu, input="data/split/test.jsonl")
    p.add_argument("--lexicon", default=config.LEXICON_FILE)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--memo", action="store_true", help="keep the per-sentence memo on (repeats become lookups)")
    sub("normalize", normalize).add_argument("--huric", help="the HuRIC folder (default: $HURIC_DIR)")
    p = sub("map-scale", map_scale, params=1)
    p.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000, 5000, 10000])
    p.add_argument("--commands", type=int, default=5)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--area", type=float, default=4.0, help="square map units per added entity (default 4)")
    p.add_argument("--baseline", type=Path, help="another checkout: its code timed beside this one, in one run")
    p.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # a --baseline child: timings as JSON
    p = sub("clarify", clarify, params=1)
    p.add_argument("--split", default="dev")
    p.add_argument("--set-dir", type=Path, default=ROOT / "data/probes/clarify")
    p.add_argument("--repeats", type=int, default=3)
    p = sub("train-cpu", train_cpu, base_model=1)
    p.add_argument("--steps", type=int, default=4, help="batches timed per setting (+1 warm-up)")
    p.add_argument("--layout", nargs="+", default=["padded", "free"], choices=["padded", "free"])
    p.add_argument("--loss", nargs="+", default=["trl", "ours"], choices=["trl", "ours"])
    p.add_argument("--precision", nargs="+", default=["fp32"], choices=["fp32", "bf16"])
    p.add_argument("--threads", nargs="+", type=int, help="torch threads, each a setting (default: torch's)")
    p.add_argument("--rounds", type=int, default=2, help="settings interleaved this many times; the median reported")
    return ap


def main(argv: list[str] | None = None) -> None:
    args = build_parser().parse_args(argv)
    args.run(args)


if __name__ == "__main__":
    main()
