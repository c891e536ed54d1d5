"""DVC stage `cv_report` (cv/dvc.yaml): the folds' predictions and scores -> metrics/cv.json, the ranking.

For every method (and each with-map run) over the pooled out-of-fold commands (every command once):
- exact match, JSON similarity, failed rate: the mean over folds, the per-fold values, and a 95 % bootstrap
  interval over the pooled per-command scores;
- calibration: the ECE of the confidences as the method ran (params.yaml's powers, fitted on the main dev
  split), and the *cross-fitted* ECE: each fold's power fitted on the other folds only
  (robocmd.evaluation.thresholds.cross_fitted_powers), so that every confidence is out of sample; both with a bootstrap
  interval. A failed output, which has no confidence, counts as confidence 0;
- "comparisons": every pair, paired on the pooled commands (robocmd.evaluation.compare.compare_scores: EM difference,
  its interval, McNemar p, wins), and "ranking": the methods by mean CV exact match.
Also data/cv_pooled/<method>.jsonl (the pooled predictions, for `robocmd compare A B --reference
data/huric.jsonl`), plots/cv_reliability.{csv,png} (the cross-fitted confidences), and metrics/cv_errors.json: each
method's error taxonomy on the commands outside the test split (the 590 where designs are chosen), with the
annotation-inconsistency ceiling over them (robocmd.evaluation.taxonomy, robocmd.evaluation.inconsistency).
"""

from __future__ import annotations

from itertools import combinations

from _cv import cv_params
from _params import ROOT, section
from _trust import trust_report

from robocmd.corpus.jsonl import read_jsonl, write_json, write_jsonl
from robocmd.evaluation.compare import compare_scores
from robocmd.evaluation.metrics import grounded_em, grounding_accuracy
from robocmd.evaluation.plots import write_reliability
from robocmd.evaluation.scoring import grounded_reference
from robocmd.evaluation.stats import bootstrap_interval, expected_calibration_error
from robocmd.evaluation.taxonomy import error_report
from robocmd.evaluation.thresholds import cross_fitted_powers, raw_confidence
from robocmd.language.confidence import calibrated

FIGURES = {"exact_match": lambda s: float(s["exact"]), "json_similarity": lambda s: s["similarity"],
           "failed_rate": lambda s: float(not s["success"])}


def _interval(values: list, statistic, ev: dict) -> tuple[float, float]:
    return bootstrap_interval(values, statistic, resamples=ev["resamples"], seed=ev["seed"])


def figures(per_fold: list[list[dict]], ev: dict) -> dict:
    """Mean over folds, per-fold values and the pooled interval of each figure of one method."""
    pooled = [s for fold in per_fold for s in fold]
    out = {"n": len(pooled)}
    for name, value in FIGURES.items():
        folds = [sum(map(value, fold)) / len(fold) for fold in per_fold]
        low, high = _interval([value(s) for s in pooled], lambda v: sum(v) / len(v), ev)
        out[name] = {"mean": round(sum(folds) / len(folds), 4), "low": round(low, 4), "high": round(high, 4),
                     "folds": [round(v, 4) for v in folds]}
    return out


def ece_entry(pairs: list[tuple[float, bool]], ev: dict) -> dict:
    """The ECE of (confidence, exact) pairs and its bootstrap interval over the commands."""
    bins = ev["calibration_bins"]

    def ece(sample):
        return expected_calibration_error([c for c, _ in sample], [y for _, y in sample], bins)

    low, high = _interval(pairs, ece, ev)
    return {"value": round(ece(pairs), 4), "low": round(low, 4), "high": round(high, 4)}


def flat(folds: list[list]) -> list:
    return [x for fold in folds for x in fold]


def calibration(predictions: list[list[dict]], scores: list[list[dict]], ev: dict) -> tuple[dict, list[list[dict]]]:
    """({"ece": as run, "ece_cross_fitted", "powers": per fold}, the score rows with cross-fitted confidences)."""
    as_run = [[p.get("confidence") or 0.0 for p in fold] for fold in predictions]
    raw = [[raw_confidence(p) or 0.0 for p in fold] for fold in predictions]
    exact = [[bool(s["exact"]) for s in fold] for fold in scores]
    powers = cross_fitted_powers(raw, exact)
    fitted = [[calibrated(c, t) for c in fold] for fold, t in zip(raw, powers)]
    rows = [[{**s, "confidence": c} for s, c in zip(fold, conf)] for fold, conf in zip(scores, fitted)]
    return {"ece": ece_entry(list(zip(flat(as_run), flat(exact))), ev),
            "ece_cross_fitted": ece_entry(list(zip(flat(fitted), flat(exact))), ev),
            "powers": powers}, rows


def comparison(name_a: str, name_b: str, scores_a: list[dict], scores_b: list[dict], ev: dict) -> dict:
    """One pair's row of the ranking table (README, docs/figures.md) (B - A on the pooled commands)."""
    c = compare_scores(scores_a, scores_b, resamples=ev["resamples"], seed=ev["seed"], sources=(name_a, name_b))
    em = c["exact_match"]
    return {"a": name_a, "b": name_b, "n": c["n"], "em_a": round(em["a"], 4), "em_b": round(em["b"], 4),
            "diff": round(em["diff"], 4), "low": round(em["low"], 4), "high": round(em["high"], 4),
            "mcnemar_p": round(c["mcnemar_p"], 4), "wins_a": c["exact_wins"]["a"], "wins_b": c["exact_wins"]["b"],
            "conclusion": em["conclusion"]}


def grounding(rows: list[dict], records: dict[str, dict]) -> dict:
    """Pooled grounded exact match (frames exact and every gold atom named) and grounding accuracy of a map method."""
    predicted = [r.get("command") for r in rows]
    gold = [grounded_reference(records[r["id"]]) for r in rows]
    return {"grounded_em": round(grounded_em(predicted, gold), 4),
            "grounding_accuracy": round(grounding_accuracy(predicted, gold), 4)}


def errors(pooled: dict[str, list[dict]]) -> dict:
    """The error taxonomy (robocmd.evaluation.taxonomy) of each method's out-of-fold answers on the commands outside
    the test split, where designs are chosen, and the annotation-inconsistency ceiling over them."""
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    kept = [r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "tokens", "frames", "command"))
            if r["id"] not in test]
    # a reduced run's sample may fall in the test split whole: error_report leaves such a method out
    return error_report(kept, {name: {p["id"]: p.get("command") for p in rows} for name, rows in pooled.items()})


def main() -> None:
    cv = cv_params()
    ev = section("evaluate")
    report = {"folds": len(cv.folds), "methods": {}}
    pooled_scores, fitted_scores, pooled = {}, {}, {}
    for name in cv.reported():
        predictions = [read_jsonl(ROOT / f"data/cv/{i}/predictions/{name}.jsonl") for i in cv.folds]
        scores = [read_jsonl(ROOT / f"data/cv/{i}/scores/{name}.jsonl") for i in cv.folds]
        calibrated, fitted_scores[name] = calibration(predictions, scores, ev)
        report["methods"][name] = {**figures(scores, ev), **calibrated}
        pooled_scores[name] = [s for fold in scores for s in fold]
        pooled[name] = [p for fold in predictions for p in fold]
        write_jsonl(ROOT / f"data/cv_pooled/{name}.jsonl", pooled[name])
        em, ece = report["methods"][name]["exact_match"], report["methods"][name]["ece_cross_fitted"]
        print(f"cv {name}: EM {em['mean']:.3f} [{em['low']:.3f}, {em['high']:.3f}] folds {em['folds']}; "
              f"cross-fitted ECE {ece['value']:.3f} [{ece['low']:.3f}, {ece['high']:.3f}]", flush=True)
    records = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))}
    for name in cv.reported():
        if name.endswith("_map"):  # the figure a robot lives by: frames exact and every gold atom named
            report["methods"][name].update(grounding(pooled[name], records))
    trust = section("trust")
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    report["trust"] = {}
    for name in [m for m in trust.get("methods", []) if m in pooled]:
        folds = [read_jsonl(ROOT / f"data/cv/{i}/predictions/{name}.jsonl") for i in cv.folds]
        report["trust"][name] = trust_report(folds, records, test, trust["epsilon"])
        t = report["trust"][name]
        print(f"cv {name} act or ask (epsilon {trust['epsilon']}): acts on {t['acted_rate']:.3f}, right "
              f"{t['acted_right']}, help rate {t['help_rate']:.3f}, success {t['success']:.3f}, shipped threshold "
              f"{t['shipped_threshold']}", flush=True)
    report["ranking"] = sorted(report["methods"], key=lambda m: -report["methods"][m]["exact_match"]["mean"])
    report["comparisons"] = [comparison(a, b, pooled_scores[a], pooled_scores[b], ev)
                             for a, b in combinations(report["ranking"], 2)]
    write_json(ROOT / "metrics/cv.json", report)
    write_json(ROOT / "metrics/cv_errors.json", errors(pooled))
    write_reliability({m: [s for fold in rows for s in fold] for m, rows in fitted_scores.items()},
                      ROOT / "plots/cv_reliability.csv", ev["calibration_bins"])


if __name__ == "__main__":
    main()
