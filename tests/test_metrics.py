"""Known answers for every metric, each derived by hand in the comment beside it."""

import pytest

from robocmd.metrics import aggregate, exact_match, normalize, pairs, quartiles, score_one, score_predictions, similarity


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


def _refs():
    return [{"id": "1", "command": GOLD}, {"id": "2", "command": cmd(("Motion", {"Goal": "to the kitchen"}))}]


def _pred(i, command):
    return {"id": i, "sentence": "s", "output": "", "command": command, "attempts": []}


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
