"""DVC stage `cv_report` (cv/dvc.yaml): data/cv/<i>/scores/ -> metrics/cv.json.

Per method and figure (exact match, JSON similarity, failed rate): the mean over folds, the per-fold values,
and a 95 % bootstrap interval over the pooled per-command scores of all folds (every command scored once).
"""

from __future__ import annotations

from _params import ROOT, section
from _cv import cv_params

from robocmd.jsonl import read_jsonl, write_json
from robocmd.stats import bootstrap_interval

FIGURES = {"exact_match": lambda s: float(s["exact"]), "json_similarity": lambda s: s["similarity"],
           "failed_rate": lambda s: float(not s["success"])}


def main() -> None:
    cv = cv_params()
    ev = section("evaluate")
    report = {"folds": len(cv.folds), "methods": {}}
    for method in cv.reported():
        per_fold = [read_jsonl(ROOT / f"data/cv/{i}/scores/{method}.jsonl") for i in cv.folds]
        pooled = [s for fold in per_fold for s in fold]
        figures = {}
        for name, value in FIGURES.items():
            folds = [sum(map(value, fold)) / len(fold) for fold in per_fold]
            low, high = bootstrap_interval([value(s) for s in pooled], resamples=ev["resamples"], seed=ev["seed"])
            figures[name] = {"mean": round(sum(folds) / len(folds), 4), "low": round(low, 4), "high": round(high, 4),
                             "folds": [round(v, 4) for v in folds]}
        report["methods"][method] = {"n": len(pooled), **figures}
        em = figures["exact_match"]
        print(f"cv {method}: EM {em['mean']:.3f} [{em['low']:.3f}, {em['high']:.3f}] folds {em['folds']}")
    write_json(ROOT / "metrics/cv.json", report)


if __name__ == "__main__":
    main()
