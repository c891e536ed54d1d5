"""What a method answers: a ``Result`` and the ``Attempt`` steps behind it, built here and read here.

Both are TypedDicts: the pipeline writes them to data/predictions/ as they are, and robots read them as JSON,
so the types name and check the shape without a layer of conversion. Every method (robocmd.nlu.grammar_nlu, robocmd.llm.methods,
robocmd.llm.constrained, robocmd.guided) and the parser build them with ``attempt`` and ``result``; scoring
(robocmd.evaluation.scoring) reads them with ``is_failure``, without loading the parser.
"""

from __future__ import annotations

from typing import TypedDict

from robocmd.language.command import EMPTY_COMMAND, canonical_text

# attempt kinds that mean: no valid command came out of the method (its {"frames": []} is a fallback)
FALLBACK_KINDS = ("fallback", "guard")


class Attempt(TypedDict, total=False):
    """One step of a method: ``kind`` (prompt, feedback, constrained, grammar, grammar_nlu, select, and the
    parser's input, unsure, guard, prohibition, abstain, unable, fallback), the text it produced (None: none) and why
    that text was not taken as it is (None: it was). Methods add their own details (round, new_tokens, ...)."""
    kind: str
    output: str | None
    error: str | None


class Result(TypedDict, total=False):
    """A method's answer: its text, the validated command (always valid: ``{"frames": []}`` when there is
    none), its confidence (None: the method gives none) and its attempts; the parser adds ``normalized``,
    ``raw_confidence``, ``unable`` (what the robot cannot do, said) and, with a map, the command's groundings."""
    output: str | None
    command: dict
    confidence: float | None
    attempts: list[Attempt]
    unable: list[dict]   # the parts the robot cannot do (robocmd.text.unable; grammars/clarification.schema.json)


def attempt(kind: str, output: str | None = None, error: str | None = None, **details) -> Attempt:
    return {"kind": kind, "output": output, "error": error, **details}  # type: ignore[typeddict-item]


def result(output: str | None, command: dict, attempts: list[Attempt], confidence: float | None) -> Result:
    return {"output": output, "command": command, "attempts": attempts, "confidence": confidence}


def is_failure(answer: dict) -> bool:
    """Whether the method failed to produce a valid command (its ``{"frames": []}`` is a fallback).

    Such outputs count as *failed* in the metrics, as in the study; an input refused on purpose
    (empty, oversized) is an answer, not a failure.
    """
    return any(a.get("kind") in FALLBACK_KINDS for a in answer.get("attempts") or [])


def refused(reason: str, kind: str = "input") -> Result:
    """``{"frames": []}`` without asking the method. Confidence 1 for an input refused on its own terms (it
    follows from the input, not from a guess), 0 for a method's failure."""
    return result(canonical_text(EMPTY_COMMAND), EMPTY_COMMAND, [attempt(kind, None, reason)],
                  1.0 if kind == "input" else 0.0)
