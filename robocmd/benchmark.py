"""What every benchmark of scripts/bench.py shares: the commands it times, a method loaded with the pipeline's options,
the warm-up, the timings and their summary, the machine's references, and one JSON row per result; and the parts of
some: a cold start in a fresh process, two checkouts timed side by side, what a batch of LLM results spent, and the
training steps of each setting of a training run with its token account.

Figures are printed, never asserted. On a shared machine other processes only ever add time, so the least of several
runs is the figure of a parse, with the median beside it; a figure that must compare across CPUs is also given in
decode passes of the same run (``reference``: robocmd.machine).

Example:
    >>> summary([0.004, 0.002, 0.003])
    {'n': 3, 'least': 0.002, 'p50': 0.003, 'p95': 0.004, 'max': 0.004, 'mean': 0.003}
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import statistics
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterable
from pathlib import Path

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl

# Commands written for the warm-up, none of them timed: first-call allocations, the grammar's tables.
WARM_UP = ["please move forward", "take the red cup from the shelf", "go to the living room"]
ADAPTER_METHODS = ("finetuned", "hybrid", "constrained", "guided")   # the methods that load an adapter
LEXICON_METHODS = ("grammar_nlu", "guided")


def commands(path: str | Path, required: tuple[str, ...] = ("sentence",), stage: str = "split") -> list[dict]:
    """The records of a JSONL file to time; a missing file names the stage that writes it."""
    if not Path(path).is_file():
        raise SystemExit(f"{path} is missing; run `.venv/bin/python stages/{stage}.py` (stage {stage}) first")
    return read_jsonl(path, required=required)


def method_options(method: str, params: dict, adapter: str | None, overrides: Iterable[str] = (),
                   lexicon: str = config.LEXICON_FILE) -> dict:
    """``infer.<method>`` of ``params`` as CommandParser takes them, the artefacts it loads, then ``--set`` overrides.

    Example: method_options("grammar_nlu", config.load("params.yaml"), "models/x", [])["lexicon"] == "data/lexicon.json"
    """
    options = config.parser_options(method, params)
    if adapter and method in ADAPTER_METHODS:
        options["adapter"] = adapter
    if method in LEXICON_METHODS:
        options["lexicon"] = lexicon
    if method != "grammar_nlu":   # the LLM methods' progress bar; grammar_nlu has none
        options["progress"] = False
    return config.apply_overrides(options, list(overrides), strict=False, source="--set")


def warm_up(run: Callable[[list[str]], object], sentences: list[str] = WARM_UP, times: int = 1) -> None:
    """Run the untimed warm-up commands ``times`` over in one call (a batch of the shape the timed runs have)."""
    run(sentences * times)


def timed(run: Callable[[], object], repeats: int) -> tuple[list[float], object]:
    """(the seconds of each of ``repeats`` calls of ``run``, the last call's result)."""
    seconds, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        seconds.append(time.perf_counter() - start)
    return seconds, result


def percentile(values: list[float], share: float) -> float:
    """The value at ``share`` of the sorted values, nearest rank. Example: percentile([3, 1, 2], 0.5) == 2."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(share * (len(ordered) - 1)))]


def summary(seconds: list[float], scale: float = 1.0, digits: int = 3) -> dict:
    """n, least, median, 95th percentile, most and mean of ``seconds`` times ``scale`` (1000: milliseconds)."""
    values = [s * scale for s in seconds]
    figures = {"least": min(values), "p50": statistics.median(values), "p95": percentile(values, 0.95),
               "max": max(values), "mean": statistics.mean(values)}
    return {"n": len(values), **{k: round(v, digits) for k, v in figures.items()}}


def one_at_a_time(parse: Callable, sentences: list[str], maps: list, decode_pass_s: float) -> dict:
    """Commands parsed one at a time (``parse(sentence, map)``), after the WARM_UP commands, untimed, one by one:
    how many, the p50 and p95 seconds, the p50 in decode passes of this machine (``decode_pass_s``: reference's), the
    most."""
    for sentence in WARM_UP:
        parse(sentence)
    seconds = [timed(functools.partial(parse, s, m), 1)[0][0] for s, m in zip(sentences, maps)]
    figures = summary(seconds)
    return {"commands": len(seconds), "p50_s": figures["p50"], "p95_s": figures["p95"],
            "p50_decode_passes": round(statistics.median(seconds) / decode_pass_s, 2), "max_s": figures["max"]}


def machine_line() -> str:
    """The machine a figure belongs to: CPU, features, threads (robocmd.machine)."""
    from robocmd.machine import describe

    return describe()


def reference(params: dict, sentence: str) -> dict:
    """This machine and its two references in the LLM methods' dtype (infer.constrained.dtype): the model's matmul
    throughput at its own shapes, and one decode pass of ``sentence`` (one new token, the prompt cached)."""
    import torch

    from robocmd.llm.models import configure_threads, load_model, resolve_dtype
    from robocmd.machine import decode_pass_seconds, describe, machine_info, matmul_reference

    options = params["infer"]["constrained"]
    configure_threads(options.get("threads"))
    dtype = resolve_dtype(getattr(torch, options["dtype"]))
    model, tokenizer = load_model(Path(options["base_model"]), dtype=dtype)
    info = machine_info()
    return {"machine": describe(info), **info, "dtype": str(dtype).removeprefix("torch."),
            "matmul_gflops_train_shape": round(matmul_reference(dtype=dtype), 1),
            "matmul_gflops_decode_shape": round(matmul_reference(tokens=1, dtype=dtype), 1),
            "decode_pass_s": round(decode_pass_seconds(model, tokenizer, sentence), 4),
            # one pass over a 40-token draft: what checking guided's draft costs, in decode passes
            "draft_check_pass_s": round(decode_pass_seconds(model, tokenizer, sentence, new_tokens=40), 4)}


def emit(row: dict) -> None:
    """One result: a JSON object on a line of its own, flushed (a long run shows each as it comes)."""
    print(json.dumps(row), flush=True)


# Run in a fresh subprocess: the time from the interpreter's start to the first parsed command.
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
print(json.dumps({"total_s": time.time() - spawned, "import_s": t1 - t0, "load_s": t2 - t1, "first_command_s": t3 - t2}))
"""


def child_json(command: list[str], root: str | Path, cwd: str | Path) -> dict:
    """The JSON object on the last line that ``command`` prints, run in ``cwd`` with the checkout ``root`` first on
    its path (its robocmd is the one timed)."""
    out = subprocess.run(command, cwd=cwd, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(root)},
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def cold_start(method: str, options: dict, sentence: str, runs: int, root: str | Path) -> dict:
    """The median of ``runs`` fresh subprocesses of the checkout ``root``, from their start to the first parsed
    command, with its parts."""
    results = [child_json([sys.executable, "-c", COLD, method, json.dumps(options), sentence, repr(time.time())],
                          root, root) for _ in range(runs)]
    best = sorted(results, key=lambda r: r["total_s"])[len(results) // 2]
    return {k: round(v, 2) for k, v in best.items()}


def least_of_codes(command: list[str], codes: dict[str, str], rounds: int = 2) -> dict[str, dict[str, float]]:
    """Each code (name -> a checkout) running ``command``, each in a process of its own, alternating ``rounds`` times:
    the least of each timing the child prints (its last line, a JSON object of name -> ms), per code."""
    best: dict[str, dict[str, float]] = {name: {} for name in codes}
    for _ in range(rounds):
        for name, root in codes.items():
            for key, ms in child_json(command, root, Path.cwd()).items():
                best[name][key] = min(ms, best[name].get(key, ms))
    return best


def decoding_figures(results: list[dict]) -> dict:
    """What a batch of LLM results spent: new tokens and feedback rounds per command, and the commands whose last
    attempt is a fallback or the guard (an empty command)."""
    rounds = Counter(sum(1 for a in r["attempts"] if a["kind"] == "feedback") for r in results)
    tokens = [sum(a.get("new_tokens") or 0 for a in r["attempts"]) for r in results]
    return {"new_tokens_per_command": round(sum(tokens) / len(tokens), 1),
            "feedback_rounds_per_command": {str(k): v for k, v in sorted(rounds.items())},
            "mean_feedback_rounds": round(sum(k * v for k, v in rounds.items()) / len(results), 3),
            "fallback_empty": sum(1 for r in results if r["attempts"][-1]["kind"] in ("fallback", "guard"))}


def plan_account(rows, records: list[dict], plan) -> str:
    """The token account of a training run's epoch plan, as a line: ``rows`` its trainer's train_dataset, ``records``
    its examples, ``plan`` its TrainConfig; padded and padding-free, prompt and reply, the non-commands' share."""
    from robocmd.llm.training import epoch_plan

    lengths = [len(ids) for ids in rows["input_ids"]]
    replies = sum(sum(1 for label in labels if label != -100) for labels in rows["labels"])
    size = plan.batch_size  # the plan's order is the training order: batches are consecutive examples
    padded = sum(max(lengths[i:i + size]) * len(lengths[i:i + size]) for i in range(0, len(lengths), size))
    order = epoch_plan(records, plan.epochs, plan.noncommands_per_epoch, plan.seed)
    non, total = sum(n for n, r in zip(lengths, order) if not r.get("frames")), sum(lengths)
    return (f"plan: {len(lengths)} examples over {plan.epochs} epochs, {total} tokens "
            f"({total / plan.epochs:.0f} an epoch); padded batches of {size} would compute {padded} "
            f"({padded / total:.2f}x); prompt {total - replies} ({1 - replies / total:.0%}), reply {replies}; "
            f"non-commands {non} tokens ({non / total:.0%})")


def compare_settings(trainers: dict, data: dict, settings: list[tuple], rounds: int) -> None:
    """Each (layout, loss, threads, precision) setting's steps on its layout's batches (``trainers`` and ``data`` by
    layout), the settings interleaved ``rounds`` times, printed as they come; then the median s/step of each, its
    speed-up over the slowest, tokens/s, and the achieved FLOP/s (6 x non-embedding parameters x tokens) as a share
    of the model's matmul throughput on this machine."""
    import torch

    from robocmd.llm.models import configure_threads
    from robocmd.machine import matmul_reference

    runs: dict[tuple, list[float]] = {s: [] for s in settings}
    tokens_per_step: dict[tuple, float] = {}
    for round_ in range(rounds):
        for setting in settings:
            layout, loss_path, threads, precision = setting
            configure_threads(threads)
            tokens_s, step_s, losses = train_steps(trainers[layout], data[layout], precision, loss_path)
            runs[setting].append(step_s)
            tokens_per_step[setting] = tokens_s * step_s
            print(f"round {round_ + 1} layout={layout:6} loss={loss_path:4} threads={threads} precision={precision}: "
                  f"{step_s:6.2f} s/step  loss per step {losses}", flush=True)
    results = {s: statistics.median(v) for s, v in runs.items()}
    slowest = max(results.values())
    flops_per_token = 6 * next(iter(trainers.values())).model.num_parameters(exclude_embeddings=True)
    print("median s/step (and speed-up over the slowest), tokens/s, achieved GFLOP/s and its share of the reference:")
    for (layout, loss_path, threads, precision), step_s in results.items():
        configure_threads(threads)
        ref = matmul_reference(dtype=torch.bfloat16 if precision == "bf16" else torch.float32)
        gflops = tokens_per_step[(layout, loss_path, threads, precision)] / step_s * flops_per_token / 1e9
        print(f"  layout={layout:6} loss={loss_path:4} threads={threads} precision={precision}: {step_s:6.2f} "
              f"({slowest / step_s:.2f}x)  {gflops * 1e9 / flops_per_token:7.1f} tokens/s  {gflops:6.1f} GFLOP/s "
              f"= {gflops / ref:.0%} of {ref:.1f}")


def train_steps(trainer, data, precision, loss_path):
    """(tokens/s, s/step, the loss of each step) of forward + backward + optimizer steps on ``data``; the first step
    warms up kernels and allocator; the weights are put back after, so that the next setting starts from them."""
    import torch
    from trl import SFTTrainer

    from robocmd.llm.training import completion_loss

    model = trainer.model
    model.train()
    params = [p for p in model.parameters() if p.requires_grad]
    saved = [p.detach().clone() for p in params]
    opt = torch.optim.AdamW(params, lr=trainer.args.learning_rate)
    times, losses, tokens = [], [], 0
    for i, batch in enumerate(data):
        autocast = torch.autocast("cpu", dtype=torch.bfloat16) if precision == "bf16" else contextlib.nullcontext()
        start = time.perf_counter()
        with autocast:
            loss = (SFTTrainer.compute_loss(trainer, model, dict(batch)) if loss_path == "trl"
                    else completion_loss(model, dict(batch)))
        loss.backward()
        opt.step()
        opt.zero_grad(set_to_none=True)
        elapsed = time.perf_counter() - start
        if i > 0:
            times.append(elapsed)
            tokens += int(batch["input_ids"].numel() if "attention_mask" not in batch else batch["attention_mask"].sum())
        losses.append(round(float(loss.detach()), 4))
    with torch.no_grad():
        for p, s in zip(params, saved):
            p.copy_(s)
    return tokens / sum(times), sum(times) / len(times), losses
