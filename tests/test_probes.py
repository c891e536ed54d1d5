"""The standing probes (stages probe_sets and probes): the sets built from a corpus record, and their counts.

One HuRIC-format command, "take the mug" in a map with a mug, a table and a robot, is built into both probe sets
and scored with the grounder alone on the gold frames (robocmd.evaluation.probes.gold_results); the hand-made
cases check the counting rules (what is reached, asked, right) against answers worked out by hand.
"""

from __future__ import annotations

from conftest import entity_xml, hrc, semantic_map_xml, write_corpus

from robocmd.corpus.huric import read_corpus
from robocmd.evaluation.probe_sets import clarify_cases, determiner_cases, plural
from robocmd.evaluation.probes import (
    clarify_counts,
    determiner_counts,
    gold_results,
    grounding_counts,
    round_trip_counts,
    target_ref,
)

MAP = semantic_map_xml([entity_xml("mug_1484050000001", "Mug", ["mug"], (1.0, 0.0, 0.0)),
                        entity_xml("table_1484050000002", "Table", ["table"], (1.5, 0.0, 0.0), support="true"),
                        entity_xml("robot_1484050000003", "Robot", ["robot"], (5.0, 0.0, 0.0))],
                       [(3, "mug_1484050000001")])


def records(tmp_path):
    write_corpus(tmp_path / "huric", {"A/1.hrc": hrc("1", "take the mug", [("Taking", [1], [("Theme", [2, 3], 3)])],
                                                     extra=MAP)})
    return read_corpus(tmp_path / "huric")


def test_plural():
    assert [plural(w) for w in ("glass", "battery", "mug", "day", "box")] == ["glasses", "batteries", "mugs", "days",
                                                                               "boxes"]


def test_determiner_cases_of_one_command_and_the_grounder_gets_each_right(tmp_path):
    cases = determiner_cases(records(tmp_path), "train")
    # the map holds one robot, and the mug is nearer to it than its twin (put far from everything): both superlatives
    assert [(c["kind"], c["sentence"]) for c in cases] == [
        ("indefinite", "take a mug"), ("plural", "take both mugs"), ("definite", "take the mug"),
        ("superlative", "take the closest mug"), ("superlative", "take the farthest mug")]
    assert [c["case"] for c in cases] == [f"train-{n}" for n in range(5)]
    assert cases[3]["expect"] == "mug_1484050000001" and cases[4]["expect"] == cases[4]["twin"]
    assert determiner_counts(cases, gold_results(cases)) == {
        "cases": 5, "not_reached": 0, "definite": 1, "definite_right": 1, "indefinite": 1, "indefinite_right": 1,
        "plural": 1, "plural_right": 1, "superlative": 2, "superlative_right": 2}


def test_clarify_cases_of_one_command(tmp_path):
    cases = clarify_cases(records(tmp_path), "dev", vocabulary=None)
    assert [c["kind"] for c in cases] == ["unique", "twin", "named", "triple", "absent"]
    twin = cases[1]
    assert twin["expect"] == "ambiguous" and twin["target"]["atom"] == "mug_1484050000001"
    # the table is within NEAR_DISTANCE of the mug and supports things: a landmark answer "on"; no room in the map
    assert {f["kind"]: f["answer"] for f in twin["follow_ups"]}["landmark"] == "the one on the table"
    assert [e["atom"] for e in cases[4]["map"]["entities"]] == ["table_1484050000002", "robot_1484050000003"]


def test_clarify_counts_with_the_grounder_alone(tmp_path):
    cases = clarify_cases(records(tmp_path), "dev", vocabulary=None)
    results = gold_results(cases)

    def clarify(result, answer, semantic_map):   # nobody answers: every answer case stays unresolved
        return {**result, "error": "not answered"}

    n = clarify_counts(cases, results, clarify)
    assert (n["unique"], n["unique_asked"]) == (1, 0)
    assert (n["ambiguous"], n["asks"], n["guesses"], n["both_named"]) == (3, 3, 0, 3)   # twin, named, triple
    assert (n["told"], n["told_right"]) == (4, 4)   # the three ambiguous and the absent one
    # the twin's malformed answer is right (an error, the question unchanged); nothing else resolves; the twin
    # and the absent case each have a cancel
    assert (n["answer_malformed"], n["answer_malformed_ok"]) == (1, 1)
    assert (n["answer_name"], n["answer_name_ok"], n["answer_cancel"], n["answer_cancel_ok"]) == (2, 0, 2, 0)


def test_a_case_whose_element_has_other_words_is_not_reached():
    case = {"target": {"frame": 0, "element": "Theme", "index": 0, "value": "the mug"}}
    same = {"frame": 0, "element": "Theme", "index": 0, "value": "The mug", "status": "grounded"}
    moved = {**same, "frame": 1}
    assert target_ref(case, {"references": [moved, same]}) is same
    assert target_ref(case, {"references": [moved]}) is moved
    assert target_ref(case, {"references": [{**same, "value": "the mug on the table"}]}) is None


def test_grounding_counts_on_gold_frames(tmp_path):
    n = grounding_counts(records(tmp_path))
    assert (n["commands"], n["elements"], n["in_map"], n["in_map_right"], n["wrong"]) == (1, 1, 1, 1, 0)
    assert n["accuracy"] == 1.0 and sum(n["failures"].values()) == 0


def test_round_trip_counts_the_frames_parsed_back():
    gold = [{"id": "1", "command": {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}}]}},
            {"id": "2", "command": {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}}]
    said = []

    def parse(text):
        said.append(text)
        return {"frames": [{"frame": "Taking", "elements": {}}]}

    counts, misses = round_trip_counts(gold, parse)
    assert counts == {"commands": 2, "right": 1} and [m[0]["id"] for m in misses] == ["2"]
    assert said == ["grab the mug", "go to the kitchen"]
