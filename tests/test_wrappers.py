"""robocmd.text.wrappers (strip the words HuRIC never annotates) and robocmd.corpus.wrapping (the em_wrapped variant)."""

from __future__ import annotations

import random

import pytest
from conftest import ROOT

from robocmd.corpus.jsonl import read_jsonl
from robocmd.corpus.wrapping import ADDRESSES, wrap, wrapped
from robocmd.text.normalize import normalize
from robocmd.text.wrappers import commas, strip_record, strip_wrappers


def stripped(text: str) -> str:
    """As CommandParser strips: the normalized words, with the commas of the typed text."""
    words = normalize(text)
    return " ".join(strip_wrappers(words.words, commas(text, words)))


@pytest.mark.parametrize("text,expected", [
    ("hey robot please bring me the book thanks", "bring me the book"),
    ("Robot, can you please go to the kitchen?", "can you go to the kitchen"),   # "you" is HuRIC's Agent: kept
    ("could you bring me a towel please", "could you bring me a towel"),
    ("Michael, go to the kitchen now", "go to the kitchen"),
    ("john can you take the mug", "can you take the mug"),
    ("Michael, please put the bottle in the bin", "put the bottle in the bin"),
    ("ok so take the cup thank you", "take the cup"),
    ("excuse me, robot, turn on the tv", "turn on the tv"),
    ("carefully search for my wallet please", "carefully search for my wallet"),   # a Manner, not a name
    ("take the cup please and bring it here", "take the cup please and bring it here"),  # only at the ends
    ("follow john", "follow john"),
    ("Anna, the fridge is on your right side", "the fridge is on your right side"),   # a name before a comma
    ("John, there is a bed with two lamps thanks", "there is a bed with two lamps"),
    ("anna the fridge is on your right side", "anna the fridge is on your right side"),  # no comma: not sure
    ("Bring me the book, John", "bring me the book john"),                            # only leading names
])
def test_strip_wrappers(text, expected):
    assert stripped(text) == expected


@pytest.mark.parametrize("text", ["thank you", "hey robot", "please", "ok thanks"])
def test_nothing_but_wrappers_is_left_whole(text):
    assert stripped(text) == normalize(text).text


def test_strip_record_renumbers_tokens_and_frames():
    record = {"id": "x", "sentence": "robot please go to the kitchen thanks",
              "tokens": [{"id": i + 1, "surface": w} for i, w in enumerate("robot please go to the kitchen thanks".split())],
              "frames": [{"frame": "Motion", "lexical_unit": {"tokens": [3], "text": "go"},
                          "elements": [{"type": "Goal", "tokens": [4, 5, 6], "text": "to the kitchen"}]}]}
    out = strip_record(record)
    assert out["sentence"] == "go to the kitchen"
    assert [(t["id"], t["surface"]) for t in out["tokens"]] == [(1, "go"), (2, "to"), (3, "the"), (4, "kitchen")]
    assert out["frames"][0]["lexical_unit"]["tokens"] == [1]
    assert out["frames"][0]["elements"][0]["tokens"] == [2, 3, 4]
    assert record["sentence"] == "robot please go to the kitchen thanks"   # the input is not changed


def test_strip_record_refuses_to_drop_an_annotated_word():
    record = {"id": "y", "sentence": "please go", "tokens": [{"id": 1}, {"id": 2}],
              "frames": [{"frame": "Motion", "lexical_unit": {"tokens": [2], "text": "go"},
                          "elements": [{"type": "Manner", "tokens": [1], "text": "please"}]}]}
    with pytest.raises(ValueError, match="element Manner holds the wrapper word"):
        strip_record(record)


@pytest.mark.skipif(not (ROOT / "data/huric.jsonl").is_file(), reason="data/huric.jsonl: run stages/convert.py")
def test_no_huric_command_loses_an_annotated_word():
    """The corpus check of scripts/check_wrapper_words.py: every record strips without touching a span."""
    records = read_jsonl(ROOT / "data/huric.jsonl")
    changed = [r for r in records if strip_record(r) is not r]
    assert len(changed) > 100   # HuRIC has 121 "please" and 71 "robot": the check is not vacuous


@pytest.mark.skipif(not (ROOT / "data/huric.jsonl").is_file(), reason="data/huric.jsonl: run stages/convert.py")
def test_every_wrapped_huric_command_strips_to_the_command():
    """The em_wrapped variant adds only words the parser strips: whatever the seed, the input the method sees is the
    command's own (before the commas were read, "Anna, the fridge is ..." kept the name: 32 of 2,950)."""
    records = read_jsonl(ROOT / "data/huric.jsonl")
    for seed in range(3):
        for record in records:
            assert stripped(wrapped(record, seed)) == stripped(record["sentence"]), (seed, record["id"])


def test_wrap_adds_one_or_two_wrappers_and_leaves_the_command():
    sentence = "bring me the book"
    for seed in range(50):
        text = wrap(sentence, random.Random(seed))
        assert sentence in text.lower() and text != sentence
        assert stripped(text) == sentence
        added = text.lower().replace(sentence, " ").split()
        assert 1 <= len(added) <= 3   # "hey robot" + "thanks" at most
    assert {wrap(sentence, random.Random(s))[:3] for s in range(50)} > {"Rob"}   # more than one kind is drawn


def test_wrap_does_not_fill_a_place_the_sentence_fills():
    for seed in range(30):
        text = wrap("robot can you go to the kitchen please", random.Random(seed)).lower()
        assert text == "robot can you go to the kitchen please"   # address, opener and closer all taken
    for seed in range(30):
        text = wrap("can you go to the kitchen", random.Random(seed)).lower()
        assert not text.startswith("please") and not any(text.startswith(a.lower() + "please") for a in ADDRESSES)


def test_wrapped_is_seeded_per_id():
    a, b = {"id": "1", "sentence": "go to the kitchen"}, {"id": "2", "sentence": "go to the kitchen"}
    assert wrapped(a, 42) == wrapped(dict(a), 42)
    assert len({wrapped({"id": str(i), "sentence": "go to the kitchen"}, 42) for i in range(40)}) > 3
    records = [{"id": str(i), "sentence": "go to the kitchen"} for i in range(20)]
    forward = {r["id"]: wrapped(r, 42) for r in records}
    assert {r["id"]: wrapped(r, 42) for r in reversed(records)} == forward   # no state between calls
    assert {r["id"]: wrapped(r, 7) for r in records} != forward              # the seed matters


def test_training_prompts_are_stripped_like_inference_input():
    from robocmd.llm.training import sft_examples

    example = sft_examples([{"sentence": "Robot, go to the kitchen, please!", "frames": []}])[0]
    assert example["prompt"][-1]["content"] == "go to the kitchen"
    assert example["completion"][0]["content"] == '{"frames":[]}'
