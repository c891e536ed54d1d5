"""The guided method: cross-fitted hints, the guided prompt, and the method around a decoder (no model here)."""

from __future__ import annotations

import json
from collections import Counter

import pytest
from test_nlu import rec

from robocmd.guided import GuidedMethod, load_guided
from robocmd.hints import HINT_FILES, cross_fitted_hints, fold_of, save_hint_grammar
from robocmd.lexicon import build_lexicon, save_lexicon
from robocmd.llm import LLMOptions
from robocmd.nlu import GrammarNLU
from robocmd.prompts import guided_messages
from robocmd.training import sft_examples

# Each verb but "bring" occurs in one record only: with cross-fitting, no lexicon that parses its record knows it.
RECORDS = [rec(f"bring the {thing} to the kitchen", ("Bringing", "bring", [("Theme", f"the {thing}"),
                                                                           ("Goal", "to the kitchen")]))
           for thing in ("book", "cup", "mug", "plate", "phone", "box")]
RECORDS += [rec("fetch the towel", ("Bringing", "fetch", [("Theme", "the towel")])),
            rec("grab the towel", ("Taking", "grab", [("Theme", "the towel")])),
            {"id": "n1", "sentence": "how are you", "tokens": [], "frames": []}]


def test_folds_are_seeded_and_balanced():
    fold = fold_of(RECORDS, 3, seed=1)
    assert fold == fold_of(RECORDS, 3, seed=1) and fold != fold_of(RECORDS, 3, seed=2)
    assert sorted(Counter(fold).values()) == [3, 3, 3]


def test_a_hint_never_comes_from_a_lexicon_that_counted_its_command():
    hints = cross_fitted_hints(RECORDS, folds=3, seed=1)
    by_sentence = dict(zip((r["sentence"] for r in RECORDS), hints))
    # "fetch" and "grab" are seen once, in their own record: the grammar of the other folds cannot know them
    assert by_sentence["fetch the towel"] == {"frames": []}
    assert by_sentence["grab the towel"] == {"frames": []}
    # "bring" is in every fold: its commands parse
    assert by_sentence["bring the book to the kitchen"]["frames"][0]["frame"] == "Bringing"
    assert by_sentence["how are you"] == {"frames": []}
    # without cross-fitting, the full lexicon parses them: the test above would fail on a leaky hint
    full = GrammarNLU(build_lexicon([r for r in RECORDS if r["frames"]]))
    assert full.predict("fetch the towel")["command"]["frames"][0]["frame"] == "Bringing"


def test_cross_fitting_needs_two_folds():
    with pytest.raises(ValueError, match="at least 2 folds"):
        cross_fitted_hints(RECORDS, folds=1)


def test_the_guided_prompt_carries_the_hint_and_training_uses_it():
    hint = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the kitchen"}}]}
    turns = guided_messages("go  to the kitchen", hint)
    assert turns[1]["content"] == 'go to the kitchen\ngrammar: {"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}'
    plain, hinted = sft_examples([RECORDS[0], {**RECORDS[0], "hint": hint}])
    assert "grammar:" not in plain["prompt"][1]["content"]
    assert hinted["prompt"] == guided_messages(RECORDS[0]["sentence"], hint)
    assert hinted["completion"] == plain["completion"]  # the target is the gold command either way


class FakeDecoder:
    def __init__(self):
        self.prompts = self.drafts = None
        self.options = LLMOptions()

    def predict_many(self, sentences, prompts=None, drafts=None):
        self.prompts, self.drafts = prompts, drafts
        return [{"output": '{"frames":[]}', "command": {"frames": []}, "confidence": 0.5,
                 "attempts": [{"kind": "constrained", "output": '{"frames":[]}', "error": None}]} for _ in sentences]


def test_the_method_prompts_with_the_grammar_parse_and_keeps_it_in_the_trace():
    nlu = GrammarNLU(build_lexicon([r for r in RECORDS if r["frames"]]))
    decoder = FakeDecoder()
    results = GuidedMethod(nlu, decoder).predict_many(["bring the cup to the kitchen", "how are you"])
    assert decoder.prompts[0] == guided_messages("bring the cup to the kitchen",
                                                 nlu.predict("bring the cup to the kitchen")["command"])
    assert decoder.prompts[1][1]["content"].endswith('grammar: {"frames":[]}')
    assert decoder.drafts == [nlu.predict("bring the cup to the kitchen")["output"], '{"frames":[]}']  # the hint drafts
    hint = results[0]["attempts"][0]
    assert hint["kind"] == "hint" and json.loads(hint["output"])["frames"][0]["frame"] == "Bringing"
    assert [a["kind"] for a in results[0]["attempts"]] == ["hint", "constrained"]


def test_a_plain_adapter_is_not_a_guided_one(tmp_path):
    with pytest.raises(FileNotFoundError, match="not a guided adapter.*dvc repro train_guided"):
        load_guided(adapter=str(tmp_path))


def test_the_hint_grammar_travels_with_the_adapter(tmp_path):
    lexicon = tmp_path / "lexicon.json"
    save_lexicon(build_lexicon([r for r in RECORDS if r["frames"]]), lexicon)
    adapter = tmp_path / "adapter"
    adapter.mkdir()
    save_hint_grammar(adapter, lexicon, {"alpha": 0.5, "beam": 16})
    assert [(adapter / name).is_file() for name in HINT_FILES] == [True, True]
    assert json.loads((adapter / "guided.json").read_text()) == {"grammar": {"alpha": 0.5, "beam": 16}}
