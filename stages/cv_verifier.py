"""DVC stage `cv_verifier` (cv/dvc.yaml): act or ask on the CV with a verifier trained out of fold; the shipped one.

For guided with the map (trust.methods' first), over the 656 out-of-fold answers (stages/_verifier.py: the rows, the
nesting, the forms):
- each form ("confidence": act when the calibrated confidence reaches the threshold; "verifier": when the
  verifier's score does) cross-fitted at trust.epsilon: fold f's threshold is calibrated by conformal risk control
  on the other folds' train and dev commands, scored without fold f; pooled figures (acted, right among acted,
  grounded-right among acted, help rate, right reading acted on or offered), and per fold the error among acted
  against the bound epsilon + the fold's binomial slack;
- the same at every epsilon of EPSILONS, and the risk-coverage curve of each score (pooled out-of-fold scores);
- the ranking: the form that helps least while its error among acted stays within the bound, then the more
  successful; the confident errors left (acted on and wrong) by kind (robocmd.evaluation.taxonomy);
- the shipped verifier, fitted on all 590 train and dev commands, with the threshold those commands' out-of-fold
  scores give: models/verifier.json (git-tracked, read by CommandParser.from_params through trust.policy).
Outputs: metrics/cv_verifier.json, models/verifier.json, plots/cv_verifier_risk.{csv,png},
plots/cv_verifier_epsilon.png.
"""

from __future__ import annotations

import csv

import numpy as np
from _cv import cv_params
from _params import ROOT, section
from _trust import frames_exact
from _verifier import Rows, asked_of, curve, nested_scores, outcomes, slack

from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.evaluation.metrics import grounded_exact_match
from robocmd.evaluation.plots import _pyplot, _save
from robocmd.evaluation.scoring import grounded_reference
from robocmd.evaluation.taxonomy import categorize
from robocmd.files import atomic_write
from robocmd.policy import risk_threshold, summary
from robocmd.verifier import Vocabulary, features

EPSILONS = (0.02, 0.03, 0.05, 0.075, 0.1)
FORMS = ("confidence", "verifier")
NEVER = 1.01  # the threshold where none qualifies: the robot asks before every action


def load(method: str):
    """(per fold: predictions, Rows, Asked list), the records, the test ids."""
    cv = cv_params()
    records = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))}
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    offer_min = float(section("trust.policy.guided").get("offer_min", 0.0))  # the shipped lower bar
    predictions, xs, ys, learn, confidence, asked = [], [], [], [], [], []
    for i in cv.folds:
        rows = read_jsonl(ROOT / f"data/cv/{i}/predictions/{method}.jsonl")
        vocabulary = Vocabulary.of(ROOT / f"data/cv/{i}/lexicon.json")  # the fold's own: it never saw fold i
        results = [{**r, "command": r.get("command") or {"frames": []}} for r in rows]
        golds = [records[r["id"]]["command"] for r in rows]
        grounded = [grounded_reference(records[r["id"]]) for r in rows]
        xs.append(np.asarray([features(r, vocabulary) for r in results], dtype=float))
        ys.append(np.asarray([frames_exact(r["command"], g) for r, g in zip(results, golds)], dtype=int))
        learn.append(np.asarray([r["id"] not in test and bool(r["command"]["frames"]) for r in results]))
        confidence.append(np.asarray([float(r.get("confidence") or 0.0) for r in results]))
        asked.append([asked_of(r, g, frames_exact, (lambda c, gr=gr: grounded_exact_match(c, gr))
                               if gr.get("groundings") else None, offer_min)
                      for r, g, gr in zip(results, golds, grounded)])
        predictions.append(rows)
    return predictions, Rows(xs, ys, learn, confidence), asked, records, test


def design(predictions: list[dict], test: set[str]) -> np.ndarray:
    return np.asarray([r["id"] not in test for r in predictions])


def cross_fitted(form: str, predictions, rows: Rows, asked, outer, inner, test, epsilon: float) -> dict:
    """One form's pooled and per-fold figures at ``epsilon`` (module docstring)."""
    k = len(predictions)
    pooled, folds = [], []
    for f in range(k):
        cal_asked, cal_scores = [], []
        for g in range(k):
            if g == f:
                continue
            keep = design(predictions[g], test)
            scores = rows.confidence[g] if form == "confidence" else inner[f][g]
            cal_asked += [a for a, kept in zip(asked[g], keep) if kept]
            cal_scores += [s for s, kept in zip(scores, keep) if kept]
        t = risk_threshold(curve(cal_asked, cal_scores), epsilon)
        t = NEVER if t is None else t
        mine = outcomes(asked[f], rows.confidence[f] if form == "confidence" else outer[f], t)
        pooled += mine
        s = summary(mine)
        wrong = 1 - s["acted_right"] if s["acted_right"] is not None else 0.0
        bound = epsilon + slack(epsilon, s["acted"])
        folds.append({"threshold": t, "calibration": len(cal_asked), "commands": s["commands"], "acted": s["acted"],
                      "acted_error": round(wrong, 4), "bound": round(bound, 4), "holds": wrong <= bound,
                      "help_rate": s["help_rate"], "success": s["success"]})
    report = summary(pooled)
    grounded = [o["grounded_right"] for o in pooled if o["acted"] and o.get("grounded_right") is not None]
    report["acted_right_grounded"] = round(sum(grounded) / len(grounded), 4) if grounded else None
    report["folds"] = folds
    report["holds"] = sum(f["holds"] for f in folds)
    return report


def ranking_quality(rows: Rows, scores) -> dict:
    """Per score: the area under the ROC curve of right against wrong answers on the train and dev commands with
    frames (out of fold), and the least error among acted at 0.8 of the commands acted on or more."""
    from sklearn.metrics import roc_auc_score

    learn = np.concatenate(rows.learn)
    y = np.concatenate(rows.y)[learn]
    out = {}
    for name, per_fold in scores.items():
        s = np.concatenate(per_fold)[learn]
        out[name] = {"auc": round(float(roc_auc_score(y, s)), 4) if len(set(y.tolist())) == 2 else None}
    return out


def risk_coverage(asked, scores) -> list[dict]:
    """Error among acted against the share acted, pooled out-of-fold scores, as the threshold moves."""
    flat_asked = [a for fold in asked for a in fold]
    flat_scores = [float(s) for fold in scores for s in fold]
    out = []
    for t, acted, wrong, _ in curve(flat_asked, flat_scores)[::2]:
        out.append({"threshold": t, "acted": round(acted / len(flat_asked), 4),
                    "error": round(wrong / acted, 4) if acted else 0.0})
    return out


def confident_errors(predictions, asked, scores, thresholds, records) -> dict:
    """The commands acted on and wrong under the shipped form's cross-fitted thresholds, by kind."""
    kinds: dict[str, list[str]] = {}
    for fold, fold_asked, fold_scores, t in zip(predictions, asked, scores, thresholds):
        for row, a, s, o in zip(fold, fold_asked, fold_scores, outcomes(fold_asked, fold_scores, t)):
            if o["acted"] and not o["right"]:
                kind = categorize(row.get("command"), records[row["id"]]["command"]) or "other"
                kinds.setdefault(kind, []).append(row["id"])
    return {k: {"errors": len(v), "ids": v} for k, v in sorted(kinds.items(), key=lambda kv: -len(kv[1]))}


def write_plots(curves: dict[str, list[dict]], by_epsilon: dict[str, list[dict]], n: int) -> None:
    """plots/cv_verifier_risk.{csv,png}: error among acted against the share acted, per score; and
    plots/cv_verifier_epsilon.png: help rate, success and error among acted against epsilon, cross-fitted."""
    with atomic_write(ROOT / "plots/cv_verifier_risk.csv") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(["score", "threshold", "acted", "error"])
        for name, points in curves.items():
            writer.writerows([name, p["threshold"], p["acted"], p["error"]] for p in points)
    lines = {"risk": [(f"act when the {name} reaches t, else ask", ".", [p["acted"] for p in points],
                       [p["error"] for p in points]) for name, points in curves.items()],
             "epsilon": [(f"{name}: {what}", marker, [p["epsilon"] for p in points], [value(p) for p in points])
                         for name, points in by_epsilon.items()
                         for what, marker, value in (("help rate", "o", lambda p: p["help_rate"]),
                                                     ("right reading acted on or offered", "s", lambda p: p["success"]),
                                                     ("error among acted", "^", lambda p: 1 - (p["acted_right"] or 1.0)))]}
    axes = {"risk": {"xlabel": "share of commands acted on", "ylabel": "error among the commands acted on", "xlim": (0, 1),
                     "title": f"CV, guided with the map, {n} commands: risk against coverage"},
            "epsilon": {"xlabel": "epsilon (trust.epsilon)", "ylabel": "share of commands", "ylim": (0, 1),
                        "title": f"CV, guided with the map, {n} commands, cross-fitted"}}
    plt = _pyplot()
    for name, drawn in lines.items():
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, marker, xs, ys in drawn:
            ax.plot(xs, ys, marker=marker, label=label)
        ax.set(**axes[name])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        _save(fig, ROOT / f"plots/cv_verifier_{name}.png")


def main() -> None:
    cv, trust = cv_params(), section("trust")
    method, epsilon = trust["methods"][0], float(trust["epsilon"])
    predictions, rows, asked, records, test = load(method)
    outer, inner = nested_scores(rows, cv.seed)
    scores = {"confidence": rows.confidence, "verifier": outer}  # per fold, out of fold
    report = {"method": method, "epsilon": epsilon, "commands": sum(len(p) for p in predictions), "forms": {},
              "by_epsilon": {}}
    for form in FORMS:
        report["forms"][form] = cross_fitted(form, predictions, rows, asked, outer, inner, test, epsilon)
        report["by_epsilon"][form] = []
        for e in EPSILONS:
            s = cross_fitted(form, predictions, rows, asked, outer, inner, test, e)
            kinds = confident_errors(predictions, asked, scores[form], [f["threshold"] for f in s["folds"]], records)
            report["by_epsilon"][form].append({"epsilon": e, "acted_rate": s["acted_rate"], "acted_right": s["acted_right"],
                                               "help_rate": s["help_rate"], "success": s["success"],
                                               "holds": s["holds"],
                                               "confident_errors": {k: v["errors"] for k, v in kinds.items()}})
        f = report["forms"][form]
        print(f"cv_verifier {form} (epsilon {epsilon}): acts on {f['acted_rate']:.3f}, right {f['acted_right']}, "
              f"help {f['help_rate']:.3f}, success {f['success']:.3f}, bound holds on {f['holds']}/{len(f['folds'])}",
              flush=True)
    # the form that holds its bound on the most folds, then asks least, then succeeds most
    report["ranking_quality"] = ranking_quality(rows, scores)
    for name, points in {n: risk_coverage(asked, scores[n]) for n in FORMS}.items():
        wide = [p for p in points if p["acted"] >= 0.8]
        report["ranking_quality"][name]["least_error_acting_on_0.8"] = min((p["error"] for p in wide), default=None)
    report["ranking"] = sorted(FORMS, key=lambda m: (-report["forms"][m]["holds"], report["forms"][m]["help_rate"],
                                                     -report["forms"][m]["success"]))
    best = report["ranking"][0]
    thresholds = [f["threshold"] for f in report["forms"][best]["folds"]]
    report["confident_errors"] = confident_errors(predictions, asked, scores[best], thresholds, records)
    # shipped: fitted on every train and dev command; its threshold from their out-of-fold scores
    every = [a for fold, p in zip(asked, predictions) for a, kept in zip(fold, design(p, test)) if kept]
    shipped_scores = [s for fold, p in zip(scores[best], predictions) for s, kept in zip(fold, design(p, test)) if kept]
    t = risk_threshold(curve(every, shipped_scores), epsilon)
    model = rows.fit_on(list(range(len(predictions))), cv.seed)
    report["shipped"] = {"form": best, "threshold": NEVER if t is None else t, "calibration": len(every),
                         "C": (model or {}).get("C")}
    # the model alone: the threshold the robot acts with is params.yaml's (trust.policy.guided), this report's
    write_json(ROOT / "models/verifier.json", model or {"version": None, "why": "too few train and dev rows, or one "
                                                                               "class: no verifier (a reduced run)"})
    write_json(ROOT / "metrics/cv_verifier.json", report)
    write_plots({name: risk_coverage(asked, scores[name]) for name in FORMS}, report["by_epsilon"], report["commands"])
    print(f"cv_verifier: shipped {best} at threshold {report['shipped']['threshold']}", flush=True)


if __name__ == "__main__":
    main()
