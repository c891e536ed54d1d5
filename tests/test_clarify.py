"""Ask, don't guess (issue 28): grounding statuses, the question, and the answer taken (robocmd.grounding.question)."""

from __future__ import annotations

import json

import pytest
from fixtures.json_schema import accepts

from robocmd.grounding.question import absent_question, clarify, settle, which_question
from robocmd.language.command import GRAMMARS_DIR, is_valid
from robocmd.language.semantic_map import SemanticMap

SCHEMA = json.loads((GRAMMARS_DIR / "clarification.schema.json").read_text(encoding="utf-8"))


def entity(atom, kind, refs, x, y, support=False, contain=False) -> dict:
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": 0},
            "contain_ability": contain, "support_ability": support}


# two mugs, one in the sink, one on the table; a kitchen and a living room; the robot nearer the table's mug
KITCHEN = SemanticMap.from_json({"entities": [
    entity("mug_1", "Mug", ["mug"], 1, 1), entity("mug_2", "Mug", ["mug", "coffee mug"], 20, 20),
    entity("sink_1", "Sink", ["sink"], 1, 2, contain=True), entity("table_1", "Table", ["table"], 20, 21, support=True),
    entity("kitchen_1", "Kitchen", ["kitchen"], 0, 0), entity("livingroom_1", "LivingRoom", ["living room"], 21, 21),
    entity("box_1", "Box", ["box"], 5, 5), entity("box_2", "Box", ["box"], 30, 30),
    entity("shelf_1", "Shelf", ["shelf"], 30, 31, support=True), entity("robot_1", "Robot", ["robot"], 18, 18),
    entity("me_1", "Person", ["me"], 18, 17)]})
TAKE_MUG = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}}]}


def asked(command=TAKE_MUG, sentence="take the mug", semantic_map=KITCHEN) -> dict:
    return {"command": command, "normalized": sentence, "attempts": [], **settle(command, sentence, semantic_map)}


def theme(result: dict, frame: int = 0):
    return result["command"]["groundings"][frame].get("Theme")


def test_an_ambiguous_element_is_not_guessed_and_the_question_names_every_candidate():
    result = asked()
    assert theme(result) is None and result["executable"] is False
    (ref,) = result["references"]
    assert ref["status"] == "ambiguous" and ref["words"] == "mug"
    assert [c["atom"] for c in ref["candidates"]] == ["mug_2", "mug_1"]  # the robot's nearer one first
    question = result["clarification"]["question"]
    assert question == "Which mug do you mean: the coffee mug, or the one in the sink?"
    assert result["clarification"]["frame_name"] == "Taking" and result["clarification"]["reason"] == "ambiguous"


def test_a_unique_referent_is_grounded_and_executable_with_no_question():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug in the sink"}}]}
    result = asked(command, "take the mug in the sink")
    assert theme(result) == "mug_1" and result["executable"] and result["clarification"] is None
    assert result["references"] == [{"frame": 0, "element": "Theme", "index": 0, "value": "the mug in the sink",
                                      "status": "grounded", "atom": "mug_1", "match": {"how": "listed", "words": "mug"}}]


def test_absent_is_told_from_ambiguous_and_says_which_words_found_nothing():
    command = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the banana", "Goal": "here"}}]}
    result = asked(command, "bring the banana here")
    assert [(r["element"], r["status"], r.get("words")) for r in result["references"]] == [("Theme", "absent", "banana")]
    assert result["clarification"]["question"] == "I can't see a banana here. Where is it?" == absent_question("banana")
    assert not result["executable"]


def test_another_element_of_the_frame_picks_one():
    command = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the box", "Source": "from the shelf",
                                                            "Goal": "to the kitchen"}}]}
    result = asked(command, "take the box from the shelf to the kitchen")
    assert theme(result) == "box_2" and result["executable"]


def test_a_pronoun_for_an_ambiguous_thing_is_the_same_question_and_follows_the_answer():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}},
                          {"frame": "Bringing", "elements": {"Theme": "it", "Beneficiary": "to me"}}]}
    result = asked(command, "take the mug and bring it to me")
    assert [r["status"] for r in result["references"]] == ["ambiguous", "ambiguous"]
    assert result["references"][1]["same_as"] == {"frame": 0, "element": "Theme", "index": 0}
    assert result["clarification"]["pending"] == 0  # one question settles both
    after = clarify(result, "the one in the sink", KITCHEN)
    assert [g.get("Theme") for g in after["command"]["groundings"]] == ["mug_1", "mug_1"] and after["executable"]


@pytest.mark.parametrize("answer, atom", [
    ("the one on the table", "mug_2"), ("in the living room", "mug_2"), ("the one in the kitchen", "mug_1"),
    ("the first one", "mug_2"), ("the second", "mug_1"), ("number 2", "mug_1"), ("the last one", "mug_1"),
    ("that one by the sink", "mug_1"), ("this one, near the sink please", "mug_1"), ("the coffee mug", "mug_2"),
    ("I mean the coffee mug", "mug_2"), ("the mug on the table", "mug_2"), ("the table", "mug_2"),
    ("no, the one next to the sink", "mug_1"), ("the closest one", "mug_2"), ("either", "mug_2"),
])
def test_an_answer_is_taken_landmark_room_ordinal_demonstrative_name(answer, atom):
    after = clarify(asked(), answer, KITCHEN)
    assert "error" not in after and theme(after) == atom and after["executable"] and after["clarification"] is None
    assert after["chosen"] == [{"frame": 0, "element": "Theme", "index": 0, "atom": atom}]
    assert after["attempts"][-1]["kind"] == "clarify" and after["answers"][-1]["kind"] == "chosen"


@pytest.mark.parametrize("answer", ["never mind", "Forget it.", "no", "cancel that", "stop", "nevermind, I'll do it",
                                    "no thanks", "don't bother", "I changed my mind"])
def test_a_cancel_never_yields_an_action(answer):
    after = clarify(asked(), answer, KITCHEN)
    assert after["command"] == {"frames": [], "groundings": []} and is_valid(after["command"])
    assert after["cancelled"] is True and after["executable"] is False and after["clarification"] is None


def test_an_answer_that_fits_several_asks_again_with_the_candidates_left():
    three = SemanticMap.from_json({"entities": [*KITCHEN.to_json()["entities"], entity("mug_3", "Mug", ["mug"], 20, 22)]})
    first = asked(semantic_map=three)
    assert len(first["clarification"]["candidates"]) == 3
    again = clarify(first, "the one near the table", three)
    assert not again["executable"] and theme(again) is None
    assert sorted(c["atom"] for c in again["clarification"]["candidates"]) == ["mug_2", "mug_3"]
    assert again["clarification"]["asked"] == 2 and again["answers"][-1]["kind"] == "several"
    done = clarify(again, "the second one", three)
    assert theme(done) == again["clarification"]["candidates"][1]["atom"] and done["executable"]


@pytest.mark.parametrize("answer, note", [("the one near the box", "None of them is near the box."),
                                          ("the one near the giraffe", "I don't know 'giraffe' here."),
                                          ("neither", "None of them"), ("the third one", "There are only 2.")])
def test_an_answer_that_fits_none_says_so_and_keeps_asking(answer, note):
    result = asked()
    after = clarify(result, answer, KITCHEN)
    assert theme(after) is None and not after["executable"]
    assert after["clarification"]["question"].startswith(note)
    assert after["clarification"]["candidates"] == result["clarification"]["candidates"]


@pytest.mark.parametrize("answer", ["", "   ", 42, None, ["the first"], "x" * 2000])
def test_a_malformed_answer_is_an_error_in_the_result_never_an_exception(answer):
    result = asked()
    after = clarify(result, answer, KITCHEN)
    assert after["error"].startswith("clarify: ") and after["clarification"] == result["clarification"]
    assert after["executable"] is False and after["command"] == result["command"]


@pytest.mark.parametrize("result, semantic_map, problem", [
    ({"command": TAKE_MUG, "references": [], "clarification": None, "executable": True}, KITCHEN, "no open clarification"),
    ("not a result", KITCHEN, "not a parser result"),
    (None, KITCHEN, "not a parser result"),
    ("asked", {"entities": [entity("cup_1", "Cup", ["cup"], 0, 0)]}, "is not in this map"),
    ("asked", {"entities": [{"atom": "x"}]}, "semantic map: entities[0]"),
    ("asked", None, "no semantic map"),
])
def test_a_result_without_a_question_or_the_wrong_map_is_an_error_not_a_crash(result, semantic_map, problem):
    result = asked() if result == "asked" else result
    after = clarify(result, "the first one", semantic_map)
    assert problem in after["error"]


def test_an_absent_thing_is_placed_or_renamed_by_the_answer():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the cup"}}]}
    result = asked(command, "take the cup")
    located = clarify(result, "it's on the table", KITCHEN)
    (ref,) = located["references"]
    assert ref["status"] == "located" and ref["near"] == ["table_1"] and located["executable"]
    renamed = clarify(result, "I mean the coffee mug", KITCHEN)
    assert theme(renamed) == "mug_2" and renamed["executable"]
    assert clarify(result, "forget it", KITCHEN)["cancelled"] is True


def test_a_second_question_keeps_the_first_answer():
    command = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Goal": "to the box"}}]}
    first = asked(command, "bring the mug to the box")
    assert first["clarification"]["element"] == "Theme" and first["clarification"]["pending"] == 1
    second = clarify(first, "the coffee mug", KITCHEN)
    assert second["clarification"]["element"] == "Goal" and not second["executable"]
    done = clarify(second, "the one on the shelf", KITCHEN)
    assert done["command"]["groundings"] == [{"Theme": "mug_2", "Goal": "box_2"}] and done["executable"]


def test_which_question_lists_the_candidates_in_order():
    said = which_question("mug", [{"description": "the one near the sink"}, {"description": "the one on the table"},
                                  {"description": "the red mug"}])
    assert said == "Which mug do you mean: the one near the sink, the one on the table, or the red mug?"


# ------------------------------------------------------------ the shape: grammars/clarification.schema.json


def _accepts(value) -> bool:
    return accepts(value, SCHEMA)


def test_every_result_fits_the_schema_and_survives_a_json_round_trip():
    pronoun = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}},
                          {"frame": "Bringing", "elements": {"Theme": "it", "Beneficiary": "to me"}}]}
    first = asked(pronoun, "take the mug and bring it to me")
    results = [first, asked({"frames": [{"frame": "Taking", "elements": {"Theme": "the banana"}}]}, "take the banana")]
    results += [clarify(first, a, KITCHEN) for a in ("the first one", "never mind", "neither", "", "that one")]
    results.append(clarify(results[1], "on the table", KITCHEN))
    for result in results:
        assert _accepts(result), result
        again = json.loads(json.dumps(result))
        assert again == result
    # the round-tripped result takes the answer as the original does
    assert clarify(json.loads(json.dumps(first)), "the second", KITCHEN) == clarify(first, "the second", KITCHEN)
    assert not _accepts({**first, "executable": "no"}) and not _accepts({**first, "clarification": {"question": ""}})
