"""robocmd.config: one loader, one KEY=VALUE parser, profiles that DVC applies exactly as the loader does."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from conftest import ROOT

from robocmd import config
from robocmd.config import ConfigError

PARAMS = ROOT / "params.yaml"
PROFILES = sorted((ROOT / "params").glob("*.yaml"))


def test_assignments_are_dotted_keys_and_yaml_values():
    assert config.parse_assignment("train.lora.r=8") == ("train.lora.r", 8)
    assert config.parse_assignment("a=[q_proj,v_proj]") == ("a", ["q_proj", "v_proj"])
    assert config.parse_assignment("a=b=c") == ("a", "b=c")          # the first = splits
    assert config.parse_assignment("a=") == ("a", None)
    assert config.parse_assignment("a=true") == ("a", True)
    for bad in ("novalue", "=3", "a b=1"):
        with pytest.raises(ConfigError, match="expected KEY=VALUE"):
            config.parse_assignment(bad)


def test_overrides_set_existing_keys_and_name_an_unknown_one():
    params = {"train": {"epochs": 3, "lora": {"r": 16}}}
    out = config.apply_overrides(params, ["train.lora.r=8", "train.epochs=1.5"])
    assert out == {"train": {"epochs": 1.5, "lora": {"r": 8}}} and params["train"]["lora"]["r"] == 16  # a copy
    with pytest.raises(ConfigError, match=r"unknown key 'train.name'.*\['epochs', 'lora'\]"):
        config.apply_overrides(params, ["train.name=x"])
    with pytest.raises(ConfigError, match="no section 'base'"):
        config.apply_overrides(params, ["base.seed=1"])
    with pytest.raises(ConfigError, match="is a value, not a section"):
        config.apply_overrides(params, ["train.epochs.x=1"])
    assert config.apply_overrides({}, ["grammar.beam=16"], strict=False) == {"grammar": {"beam": 16}}


@pytest.mark.parametrize("value", [3, 0.0002, 1e-05, 2.5, True, False, None, "bf16", "all-linear",
                                   "meta-llama/Meta-Llama-3-8B-Instruct", "a b", "true", "42", "x:y", "",
                                   ["q_proj", "k_proj"], [0, 1], []])
def test_a_formatted_value_reads_back_as_itself(value):
    text = config.format_value(value)
    assert " " not in text or value == "a b"
    assert config.parse_assignment(f"k={text}") == ("k", value)


def test_params_yaml_loads_through_the_loader_unchanged():
    assert config.load(PARAMS) == yaml.safe_load(PARAMS.read_text())


def test_a_profile_with_an_unknown_key_fails_naming_it_and_the_file(tmp_path):
    """The old llama3-8b profile set base.seed and train.name, which params.yaml does not have."""
    bad = tmp_path / "old.yaml"
    bad.write_text("base:\n  seed: 42\n  model: x\n")
    with pytest.raises(ConfigError, match=r"profile .*old.yaml.*unknown key 'base.seed'"):
        config.load(PARAMS, profile=bad)


@pytest.mark.parametrize("profile", PROFILES, ids=[p.name for p in PROFILES])
def test_every_profile_builds_every_config_object(profile):
    """Each profile under params/ applies to params.yaml, and every typed option is constructed from the result
    (CUDA-only settings such as quantize_4bit are constructed here, not run)."""
    from robocmd.llm.methods import LLMOptions
    from robocmd.llm.training import TrainConfig, lora_config
    from robocmd.nlu.grammar_nlu import NLUParams
    from robocmd.options import typed_options

    params = config.load(PARAMS, profile=profile)
    for key, value in config.flatten(yaml.safe_load(profile.read_text())):
        got = params
        for part in key.split("."):
            got = got[part]
        assert got == value, key  # what the profile says is what the loader gives
    built = typed_options(params)
    assert isinstance(built["train"], TrainConfig) and isinstance(built["grammar_nlu"], NLUParams)
    assert all(isinstance(built[m], LLMOptions) for m in config.LLM_METHODS)
    assert lora_config(built["train"]).r == built["train"].lora_r


def test_the_llama3_profile_is_the_qlora_run():
    from robocmd.options import train_config

    train = train_config(config.load(PARAMS, profile=ROOT / "params/llama3-8b.yaml"))
    assert train.quantize_4bit and train.gradient_checkpointing and train.optim == "paged_adamw_8bit"
    assert train.target_modules == ["q_proj", "k_proj", "v_proj"] and train.learning_rate == 2e-4


@pytest.mark.parametrize("profile", PROFILES, ids=[p.name for p in PROFILES])
def test_dvc_applies_a_profiles_arguments_as_the_loader_does(profile, tmp_path):
    """`dvc exp run -S ...` edits params.yaml through Hydra's override grammar (dvc.utils.hydra, the code it runs):
    the exp-args of a profile must give exactly the params robocmd.config gives."""
    pytest.importorskip("hydra")
    from dvc.utils.hydra import apply_overrides

    copy = tmp_path / "params.yaml"
    copy.write_text(PARAMS.read_text())
    args = config.exp_args(profile, PARAMS)
    assert args[::2] == ["-S"] * (len(args) // 2)
    apply_overrides(copy, args[1::2])
    assert yaml.safe_load(copy.read_text()) == config.load(PARAMS, profile=profile)


def test_exp_args_prints_one_pair_a_line_and_exp_run_calls_dvc(capsys, monkeypatch):
    assert config.main(["--params", str(PARAMS), "exp-args", str(ROOT / "params/llama3-8b.yaml")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "-S base.model=meta-llama/Meta-Llama-3-8B-Instruct" in lines
    assert "-S train.lora.target_modules=[q_proj,k_proj,v_proj]" in lines
    calls = []
    monkeypatch.setattr(config.subprocess, "call", lambda command: calls.append(command) or 0)
    assert config.main(["--params", str(PARAMS), "exp-run", str(ROOT / "params/llama3-8b.yaml"), "--name", "l3"]) == 0
    assert calls[0][1:5] == ["-m", "dvc", "exp", "run"] and calls[0][-2:] == ["--name", "l3"]
    assert "train.quantize_4bit=true" in calls[0]


def test_exp_run_refuses_a_profile_with_an_unknown_key_before_dvc_runs(tmp_path, capsys, monkeypatch):
    bad = tmp_path / "bad.yaml"
    bad.write_text("train:\n  name: x\n")
    monkeypatch.setattr(config.subprocess, "call", lambda command: pytest.fail("dvc must not run"))
    assert config.main(["--params", str(PARAMS), "exp-run", str(bad)]) == 1
    assert "unknown key 'train.name'" in capsys.readouterr().err


def test_the_pipeline_paths_are_written_once_and_agree_with_dvc_yaml():
    dvc_vars = {k: v for item in yaml.safe_load((ROOT / "dvc.yaml").read_text())["vars"] for k, v in item.items()}
    params = config.load(PARAMS)
    assert dvc_vars["adapter"] == config.ADAPTER_DIR
    assert dvc_vars["methods"]["zero_shot"]["model"] == config.BASE_MODEL_DIR
    assert dvc_vars["methods"]["grammar_nlu"]["model"] == params["lexicon"]["output"] == config.LEXICON_FILE
    assert {params["infer"][m]["base_model"] for m in config.LLM_METHODS} == {config.BASE_MODEL_DIR}
    for method, spec in dvc_vars["methods"].items():  # the artefact dvc.yaml passes is one the CLI fills in
        assert spec["option"] in config.ARTEFACTS[method], method


def test_parser_options_fill_the_artefacts_relative_to_the_params_file(tmp_path):
    params = config.load(PARAMS)
    got = config.parser_options("guided", params, ["grammar.beam=16", "adapter=elsewhere"], folder=tmp_path,
                                artefacts=True)
    assert got["lexicon"] == str(tmp_path / "data/lexicon.json") and got["base_model"] == str(tmp_path / "models/base")
    assert got["adapter"] == "elsewhere"  # an override is the caller's, relative to the current directory
    assert got["grammar"]["beam"] == 16 and got["llm_power"] == params["infer"]["guided"]["llm_power"]
    assert "adapter" not in config.parser_options("guided", params)  # artefacts only when asked


def test_key_value_parsing_is_written_once():
    """Every KEY=VALUE of the project goes through robocmd.config.parse_assignment: no other split on '='."""
    pattern = re.compile(r"""(split|partition)\(\s*["']=["']""")
    found = [str(p.relative_to(ROOT)) for folder in ("robocmd", "stages", "scripts") for p in (ROOT / folder).glob("*.py")
             if p.name != "config.py" and pattern.search(p.read_text(encoding="utf-8"))]
    assert found == []
    assert pattern.search(Path(config.__file__).read_text(encoding="utf-8"))  # the check sees the one place
