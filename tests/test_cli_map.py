"""`robocmd parse --map FILE`: the command grounded in the robot's map; a wrong map file is a one-line error, exit 2."""

from __future__ import annotations

import json

import pytest
from conftest import GO

from robocmd import cli


def kitchen(atom: str, **changes) -> dict:
    entity = {"atom": atom, "type": "Kitchen", "lexical_references": ["kitchen"], "coordinates": {"x": 1, "y": 2, "z": 0},
              "contain_ability": False, "support_ability": False}
    return {**entity, **changes}


def test_a_map_file_grounds_the_command(echo, tmp_path, capsys):
    (tmp_path / "map.json").write_text(json.dumps({"entities": [kitchen("kitchen_1")]}), encoding="utf-8")
    assert cli.main(["parse", "--map", "map.json", "go to the kitchen"]) == 0
    assert json.loads(capsys.readouterr().out) == {**GO, "groundings": [{"Goal": "kitchen_1"}]}


@pytest.mark.parametrize("text, problem", [
    ('{"entities": [', "not JSON"),
    (json.dumps({"entities": [{k: v for k, v in kitchen("k").items() if k != "atom"}]}), "entities[0]: no 'atom'"),
    (json.dumps({"entities": [kitchen("k", coordinates={"x": "1", "y": 2, "z": 0})]}),
     "entities[0].coordinates.x: '1' is not a number"),
])
def test_a_malformed_map_file_is_one_line_naming_file_and_problem(echo, tmp_path, capsys, text, problem):
    (tmp_path / "bad.json").write_text(text, encoding="utf-8")
    assert cli.main(["parse", "--map", "bad.json", "go to the kitchen"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("robocmd parse: --map bad.json: ") and problem in captured.err
    assert echo.calls == []


def test_a_missing_map_file_is_exit_2(echo, capsys):
    assert cli.main(["parse", "--map", "nowhere.json", "go to the kitchen"]) == 2
    assert "--map nowhere.json: cannot read it" in capsys.readouterr().err


def test_input_lines_carry_their_own_map_else_the_map_files(echo, tmp_path, capsys):
    (tmp_path / "map.json").write_text(json.dumps({"entities": [kitchen("kitchen_1")]}), encoding="utf-8")
    lines = [{"sentence": "go to the kitchen", "map": {"entities": [kitchen("kitchen_7")]}},
             {"sentence": "go to the kitchen"},
             {"sentence": "go to the kitchen", "map": {"entities": [{"type": "Kitchen"}]}}]
    (tmp_path / "in.jsonl").write_text("".join(json.dumps(line) + "\n" for line in lines), encoding="utf-8")
    assert cli.main(["parse", "--map", "map.json", "--input", "in.jsonl"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["command"].get("groundings") for r in rows] == [[{"Goal": "kitchen_7"}], [{"Goal": "kitchen_1"}], None]
    # a line's malformed map refuses that line only, saying why (no map, so no groundings)
    assert rows[2]["command"] == {"frames": []}
    assert rows[2]["attempts"][-1]["error"] == "semantic map: entities[0]: no 'atom'"
