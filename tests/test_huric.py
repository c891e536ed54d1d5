import pytest
from conftest import SHARED_HURIC, hrc, write_corpus

from robocmd.huric import HuricError, corpus_counts, gold_command, read_corpus, resolve_corpus_dir


def test_reads_every_command_with_subsets(corpus_dir):
    records = read_corpus(corpus_dir)
    assert [r["id"] for r in records] == ["1", "2", "3", "4", "5"]
    assert [r["subset"] for r in records] == ["A", "A", "B", "B", "B"]


def test_spans_heads_and_element_order(corpus_dir):
    record = read_corpus(corpus_dir)[0]
    assert record["sentence"] == "bring the book to the kitchen"
    assert record["tokens"][2] == {"id": 3, "surface": "book", "lemma": "book", "pos": "NN"}
    (frame,) = record["frames"]
    assert frame["lexical_unit"] == {"tokens": [1], "text": "bring"}
    # listed Goal first in the file; sentence order puts Theme first
    assert frame["elements"] == [
        {"type": "Theme", "tokens": [2, 3], "text": "the book", "head": "book"},
        {"type": "Goal", "tokens": [4, 5, 6], "text": "to the kitchen", "head": "kitchen"},
    ]


def test_frames_in_sentence_order(corpus_dir):
    record = read_corpus(corpus_dir)[1]
    assert [f["frame"] for f in record["frames"]] == ["Taking", "Motion"]
    assert gold_command(record) == {"frames": [
        {"frame": "Taking", "elements": {"Theme": "the mug"}},
        {"frame": "Motion", "elements": {"Goal": "to the bedroom"}},
    ]}


def test_repeated_element_becomes_a_list(corpus_dir):
    record = read_corpus(corpus_dir)[2]
    assert gold_command(record) == {"frames": [{"frame": "Motion", "elements": {"Goal": ["to the kitchen", "in the bathroom"]}}]}


def test_counts(corpus_dir):
    counts = corpus_counts(read_corpus(corpus_dir))
    assert counts["commands"] == 5 and counts["frames"] == 6 and counts["frame_types"] == 5
    assert counts["per_subset"] == {"A": 2, "B": 3}
    assert counts["per_element"]["Goal"] == 4


def test_head_outside_sentence_falls_back_to_last_token(tmp_path):
    write_corpus(tmp_path, {"x/9.hrc": hrc("9", "take the glass jar", [("Taking", [1], [("Theme", [2, 3, 4], 6)])])})
    with pytest.warns(UserWarning, match="semanticHead 6"):
        (record,) = read_corpus(tmp_path)
    assert record["frames"][0]["elements"][0]["head"] == "jar"


@pytest.mark.parametrize("text, problem", [
    ("<huricExample id='7'><commands>", "not well-formed XML"),
    (hrc("7", "go to the kitchen", [("Motion", [1], [("Goal", [2, 3, 9], 4)])]), "token '9'"),
    (hrc("7", "go to the kitchen", [("Motion", [], [("Goal", [2, 3, 4], 4)])]), "no lexical unit"),
    ("<huricExample id='7'><commands/></huricExample>", "no <commands>/<command>"),
])
def test_malformed_file_names_file_record_and_fix(tmp_path, text, problem):
    write_corpus(tmp_path, {"bad/7.hrc": text})
    with pytest.raises(HuricError, match=problem) as err:
        read_corpus(tmp_path)
    assert "7.hrc" in str(err.value) and "Fix:" in str(err.value)


def test_duplicate_id(tmp_path):
    write_corpus(tmp_path, {"a/1.hrc": hrc("1", "go", [("Motion", [1], [])]), "b/1.hrc": hrc("1", "go", [("Motion", [1], [])])})
    with pytest.raises(HuricError, match="duplicate command id"):
        read_corpus(tmp_path)


def test_empty_and_missing_corpus(tmp_path, monkeypatch):
    with pytest.raises(HuricError, match="no .hrc files"):
        read_corpus(tmp_path)
    monkeypatch.delenv("HURIC_DIR", raising=False)
    with pytest.raises(HuricError, match="github.com/crux82/huric"):
        resolve_corpus_dir(tmp_path / "nowhere")
    monkeypatch.setenv("HURIC_DIR", str(tmp_path))
    assert resolve_corpus_dir("ignored") == tmp_path.resolve()


@pytest.mark.skipif(not SHARED_HURIC.is_dir(), reason="the HuRIC corpus is not at ../shared/huric")
def test_real_corpus():
    with pytest.warns(UserWarning):
        records = read_corpus(SHARED_HURIC)
    counts = corpus_counts(records)
    assert (counts["commands"], counts["frame_types"], counts["element_types"]) == (656, 18, 34)
    for record in records:  # every gold reference is a valid command
        gold_command(record)
