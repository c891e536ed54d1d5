"""The seed spread and the judging of a metrics diff against it, on hand-made figures."""

from __future__ import annotations

import pytest

from robocmd.evaluation.spread import judge_diff, seed_spread, spread_of, within_spread


def details(test_em, dev_em, failed=0.0, em_map=0.7):
    return {"test": {"exact_match": test_em, "failed_rate": failed}, "dev": {"exact_match": dev_em},
            "map": {"exact_match": em_map}}


def runs():
    """finetuned over 3 seeds: test 46/66, 45/66, 47/66 -> mean 46/66 = 0.697, range 2/66 = 0.0303."""
    per_seed = {42: (46, 41), 43: (45, 40), 44: (47, 42)}
    out = {}
    for seed, (test, dev) in per_seed.items():
        out[seed] = {m: details(test / 66, dev / 59, failed=(1 / 66 if seed == 43 else 0.0))
                     for m in ("finetuned", "hybrid", "constrained", "guided")}
    return out


def test_spread_of_three_seeds():
    spread = seed_spread(runs(), "fp32")
    fine = spread["methods"]["finetuned"]
    assert spread["seeds"] == [42, 43, 44] and spread["precision"] == "fp32"
    assert fine["test_em"]["mean"] == round(46 / 66, 4) == 0.697
    assert (fine["test_em"]["min"], fine["test_em"]["max"]) == (round(45 / 66, 4), round(47 / 66, 4))
    assert fine["test_em"]["range"] == round(2 / 66, 4) == 0.0303
    assert fine["dev_em"]["mean"] == round(41 / 59, 4) and fine["test_failed"]["max"] == round(1 / 66, 4)


def test_a_difference_of_one_command_is_within_a_two_command_range():
    spread = seed_spread(runs(), "fp32")["methods"]["finetuned"]["test_em"]
    assert within_spread(1 / 66, spread) and within_spread(-2 / 66, spread)
    assert not within_spread(3 / 66, spread)


def test_judge_a_metrics_diff():
    """guided +3 commands (0.0455) against a 0.0303 range: beyond; finetuned -1 command: within; grammar_nlu
    is not a trained method and an unchanged figure is not listed."""
    spread = seed_spread(runs(), "fp32")
    diff = {"metrics/em.json": {"guided": {"old": 0.697, "new": 0.7424, "diff": 0.0455},
                                "finetuned": {"old": 0.697, "new": 0.6818, "diff": -0.0152},
                                "grammar_nlu": {"old": 0.65, "new": 0.70, "diff": 0.05},
                                "hybrid": {"old": 0.697, "new": 0.697, "diff": 0}}}
    rows = judge_diff(diff, spread)
    assert [(r["method"], r["verdict"].split(" (")[0]) for r in rows] == [
        ("finetuned", "within seed spread"), ("guided", "beyond seed spread")]


def test_a_spread_needs_two_seeds_and_every_method():
    with pytest.raises(ValueError, match="at least 2 seeds"):
        seed_spread({42: runs()[42]}, "fp32")
    partial = runs()
    del partial[44]["guided"]
    with pytest.raises(ValueError, match=r"seed\(s\) \[44\] have no figures for guided"):
        seed_spread(partial, "fp32")
    with pytest.raises(ValueError, match="no runs"):
        spread_of([])
