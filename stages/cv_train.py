"""DVC stage `cv_train@<i>` (cv/dvc.yaml): the LoRA adapter of cross-validation fold i.

Trained with the train params on the other folds' commands plus the non-commands' train part, as the main
pipeline's `train` stage -> models/cv/<i>/ (the adapter, and train.json with its losses; the time, memory and CPU in metrics/runs/cv_train_<i>.json, not tracked). A stage of
its own, apart from the methods' runs (cv_infer), so that a change to a method reruns the 5 folds' inference
(minutes), not their training (two hours on the 2-core CPU).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from _cv import cv_params, fold_records
from _params import ROOT, section

from robocmd.config import BASE_MODEL_DIR

from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.llm.training import TrainConfig, train


def main(fold: int) -> None:
    train_records, _ = fold_records(cv_params(), fold)
    noncommands = read_jsonl(ROOT / "data/split/noncommands_train.jsonl", required=("sentence", "frames"))
    os.chdir(ROOT)   # relative paths in the adapter: its hash is the same in every checkout folder (stages/train.py)
    out = Path(f"models/cv/{fold}")
    print(f"cv fold {fold}: training on {len(train_records)} commands + {len(noncommands)} non-commands", flush=True)
    config = TrainConfig.from_params({**section("train"), "base_model": BASE_MODEL_DIR})
    start = time.perf_counter()
    result = train(config, train_records + noncommands, out / "adapter")
    write_json(out / "train.json", result["metrics"])   # in the fold's out: only what is the same on every run
    write_json(Path(f"metrics/runs/cv_train_{fold}.json"), {**result["run"], "wall_s": round(time.perf_counter() - start, 1)})


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/cv_train.py FOLD")
    main(int(sys.argv[1]))
