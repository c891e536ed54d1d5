"""CPU training speed: the same batches in fp32 and in bf16 autocast, TRL step vs a plain loop, LoRA dropout.

Builds the real SFTTrainer (robocmd.training.build_trainer) on the first commands of the
training split, takes its first ``--steps`` batches once, and times forward + backward +
optimizer step on exactly those batches for each setting. Those first batches are the
longest (batches are grouped by length), so tokens/s here is above a whole run's average.
The loss of each step is printed too, so a precision that harms the loss shows. Timings on a shared machine are noisy:
compare the ratios, and rerun.

    PYTHONPATH=. python scripts/bench_train_cpu.py --steps 4 --threads 2 --precision fp32 bf16
    PYTHONPATH=. python scripts/bench_train_cpu.py --mode trl loop --threads 1 2
    PYTHONPATH=. python scripts/bench_train_cpu.py --precision bf16 --threads 2 --lora-dropout 0 0.05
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

from robocmd.config import BASE_MODEL_DIR
from robocmd.jsonl import read_jsonl
from robocmd.models import configure_threads
from robocmd.training import TrainConfig, build_trainer


def batches(trainer, n):
    return list(itertools.islice(iter(trainer.get_train_dataloader()), n))


def run(trainer, data, precision, mode):
    model = trainer.model
    model.train()
    params = [p for p in model.parameters() if p.requires_grad]
    saved = [p.detach().clone() for p in params]
    opt = torch.optim.AdamW(params, lr=trainer.args.learning_rate)
    times, losses, tokens = [], [], 0
    for i, batch in enumerate(data):
        batch = {k: v for k, v in batch.items()}
        autocast = torch.autocast("cpu", dtype=torch.bfloat16) if precision == "bf16" else contextlib.nullcontext()
        start = time.perf_counter()
        with autocast:
            if mode == "trl":
                loss = trainer.compute_loss(model, dict(batch))
            else:
                loss = model(input_ids=batch["input_ids"], attention_mask=batch["attention_mask"],
                             labels=batch["labels"]).loss
        loss.backward()
        opt.step()
        opt.zero_grad(set_to_none=True)
        elapsed = time.perf_counter() - start
        if i > 0:   # the first step warms up kernels and allocator
            times.append(elapsed)
            tokens += int(batch["attention_mask"].sum())
        losses.append(round(float(loss.detach()), 4))
    with torch.no_grad():   # the next setting starts from the same weights
        for p, s in zip(params, saved):
            p.copy_(s)
    return tokens / sum(times), sum(times) / len(times), losses


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default=BASE_MODEL_DIR)
    parser.add_argument("--train", default="data/split/train.jsonl")
    parser.add_argument("--steps", type=int, default=4, help="batches timed per setting (+1 warm-up)")
    parser.add_argument("--batch-size", type=int, default=8)
    parser.add_argument("--lora-dropout", nargs="+", type=float, default=[0.0])
    parser.add_argument("--target-modules", default="all-linear", help="all-linear or comma-separated names")
    parser.add_argument("--precision", nargs="+", default=["fp32", "bf16"], choices=["fp32", "bf16"])
    parser.add_argument("--threads", nargs="+", type=int, default=[torch.get_num_threads()])
    parser.add_argument("--rounds", type=int, default=2,
                        help="settings are interleaved this many times; the median is reported (a shared CPU is noisy)")
    parser.add_argument("--mode", nargs="+", default=["trl"], choices=["trl", "loop"],
                        help="trl: SFTTrainer.compute_loss (fused LM head); loop: the model's own loss")
    args = parser.parse_args()

    targets = args.target_modules if args.target_modules == "all-linear" else args.target_modules.split(",")
    config = TrainConfig(base_model=args.base, batch_size=args.batch_size, target_modules=targets,
                         precision="fp32", group_by_length=True)
    records = read_jsonl(args.train)
    trainers = {d: build_trainer(replace(config, lora_dropout=d), records, Path("/tmp/robocmd-bench-ckpt"))
                for d in args.lora_dropout}
    data = batches(trainers[args.lora_dropout[0]], args.steps + 1)
    print(f"{len(data)} batches of {args.batch_size}; padded shapes {[tuple(b['input_ids'].shape) for b in data]}")
    settings = list(itertools.product(args.lora_dropout, args.threads, args.mode, args.precision))
    runs: dict[tuple, list[float]] = {s: [] for s in settings}
    for round_ in range(args.rounds):
        for dropout, threads, mode, precision in settings:
            configure_threads(threads)
            tps, step_s, losses = run(trainers[dropout], data, precision, mode)
            runs[(dropout, threads, mode, precision)].append(tps)
            print(f"round {round_ + 1} dropout={dropout} threads={threads} mode={mode:4} precision={precision}: "
                  f"{tps:7.1f} tokens/s  {step_s:6.2f} s/step  loss per step {losses}", flush=True)
    results = {s: statistics.median(v) for s, v in runs.items()}
    print("median tokens/s:")
    for (dropout, threads, mode, precision), tps in results.items():
        print(f"  dropout={dropout} threads={threads} mode={mode:4} precision={precision}: {tps:7.1f}")
    for dropout, threads, mode in itertools.product(args.lora_dropout, args.threads, args.mode):
        if (dropout, threads, mode, "fp32") in results and (dropout, threads, mode, "bf16") in results:
            print(f"dropout={dropout} threads={threads} mode={mode}: bf16/fp32 = "
                  f"{results[(dropout, threads, mode, 'bf16')] / results[(dropout, threads, mode, 'fp32')]:.2f}x")
    if len(args.lora_dropout) > 1:
        first = args.lora_dropout[0]
        for dropout, threads, mode, precision in settings:
            if dropout != first:
                print(f"threads={threads} mode={mode} precision={precision}: dropout {first} / dropout {dropout} = "
                      f"{results[(first, threads, mode, precision)] / results[(dropout, threads, mode, precision)]:.2f}x")


if __name__ == "__main__":
    main()
