"""A person's answer to a reading question (robocmd.language.reading_answer), on made-up readings: ordinals, words
only one reading has, yes and no to a confirmation, cancels, and input that must not make it raise."""

from __future__ import annotations

import time

import pytest

from robocmd.language.reading_answer import read_reading_answer

BRING = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the lamp", "Goal": "to the study"}}]}
GRAB = {"frames": [{"frame": "Taking", "elements": {"Theme": "the lamp that is in the study"}},
                   {"frame": "Being_located", "elements": {"Theme": "that", "Location": "in the study"}}]}
PUT = {"command": {"frames": [{"frame": "Placing", "elements": {"Theme": "the lamp", "Goal": "on the stool"}}]}}
TWO = [BRING, GRAB]   # "Should I bring the lamp to the study, or grab the lamp that is in the study?"
THREE = [BRING, GRAB, PUT]


def chosen(i: int) -> dict:
    return {"kind": "chosen", "index": i}


NONE, CANCEL = {"kind": "none"}, {"kind": "cancel"}


@pytest.mark.parametrize("answer, expected", [
    ("the first", chosen(0)), ("the first one", chosen(0)), ("The second one, please", chosen(1)),
    ("number two", chosen(1)), ("2", chosen(1)), ("option 1", chosen(0)), ("the last one", chosen(1)),
    ("no, the second one", chosen(1)), ("yes the first", chosen(0)), ("not the first one", chosen(1)),
    ("the third", NONE), ("number 7", NONE),
])
def test_ordinals(answer, expected):
    assert read_reading_answer(TWO, answer) == expected


@pytest.mark.parametrize("answer, expected", [
    ("bring it", chosen(0)), ("to the study", chosen(0)), ("just bring it please", chosen(0)),
    ("grab it", chosen(1)), ("the one that is in the study", chosen(1)), ("carry it", chosen(0)),
    ("pick it up", chosen(1)),
    ("the lamp", NONE), ("the study", NONE),            # both readings say it
    ("take it", NONE),                                  # "take" is Bringing's and Taking's: it picks neither
    ("grab it to the study", NONE),                     # one word for each
    ("hmm", NONE), ("what", NONE),
])
def test_words_only_one_reading_has(answer, expected):
    assert read_reading_answer(TWO, answer) == expected


def test_three_readings():
    assert read_reading_answer(THREE, "put it on the stool") == chosen(2)
    assert read_reading_answer(THREE, "the third one") == chosen(2)
    assert read_reading_answer(THREE, "the lamp") == NONE


@pytest.mark.parametrize("answer, expected", [
    ("yes", chosen(0)), ("yeah", chosen(0)), ("sure", chosen(0)), ("yes please", chosen(0)), ("Okay!", chosen(0)),
    ("no", NONE), ("nope", NONE), ("no thanks", NONE), ("stop", CANCEL),
])
def test_yes_and_no_to_one_reading_offered_to_confirm(answer, expected):
    assert read_reading_answer([BRING], answer) == expected


def test_yes_to_several_readings_says_not_which():
    assert read_reading_answer(TWO, "yes") == NONE
    assert read_reading_answer(TWO, "no") == NONE
    assert read_reading_answer(TWO, "neither") == NONE


@pytest.mark.parametrize("answer", ["cancel", "never mind", "Stop.", "forget it", "oh just forget about it",
                                    "never mind, I'll do it myself", "scratch that", "abort"])
def test_cancels(answer):
    assert read_reading_answer(TWO, answer) == CANCEL
    assert read_reading_answer([BRING], answer) == CANCEL


@pytest.mark.parametrize("answer", [None, "", "   ", 42, ["the first"], {"index": 0}, b"the first", "\x00\x01",
                                    "\u202e\u200bthe", "🤖" * 1000, "the " * 100000, "x" * 10_000_000])
def test_never_raises_on_hostile_input_and_work_is_bounded(answer):
    start = time.perf_counter()
    assert read_reading_answer(TWO, answer) in (NONE, CANCEL, chosen(0), chosen(1))
    assert time.perf_counter() - start < 1.0


@pytest.mark.parametrize("offered", [[], None, "bring", 7, [None, 3], [{"frames": "x"}], [{"frames": [{"x": 1}]}],
                                     [{"frames": [{"frame": "Bringing", "elements": {"Theme": 5}}]}],
                                     [BRING] * 100_000])
def test_never_raises_on_offered_readings_that_are_not_commands(offered):
    result = read_reading_answer(offered, "bring it")
    assert result["kind"] in ("chosen", "none")
    assert read_reading_answer(offered, "the first")["kind"] in ("chosen", "none")


def test_an_ordinal_still_picks_among_malformed_readings():
    assert read_reading_answer([{"frames": "x"}, BRING], "the second") == chosen(1)
    assert read_reading_answer([{"frames": "x"}, BRING], "bring it") == chosen(1)
