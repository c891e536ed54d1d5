"""DVC stage `cv_fold@<i>` (cv/dvc.yaml): one fold of k-fold cross-validation over all HuRIC commands.

The folds partition the corpus (robocmd.splitting.k_folds, seed cv.seed, k = len(cv.folds)). For fold i,
everything a method learns comes from the other folds: the grammar NLU's lexicon, and one LoRA adapter
trained with the train params (plus the non-commands' train part, as in the main pipeline). Every method in
cv.methods then parses fold i's commands -> data/cv/<i>/predictions/<method>.jsonl and data/cv/<i>/scores/;
each method in cv.map_methods parses them a second time with each command's semantic map, as "<method>_map".
Wall seconds per method -> data/cv/<i>/times.json (the adapter's training: train.json).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

from _params import BASE_MODEL, ROOT, load_params, section

from robocmd.jsonl import read_jsonl, write_json, write_jsonl
from robocmd.lexicon import build_lexicon, save_lexicon
from robocmd.wrappers import strip_record
from robocmd.metrics import score_predictions
from robocmd.evaluation import prediction_row
from robocmd.parser import CommandParser
from robocmd.splitting import k_folds, shuffled_ids
from robocmd.training import TrainConfig, train

NEEDS_ADAPTER = {"finetuned", "hybrid", "constrained", "guided"}


@dataclass
class CVParams:
    folds: list[int]
    seed: int
    methods: list[str] = field(default_factory=list)
    max_commands: int | None = None
    map_methods: list[str] = field(default_factory=list)  # also run with each command's map, as "<method>_map"

    def reported(self) -> list[str]:
        """The names whose scores each fold writes: every method, then the with-map runs."""
        return [*self.methods, *(f"{m}_map" for m in self.map_methods if m in self.methods)]


def fold_records(params: CVParams, fold: int) -> tuple[list[dict], list[dict]]:
    records = read_jsonl(ROOT / "data/huric.jsonl", required=("id", "sentence", "tokens", "frames", "command"))
    if params.max_commands:
        keep = set(shuffled_ids(records, params.seed + 1)[: params.max_commands])
        records = [r for r in records if r["id"] in keep]
    if fold not in params.folds:
        raise SystemExit(f"cv: fold {fold} is not one of cv.folds {params.folds}")
    return k_folds(records, len(params.folds), params.seed)[params.folds.index(fold)]


def main(fold: int) -> None:
    params = load_params("cv", CVParams)
    train_records, test_records = fold_records(params, fold)
    out = ROOT / f"data/cv/{fold}"
    print(f"cv fold {fold}: {len(train_records)} train / {len(test_records)} test", flush=True)
    save_lexicon(build_lexicon([strip_record(r) for r in train_records]), out / "lexicon.json")  # as stages/lexicon.py
    models = {"grammar_nlu": {"lexicon": str(out / "lexicon.json")}, "zero_shot": {}}
    if NEEDS_ADAPTER & set(params.methods):
        noncommands = read_jsonl(ROOT / "data/split/noncommands_train.jsonl", required=("sentence", "frames"))
        config = TrainConfig.from_params({**section("train"), "base_model": str(BASE_MODEL)})
        start = time.perf_counter()
        result = train(config, train_records + noncommands, out / "adapter")
        write_json(out / "train.json", {**result["metrics"], "wall_s": round(time.perf_counter() - start, 1)})
        models.update({m: {"adapter": str(out / "adapter")} for m in NEEDS_ADAPTER})
        models["guided"] = {"lexicon": str(out / "lexicon.json"), "adapter": str(out / "adapter")}
    times = {}  # the adapter's training time is in train.json
    sentences = [r["sentence"] for r in test_records]
    for method in params.methods:
        parser = CommandParser(method, strict=True, **{**section(f"infer.{method}"), **models[method]})
        runs = [(method, None)] + ([(f"{method}_map", [r.get("map") for r in test_records])]
                                   if method in params.map_methods else [])
        for name, maps in runs:
            start = time.perf_counter()
            rows = [prediction_row(r, res) for r, res in zip(test_records, parser.predict_many(sentences, maps))]
            times[name] = round(time.perf_counter() - start, 1)
            write_jsonl(out / f"predictions/{name}.jsonl", rows)
            write_jsonl(out / f"scores/{name}.jsonl", score_predictions(rows, test_records, source=f"cv fold {fold}"))
            print(f"cv fold {fold}: {name} in {times[name]:.1f} s", flush=True)
    write_json(out / "times.json", times)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/cv_fold.py FOLD")
    main(int(sys.argv[1]))
