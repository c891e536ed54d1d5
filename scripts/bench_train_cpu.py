"""CPU training speed: the same batches in fp32 and in bf16 autocast, TRL step vs a plain loop.

Builds the real SFTTrainer (robocmd.training.build_trainer) on the first commands of the
training split, takes its first ``--steps`` batches once, and times forward + backward +
optimizer step on exactly those batches for each setting. The loss of each step is printed
too, so a precision that harms the loss shows. Timings on a shared machine are noisy:
compare the ratios, and rerun.

    PYTHONPATH=. python scripts/bench_train_cpu.py --steps 4 --threads 2 --precision fp32 bf16
    PYTHONPATH=. python scripts/bench_train_cpu.py --mode trl loop --threads 1 2
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import statistics
import time
from pathlib import Path

import torch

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
    parser.add_argument("--base", default="models/base")
    parser.add_argument("--train", default="data/split/train.jsonl")
    parser.add_argument("--steps", type=int, default=4, help="batches timed per setting (+1 warm-up)")
    parser.add_argument("--batch-size", type=int, default=8)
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
    trainer = build_trainer(config, records, Path("/tmp/robocmd-bench-ckpt"))
    data = batches(trainer, args.steps + 1)
    print(f"{len(data)} batches of {args.batch_size}; padded shapes {[tuple(b['input_ids'].shape) for b in data]}")
    settings = list(itertools.product(args.threads, args.mode, args.precision))
    runs: dict[tuple, list[float]] = {s: [] for s in settings}
    for round_ in range(args.rounds):
        for threads, mode, precision in settings:
            configure_threads(threads)
            tps, step_s, losses = run(trainer, data, precision, mode)
            runs[(threads, mode, precision)].append(tps)
            print(f"round {round_ + 1} threads={threads} mode={mode:4} precision={precision}: {tps:7.1f} tokens/s  "
                  f"{step_s:6.2f} s/step  loss per step {losses}", flush=True)
    results = {s: statistics.median(v) for s, v in runs.items()}
    print("median tokens/s:")
    for (threads, mode, precision), tps in results.items():
        print(f"  threads={threads} mode={mode:4} precision={precision}: {tps:7.1f}")
    for threads, mode in itertools.product(args.threads, args.mode):
        if (threads, mode, "fp32") in results and (threads, mode, "bf16") in results:
            print(f"threads={threads} mode={mode}: bf16/fp32 = "
                  f"{results[(threads, mode, 'bf16')] / results[(threads, mode, 'fp32')]:.2f}x")


if __name__ == "__main__":
    main()
