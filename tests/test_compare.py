"""`robocmd compare` end to end on hand-made files, with hand-computed figures."""

import json

import pytest

from robocmd.cli import main
from robocmd.evaluation.compare import compare_scores, conclusion, pair_scores, verdict


def bring(theme, goal=None):
    elements = {"Theme": theme, **({"Goal": goal} if goal else {})}
    return {"frames": [{"frame": "Bringing", "elements": elements}]}


# Eight commands; gold i brings "the book i" to "the kitchen i".
GOLD = {str(i): bring(f"the book {i}", f"to the kitchen {i}") for i in range(1, 9)}
WRONG_GOAL = {i: bring(f"the book {i}", "to the garage") for i in GOLD}   # shares 2 of 4 pairs: 0.5
NO_GOAL = {i: bring(f"the book {i}") for i in GOLD}                        # shares 2 of 3 pairs: 2/3

# command: (A's output, B's output)
#   1, 2   A wrong Goal (0.5)          B exact      -> B wins both
#   3-5    A failed (None, 0)          B exact      -> B wins both
#   6      both exact                               -> ties
#   7      A no Goal (2/3)             B wrong Goal (0.5) -> A wins on similarity, tie on EM
#   8      both wrong Goal (0.5)                    -> ties
A = {"1": WRONG_GOAL["1"], "2": WRONG_GOAL["2"], "3": None, "4": None, "5": None, "6": GOLD["6"],
     "7": NO_GOAL["7"], "8": WRONG_GOAL["8"]}
B = {**{i: GOLD[i] for i in "123456"}, "7": WRONG_GOAL["7"], "8": WRONG_GOAL["8"]}


def write(path, rows):
    path.write_text("".join(json.dumps(r) + "\n" for r in rows), encoding="utf-8")
    return path


@pytest.fixture
def files(tmp_path):
    ref = write(tmp_path / "test.jsonl", [{"id": i, "command": c} for i, c in GOLD.items()])
    preds = {}
    for name, outputs in (("a", A), ("b", B)):
        preds[name] = write(tmp_path / f"{name}.jsonl", [{"id": i, "sentence": "s", "output": "", "command": c,
                                                          "attempts": []} for i, c in outputs.items()])
    return ref, preds["a"], preds["b"]


def test_compare_json_known_answer(files, capsys):
    ref, a, b = files
    assert main(["compare", str(a), str(b), "--reference", str(ref), "--json", "--resamples", "1000"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["a"], out["b"], out["reference"], out["n"], out["resamples"], out["seed"]) == (str(a), str(b), str(ref), 8, 1000, 0)
    # EM: A exact on 6 only (1/8), B on 1-6 (6/8)
    assert (out["exact_match"]["a"], out["exact_match"]["b"]) == (0.125, 0.75)
    assert out["exact_match"]["diff"] == pytest.approx(0.625)
    # the per-command differences are five 1s and three 0s, never negative; a resample shows no
    # difference only when it draws none of the five: (3/8)^8 = 0.04 % < 2.5 %, so the interval excludes 0
    assert 0 < out["exact_match"]["low"] < 0.625 < out["exact_match"]["high"] <= 1.0
    assert out["exact_match"]["verdict"] == "excludes 0: B higher"
    # ... but 5 to 0 discordant commands is p = 0.0625 >= 0.05: not enough to call B better
    assert out["exact_match"]["conclusion"] == "not distinguishable"
    # similarity: A (0.5 + 0.5 + 0 + 0 + 0 + 1 + 2/3 + 0.5) / 8 = 3.1667 / 8 = 0.3958; B (6 + 0.5 + 0.5) / 8 = 0.875
    assert out["json_similarity"]["a"] == pytest.approx((2.5 + 2 / 3) / 8)
    assert out["json_similarity"]["b"] == pytest.approx(0.875)
    assert out["json_similarity"]["diff"] == pytest.approx(0.875 - (2.5 + 2 / 3) / 8)
    # b = 0 commands where only A is exact, c = 5 where only B is: p = 2 * (1/2)^5 = 0.0625
    assert out["mcnemar_p"] == 0.0625
    assert out["exact_wins"] == {"a": 0, "b": 5, "ties": 3}
    # similarity strictly higher: B on 1-5, A on 7; equal on 6 and 8
    assert out["similarity_wins"] == {"a": 1, "b": 5, "ties": 2}


def test_compare_table_for_people(files, capsys):
    ref, a, b = files
    assert main(["compare", str(a), str(b), "--reference", str(ref)]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0] == f"A: {a}" and lines[1] == f"B: {b}"
    assert "8 paired commands" in out and "2000 resamples, seed 0" in out
    em_line = next(line for line in lines if line.startswith("exact match"))
    assert " 0.125  0.750  +0.625 " in em_line and em_line.endswith("excludes 0: B higher")
    assert "McNemar exact p (exact match): 0.0625" in out
    assert "wins on exact match:  A 0, B 5, ties 3" in out and "wins on similarity:   A 1, B 5, ties 2" in out
    assert lines[-1].startswith("exact match: not distinguishable")


def test_six_to_none_is_a_difference(tmp_path, capsys):
    """B exact on 6 more commands, A on none: McNemar p = 2 / 2^6 = 0.03125 < 0.05, and no per-command
    difference is negative, so the interval lies above 0 (all 6 missed: (2/8)^8 = 0.002 % of resamples)."""
    gold = {str(i): bring(f"the book {i}", f"to the kitchen {i}") for i in range(1, 9)}
    ref = write(tmp_path / "test.jsonl", [{"id": i, "command": c} for i, c in gold.items()])
    a_out = {i: (c if i in "78" else None) for i, c in gold.items()}
    for name, outputs in (("a", a_out), ("b", gold)):
        write(tmp_path / f"{name}.jsonl", [{"id": i, "sentence": "s", "output": "", "command": c, "attempts": []}
                                           for i, c in outputs.items()])
    assert main(["compare", str(tmp_path / "a.jsonl"), str(tmp_path / "b.jsonl"), "--reference", str(ref), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mcnemar_p"] == 0.03125 and out["exact_wins"] == {"a": 0, "b": 6, "ties": 2}
    assert out["exact_match"]["low"] > 0 and out["exact_match"]["conclusion"] == "B better"


def test_a_method_against_itself_is_not_distinguishable(files, capsys):
    ref, a, _ = files
    assert main(["compare", str(a), str(a), "--reference", str(ref), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    # every per-command difference is 0: zero-width interval at 0, no discordant command, p = 1
    assert {k: out["exact_match"][k] for k in ("diff", "low", "high")} == {"diff": 0.0, "low": 0.0, "high": 0.0}
    assert out["json_similarity"]["verdict"] == "includes 0: not distinguishable"
    assert out["mcnemar_p"] == 1.0 and out["similarity_wins"] == {"a": 0, "b": 0, "ties": 8}


def test_same_seed_same_interval_other_seed_other_interval(files, capsys):
    ref, a, b = files
    runs = []
    for seed in ("1", "1", "2"):
        main(["compare", str(a), str(b), "--reference", str(ref), "--json", "--seed", seed])
        runs.append(json.loads(capsys.readouterr().out)["json_similarity"])
    assert runs[0] == runs[1] and runs[0] != runs[2]


def test_a_missing_prediction_names_the_file_and_the_id(files, capsys):
    ref, a, b = files
    write(b, [{"id": i, "sentence": "s", "output": "", "command": c, "attempts": []} for i, c in B.items() if i != "7"])
    assert main(["compare", str(a), str(b), "--reference", str(ref)]) == 1
    err = capsys.readouterr().err
    assert str(b) in err and "['7']" in err


def test_pair_scores_names_the_ids_that_differ():
    def rows(ids):
        return [{"id": i, "exact": False, "similarity": 0.0} for i in ids]

    with pytest.raises(ValueError, match=r"only in a.jsonl: \['3'\], only in b.jsonl: \['4'\]"):
        pair_scores(rows("123"), rows("124"), sources=("a.jsonl", "b.jsonl"))
    # the same ids in another order pair by id, in A's order
    assert [(x["id"], y["id"]) for x, y in pair_scores(rows("12"), rows("21"))] == [("1", "1"), ("2", "2")]


def test_compare_scores_pairs_by_id_not_by_position():
    a = [{"id": "1", "exact": True, "similarity": 1.0}, {"id": "2", "exact": False, "similarity": 0.0}]
    # B is A listed backwards: the same method, so nothing differs
    result = compare_scores(a, a[::-1], resamples=100)
    assert result["exact_wins"] == {"a": 0, "b": 0, "ties": 2} and result["mcnemar_p"] == 1.0


@pytest.mark.parametrize("low, high, expected", [(0.01, 0.2, "excludes 0: B higher"), (-0.2, -0.01, "excludes 0: A higher"),
                                                 (-0.1, 0.1, "includes 0: not distinguishable"),
                                                 (0.0, 0.0, "includes 0: not distinguishable")])
def test_verdict(low, high, expected):
    assert verdict(low, high) == expected


@pytest.mark.parametrize("low, high, p, expected", [
    (0.01, 0.2, 0.03, "B better"), (-0.2, -0.01, 0.01, "A better"),
    (-0.12, -0.02, 0.125, "not distinguishable"),   # interval alone is not enough (4 to 0 commands)
    (-0.05, 0.1, 0.01, "not distinguishable"),      # nor p alone
])
def test_conclusion(low, high, p, expected):
    assert conclusion(low, high, p) == expected


def test_predictions_with_maps_compare_on_frames_unless_grounded(tmp_path, capsys):
    """Both files have every frame exact; Q names the wrong atom on commands 1 and 2. Frames: 8/8 each, all ties.
    --grounded: P 8/8, Q 6/8, P wins 2, ties 6."""
    grounded = {i: {**c, "groundings": [{"Theme": f"book_{i}", "Goal": f"kitchen_{i}"}]} for i, c in GOLD.items()}
    ref = write(tmp_path / "test.jsonl", [{"id": i, "command": c} for i, c in grounded.items()])
    wrong = {i: {**c, "groundings": [{"Theme": "book_x"}]} if i in "12" else c for i, c in grounded.items()}
    p, q = (write(tmp_path / f"{name}.jsonl", [{"id": i, "sentence": "s", "output": "", "command": c, "attempts": []}
                                               for i, c in outputs.items()]) for name, outputs in (("p", grounded), ("q", wrong)))
    assert main(["compare", str(p), str(q), "--reference", str(ref), "--json", "--resamples", "1000"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["exact_match"]["a"], out["exact_match"]["b"], out["grounded"]) == (1.0, 1.0, False)
    assert out["exact_wins"] == {"a": 0, "b": 0, "ties": 8}
    assert main(["compare", str(p), str(q), "--reference", str(ref), "--json", "--resamples", "1000", "--grounded"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["exact_match"]["a"], out["exact_match"]["b"], out["grounded"]) == (1.0, 0.75, True)
    assert out["exact_wins"] == {"a": 2, "b": 0, "ties": 6}
    assert out["json_similarity"]["diff"] == 0.0  # similarity stays on frames
    assert main(["compare", str(p), str(q), "--reference", str(ref), "--grounded"]) == 0
    assert "grounded EM" in capsys.readouterr().out
