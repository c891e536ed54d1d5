"""scripts/bench_latency.py builds each method's options as the parser takes them (grammar_nlu had failed on an adapter)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from robocmd import config

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("bench_latency", ROOT / "scripts/bench_latency.py")
bench_latency = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench_latency)


@pytest.mark.parametrize("method, adapter, lexicon, progress", [
    ("grammar_nlu", False, True, False), ("constrained", True, False, True), ("guided", True, True, True),
    ("zero_shot", False, False, True)])
def test_each_method_gets_the_options_it_reads(method, adapter, lexicon, progress):
    options = bench_latency.options_for(method, config.load(ROOT / "params.yaml"), "models/adapters/x", [], "lex.json")
    assert ("adapter" in options, "lexicon" in options, "progress" in options) == (adapter, lexicon, progress)


def test_grammar_nlu_options_build_its_params():
    from robocmd.nlu.grammar_nlu import NLUParams

    options = bench_latency.options_for("grammar_nlu", config.load(ROOT / "params.yaml"), "a", [], "lex.json")
    NLUParams(**{k: v for k, v in options.items() if k not in ("lexicon", "confidence_power", "min_confidence")})
