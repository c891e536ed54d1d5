"""The evaluate stage's figures on a hand-made predictions folder, with hand-derived answers."""

from __future__ import annotations

import json

import pytest

from robocmd.evaluation.scoring import evaluate_method, headline

GO = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}
TAKE = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}}]}
NONE = {"frames": []}


def _write(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))


def _pred(id_, command, confidence):
    return {"id": id_, "sentence": "s", "output": "", "command": command, "attempts": [], "confidence": confidence}


@pytest.fixture
def folders(tmp_path):
    split, preds = tmp_path / "split", tmp_path / "pred"
    # the references carry their gold atoms (as gold_command(record, grounded=True) writes them)
    _write(split / "test.jsonl", [{"id": "1", "command": {**GO, "groundings": [{"Goal": "kitchen_1"}]}},
                                  {"id": "2", "command": {**TAKE, "groundings": [{"Theme": "mug_1"}]}}])
    _write(preds / "test.jsonl", [_pred("1", GO, 0.9), _pred("2", NONE, 0.6)])   # right; abstained
    _write(preds / "typed.jsonl", [_pred("1", GO, 0.9), _pred("2", None, 0.0)])  # right; failed
    _write(split / "dev.jsonl", [{"id": "d1", "command": GO}, {"id": "d2", "command": GO}, {"id": "d3", "command": TAKE}])
    _write(preds / "dev.jsonl", [_pred("d1", GO, 0.9), _pred("d2", TAKE, 0.5), _pred("d3", TAKE, 0.8)])  # 2 of 3
    _write(preds / "wrapped.jsonl", [_pred("1", NONE, 0.9), _pred("2", None, 0.0)])  # wrong; failed
    _write(preds / "test_map.jsonl", [_pred("1", {**GO, "groundings": [{"Goal": "kitchen_1"}]}, 0.9),   # both right
                                      _pred("2", {**TAKE, "groundings": [{"Theme": "mug_2"}]}, 0.8)])  # frames right, atom wrong
    _write(preds / "noncommands.jsonl", [_pred("n1", TAKE, 0.7), _pred("n2", NONE, 0.9), _pred("n3", None, 0.0)])
    _write(split / "noncommands_test.jsonl", [{"id": "n1", "category": "report"}, {"id": "n2", "category": "report"},
                                              {"id": "n3", "category": "prohibition"}])
    return preds, split


def test_trust_figures(folders):
    """false action: n1 acts, n2 chose no frames, n3 failed (no action) -> 1/3.
    false abstain: test "2" chose no frames on purpose -> 1/2. typed EM: 1/2; wrapped EM: 0.
    by category: report n1 acts, n2 not -> 1/2; prohibition n3 failed -> 0 (listed in CATEGORIES order).
    ECE, 10 bins: "1" conf 0.9 right (bin 9: |1 - 0.9| = 0.1), "2" conf 0.6 wrong (bin 6: 0.6);
    each weighs 1/2 -> 0.05 + 0.3 = 0.35."""
    details, scores = evaluate_method(*folders, resamples=100, seed=0, bins=10)
    trust = details["trust"]
    assert trust["false_action_rate"] == pytest.approx(1 / 3)
    assert trust["false_abstain_rate"] == 0.5
    assert trust["exact_match_typed"] == 0.5 and trust["exact_match_wrapped"] == 0.0
    assert list(trust["false_action_by_category"].items()) == [("prohibition", 0.0), ("report", 0.5)]
    assert trust["ece"] == pytest.approx(0.35)
    assert details["test"]["exact_match"] == 0.5 and details["test"]["failed_rate"] == 0.0
    assert details["typed"]["failed_rate"] == 0.5
    assert details["dev"]["exact_match"] == pytest.approx(2 / 3) and details["dev"]["n"] == 3
    assert [s["acts"] for s in scores["noncommands"]] == [True, False, False]
    assert [s["category"] for s in scores["noncommands"]] == ["report", "report", "prohibition"]


def test_map_figures(folders):
    """With the map: frames exact 2/2; gold grounded values: kitchen_1 right, mug_1 (said mug_2) wrong -> 1/2;
    grounded EM: only "1" has frames and every atom right -> 1/2."""
    details, scores = evaluate_method(*folders, resamples=100, seed=0)
    assert details["map"]["exact_match"] == 1.0 and details["map"]["n"] == 2
    assert details["map"]["grounding_accuracy"] == 0.5 and details["map"]["grounded_em"] == 0.5
    assert [s["exact"] for s in scores["test_map"]] == [True, True]
    row = headline(details)
    assert (row["em_map"], row["grounding_accuracy"], row["grounded_em"]) == (1.0, 0.5, 0.5)


def test_grounded_reference_reads_the_annotated_atoms():
    from robocmd.evaluation.scoring import grounded_reference
    record = {"id": "9", "command": GO, "frames": [{"frame": "Motion", "elements": [
        {"type": "Goal", "text": "to the kitchen", "atom": "kitchen_1"}]}]}
    assert grounded_reference(record) == {**GO, "groundings": [{"Goal": "kitchen_1"}]}
    assert grounded_reference({"id": "9", "command": GO}) == GO


def test_headline_names_every_figure_of_the_table(folders):
    row = headline(evaluate_method(*folders, resamples=100, seed=0)[0])
    assert list(row) == ["em", "em_low", "em_high", "sim", "sim_low", "sim_high", "sim_valid", "failed",
                         "em_typed", "em_wrapped", "em_map", "grounding_accuracy", "grounded_em", "false_action", "false_abstain", "ece", "false_action_by_category"]
    assert (row["em"], row["false_action"], row["ece"]) == (0.5, 0.3333, 0.35)
    assert row["em_wrapped"] == 0.0 and row["false_action_by_category"] == {"prohibition": 0.0, "report": 0.5}


def test_a_non_command_without_a_category_is_an_error(folders):
    preds, split = folders
    _write(split / "noncommands_test.jsonl", [{"id": "n1", "category": "report"}])
    with pytest.raises(ValueError, match="n2"):
        evaluate_method(preds, split, resamples=100)


def test_a_method_without_confidences_has_no_ece(folders):
    preds, split = folders
    rows = [json.loads(line) for line in (preds / "test.jsonl").read_text().splitlines()]
    _write(preds / "test.jsonl", [{k: v for k, v in r.items() if k != "confidence"} for r in rows])
    assert evaluate_method(preds, split, resamples=100)[0]["trust"]["ece"] is None
