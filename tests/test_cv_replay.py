"""stages/cv_replay.py's choice of guided's decoder gate, on rows made by hand (the CV's stored outputs are not needed).

Each row is one command and map setting as ``observations`` makes it: grammar_nlu's whole parse, its confidence, and
whether the parse alone and guided without the gate are right.
"""

from __future__ import annotations

import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "stages"))

import cv_replay

from robocmd.decoder_gate import DecoderGate

PARSE = {"attempts": [{"kind": "grammar"}], "command": {"frames": [{"frame": "Taking", "elements": {}}]}}


def rows() -> list[dict]:
    """Per map setting: a sure parse that is right (0.97), an unsure wrong one the decoder gets right (0.6), and an
    unsure right one (0.5). Gating at 0.6 or below loses the second, more than MAX_LOSS allows on 3 commands."""
    made = []
    for with_map in (True, False):
        for k, (confidence, parse_right, ungated_right) in enumerate(((0.97, 1, 1), (0.6, 0, 1), (0.5, 1, 1))):
            made.append({"fold": k % 2, "id": str(k), "test": False, "map": with_map, "parse": PARSE,
                         "map_object": None, "confidence": confidence, "parse_right": parse_right,
                         "ungated_right": ungated_right, "ungated_confidence": 0.8})
    return made


def test_the_gate_chosen_answers_most_without_losing():
    gate = cv_replay.choose(rows())
    # 0.65 .. 0.95 each gate the sure parse alone: the strictest of them; no abstention in the rows, so the tie
    # goes to gating the sure abstentions
    assert (gate.min_confidence, gate.min_abstain_confidence) == (0.95, 0.75)
    assert cv_replay.tally(rows(), gate) == {"won": 0, "lost": 0, "gated": 2, "right": 6, "commands": 6}


def test_tally_counts_what_a_looser_gate_loses():
    loose = DecoderGate(enabled=True, min_confidence=0.5)
    assert cv_replay.tally(rows(), loose) == {"won": 0, "lost": 2, "gated": 6, "right": 4, "commands": 6}
    assert cv_replay.tally(rows(), DecoderGate())["gated"] == 0   # the gate off: the decoder on every command


def test_thresholds_leave_out_what_is_off():
    assert cv_replay.thresholds(DecoderGate(enabled=True, min_confidence=0.95)) == {
        "min_confidence": 0.95, "confidence_scale": DecoderGate().confidence_scale}


def test_stored_replies_answer_by_the_stripped_sentence_without_unsure_attempts():
    row = {"normalized": "hey robot take the mug", "stripped": "take the mug", "output": "{}", "command": None,
           "attempts": [{"kind": "constrained"}, {"kind": "unsure"}], "raw_confidence": 0.4, "confidence": 0.2}
    reply = cv_replay.StoredReplies([row]).predict_many(["take the mug"])[0]
    assert reply["attempts"] == [{"kind": "constrained"}] and reply["confidence"] == 0.4
    assert reply["command"] == {"frames": []}
