"""One default per knob: every value params.yaml sets equals the code default of the same setting.

A value written in params.yaml and again, differently, in a dataclass drifts: a user of the library
then gets other behaviour than the pipeline measured.
"""

from __future__ import annotations

import dataclasses

import pytest
import yaml
from conftest import ROOT

PARAMS = yaml.safe_load((ROOT / "params.yaml").read_text())
PARSER_OPTIONS = {"min_confidence", "confidence_power"}  # CommandParser's, not the method's


def defaults(cls) -> dict:
    return {f.name: f.default for f in dataclasses.fields(cls) if f.default is not dataclasses.MISSING}


def test_train_section_equals_trainconfig_defaults():
    from robocmd.training import TrainConfig

    from_params = dataclasses.asdict(TrainConfig.from_params(PARAMS["train"]))
    assert from_params == dataclasses.asdict(TrainConfig())


GUIDED_OPTIONS = {"grammar", "grammar_power", "llm_power"}  # guided's own, beside the decoder's LLMOptions


@pytest.mark.parametrize("method", ["zero_shot", "finetuned", "hybrid", "constrained", "guided"])
def test_llm_sections_equal_llmoptions_defaults(method):
    from robocmd.llm import LLMOptions

    section = {k: v for k, v in PARAMS["infer"][method].items() if k not in PARSER_OPTIONS | GUIDED_OPTIONS}
    expected = defaults(LLMOptions)
    assert {k: expected[k] for k in section} == section


def test_grammar_nlu_section_equals_nluparams_defaults():
    from robocmd.nlu import NLUParams

    section = {k: v for k, v in PARAMS["infer"]["grammar_nlu"].items() if k not in PARSER_OPTIONS}
    expected = defaults(NLUParams)
    assert {k: expected[k] for k in section} == section


def test_guided_runs_grammar_nlu_and_constrained_as_they_are_set():
    """guided's grammar settings and confidence powers are those of infer.grammar_nlu and infer.constrained."""
    guided, infer = PARAMS["infer"]["guided"], PARAMS["infer"]
    assert guided["grammar"] == {k: v for k, v in infer["grammar_nlu"].items() if k not in PARSER_OPTIONS}
    assert guided["grammar_power"] == infer["grammar_nlu"]["confidence_power"]
    assert guided["llm_power"] == infer["constrained"]["confidence_power"]
    llm = {k: v for k, v in guided.items() if k not in PARSER_OPTIONS | GUIDED_OPTIONS}
    assert {k: infer["constrained"][k] for k in infer["constrained"] if k not in PARSER_OPTIONS} == \
        {k: v for k, v in llm.items() if k != "draft_hint"}


def test_every_method_section_sets_min_confidence_in_range():
    for method, section in PARAMS["infer"].items():
        assert 0.0 <= section["min_confidence"] <= 1.0, method
