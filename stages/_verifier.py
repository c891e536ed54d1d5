"""The verifier on the CV (stage cv_verifier): trained out of fold, nested, and the act-or-ask forms it is ranked with.

Each out-of-fold answer of guided with the map becomes a row: its features (robocmd.verifier.features, with the
fold's own lexicon and the command's map) and its label, whether its frames are exact. Only the 590 train and dev
commands ever fit a model or calibrate a threshold; the test split's rows are scored and reported, never learnt from.

Nesting (``nested_scores``): fold f's verifier is fitted on the other folds' rows and scores fold f. The threshold
fold f acts with is calibrated on the other folds' rows, each fold g of them scored by a verifier fitted on the folds
that are neither f nor g: no score or threshold that fold f is judged by has seen fold f. Each fit chooses its
regularisation by a grouped CV over the folds it has (``fit``).

The forms (``Form``): act when the answer's score reaches a threshold, the score being the verifier's or the
calibrated confidence; and otherwise ask (robocmd.policy.threshold_decision: guided's two sides to choose from,
or the best reading to confirm, or "say it again"). ``curve`` is their act-or-ask count at every threshold, which
conformal risk control (robocmd.policy.risk_threshold) reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robocmd.policy import THRESHOLDS, ActOrAsk, threshold_decision
from robocmd.reading_words import left_out

CS = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)  # the regularisation grid a fit chooses from
MIN_ROWS = 10                                  # fewer rows (or one class): no model; the confidence stands in


def _model(c: float, seed: int):
    from sklearn.linear_model import LogisticRegression
    return LogisticRegression(C=c, max_iter=5000, random_state=seed)


def _standardize(xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    mean, scale = xs.mean(axis=0), xs.std(axis=0)
    return mean, np.where(scale > 0, scale, 1.0)


def _fit_one(xs, ys, c, seed):
    mean, scale = _standardize(xs)
    fitted = _model(c, seed).fit((xs - mean) / scale, ys)
    return mean, scale, fitted


def fit(x, y, groups, seed: int = 0) -> dict | None:
    """The verifier artefact's model (robocmd.verifier.Verifier's dict, less ``threshold``) fitted on rows ``x``
    with labels ``y``: standardized features, an L2 logistic regression whose C is the one of ``CS`` of least
    log-loss in a grouped CV over ``groups`` (a fold is never split between fitting and scoring), refitted on every
    row. None when there are too few rows or one class."""
    from sklearn.metrics import log_loss

    from robocmd.verifier import FEATURES, VERSION

    xs, ys, gs = np.asarray(x, dtype=float), np.asarray(y, dtype=int), np.asarray(groups)
    if len(ys) < MIN_ROWS or len(set(ys.tolist())) < 2:
        return None
    losses = {}
    for c in CS:
        predicted = np.full(len(ys), ys.mean())
        for g in sorted(set(gs.tolist())):
            inner, held = gs != g, gs == g
            if len(set(ys[inner].tolist())) == 2 and len(set(gs.tolist())) > 1:
                mean, scale, model = _fit_one(xs[inner], ys[inner], c, seed)
                predicted[held] = model.predict_proba((xs[held] - mean) / scale)[:, 1]
        losses[c] = float(log_loss(ys, np.clip(predicted, 1e-6, 1 - 1e-6), labels=[0, 1]))
    chosen = min(CS, key=lambda c: (round(losses[c], 6), c))
    mean, scale, model = _fit_one(xs, ys, chosen, seed)
    return {"version": VERSION, "features": list(FEATURES), "mean": [round(float(m), 8) for m in mean],
            "scale": [round(float(s), 8) for s in scale], "coef": [round(float(c), 8) for c in model.coef_[0]],
            "intercept": round(float(model.intercept_[0]), 8), "C": chosen, "rows": len(ys),
            "right": int(ys.sum()), "grouped_log_loss": {str(c): round(v, 5) for c, v in losses.items()}}


def score_rows(model: dict | None, xs: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """The model's scores of rows ``xs`` (robocmd.verifier.Verifier.score_vector's sums); no model: ``fallback``."""
    if model is None:
        return fallback
    z = model["intercept"] + ((xs - np.asarray(model["mean"])) / np.asarray(model["scale"])) @ np.asarray(model["coef"])
    return 1.0 / (1.0 + np.exp(-np.clip(z, -50, 50)))


@dataclass
class Rows:
    """The CV's rows of one method: per fold, the features, labels, whether a row may be learnt from (a train or dev
    command with frames in its answer), and the confidence (the fallback score)."""

    x: list[np.ndarray]
    y: list[np.ndarray]
    learn: list[np.ndarray]
    confidence: list[np.ndarray]

    def fit_on(self, folds: list[int], seed: int) -> dict | None:
        xs = [self.x[g][self.learn[g]] for g in folds]
        ys = [self.y[g][self.learn[g]] for g in folds]
        groups = [np.full(len(y), g) for g, y in zip(folds, ys)]
        if not xs:
            return None
        return fit(np.concatenate(xs), np.concatenate(ys), np.concatenate(groups), seed)


def nested_scores(rows: Rows, seed: int) -> tuple[list[np.ndarray], dict[int, dict[int, np.ndarray]]]:
    """(outer[f]: fold f's scores by the verifier of the other folds; inner[f][g]: fold g's scores by the verifier
    of the folds that are neither f nor g): module docstring."""
    k = len(rows.x)
    outer, inner = [], {}
    for f in range(k):
        others = [g for g in range(k) if g != f]
        outer.append(score_rows(rows.fit_on(others, seed), rows.x[f], rows.confidence[f]))
        inner[f] = {g: score_rows(rows.fit_on([h for h in others if h != g], seed), rows.x[g], rows.confidence[g])
                    for g in others}
    return outer, inner


@dataclass
class Asked:
    """One command under form "threshold", all but its score (the same at every threshold): its answer has frames,
    leaves no content word out (may be acted on), is right; and the question asked below the threshold."""

    frames: bool
    may_act: bool
    right: bool
    verdict: str          # "choose", "confirm", "repeat"
    offered_right: bool   # the right reading is among those the question shows
    grounded_right: bool | None  # frames exact and every gold atom named (None: no gold atoms)


def asked_of(result: dict, gold: dict, exact, grounded_exact=None, offer_min: float = 0.0) -> Asked:
    """``Asked`` of a result: robocmd.policy.threshold_decision with a threshold no score reaches gives the question."""
    command = result.get("command") or {"frames": []}
    sentence = result.get("stripped") or result.get("normalized") or ""
    frames = bool(command.get("frames"))
    verdict, offered = threshold_decision({**result, "command": command},
                                          ActOrAsk(enabled=True, threshold=1.0, offer_min=offer_min), score=-1.0)
    shown = offered[:1] if verdict == "confirm" else offered
    return Asked(frames=frames, may_act=frames and not left_out(command, sentence),
                 right=frames and bool(exact(command, gold)), verdict=verdict,
                 offered_right=any(exact(o["command"], gold) for o in shown),
                 grounded_right=grounded_exact(command) if grounded_exact is not None else None)


def outcomes(asked: list[Asked], scores, threshold: float) -> list[dict]:
    """robocmd.policy.threshold_outcome's shape for each command at ``threshold``."""
    out = []
    for a, s in zip(asked, scores):
        if not a.frames:
            out.append({"verdict": "none", "acted": False, "right": False})
        elif a.may_act and s >= threshold:
            out.append({"verdict": "act", "acted": True, "right": a.right, "grounded_right": a.grounded_right})
        else:
            out.append({"verdict": a.verdict, "acted": False, "right": a.offered_right})
    return out


def curve(asked: list[Asked], scores) -> list[tuple[float, int, int, int]]:
    """(threshold, acted, acted wrong, asked) at every threshold of the grid: risk_threshold's input."""
    points = []
    for t in THRESHOLDS:
        o = outcomes(asked, scores, t)
        acted = [x for x in o if x["acted"]]
        points.append((t, len(acted), sum(not x["right"] for x in acted),
                       sum(x["verdict"] in ("choose", "confirm", "repeat") for x in o)))
    return points


def slack(epsilon: float, acted: int) -> float:
    """The 95 % binomial band of a rate epsilon over ``acted`` commands: how far one fold's error may stray."""
    return 1.96 * math.sqrt(epsilon * (1 - epsilon) / max(acted, 1))
