"""DVC stage `train`: LoRA SFT of models/base on the training split plus the non-commands' train part.

    python stages/train.py models/adapters/smollm2-lora     # dvc.yaml passes the adapter directory

The dev and test splits are never read here. The loss curve is logged with DVCLive (dvclive/), which
`dvc plots show` and `dvc exp show` read; what the run computed (losses, steps, precision) goes to
metrics/details/train.json, tracked in git, and where and how fast it ran (time, tokens/s, memory, threads, the
CPU) to metrics/runs/train.json, which neither git nor DVC tracks: it differs on every run, and a hash of it in
dvc.lock would change the lock on every machine.
Under `accelerate launch` (several processes) only rank 0 writes.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from _params import ROOT, section

from robocmd.config import BASE_MODEL_DIR

from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.llm.training import TrainConfig, is_main_process, train

TRAIN_FILES = ("data/split/train.jsonl", "data/split/noncommands_train.jsonl")


TIMING_LOGS = ("runtime", "per_second")   # the Trainer's timing logs: a machine's, not the run's, so kept out of git


def dvclive_callbacks() -> list:
    from transformers.integrations import DVCLiveCallback

    from dvclive import Live

    class LossCallback(DVCLiveCallback):
        def on_log(self, args, state, control, model=None, logs=None, **kwargs):
            logs = {k: v for k, v in (logs or {}).items() if not any(part in k for part in TIMING_LOGS)}
            super().on_log(args, state, control, model=model, logs=logs, **kwargs)

    if not is_main_process():
        return []
    try:  # dvcyaml=None: dvc.yaml declares these plots itself; DVCLive must not edit it
        return [LossCallback(live=Live(dir=str(ROOT / "dvclive"), dvcyaml=None, save_dvc_exp=False))]
    except Exception as err:  # e.g. a git repository without a commit yet: train anyway, without the curve
        print(f"train: DVCLive cannot log here ({type(err).__name__}: {err}); the loss curve is not written. "
              "Commit once (git commit) to have it.", flush=True)
        return []


def main(out: str) -> None:
    # Paths relative to the checkout: the adapter records its base model's path (train_config.json, PEFT's
    # adapter_config.json), and an absolute one would give every checkout folder another adapter hash in dvc.lock.
    os.chdir(ROOT)
    config = TrainConfig.from_params({**section("train"), "base_model": BASE_MODEL_DIR})
    records = [r for name in TRAIN_FILES for r in read_jsonl(name, required=("sentence", "frames"))]
    print(f"train: {len(records)} examples ({', '.join(TRAIN_FILES)}), {config}", flush=True)
    result = train(config, records, Path(out), callbacks=dvclive_callbacks())
    if is_main_process():
        write_json(ROOT / "metrics/details/train.json", result["metrics"])
        write_json(ROOT / "metrics/runs/train.json", result["run"])
        print(f"train: adapter -> {out}; {result['metrics']}; {result['run']}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/train.py ADAPTER_DIR")
    main(sys.argv[1])
