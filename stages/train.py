"""DVC stage train: LoRA SFT of the base model on the training split -> models/adapters/<name>/.

    PYTHONPATH=. python stages/train.py --train data/split/train.jsonl --base models/base \
        --out models/adapters/smollm2-lora --metrics metrics/train.json --plot plots/train_loss.tsv
    PYTHONPATH=. python stages/train.py ... --params params/llama3-8b.yaml   # a params profile
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from robocmd.jsonl import atomic_write, read_jsonl, write_json  # noqa: E402
from robocmd.training import TrainConfig, train  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--train", type=Path, required=True, help="training split (JSON Lines)")
    parser.add_argument("--base", type=Path, required=True, help="materialized base model directory")
    parser.add_argument("--out", type=Path, required=True, help="adapter directory to write")
    parser.add_argument("--metrics", type=Path, required=True, help="metrics JSON to write")
    parser.add_argument("--plot", type=Path, required=True, help="loss-per-step TSV to write")
    args = parser.parse_args()
    with open(args.params, encoding="utf-8") as handle:
        params = yaml.safe_load(handle)
    section = dict(params["train"])
    section.pop("name", None)              # names the adapter directory, which dvc.yaml passes as --out
    section.setdefault("seed", params.get("base", {}).get("seed", 42))
    config = TrainConfig.from_params({**section, "base_model": str(args.base)})
    records = read_jsonl(args.train, required=("sentence", "frames"))
    print(f"train: {len(records)} commands, {config}", flush=True)
    result = train(config, records, args.out)
    write_json(args.metrics, result["metrics"])
    with atomic_write(args.plot) as handle:
        handle.write("step\tepoch\tloss\tlearning_rate\n")
        for row in result["history"]:
            handle.write(f"{row['step']}\t{row['epoch']}\t{row['loss']}\t{row['learning_rate']:.3g}\n")
    print(f"train: adapter -> {args.out}; {result['metrics']}")


if __name__ == "__main__":
    main()
