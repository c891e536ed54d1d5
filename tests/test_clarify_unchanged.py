"""No figure moves unseen (issue 28): on the test split, what grammar_nlu answers with and without the map, and what
the grounder names on the gold spans, are those of commit d279f13. It was c2a7290's (before issue 28) until the
grammar's two HuRIC rules (issue 30, 80d467c: one record moved, 2184, confidence only), then 80d467c's until the
grammar and map-fit changes of d279f13 (issue 30), which moved 10 records of the test split: without the map 3341
("let 's go ...": Theme "'s") and 3529 (Angle "by 60 degrees", no longer "... quickly"); with the map also 2640,
2660 and 3369 (Closure: Containing_object or Container_portal by the map's contain_ability) and, with or without it, the confidence
alone of 2195, 3051, 3112, 3353, 3354 and 3493. The gold-span groundings did not move.

Issue 40 (words the map does not list, matched by meaning) moved the gold-span groundings of three test records, each
up, to its gold atom: 3306 "close the shutters" (a kind of blind, WordNet), 3314 "turn on my pc" (a
kind of computer, WordNet) and 3353 "put the can in the trash" (a synonym of the map's "rubbish"). Every other record
is as it was.

The fixture (tests/fixtures/grounded_test_split_d279f13.json) is scripts/dump_grounded.py's output of that
commit on data/split/test.jsonl: every key of every result without a map, the keys a result had with a map
(output, command with its groundings, confidence, attempts, ...), and the gold-span groundings. The parser part
needs the pipeline's lexicon as it was then (its hash is in the fixture); a changed lexicon changes frames for
reasons of its own, so that part is skipped, saying so. All 656 commands: scripts/dump_grounded.py --compare.
"""

from __future__ import annotations

import hashlib
import json

import pytest
from conftest import ROOT

from robocmd.corpus.huric import gold_command
from robocmd.corpus.jsonl import read_jsonl
from robocmd.grounding.choice import ground

FIXTURE = json.loads((ROOT / "tests/fixtures/grounded_test_split_d279f13.json").read_text(encoding="utf-8"))
TEST = ROOT / "data/split/test.jsonl"
LEXICON = ROOT / "data/lexicon.json"
OLD_KEYS = ("output", "command", "confidence", "attempts", "normalized", "stripped", "raw_confidence", "speech_act")


def _sha(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def records():
    if not TEST.is_file() or _sha(TEST) != FIXTURE["test_split_sha256"]:
        pytest.skip("data/split/test.jsonl is missing or not the split of the fixture: run stages/convert.py, split.py")
    return read_jsonl(TEST)


MOVED_UP = {"3306", "3314", "3353"}  # issue 40: now their gold groundings (module docstring)


def test_gold_span_groundings_are_those_of_before(records):
    for record in records:
        gold = gold_command(record, grounded=True)
        expected = gold["groundings"] if record["id"] in MOVED_UP else FIXTURE["records"][record["id"]]["gold_spans"]
        assert ground(gold, record["tokens"], record["map"]) == expected, record["id"]


def test_grammar_nlu_answers_as_before_with_and_without_the_map(records):
    if not LEXICON.is_file() or _sha(LEXICON) != FIXTURE["lexicon_sha256"]:
        pytest.skip("data/lexicon.json is not the lexicon the fixture was made with (frames would differ for that "
                    "reason alone); compare with scripts/dump_grounded.py --compare instead")
    from robocmd.parser import CommandParser

    parser = CommandParser("grammar_nlu", lexicon=LEXICON, **FIXTURE["grammar_nlu_params"])
    sentences = [r["sentence"] for r in records]
    plain = parser.predict_many(sentences)
    mapped = parser.predict_many(sentences, [r["map"] for r in records])
    for record, a, b in zip(records, plain, mapped):
        old = FIXTURE["records"][record["id"]]
        assert a == old["no_map"], record["id"]  # without a map: every key, byte for byte
        assert {k: b[k] for k in OLD_KEYS if k in b} == old["map"], record["id"]
        assert set(b) - set(OLD_KEYS) == {"references", "clarification", "executable"}
