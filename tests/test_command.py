import json
from pathlib import Path

import pytest

from robocmd.language.command import (
    GRAMMARS_DIR,
    CommandError,
    canonical,
    canonical_text,
    is_valid,
    load_action_list,
    validate,
)

ROOT = Path(__file__).resolve().parent.parent

ACTIONS = load_action_list()


@pytest.mark.parametrize("text, expected", [
    ('{"frames": []}', {"frames": []}),
    ('{"frames":[{"frame":"Motion","elements":{}}]}', {"frames": [{"frame": "Motion", "elements": {}}]}),
    # elements come back in action-list order, whitespace in values collapsed
    ('{ "frames" : [ { "frame" : "Bringing", "elements" : { "Goal" : "to the  kitchen", "Theme" : "the book" } } ] }',
     {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}]}),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":["to the kitchen","in the bathroom"]}}]}',
     {"frames": [{"frame": "Motion", "elements": {"Goal": ["to the kitchen", "in the bathroom"]}}]}),
    ('{"frames":[{"frame":"Motion","elements":{"Goal":["to the kitchen"]}}]}',
     {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}),
    ('{"frames":[{"frame":"Taking","elements":{"Theme":"the \\"red\\" mug \\u00e9"}}]}',
     {"frames": [{"frame": "Taking", "elements": {"Theme": 'the "red" mug é'}}]}),
])
def test_valid(text, expected):
    assert validate(text) == expected


@pytest.mark.parametrize("text, message, position", [
    ("", "ends too early", 0),
    ("sure! here it is", "unexpected 'sure! here it is'", 0),
    ('{"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}', "ends too early", 70),
    ('{"frames": [{"frame": "Flying", "elements": {}}]}', "unknown frame 'Flying'", None),
    ('{"frames": [{"frame": "Motion", "elements": {"Beneficiary": "me"}}]}', "frame Motion has no element 'Beneficiary'", 45),
    ('{"frames": [{"frame": "Motion", "elements": {"Goal": "a", "Goal": "b"}}]}', "appears twice", 58),
    ('{"frames": [{"frame": "Motion", "elements": {"Goal": " "}}]}', "empty value", 45),
    ('{"frames": [{"elements": {}, "frame": "Motion"}]}', "unexpected", 13),
    ('{"frames": [{"frame": "Motion", "elements": {"Goal": 3}}]}', "unexpected '3}}]}'", 53),
])
def test_invalid(text, message, position):
    with pytest.raises(CommandError, match=message) as err:
        validate(text)
    assert err.value.position == position


def test_error_lists_what_was_expected():
    with pytest.raises(CommandError) as err:
        validate('{"frames": [{"frame": "Motion", "elements": {"Beneficiary": "me"}}]}')
    assert err.value.expected == ACTIONS.element_rules["Motion"]
    assert "expected one of: Theme, Source, Goal" in err.value.feedback()


@pytest.mark.parametrize("name, frame", [("Bringing", "Bringing"), ("bringing", "Bringing"), ("Bring", "Bringing"),
                                         ("pick up", "Taking"), ("change-operational state", "Change_operational_state"),
                                         ("Teleport", None)])
def test_frame_synonyms(name, frame):
    assert ACTIONS.canonical_frame(name) == frame


@pytest.mark.parametrize("frame, name, element", [("Bringing", "object", "Theme"), ("Bringing", "Destination", "Goal"),
                                                  ("Motion", "destination", "Goal"), ("Motion", "Object", "Theme"),
                                                  ("Taking", "Goal", None), ("Taking", "Destination", None)])
def test_element_synonyms_only_where_allowed(frame, name, element):
    assert ACTIONS.canonical_element(frame, name) == element


def test_canonical_is_idempotent_and_text_round_trips():
    cmd = {"frames": [{"frame": "Bringing", "elements": {"Goal": " to the kitchen ", "Theme": ["the book"]}},
                      {"frame": "Motion", "elements": {"Goal": ["a", "b"]}}]}
    once = canonical(cmd)
    assert canonical(once) == once
    assert validate(canonical_text(once)) == once
    assert canonical_text(once) == ('{"frames":[{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}},'
                                    '{"frame":"Motion","elements":{"Goal":["a","b"]}}]}')
    assert json.loads(canonical_text(once)) == once


def test_is_valid():
    assert is_valid({"frames": []})
    assert not is_valid(None)
    assert not is_valid({"frames": [{"frame": "Motion", "elements": {"Recipient": "x"}}]})
    assert not is_valid({"frames": [{"frame": "Motion"}]})


def test_action_list_covers_every_frame_once():
    assert len(ACTIONS.frames) == 18
    for frame, elements in ACTIONS.element_rules.items():
        assert len(set(elements)) == len(elements), frame


def test_bad_action_list(tmp_path):
    bad = tmp_path / "actions.yaml"
    bad.write_text("ELEMENT_RULES: {Motion: [Goal]}\nFRAME_SYNONYMS: {Go: Moving}\n")
    with pytest.raises(ValueError, match="'Moving'"):
        load_action_list(bad)


@pytest.mark.parametrize("name", ["actions.yaml", "command.lark", "nlu.lark", "semantic_map.schema.json"])
def test_package_data_is_the_one_copy_in_grammars(name):
    """robocmd/grammars is a link to the top-level grammars/, so the package reads the files the DVC stages track."""
    assert (ROOT / "robocmd" / "grammars").is_symlink()
    assert (GRAMMARS_DIR / name).read_text(encoding="utf-8") == (ROOT / "grammars" / name).read_text(encoding="utf-8")


def test_unreadable_action_list_names_the_file(tmp_path):
    with pytest.raises(ValueError, match=f"{tmp_path / 'nope.yaml'}: cannot read the action list"):
        load_action_list(tmp_path / "nope.yaml")


# ---------------------------------------------------------------- groundings

BRING = '{"frame":"Bringing","elements":{"Theme":"the book","Goal":"to the kitchen"}}'
MOTION2 = '{"frame":"Motion","elements":{"Goal":["to the kitchen","in the bathroom"]}}'
MAP = {"entities": [{"atom": a, "type": t, "lexical_references": [t.lower()], "coordinates": {"x": 0, "y": 0, "z": 0},
                     "contain_ability": False, "support_ability": False}
                    for a, t in [("book_1", "Book"), ("kitchen_1", "Kitchen"), ("bathroom_1", "Bathroom")]]}


@pytest.mark.parametrize("text, expected", [
    # element order follows the frame's canonical order, whatever the text's
    ('{"frames":[' + BRING + '],"groundings":[{"Goal":"kitchen_1","Theme":"book_1"}]}',
     {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}],
      "groundings": [{"Theme": "book_1", "Goal": "kitchen_1"}]}),
    # only the grounded elements; an empty object for a frame with none
    ('{"frames":[' + BRING + ',' + BRING + '],"groundings":[{"Theme":"book_1"},{}]}',
     {"frames": [json.loads(BRING)] * 2, "groundings": [{"Theme": "book_1"}, {}]}),
    ('{"frames":[' + MOTION2 + '],"groundings":[{"Goal":["kitchen_1","bathroom_1"]}]}',
     {"frames": [json.loads(MOTION2)], "groundings": [{"Goal": ["kitchen_1", "bathroom_1"]}]}),
    ('{"frames":[],"groundings":[]}', {"frames": [], "groundings": []}),
])
def test_valid_groundings(text, expected):
    assert validate(text) == expected
    assert validate(text, semantic_map=MAP) == expected


def test_grounded_canonical_text_round_trips_and_keeps_key_order():
    cmd = {"frames": [json.loads(BRING)], "groundings": [{"Goal": "kitchen_1", "Theme": ["book_1"]}]}
    once = canonical(cmd)
    text = canonical_text(once)
    assert text == '{"frames":[' + BRING + '],"groundings":[{"Theme":"book_1","Goal":"kitchen_1"}]}'
    assert validate(text) == once and canonical(once) == once
    assert is_valid(once)


@pytest.mark.parametrize("groundings, message", [
    ('[{"Source":"kitchen_1"}]', r"groundings\[0\] \(frame 0, Bringing\) grounds element 'Source', which the frame does not"),
    ('[{"Theme":"book_1"},{}]', r"groundings has 2 object\(s\) for 1 frame\(s\)"),
    ('[{"Theme":"book_1","Theme":"book_1"}]', "element Theme is grounded twice"),
    ('[{"Theme":" "}]', "element Theme has an empty atom"),
    ('[{"Theme":7}]', "unexpected '7"),
    ('{"Theme":"book_1"}', "unexpected"),
])
def test_invalid_groundings(groundings, message):
    with pytest.raises(CommandError, match=message):
        validate('{"frames":[' + BRING + '],"groundings":' + groundings + "}")


def test_one_value_may_name_several_things():
    # "both books": a list of atoms for a one-value element (grammars/groundings.md; issue 40)
    text = '{"frames":[' + BRING + '],"groundings":[{"Theme":["book_1","kitchen_1"]}]}'
    assert validate(text)["groundings"] == [{"Theme": ["book_1", "kitchen_1"]}]


def test_groundings_are_checked_against_the_map_only_when_one_is_given():
    text = '{"frames":[' + BRING + '],"groundings":[{"Theme":"book_1","Goal":"garage_9"}]}'
    assert validate(text)["groundings"] == [{"Theme": "book_1", "Goal": "garage_9"}]
    with pytest.raises(CommandError, match=r"groundings\[0\] \(frame 0, Bringing\): element Goal names atom 'garage_9', "
                                           "which the semantic map does not have"):
        validate(text, semantic_map=MAP)
    with pytest.raises(ValueError, match=r"entities\[0\]: no 'atom'"):  # a malformed map is a MapError
        validate(text, semantic_map={"entities": [{}]})


def test_frames_only_errors_are_unchanged_by_the_groundings_grammar():
    # texts without a "groundings" key meet command.lark's first start symbol: same message, same expected tokens
    with pytest.raises(CommandError) as err:
        validate('{"frames":[],"robot":"r_1"}')
    assert err.value.expected == ("'}'",)
