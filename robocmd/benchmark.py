"""What every benchmark of scripts/bench.py shares: the commands it times, a method loaded with the pipeline's options,
the warm-up, the timings and their summary, the machine's references, and one JSON row per result.

Figures are printed, never asserted. On a shared machine other processes only ever add time, so the least of several
runs is the figure of a parse, with the median beside it; a figure that must compare across CPUs is also given in
decode passes of the same run (``reference``: robocmd.machine).

Example:
    >>> summary([0.004, 0.002, 0.003])
    {'n': 3, 'least': 0.002, 'p50': 0.003, 'p95': 0.004, 'max': 0.004, 'mean': 0.003}
"""

from __future__ import annotations

import json
import statistics
import time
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
