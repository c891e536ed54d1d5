"""min_confidence is chosen on dev by replaying thresholds (robocmd.evaluation.thresholds), with hand-derived answers."""

from __future__ import annotations

import pytest

from robocmd.evaluation.thresholds import (
    calibrate, choose_threshold, cross_fitted_powers, fit_power, original_command, replay,
)
from robocmd.language.command import canonical_text
from robocmd.language.confidence import calibrated as calibrated_confidence

GO = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}
TAKE = {"frames": [{"frame": "Taking", "elements": {"Theme": "the mug"}}]}
NONE = {"frames": []}
REFS = {"a": GO, "b": GO}
# dev: "a" right at 0.9, "b" wrong at 0.3; one non-command acted on at 0.2, one answered with no frames
DEV = [{"id": "a", "command": GO, "confidence": 0.9, "attempts": []},
       {"id": "b", "command": TAKE, "confidence": 0.3, "attempts": []}]
NONCOMMANDS = [{"id": "n1", "command": TAKE, "confidence": 0.2, "attempts": []},
               {"id": "n2", "command": NONE, "confidence": 0.8, "attempts": []}]


def test_replay_at_zero_acts_on_everything():
    """t = 0: EM 1/2, no abstention, the non-command with frames acts (1/2): score (0.5 + 0.5) / 2 = 0.5."""
    row = replay(0.0, DEV, REFS, NONCOMMANDS)
    assert (row["exact_match"], row["false_abstain_rate"], row["false_action_rate"], row["score"]) == (0.5, 0.0, 0.5, 0.5)


def test_replay_above_a_wrong_command_abstains_on_it():
    """t = 0.3 keeps b (0.3 >= 0.3) but drops n1 (0.2): EM 1/2, action 0, score 0.75; t = 0.9 drops b too: same
    EM and score, one false abstention."""
    assert replay(0.3, DEV, REFS, NONCOMMANDS)["score"] == 0.75
    high = replay(0.9, DEV, REFS, NONCOMMANDS)
    assert (high["exact_match"], high["false_abstain_rate"], high["score"]) == (0.5, 0.5, 0.75)


def test_choose_takes_the_smallest_of_the_best():
    """Candidates 0, 0.2, 0.3, 0.8, 0.9 score 0.5, 0.5, 0.75, 0.75, 0.75: the smallest best is 0.3."""
    best, rows = choose_threshold(DEV, REFS, NONCOMMANDS)
    assert [r["min_confidence"] for r in rows] == [0.0, 0.2, 0.3, 0.8, 0.9]
    assert best["min_confidence"] == 0.3


def test_held_out_commands_bound_how_many_a_threshold_turns_away():
    """Held out: four commands at 0.1, 0.25, 0.5, 0.95. At most 1/4 turned away leaves 0 (0/4), 0.2 (1/4: 0.1 is
    below it); 0.3 would turn away 2/4. Of 0 and 0.2, both score 0.5: the smallest, 0."""
    held_out = [{"id": str(i), "command": GO, "confidence": c, "attempts": []} for i, c in enumerate((0.1, 0.25, 0.5, 0.95))]
    best, rows = choose_threshold(DEV, REFS, NONCOMMANDS, held_out, max_false_abstain=0.25)
    assert [(r["min_confidence"], r["held_out_false_abstain"]) for r in rows] == [(0.0, 0.0), (0.2, 0.25)]
    assert best["min_confidence"] == 0.0
    # without held-out commands the bound reads dev's own: 0.9 turns away "b" (1/2 > 0.25), 0.3 none
    assert choose_threshold(DEV, REFS, NONCOMMANDS, max_false_abstain=0.25)[0]["min_confidence"] == 0.3
    assert [r["min_confidence"] for r in choose_threshold(DEV, REFS, NONCOMMANDS, max_false_abstain=0.25)[1]] == \
        [0.0, 0.2, 0.3]


def test_an_unsure_answer_is_replayed_from_the_command_it_replaced():
    unsure = {"id": "a", "command": NONE, "confidence": 0.4,
              "attempts": [{"kind": "unsure", "output": canonical_text(GO), "error": "unsure"}]}
    assert original_command(unsure) == GO
    assert replay(0.0, [unsure], REFS, [])["exact_match"] == 1.0
    assert replay(0.5, [unsure], REFS, [])["false_abstain_rate"] == 1.0


@pytest.mark.parametrize("failed", [{"id": "a", "command": None, "confidence": 0.0, "attempts": []}])
def test_a_failed_output_is_neither_right_nor_an_abstention(failed):
    row = replay(0.0, [failed], REFS, [])
    assert (row["exact_match"], row["false_abstain_rate"]) == (0.0, 0.0)


def test_fit_power_finds_the_exponent_that_matches_accuracy():
    """100 commands at 0.9 with 81 right: 0.9 ** 2 = 0.81 is calibrated, so T = 2; at 0.5 with 50 right, T = 1."""
    assert fit_power([0.9] * 100, [True] * 81 + [False] * 19) == 2.0
    assert fit_power([0.5] * 10, [True] * 5 + [False] * 5) == 1.0


def test_calibrate_fits_the_power_then_thresholds_the_calibrated_confidence():
    """Dev "a" right and "b" wrong, both at raw 0.9: accuracy 1/2, and 0.9 ** T = 0.5 at T = 6.58, beyond the grid,
    so T = 5 (0.9 ** 5 = 0.59). The threshold 0.59 keeps both (EM 1/2) and drops the non-command acted on at raw
    0.2 (0.2 ** 5 = 0.00032): score (0.5 + 1) / 2 = 0.75, the best."""
    dev = [{"id": "a", "command": GO, "raw_confidence": 0.9, "confidence": 0.9, "attempts": []},
           {"id": "b", "command": TAKE, "raw_confidence": 0.9, "confidence": 0.9, "attempts": []}]
    row = calibrate(dev, REFS, [NONCOMMANDS[0]])
    assert row["confidence_power"] == 5.0
    assert row["min_confidence"] == pytest.approx(0.9 ** 5) and row["false_action_rate"] == 0.0
    assert row["exact_match"] == 0.5 and row["score"] == 0.75


def test_cross_fitted_powers_fit_each_fold_on_the_others_only():
    # fold 0: 0.9 with 81 % right (power 2); fold 1: 0.9 with 90 % right (power 1); fold 2 like fold 0
    folds = [[0.9] * 100] * 3
    right = [[True] * 81 + [False] * 19, [True] * 90 + [False] * 10, [True] * 81 + [False] * 19]
    powers = cross_fitted_powers(folds, right)
    # fold 1 sees only folds 0 and 2 (81 %: 2.0); folds 0 and 2 see 171 of 200 right: 0.9 ** T = 0.855, T = 1.5
    assert powers[1] == 2.0 and powers[0] == powers[2] == 1.5
    with pytest.raises(ValueError, match="2 folds of confidences, 1 of outcomes"):
        cross_fitted_powers(folds[:2], right[:1])


def test_calibrated_is_raw_to_the_power_clipped_to_the_unit_interval():
    assert calibrated_confidence(0.5, 2.0) == 0.25
    assert calibrated_confidence(0.81, 0.5) == pytest.approx(0.9)
    assert calibrated_confidence(1.3, 2.0) == 1.0 and calibrated_confidence(-0.1, 2.0) == 0.0
    assert calibrated_confidence(None, 2.0) is None
