"""guided's decoder gate (robocmd/decoder_gate.py): a real grammar on made-up commands, a stand-in decoder.

On a fixed set of commands, a gated answer is exactly the grammar's parse and the decoder never sees it; an ungated
one is exactly guided's answer without the gate; the decoder gets the rest in one call, and the order holds.
"""

from __future__ import annotations

import pytest
from test_nlu import rec
from test_nlu_map import HOUSE, entity

from robocmd.decoder_gate import DecoderGate
from robocmd.guided import GuidedMethod, side_confidence
from robocmd.language.command import canonical_text, validate
from robocmd.language.semantic_map import SemanticMap
from robocmd.llm.methods import LLMOptions
from robocmd.nlu.grammar_nlu import GrammarNLU
from robocmd.nlu.lexicon import build_lexicon

TRAIN = [
    rec("go to the kitchen", ("Motion", "go", [("Goal", "to the kitchen")])),
    rec("go to the bedroom", ("Motion", "go", [("Goal", "to the bedroom")])),
    rec("take the cup", ("Taking", "take", [("Theme", "the cup")])),
    rec("take the fork", ("Taking", "take", [("Theme", "the fork")])),
    rec("take the pen on the shelf", ("Bringing", "take", [("Theme", "the pen"), ("Goal", "on the shelf")])),
    rec("take the cup on the desk", ("Taking", "take", [("Theme", "the cup on the desk")])),
]
DECODER_SAYS = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the hall"}}]}


class Decoder:
    """A stand-in constrained decoder: one fixed reply per sentence; it records what it was asked."""

    options = LLMOptions()

    def __init__(self):
        self.asked: list[list[str]] = []

    def predict_many(self, sentences, drafts=None):
        self.asked.append(list(sentences))
        return [{"output": canonical_text(DECODER_SAYS), "command": validate(canonical_text(DECODER_SAYS)),
                 "attempts": [{"kind": "constrained", "output": canonical_text(DECODER_SAYS), "error": None}],
                 "confidence": 0.99} for _ in sentences]


@pytest.fixture(scope="module")
def nlu():
    return GrammarNLU(build_lexicon(TRAIN))


SENTENCES = ["go to the kitchen",              # one reading: confidence 1, whole
             "take the mug on the table",      # two readings: Taking or Bringing, about half each
             "xyzzy go to the kitchen",        # a partial parse: a word skipped
             "what a lovely day"]              # no action verb: the grammar abstains


def guided(nlu, gate):
    return GuidedMethod(nlu, Decoder(), grammar_power=2.6, llm_power=2.0, gate=gate)


def test_gated_answers_are_the_parse_and_the_rest_are_guided_without_the_gate(nlu):
    gate = DecoderGate(enabled=True, min_confidence=0.9, min_abstain_confidence=0.5)
    on, off = guided(nlu, gate), guided(nlu, DecoderGate())
    gated, ungated = on.predict_many(SENTENCES), off.predict_many(SENTENCES)
    parses = nlu.predict_many(SENTENCES)
    assert [a["attempts"][-1]["kind"] for a in gated] == ["gate", "select", "select", "gate"]
    for i in (0, 3):  # exactly the parse: its output, command, attempts (and the gate's), calibrated confidence
        assert gated[i]["output"] == parses[i]["output"] and gated[i]["command"] == parses[i]["command"]
        assert gated[i]["attempts"][:-1] == parses[i]["attempts"]
        assert gated[i]["confidence"] == side_confidence(parses[i], 2.6)
    for i in (1, 2):  # exactly guided without the gate
        assert gated[i] == ungated[i]
    assert on.decoder.asked == [[SENTENCES[1], SENTENCES[2]]]   # one call, the ungated ones, in order
    assert off.decoder.asked == [SENTENCES]


def test_a_gated_answers_confidence_is_scaled(nlu):
    gate = DecoderGate(enabled=True, min_confidence=0.9, confidence_scale=0.8)
    out = guided(nlu, gate).predict_many(SENTENCES[:1])[0]
    assert out["confidence"] == pytest.approx(0.8 * side_confidence(nlu.predict(SENTENCES[0]), 2.6))
    with pytest.raises(ValueError, match="confidence_scale"):
        DecoderGate.of({"confidence_scale": 0.0})


def test_the_gate_off_or_unset_runs_the_decoder_on_every_command(nlu):
    for gate in (DecoderGate(), DecoderGate(enabled=True), DecoderGate(enabled=False, min_confidence=0.0)):
        method = guided(nlu, gate)
        method.predict_many(SENTENCES)
        assert method.decoder.asked == [SENTENCES]


def test_a_map_that_contradicts_the_parse_sends_it_to_the_decoder(nlu):
    """"take the pen on the shelf" reads Bringing (Theme, Goal); with the pen ON the shelf the Goal is where it
    already is: fit -1, so the decoder runs; with the shelf far away, the parse stands."""
    near = SemanticMap.from_json({"entities": [entity("pen_1", "Pen", ["pen"], (1, 1, 0)),
                                               entity("shelf_1", "Shelf", ["shelf"], (1, 1.2, 0))]})
    far = SemanticMap.from_json({"entities": [entity("pen_1", "Pen", ["pen"], (1, 1, 0)),
                                              entity("shelf_1", "Shelf", ["shelf"], (9, 9, 0))]})
    gate = DecoderGate(enabled=True, min_confidence=0.0)
    parse = {"output": "", "attempts": [{"kind": "grammar", "output": "", "error": None}],
             "command": {"frames": [{"frame": "Bringing", "elements": {"Theme": "the pen", "Goal": "on the shelf"}}]}}
    assert gate.reason(parse, 0.95, far) is not None and gate.reason(parse, 0.95, near) is None
    assert DecoderGate(enabled=True, min_confidence=0.0, min_map_fit=None).reason(parse, 0.95, near) is not None
    assert gate.reason(parse, 0.95, SemanticMap.from_json(HOUSE)) is not None  # no pen in this map: no evidence


def test_settings_are_checked():
    with pytest.raises(ValueError, match="unknown key"):
        DecoderGate.of({"min_confidance": 0.8})
    with pytest.raises(ValueError, match="between 0 and 1"):
        DecoderGate.of({"enabled": True, "min_confidence": 1.5})
    assert DecoderGate.of(None) == DecoderGate() and DecoderGate.of({"enabled": True}).enabled
