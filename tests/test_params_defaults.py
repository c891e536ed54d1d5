"""One default per knob: the dataclasses hold every default, and params.yaml, read through the one loader
(robocmd.config, robocmd.options), builds objects equal to them, field for field.

A value written in params.yaml and again, differently, in a dataclass drifts: a user of the library
then gets other behaviour than the pipeline measured. The parser's own options (confidence_power,
min_confidence) and guided's powers are the measured exceptions: fitted on dev, they have no code default
to equal; CommandParser.from_params and `robocmd parse` read them from params.yaml.
"""

from __future__ import annotations

import dataclasses
import json

import pytest
from conftest import ROOT

from robocmd import config
from robocmd.options import llm_options, nlu_params, train_config
from robocmd.verifier import Verifier

PARAMS = config.load(ROOT / "params.yaml")


def test_train_section_builds_the_trainconfig_defaults():
    from robocmd.llm.training import TrainConfig

    assert dataclasses.asdict(train_config(PARAMS)) == dataclasses.asdict(TrainConfig())


@pytest.mark.parametrize("method", config.LLM_METHODS)
def test_llm_sections_build_the_llmoptions_defaults(method):
    from robocmd.llm.methods import LLMOptions

    assert llm_options(PARAMS, method) == LLMOptions()


@pytest.mark.parametrize("method", ["grammar_nlu", "guided"])
def test_grammar_settings_build_the_nluparams_defaults(method):
    from robocmd.nlu.grammar_nlu import NLUParams

    assert nlu_params(PARAMS, method) == NLUParams()


def test_a_changed_value_is_seen():
    """The equality above can fail: one changed value gives another object."""
    from robocmd.llm.methods import LLMOptions

    changed = config.load(ROOT / "params.yaml", overrides=["infer.constrained.max_new_tokens=81"])
    assert llm_options(changed, "constrained") != LLMOptions()


def test_guided_runs_grammar_nlu_and_constrained_as_they_are_set():
    """guided's grammar settings and confidence powers are those of infer.grammar_nlu and infer.constrained."""
    guided, infer = PARAMS["infer"]["guided"], PARAMS["infer"]
    assert nlu_params(PARAMS, "guided") == nlu_params(PARAMS, "grammar_nlu")
    assert guided["grammar_power"] == infer["grammar_nlu"]["confidence_power"]
    assert guided["llm_power"] == infer["constrained"]["confidence_power"]
    assert llm_options(PARAMS, "guided") == llm_options(PARAMS, "constrained")


def test_every_method_section_sets_the_parser_options_in_range():
    for method, section in PARAMS["infer"].items():
        assert 0.0 <= section["min_confidence"] <= 1.0, method
        assert section["confidence_power"] > 0, method


def test_the_shipped_policy_is_the_one_the_cv_chose():
    """trust.policy.guided is metrics/cv_verifier.json's shipped form and threshold; its verifier is the artefact."""
    shipped = json.loads((ROOT / "metrics/cv_verifier.json").read_text())["shipped"]
    policy = PARAMS["trust"]["policy"]["guided"]
    assert policy["enabled"] and policy["form"] == "threshold" and policy["threshold"] == shipped["threshold"]
    assert (policy["verifier"] is not None) == (shipped["form"] == "verifier")
    if policy["verifier"]:
        Verifier.load(ROOT / policy["verifier"])  # loads: the features are this code's
