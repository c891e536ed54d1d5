"""CommandParser: one entry point for robot integrators, the CLI and the DVC infer stages.

    >>> parser = CommandParser("grammar_nlu", lexicon="data/lexicon.json")   # doctest: +SKIP
    >>> parser.parse("bring the book to the kitchen")                        # doctest: +SKIP
    {'frames': [{'frame': 'Bringing', 'elements': {'Theme': 'the book', 'Goal': 'to the kitchen'}}]}

A method is any object with ``predict_many(sentences) -> list[dict]`` returning, per sentence,
``{"output": raw text, "command": dict, "attempts": [...]}``. Whatever a method does, the
parser guarantees the caller a valid command: oversized input, an exception inside the
method or an invalid command all become ``{"frames": []}`` with the reason in the trace.
"""

from __future__ import annotations

import importlib
import unicodedata

from robocmd.command import EMPTY_COMMAND, canonical_text, is_valid

# method id -> "module:loader"; a loader takes the method's options and returns a method.
METHODS = {
    "grammar_nlu": "robocmd.nlu:load_grammar_nlu",
    "constrained": "robocmd.constrained:load_constrained",
    "zero_shot": "robocmd.llm:load_zero_shot",   # options: robocmd.llm.LLMOptions (base_model, batch_size, ...)
    "finetuned": "robocmd.llm:load_finetuned",   # ... plus adapter
    "hybrid": "robocmd.llm:load_hybrid",         # ... plus max_feedback_rounds, constrained_first
}

MAX_CHARS = 1000  # HuRIC's longest command has ~150 characters; beyond this, refuse rather than guess


def load_method(name: str, **options):
    if name not in METHODS:
        raise ValueError(f"unknown method {name!r}; choose one of {', '.join(METHODS)}")
    module, loader = METHODS[name].split(":")
    return getattr(importlib.import_module(module), loader)(**options)


def clean_text(text: str) -> str:
    """Drop control and format characters (they carry no words), collapse whitespace."""
    text = "".join(" " if unicodedata.category(c)[0] in "CZ" else c for c in str(text))
    return " ".join(text.split())


FALLBACK_KINDS = ("fallback", "guard")  # attempt kinds that mean: no valid command came out of the method


def refused(sentence: str, reason: str, kind: str = "input") -> dict:
    return {"output": canonical_text(EMPTY_COMMAND), "command": EMPTY_COMMAND,
            "attempts": [{"kind": kind, "output": None, "error": reason}]}


def is_failure(result: dict) -> bool:
    """Whether the method failed to produce a valid command (its ``{"frames": []}`` is a fallback).

    Such outputs count as *failed* in the metrics, as in the study; an input refused on purpose
    (empty, oversized) is an answer, not a failure.
    """
    return any(a.get("kind") in FALLBACK_KINDS for a in result.get("attempts") or [])


class CommandParser:
    """Load a method once, then parse any number of commands."""

    def __init__(self, method: str = "grammar_nlu", max_chars: int = MAX_CHARS, **options):
        self.method_name = method
        self.max_chars = max_chars
        self.method = load_method(method, **options)

    def parse(self, text: str) -> dict:
        return self.parse_many([text])[0]

    def parse_many(self, texts: list[str]) -> list[dict]:
        return [r["command"] for r in self.predict_many(texts)]

    def predict_many(self, texts: list[str]) -> list[dict]:
        """Full results (output, command, attempts) in input order; always a valid command."""
        results: list[dict | None] = [None] * len(texts)
        todo = []
        for i, text in enumerate(texts):
            cleaned = clean_text(text)
            if not cleaned:
                results[i] = refused(text, "empty command")
            elif len(cleaned) > self.max_chars:
                results[i] = refused(text, f"command longer than {self.max_chars} characters")
            else:
                todo.append((i, cleaned))
        if todo:
            try:
                outputs = self.method.predict_many([t for _, t in todo])
            except Exception as err:  # a method bug must not reach the robot as an exception
                outputs = [refused(t, f"{self.method_name} failed: {type(err).__name__}: {err}", "fallback") for _, t in todo]
            for (i, _), out in zip(todo, outputs):
                if not is_valid(out.get("command")):
                    out = {**out, "command": EMPTY_COMMAND,
                           "attempts": [*out.get("attempts", []), {"kind": "guard", "output": out.get("output"),
                                                                   "error": "not a valid command; replaced by no frames"}]}
                results[i] = out
        return results  # type: ignore[return-value]
