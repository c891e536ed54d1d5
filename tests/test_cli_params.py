"""`robocmd parse` uses the measured settings: the CLI, the Python API (CommandParser.from_params) and the DVC
stage's code path (stages/infer.py build_parser), given one params file, give identical predictions."""

from __future__ import annotations

import importlib
import json
import shutil
import sys

import pytest
import yaml
from conftest import ROOT

from robocmd import config
from robocmd.cli import main
from robocmd.parser import CommandParser

DEV = ROOT / "data/split/dev.jsonl"
LEXICON = ROOT / "data/lexicon.json"
needs_data = pytest.mark.skipif(not (DEV.is_file() and LEXICON.is_file()),
                                reason="needs data/split/dev.jsonl and data/lexicon.json (stages convert, split, lexicon)")
UNSURE = "long time no see"  # grammar_nlu parses it at a confidence below params.yaml's min_confidence


def _stage(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "stages"))
    sys.modules.pop("infer", None)
    return importlib.import_module("infer")


def _cli_rows(capsys, argv) -> tuple[list[dict], str]:
    assert main(argv) == 0
    captured = capsys.readouterr()
    return [json.loads(line) for line in captured.out.splitlines()], captured.err


def _one_line(folder, text):
    path = folder / "one.txt"
    path.write_text(text + "\n", encoding="utf-8")
    return path


def _same(rows: list[dict], results: list[dict]) -> None:
    assert len(rows) == len(results)
    for row, result in zip(rows, results):
        assert {k: v for k, v in row.items() if k not in ("sentence", "id", "map")} == result


@needs_data
def test_cli_reads_params_yaml_of_the_current_directory(capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    rows, err = _cli_rows(capsys, ["parse", "--method", "grammar_nlu", "--input", str(_one_line(tmp_path, UNSURE))])
    assert "settings from params.yaml (infer.grammar_nlu)" in err
    assert rows[0]["command"] == {"frames": []} and rows[0]["attempts"][-1]["kind"] == "unsure"


@needs_data
@pytest.mark.parametrize("flags", [["--min-confidence", "0"], ["--set", "min_confidence=0"]])
def test_explicit_flags_override_one_key(capsys, monkeypatch, tmp_path, flags):
    monkeypatch.chdir(ROOT)
    rows, _ = _cli_rows(capsys, ["parse", "--method", "grammar_nlu", *flags, "--input", str(_one_line(tmp_path, UNSURE))])
    assert rows[0]["command"]["frames"] and rows[0]["attempts"][-1]["kind"] != "unsure"
    assert rows[0]["confidence"] < config.load()["infer"]["grammar_nlu"]["min_confidence"]  # still calibrated


@needs_data
def test_without_a_params_file_the_cli_says_so_and_uses_the_library_defaults(capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    rows, err = _cli_rows(capsys, ["parse", "--method", "grammar_nlu", "--lexicon", str(LEXICON),
                                      "--input", str(_one_line(tmp_path, UNSURE))])
    assert "no params file: library defaults" in err
    assert rows[0]["command"]["frames"] and "raw_confidence" not in rows[0]  # power 1, no threshold


@needs_data
def test_grammar_nlu_cli_api_and_stage_agree_on_dev(capsys, monkeypatch, tmp_path):
    params = ROOT / "params.yaml"
    monkeypatch.chdir(tmp_path)  # the artefacts are found relative to the params file, not the current directory
    rows, err = _cli_rows(capsys, ["parse", "--method", "grammar_nlu", "--params", str(params), "--input", str(DEV)])
    assert f"settings from {params}" in err
    records = [json.loads(line) for line in DEV.read_text(encoding="utf-8").splitlines()]
    assert [r["id"] for r in rows] == [r["id"] for r in records]  # a .jsonl input's ids pass through
    sentences, maps = [r["sentence"] for r in records], [r["map"] for r in records]  # each line's map is used
    api = CommandParser.from_params("grammar_nlu", params).predict_many(sentences, maps)
    stage = _stage(monkeypatch).build_parser("grammar_nlu", [f"lexicon={LEXICON}"], params).predict_many(sentences, maps)
    _same(rows, api)
    assert all("groundings" in r["command"] for r in api)
    assert api == stage
    assert any("raw_confidence" in r for r in api)  # the file's calibration power is in force


# ---------------------------------------------------------------- the LLM methods, on a tiny random model

LLM_N = 8  # the first dev commands


@pytest.fixture(scope="module")
def project(tiny_llm, tmp_path_factory):
    """A folder laid out as the pipeline leaves it: params.yaml (the real one, pointed at the tiny model,
    short replies), the lexicon and the adapter at their pipeline paths."""
    base, adapter = tiny_llm
    folder = tmp_path_factory.mktemp("project")
    params = config.load(ROOT / "params.yaml")
    for method in config.LLM_METHODS:
        params["infer"][method].update(base_model=str(base), max_new_tokens=20, batch_size=4, dtype="float32", threads=1)
    (folder / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False), encoding="utf-8")
    shutil.copytree(adapter, folder / config.ADAPTER_DIR)
    shutil.copy(ROOT / "models/verifier.json", folder / "models/verifier.json")  # trust.policy.guided's
    (folder / "data").mkdir()
    shutil.copy(LEXICON, folder / config.LEXICON_FILE)
    records = [json.loads(line) for line in DEV.read_text(encoding="utf-8").splitlines()[:LLM_N]]
    # without their maps: these tests compare settings, not groundings (tests/test_cli_map.py has those)
    (folder / "dev.jsonl").write_text("".join(json.dumps({k: v for k, v in r.items() if k != "map"}) + "\n"
                                              for r in records), encoding="utf-8")
    return folder


STAGE_ARTEFACTS = {"zero_shot": [], "finetuned": ["adapter"], "hybrid": ["adapter"], "constrained": ["adapter"],
                   "guided": ["lexicon", "adapter"]}  # what dvc.yaml passes the infer stage


@needs_data
@pytest.mark.parametrize("method", config.LLM_METHODS)
def test_llm_method_cli_api_and_stage_agree(method, project, capsys, monkeypatch, tmp_path):
    if method in ("constrained", "guided"):
        pytest.importorskip("llguidance")
    monkeypatch.chdir(tmp_path)
    params = project / "params.yaml"
    rows, err = _cli_rows(capsys, ["parse", "--method", method, "--params", str(params),
                                   "--input", str(project / "dev.jsonl")])
    assert f"settings from {params} (infer.{method})" in err
    sentences = [json.loads(line)["sentence"] for line in (project / "dev.jsonl").read_text().splitlines()]
    api = CommandParser.from_params(method, params).predict_many(sentences)
    paths = {"adapter": project / config.ADAPTER_DIR, "lexicon": project / config.LEXICON_FILE}
    stage = _stage(monkeypatch).build_parser(method, [f"{k}={paths[k]}" for k in STAGE_ARTEFACTS[method]], params)
    _same(rows, api)
    # the stage parses as the robot would, less act or ask (trust.policy), which a robot gets and a stage does not
    assert stage.predict_many(sentences) == CommandParser.from_params(method, params, policy=None).predict_many(sentences)
