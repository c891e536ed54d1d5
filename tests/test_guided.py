"""The guided method around stand-in methods (no model here): the grammar's parse as the draft, the surer answer."""

from __future__ import annotations

import pytest

from robocmd.guided import GuidedMethod, side_confidence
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


# ---------------------------------------------------------------- reranking where the two sides disagree

class Readings(Stub):
    """A grammar side with n-best readings: (command, score) pairs, the first its parse."""

    def __init__(self, readings, confidence=0.5):
        super().__init__([result(readings[0][0], confidence)])
        self.readings = readings

    def nbest(self, sentence, semantic_map=None, n=8):
        return self.readings[:n]


class Scorer(Stub):
    """A decoder whose log-probabilities of replies are fixed per reply text; records what it scored."""

    def __init__(self, reply, logps):
        super().__init__([reply])
        self.logps, self.scored = logps, []

    def score(self, sentences, replies):
        self.scored += replies
        return [self.logps[r] for r in replies]


BRING = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Goal": "to the kitchen"}}]}


def test_rerank_weighs_the_llm_and_the_grammar_over_every_candidate():
    """Readings GO (score -1.0) and TAKE (-1.5); the LLM answered BRING, which the grammar did not read, so it
    scores as the last reading. Log-probabilities GO -5, TAKE -1, BRING -2: GO -5 + 0 = -5, TAKE -1 - 0.5 = -1.5,
    BRING -2 - 0.5 = -2.5, so TAKE, the grammar's second reading, wins, with half the lower side's confidence."""
    from robocmd.guided import Rerank

    logps = {canonical_text(GO): -5.0, canonical_text(TAKE): -1.0, canonical_text(BRING): -2.0}
    decoder = Scorer(result(BRING, 0.8, "constrained"), logps)
    method = GuidedMethod(Readings([(GO, -1.0), (TAKE, -1.5)], 0.9), decoder, 1.0, 1.0, Rerank(grammar_weight=1.0))
    out = method.predict_many(["x"])[0]
    assert out["command"] == TAKE and out["confidence"] == pytest.approx(0.4)
    assert out["attempts"][-1]["chose"] == "grammar_nlu" and out["attempts"][-1]["rerank"][canonical_text(TAKE)] == -1.5
    # a heavier grammar weight keeps the grammar's best reading: GO -5, TAKE -1 - 5 = -6, BRING -2 - 5 = -7
    decoder.scored = []
    method.rerank = Rerank(grammar_weight=10.0)
    assert method.predict_many(["x"])[0]["command"] == GO
    assert sorted(decoder.scored) == sorted(logps)


def test_rerank_leaves_agreement_and_abstention_alone():
    """Nothing is scored where the two agree, or where one side gives no frames (a non-command stays refused)."""
    from robocmd.guided import Rerank

    agree = GuidedMethod(Readings([(GO, -1.0), (TAKE, -2.0)]), Scorer(result(GO, 0.6, "constrained"), {}),
                         1.0, 1.0, Rerank())
    assert agree.predict_many(["x"])[0]["command"] == GO and agree.decoder.scored == []
    refuse = GuidedMethod(Readings([(NONE, 0.0)], 0.9), Scorer(result(TAKE, 0.1, "constrained"), {}), 1.0, 1.0, Rerank())
    out = refuse.predict_many(["x"])[0]
    assert out["command"] == NONE and refuse.decoder.scored == []


def test_rerank_fit_weight_reads_the_map():
    """The mug is on the table: with the map, the one-Theme reading (fit +1) beats the LLM's split (fit -1),
    though the LLM finds the split likelier; without a map, the LLM's likelier answer wins."""
    from test_nlu_map import HOUSE

    from robocmd.guided import Rerank

    whole = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}}]}
    split = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Goal": "on the table"}}]}
    logps = {canonical_text(whole): -3.0, canonical_text(split): -1.0}

    def guided(maps):
        method = GuidedMethod(Readings([(whole, -1.0)]), Scorer(result(split, 0.9, "constrained"), logps),
                              1.0, 1.0, Rerank(fit_weight=4.0))
        return method.predict_many(["take the mug on the table"], maps)[0]["command"]

    assert guided([HOUSE]) == whole and guided(None) == split


@pytest.mark.parametrize("bad", [{"readings": 0}, {"grammar_weight": -1.0}, {"fit_weight": -0.5}])
def test_rerank_rejects_bad_settings(bad):
    from robocmd.guided import Rerank

    with pytest.raises(ValueError, match="guided.rerank"):
        Rerank(**bad)
