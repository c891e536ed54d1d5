"""The typed options of each part, from params loaded by robocmd.config: one function per dataclass.

The dataclasses are the single source of every default (TrainConfig, LLMOptions, NLUParams); a params
file sets what the pipeline measured, and an unknown key fails, naming the known ones.

    params = config.load("params.yaml", profile="params/llama3-8b.yaml")
    train_config(params).quantize_4bit   # True
    llm_options(params, "guided")        # guided's constrained decoder: LLMOptions(...)
"""

from __future__ import annotations

from pathlib import Path

from robocmd.config import GUIDED_OPTIONS, LLM_METHODS, PARSER_OPTIONS, method_section, section
from robocmd.llm.methods import LLMOptions
from robocmd.llm.training import TrainConfig
from robocmd.nlu.grammar_nlu import NLUParams


def train_config(params: dict, base_model: str | Path | None = None) -> TrainConfig:
    """TrainConfig of the ``train`` section (``base_model``: the stage's models/base, else TrainConfig's default)."""
    values = section(params, "train")
    if base_model is not None:
        values["base_model"] = str(base_model)
    return TrainConfig.from_params(values)


def nlu_params(params: dict, method: str = "grammar_nlu") -> NLUParams:
    """NLUParams of ``infer.grammar_nlu`` (or of guided's ``grammar``)."""
    values = method_section(params, method)
    if method == "guided":
        values = dict(values.get("grammar") or {})
    else:
        values = {k: v for k, v in values.items() if k not in PARSER_OPTIONS + ("lexicon",)}
    try:
        return NLUParams(**values)
    except TypeError as err:  # an unknown key
        raise ValueError(f"infer.{method}{'.grammar' if method == 'guided' else ''}: {err}; "
                         f"known: {sorted(NLUParams.__dataclass_fields__)}") from None


def llm_options(params: dict, method: str) -> LLMOptions:
    """LLMOptions of ``infer.<method>`` (guided: of its constrained decoder); unknown keys fail loudly."""
    skip = PARSER_OPTIONS + (GUIDED_OPTIONS if method == "guided" else ())
    values = {k: v for k, v in method_section(params, method).items() if k not in skip}
    return LLMOptions.of("constrained" if method == "guided" else method, values)


def typed_options(params: dict) -> dict:
    """Every config object the params give, constructed (not run): TrainConfig, NLUParams, each LLMOptions."""
    out = {"train": train_config(params), "grammar_nlu": nlu_params(params), "guided.grammar": nlu_params(params, "guided")}
    out.update({m: llm_options(params, m) for m in LLM_METHODS})
    return out
