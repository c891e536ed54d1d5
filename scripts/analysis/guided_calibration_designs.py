"""guided's confidence: the designs compared on the cross-validation (docs/methods.md, "Calibration of guided").

    python scripts/analysis/guided_calibration_designs.py       # after `dvc repro cv/dvc.yaml`

Reads data/cv/<i>/predictions/guided{,_map}.jsonl and their scores. Each design is computed from the select
attempt that every guided answer carries (the two sides' calibrated confidences, whether they agree, which one
won), so the designs need no new run. Each is scored by the pooled ECE, with every fold's calibration power
fitted on the other folds only (as cv_report does). Answers refused before the method (speech act, input)
keep their own confidence in every design.
"""

from __future__ import annotations

import sys
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.stats import expected_calibration_error
from robocmd.evaluation.thresholds import cross_fitted_powers, raw_confidence
from robocmd.language.confidence import calibrated

ROOT = Path(__file__).resolve().parents[2]  # scripts/analysis/X.py -> the repository root
FOLDS = 5


def rows(name: str) -> list[list[dict]]:
    folds = []
    for i in range(FOLDS):
        predictions = read_jsonl(ROOT / f"data/cv/{i}/predictions/{name}.jsonl")
        scores = read_jsonl(ROOT / f"data/cv/{i}/scores/{name}.jsonl")
        fold = []
        for p, s in zip(predictions, scores, strict=True):
            select = next((a for a in p["attempts"] if a["kind"] == "select"), None)
            side = select["confidences"] if select else {}
            fold.append({"right": bool(s["exact"]), "own": raw_confidence(p) or 0.0, "select": select,
                         "g": side.get("grammar_nlu"), "l": side.get("constrained")})
        folds.append(fold)
    return folds


def winner(r: dict) -> float:
    if r["select"]["agree"]:
        return max(r["g"], r["l"])
    return r["g"] if r["select"]["chose"] == "grammar_nlu" else r["l"]


DESIGNS = {  # design -> (confidence before the power, the group each power is fitted on)
    "the winner's confidence (the higher on agreement)": (winner, lambda r: 0),
    "the same, one power for agreements, one for disagreements":
        (winner, lambda r: "agree" if r["select"]["agree"] else "differ"),
    "the mean of the two sides, always": (lambda r: (r["g"] + r["l"]) / 2, lambda r: 0),
    "the mean on agreement, half the winner's on disagreement (shipped)":
        (lambda r: (r["g"] + r["l"]) / 2 if r["select"]["agree"] else winner(r) / 2, lambda r: 0),
}


def cross_fitted_ece(folds: list[list[dict]], confidence, group) -> float:
    def value(r):
        return confidence(r) if r["select"] else r["own"]

    def key(r):  # one power over every answer, as cv_report fits it, unless the design groups them
        return group(r) if r["select"] else 0

    pooled = []
    for g in {key(r) for fold in folds for r in fold}:  # each group's powers, cross-fitted as cv_report does
        members = [[r for r in fold if key(r) == g] for fold in folds]
        powers = cross_fitted_powers([[value(r) for r in m] for m in members],
                                     [[r["right"] for r in m] for m in members])
        pooled += [(calibrated(value(r), t), r["right"]) for m, t in zip(members, powers) for r in m]
    return expected_calibration_error([c for c, _ in pooled], [r for _, r in pooled])


def main() -> int:
    folds = {name: rows(name) for name in ("guided", "guided_map")}
    flat = [r for fold in folds["guided"] for r in fold if r["select"]]
    agree = [r["right"] for r in flat if r["select"]["agree"]]
    differ = [r["right"] for r in flat if not r["select"]["agree"]]
    print(f"guided over the CV: agreements {sum(agree)} of {len(agree)} right, "
          f"disagreements {sum(differ)} of {len(differ)}")
    print("| guided's confidence (then one fitted power) | cross-fitted ECE | with the map |\n|---|---:|---:|")
    for design, (confidence, group) in DESIGNS.items():
        eces = [cross_fitted_ece(folds[n], confidence, group) for n in ("guided", "guided_map")]
        print(f"| {design} | {eces[0]:.3f} | {eces[1]:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
