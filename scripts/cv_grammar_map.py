"""grammar_nlu's k-fold cross-validation over all HuRIC commands, with and without each command's semantic map.

    PYTHONPATH=. python scripts/cv_grammar_map.py            # prints both; --write adds grammar_nlu_map to metrics/cv.json

The folds, lexicons and settings are those of the cv pipeline (cv/dvc.yaml, stages/cv_fold.py: cv.folds, cv.seed,
the lexicon counted on the other folds with the wrapper words stripped, infer.grammar_nlu's settings); the
figures as stages/cv_report.py computes them (mean over folds, 95 % bootstrap interval over the pooled commands).
Not a cv stage: a new cv method would put every fold's adapter training out of date. ``--write`` adds the
with-map figures to metrics/cv.json as methods.grammar_nlu_map and leaves the file's other entries as they are,
so `dvc status cv/dvc.yaml` then shows metrics/cv.json (cv_report's output) as modified; a rerun of cv_report
drops the key, and this script puts it back.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "stages"))

from _params import load_params, section  # noqa: E402  (after the stages folder is on sys.path)
from cv_fold import CVParams, fold_records  # noqa: E402
from cv_report import FIGURES  # noqa: E402

from robocmd.evaluation import prediction_row  # noqa: E402
from robocmd.jsonl import write_json  # noqa: E402
from robocmd.lexicon import build_lexicon, save_lexicon  # noqa: E402
from robocmd.metrics import score_predictions  # noqa: E402
from robocmd.parser import CommandParser  # noqa: E402
from robocmd.stats import bootstrap_interval  # noqa: E402
from robocmd.wrappers import strip_record  # noqa: E402


def fold_scores(params: CVParams, fold: int, folder: Path) -> dict[str, list[dict]]:
    """Per-command scores of fold ``fold``: {"grammar_nlu": [...], "grammar_nlu_map": [...]}."""
    train_records, test_records = fold_records(params, fold)
    lexicon = folder / f"lexicon_{fold}.json"
    save_lexicon(build_lexicon([strip_record(r) for r in train_records]), lexicon)  # as stages/cv_fold.py
    parser = CommandParser("grammar_nlu", strict=True, **{**section("infer.grammar_nlu"), "lexicon": str(lexicon)})
    sentences = [r["sentence"] for r in test_records]
    out = {}
    for name, maps in (("grammar_nlu", None), ("grammar_nlu_map", [r.get("map") for r in test_records])):
        rows = [prediction_row(r, res) for r, res in zip(test_records, parser.predict_many(sentences, maps))]
        out[name] = score_predictions(rows, test_records, source=f"cv fold {fold}")
    return out


def figures(per_fold: list[list[dict]], resamples: int, seed: int) -> dict:
    """stages/cv_report.py's entry of one method."""
    pooled = [s for fold in per_fold for s in fold]
    entry = {"n": len(pooled)}
    for name, value in FIGURES.items():
        folds = [sum(map(value, fold)) / len(fold) for fold in per_fold]
        low, high = bootstrap_interval([value(s) for s in pooled], resamples=resamples, seed=seed)
        entry[name] = {"mean": round(sum(folds) / len(folds), 4), "low": round(low, 4), "high": round(high, 4),
                       "folds": [round(v, 4) for v in folds]}
    return entry


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="add methods.grammar_nlu_map to metrics/cv.json")
    args = ap.parse_args()
    params, ev = load_params("cv", CVParams), section("evaluate")
    with tempfile.TemporaryDirectory() as folder:
        scores = [fold_scores(params, fold, Path(folder)) for fold in params.folds]
    report = {}
    for method in ("grammar_nlu", "grammar_nlu_map"):
        report[method] = figures([s[method] for s in scores], ev["resamples"], ev["seed"])
        em = report[method]["exact_match"]
        print(f"cv {method}: EM {em['mean']:.4f} [{em['low']:.4f}, {em['high']:.4f}] folds {em['folds']}")
    if args.write:
        path = ROOT / "metrics/cv.json"
        cv = json.loads(path.read_text(encoding="utf-8"))
        if cv["methods"].get("grammar_nlu", {}).get("exact_match") != report["grammar_nlu"]["exact_match"]:
            print("note: metrics/cv.json's grammar_nlu differs from this run's without the map; it is left as it is")
        cv["methods"]["grammar_nlu_map"] = report["grammar_nlu_map"]
        write_json(path, cv)  # as stages/cv_report.py writes it
        print(f"wrote methods.grammar_nlu_map to {path}")


if __name__ == "__main__":
    main()
