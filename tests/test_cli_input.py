"""`robocmd parse --input`: one output line per input line, whatever the line holds."""

from __future__ import annotations

import json

from conftest import GO

from robocmd import cli
from robocmd.inputs import read_input_lines


def _parse(path, capsys) -> list[dict]:
    assert cli.main(["parse", "--input", str(path)]) == 0
    return [json.loads(line) for line in capsys.readouterr().out.splitlines()]


def test_every_line_gets_an_answer_blank_and_undecodable_ones_included(echo, tmp_path, capsys):
    path = tmp_path / "commands.txt"
    path.write_bytes(b"go to the kitchen\n\n   \nbring the \xff book\r\ngo to the kitchen\r\n")
    rows = _parse(path, capsys)
    assert len(rows) == 5
    assert [r["sentence"] for r in rows] == ["go to the kitchen", "", "   ", None, "go to the kitchen"]
    for blank in rows[1:3]:
        assert blank["command"] == {"frames": []} and blank["attempts"][-1]["kind"] == "input"
    bad = rows[3]
    assert bad["command"] == {"frames": []} and bad["attempts"][-1]["kind"] == "input"
    assert "line 4" in bad["attempts"][-1]["error"] and "UTF-8" in bad["attempts"][-1]["error"]
    assert rows[0]["command"] == rows[4]["command"] == GO  # the rest of the file is parsed
    assert echo.seen == ["go to the kitchen", "go to the kitchen"]


def test_jsonl_lines_are_sentence_objects_and_id_and_map_pass_through(echo, tmp_path, capsys):
    path = tmp_path / "commands.jsonl"
    room = {"entities": [{"atom": "kitchen_1", "type": "Kitchen", "lexical_references": ["kitchen"],
                          "coordinates": {"x": 1, "y": 2, "z": 0}, "contain_ability": False, "support_ability": False}]}
    lines = [json.dumps({"sentence": "go to the kitchen", "id": "a", "map": room, "frames": ["not copied"]}),
             json.dumps({"text": "no sentence key"}), "not json", "", json.dumps({"sentence": "Go to the kitchen!"})]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    rows = _parse(path, capsys)
    assert len(rows) == 5
    assert rows[0]["id"] == "a" and rows[0]["map"] == room and "frames" not in rows[0]
    assert rows[0]["command"] == {**GO, "groundings": [{"Goal": "kitchen_1"}]}  # the line's map grounds it
    assert 'line 2: no "sentence" string' in rows[1]["attempts"][-1]["error"]
    assert "line 3: not JSON" in rows[2]["attempts"][-1]["error"]
    assert rows[3]["attempts"][-1] == {"kind": "input", "output": None, "error": "empty command"}
    assert rows[4]["command"] == GO and "map" not in rows[4]
    assert echo.seen == ["go to the kitchen", "go to the kitchen"]  # normalized by the parser


def test_a_final_newline_starts_no_line_and_a_missing_one_loses_none(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("x\ny\n")
    b.write_text("x\ny")
    assert [line.sentence for line in read_input_lines(a)] == [line.sentence for line in read_input_lines(b)] == ["x", "y"]
    (tmp_path / "c.txt").write_text("\n")
    assert [line.sentence for line in read_input_lines(tmp_path / "c.txt")] == [""]


def test_output_file_has_one_line_per_input_line(echo, tmp_path):
    path, out = tmp_path / "in.txt", tmp_path / "out.jsonl"
    path.write_text("go\n\ngo\n", encoding="utf-8")
    assert cli.main(["parse", "--input", str(path), "--output", str(out)]) == 0
    assert len(out.read_text(encoding="utf-8").splitlines()) == 3
