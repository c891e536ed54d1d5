"""The cross-validation's folds (cv/dvc.yaml): params.yaml's cv section and the commands of each fold.

The folds partition the corpus (robocmd.corpus.splitting.k_folds, seed cv.seed, k = len(cv.folds)). Shared by
cv_train, cv_infer and cv_report; it imports no method, so that the adapters' training depends on training alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from _params import ROOT, load_params

from robocmd.corpus.jsonl import read_jsonl
from robocmd.corpus.splitting import k_folds, shuffled_ids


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


def cv_params() -> CVParams:
    return load_params("cv", CVParams)


def fold_records(params: CVParams, fold: int) -> tuple[list[dict], list[dict]]:
    """(the other folds' commands, fold ``fold``'s commands)."""
    records = read_jsonl(ROOT / "data/huric.jsonl", required=("id", "sentence", "tokens", "frames", "command"))
    if params.max_commands:
        keep = set(shuffled_ids(records, params.seed + 1)[: params.max_commands])
        records = [r for r in records if r["id"] in keep]
    if fold not in params.folds:
        raise SystemExit(f"cv: fold {fold} is not one of cv.folds {params.folds}")
    return k_folds(records, len(params.folds), params.seed)[params.folds.index(fold)]
