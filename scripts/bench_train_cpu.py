"""CPU training speed: where a step's time goes, and each setting timed on the same batches.

First a token account of the run's epoch plan (params.yaml's train section, no model): tokens per epoch
padded and padding-free, prompt vs reply, the non-commands' share. Then the timed settings, on the same
first ``--steps`` batches of the plan: padded vs padding-free batches (``--layout``), TRL's own loss vs
robocmd's completion loss (``--loss``: the LM head on reply positions only), fp32 vs bf16 autocast
(``--precision``; bf16 is emulated, and slow, on a CPU without AVX512-BF16/AMX), threads. Each setting's
forward + backward + optimizer step is timed, the loss of each step printed (the loss paths must agree).
Timings on a shared machine are noisy: compare the ratios, and rerun. Each setting is also stated against this
machine (robocmd.machine, measured in the same run): tokens/s, and the achieved FLOP/s (the Trainer's count,
6 x non-embedding parameters x tokens) as a share of the model's matmul throughput at its own shapes.

    python scripts/bench_train_cpu.py --steps 4 --layout padded free --loss trl ours
    python scripts/bench_train_cpu.py --steps 4 --threads 1 2 --precision fp32 bf16
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import statistics
import time
from dataclasses import replace
from pathlib import Path

import torch
from trl import SFTTrainer

from robocmd import config as params_config
from robocmd.config import BASE_MODEL_DIR
from robocmd.corpus.jsonl import read_jsonl
from robocmd.llm.models import configure_threads
from robocmd.llm.training import build_trainer, completion_loss, epoch_plan
from robocmd.options import train_config

TRAIN_FILES = ("data/split/train.jsonl", "data/split/noncommands_train.jsonl")


def token_account(trainer, config) -> None:
    """Tokens the run computes, from the tokenized plan: what padding, prompts and non-commands cost."""
    rows = trainer.train_dataset
    lengths = [len(ids) for ids in rows["input_ids"]]
    replies = [sum(1 for label in labels if label != -100) for labels in rows["labels"]]
    # the plan's order is the training order (sequential sampler): batches are consecutive examples
    padded = sum(max(lengths[i:i + config.batch_size]) * len(lengths[i:i + config.batch_size])
                 for i in range(0, len(lengths), config.batch_size))
    plan = epoch_plan(records(), config.epochs, config.noncommands_per_epoch, config.seed)
    non = sum(n for n, r in zip(lengths, plan) if not r.get("frames"))
    total = sum(lengths)
    print(f"plan: {len(lengths)} examples over {config.epochs} epochs, {total} tokens "
          f"({total / config.epochs:.0f} an epoch); padded batches of {config.batch_size} would compute "
          f"{padded} ({padded / total:.2f}x); prompt {total - sum(replies)} ({1 - sum(replies) / total:.0%}), "
          f"reply {sum(replies)}; non-commands {non} tokens ({non / total:.0%})")


def records() -> list[dict]:
    return [r for name in TRAIN_FILES for r in read_jsonl(name)]


def run(trainer, data, precision, loss_path):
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
            if loss_path == "trl":
                loss = SFTTrainer.compute_loss(trainer, model, dict(batch))
            else:
                loss = completion_loss(model, dict(batch))
        loss.backward()
        opt.step()
        opt.zero_grad(set_to_none=True)
        elapsed = time.perf_counter() - start
        if i > 0:   # the first step warms up kernels and allocator
            times.append(elapsed)
            tokens += int(batch["input_ids"].numel() if "attention_mask" not in batch else batch["attention_mask"].sum())
        losses.append(round(float(loss.detach()), 4))
    with torch.no_grad():   # the next setting starts from the same weights
        for p, s in zip(params, saved):
            p.copy_(s)
    return tokens / sum(times), sum(times) / len(times), losses


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default=BASE_MODEL_DIR)
    parser.add_argument("--steps", type=int, default=4, help="batches timed per setting (+1 warm-up)")
    parser.add_argument("--layout", nargs="+", default=["padded", "free"], choices=["padded", "free"])
    parser.add_argument("--loss", nargs="+", default=["trl", "ours"], choices=["trl", "ours"])
    parser.add_argument("--precision", nargs="+", default=["fp32"], choices=["fp32", "bf16"])
    parser.add_argument("--threads", nargs="+", type=int, default=[torch.get_num_threads()])
    parser.add_argument("--rounds", type=int, default=2,
                        help="settings are interleaved this many times; the median is reported (a shared CPU is noisy)")
    args = parser.parse_args()

    from robocmd.machine import describe, matmul_reference

    print(f"machine: {describe()}; matmul reference (576 x 1536, 256 tokens): fp32 "
          f"{matmul_reference():.1f} GFLOP/s" + (f", bf16 {matmul_reference(dtype=torch.bfloat16):.1f} GFLOP/s"
                                                 if "bf16" in args.precision else ""), flush=True)
    config = replace(train_config(params_config.load(), base_model=args.base), precision="fp32")
    trainers = {layout: build_trainer(replace(config, padding_free=layout == "free"), records(),
                                      Path("/tmp/robocmd-bench-ckpt")) for layout in args.layout}
    token_account(trainers[args.layout[0]], config)
    data = {layout: batches(trainer, args.steps + 1) for layout, trainer in trainers.items()}
    settings = list(itertools.product(args.layout, args.loss, args.threads, args.precision))
    runs: dict[tuple, list[float]] = {s: [] for s in settings}
    tokens_per_step: dict[tuple, float] = {}
    for round_ in range(args.rounds):
        for layout, loss_path, threads, precision in settings:
            configure_threads(threads)
            tokens_s, step_s, losses = run(trainers[layout], data[layout], precision, loss_path)
            runs[(layout, loss_path, threads, precision)].append(step_s)
            tokens_per_step[(layout, loss_path, threads, precision)] = tokens_s * step_s
            print(f"round {round_ + 1} layout={layout:6} loss={loss_path:4} threads={threads} precision={precision}: "
                  f"{step_s:6.2f} s/step  loss per step {losses}", flush=True)
    results = {s: statistics.median(v) for s, v in runs.items()}
    slowest = max(results.values())
    model = trainers[args.layout[0]].model
    flops_per_token = 6 * model.num_parameters(exclude_embeddings=True)
    print("median s/step (and speed-up over the slowest), tokens/s, achieved GFLOP/s and its share of the reference:")
    for (layout, loss_path, threads, precision), step_s in results.items():
        configure_threads(threads)
        reference = matmul_reference(dtype=torch.bfloat16 if precision == "bf16" else torch.float32)
        tokens_s = tokens_per_step[(layout, loss_path, threads, precision)] / step_s
        print(f"  layout={layout:6} loss={loss_path:4} threads={threads} precision={precision}: {step_s:6.2f} "
              f"({slowest / step_s:.2f}x)  {tokens_s:7.1f} tokens/s  {tokens_s * flops_per_token / 1e9:6.1f} GFLOP/s "
              f"= {tokens_s * flops_per_token / 1e9 / reference:.0%} of {reference:.1f}")


def batches(trainer, n):
    return list(itertools.islice(iter(trainer.get_train_dataloader()), n))


if __name__ == "__main__":
    main()
