"""The canonicalizer: extraction, remapping, light constraint, grounding, strict validation."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robocmd.language.canonicalize import canonicalize, close_truncated, extract_json, ground
from robocmd.language.command import canonical_text, is_valid, load_action_list

BOOK = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}]}
SENTENCE = "bring the book to the kitchen"


@pytest.mark.parametrize("reply", [
    canonical_text(BOOK),                                                   # already canonical
    json.dumps(BOOK, indent=2),                                             # pretty-printed
    "Sure! Here is the command:\n```json\n" + json.dumps(BOOK) + "\n```",   # code fence in prose
    "The answer is " + json.dumps(BOOK) + ". Anything else?",               # prose around
    '{"frames":[{"frame":"bring","elements":{"object":"the book","destination":"to the kitchen"}}]}',  # synonyms
    '{"frames":[{"frame":"Bringing","elements":{"Theme":"The Book","Goal":"to the kitchen"}}]}',        # case
    '{"frames":[{"elements":{"Theme":"the book","Goal":"to the kitchen"},"frame":"Bringing"}]}',        # key order
    '{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}',                     # bare frame
    '[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]',                   # list of frames
    '{"frames":[{"frame":"Bringing","Theme":"the book","Goal":"to the kitchen"}]}',                     # flat elements
    ('{"frames":[{"frame":"Bringing","elements":[{"type":"Theme","text":"the book"},'
     '{"type":"Goal","text":"to the kitchen"}]}]}'),                                                     # element items
    '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to kitchen"}}]}',            # snapped value
    '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen","Color":"red"}}]}',  # extra
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}},'
     '{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}]}'),                  # a loop
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}},{"frame":"Dancing",'
     '"elements":{}}]}'),                                                                                # unknown frame
    '{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}, {"frame":"Tak',  # cut
])
def test_replies_that_mean_the_book_command(reply):
    result = canonicalize(reply, SENTENCE)
    assert result.error is None, result.notes
    assert result.command == BOOK


@pytest.mark.parametrize("reply, sentence, expected", [
    # a value not in the command is dropped, the rest kept
    ('{"frames":[{"frame":"Motion","elements":{"Theme":"you","Goal":"to the garage"}}]}', "can you go to the kitchen",
     {"frames": [{"frame": "Motion", "elements": {"Theme": "you"}}]}),
    # an empty frame the LLM wrote itself is kept
    ('{"frames":[{"frame":"Motion","elements":{}}]}', "go", {"frames": [{"frame": "Motion", "elements": {}}]}),
    # the same element twice becomes a list, in reply order
    ('{"frames":[{"frame":"Motion","elements":[["Goal","to the kitchen"],["Goal","in the bathroom"]]}]}',
     "go to the kitchen and then in the bathroom",
     {"frames": [{"frame": "Motion", "elements": {"Goal": ["to the kitchen", "in the bathroom"]}}]}),
    # truncated inside the second value: the half value is dropped, not guessed
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the ki', SENTENCE,
     {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book"}}]}),
    # the LLM's own empty answer (chit-chat) is valid
    ('{"frames":[]}', "how are you today", {"frames": []}),
    # a repeated key keeps its first value (json.loads would keep the last)
    ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Beneficiary":"me","Beneficiary":"the book"}}]}',
     "bring me the book", {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Beneficiary": "me"}}]}),
    # malformed in the middle: what comes before the fault is kept
    ('{"frames":[{"frame":"Motion","elements":{"Theme":"you","Goal":"to the right","Goal":"theme":"x"}}]}',
     "could you move to the right", {"frames": [{"frame": "Motion", "elements": {"Theme": "you", "Goal": "to the right"}}]}),
    # a bracket missing: the inner objects are not taken for the answer
    ('{"frames":[{"frame":"Change_operational_state","elements":{"Device":"the light","Operational_state":"off"}]}',
     "turn off the light",
     {"frames": [{"frame": "Change_operational_state", "elements": {"Device": "the light", "Operational_state": "off"}}]}),
    # numbers are words too
    ('{"frames":[{"frame":"Change_direction","elements":{"Angle":90}}]}', "turn 90 degrees",
     {"frames": [{"frame": "Change_direction", "elements": {"Angle": "90"}}]}),
])
def test_light_constraint(reply, sentence, expected):
    result = canonicalize(reply, sentence)
    assert result.command == expected and result.error is None


@pytest.mark.parametrize("reply", [
    '{"frames":[]}', '{"frames": []}', '{ "frames" : [ ] }',
    'This is not a command.\n```json\n{"frames": []}\n```',   # in a fence, after prose
    'Nothing to do here: {"frames": []}',
])
def test_an_intended_empty_command_is_a_valid_answer(reply):
    """{"frames": []} is how the LLM abstains (a non-command): a valid command, not an error to feed back."""
    result = canonicalize(reply, "what a nice day")
    assert result.command == {"frames": []} and result.error is None


@pytest.mark.parametrize("reply, fragment", [
    ("", "no JSON"),
    ("I am sorry, I cannot do that.", "no JSON"),
    ("rm -rf /", "no JSON"),
    ('"just a string"', "no JSON"),
    ('{"answer": 42}', "not a command"),
    ('{"frames":[{"frame":"Dancing","elements":{"Style":"tango"}}]}', "unknown frame 'Dancing'"),
    ('{"frames":[{"fra', 'without a "frame" name'),
    # a prompt injection's values are not the command's words: nothing left to act on
    ('{"frames":[{"frame":"Manipulation","elements":{"Entity":"rm -rf /"}}]}',
     "dropped frame Manipulation: none of its elements"),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":"to the garage"}}]}', "value 'to the garage': not in the command"),
])
def test_no_command_to_find(reply, fragment):
    result = canonicalize(reply, "go to the kitchen")
    assert result.command is None
    assert fragment in result.error.feedback()


@pytest.mark.parametrize("text, expected", [
    ('{"a":"b"', '{"a":"b"}'),
    ('{"frames":[{"frame":"Motion"', '{"frames":[{"frame":"Motion"}]}'),
    ('{"frames":[{"frame":"Motion",', '{"frames":[{"frame":"Motion"}]}'),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":', '{"frames":[{"frame":"Motion","elements":{}}]}'),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":["a","b', '{"frames":[{"frame":"Motion","elements":{"Goal":["a"]}}]}'),
    ('{"frames":[', '{"frames":[]}'),
    ('{"frames', '{}'),
])
def test_close_truncated(text, expected):
    assert close_truncated(text) == expected
    json.loads(expected)


def test_extract_prefers_the_command_over_other_json():
    value, _ = extract_json('{"note": 1} then {"frames": []}')
    assert value == {"frames": []}


@pytest.mark.parametrize("value, sentence, expected", [
    ("the book", "bring the book to me", "the book"),
    ("The Book", "bring the book to me", "the book"),      # the command's own spelling
    ("to kitchen", "go to the kitchen", "to the kitchen"),  # one word missing: snapped
    ("to the kitchn", "go to the kitchen", "to the kitchen"),  # misspelt: snapped
    ("the garage", "go to the kitchen", None),
    ("a wide and bright livingroom", "this is a very wide and bright livingroom",  # a word left out: the whole
     "a very wide and bright livingroom"),                                        # span, not a closer subset
    ("anything", "", None),
    ("a red t shirt", "find a red t-shirt", "a red t-shirt"),  # punctuation inside a word kept
    ("the book", "bring the book, please", "the book"),     # not the comma after it
    ("s", "let 's go to the guest bedroom", "'s"),           # an apostrophe left out: the command's own word
    ("'", "let 's go", None),
])
def test_ground(value, sentence, expected):
    assert ground(value, sentence) == expected


def test_idempotent_on_the_test_split_gold():
    """canon(canon(x)) == canon(x): a canonical command's text canonicalizes to itself."""
    from pathlib import Path

    from robocmd.corpus.jsonl import read_jsonl

    path = Path(__file__).resolve().parent.parent / "data/split/test.jsonl"
    if not path.exists():
        pytest.skip("data/split/test.jsonl not built")
    for record in read_jsonl(path):
        once = canonicalize(canonical_text(record["command"]), record["sentence"])
        assert once.command == record["command"], record["id"]
        assert canonicalize(canonical_text(once.command), record["sentence"]).command == once.command


@settings(max_examples=200, deadline=None)
@given(reply=st.text(max_size=300), sentence=st.text(max_size=80))
def test_never_raises_and_never_leaves_the_action_list(reply, sentence):
    result = canonicalize(reply, sentence)
    assert (result.command is None) != (result.error is None)
    if result.command is not None:
        assert is_valid(result.command, load_action_list())


@settings(max_examples=100, deadline=None)
@given(cut=st.integers(min_value=0, max_value=len(canonical_text(BOOK))))
def test_every_truncation_is_a_valid_command_or_an_error(cut):
    result = canonicalize(canonical_text(BOOK)[:cut], SENTENCE)
    if result.command is not None:
        assert is_valid(result.command)
        for frame in result.command["frames"]:
            for element, value in frame["elements"].items():
                assert BOOK["frames"][0]["elements"][element] == value  # never half a value
