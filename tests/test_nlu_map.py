"""grammar_nlu with the robot's map: MapFit's counts by hand, and the map choosing between two readings."""

from __future__ import annotations

import pytest
from test_nlu import rec

import robocmd.parser as parser_module
from robocmd.grounding.map_fit import MapFit, inner_phrases, is_room
from robocmd.grounding.reattach import alternatives, reattach
from robocmd.language.command import canonical_text
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import GrammarNLU, NLUParams
from robocmd.nlu.lexicon import build_lexicon
from robocmd.parser import CommandParser, uses_map


def entity(atom, kind, refs, xyz):
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": dict(zip("xyz", xyz)),
            "contain_ability": False, "support_ability": False}


# the mug on the table (distance 1), the couch far from both (distance 5 from the mug), the kitchen far too
HOUSE = {"entities": [entity("mug_1", "Mug", ["mug"], (1, 1, 0)), entity("table_1", "Table", ["table"], (1, 2, 0)),
                      entity("couch_1", "Couch", ["couch", "sofa"], (6, 1, 0)),
                      entity("kitchen_1", "Kitchen", ["kitchen"], (1, 1.5, 0)),
                      entity("daniele_1", "Person", ["person", "daniele"], (9, 9, 0)),
                      {**entity("cabinet_1", "Cabinet", ["cabinet"], (4, 4, 0)), "contain_ability": True},
                      entity("blinds_1", "Blinds", ["blinds"], (5, 5, 0))]}


def frames(*frames):
    return {"frames": [{"frame": f, "elements": e} for f, e in frames]}


@pytest.mark.parametrize("command, expected", [
    (frames(("Taking", {"Theme": "the mug on the table"})), 1),                     # near: inside
    (frames(("Taking", {"Theme": "the mug on the couch"})), -1),                    # far: not inside
    (frames(("Bringing", {"Theme": "the mug", "Goal": "on the table"})), -1),       # already there
    (frames(("Bringing", {"Theme": "the mug", "Goal": "on the couch"})), 1),        # far: a Goal
    (frames(("Bringing", {"Theme": "the mug", "Goal": "to the kitchen"})), 0),      # a room: no evidence (it is near)
    (frames(("Bringing", {"Theme": "the mug", "Goal": "to the left of the table"})), 0),  # a region of the table
    (frames(("Taking", {"Theme": "the mug", "Source": "from the table"})), 1),      # a Source is near
    (frames(("Taking", {"Theme": "the mug", "Source": "from the couch"})), -1),
    (frames(("Locating", {"Sought_entity": "the mug", "Ground": "on the table"})), 1),  # a Ground is near too
    (frames(("Taking", {"Theme": "the bottle of wine on the shelf"})), 0),         # names nothing of the map
    (frames(("Taking", {"Theme": "the mug of the couch"})), 0),                     # "of" does not place it
    # both relations of one reading count: the mug on the table (+1), brought onto the couch (+1)
    (frames(("Bringing", {"Theme": "the mug on the table", "Goal": "on the couch"})), 2),
    (frames(("Taking", {"Theme": "the mug on the table on the couch"})), 0),        # +1 table, -1 couch
    (frames(("Taking", {"Theme": "it"}), ("Placing", {"Theme": "it", "Goal": "on the table"})), 0),  # pronouns: no evidence
    # a thing is brought TO a person as its Beneficiary, never as a Goal (train split: 0 of 47 Bringing)
    (frames(("Bringing", {"Theme": "the mug", "Goal": "to daniele"})), -1),
    (frames(("Bringing", {"Theme": "the mug", "Beneficiary": "to daniele"})), 0),
    (frames(("Motion", {"Goal": "to daniele"})), 0),                                # nothing moved: "go to daniele"
    # what holds things is a Containing_object, an opening or cover a Container_portal (the map's contain_ability)
    (frames(("Closure", {"Containing_object": "the cabinet"})), 1),
    (frames(("Closure", {"Container_portal": "the cabinet"})), -1),
    (frames(("Closure", {"Container_portal": "the blinds"})), 1),
    (frames(("Closure", {"Containing_object": "the blinds"})), -1),
    (frames(("Closure", {"Containing_object": "the fridge"})), 0),                  # not in the map: no evidence
])
def test_map_fit_by_hand(command, expected):
    assert MapFit(HOUSE)(command) == expected


def test_inner_phrases_keep_their_preposition_runs():
    assert inner_phrases("on the mug next to the plate of pasta") == [(("next", "to"), ["the", "plate"]),
                                                                      (("of",), ["pasta"])]
    assert inner_phrases("the mug") == []


def test_rooms_by_type():
    rooms = [SemanticMap.from_json({"entities": [entity("x", kind, ["x"], (0, 0, 0))]}).entities[0]
             for kind in ("Bedroom", "LivingRoom", "Laundry_room", "Kitchen", "Table", "Couch")]
    assert [is_room(e) for e in rooms] == [True, True, True, True, False, False]


# "take X on Y" is Taking (one Theme) once and Bringing (Theme + Goal) once: the words cannot decide
TRAIN = [
    rec("take the cup on the desk", ("Taking", "take", [("Theme", "the cup on the desk")])),
    rec("take the pen on the shelf", ("Bringing", "take", [("Theme", "the pen"), ("Goal", "on the shelf")])),
    rec("take the fork", ("Taking", "take", [("Theme", "the fork")])),
    rec("take the spoon to the sink", ("Bringing", "take", [("Theme", "the spoon"), ("Goal", "to the sink")])),
]
TAKING = frames(("Taking", {"Theme": "the mug on the table"}))
BRINGING = frames(("Bringing", {"Theme": "the mug", "Goal": "on the table"}))
FAR = {"entities": [entity("mug_1", "Mug", ["mug"], (1, 1, 0)), entity("table_1", "Table", ["table"], (8, 8, 0))]}


@pytest.fixture(scope="module")
def lexicon():
    return build_lexicon(TRAIN)


def test_the_map_chooses_the_reading(lexicon):
    nlu = GrammarNLU(lexicon, NLUParams(map_weight=5.0))
    near, far = (nlu.predict("take the mug on the table", m)["command"] for m in (HOUSE, FAR))
    assert near == TAKING and far == BRINGING
    # the same through predict_many, one map per sentence
    assert [r["command"] for r in nlu.predict_many(["take the mug on the table"] * 2, maps=[HOUSE, FAR])] == [TAKING, BRINGING]


def test_without_a_map_or_at_weight_0_nothing_changes(lexicon):
    plain = GrammarNLU(lexicon)
    texts = ["take the mug on the table", "take the fork to the sink", "take the cup", "hello"]
    before = [canonical_text(r) for r in plain.predict_many(texts)]
    assert [canonical_text(r) for r in plain.predict_many(texts, maps=[None] * 4)] == before
    off = GrammarNLU(lexicon, NLUParams(map_weight=0.0))
    assert [canonical_text(r) for r in off.predict_many(texts, maps=[HOUSE] * 4)] == before


def test_a_map_result_is_not_memoized_for_the_plain_sentence(lexicon):
    nlu = GrammarNLU(lexicon, NLUParams(map_weight=5.0))
    plain = nlu.predict("take the mug on the table")["command"]
    nlu.predict("take the mug on the table", FAR if plain == TAKING else HOUSE)
    assert nlu.predict("take the mug on the table")["command"] == plain


class Recorder:
    """A method that reads maps: records them, answers the Bringing reading."""

    def __init__(self):
        self.maps = "never called"

    def predict_many(self, sentences, maps=None):
        self.maps = maps
        return [{"output": canonical_text(BRINGING), "command": BRINGING, "attempts": [], "confidence": 1.0}
                for _ in sentences]


def test_the_parser_passes_maps_to_a_method_that_reads_them_and_still_grounds(monkeypatch):
    method = Recorder()
    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: method)
    parser = CommandParser("recorder")
    result = parser.parse("take the mug on the table", FAR)
    assert [m.entities[0].atom for m in method.maps] == ["mug_1"]
    assert result["groundings"] == [{"Theme": "mug_1", "Goal": "table_1"}]
    parser.parse("take the mug on the table")
    assert method.maps is None  # no map: called as before, without ``maps``
    assert uses_map(method) and uses_map(GrammarNLU(build_lexicon(TRAIN))) and not uses_map(object())


@pytest.mark.parametrize("command, expected", [
    # the couch is far from the mug: "on the couch" is where it goes, so a Goal
    (frames(("Taking", {"Theme": "the mug on the couch"})), frames(("Bringing", {"Theme": "the mug", "Goal": "on the couch"}))),
    # the table is near: "on the table" says which mug, so one Theme
    (frames(("Bringing", {"Theme": "the mug", "Goal": "on the table"})), frames(("Taking", {"Theme": "the mug on the table"}))),
    # the whole Theme fits (+1); cut before "on the couch" it fits better (+1 table, +1 couch goal)
    (frames(("Taking", {"Theme": "the mug on the table on the couch"})),
     frames(("Bringing", {"Theme": "the mug on the table", "Goal": "on the couch"}))),
    (frames(("Taking", {"Theme": "the mug on the table"})), frames(("Taking", {"Theme": "the mug on the table"}))),
    (frames(("Taking", {"Theme": "the bottle on the shelf"})), frames(("Taking", {"Theme": "the bottle on the shelf"}))),
    # a Goal beside a Beneficiary is not joined to the Theme; a pronoun names nothing
    (frames(("Bringing", {"Theme": "the mug", "Goal": "on the table", "Beneficiary": "me"})),
     frames(("Bringing", {"Theme": "the mug", "Goal": "on the table", "Beneficiary": "me"}))),
    (frames(("Placing", {"Theme": "it", "Goal": "on the couch"})), frames(("Placing", {"Theme": "it", "Goal": "on the couch"}))),
])
def test_reattach_takes_the_reading_the_map_bears_out(command, expected):
    assert reattach(command, MapFit(HOUSE)) == expected


def test_alternatives_cut_before_a_preposition_run_not_inside_it():
    cut = alternatives(frames(("Taking", {"Theme": "the mug next to the table"})))
    assert [f["frames"][0]["elements"] for f in cut] == [{"Theme": "the mug", "Goal": "next to the table"}]


class WordsOnly:
    """A method that reads the words alone (an LLM method): answers Taking with one whole Theme."""

    def predict_many(self, sentences):
        command = frames(("Taking", {"Theme": "the mug on the couch"}))
        return [{"output": canonical_text(command), "command": command, "attempts": [], "confidence": 0.9}
                for _ in sentences]


def test_the_parser_reattaches_a_words_only_answer_with_a_map(monkeypatch):
    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: WordsOnly())
    parser = CommandParser("words_only")
    with_map = parser.predict_many(["take the mug on the couch"], [HOUSE])[0]
    assert with_map["command"]["frames"] == frames(("Bringing", {"Theme": "the mug", "Goal": "on the couch"}))["frames"]
    assert with_map["output"] == canonical_text({"frames": with_map["command"]["frames"]}) and with_map["confidence"] == 0.9
    assert with_map["attempts"][-1]["kind"] == "map"
    assert with_map["command"]["groundings"] == [{"Theme": "mug_1", "Goal": "couch_1"}]
    plain = parser.predict_many(["take the mug on the couch"])[0]   # no map: the method's own answer
    assert plain["command"] == frames(("Taking", {"Theme": "the mug on the couch"})) and not plain["attempts"]
