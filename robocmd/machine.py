"""What machine a run ran on, and a reference speed measured on it, so that figures carry their machine.

Absolute times mean little across CPUs (AMX bf16, AVX-512 bf16 and AVX2-only fp32 CPUs have all run this
project), so every benchmark and training run records the CPU it ran on and a reference measured in the same
process: the model's own matmul throughput (``matmul_reference``). Speed is then stated against it.

Example:
    >>> info = machine_info()
    >>> sorted(info)[:3]
    ['cpu_features', 'cpu_model', 'cuda']
    >>> set(info["cpu_features"]) <= set(FEATURES)
    True
"""

from __future__ import annotations

import platform
import time
from pathlib import Path

import torch

# the CPU flags that change how fast (bf16, int8) or with what kernels torch computes here
FEATURES = ("avx2", "fma", "avx512f", "avx512_bf16", "avx512_vnni", "amx_bf16", "amx_tile", "avx_vnni")


def _cpuinfo() -> tuple[str, set[str]]:
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:  # not Linux: the platform's own name, no flags
        return platform.processor() or platform.machine(), set()
    model, flags = platform.machine(), set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "model name" and model == platform.machine():
            model = value.strip()
        elif key.strip() == "flags" and not flags:
            flags = set(value.split())
    return model, flags


def machine_info() -> dict:
    """The CPU's model and the features of ``FEATURES`` it has, torch's threads and version, the GPU if any."""
    model, flags = _cpuinfo()
    return {"cpu_model": model, "cpu_features": [f for f in FEATURES if f in flags],
            "threads": torch.get_num_threads(), "torch": torch.__version__,
            "cuda": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None}


def describe(info: dict | None = None) -> str:
    """One line for a benchmark's header: ``AMD EPYC (avx2, fma), 2 threads, torch 2.13.0``."""
    info = info or machine_info()
    where = info["cuda"] or f"{info['cpu_model']} ({', '.join(info['cpu_features']) or 'no listed features'})"
    return f"{where}, {info['threads']} threads, torch {info['torch']}"


def matmul_reference(hidden: int = 576, intermediate: int = 1536, tokens: int = 256, dtype=torch.float32,
                     seconds: float = 1.0, device: str = "cpu") -> float:
    """GFLOP/s of this machine on the model's own shapes: ``tokens`` rows through a (hidden x intermediate) layer.

    The defaults are SmolLM2-135M's MLP (576 -> 1536) at a training batch's token count; ``tokens=1`` gives the
    decode shape. It repeats the product for about ``seconds`` after a warm-up and counts 2 FLOPs per
    multiply-add. Training's achieved FLOP/s is stated as a share of this (``robocmd.llm.training``).
    """
    a = torch.randn(tokens, hidden, dtype=dtype, device=device)
    w = torch.randn(hidden, intermediate, dtype=dtype, device=device)
    sync = torch.cuda.synchronize if device.startswith("cuda") else (lambda: None)   # GPU products run async
    for _ in range(3):
        a @ w
    sync()
    count, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds or count < 3:
        a @ w
        count += 1
        if count % 100 == 0:
            sync()
    sync()
    elapsed = time.perf_counter() - start
    return 2 * tokens * hidden * intermediate * count / elapsed / 1e9


def decode_pass_seconds(model, tokenizer, sentence: str, repeats: int = 20, new_tokens: int = 1) -> float:
    """The median time of one decode pass of one command: ``new_tokens`` (one) fed, the command's prompt cached.

    The unit that latency is stated in (``scripts/bench_latency.py``): a method that needs ``k`` such passes per
    command takes about ``k`` of them, on any CPU. The prompt is the LLM methods' own (robocmd.llm.prompts).
    ``new_tokens=40`` times one pass that checks a 40-token draft (speculative decoding's unit of work).
    """
    from robocmd.llm.prompts import chat_messages

    ids = tokenizer.apply_chat_template(chat_messages(sentence), add_generation_prompt=True, return_tensors="pt")
    ids = ids["input_ids"] if hasattr(ids, "keys") else ids
    with torch.inference_mode():
        prefix = model(ids, use_cache=True)
        token = prefix.logits[:, -1:].argmax(-1).repeat(1, new_tokens)
        times = []
        for _ in range(repeats + 3):
            cache = _copy_cache(prefix.past_key_values)
            start = time.perf_counter()
            model(token, past_key_values=cache, use_cache=True)
            times.append(time.perf_counter() - start)
    return sorted(times[3:])[repeats // 2]


def _copy_cache(cache):
    import copy

    return copy.deepcopy(cache)   # a pass appends to the cache: each timed pass starts from the same prompt
