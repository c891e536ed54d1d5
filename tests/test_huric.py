import pytest
from conftest import SHARED_HURIC, entity_xml, hrc, semantic_map_xml, write_corpus

from robocmd.corpus.huric import HuricError, corpus_counts, gold_command, read_corpus, resolve_corpus_dir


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
        {"type": "Theme", "tokens": [2, 3], "text": "the book", "head": "book", "atom": None},
        {"type": "Goal", "tokens": [4, 5, 6], "text": "to the kitchen", "head": "kitchen", "atom": None},
    ]
    # a file without <semanticMap> has an empty map and no links
    assert record["map"] == {"entities": []} and record["groundings"] == []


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


# "bring it on the red table": "it" is grounded to an atom of its own that the map does not list,
# as HuRIC does; "red" and "table" both link to the table; the Theme's head (2) is linked, the Goal's (6) too.
MAP_FILE = hrc("8", "bring it on the red table", [("Bringing", [1], [("Theme", [2], 2), ("Goal", [3, 4, 5, 6], 6)])],
               semantic_map_xml([entity_xml("table_1", "Table", ["table", "desk"], (1, 2.5, 0), support="true"),
                                 entity_xml("jar_2", "Jar", ["jar"], (-3, 0, 1.5), contain="true")],
                                [(6, "table_1"), (2, "it_9"), (5, "table_1")]))


def test_map_groundings_and_element_atoms(tmp_path):
    write_corpus(tmp_path, {"m/8.hrc": MAP_FILE})
    (record,) = read_corpus(tmp_path)
    assert record["map"] == {"entities": [
        {"atom": "table_1", "type": "Table", "lexical_references": ["table", "desk"],
         "coordinates": {"x": 1.0, "y": 2.5, "z": 0.0}, "contain_ability": False, "support_ability": True},
        {"atom": "jar_2", "type": "Jar", "lexical_references": ["jar"],
         "coordinates": {"x": -3.0, "y": 0.0, "z": 1.5}, "contain_ability": True, "support_ability": False},
    ]}
    assert record["groundings"] == [{"token": 2, "atom": "it_9"}, {"token": 5, "atom": "table_1"},
                                    {"token": 6, "atom": "table_1"}]  # in token order
    assert [(e["type"], e["atom"]) for e in record["frames"][0]["elements"]] == [("Theme", "it_9"), ("Goal", "table_1")]


def test_gold_command_with_groundings(tmp_path):
    write_corpus(tmp_path, {"m/8.hrc": MAP_FILE})
    (record,) = read_corpus(tmp_path)
    frames = [{"frame": "Bringing", "elements": {"Theme": "it", "Goal": "on the red table"}}]
    assert gold_command(record) == {"frames": frames}
    # the pronoun's own atom is kept: gold atoms are not checked against the map
    assert gold_command(record, grounded=True) == {"frames": frames, "groundings": [{"Theme": "it_9", "Goal": "table_1"}]}


def test_element_whose_head_is_not_linked_has_no_atom(tmp_path):
    text = hrc("8", "go to the kitchen", [("Motion", [1], [("Goal", [2, 3, 4], 4)])],
               semantic_map_xml([entity_xml("kitchen_1", "Kitchen", ["kitchen"])], [(3, "kitchen_1")]))
    write_corpus(tmp_path, {"m/8.hrc": text})
    (record,) = read_corpus(tmp_path)
    assert record["frames"][0]["elements"][0]["atom"] is None  # token 3 is linked, the head (4) is not


def _with_map(entities: list[str], groundings=()) -> str:
    return hrc("7", "go to the kitchen", [("Motion", [1], [("Goal", [2, 3, 4], 4)])],
               semantic_map_xml(entities, list(groundings)))


@pytest.mark.parametrize("text, problem", [
    (_with_map([entity_xml(None, "Kitchen", ["kitchen"])]), "entity 1 has no atom"),
    (_with_map([entity_xml("k_1", "Kitchen", ["kitchen"], ("far", 0, 0))]), r"coordinate x='far', not a number"),
    (_with_map([entity_xml("k_1", "Kitchen", ["kitchen"]), entity_xml("k_1", "Room", ["room"])]), "atom k_1 appears twice"),
    (_with_map([entity_xml("k_1", "", ["kitchen"])]), r"entity 1 \(k_1\) has no type"),
    (_with_map([entity_xml("k_1", "Kitchen", ["kitchen"], support="yes")]), "support_ability"),
    (_with_map([entity_xml("k_1", "Kitchen", ["kitchen"])], [(9, "k_1")]), "refers to token '9'"),
])
def test_malformed_map_names_file_command_and_fix(tmp_path, text, problem):
    write_corpus(tmp_path, {"bad/7.hrc": text})
    with pytest.raises(HuricError, match=problem) as err:
        read_corpus(tmp_path)
    assert "7.hrc, command 7" in str(err.value) and "Fix:" in str(err.value)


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
    # the figures: 1,528 links, 1,153 of 1,330 elements with a grounded head
    assert sum(len(r["groundings"]) for r in records) == 1528
    elements = [e for r in records for f in r["frames"] for e in f["elements"]]
    assert (len(elements), sum(1 for e in elements if e["atom"])) == (1330, 1153)
    for record in records:  # every gold reference is a valid command
        gold_command(record)
