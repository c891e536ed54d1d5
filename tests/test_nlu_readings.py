"""grammar_nlu's readings, HuRIC's way: a relative clause that places its head is a Being_located frame of its own;
an existential "there" is never an element; a Path opens with any Path's preposition; a word seen only as a
whole element ends no noun phrase."""

from __future__ import annotations

import pytest

from test_nlu import rec

from robocmd.nlu.grammar import element_prepositions, lone_word_counts
from robocmd.nlu.grammar_nlu import GrammarNLU, NLUParams, _names_there, located_clauses
from robocmd.nlu.lexicon import build_lexicon


@pytest.mark.parametrize("values, expected", [
    ({"Theme": ["the mug that is on the table"]}, [{"Theme": ["that"], "Location": ["on the table"]}]),
    ({"Sought_entity": ["the black cushion which is on the bed"], "Ground": ["me"]},
     [{"Theme": ["which"], "Location": ["on the bed"]}]),
    ({"Theme": ["the towels that are next to the sink in the bathroom"]},
     [{"Theme": ["that"], "Location": ["next to the sink in the bathroom"]}]),
    ({"Theme": ["the mug on the table"]}, []),               # no clause: the phrase is part of the Theme
    ({"Theme": ["the book that is red"]}, []),               # a clause that does not place its head
    ({"Goal": ["to the room that is"]}, []),                 # nothing after the copula
    ({"Theme": ["that is on the table"]}, []),               # no head before the relative
])
def test_located_clauses(values, expected):
    assert [f["elements"] for f in located_clauses(values)] == expected
    assert all(f["frame"] == "Being_located" for f in located_clauses(values))


WORDS = "there is a radio next to the bed".split()


@pytest.mark.parametrize("elements, named", [
    ([("Item", 0, 1), ("Category", 2, 8)], True),                  # [there] is [a radio next to the bed]
    ([("Theme", 2, 4), ("Location", 4, 8)], False),                # there is [a radio] [next to the bed]
    ([("Theme", 0, 4)], False),                                    # a span that starts at "there" is more than it
])
def test_an_existential_there_is_never_an_element(elements, named):
    items = (("frame", "Being_located", tuple(elements), None),)
    assert _names_there(WORDS, items) is named
    assert _names_there("go there".split(), (("frame", "Motion", (("Goal", 1, 2),), None),)) is False


# Motion's Paths open with "by"; Arriving's only with "through"; "quickly" was only ever a whole Manner
PATHS = [
    rec("go by the stairs", ("Motion", "go", [("Path", "by the stairs")])),
    rec("go to the kitchen", ("Motion", "go", [("Goal", "to the kitchen")])),
    rec("walk to the door quickly", ("Motion", "walk", [("Goal", "to the door"), ("Manner", "quickly")])),
    rec("walk to the sofa", ("Motion", "walk", [("Goal", "to the sofa")])),
    rec("walk to the bed", ("Motion", "walk", [("Goal", "to the bed")])),
    rec("enter the house through the garage", ("Arriving", "enter", [("Goal", "the house"), ("Path", "through the garage")])),
    rec("enter the kitchen", ("Arriving", "enter", [("Goal", "the kitchen")])),
    rec("enter the bedroom", ("Arriving", "enter", [("Goal", "the bedroom")])),
]


def parse(sentence: str, **params) -> dict:
    return GrammarNLU(build_lexicon(PATHS), NLUParams(**params)).predict(sentence)["command"]


def test_a_path_opens_with_the_prepositions_of_paths_in_other_frames():
    pooled = {"frames": [{"frame": "Arriving", "elements": {"Goal": "the house", "Path": "by the back door"}}]}
    assert parse("enter the house by the back door") == pooled
    assert parse("enter the house by the back door", pool_prepositions=()) != pooled   # "by" opened no Arriving Path
    assert element_prepositions(build_lexicon(PATHS))["Path"] == {"by", "through"}


def test_a_word_seen_only_as_a_whole_element_does_not_end_a_noun_phrase():
    split = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the stairs", "Manner": "quickly"}}]}
    assert parse("walk to the stairs quickly") == split
    assert parse("walk to the stairs quickly", lone_words=False) != split
    assert lone_word_counts(build_lexicon(PATHS)) == {"quickly": 1}


def test_the_s_of_let_s_fills_the_addressee_element_as_you_does():
    lexicon = build_lexicon([*PATHS, rec("can you go to the sofa", ("Motion", "go", [("Theme", "you"), ("Goal", "to the sofa")]))])
    nlu = GrammarNLU(lexicon, NLUParams())
    assert nlu.predict("can you go to the kitchen")["command"]["frames"][0]["elements"]["Theme"] == "you"
    assert nlu.predict("let 's go to the kitchen")["command"] == {
        "frames": [{"frame": "Motion", "elements": {"Theme": "'s", "Goal": "to the kitchen"}}]}
    assert "Theme" not in nlu.predict("go to the kitchen")["command"]["frames"][0]["elements"]
