"""The act-or-ask policy measured on the CV (stage cv_report): cross-fitted, fold by fold, and against a plain threshold.

For a method's pooled out-of-fold answers (with the map), fold f's threshold is calibrated (robocmd.policy.
risk_threshold, at ``trust.epsilon``: the error among the commands acted on) on the other folds' train and dev
commands only, then applied to fold f: so no command calibrates itself and the test split calibrates nothing. Reported (metrics/cv.json, "trust"):
- the pooled figures (robocmd.policy.summary): acted, right of acted (frames; with groundings as a second figure),
  help rate, right reading acted on or offered;
- each fold: its threshold, its error among acted commands, and the bound epsilon + the finite-sample slack of that
  fold (the 95 % binomial band of a rate epsilon over the fold's acted commands);
- the plain threshold at the same share of acted commands right: act when the answer's confidence reaches t, else
  "say it again"; its help rate;
- the threshold all 590 train and dev commands give: the one params.yaml ships (infer.guided.policy.threshold);
- the pool's oracle: the share of commands with a right reading among the candidates.
The forms that act above a threshold, on the confidence or on the verifier's score, and their plots: stage cv_verifier.
"""

from __future__ import annotations

import math

from robocmd.evaluation.metrics import exact_match, grounded_exact_match
from robocmd.evaluation.scoring import grounded_reference
from robocmd.policy import THRESHOLDS, outcome, readings, right_score, risk_threshold, summary


def frames_exact(command: dict | None, gold: dict) -> bool:
    return command is not None and exact_match({"frames": command["frames"]}, gold)


def _with_command(row: dict) -> dict:
    """A predictions row as a parser result: a failed output (command null) has no frames."""
    return {**row, "command": row.get("command") or {"frames": []}}


def curve(rows: list[dict], gold: dict[str, dict]) -> list[tuple[float, int, int, int]]:
    """(threshold, acted, acted wrong, asked) of ``rows`` at every threshold of the grid."""
    out, results = [], [_with_command(r) for r in rows]
    ranked = [readings(r) for r in results]
    for t in THRESHOLDS:
        s = summary([outcome(r, gold[r["id"]]["command"], t, frames_exact, k) for r, k in zip(results, ranked)])
        out.append((t, s["acted"], s["acted_wrong"], sum(s["asked"][v] for v in ("choose", "confirm", "repeat"))))
    return out


def calibrated_threshold(rows: list[dict], gold: dict[str, dict], epsilon: float) -> float:
    """risk_threshold on ``rows``; where none qualifies, 1.0: the robot asks before every action."""
    t = risk_threshold(curve(rows, gold), epsilon)
    return 1.0 if t is None else t


def cross_fitted(folds: list[list[dict]], gold: dict[str, dict], test: set[str], epsilon: float):
    """(the outcome of every command, each fold's (threshold, n_calibration))."""
    outcomes, thresholds = [], []
    for f, fold in enumerate(folds):
        calibration = [r for g, rows in enumerate(folds) if g != f for r in rows if r["id"] not in test]
        t = calibrated_threshold(calibration, gold, epsilon)
        thresholds.append((t, len(calibration)))
        outcomes.append([{**outcome(_with_command(r), gold[r["id"]]["command"], t, frames_exact), "id": r["id"],
                          "row": r} for r in fold])
    return outcomes, thresholds


def plain_threshold(rows: list[dict], gold: dict[str, dict], right: float) -> dict:
    """The plain threshold on the answer's confidence whose acted commands are right at least as often as
    ``right``, acting on the most; its help rate (every command it does not act on is asked again)."""
    best = None
    for t in sorted({round(r.get("confidence") or 0.0, 4) for r in rows}):
        acted = [r for r in rows if r.get("command") and r["command"]["frames"] and (r.get("confidence") or 0) >= t]
        if not acted:
            continue
        share = sum(frames_exact(r["command"], gold[r["id"]]["command"]) for r in acted) / len(acted)
        if share >= right and (best is None or len(acted) > best["acted"]):
            best = {"threshold": t, "acted": len(acted), "acted_right": round(share, 4),
                    "help_rate": round(1 - len(acted) / len(rows), 4)}
    return best or {"threshold": None, "acted": 0, "acted_right": None, "help_rate": 1.0}


def trust_report(folds: list[list[dict]], records: dict[str, dict], test: set[str], epsilon: float) -> dict:
    """metrics/cv.json's "trust" entry of one method (module docstring)."""
    outcomes, thresholds = cross_fitted(folds, records, test, epsilon)
    pooled = [o for fold in outcomes for o in fold]
    report = summary(pooled)
    acted = [o for o in pooled if o["acted"]]
    with_atoms = [o for o in acted if grounded_reference(records[o["id"]]).get("groundings")]
    report["acted_right_grounded"] = round(sum(grounded_exact_match(o["row"].get("command"),
                                                                    grounded_reference(records[o["id"]]))
                                               for o in with_atoms) / len(with_atoms), 4) if with_atoms else None
    report["epsilon"] = epsilon
    report["folds"] = []
    for (t, n_cal), fold in zip(thresholds, outcomes):
        mine = summary(fold)
        wrong = 1 - mine["acted_right"] if mine["acted_right"] is not None else 0.0
        # a fold's acted error scatters around its expectation (<= epsilon) by the binomial band of its size
        slack = 1.96 * math.sqrt(epsilon * (1 - epsilon) / max(mine["acted"], 1))
        report["folds"].append({"threshold": t, "calibration": n_cal, "commands": mine["commands"],
                                "acted": mine["acted"], "acted_error": round(wrong, 4),
                                "bound": round(epsilon + slack, 4), "holds": wrong <= epsilon + slack,
                                "help_rate": mine["help_rate"], "success": mine["success"]})
    rows = [o["row"] for o in pooled]
    report["plain_threshold"] = plain_threshold(rows, records, report["acted_right"] or 1.0)
    design = [r for r in rows if r["id"] not in test]
    report["shipped_threshold"] = calibrated_threshold(design, records, epsilon)
    report["oracle"] = round(sum(right_score(_with_command(r), records[r["id"]]["command"], frames_exact) > 0
                                 for r in rows) / len(rows), 4)
    return report
