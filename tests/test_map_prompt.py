"""The map in the prompt (train.map_prompt): the map line, its share of the training examples, and the parser
asking an adapter trained with it with the line, only when the command comes with a map."""

from __future__ import annotations

import json

import pytest

import robocmd.parser as parser_module
from robocmd.grounding.map_note import map_note, named_phrases
from robocmd.language.command import canonical_text
from robocmd.language.semantic_map import SemanticMap
from robocmd.llm.methods import trained_with_map
from robocmd.llm.prompts import chat_messages
from robocmd.llm.training import TrainConfig, sft_examples


def entity(atom: str, kind: str, refs: list[str], x: float, y: float = 0.0) -> dict:
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": 0.0},
            "contain_ability": False, "support_ability": True}


MAP = {"entities": [
    entity("book_1", "Book", ["book", "novel"], 0, 0),
    entity("table_1", "Table", ["table"], 1, 1),        # 1.414 from the book: near
    entity("mug_1", "Mug", ["mug"], 5, 0),
    entity("mug_2", "Mug", ["mug"], 9, 9),
    entity("sink_1", "Sink", ["sink"], 9, 8),           # near mug_2 only
    entity("kitchen_1", "Kitchen", ["kitchen"], 0, 1),  # a room: next to the book, yet never "near"
    entity("living_room_1", "LivingRoom", ["living room"], 20, 20),
    entity("me_1", "Person", ["me"], 0, 0),
]}


@pytest.mark.parametrize("sentence, note", [
    # hand-read from MAP's coordinates
    ("bring the book on the table in the kitchen", "Map: book near table; kitchen"),
    ("take the mug near the sink", "Map: mug near sink"),               # one of the two mugs is near it
    ("put the novel on the table", "Map: novel near table"),            # any of an entity's names
    ("go to the living room", "Map: living room"),                      # the longest name, not "room"
    ("give me the book", "Map: book"),                                  # the speaker is left out
    ("take the book and put the novel on the table", "Map: book near table"),  # one entity named twice: once
    ("go to the garden", "Map: none"),                                  # the map names nothing here
    ("take the mug and go to the kitchen", "Map: mug; kitchen"),
])
def test_the_map_line_names_what_the_words_name_and_what_lies_near(sentence, note):
    assert map_note(sentence, SemanticMap.from_json(MAP)) == note


def test_named_phrases_give_the_entities_of_each_phrase():
    found = named_phrases("take the mug near the sink", SemanticMap.from_json(MAP))
    assert [(p, sorted(e.atom for e in es)) for p, es in found] == [("mug", ["mug_1", "mug_2"]), ("sink", ["sink_1"])]


COMMAND = {"sentence": "bring the book to the table", "map": MAP, "frames": [{"frame": "Bringing", "elements": [
    {"type": "Theme", "text": "the book"}, {"type": "Goal", "text": "to the table"}]}]}
NONCOMMAND = {"sentence": "the book is nice", "frames": []}


def test_without_map_prompt_the_examples_have_no_map_line():
    example = sft_examples([COMMAND, NONCOMMAND])
    assert [e["prompt"] for e in example] == [chat_messages(COMMAND["sentence"]), chat_messages(NONCOMMAND["sentence"])]


def test_with_map_prompt_1_every_example_has_the_line_and_non_commands_borrow_a_map():
    commands = [COMMAND, NONCOMMAND]
    examples = sft_examples(commands, map_prompt=1.0, seed=0)
    assert examples[0]["prompt"] == chat_messages(COMMAND["sentence"], "Map: book near table")
    # the non-command has no map: it gets the only command's, so the line does not give commands away
    assert examples[1]["prompt"][1]["content"] == "the book is nice\nMap: book"
    assert examples[0]["completion"][0]["content"] == canonical_text(
        {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the table"}}]})


def test_a_share_of_the_examples_gets_the_line_the_same_one_on_every_run():
    records = [COMMAND] * 200
    first = sft_examples(records, map_prompt=0.5, seed=3)
    with_line = sum("\nMap:" in e["prompt"][1]["content"] for e in first)
    assert 60 < with_line < 140                       # about half: 200 seeded draws
    assert sft_examples(records, map_prompt=0.5, seed=3) == first
    assert sft_examples(records, map_prompt=0.5, seed=4) != first


def test_map_prompt_needs_a_share_and_a_command_with_a_map():
    with pytest.raises(ValueError, match="map_prompt"):
        TrainConfig.from_params({"map_prompt": 1.5})
    with pytest.raises(ValueError, match="no training command has a map"):
        sft_examples([NONCOMMAND, {**COMMAND, "map": None}], map_prompt=1.0)


def test_an_adapter_says_whether_it_was_trained_with_the_map(tmp_path):
    assert not trained_with_map(None)
    assert not trained_with_map(tmp_path)                       # no train_config.json: an adapter of old
    (tmp_path / "train_config.json").write_text(json.dumps({"map_prompt": 0.0}))
    assert not trained_with_map(tmp_path)
    (tmp_path / "train_config.json").write_text(json.dumps({"map_prompt": 0.5}))
    assert trained_with_map(tmp_path)


class NoteTaker:
    """A method whose adapter was trained with the map line: records the notes it is asked with."""

    map_prompt = True

    def __init__(self):
        self.notes = []

    def predict_many(self, sentences, notes=None):
        self.notes.append(notes)
        command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the book"}}]}
        return [{"output": canonical_text(command), "command": command, "attempts": [], "confidence": 1.0}
                for _ in sentences]


def test_the_parser_sends_the_map_line_only_with_a_map(monkeypatch, tmp_path):
    method = NoteTaker()
    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: method)
    monkeypatch.chdir(tmp_path)
    parser = parser_module.CommandParser("notes")
    parser.predict_many(["take the book"])
    parser.predict_many(["take the book", "take the mug"], [MAP, None])
    assert method.notes == [None, ["Map: book", None]]
