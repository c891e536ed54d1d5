"""Training under `accelerate launch` with 2 processes on the CPU (gloo): the one-process run's losses, one writer.

The reduced form of the documented command (docs: `accelerate launch --multi_gpu --num_processes 2 stages/train.py
...`): a tiny random Llama, 6 steps. At the same effective batch (1 process x 4 = 2 processes x 2) the two runs see
the same examples per step (accelerate deals consecutive batches to the ranks), and with the loss scaled by the
number of processes (robocmd.llm.training) the loss of every step agrees within TOLERANCE.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from fixtures.tiny_llama import build_tiny_model_dir

from robocmd.corpus.huric import gold_command
from robocmd.llm.prompts import target_text
from robocmd.llm.training import TrainConfig, train

ROOT = Path(__file__).resolve().parent.parent
TOLERANCE = 1e-4   # per step, absolute; measured: equal to the 5 decimals logged


def record(sentence, frame, element, text):
    return {"sentence": sentence, "frames": [{"frame": frame, "elements": [{"type": element, "text": text}]}]}


RECORDS = [record("go to the kitchen", "Motion", "Goal", "to the kitchen"),
           record("take the book", "Taking", "Theme", "the book"),
           record("bring the cup", "Bringing", "Theme", "the cup"),
           record("move to the table", "Motion", "Goal", "to the table")] * 4


def test_two_processes_match_one_and_only_rank_0_writes(tmp_path):
    tiny = build_tiny_model_dir(tmp_path / "model", [r["sentence"] for r in RECORDS]
                                + [target_text(gold_command(r)) for r in RECORDS])
    base = dict(base_model=str(tiny), max_steps=6, learning_rate=1e-2, lora_r=4, lora_alpha=8, precision="fp32",
                threads=1, warmup=0, epochs=3)
    one = train(TrainConfig(**base, batch_size=4), RECORDS, tmp_path / "one")

    job = {"config": {**base, "batch_size": 2}, "records": RECORDS, "out": str(tmp_path / "two" / "adapter"),
           "history": str(tmp_path / "two" / "history.json")}
    (tmp_path / "two").mkdir()
    (tmp_path / "job.json").write_text(json.dumps(job))
    # --multi_gpu is accelerate's multi-process launcher; without a GPU the processes train on the CPU with gloo
    done = subprocess.run([sys.executable, "-m", "accelerate.commands.launch", "--multi_gpu", "--num_processes", "2",
                           "--num_machines", "1", "--mixed_precision", "no", "--dynamo_backend", "no",
                           "--main_process_port", "0", str(ROOT / "tests/fixtures/train_launch.py"),
                           str(tmp_path / "job.json")], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    two = json.loads(Path(job["history"]).read_text())

    assert two["metrics"]["processes"] == 2 and one["metrics"]["processes"] == 1
    losses_one = [row["loss"] for row in one["history"]]
    losses_two = [row["loss"] for row in two["history"]]
    assert len(losses_one) == len(losses_two) == 6
    assert max(abs(a - b) for a, b in zip(losses_one, losses_two)) <= TOLERANCE, (losses_one, losses_two)
    # one adapter, written once; no checkpoints left by the other rank
    assert sorted(p.name for p in (tmp_path / "two").iterdir()) == ["adapter", "history.json"]
    assert (tmp_path / "two" / "adapter" / "adapter_model.safetensors").is_file()
