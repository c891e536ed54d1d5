"""When guided can answer with the grammar's parse alone: the decoder only where it can change the answer.

guided runs grammar_nlu (3 ms) and the constrained decoder (0.3 s) and keeps the surer answer. Where the grammar
is sure, the decoder almost never changes that answer, so paying for it there buys nothing. ``DecoderGate``
decides, from the grammar's side alone and before the decoder runs, whether the parse stands:

- a **parse** stands when it is whole (no word skipped: a partial parse is exactly where the decoder helps), its
  calibrated confidence is at least ``min_confidence`` (the posterior share of its command among the grammar's k
  best readings, robocmd.nlu.trust: the margin over the other readings, on guided's calibrated scale), and, with the
  robot's map, the map does not contradict it (robocmd.grounding.map_fit: a fit of at least ``min_map_fit``);
- an **abstention** (no action verb, a question: robocmd.nlu.trust.CommandGate) stands when its calibrated
  confidence is at least ``min_abstain_confidence``: the decoder could only turn a non-command into an action.
  Prohibitions, reports and mentions never reach guided (robocmd.text.speech_act runs first in the parser).

The thresholds are chosen out of fold on the CV's 590 train and dev commands (stages/cv_replay.py)
and live in params.yaml (``infer.guided.gate``); ``enabled: false`` runs the decoder on every command, as before.
A gated answer is the parse, exactly. Its confidence is the grammar's calibrated one times ``confidence_scale``, the
share the unseen decoder would have taken off (guided's confidence is the mean of its two sides where they agree,
half the winner's where they differ): chosen with the thresholds, by the CV's cross-fitted calibration, so that a
gated answer's confidence is on the scale of guided's others.
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.map_fit import MapFit
from robocmd.language.results import is_failure


@dataclass(frozen=True)
class DecoderGate:
    """params.yaml ``infer.guided.gate``; a threshold of None turns that way of passing the gate off."""

    enabled: bool = False
    min_confidence: float | None = None          # a whole parse at or above it stands (calibrated scale)
    min_map_fit: int | None = 0                  # with a map, and a fit below it, the parse does not stand
    min_abstain_confidence: float | None = None  # a grammar abstention at or above it stands (calibrated scale)
    confidence_scale: float = 1.0                # a gated answer's confidence: the grammar's calibrated one times this

    @classmethod
    def of(cls, options: dict | None) -> DecoderGate:
        """From params.yaml's mapping; unknown keys fail loudly (a typo would silently leave the gate as it is)."""
        options = dict(options or {})
        unknown = set(options) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"infer.guided.gate: unknown key(s) {sorted(unknown)}; "
                             f"the keys are {sorted(cls.__dataclass_fields__)}")
        gate = cls(**options)
        if not 0.0 < gate.confidence_scale <= 1.0:
            raise ValueError(f"infer.guided.gate.confidence_scale must be in (0, 1], got {gate.confidence_scale}")
        for name in ("min_confidence", "min_abstain_confidence"):
            value = getattr(gate, name)
            if value is not None and not 0.0 <= value <= 1.0:
                raise ValueError(f"infer.guided.gate.{name} must be between 0 and 1 (or null: off), got {value}")
        return gate

    def reason(self, parse: dict, confidence: float, semantic_map=None) -> str | None:
        """Why ``parse`` (grammar_nlu's result) stands without the decoder, or None when the decoder must run.
        ``confidence``: the parse's calibrated confidence (guided's scale)."""
        if not self.enabled or is_failure(parse):
            return None
        kinds = [a.get("kind") for a in parse.get("attempts") or []]
        if kinds == ["abstain"]:
            if self.min_abstain_confidence is not None and confidence >= self.min_abstain_confidence:
                return f"the grammar's abstention, confidence {confidence:.3f} >= {self.min_abstain_confidence}"
            return None
        if kinds != ["grammar"] or parse["attempts"][0].get("error") or not parse["command"]["frames"]:
            return None  # a partial parse, an input refused by the grammar: the decoder may read more
        if self.min_confidence is None or confidence < self.min_confidence:
            return None
        if semantic_map is not None and self.min_map_fit is not None:
            fit = MapFit(semantic_map)(parse["command"])
            if fit < self.min_map_fit:
                return None
            return f"a whole parse, confidence {confidence:.3f} >= {self.min_confidence}, map fit {fit}"
        return f"a whole parse, confidence {confidence:.3f} >= {self.min_confidence}"
