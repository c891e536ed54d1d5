"""The lexicon builder: known counts on hand-written records, and it never reads the test split."""

from __future__ import annotations

import builtins
import json
import sys
from pathlib import Path

import pytest

from robocmd.nlu.lexicon import (
    add_prior_signatures, add_prior_verbs, build_lexicon, head_word, licensed_frames, load_lexicon, load_prior_verbs,
    prepositions_view, save_lexicon, signature, training_lexicon,
)

ROOT = Path(__file__).resolve().parent.parent


def record(rid, words, frames):
    """frames: [(frame, lu_ids, [(element, ids)])] over 1-based word ids."""
    tokens = [{"id": i, "surface": w, "lemma": w, "pos": ""} for i, w in enumerate(words, start=1)]
    text = lambda ids: " ".join(words[i - 1] for i in ids)  # noqa: E731
    return {"id": rid, "sentence": " ".join(words), "tokens": tokens, "frames": [
        {"frame": f, "lexical_unit": {"tokens": lu, "text": text(lu)},
         "elements": [{"type": e, "tokens": ids, "text": text(ids), "head": words[ids[-1] - 1]} for e, ids in els]}
        for f, lu, els in frames]}


RECORDS = [
    record("a", "carry the mug to the porch".split(), [("Bringing", [1], [("Theme", [2, 3]), ("Goal", [4, 5, 6])])]),
    record("b", "could you carry me the lamp".split(),
           [("Bringing", [3], [("Agent", [2]), ("Beneficiary", [4]), ("Theme", [5, 6])])]),
    record("c", "switch the heater off".split(),
           [("Change_operational_state", [1], [("Device", [2, 3]), ("Operational_state", [4])])]),
]


@pytest.mark.parametrize("words, before, expected", [
    (["to", "the", "porch"], False, "pp:to"),          # opened by a preposition
    (["the", "mug", "on", "the", "shelf"], False, "np+on"),  # the inner preposition, by name
    (["the", "cup", "on", "the", "shelf", "in", "the", "den"], False, "np+on+2"),  # two or more
    (["to", "the", "table", "in", "the", "kitchen"], False, "pp:to+in"),
    (["the", "top", "of", "the", "shelf"], False, "np"),  # "of" does not count
    (["off"], False, "w:off"),                           # a closed-class word alone
    (["me"], False, "w:me"),
    (["lamp"], False, "np"),                             # a bare noun is a noun phrase
    (["the", "bed"], True, "pre:np"),                    # before the verb
])
def test_signature(words, before, expected):
    assert signature(words, before) == expected


@pytest.mark.parametrize("words, expected", [
    (["to", "the", "kitchen"], "kitchen"), (["the", "box", "on", "the", "left"], "box"), (["on"], "on"),
    (["me"], "me"), (["the", "red", "cup", "that", "is", "here"], "cup"), (["the", "top", "of", "it"], "top"),
])
def test_head_word(words, expected):
    assert head_word(words) == expected


def test_heads_counted_per_frame():
    lex = build_lexicon(RECORDS)
    assert lex["heads"]["Bringing"]["porch"] == {"Goal": 1}
    assert lex["heads"]["Bringing"]["me"] == {"Beneficiary": 1}
    assert lex["heads"]["Change_operational_state"]["off"] == {"Operational_state": 1}


def test_known_counts():
    lex = build_lexicon(RECORDS)
    # "carry" evokes Bringing twice (a, b); "switch" once.
    assert lex["verbs"] == {"carry": {"Bringing": 2}, "switch": {"Change_operational_state": 1}}
    assert lex["slots"]["Bringing"]["Theme"] == {"np": 2}
    assert lex["slots"]["Bringing"]["Goal"] == {"pp:to": 1}
    assert lex["slots"]["Bringing"]["Beneficiary"] == {"w:me": 1}
    # "you" before the verb is the addressee, not a slot
    assert lex["addressee"] == {"Bringing": {"Agent": 1}}
    assert "Agent" not in lex["slots"]["Bringing"]
    assert lex["element_sets"]["Bringing"] == {"Beneficiary|Theme": 1, "Goal|Theme": 1}
    assert prepositions_view(lex) == {"to": {"Bringing.Goal": 1}}


def test_pure_and_deterministic():
    assert build_lexicon(RECORDS) == build_lexicon(list(RECORDS))
    assert json.dumps(build_lexicon(RECORDS)) == json.dumps(build_lexicon(RECORDS))


def test_save_load_round_trip(tmp_path):
    lex = build_lexicon(RECORDS)
    save_lexicon(lex, tmp_path / "lex.json")
    loaded = load_lexicon(tmp_path / "lex.json")
    assert {k: v for k, v in loaded.items() if k != "prepositions"} == json.loads(json.dumps(lex))


def test_load_missing_says_what_to_do(tmp_path):
    with pytest.raises(FileNotFoundError, match="dvc repro lexicon"):
        load_lexicon(tmp_path / "nope.json")


def _stage(monkeypatch, train, output):
    """The lexicon stage module, its params pointed at ``train`` and ``output``."""
    import importlib

    monkeypatch.syspath_prepend(str(ROOT / "stages"))
    sys.modules.pop("lexicon", None)
    stage = importlib.import_module("lexicon")
    monkeypatch.setattr(stage, "load_params", lambda name, cls: cls(train=str(train), output=str(output)))
    return stage


def test_stage_never_reads_the_test_split(tmp_path, monkeypatch):
    """The stage opens only lexicon.train; a test split beside it is never opened."""
    split = tmp_path / "data" / "split"
    split.mkdir(parents=True)
    with (split / "train.jsonl").open("w") as f:
        for r in RECORDS:
            f.write(json.dumps(r) + "\n")
    (split / "test.jsonl").write_text("this file must not be read\n")
    stage = _stage(monkeypatch, split / "train.jsonl", tmp_path / "lexicon.json")
    opened = []
    real_open, real_path_open = builtins.open, Path.open

    def spy_open(file, *a, **k):
        opened.append(str(file))
        return real_open(file, *a, **k)

    def spy_path_open(self, *a, **k):
        opened.append(str(self))
        return real_path_open(self, *a, **k)

    monkeypatch.setattr(builtins, "open", spy_open)
    monkeypatch.setattr(Path, "open", spy_path_open)
    stage.main()
    monkeypatch.undo()
    assert any(Path(p).name == "train.jsonl" for p in opened), opened  # the spy sees what the stage reads
    assert not any("test" in Path(p).name for p in opened), opened
    assert load_lexicon(tmp_path / "lexicon.json")["records"] == len(RECORDS)


@pytest.mark.parametrize("name", ["test.jsonl", "dev.jsonl"])
def test_stage_refuses_anything_but_the_training_split(tmp_path, monkeypatch, name):
    stage = _stage(monkeypatch, tmp_path / name, tmp_path / "l.json")
    with pytest.raises(SystemExit, match="training split only"):
        stage.main()


def test_prior_verbs_fill_only_what_training_never_saw(tmp_path):
    lexicon = build_lexicon([record("1", ["go", "to", "the", "kitchen"], [("Motion", [1], [("Goal", [2, 3, 4])])]),
                             record("2", ["take", "it"], [("Taking", [1], [("Theme", [2])])])])
    prior = tmp_path / "verbs.tsv"
    prior.write_text("# frame\tverb\nMotion\tdrive\nMotion\ttake\nMotion\tgo\nFlying\tfly\nTaking\tgrab\n", encoding="utf-8")
    out = add_prior_verbs(lexicon, load_prior_verbs(prior))
    assert out["verbs"] == {"drive": {"Motion": 1}, "go": {"Motion": 1}, "grab": {"Taking": 1}, "take": {"Taking": 1}}
    assert out["prior_verbs"] == ["drive", "grab"]      # "take" keeps its training counts; no frame "Flying" to add
    assert out["frames"] == lexicon["frames"] and "prior_verbs" not in lexicon   # pure


def test_prior_signatures_fill_the_action_lists_elements_of_the_trained_frames():
    lexicon = build_lexicon([record("1", ["go", "to", "the", "kitchen", "slowly"],
                                    [("Motion", [1], [("Goal", [2, 3, 4]), ("Manner", [5])])])])
    elements_of = {"Motion": ["Goal", "Manner", "Path"], "Cotheme": ["Manner"]}
    out = add_prior_signatures(lexicon, elements_of, {"Manner": ["w:slowly", "w:closely"], "Path": ["pp:via"],
                                                      "Angle": ["pp:by"]})
    assert out["slots"]["Motion"] == {"Goal": {"pp:to": 1}, "Manner": {"w:closely": 1, "w:slowly": 1},
                                      "Path": {"pp:via": 1}}
    assert "Cotheme" not in out["slots"]   # a frame training never saw gets nothing; Motion has no Angle
    assert out["prior_signatures"] == ["Motion.Manner w:closely", "Motion.Path pp:via"]   # "slowly" was seen
    assert "prior_signatures" not in lexicon and "Path" not in lexicon["slots"]["Motion"]   # pure


def test_the_stages_lexicon_has_the_prior_signatures():
    lexicon = training_lexicon([record("1", ["follow", "me"], [("Cotheme", [1], [("Cotheme", [2])])])])
    assert lexicon["slots"]["Cotheme"]["Manner"]["w:closely"] == 1 and "Cotheme.Path pp:via" in lexicon["prior_signatures"]


def test_the_shipped_prior_verbs_load_and_a_bad_line_names_itself(tmp_path):
    shipped = load_prior_verbs(ROOT / "grammars/frame_verbs.tsv")
    assert shipped["fetch"] == ["Bringing"] and sorted(shipped["shut"]) == ["Change_operational_state", "Closure"]
    bad = tmp_path / "bad.tsv"
    bad.write_text("Motion\tdrive\nMotion drive\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"bad.tsv:2: expected 'frame<TAB>verb'"):
        load_prior_verbs(bad)


def test_licensed_frames_are_those_of_the_verbs_found():
    lexicon = {"verbs": {"take": {"Bringing": 3, "Taking": 5}, "go": {"Motion": 9}, "pick up": {"Taking": 1},
                         "look for": {"Searching": 2}}}
    assert licensed_frames(lexicon, ["take", "the", "cup"]) == ["Bringing", "Taking"]
    assert licensed_frames(lexicon, ["pick", "up", "the", "cup", "and", "go"]) == ["Motion", "Taking"]
    assert licensed_frames(lexicon, ["look", "at", "the", "cup"]) == []   # a multi-word verb needs all its words
    assert licensed_frames(lexicon, ["retake", "it"]) == []               # whole words only
    assert licensed_frames(lexicon, ["take", "it"], min_verb_count=4) == ["Taking"]
