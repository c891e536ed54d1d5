"""The verifier (robocmd/verifier.py, stages/_verifier.py): its features, its score's known answer, its artefact's
errors, and the nesting that keeps fold k's scores and threshold from ever seeing fold k."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest
from conftest import ROOT
from test_policy import BRING, TAKE, guided_result

from robocmd.verifier import FEATURES, VERSION, Verifier, Vocabulary, features

sys.path.insert(0, str(ROOT / "stages"))
import _verifier  # noqa: E402


def model(**coef) -> dict:
    n = len(FEATURES)
    return {"version": VERSION, "features": list(FEATURES), "mean": [0.0] * n, "scale": [1.0] * n,
            "coef": [coef.get(name, 0.0) for name in FEATURES], "intercept": -1.0}


def test_the_score_is_the_logistic_of_the_weighted_features():
    verifier = Verifier(model(agree=2.0))
    agree = guided_result(BRING, 0.8, BRING, 0.8, BRING, 0.8)
    agree["attempts"][-1]["agree"] = True
    differ = guided_result(BRING, 0.4, BRING, 0.8, TAKE, 0.5)
    differ["attempts"][-1]["agree"] = False
    assert verifier.score(agree) == pytest.approx(1 / (1 + math.exp(-1.0)), abs=1e-6)   # 2 * 1 - 1
    assert verifier.score(differ) == pytest.approx(1 / (1 + math.exp(1.0)), abs=1e-6)   # 2 * 0 - 1


def test_features_read_the_trace_the_words_and_the_lexicon():
    result = guided_result(BRING, 0.4, BRING, 0.8, TAKE, 0.5, sentence="bring the book to the kitchen quickly")
    result["attempts"][1].update(p_min_token=0.25, p_sequence=0.5)   # the decoder's reply
    result["attempts"][-1].update(chose="grammar_nlu", agree=False)
    vocabulary = Vocabulary({"verbs": {"bring": {}}, "span_words": {"the": 1, "book": 1, "to": 1, "kitchen": 1},
                             "element_sets": {"Bringing": {"Goal|Theme": 3, "Theme": 1}}})
    x = dict(zip(FEATURES, features(result, vocabulary)))
    assert x["confidence"] == 0.4 and x["agree"] == 0.0 and x["grammar_confidence"] == 0.8
    assert x["decoder_confidence"] == 0.5 and x["chose_decoder"] == 0.0
    assert x["decoder_min_token"] == 0.25 and x["decoder_sequence"] == 0.5
    assert x["left_out"] == 1.0 and x["unknown_words"] == 1.0          # "quickly": in no element, never seen
    assert x["frames"] == 1.0 and x["element_gap"] == pytest.approx(2 - 1.75)  # usual: (3 * 2 + 1 * 1) / 4
    assert x["readings"] == 2.0 and x["second_score"] > 0                # the decoder's other reading


def test_an_artefact_of_other_features_or_no_file_says_how_to_make_it(tmp_path):
    stale = tmp_path / "verifier.json"
    stale.write_text(json.dumps({**model(), "features": ["confidence"]}))
    with pytest.raises(ValueError, match="train it again"):
        Verifier.load(stale)
    with pytest.raises(ValueError, match="cv_verifier"):
        Verifier.load(tmp_path / "missing.json")


def test_fit_ranks_right_above_wrong_and_declines_one_class():
    rng = np.random.default_rng(0)
    y = rng.integers(0, 2, 200)
    x = np.zeros((200, len(FEATURES)))
    x[:, 0] = y + rng.normal(0, 0.3, 200)        # the confidence tells right from wrong
    x[:, 1] = rng.normal(0, 1, 200)              # noise
    fitted = _verifier.fit(x, y, np.arange(200) % 4)
    scores = _verifier.score_rows(fitted, x, None)
    assert scores[y == 1].mean() > scores[y == 0].mean() + 0.5 and fitted["C"] in _verifier.CS
    assert _verifier.fit(x, np.ones(200, dtype=int), np.arange(200) % 4) is None


def test_no_fold_is_scored_or_calibrated_by_a_verifier_that_saw_it(monkeypatch):
    seen = []
    monkeypatch.setattr(_verifier, "fit", lambda x, y, groups, seed=0: seen.append(set(groups.tolist())) or None)
    k = 4
    rows = _verifier.Rows(x=[np.zeros((5, len(FEATURES)))] * k, y=[np.ones(5, dtype=int)] * k,
                          learn=[np.ones(5, dtype=bool)] * k, confidence=[np.full(5, 0.5)] * k)
    outer, inner = _verifier.nested_scores(rows, seed=0)
    # outer f: the other three folds; inner (f, g): the two folds that are neither
    assert seen[0] == {1, 2, 3} and seen[1] == {2, 3} and seen[2] == {1, 3} and seen[3] == {1, 2}
    assert len(seen) == k * k and all(len(s) in (k - 1, k - 2) for s in seen)
    assert sorted(inner[0]) == [1, 2, 3] and len(outer) == k


def test_the_act_or_ask_count_at_a_threshold():
    asked = [_verifier.Asked(True, True, True, "confirm", True, None),     # right, acted at 0.9
             _verifier.Asked(True, True, False, "choose", True, None),     # wrong, acted at 0.7; offered right
             _verifier.Asked(True, False, True, "confirm", True, None),    # leaves words out: never acted on
             _verifier.Asked(False, False, False, "repeat", False, None)]  # no frames: nothing to ask
    scores = [0.9, 0.7, 0.99, 0.99]
    points = dict((t, (a, w, q)) for t, a, w, q in _verifier.curve(asked, scores))
    assert points[0.5] == (2, 1, 1) and points[0.8] == (1, 0, 2) and points[0.95] == (0, 0, 3)
