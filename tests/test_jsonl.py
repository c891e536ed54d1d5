import pytest

from robocmd.corpus.jsonl import read_jsonl, write_jsonl
from robocmd.files import atomic_write


def test_round_trip(tmp_path):
    path = tmp_path / "a" / "x.jsonl"
    assert write_jsonl(path, [{"id": "1", "t": "é"}, {"id": "2"}]) == 2
    assert read_jsonl(path, required=("id",)) == [{"id": "1", "t": "é"}, {"id": "2"}]


def test_broken_line_names_file_and_line(tmp_path):
    path = tmp_path / "p.jsonl"
    path.write_text('{"id": "1"}\n{"id": \n')
    with pytest.raises(ValueError, match=r"p.jsonl, line 2: not valid JSON"):
        read_jsonl(path)


def test_missing_field(tmp_path):
    path = tmp_path / "p.jsonl"
    path.write_text('{"id": "1"}\n')
    with pytest.raises(ValueError, match=r"line 1: missing field\(s\) command"):
        read_jsonl(path, required=("id", "command"))


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="run the stage"):
        read_jsonl(tmp_path / "none.jsonl")


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    path = tmp_path / "out.jsonl"
    path.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_write(path) as handle:
            handle.write("half")
            raise RuntimeError("killed")
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.jsonl"]
