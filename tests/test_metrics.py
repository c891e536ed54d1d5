"""Known answers for every metric, each derived by hand in the comment beside it."""

import pytest

from robocmd.evaluation.metrics import (
    aggregate,
    exact_match,
    grounded_em,
    grounded_exact_match,
    grounding_accuracy,
    grounding_hits,
    headline,
    normalize,
    pairs,
    quartiles,
    score_one,
    score_predictions,
    similarity,
)


def cmd(*frames):
    return {"frames": [{"frame": f, "elements": e} for f, e in frames]}


GOLD = cmd(("Bringing", {"Theme": "the book", "Goal": "to the kitchen"}))


def test_pairs():
    assert pairs(GOLD) == {"frame=Bringing": 1, "Bringing.Theme=the book": 1, "Bringing.Goal=to the kitchen": 1}


@pytest.mark.parametrize("value, expected", [(" To the  Kitchen. ", "to the kitchen"), ("'the mug'", "the mug"),
                                             ("the tv's remote", "the tv's remote")])
def test_normalize(value, expected):
    assert normalize(value) == expected


@pytest.mark.parametrize("predicted, expected_sim, expected_exact", [
    (GOLD, 1.0, True),
    # case and final punctuation are normalized away: still exact
    (cmd(("Bringing", {"Theme": "The book", "Goal": "to the kitchen."})), 1.0, True),
    # Goal value differs: A&B = {frame, Theme} = 2, A|B = 4 -> 0.5
    (cmd(("Bringing", {"Theme": "the book", "Goal": "to the bedroom"})), 2 / 4, False),
    # Goal missing: A&B = 2, A|B = 3
    (cmd(("Bringing", {"Theme": "the book"})), 2 / 3, False),
    # wrong frame: element pairs carry the frame name, so nothing is shared: 0 / 6
    (cmd(("Taking", {"Theme": "the book", "Goal": "to the kitchen"})), 0.0, False),
    # an extra frame: A&B = 3, A|B = 3 + {frame=Motion} = 4
    (cmd(("Bringing", {"Theme": "the book", "Goal": "to the kitchen"}), ("Motion", {})), 3 / 4, False),
])
def test_similarity_and_exact(predicted, expected_sim, expected_exact):
    assert similarity(predicted, GOLD) == pytest.approx(expected_sim)
    assert exact_match(predicted, GOLD) is expected_exact


def test_multi_frame_order_matters_for_exact_only():
    a = cmd(("Taking", {"Theme": "the mug"}), ("Motion", {"Goal": "to the bedroom"}))
    b = cmd(("Motion", {"Goal": "to the bedroom"}), ("Taking", {"Theme": "the mug"}))
    assert similarity(a, b) == 1.0  # same pairs
    assert not exact_match(a, b)    # frames out of order


def test_repeated_element_and_frame_counts_as_multiset():
    gold = cmd(("Motion", {"Goal": ["to the kitchen", "in the bathroom"]}))
    one_goal = cmd(("Motion", {"Goal": "to the kitchen"}))
    # gold pairs {frame=Motion, Goal=kitchen, Goal=bathroom}; prediction shares 2 of 3
    assert similarity(one_goal, gold) == pytest.approx(2 / 3)
    # two Taking frames vs one: A = {frame=Taking x2, Taking.Theme=the mug x2}, B = one of each:
    # min counts = 2, max counts = 4 -> 0.5
    twice = cmd(("Taking", {"Theme": "the mug"}), ("Taking", {"Theme": "the mug"}))
    once = cmd(("Taking", {"Theme": "the mug"}))
    assert similarity(twice, once) == pytest.approx(0.5)
    assert exact_match(gold, cmd(("Motion", {"Goal": ["To the kitchen", "in the bathroom"]})))


def test_empty_commands():
    empty = cmd()
    assert similarity(empty, empty) == 1.0 and exact_match(empty, empty)
    assert similarity(empty, GOLD) == 0.0


def test_failed_output_scores_zero():
    assert score_one(None, GOLD) == {"success": False, "exact": False, "similarity": 0.0}
    invalid = cmd(("Bringing", {"Theme": "the book", "Goal": "to the kitchen", "Speed": "fast"}))
    assert score_one(invalid, GOLD) == {"success": False, "exact": False, "similarity": 0.0}


def test_quartiles_known_answer():
    # sorted [0, 0.5, 0.5, 1]: positions 0.75, 1.5, 2.25 -> 0.375, 0.5, 0.625
    assert quartiles([1.0, 0.5, 0.0, 0.5]) == pytest.approx((0.375, 0.5, 0.625))
    assert quartiles([0.3]) == (0.3, 0.3, 0.3)


def test_aggregate_known_answer():
    scores = [
        {"success": True, "exact": True, "similarity": 1.0},
        {"success": True, "exact": False, "similarity": 0.8},
        {"success": True, "exact": False, "similarity": 0.5},
        {"success": False, "exact": False, "similarity": 0.0},
    ]
    m = aggregate(scores)
    assert m["n"] == 4
    assert m["exact_match"] == 0.25
    assert m["json_similarity"] == pytest.approx((1 + 0.8 + 0.5) / 4)
    assert m["success_rate"] == 0.75 and m["failed_rate"] == 0.25
    assert m["non_em_similarity_ge_075"] == pytest.approx(1 / 3)  # of 3 non-exact, one is >= 0.75
    # sorted [0, 0.5, 0.8, 1]: Q1 at 0.75 -> 0.375, median 0.65, Q3 at 2.25 -> 0.85
    assert (m["similarity_q1"], m["similarity_median"], m["similarity_q3"]) == pytest.approx((0.375, 0.65, 0.85))
    # the study's scale leaves the failed output out: (1 + 0.8 + 0.5) / 3
    assert m["json_similarity_valid"] == pytest.approx(2.3 / 3)
    # a resample of 4 is all failures with probability (3/4)^4 = 32 % and all the exact one with (1/4)^4 = 0.4 %,
    # so the EM interval starts at 0 and ends below 1
    assert m["exact_match_low"] == 0.0 and 0.25 < m["exact_match_high"] < 1.0
    assert m["json_similarity_low"] < m["json_similarity"] < m["json_similarity_high"]


def test_aggregate_keeps_every_key_and_adds_the_new_ones():
    m = aggregate([{"success": True, "exact": True, "similarity": 1.0}])
    assert set(m) == {"n", "exact_match", "json_similarity", "success_rate", "failed_rate", "non_em_similarity_ge_075",
                      "similarity_q1", "similarity_median", "similarity_q3", "json_similarity_valid",
                      "exact_match_low", "exact_match_high", "json_similarity_low", "json_similarity_high"}


def test_aggregate_intervals_are_seeded_and_collapse_on_constant_scores():
    scores = [{"success": True, "exact": i % 3 == 0, "similarity": (i % 5) / 4} for i in range(30)]
    assert aggregate(scores, seed=7) == aggregate(scores, seed=7)
    # every command right: every resample has EM 1 and similarity 1
    perfect = aggregate([{"success": True, "exact": True, "similarity": 1.0}] * 5)
    assert (perfect["exact_match_low"], perfect["exact_match_high"]) == (1.0, 1.0)
    assert (perfect["json_similarity_low"], perfect["json_similarity_high"]) == (1.0, 1.0)


def test_aggregate_of_nothing_and_of_only_failures():
    empty = aggregate([])
    assert empty["json_similarity_valid"] == 0.0 and empty["exact_match_low"] == empty["json_similarity_high"] == 0.0
    # no successful output: the study's scale has nothing to average
    assert aggregate([{"success": False, "exact": False, "similarity": 0.0}])["json_similarity_valid"] == 0.0


def test_headline_known_answer():
    metrics = {"exact_match": 2 / 3, "exact_match_low": 0.123456, "exact_match_high": 0.99999,
               "json_similarity": 0.5, "json_similarity_low": 0.25, "json_similarity_high": 0.75,
               "json_similarity_valid": 5 / 6, "failed_rate": 0.4, "n": 3}
    # 2/3 -> 0.6667, 0.123456 -> 0.1235, 0.99999 -> 1.0, 5/6 -> 0.8333; n is not in the short view
    assert headline(metrics) == {"em": 0.6667, "em_low": 0.1235, "em_high": 1.0, "sim": 0.5, "sim_low": 0.25,
                                 "sim_high": 0.75, "sim_valid": 0.8333, "failed": 0.4}


def test_headline_of_a_perfect_method():
    # five exact commands: every figure and both interval ends are 1, nothing failed
    assert headline(aggregate([{"success": True, "exact": True, "similarity": 1.0}] * 5)) == {
        "em": 1.0, "em_low": 1.0, "em_high": 1.0, "sim": 1.0, "sim_low": 1.0, "sim_high": 1.0, "sim_valid": 1.0,
        "failed": 0.0}


def test_headline_names_what_is_missing():
    with pytest.raises(ValueError, match="json_similarity_valid"):
        headline({"exact_match": 1.0})


def _refs():
    return [{"id": "1", "command": GOLD}, {"id": "2", "command": cmd(("Motion", {"Goal": "to the kitchen"}))}]


def _pred(i, command, **extra):
    return {"id": i, "sentence": "s", "output": "", "command": command, "attempts": [], **extra}


def test_score_rows_carry_the_prediction_confidence():
    refs = _refs()
    rows = score_predictions([_pred("1", GOLD, confidence=0.9), _pred("2", None)], refs)
    assert [(r["id"], r["exact"], r["confidence"]) for r in rows] == [("1", True, 0.9), ("2", False, None)]
    assert rows[0] == {"id": "1", "success": True, "exact": True, "similarity": 1.0, "attempts": 0, "confidence": 0.9}


@pytest.mark.parametrize("confidence", [1.5, -0.1, "high", True])
def test_score_rows_reject_a_bad_confidence(confidence):
    with pytest.raises(ValueError, match="p.jsonl: id 1 has confidence"):
        score_predictions([_pred("1", GOLD, confidence=confidence), _pred("2", None)], _refs(), source="p.jsonl")


def test_gold_scores_one_and_empty_scores_zero():
    refs = _refs()
    gold = aggregate(score_predictions([_pred(r["id"], r["command"]) for r in refs], refs))
    assert gold["exact_match"] == 1.0 and gold["json_similarity"] == 1.0 and gold["failed_rate"] == 0.0
    failed = aggregate(score_predictions([_pred(r["id"], None) for r in refs], refs))
    assert failed["exact_match"] == 0.0 and failed["json_similarity"] == 0.0 and failed["failed_rate"] == 1.0


@pytest.mark.parametrize("ids, message", [(["1"], "no prediction for ids \\['2'\\]"), (["1", "2", "3"], "not in the reference"),
                                          (["1", "1", "2"], "predicted twice")])
def test_prediction_ids_must_match(ids, message):
    with pytest.raises(ValueError, match=message):
        score_predictions([_pred(i, None) for i in ids], _refs(), source="p.jsonl")


@pytest.mark.parametrize("predicted, expected_sim", [
    (GOLD, 1.0),                                                       # exact
    (cmd(("Bringing", {"Theme": "the book"})), 2 / 3),                 # A&B = {frame, Theme} = 2, A|B = 3
    (cmd(("Taking", {"Theme": "the book"})), 0.0),                     # no shared pair
])
def test_groundings_change_no_metric(predicted, expected_sim):
    """Groundings sit beside the frames: EM, similarity and every aggregate are the same with and without them,
    on either side, even when the groundings are wrong."""
    def grounded(command, atom):
        return {**command, "groundings": [{"Theme": atom} for _ in command["frames"]]}

    plain = score_one(predicted, GOLD)
    for pred, gold in [(grounded(predicted, "book_1"), GOLD), (predicted, grounded(GOLD, "book_1")),
                       (grounded(predicted, "book_2"), grounded(GOLD, "book_1"))]:
        assert score_one(pred, gold) == plain
        assert exact_match(pred, gold) == exact_match(predicted, GOLD)
        assert similarity(pred, gold) == similarity(predicted, GOLD)
        assert aggregate([score_one(pred, gold)], resamples=50) == aggregate([plain], resamples=50)
    assert plain["success"] and plain["similarity"] == pytest.approx(expected_sim)


# ---------------------------------------------------------------- grounding

BRING = {"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the kitchen"}}
MOTION2 = {"frame": "Motion", "elements": {"Goal": ["to the kitchen", "in the bathroom"]}}
# gold 1: two grounded values (Theme, Goal); gold 2: frame 0 grounds nothing, frame 1 a list of two
GOLD_1 = {"frames": [BRING], "groundings": [{"Theme": "book_1", "Goal": "kitchen_1"}]}
GOLD_2 = {"frames": [BRING, MOTION2], "groundings": [{}, {"Goal": ["kitchen_1", "bathroom_1"]}]}


@pytest.mark.parametrize("predicted, reference, hits", [
    (GOLD_1, GOLD_1, (2, 2)),
    # Goal wrong atom: 1 of 2
    ({"frames": [BRING], "groundings": [{"Theme": "book_1", "Goal": "garage_1"}]}, GOLD_1, (1, 2)),
    # no groundings at all (no map given): 0 of 2; frames alone do not count
    ({"frames": [BRING]}, GOLD_1, (0, 2)),
    # an extra predicted grounding (Goal, which the gold leaves ungrounded) is no loss: 1 of 1
    (GOLD_1, {"frames": [BRING], "groundings": [{"Theme": "book_1"}]}, (1, 1)),
    # the list is compared value by value: kitchen right, bathroom given as the first -> 1 of 2
    ({"frames": [BRING, MOTION2], "groundings": [{}, {"Goal": ["kitchen_1", "kitchen_1"]}]}, GOLD_2, (1, 2)),
    # same element at another frame position does not count: the gold list sits at frame 1
    ({"frames": [MOTION2, BRING], "groundings": [{"Goal": ["kitchen_1", "bathroom_1"]}, {}]}, GOLD_2, (0, 2)),
    # a failed output: 0 of 2
    (None, GOLD_1, (0, 2)),
])
def test_grounding_hits(predicted, reference, hits):
    assert grounding_hits(predicted, reference) == hits


def test_grounding_accuracy_is_over_all_gold_values():
    # command 1: 1 of 2 right (Goal wrong); command 2: 2 of 2; a third whose gold grounds nothing adds 0 of 0
    # -> (1 + 2) / (2 + 2 + 0) = 0.75, not the mean of per-command shares (0.5 + 1) / 2
    wrong_goal = {"frames": [BRING], "groundings": [{"Theme": "book_1", "Goal": "garage_1"}]}
    nothing = {"frames": [BRING], "groundings": [{}]}
    assert grounding_accuracy([wrong_goal, GOLD_2, nothing], [GOLD_1, GOLD_2, nothing]) == 0.75
    assert grounding_accuracy([nothing], [nothing]) == 0.0
    with pytest.raises(ValueError):  # one prediction per reference
        grounding_accuracy([GOLD_1], [GOLD_1, GOLD_2])


def test_grounded_em():
    # 1: frames exact, groundings right -> yes; 2: frames exact, Goal atom wrong -> no;
    # 3: groundings right but a frame value differs -> no; 4: failed -> no. 1 of 4 = 0.25
    wrong_goal = {"frames": [BRING], "groundings": [{"Theme": "book_1", "Goal": "garage_1"}]}
    other_frames = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book", "Goal": "to the hall"}}],
                    "groundings": [{"Theme": "book_1", "Goal": "kitchen_1"}]}
    predicted = [GOLD_1, wrong_goal, other_frames, None]
    assert [grounded_exact_match(p, GOLD_1) for p in predicted] == [True, False, False, False]
    assert grounded_em(predicted, [GOLD_1] * 4) == 0.25
    # with no gold groundings, grounded EM is plain EM
    assert grounded_exact_match({"frames": [BRING]}, {"frames": [BRING]})
