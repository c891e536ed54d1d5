"""CommandParser's guarantees around any method: one normalizer, a valid command always, abstention when unsure."""

from __future__ import annotations

import pytest

import robocmd.parser as parser_module
from robocmd.language.command import canonical_text
from robocmd.language.results import is_failure
from robocmd.parser import CommandParser

GO = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}


class Echo:
    """A method that records what it was given and answers GO with a fixed confidence (or raises)."""

    def __init__(self, confidence=0.9, command=GO, error=None):
        self.seen, self.confidence, self.command, self.error = [], confidence, command, error

    def predict_many(self, sentences):
        if self.error:
            raise self.error
        self.seen += sentences
        return [{"output": canonical_text(GO), "command": self.command, "attempts": [], "confidence": self.confidence}
                for _ in sentences]


def make(monkeypatch, method, **kw):
    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: method)
    return CommandParser("echo", **kw)


def test_every_method_gets_the_normalized_text_without_wrappers(monkeypatch):
    method = Echo()
    results = make(monkeypatch, method).predict_many(["Robot, let's go to the Kitchen!", "let 's go to the kitchen"])
    assert method.seen == ["let 's go to the kitchen", "let 's go to the kitchen"]
    assert results[0]["normalized"] == "robot let 's go to the kitchen" and results[0]["command"] == GO
    assert results[0]["stripped"] == "let 's go to the kitchen" and "stripped" not in results[1]
    kept = Echo()
    make(monkeypatch, kept, wrappers=False).predict_many(["Robot, let's go to the Kitchen!"])
    assert kept.seen == ["robot let 's go to the kitchen"]


@pytest.mark.parametrize("text,reason", [("", "empty command"), ("?!?!", "empty command"),
                                         ("go " * 400, "longer than 1000"), ("x" * 100_000, "longer than 1000")])
def test_refused_input_is_an_answer_not_a_failure(monkeypatch, text, reason):
    method = Echo()
    result = make(monkeypatch, method).predict_many([text])[0]
    assert result["command"] == {"frames": []} and reason in result["attempts"][0]["error"]
    assert not is_failure(result) and method.seen == []


def test_below_min_confidence_a_command_becomes_unsure(monkeypatch):
    result = make(monkeypatch, Echo(confidence=0.4), min_confidence=0.5).predict_many(["go to the kitchen"])[0]
    assert result["command"] == {"frames": []} and not is_failure(result)
    assert result["attempts"][-1]["kind"] == "unsure" and result["attempts"][-1]["output"] == canonical_text(GO)
    assert "0.400 < min_confidence 0.5" in result["attempts"][-1]["error"]
    kept = make(monkeypatch, Echo(confidence=0.5), min_confidence=0.5).predict_many(["go to the kitchen"])[0]
    assert kept["command"] == GO


def test_the_confidence_is_calibrated_before_the_threshold(monkeypatch):
    """raw 0.8 with power 2 -> 0.64: kept at min_confidence 0.6, unsure at 0.7; the raw value stays in the trace."""
    kept = make(monkeypatch, Echo(confidence=0.8), confidence_power=2.0, min_confidence=0.6).predict_many(["go"])[0]
    assert kept["confidence"] == pytest.approx(0.64) and kept["raw_confidence"] == 0.8 and kept["command"] == GO
    unsure = make(monkeypatch, Echo(confidence=0.8), confidence_power=2.0, min_confidence=0.7).predict_many(["go"])[0]
    assert unsure["command"] == {"frames": []} and unsure["attempts"][-1]["kind"] == "unsure"
    plain = make(monkeypatch, Echo(confidence=0.8)).predict_many(["go"])[0]
    assert plain["confidence"] == 0.8 and "raw_confidence" not in plain
    with pytest.raises(ValueError, match="confidence_power"):
        make(monkeypatch, Echo(), confidence_power=0.0)


def test_an_exception_is_a_fallback_at_run_time_and_raises_when_strict(monkeypatch):
    result = make(monkeypatch, Echo(error=RuntimeError("boom"))).predict_many(["go to the kitchen"])[0]
    assert result["command"] == {"frames": []} and is_failure(result) and "boom" in result["attempts"][0]["error"]
    with pytest.raises(RuntimeError, match="boom"):
        make(monkeypatch, Echo(error=RuntimeError("boom")), strict=True).predict_many(["go to the kitchen"])


def test_an_invalid_command_is_guarded(monkeypatch):
    bad = {"frames": [{"frame": "Flying", "elements": {}}]}
    result = make(monkeypatch, Echo(command=bad)).predict_many(["fly"])[0]
    assert result["command"] == {"frames": []} and is_failure(result) and result["confidence"] == 0.0


# ---------------------------------------------------------------- a semantic map: groundings beside the frames

def _entity(atom, kind, refs, xyz=(0, 0, 0)):
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": dict(zip("xyz", xyz)),
            "contain_ability": False, "support_ability": False}


HOUSE = {"entities": [_entity("mug_1", "Mug", ["mug", "cup"]), _entity("hall_1", "Hall", ["hall", "corridor"], (4, 0, 0)),
                      _entity("lamp_1", "Light", ["lamp", "light"], (9, 9, 0))]}


def test_a_map_adds_groundings_and_leaves_the_frames(nlu_parser):
    import json

    from robocmd.language.semantic_map import SemanticMap
    plain = nlu_parser.parse("grab the mug and walk to the hall")
    assert plain == {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}},
                                {"frame": "Motion", "elements": {"Goal": "to the hall"}}]}
    for semantic_map in (HOUSE, json.dumps(HOUSE), SemanticMap.from_json(HOUSE)):  # object, text, SemanticMap
        grounded = nlu_parser.parse("grab the mug and walk to the hall", semantic_map=semantic_map)
        assert grounded == {**plain, "groundings": [{"Theme": "mug_1"}, {"Goal": "hall_1"}]}
        assert list(grounded) == ["frames", "groundings"]
    # an element the map does not name is left out: no porch in the house
    assert nlu_parser.parse("walk to the porch", HOUSE)["groundings"] == [{}]


def test_without_a_map_the_result_is_byte_identical(nlu_parser):
    texts = ["grab the mug and walk to the hall", "carry me the lamp", "", "hello there"]
    before = [canonical_text(r) for r in nlu_parser.predict_many(texts)]
    assert [canonical_text(r) for r in nlu_parser.predict_many(texts, maps=None)] == before
    assert [canonical_text(r) for r in nlu_parser.predict_many(texts, maps=[None] * 4)] == before
    assert nlu_parser.parse_many(texts) == [r["command"] for r in nlu_parser.predict_many(texts)]
    assert "groundings" not in nlu_parser.parse("carry me the lamp")


def test_maps_go_with_their_texts(nlu_parser):
    other = {"entities": [_entity("hall_9", "Hall", ["hall"])]}
    commands = nlu_parser.parse_many(["walk to the hall", "walk to the hall", "walk to the hall"], [HOUSE, other, None])
    assert [c.get("groundings") for c in commands] == [[{"Goal": "hall_1"}], [{"Goal": "hall_9"}], None]
    with pytest.raises(ValueError, match="2 maps for 1 texts"):
        nlu_parser.predict_many(["walk to the hall"], maps=[HOUSE, HOUSE])


@pytest.mark.parametrize("semantic_map, problem", [
    ({"entities": [{"type": "Mug"}]}, "entities[0]: no 'atom'"),
    ('{"entities": [', "not JSON"),
    ([HOUSE], "not list"),
])
def test_a_malformed_map_is_refused_input_never_an_exception(nlu_parser, semantic_map, problem):
    result = nlu_parser.predict_many(["walk to the hall"], maps=[semantic_map])[0]
    assert result["command"] == {"frames": []} and not is_failure(result)
    (attempt,) = result["attempts"]
    assert attempt["kind"] == "input" and attempt["error"].startswith("semantic map: ") and problem in attempt["error"]


def test_refused_and_empty_commands_with_a_map_get_empty_groundings(nlu_parser):
    assert nlu_parser.parse("", HOUSE) == {"frames": [], "groundings": []}


@pytest.mark.parametrize("text,kind,attempt,cue", [
    ("Don't open the fridge!", "prohibition", "prohibition", "do n't"),
    ("robot, stop following me", "prohibition", "prohibition", "stop following"),
    ("I already closed the window.", "report", "abstain", "i already closed"),
    ("Who moved my keys?", "question", "abstain", "who moved"),
    ("carrying boxes upstairs is hard work", "mention", "abstain", "carrying"),
])
def test_a_sentence_that_does_not_ask_never_reaches_the_method(monkeypatch, text, kind, attempt, cue):
    method = Echo()
    result = make(monkeypatch, method).predict_many([text])[0]
    assert method.seen == [] and result["command"] == {"frames": []} and result["confidence"] == 1.0
    assert result["speech_act"] == kind and not is_failure(result)
    assert result["attempts"] == [{"kind": attempt, "output": None, "error": result["attempts"][0]["error"]}]
    assert result["attempts"][0]["error"].startswith(f"{kind}: '{cue}'")


def test_commands_beside_the_speech_acts_still_reach_the_method(monkeypatch):
    method = Echo()
    texts = ["stop the tap", "robot why don't you go around and search for my hat", "I'm hungry, go to the kitchen"]
    results = make(monkeypatch, method).predict_many(texts)
    assert method.seen == ["stop the tap", "why do n't you go around and search for my hat",
                           "i 'm hungry go to the kitchen"]
    assert all(r["command"] == GO for r in results)
    off = Echo()
    make(monkeypatch, off, speech_act=False).predict_many(["don't open the fridge"])
    assert off.seen == ["do n't open the fridge"]


def test_the_default_method_is_guided_and_it_asks_for_its_adapter(tmp_path):
    """The CV's most exact method is the default (docs/methods.md, "Which method to run"); without the decoder's adapter
    it says what to pass rather than decode with the bare base model."""
    from robocmd.parser import DEFAULT_METHOD

    assert DEFAULT_METHOD == "guided" and CommandParser.__init__.__defaults__[0] == "guided"
    with pytest.raises(ValueError, match="adapter"):
        CommandParser(lexicon=str(tmp_path / "lexicon.json"))
