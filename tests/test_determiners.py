"""The determiners decide how many (issue 40): "a mug", "both mugs", "the closest mug", "the mug" (asks).

Maps made up here, none of HuRIC's: two mugs, a robot nearer one of them, a speaker nearer the other.
"""

from __future__ import annotations

import pytest

from robocmd.evaluation.metrics import grounding_hits
from robocmd.grounding.determiners import Quantity, quantity
from robocmd.grounding.mention import read_mention
from robocmd.grounding.question import settle
from robocmd.language.command import CommandError, validate
from robocmd.language.semantic_map import SemanticMap


def entity(atom, kind, refs, xyz):
    x, y, z = xyz
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": z},
            "contain_ability": True, "support_ability": False}


MUGS = [entity("mug_1", "Mug", ["mug"], (1, 1, 0)), entity("mug_2", "Mug", ["mug"], (9, 9, 0)),
        entity("sink_1", "Sink", ["sink"], (1, 2, 0))]
ROBOT = entity("robot_1", "Robot", ["robot", "you"], (8, 8, 0))     # near mug_2
SPEAKER = entity("me_1", "Person", ["person", "me"], (0, 0, 0))      # near mug_1


def settled(value, extra=(ROBOT,), frame="Taking", more=None):
    command = {"frames": [{"frame": frame, "elements": {"Theme": value, **(more or {})}}]}
    semantic_map = SemanticMap.from_json({"entities": [*MUGS, *extra]})
    return settle(command, f"take {value}", semantic_map)


@pytest.mark.parametrize("determiners, head, plural, after, expect", [
    (("a",), ("mug",), False, (), Quantity("one")),
    (("an",), ("apple",), False, (), Quantity("one")),
    (("some",), ("mugs",), True, (), Quantity("one")),
    (("one", "the"), ("mugs",), True, (), Quantity("one")),
    (("both",), ("mugs",), True, (), Quantity("every", 2)),
    (("all", "the"), ("mugs",), True, (), Quantity("every")),
    (("the",), ("mugs",), True, (), Quantity("every")),
    (("the", "two"), ("mugs",), True, (), Quantity("every", 2)),
    (("the",), ("closest", "mug"), False, (), Quantity("nearest", None, "nearest")),
    (("the",), ("mug", "nearest"), False, ("to", "me"), Quantity("nearest", None, "nearest", "me")),
    (("the",), ("farthest", "mug"), False, (), Quantity("farthest", None, "farthest")),
    (("the",), ("mug",), False, (), Quantity(None)),
    (("this",), ("mug",), False, (), Quantity(None)),
])
def test_what_the_words_say(determiners, head, plural, after, expect):
    assert quantity(determiners, head, plural, after) == expect


def test_the_mention_keeps_its_determiners():
    assert read_mention("the two mugs").determiners == ("the", "two")
    assert read_mention("one of the mugs").determiners == ("one", "the")
    assert read_mention("the one nearest to you").pronoun


def test_an_indefinite_grounds_the_one_nearest_the_robot_else_the_first():
    result = settled("a mug")
    assert result["command"]["groundings"] == [{"Theme": "mug_2"}] and result["executable"]
    assert result["references"][0]["chose"] == {"why": "any one: the nearest to the robot",
                                                "among": ["mug_1", "mug_2"]}
    assert settled("a mug", extra=())["command"]["groundings"] == [{"Theme": "mug_1"}]


def test_a_plural_grounds_every_fitting_entity_as_a_list():
    for value in ("both mugs", "the mugs", "all the mugs", "the two mugs"):
        result = settled(value)
        assert result["command"]["groundings"] == [{"Theme": ["mug_1", "mug_2"]}], value
        assert result["executable"] and result["references"][0]["atoms"] == ["mug_1", "mug_2"]
        validate(__import__("json").dumps(result["command"]))  # the list shape is a valid grounded command


def test_a_number_that_is_not_the_number_found_asks():
    result = settled("the three mugs")
    assert not result["executable"] and result["references"][0]["status"] == "ambiguous"


def test_a_pronoun_after_a_plural_names_them_all():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "both mugs"}},
                          {"frame": "Placing", "elements": {"Theme": "them", "Goal": "in the sink"}}]}
    semantic_map = SemanticMap.from_json({"entities": [*MUGS, ROBOT]})
    result = settle(command, "take both mugs and put them in the sink", semantic_map)
    assert result["command"]["groundings"][1] == {"Theme": ["mug_1", "mug_2"], "Goal": "sink_1"}


def test_superlatives_pick_by_distance_to_the_robot_or_the_speaker():
    assert settled("the closest mug")["command"]["groundings"] == [{"Theme": "mug_2"}]
    assert settled("the nearest mug")["command"]["groundings"] == [{"Theme": "mug_2"}]
    assert settled("the farthest mug")["command"]["groundings"] == [{"Theme": "mug_1"}]
    assert settled("the mug closest to me", extra=(ROBOT, SPEAKER))["command"]["groundings"] == [{"Theme": "mug_1"}]
    assert settled("the closest mug", extra=(SPEAKER,))["command"]["groundings"] == [{"Theme": "mug_1"}]
    assert not settled("the closest mug", extra=())["executable"]  # nobody to be close to: asks


def test_the_one_nearest_to_you_chooses_among_the_thing_said_before():
    command = {"frames": [{"frame": "Perception_active", "elements": {"Phenomenon": "the mug"}},
                          {"frame": "Taking", "elements": {"Theme": "the one nearest to you"}}]}
    semantic_map = SemanticMap.from_json({"entities": [*MUGS, ROBOT]})
    result = settle(command, "look at the mug and take the one nearest to you", semantic_map)
    assert result["command"]["groundings"][1] == {"Theme": "mug_2"}


def test_a_definite_singular_still_asks():
    result = settled("the mug")
    assert not result["executable"] and result["clarification"]["reason"] == "ambiguous"
    assert result["command"]["groundings"] == [{}]


def test_with_one_fitting_entity_nothing_changes():
    semantic_map = {"entities": [MUGS[0], ROBOT]}
    for value in ("a mug", "both mugs", "the mugs", "the three mugs", "the closest mug", "the mug"):
        command = {"frames": [{"frame": "Taking", "elements": {"Theme": value}}]}
        result = settle(command, f"take {value}", SemanticMap.from_json(semantic_map))
        assert result["command"]["groundings"] == [{"Theme": "mug_1"}] and result["executable"], value


def test_the_metrics_read_a_list_as_naming_several_things():
    gold = {"frames": [{"frame": "Taking", "elements": {"Theme": "both mugs"}}], "groundings": [{"Theme": "mug_1"}]}
    both = {**gold, "groundings": [{"Theme": ["mug_1", "mug_2"]}]}
    assert grounding_hits(both, gold) == (0, 1)  # a list is not the one atom of the gold
    assert grounding_hits(gold, gold) == (1, 1)
    two = {"frames": [{"frame": "Taking", "elements": {"Theme": ["the mug", "the cup"]}}],
           "groundings": [{"Theme": ["mug_1", "cup_1"]}]}
    assert grounding_hits(two, two) == (2, 2)  # several values: one atom each, as before


def test_several_values_still_need_one_atom_each():
    with pytest.raises(CommandError, match="one atom per value"):
        validate('{"frames": [{"frame": "Taking", "elements": {"Theme": ["the mug", "the cup"]}}], '
                 '"groundings": [{"Theme": ["mug_1"]}]}')
