"""Choose a method's ``min_confidence`` on the DEV parts (HuRIC dev + the non-commands' dev part), never on test.

A threshold t turns every command with frames whose confidence is below t into an abstention. On dev,
raising t trades false actions on non-commands against false abstentions on real commands. The choice is
the t that maximizes the mean of dev exact match and dev non-command rejection (each part weighs the same,
whatever its size); ties go to the smallest t, which abstains least.

Predictions already thresholded keep the command they replaced in their "unsure" attempt, so any t can be
replayed from one run.

Example: a dev command right at confidence 0.9, one wrong at 0.3, a non-command acted on at 0.2:
t = 0.25 keeps the right one (EM 1/2), rejects the non-command (1/1): score (0.5 + 1) / 2 = 0.75, the best.
"""

from __future__ import annotations

from robocmd.command import validate
from robocmd.metrics import exact_match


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


def choose_threshold(dev: list[dict], references: dict[str, dict], noncommands: list[dict]) -> tuple[dict, list[dict]]:
    """(the chosen row, every candidate row). Candidates: 0 and each distinct confidence seen on dev."""
    seen = {round(p["confidence"], 4) for p in dev + noncommands if p.get("confidence") is not None}
    rows = [replay(t, dev, references, noncommands) for t in sorted({0.0, *seen})]
    best = max(rows, key=lambda r: (r["score"], -r["min_confidence"]))
    return best, rows
