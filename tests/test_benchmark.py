"""robocmd/benchmark.py, the harness of scripts/bench.py: each method's options as the parser takes them (grammar_nlu
had failed on an adapter), the timings' summary on known values, and the parts some benchmarks share (one command at
a time, what LLM results spent, two checkouts side by side)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from robocmd import config
from robocmd.benchmark import (
    WARM_UP,
    commands,
    decoding_figures,
    least_of_codes,
    method_options,
    one_at_a_time,
    percentile,
    summary,
    timed,
)

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("method, adapter, lexicon, progress", [
    ("grammar_nlu", False, True, False), ("constrained", True, False, True), ("guided", True, True, True),
    ("zero_shot", False, False, True)])
def test_each_method_gets_the_options_it_reads(method, adapter, lexicon, progress):
    options = method_options(method, config.load(ROOT / "params.yaml"), "models/adapters/x", [], "lex.json")
    assert ("adapter" in options, "lexicon" in options, "progress" in options) == (adapter, lexicon, progress)


def test_grammar_nlu_options_build_its_params():
    from robocmd.nlu.grammar_nlu import NLUParams

    options = method_options("grammar_nlu", config.load(ROOT / "params.yaml"), "a", [], "lex.json")
    NLUParams(**{k: v for k, v in options.items() if k not in ("lexicon", "confidence_power", "min_confidence")})


def test_set_overrides_an_option():
    options = method_options("constrained", config.load(ROOT / "params.yaml"), None, ["batch_size=7"])
    assert options["batch_size"] == 7 and "adapter" not in options


def test_summary_and_percentile_on_known_values():
    seconds = [0.010, 0.002, 0.004, 0.003, 0.001]
    assert percentile(seconds, 0.5) == 0.003 and percentile(seconds, 0.95) == 0.010 and percentile([7], 0.95) == 7
    assert summary(seconds, scale=1000, digits=1) == {"n": 5, "least": 1.0, "p50": 3.0, "p95": 10.0, "max": 10.0,
                                                       "mean": 4.0}


def test_timed_counts_every_call_and_keeps_the_last_result():
    calls = []
    seconds, result = timed(lambda: calls.append(1) or len(calls), 3)
    assert len(seconds) == 3 and all(s >= 0 for s in seconds) and result == 3


def test_a_missing_input_names_the_stage_that_writes_it(tmp_path):
    with pytest.raises(SystemExit, match="stage probe_sets"):
        commands(tmp_path / "dev.jsonl", stage="probe_sets")


def test_one_at_a_time_warms_up_untimed_then_parses_each_command_with_its_map():
    calls = []
    figures = one_at_a_time(lambda s, m=None: calls.append((s, m)), ["a", "b"], [None, {"entities": []}], 0.001)
    assert calls == [(s, None) for s in WARM_UP] + [("a", None), ("b", {"entities": []})]
    assert list(figures) == ["commands", "p50_s", "p95_s", "p50_decode_passes", "max_s"] and figures["commands"] == 2


def test_decoding_figures_count_tokens_feedback_rounds_and_fallbacks():
    # tokens 12 + 5, 0, 7: 24 / 3 = 8.0 a command; feedback rounds 1, 0, 0: mean 1/3; one ends in a fallback
    results = [{"attempts": [{"kind": "generate", "new_tokens": 12}, {"kind": "feedback", "new_tokens": 5}]},
               {"attempts": [{"kind": "generate", "new_tokens": None}, {"kind": "fallback"}]},
               {"attempts": [{"kind": "generate", "new_tokens": 7}]}]
    assert decoding_figures(results) == {"new_tokens_per_command": 8.0, "feedback_rounds_per_command": {"0": 2, "1": 1},
                                         "mean_feedback_rounds": 0.333, "fallback_empty": 1}


def test_least_of_codes_runs_each_checkout_first_on_the_path_and_reads_the_last_line():
    child = [sys.executable, "-c", "import json, os; print('log'); print(json.dumps({'k': len(os.environ['PYTHONPATH'])}))"]
    assert least_of_codes(child, {"one": "/x", "two": "/xyz"}, rounds=2) == {"one": {"k": 2}, "two": {"k": 4}}
