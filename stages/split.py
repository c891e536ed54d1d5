"""DVC stage `split`: data/huric.jsonl -> data/split/{train,test}.jsonl (seeded, 90/10)."""

from __future__ import annotations

import shutil
from dataclasses import dataclass

from _params import ROOT, load_params

from robocmd.jsonl import read_jsonl, write_jsonl
from robocmd.splitting import k_folds, shuffled_ids, train_test_split


@dataclass
class SplitParams:
    test_size: float
    folds: int
    seed: int
    max_commands: int | None = None


def main() -> None:
    params = load_params("split", SplitParams)
    records = read_jsonl(ROOT / "data/huric.jsonl", required=("id", "sentence", "frames", "command"))
    if not records:
        raise SystemExit(f"{ROOT / 'data/huric.jsonl'}: no commands; rerun `dvc repro convert` on a non-empty corpus")
    if params.max_commands:  # a reduced pipeline (CI): a seeded sample of the corpus
        keep = set(shuffled_ids(records, params.seed + 1)[: params.max_commands])
        records = [r for r in records if r["id"] in keep]
    out = ROOT / "data/split"
    train, test = train_test_split(records, params.test_size, params.seed)
    write_jsonl(out / "train.jsonl", train)
    write_jsonl(out / "test.jsonl", test)
    shutil.rmtree(out / "folds", ignore_errors=True)
    if params.folds:
        for i, (fold_train, fold_test) in enumerate(k_folds(records, params.folds, params.seed)):
            write_jsonl(out / f"folds/{i}/train.jsonl", fold_train)
            write_jsonl(out / f"folds/{i}/test.jsonl", fold_test)
    print(f"split: {len(train)} train / {len(test)} test" + (f", {params.folds} folds" if params.folds else ""))


if __name__ == "__main__":
    main()
