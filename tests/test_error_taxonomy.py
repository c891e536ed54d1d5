"""The annotation-inconsistency rule and the error taxonomy, on hand-made commands with known answers."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from robocmd.evaluation.inconsistency import alike_key, ceiling, inconsistent_groups, slots, unavoidable_ids
from robocmd.evaluation.taxonomy import CATEGORIES, categorize, taxonomy

ROOT = Path(__file__).resolve().parents[1]
TAGS = {"bring": "VB", "get": "VB", "take": "VB", "the": "DT", "my": "PRP$", "me": "PRP", "on": "IN", "to": "TO",
        "red": "JJ"}


def entity(atom, x):
    return {"atom": atom, "type": atom.title(), "lexical_references": [atom], "coordinates": {"x": x, "y": 0, "z": 0},
            "contain_ability": False, "support_ability": False}


def record(cid, sentence, frames, positions):
    """A HuRIC-like record: tokens tagged from TAGS (NN otherwise), one map entity per noun at ``positions``
    (x coordinate), each noun's token grounded to it; ``frames``: (frame, [(element, first, last token id)])."""
    words = sentence.split()
    tokens = [{"id": i, "surface": w, "lemma": w, "pos": TAGS.get(w, "NN")} for i, w in enumerate(words, 1)]
    nouns = [t for t in tokens if t["pos"] == "NN"]
    entities = [entity(t["surface"], positions[t["surface"]]) for t in nouns]
    out_frames, command = [], []
    for name, elements in frames:
        out_frames.append({"frame": name, "elements": [
            {"type": e, "tokens": list(range(a, b + 1)), "text": " ".join(words[a - 1:b])} for e, a, b in elements]})
        command.append({"frame": name, "elements": {e: " ".join(words[a - 1:b]) for e, a, b in elements}})
    return {"id": cid, "sentence": sentence, "tokens": tokens, "frames": out_frames,
            "map": {"entities": entities}, "groundings": [{"token": t["id"], "atom": t["surface"]} for t in nouns],
            "command": {"frames": command}}


NEAR = {"wallet": 0, "pillow": 1, "catalogue": 0, "shelf": 1, "book": 0, "table": 1, "mug": 5}
JOINED = ("Bringing", [("Beneficiary", 2, 2), ("Theme", 3, 6)])
SPLIT = ("Bringing", [("Beneficiary", 2, 2), ("Theme", 3, 4), ("Source", 5, 6)])


def test_shape_collapses_content_words_and_determiners():
    shape, slot_of = slots(record("1", "bring my red mug to me", [("Bringing", [("Theme", 2, 4)])], {"mug": 0}))
    assert shape == ("bring", "D", "N", "to", "me")
    assert slot_of == {1: 0, 2: 1, 3: 2, 4: 2, 5: 3, 6: 4}


def test_near_and_far_make_commands_unalike():
    near = record("1", "get me the wallet on the pillow", [JOINED], NEAR)
    far = record("2", "get me the mug on the pillow", [SPLIT], NEAR)   # mug at 5, pillow at 1: far
    assert alike_key(near)[0] == alike_key(far)[0]
    assert alike_key(near)[1] == ((3, 6, True),) and alike_key(far)[1] == ((3, 6, False),)
    assert ceiling([near, far])["unavoidable_errors"] == 0


def test_two_readings_of_alike_commands_give_one_unavoidable_error():
    """Three alike commands (all pairs near): two joined, one split -> the split one is the minority:
    1 unavoidable error of 4 commands (with an unrelated fourth), ceiling 1 - 1/4 = 0.75."""
    records = [record("1", "get me the wallet on the pillow", [JOINED], NEAR),
               record("2", "get me my catalogue on the shelf", [SPLIT], NEAR),
               record("3", "get me the book on the table", [JOINED], NEAR),
               record("4", "take the mug", [("Taking", [("Theme", 2, 3)])], NEAR)]
    figures = ceiling(records)
    assert figures["inconsistent_groups"] == 1 and figures["commands_in_inconsistent_groups"] == 3
    assert figures["unavoidable_errors"] == 1 and figures["ceiling"] == 0.75
    assert figures["groups"][0]["readings"] == [["1", "3"], ["2"]]
    assert unavoidable_ids(inconsistent_groups(records)) == {"2"}


def test_ceiling_of_no_records_is_an_error():
    with pytest.raises(ValueError, match="no records"):
        ceiling([])


def frames(*frames):
    return {"frames": [{"frame": f, "elements": e} for f, e in frames]}


GOLD = frames(("Bringing", {"Theme": "the book", "Goal": "on the table", "Beneficiary": "me"}))


@pytest.mark.parametrize("predicted, category", [
    (None, "failed"),
    ({"frames": [{"frame": "Bringing", "elements": {"Theme": 3}}]}, "failed"),
    (frames(("Bringing", {"Theme": "the book", "Goal": "on the table", "Beneficiary": "me"})), None),
    (frames(("Taking", {"Theme": "the book on the table"})), "Taking vs Bringing"),
    (frames(("Placing", {"Theme": "the book", "Goal": "on the table"})), "frame"),
    (frames(("Bringing", {"Theme": "the book", "Goal": "on the table", "Beneficiary": "me"}), ("Motion", {})), "frame"),
    (frames(("Bringing", {"Theme": "the book", "Goal": "on the table"})), "pronoun, me/you"),
    (frames(("Bringing", {"Theme": "the book on the table", "Beneficiary": "me"})), "attachment"),
    (frames(("Bringing", {"Theme": "the book", "Source": "on the table", "Beneficiary": "me"})), "element name"),
    (frames(("Bringing", {"Theme": "the book", "Beneficiary": "me"})), "element missing or extra"),
    (frames(("Bringing", {"Theme": "the red book", "Goal": "on the table", "Beneficiary": "me"})), "span boundary"),
    (frames(("Bringing", {"Theme": "a lamp", "Goal": "on the table", "Beneficiary": "me"})), "other"),
])
def test_each_category(predicted, category):
    assert categorize(predicted, GOLD) == category


def test_annotation_inconsistency_comes_before_the_shape_of_the_error():
    said = frames(("Bringing", {"Theme": "the book on the table", "Beneficiary": "me"}))
    assert categorize(said, GOLD, inconsistent=True) == "annotation inconsistency"
    assert categorize(GOLD, GOLD, inconsistent=True) is None


def test_taxonomy_counts_add_up_to_the_errors():
    """4 commands: 1 right, 1 failed, 2 attachment -> 3 errors, EM 0.25, attachment share 2/3 = 0.667."""
    attach = frames(("Bringing", {"Theme": "the book on the table", "Beneficiary": "me"}))
    result = taxonomy({"a": GOLD, "b": None, "c": attach, "d": attach}, {k: GOLD for k in "abcd"})
    assert result["errors"] == 3 and result["exact_match"] == 0.25
    assert result["categories"]["attachment"] == {"errors": 2, "share": 0.667, "ids": ["c", "d"]}
    assert sum(c["errors"] for c in result["categories"].values()) == 3
    assert list(result["categories"]) == list(CATEGORIES)


def test_taxonomy_names_commands_without_predictions():
    with pytest.raises(ValueError, match="have no prediction"):
        taxonomy({}, {"a": GOLD})


def test_script_prints_the_table(tmp_path):
    records = [record("1", "get me the wallet on the pillow", [JOINED], NEAR),
               record("2", "get me my catalogue on the shelf", [SPLIT], NEAR),
               record("3", "take the mug", [("Taking", [("Theme", 2, 3)])], NEAR)]
    corpus, test, predictions = tmp_path / "huric.jsonl", tmp_path / "test.jsonl", tmp_path / "cv_pooled" / "m.jsonl"
    corpus.write_text("".join(json.dumps(r) + "\n" for r in records))
    test.write_text(json.dumps({"id": "3"}) + "\n")
    predictions.parent.mkdir()
    joined = {"frames": [{"frame": "Bringing",
                          "elements": {"Beneficiary": "me", "Theme": "my catalogue on the shelf"}}]}
    predictions.write_text(json.dumps({"id": "1", "command": records[0]["command"]}) + "\n"
                           + json.dumps({"id": "2", "command": joined}) + "\n")
    out = subprocess.run([sys.executable, "scripts/error_taxonomy.py", str(predictions), "--records", str(corpus),
                          "--exclude", str(test), "--json", str(tmp_path / "t.json")],
                         cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert "| annotation inconsistency | 1 |" in out and "| **wrong, of commands** | 1 of 2 |" in out
    assert "ceiling 0.5000" in out
    assert json.loads((tmp_path / "t.json").read_text())["methods"]["m"]["errors"] == 1
