"""Choose a method's ``confidence_power`` and ``min_confidence`` on the DEV parts (HuRIC dev + the non-commands'
dev part), never on test. ``fit_power`` calibrates (least log-loss on the dev commands); ``calibrate`` fits it,
then chooses the threshold on the calibrated scale.

A threshold t turns every command with frames whose confidence is below t into an abstention. On dev,
raising t trades false actions on non-commands against false abstentions on real commands. The choice is
the t that maximizes the mean of dev exact match and dev non-command rejection (each part weighs the same,
whatever its size); ties go to the smallest t, which abstains least.

59 dev commands say little about how many commands a t turns away: a grammar_nlu dev run can hold no command
at all between 0 and a t that turns away 4.7 % of unseen commands. So a method with out-of-fold predictions on
the training split (``held_out``: grammar_nlu's 5-fold CV inside train, seconds) may bound that share: only the
t whose held-out false abstain is at most ``max_false_abstain`` are candidates. Without held-out predictions the
bound applies to the dev commands' own false abstain.

Predictions already thresholded keep the command they replaced in their "unsure" attempt, so any t can be
replayed from one run.

Example: a dev command right at confidence 0.9, one wrong at 0.3, a non-command acted on at 0.2:
t = 0.25 keeps the right one (EM 1/2), rejects the non-command (1/1): score (0.5 + 1) / 2 = 0.75, the best.
"""

from __future__ import annotations

import math

from robocmd.evaluation.metrics import exact_match
from robocmd.language.command import validate
from robocmd.language.confidence import calibrated

POWERS = tuple(round(0.25 + 0.05 * i, 2) for i in range(96))  # 0.25 .. 5.0: the calibration exponents tried


def raw_confidence(prediction: dict) -> float | None:
    """The method's own confidence, before the parser's calibration (robocmd.parser ``confidence_power``)."""
    return prediction.get("raw_confidence", prediction.get("confidence"))


def log_loss(confidences: list[float], correct: list[bool]) -> float:
    eps = 1e-6
    return -sum(math.log(min(max(c if y else 1 - c, eps), 1.0)) for c, y in zip(confidences, correct)) / len(correct)


def fit_power(confidences: list[float], correct: list[bool], powers=POWERS) -> float:
    """The calibration exponent T (confidence -> confidence ** T) of least log-loss; ties go to the T nearest 1.

    One parameter, monotone: the order of the confidences (so any threshold's decisions) stays the same,
    and 59 dev commands are enough to fit it. T > 1 lowers an over-confident method's confidences.

    Example: a hundred commands at confidence 0.9, 81 of them right: 0.9 ** 2 = 0.81, so T = 2.
        >>> fit_power([0.9] * 100, [True] * 81 + [False] * 19)
        2.0
    """
    if not correct:
        return 1.0
    return min(powers, key=lambda t: (round(log_loss([c ** t for c in confidences], correct), 9), abs(t - 1)))


def cross_fitted_powers(confidences: list[list[float]], correct: list[list[bool]]) -> list[float]:
    """Per fold, the power fitted on every *other* fold (``fit_power``): applied to its own fold, it is out of
    sample, so an ECE over the pooled folds measures calibration as a new command would meet it.

    Example: fold 0 at confidence 0.9 with 81 of 100 right, fold 1 at 0.9 with 90 of 100 right: fold 0 gets
    fold 1's power (0.9 ** 1 = 0.9) and fold 1 gets fold 0's (0.9 ** 2 = 0.81).
        >>> cross_fitted_powers([[0.9] * 100, [0.9] * 100], [[True] * 81 + [False] * 19, [True] * 90 + [False] * 10])
        [1.0, 2.0]
    """
    if len(confidences) != len(correct):
        raise ValueError(f"cross_fitted_powers: {len(confidences)} folds of confidences, {len(correct)} of outcomes")
    return [fit_power([c for j, fold in enumerate(confidences) if j != i for c in fold],
                      [y for j, fold in enumerate(correct) if j != i for y in fold]) for i in range(len(confidences))]


def original_command(prediction: dict) -> dict | None:
    """The command before any "unsure" replacement (None for a failed output)."""
    for attempt in prediction.get("attempts") or []:
        if attempt.get("kind") == "unsure" and attempt.get("output"):
            return validate(attempt["output"])
    return prediction.get("command")


def _acts(command: dict | None, confidence: float | None, t: float) -> bool:
    return bool(command and command["frames"]) and (confidence is None or confidence >= t)


def replay(t: float, dev: list[dict], references: dict[str, dict], noncommands: list[dict]) -> dict:
    """Dev figures at threshold t: exact match, false abstain, false action, and their score."""
    em = abstain = 0
    for p in dev:
        command = original_command(p)
        if _acts(command, p.get("confidence"), t):
            em += exact_match(command, references[p["id"]])
        elif command is not None:
            abstain += 1
    false_action = sum(_acts(original_command(p), p.get("confidence"), t) for p in noncommands)
    n, m = max(len(dev), 1), max(len(noncommands), 1)
    return {"min_confidence": t, "exact_match": em / n, "false_abstain_rate": abstain / n,
            "false_action_rate": false_action / m, "score": (em / n + 1 - false_action / m) / 2}


def held_out_abstain(t: float, held_out: list[dict]) -> float:
    """The share of held-out command predictions that abstain at threshold t (no frames, or below t)."""
    return sum(not _acts(original_command(p), p.get("confidence"), t) for p in held_out) / max(len(held_out), 1)


def choose_threshold(dev: list[dict], references: dict[str, dict], noncommands: list[dict],
                     held_out: list[dict] | None = None, max_false_abstain: float = 1.0) -> tuple[dict, list[dict]]:
    """(the chosen row, every candidate row). Candidates: 0 and each distinct confidence seen on dev; with
    ``held_out`` (out-of-fold command predictions), only those whose held-out false abstain <= ``max_false_abstain``,
    without, those whose dev false abstain is (0 always stays a candidate)."""
    # exact values: a candidate rounded up would drop the very predictions that sit at it
    seen = {p["confidence"] for p in dev + noncommands if p.get("confidence") is not None}
    rows = [replay(t, dev, references, noncommands) for t in sorted({0.0, *seen})]
    if held_out is not None:
        rows = [{**r, "held_out_false_abstain": held_out_abstain(r["min_confidence"], held_out)} for r in rows]
    share = "held_out_false_abstain" if held_out is not None else "false_abstain_rate"  # without: dev's own
    rows = [r for r in rows if r["min_confidence"] == 0 or r[share] <= max_false_abstain]
    best = max(rows, key=lambda r: (r["score"], -r["min_confidence"]))
    return best, rows


def calibrate(dev: list[dict], references: dict[str, dict], noncommands: list[dict],
              held_out: list[dict] | None = None, max_false_abstain: float = 1.0) -> dict:
    """A method's parser settings from its dev predictions: ``confidence_power`` fitted on the dev commands
    (confidence against exact match of the command it came with), then ``min_confidence`` chosen on the
    calibrated confidences (``choose_threshold``). Returns the chosen threshold's dev row plus the power."""
    scored = [(raw_confidence(p), original_command(p), references[p["id"]]) for p in dev]
    scored = [(c, cmd, ref) for c, cmd, ref in scored if c is not None and cmd is not None]
    power = fit_power([c for c, _, _ in scored], [exact_match(cmd, ref) for _, cmd, ref in scored])

    def recalibrated(p: dict) -> dict:
        return {**p, "confidence": calibrated(raw_confidence(p), power)}

    best, _ = choose_threshold([recalibrated(p) for p in dev], references, [recalibrated(p) for p in noncommands],
                               None if held_out is None else [recalibrated(p) for p in held_out], max_false_abstain)
    return {"confidence_power": power, **best}
