"""Act or ask, form "threshold" (issue 48): above the threshold the robot acts; below it, it offers the best reading
to confirm, both of guided's sides to choose from, or asks to say it again. A reading that leaves content words out
is never acted on; a pronoun of no antecedent is a question; words that hold no noun are no referent."""

from __future__ import annotations

from test_clarify import KITCHEN
from test_policy import BRING, NONE, TAKE, guided_result

from robocmd.grounding.question import settle
from robocmd.policy import ActOrAsk, apply, take_any_answer, threshold_decision
from robocmd.reading_words import left_out, unresolved_pronouns

POLICY = ActOrAsk(enabled=True, threshold=0.6, form="threshold", offer_min=0.3)


def test_above_the_threshold_it_acts_below_it_asks():
    assert threshold_decision(guided_result(BRING, 0.9, BRING, 0.9, BRING, 0.9), POLICY)[0] == "act"
    verdict, offered = threshold_decision(guided_result(BRING, 0.5, BRING, 0.5, BRING, 0.5), POLICY)
    assert verdict == "confirm" and [o["command"] for o in offered] == [BRING]


def test_the_verifiers_score_replaces_the_confidence():
    result = guided_result(BRING, 0.9, BRING, 0.9, BRING, 0.9)
    assert threshold_decision(result, POLICY, score=0.2)[0] == "confirm"
    assert threshold_decision(guided_result(BRING, 0.1, BRING, 0.1), POLICY, score=0.7)[0] == "act"


def test_two_sides_that_disagree_and_pass_the_lower_bar_are_both_offered():
    verdict, offered = threshold_decision(guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.4), POLICY)
    assert verdict == "choose" and [o["command"] for o in offered] == [BRING, TAKE]
    # the other side below the bar: the best to confirm, the other one kept for a "no"
    verdict, offered = threshold_decision(guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.2), POLICY)
    assert verdict == "confirm" and [o["command"] for o in offered] == [BRING, TAKE]


def test_no_offers_the_next_reading_then_asks_again_and_yes_acts():
    asked = apply(guided_result(BRING, 0.5, BRING, 0.5, TAKE, 0.2), POLICY)
    assert asked["executable"] is False and asked["clarification"]["question"] == "Should I bring the book to the kitchen?"
    second = take_any_answer(asked, "no")
    assert second["clarification"]["readings"][0]["command"] == TAKE and second["executable"] is False
    assert take_any_answer(second, "no")["clarification"]["reason"] == "repeat"
    done = take_any_answer(second, "yes")
    assert done["executable"] is True and done["command"] == TAKE


def test_a_non_command_is_never_questioned():
    result = guided_result(NONE, 0.1, NONE, 0.1, TAKE, 0.9)
    assert threshold_decision(result, POLICY)[0] == "none" and apply(result, POLICY) == result


def test_a_reading_that_leaves_content_words_out_is_never_acted_on():
    sentence = "bring the mug slowly and carefully to the kitchen"
    short = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Manner": "slowly"}}]}
    assert left_out(short, sentence) == ["carefully", "kitchen"]
    result = guided_result(short, 0.99, short, 0.99, short, 0.99, sentence=sentence)
    assert threshold_decision(result, POLICY)[0] == "confirm"
    whole = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Manner": "slowly and carefully",
                                                           "Goal": "to the kitchen"}}]}
    assert left_out(whole, sentence) == []


PUT = {"frames": [{"frame": "Placing", "elements": {"Theme": "it", "Goal": "on the table"}}]}


def _with_map(command, sentence):
    return {**guided_result(command, 0.95, command, 0.95, command, 0.95, sentence=sentence),
            **settle(command, sentence, KITCHEN)}


def test_a_pronoun_of_no_antecedent_is_asked_about_and_the_answer_grounds_it():
    result = _with_map(PUT, "put it on the table")
    assert unresolved_pronouns(PUT, result["references"], "put it on the table") == [(0, "Theme", 0, "it")]
    asked = apply(result, POLICY)
    assert asked["executable"] is False and asked["clarification"]["question"] == "What should I put on the table?"
    answered = take_any_answer(asked, "the mug in the sink", KITCHEN)
    assert answered["command"]["frames"][0]["elements"]["Theme"] == "the mug in the sink"
    assert answered["command"]["groundings"][0]["Theme"] == "mug_1" and answered["executable"] is True


def test_the_callers_referent_is_what_the_pronoun_stands_for():
    done = apply(_with_map(PUT, "put it on the table"), POLICY, referent="mug_2")
    assert done["clarification"] is None and done["command"]["groundings"][0]["Theme"] == "mug_2"
    assert done["policy"] == "act"


def test_a_pronoun_with_an_antecedent_is_no_question():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the box"}},
                          {"frame": "Bringing", "elements": {"Theme": "it", "Goal": "to the kitchen"}}]}
    assert unresolved_pronouns(command, [], "take the box and bring it to the kitchen") == []


def test_words_that_hold_no_noun_are_no_referent():
    command = {"frames": [{"frame": "Bringing", "elements": {"Agent": "maybe possibly", "Theme": "the box in the "
                                                                                                "kitchen"}}]}
    grounded = settle(command, "could you maybe possibly bring the box in the kitchen", KITCHEN)
    assert [r["value"] for r in grounded["references"]] == ["the box in the kitchen"]


def test_the_stage_counts_acted_right_and_asked_as_a_robot_would():
    """stages/act_or_ask.py's figures on three made-up results: one acted right, one acted wrong, one confirmed."""
    import sys

    from conftest import ROOT
    sys.path.insert(0, str(ROOT / "stages"))
    from act_or_ask import command_figures, noncommand_figures

    records = [{"command": BRING, "frames": []}, {"command": BRING, "frames": []}, {"command": TAKE, "frames": []}]
    results = [{"command": BRING, "policy": "act"}, {"command": TAKE, "policy": "act"},
               {"command": BRING, "policy": "confirm", "clarification": {"readings": [{"command": TAKE}]}}]
    figures = command_figures(records, results)
    assert figures["acted"] == 2 and figures["acted_right"] == 0.5 and figures["help_rate"] == round(1 / 3, 4)
    assert figures["success"] == round(2 / 3, 4)   # the first acted right, the third offered right
    others = noncommand_figures([{"category": "prohibition"}, {"category": "greeting_thanks"}],
                                [{"command": NONE}, {"command": BRING, "policy": "confirm"}])
    assert others == {"commands": 2, "acted": 0, "asked": 1, "prohibitions": 1, "prohibitions_asked": 0,
                      "prohibitions_acted": 0}


def test_a_thing_the_map_lacks_is_still_asked_about_whatever_its_word():
    """A word WordNet does not know may be a name ("the smartphone"), and "-ly" nouns name things ("the jelly")."""
    for value in ("the smartphone", "the jelly"):
        command = {"frames": [{"frame": "Taking", "elements": {"Theme": value}}]}
        grounded = settle(command, f"take {value}", KITCHEN)
        assert [r["status"] for r in grounded["references"]] == ["absent"], value
        assert grounded["clarification"]["reason"] == "absent"
