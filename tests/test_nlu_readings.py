"""grammar_nlu's readings, HuRIC's way: a relative clause that places its head is a Being_located frame of its own;
an existential "there" is never an element."""

from __future__ import annotations

import pytest

from robocmd.nlu.grammar_nlu import _names_there, located_clauses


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
