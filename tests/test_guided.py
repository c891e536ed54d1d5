"""The guided method around stand-in methods (no model here): the grammar's parse as the draft, the surer answer."""

from __future__ import annotations

import pytest

from robocmd.guided import GuidedMethod, drops_a_frame, extends, side_confidence
from robocmd.language.command import canonical_text
from robocmd.language.results import is_failure
from robocmd.llm.methods import LLMOptions

GO = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}
TAKE = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}}]}
NONE = {"frames": []}


def result(command, confidence, kind="grammar", failed=False):
    attempts = [{"kind": kind, "output": canonical_text(command), "error": None}]
    if failed:
        attempts.append({"kind": "fallback", "output": None, "error": "no parse"})
    return {"output": canonical_text(command), "command": command, "attempts": attempts, "confidence": confidence}


class Stub:
    """A method answering fixed results; a decoder also records the drafts it was given."""

    def __init__(self, results):
        self.results, self.drafts, self.options = results, None, LLMOptions()

    def predict_many(self, sentences, drafts=None):
        self.drafts = drafts
        return self.results


def run(grammar, llm, grammar_power=2.0, llm_power=1.0):
    decoder = Stub([llm])
    out = GuidedMethod(Stub([grammar]), decoder, grammar_power, llm_power).predict_many(["x"])[0]
    return out, decoder


def test_the_surer_answer_wins_on_the_calibrated_scale():
    """grammar 0.9 ** 2 = 0.81 against constrained 0.7: the grammar; grammar 0.8 ** 2 = 0.64 against 0.7: the LLM.
    A disagreement halves the winner's confidence: 0.81 / 2, 0.7 / 2."""
    out, _ = run(result(GO, 0.9), result(TAKE, 0.7, "constrained"))
    assert out["command"] == GO and out["confidence"] == pytest.approx(0.405)
    assert out["attempts"][-1]["chose"] == "grammar_nlu" and not out["attempts"][-1]["agree"]
    out, _ = run(result(GO, 0.8), result(TAKE, 0.7, "constrained"))
    assert out["command"] == TAKE and out["confidence"] == pytest.approx(0.35)


def test_agreement_gives_the_mean_of_the_two_confidences():
    """grammar 0.5 ** 2 = 0.25 and constrained 0.6 agree: (0.25 + 0.6) / 2."""
    out, _ = run(result(GO, 0.5), result(GO, 0.6, "constrained"))
    assert out["command"] == GO and out["confidence"] == pytest.approx(0.425) and out["attempts"][-1]["agree"]


def test_the_grammar_parse_is_the_decoders_draft():
    _, decoder = run(result(GO, 0.5), result(GO, 0.6, "constrained"))
    assert decoder.drafts == [canonical_text(GO)]


def test_a_grammar_no_parse_is_not_a_failure_of_guided():
    """grammar_nlu failed (fallback, confidence 0): the LLM's answer, and guided did not fail."""
    out, _ = run(result(NONE, 0.0, failed=True), result(TAKE, 0.4, "constrained"))
    assert out["command"] == TAKE and not is_failure(out)
    assert [a["kind"] for a in out["attempts"]] == ["grammar_nlu", "constrained", "select"]


def test_a_confident_abstention_can_overrule_an_unsure_action():
    """"how are you": the grammar abstains at 0.95 ** 2 = 0.9025, the LLM acts at 0.6: no frames."""
    out, _ = run(result(NONE, 0.95, "abstain"), result(TAKE, 0.6, "constrained"))
    assert out["command"] == NONE


def test_calibrated_confidence_known_answers():
    assert side_confidence(result(GO, 0.5), 2.0) == 0.25
    assert side_confidence(result(GO, 0.9, failed=True), 1.0) == 0.0
    assert side_confidence(result(GO, None), 2.0) == 0.0
    with pytest.raises(ValueError, match="powers must be > 0"):
        GuidedMethod(None, None, 0.0, 1.0)


def test_with_a_map_the_reading_the_map_bears_out_wins_and_confidence_breaks_ties():
    """The mug is on the table: "the mug on the table" is one Theme (fit +1), a Goal "on the table" is where
    the mug already is (fit -1). The LLM is surer, but the map decides; without a map the confidences do."""
    from test_nlu_map import HOUSE

    whole = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}}]}
    split = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Goal": "on the table"}}]}

    def guided(maps):
        method = GuidedMethod(Stub([result(whole, 0.5)]), Stub([result(split, 0.9, "constrained")]), 1.0, 1.0)
        return method.predict_many(["take the mug on the table"], maps)[0]

    with_map, without = guided([HOUSE]), guided(None)
    assert with_map["command"] == whole and with_map["attempts"][-1]["map_fit"] == {"grammar_nlu": 1, "constrained": -1}
    assert with_map["confidence"] == pytest.approx(0.25)  # the chosen answer's own, halved: the two disagreed
    assert without["command"] == split and "map_fit" not in without["attempts"][-1]
    # a map that names nothing of the command gives no evidence: the confidences decide
    elsewhere = {"entities": [e for e in HOUSE["entities"] if e["atom"] == "couch_1"]}
    assert guided([elsewhere])["command"] == split


def test_the_map_compares_only_answers_with_as_many_frames():
    """The fit is a sum over frames: the LLM's two frames (the mug on the table +1, a Source near it +1) against
    the grammar's one (+1) is no evidence, so the surer grammar wins; with one frame each, the map decides."""
    from test_nlu_map import HOUSE

    one = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}}]}
    two = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}},
                      {"frame": "Taking", "elements": {"Theme": "the mug", "Source": "from the table"}}]}
    method = GuidedMethod(Stub([result(one, 0.9)]), Stub([result(two, 0.5, "constrained")]), 1.0, 1.0)
    out = method.predict_many(["take the mug on the table"], [HOUSE])[0]
    assert out["command"] == one and "map_fit" not in out["attempts"][-1]


def test_with_a_map_a_description_of_its_things_is_a_command_though_the_decoder_said_none():
    """"the mug is on the table": the decoder answers no command, surer than the grammar's Being_located; HuRIC
    annotates a statement about the surroundings as a command, so with a map that holds the mug, the description
    wins. Not without a map, not where the map holds nothing it names, and not for an action's frame."""
    from test_nlu_map import HOUSE

    located = {"frames": [{"frame": "Being_located", "elements": {"Theme": "the mug", "Location": "on the table"}}]}
    birthday = {"frames": [{"frame": "Being_located", "elements": {"Theme": "my birthday", "Location": "in june"}}]}

    def guided(parse, maps):
        method = GuidedMethod(Stub([result(parse, 0.5)]), Stub([result(NONE, 0.9, "constrained")]), 1.0, 1.0)
        return method.predict_many(["x"], maps)[0]["command"]

    assert guided(located, [HOUSE]) == located
    assert guided(located, None) == NONE
    assert guided(birthday, [HOUSE]) == NONE
    assert guided(TAKE, [HOUSE]) == NONE  # an action: the surer "no" stands ("the mug" is on the map)


GO_QUICKLY = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen", "Manner": "quickly"}}]}


def test_the_whole_parse_wins_where_the_decoder_dropped_words_it_reads():
    """"go quickly to the kitchen": the decoder (0.9) left out "quickly", the grammar's whole parse (0.5 ** 2) read it;
    the grammar's. A partial parse (an error on its attempt) or a parse that drops a word of the reply does not."""
    out, _ = run(result(GO_QUICKLY, 0.5), result(GO, 0.9, "constrained"))
    assert out["command"] == GO_QUICKLY and out["attempts"][-1]["chose"] == "grammar_nlu"
    partial = result(GO_QUICKLY, 0.5)
    partial["attempts"][0]["error"] = "parsed only words 1..4 of 5"
    assert run(partial, result(GO, 0.9, "constrained"))[0]["command"] == GO
    assert run(result(GO, 0.5), result(GO_QUICKLY, 0.9, "constrained"))[0]["command"] == GO_QUICKLY


@pytest.mark.parametrize("longer, shorter, expected", [
    (GO_QUICKLY, GO, True),                                                            # an element more
    ({"frames": [{"frame": "Motion", "elements": {"Goal": "straight to the kitchen"}}]}, GO, True),  # a value grown
    (GO, GO, False),                                                                   # nothing more
    (GO, GO_QUICKLY, False),                                                           # fewer elements
    ({"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchenette"}}]}, GO, False),  # not whole words
    ({"frames": [{"frame": "Arriving", "elements": {"Goal": "to the kitchen", "Manner": "quickly"}}]}, GO, False),
    (GO_QUICKLY, NONE, False),                                                         # the reply has no frames
    ({"frames": [*GO["frames"], *TAKE["frames"]]}, GO, False),                         # a frame more
])
def test_extends(longer, shorter, expected):
    assert extends(longer, shorter) is expected


def test_the_grammars_frames_stand_where_it_read_words_by_their_meaning():
    """"escort the visitor to the porch" with "escort" read by its FrameNet unit: the decoder (0.9), trained on the
    same commands, reads it as Motion; the grammar's Cotheme stands. Its elements the decoder may still correct, and
    a slip of the keys is no new word."""
    cotheme = {"frames": [{"frame": "Cotheme", "elements": {"Cotheme": "the visitor", "Goal": "to the porch"}}]}
    motion = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the porch"}}]}
    grammar = result(cotheme, 0.5)
    grammar["attempts"][0]["reworded"] = [{"said": "escort", "read_as": "follow", "how": "FrameNet: a lexical unit of Cotheme"}]
    assert run(grammar, result(motion, 0.9, "constrained"))[0]["command"] == cotheme
    fixed = {"frames": [{"frame": "Cotheme", "elements": {"Cotheme": "the visitor", "Goal": "to the back porch"}}]}
    assert run(grammar, result(fixed, 0.9, "constrained"))[0]["command"] == fixed
    slip = result(cotheme, 0.5)
    slip["attempts"][0]["reworded"] = [{"said": "porhc", "read_as": "porch", "how": "one slip from a word the lexicon knows"}]
    assert run(slip, result(motion, 0.9, "constrained"))[0]["command"] == motion


def test_the_grammars_parse_wins_where_the_decoder_dropped_one_of_its_frames():
    """"walk to the kitchen and take the mug": the decoder (0.9) kept the Motion and dropped the Taking; the grammar
    (0.5 ** 2) read both. A decoder that says "no command" at all, or reads a frame the grammar lacks, is not this."""
    both = {"frames": [*GO["frames"], *TAKE["frames"]]}
    out, _ = run(result(both, 0.5), result(GO, 0.9, "constrained"))
    assert out["command"] == both and out["attempts"][-1]["chose"] == "grammar_nlu"
    assert run(result(both, 0.5), result(NONE, 0.9, "constrained"))[0]["command"] == NONE
    bring = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug"}}]}
    assert run(result(both, 0.5), result(bring, 0.9, "constrained"))[0]["command"] == bring


@pytest.mark.parametrize("reply, parse, expected", [
    (GO, {"frames": [*GO["frames"], *TAKE["frames"]]}, True),
    (GO, GO, False),                                            # as many frames
    (NONE, GO, False),                                          # no command: the decoder's to say
    ({"frames": [*GO["frames"], *GO["frames"]]}, {"frames": [*GO["frames"], *TAKE["frames"], *TAKE["frames"]]}, False),
])
def test_drops_a_frame(reply, parse, expected):
    assert drops_a_frame(reply, parse) is expected
