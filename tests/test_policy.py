"""Act or ask (robocmd/policy.py): the reading set of a result, the verdict, the question, the answer taken, and
the risk-controlling threshold's known answer. Made-up commands, results shaped as guided's."""

from __future__ import annotations

import pytest

from robocmd.language.command import canonical_text
from robocmd.policy import ActOrAsk, apply, decision, readings, risk_threshold, take_any_answer, take_answer

BRING = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}]}
TAKE = {"frames": [{"frame": "Taking", "elements": {"Theme": "the book to the kitchen"}}]}
PLACE = {"frames": [{"frame": "Placing", "elements": {"Theme": "the book", "Goal": "in the kitchen"}}]}
NONE = {"frames": []}


def guided_result(answer, confidence, grammar=None, grammar_confidence=0.0, decoder=None, decoder_confidence=0.0,
                  alternatives=(), sentence="bring the book to the kitchen"):
    """A result as robocmd.guided writes its trace: the grammar's side (with its other readings), the decoder's."""
    attempts = [{"kind": "grammar_nlu", "output": canonical_text(grammar or answer), "error": None,
                 "confidence": grammar_confidence,
                 "alternatives": [{"output": canonical_text(c), "confidence": s} for c, s in alternatives]}]
    if decoder is not None:
        attempts.append({"kind": "constrained", "output": canonical_text(decoder), "error": None})
    attempts.append({"kind": "select", "output": canonical_text(answer), "error": None,
                     "confidences": {"grammar_nlu": grammar_confidence, "constrained": decoder_confidence}})
    return {"output": canonical_text(answer), "command": answer, "confidence": confidence, "attempts": attempts,
            "normalized": sentence}


POLICY = ActOrAsk(enabled=True, threshold=0.3, form="reading_sets")


def test_readings_merge_the_sources_on_one_scale():
    """The answer's frames from three sources: the highest score; the others as their sources gave them."""
    result = guided_result(BRING, 0.6, BRING, 0.8, TAKE, 0.4, alternatives=[(PLACE, 0.1), (TAKE, 0.2)])
    found = readings(result)
    assert [(canonical_text(r["command"]), r["score"]) for r in found] == [
        (canonical_text(BRING), 0.8), (canonical_text(TAKE), 0.4), (canonical_text(PLACE), 0.1)]
    assert found[0]["sources"] == ["answer", "grammar_nlu"]


@pytest.mark.parametrize("result, verdict", [
    (guided_result(BRING, 0.9, BRING, 0.9, BRING, 0.9), "act"),                         # one reading kept
    (guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.4), "choose"),                       # two kept
    (guided_result(BRING, 0.2, BRING, 0.2, TAKE, 0.1), "repeat"),                       # none reaches 0.3
    (guided_result(BRING, 0.5, BRING, 0.5, NONE, 0.6), "confirm"),                      # the decoder says no command
    (guided_result(NONE, 0.9, NONE, 0.9, TAKE, 0.5), "none"),                           # a non-command: never asked
    (guided_result(BRING, 0.2, BRING, 0.2, TAKE, 0.5), "confirm"),                      # only the other reading kept
])
def test_the_verdict(result, verdict):
    assert decision(result, POLICY) == verdict


def test_a_question_offers_at_most_three_readings_in_plain_words_and_defers_the_referent_question():
    result = guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.45, alternatives=[(PLACE, 0.4),
                                                                            ({"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}, 0.35)])
    result["clarification"] = {"reason": "ambiguous", "question": "Which book do you mean?"}
    asked = apply(result, POLICY)
    assert asked["executable"] is False and asked["policy"] == "choose"
    assert [r["command"] for r in asked["clarification"]["readings"]] == [BRING, TAKE, PLACE]
    assert asked["clarification"]["question"] == ("Should I bring the book to the kitchen, grab the book to the "
                                                  "kitchen, or put the book in the kitchen?")
    assert asked["clarification_after"]["question"] == "Which book do you mean?"


def test_a_reading_that_leaves_a_noun_unread_scores_less():
    """"bring the mug slowly and carefully to the kitchen" read without its Goal: "kitchen" unread, half the score."""
    short = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Manner": "slowly and carefully"}}]}
    whole = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Manner": "slowly and carefully",
                                                           "Goal": "to the kitchen"}}]}
    result = guided_result(short, 0.8, whole, 0.5, short, 0.8, sentence="bring the mug slowly and carefully to the kitchen")
    assert [(r["command"], r["score"]) for r in readings(result)] == [(whole, 0.5), (short, 0.4)]


def test_off_or_without_a_threshold_nothing_changes():
    result = guided_result(BRING, 0.2, BRING, 0.2, TAKE, 0.1)
    for policy in (ActOrAsk(), ActOrAsk(enabled=True), ActOrAsk(enabled=False, threshold=0.3)):
        assert apply(result, policy) == result


def test_a_reading_whose_agent_names_nothing_is_not_offered():
    """"could you maybe possibly bring the mug": an Agent "maybe possibly" holds no noun."""
    odd = {"frames": [{"frame": "Bringing", "elements": {"Agent": "maybe possibly", "Theme": "the mug"}}]}
    plain = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug"}}]}
    result = guided_result(odd, 0.5, odd, 0.5, plain, 0.45, sentence="could you maybe possibly bring the mug")
    asked = apply(result, POLICY)
    assert [r["command"] for r in asked["clarification"]["readings"]] == [plain]
    assert asked["clarification"]["question"] == "Should I bring the mug?"


def test_the_answer_is_taken():
    asked = apply(guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.4), POLICY)
    assert take_answer(asked, "the second one")["command"] == TAKE
    assert take_answer(asked, "bring it")["command"] == BRING
    settled = take_answer(asked, "the first", settle=lambda command: {"executable": False, "references": []})
    assert settled["command"] == BRING and settled["executable"] is False   # the grounding's verdict stands
    cancelled = take_answer(asked, "never mind")
    assert cancelled["command"] == NONE and cancelled["cancelled"] and not cancelled["executable"]
    again = take_answer(asked, "hmm")
    assert again["clarification"]["asked"] == 2 and again["clarification"]["question"].startswith("I did not get")
    assert take_answer(asked, None)["clarification"]["asked"] == 2   # never raises


def test_confirm_takes_yes_and_repeat_takes_a_new_command():
    confirm = apply(guided_result(BRING, 0.5, BRING, 0.5, NONE, 0.6), POLICY)
    assert confirm["clarification"]["question"] == "Should I bring the book to the kitchen?"
    assert take_answer(confirm, "yes")["command"] == BRING
    repeat = apply(guided_result(BRING, 0.2, BRING, 0.2, TAKE, 0.1), POLICY)
    assert repeat["clarification"]["reason"] == "repeat"
    new = take_any_answer(repeat, "bring the book to the kitchen", reparse=lambda words: {"command": BRING})
    assert new["command"] == BRING and new["answers"][-1]["kind"] == "repeated"
    assert "parse the new words" in take_any_answer(repeat, "bring the book")["error"]


def test_risk_threshold_known_answers():
    """(t, acted, wrong, asked): at epsilon 0.1, t 0.5 has (1 + 1) / (19 + 1) = 0.1 and asks 1, t 0.7 (0 + 1) / 16
    and asks 5: 0.5 asks least. At 0.07 only 0.7 qualifies (1 / 16 = 0.0625); at 0.05 none does."""
    curve = [(0.3, 20, 3, 0), (0.5, 19, 1, 1), (0.7, 15, 0, 5)]
    assert risk_threshold(curve, 0.1) == 0.5
    assert risk_threshold(curve, 0.07) == 0.7
    assert risk_threshold(curve, 0.05) is None
    with pytest.raises(ValueError):
        risk_threshold(curve, 0.0)


def test_settings_are_checked():
    with pytest.raises(ValueError, match="unknown key"):
        ActOrAsk.of({"treshold": 0.5})
    with pytest.raises(ValueError, match="between 0 and 1"):
        ActOrAsk.of({"enabled": True, "threshold": 2})


def test_every_policy_result_fits_the_clarification_schema():
    import json

    from fixtures.json_schema import accepts

    from robocmd.language.command import GRAMMARS_DIR

    schema = json.loads((GRAMMARS_DIR / "clarification.schema.json").read_text(encoding="utf-8"))
    base = {"references": [], "clarification": None, "executable": True}
    for result in (guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.4), guided_result(BRING, 0.2, BRING, 0.2, TAKE, 0.1),
                   guided_result(BRING, 0.5, BRING, 0.5, NONE, 0.6)):
        asked = apply({**result, **base}, POLICY)
        for answered in (asked, take_answer(asked, "the first"), take_answer(asked, "cancel"),
                         take_answer(asked, "what")):
            assert accepts(answered, schema), answered
