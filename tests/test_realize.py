"""The realizer (robocmd.language.realize) on made-up commands: every frame of the action list is said, elements in
the command's own words and English order, several frames joined, the question and the confirmation."""

from __future__ import annotations

import json

import pytest
from conftest import ROOT

from robocmd.language.command import load_action_list
from robocmd.language.realize import (
    STATEMENT_FRAMES,
    VERBS,
    confirmation,
    frame_verbs,
    question,
    realize,
    verbs_from_lexicon,
)


def command(*frames: tuple[str, dict]) -> dict:
    return {"frames": [{"frame": name, "elements": elements} for name, elements in frames]}


# made-up values for every element the action list has: a noun phrase, or the preposition that opens it
VALUES = {"Goal": "to the garage", "Source": "from the shelf", "Path": "through the hallway", "Area": "around the desk",
          "Beneficiary": "for grandma", "Recipient": "to grandma", "Manner": "gently", "Direction": "left",
          "Angle": "by 45 degrees", "Speed": "slowly", "Distance": "two metres", "Operational_state": "on",
          "Degree": "halfway", "Location": "under the stool", "Place": "on the porch", "Ground": "the attic",
          "Desired_state": "clean", "Reason": "for the party", "Category": "a workshop",
          "Phenomenon": "at the aquarium",
          "Agent": "you", "Donor": "you", "Inspector": "you", "Perceiver": "you", "Cognizer": "you"}


# where a frame's element is said otherwise: the Theme of a frame of moving is the one who moves, the robot
BY_FRAME = {("Arriving", "Theme"): "you", ("Change_direction", "Theme"): "you", ("Cotheme", "Theme"): "you",
            ("Motion", "Theme"): "you", ("Locating", "Ground"): "in the attic"}


def every_element(frame: str) -> dict:
    return {e: BY_FRAME.get((frame, e)) or VALUES.get(e, f"the {e.lower().replace('_', ' ')}")
            for e in load_action_list().element_rules[frame]}


@pytest.mark.parametrize("frame", load_action_list().frames)
def test_every_frame_of_the_action_list_is_said(frame):
    elements = every_element(frame)
    said = realize(command((frame, elements)))
    assert said and said == " ".join(said.split())
    for element, value in elements.items():
        if value != "you":   # the one addressed: an imperative has no subject
            assert value in said, (element, said)
    if frame not in STATEMENT_FRAMES:
        assert said.split()[0] == VERBS[frame]
        assert not said.startswith(f"{VERBS[frame]} you"), said
    assert confirmation(command((frame, elements))).endswith(".")
    assert question([command((frame, elements))]).endswith("?")


def test_each_verb_is_a_verb_of_its_frame_and_every_action_frame_has_one():
    actions = set(load_action_list().frames)
    assert set(VERBS) | STATEMENT_FRAMES == actions and not set(VERBS) & STATEMENT_FRAMES
    for frame, verb in VERBS.items():
        assert verb in frame_verbs()[frame], (frame, verb)


@pytest.mark.skipif(not (ROOT / "data/lexicon.json").exists(), reason="no data/lexicon.json (dvc repro lexicon)")
def test_the_verb_table_is_the_rule_on_the_training_lexicon():
    lexicon = json.loads((ROOT / "data/lexicon.json").read_text(encoding="utf-8"))
    assert verbs_from_lexicon(lexicon) == VERBS


def test_the_rule_prefers_a_verb_that_names_its_frame_alone():
    lexicon = {"verbs": {"take": {"Bringing": 9, "Taking": 12}, "grab": {"Taking": 4}, "bring": {"Bringing": 20},
                         "turn": {"Change_direction": 2, "Change_operational_state": 9}, "is": {"Being_located": 5}}}
    assert verbs_from_lexicon(lexicon) == {"Bringing": "bring", "Change_direction": "turn",
                                           "Change_operational_state": "turn", "Taking": "grab"}


def test_the_examples_of_the_issue():
    bring = command(("Bringing", {"Theme": "the book", "Goal": "to the kitchen"}))
    take = command(("Taking", {"Theme": "the book that is in the kitchen"}),
                   ("Being_located", {"Theme": "that", "Location": "in the kitchen"}))
    assert realize(bring) == "bring the book to the kitchen"
    assert realize(take) == "grab the book that is in the kitchen"   # the relative clause is said once
    assert question([bring, take]) == ("Should I bring the book to the kitchen, "
                                       "or grab the book that is in the kitchen?")
    assert question([bring]) == "Should I bring the book to the kitchen?"
    assert confirmation(bring) == "I will bring the book to the kitchen."


def test_word_order_receivers_particles_and_the_addressee():
    assert realize(command(("Bringing", {"Agent": "you", "Theme": "my scarf", "Beneficiary": "me"}))) == \
        "bring me my scarf"
    assert realize(command(("Giving", {"Donor": "you", "Recipient": "to the plumber", "Theme": "the wrench"}))) == \
        "give the wrench to the plumber"
    assert realize(command(("Change_operational_state", {"Device": "the heater", "Operational_state": "off"}))) == \
        "switch off the heater"
    assert realize(command(("Change_operational_state", {"Device": "it", "Operational_state": "on"}))) == \
        "switch it on"
    assert realize(command(("Motion", {"Theme": "you", "Goal": "to the balcony", "Manner": "quickly"}))) == \
        "go to the balcony quickly"
    assert realize(command(("Motion", {"Theme": "'s", "Goal": "to the cellar"}))) == "go to the cellar"


def test_values_are_kept_as_said_and_lists_each_said():
    said = realize(command(("Motion", {"Goal": ["to the porch", "in the shed"]})))
    assert said == "go to the porch in the shed"
    assert realize(command(("Arriving", {"Goal": "the pantry"}))) == "enter the pantry"


def test_several_frames_and_statements():
    said = realize(command(("Motion", {"Goal": "to the garage"}), ("Taking", {"Theme": "the drill"}),
                           ("Placing", {"Theme": "it", "Goal": "on the bench"})))
    assert said == "go to the garage and then grab the drill and then put it on the bench"
    assert realize(command(("Being_located", {"Theme": "the ladder", "Location": "behind the shed"}))) == \
        "the ladder is behind the shed"
    assert realize(command(("Being_located", {"Theme": "three stools", "Location": "in the attic"}))) == \
        "three stools are in the attic"
    assert realize(command(("Being_located", {"Theme": "a piano with a bench"}))) == "there is a piano with a bench"
    assert realize(command(("Being_in_category", {"Item": "this", "Category": "a laundry room"}))) == \
        "this is a laundry room"
    mixed = command(("Being_located", {"Theme": "a torch", "Location": "in the drawer"}),
                    ("Bringing", {"Agent": "you", "Theme": "it", "Goal": "here"}))
    assert realize(mixed) == "a torch is in the drawer, bring it here"
    assert confirmation(mixed) == "Understood: a torch is in the drawer. I will bring it here."


def test_a_relative_clause_not_said_yet_goes_after_the_object():
    said = realize(command(("Bringing", {"Theme": "the kettle", "Goal": "to the sink"}),
                           ("Being_located", {"Theme": "that", "Location": "on the stove"})))
    assert said == "bring the kettle that is on the stove to the sink"
    inside = command(("Being_in_category", {"Item": "this", "Category": "a study where the desk is by the window"}),
                     ("Being_located", {"Theme": "the desk", "Location": "by the window"}))
    assert realize(inside) == "this is a study where the desk is by the window"


def test_the_robot_voice_turns_persons_round():
    jacket = command(("Bringing", {"Agent": "you", "Theme": "my umbrella", "Beneficiary": "me"}))
    follow = command(("Cotheme", {"Theme": "you", "Cotheme": "me", "Goal": "to your charger"}))
    assert confirmation(jacket) == "I will bring you your umbrella."
    assert confirmation(follow) == "I will follow you to my charger."
    assert question([command(("Being_located", {"Theme": "you", "Location": "in the hall"}))]) == \
        "Do you mean that I am in the hall?"


def test_three_readings_and_none():
    readings = [command(("Bringing", {"Theme": "the vase", "Goal": "to the porch"})),
                command(("Taking", {"Theme": "the vase to the porch"})),
                {"command": command(("Placing", {"Theme": "the vase", "Goal": "to the porch"}))}]
    assert question(readings) == ("Should I bring the vase to the porch, grab the vase to the porch, "
                                  "or put the vase to the porch?")
    assert question([]) == "What should I do?"
    assert realize({"frames": []}) == ""
    assert confirmation({"frames": []}) == "I have nothing to do."


def test_the_sentence_keeps_a_verb_that_names_its_frame():
    fridge = command(("Closure", {"Containing_object": "the freezer"}))
    assert realize(fridge) == "close the freezer"
    assert realize(fridge, "could you open the freezer") == "open the freezer"
    unplug = command(("Attaching", {"Item": "the toaster"}))
    assert realize(unplug, "disconnect the toaster please") == "disconnect the toaster"
    # "take" is Bringing's verb too: the table's verbs keep two readings of one sentence apart
    assert realize(command(("Taking", {"Theme": "the mop"})), "take the mop") == "grab the mop"


@pytest.mark.skipif(not (ROOT / "data/lexicon.json").exists(), reason="no data/lexicon.json (dvc repro lexicon)")
def test_made_up_commands_parse_back_to_their_frames():
    from robocmd.nlu.grammar_nlu import load_grammar_nlu

    nlu = load_grammar_nlu(ROOT / "data/lexicon.json")
    commands = [command(("Bringing", {"Theme": "the stapler", "Goal": "to the office"})),
                command(("Taking", {"Theme": "the stapler on the desk"})),
                command(("Motion", {"Goal": "to the garage"}), ("Locating", {"Sought_entity": "the hammer"})),
                command(("Change_operational_state", {"Device": "the fan", "Operational_state": "off"})),
                command(("Cotheme", {"Cotheme": "me"}))]
    for c in commands:
        back = nlu.predict(realize(c))["command"]
        assert [f["frame"] for f in back["frames"]] == [f["frame"] for f in c["frames"]], realize(c)
