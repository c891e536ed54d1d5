"""One configuration for every entry point: a params file, its profiles and ``KEY=VALUE`` overrides.

The DVC stages, the scripts, the CLI and ``CommandParser.from_params`` all read settings here, one way:

- ``load(path, profile, overrides)``: params.yaml (or another file), then a profile (``params/*.yaml``: a
  file of overrides), then ``KEY=VALUE`` strings; every key must already exist in the file, as
  ``dvc exp run -S`` demands, so a typo fails here instead of being ignored;
- ``apply_overrides`` / ``parse_assignment``: the one ``KEY=VALUE`` parser (dotted keys, YAML values:
  ``infer.guided.grammar.beam=16``, ``train.lora.r=8``, ``train.lora.target_modules=[q_proj,v_proj]``);
- ``parser_options``: the keyword arguments of a method's CommandParser (its section, overrides, artefacts);
  robocmd.options builds the typed options of each part from the same params (TrainConfig, LLMOptions,
  NLUParams). The dataclasses hold every default; params.yaml holds what the pipeline measured
  (tests/test_params_defaults.py keeps the two equal).

This module imports no other robocmd module: every DVC stage reads its params through it, and a stage's deps
(dvc.yaml, checked by tests/test_dvc_wiring.py) are what it imports.

A profile is applied to an experiment with one command, so that DVC tracks exactly what changed:

    python -m robocmd.config exp-run params/llama3-8b.yaml          # = dvc exp run -S key=value ... (every key)
    python -m robocmd.config exp-args params/llama3-8b.yaml         # prints those -S arguments, one per line
    python -m robocmd.config show params/llama3-8b.yaml train.epochs=1   # the params it gives, as YAML
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from collections.abc import Iterable
from pathlib import Path

import yaml

PARAMS_FILE = Path("params.yaml")      # the pipeline's params, in the project root (the CLI's default)
BASE_MODEL_DIR = "models/base"         # stage base_model's output: every LLM method's and the training's base model
LEXICON_FILE = "data/lexicon.json"     # stage lexicon's output (params.yaml lexicon.output; a test keeps them equal)
ADAPTER_DIR = "models/adapters/smollm2-lora"  # stage train's output (dvc.yaml vars: adapter; a test keeps them equal)
PARSER_OPTIONS = ("confidence_power", "min_confidence", "policy")  # CommandParser's own options; the rest are the method's
GUIDED_OPTIONS = ("lexicon", "grammar", "grammar_power", "llm_power", "gate")  # guided's own, beside its decoder's LLMOptions
LLM_METHODS = ("zero_shot", "finetuned", "hybrid", "constrained", "guided")
# the artefacts each method loads, as stage infer receives them from dvc.yaml (the CLI's defaults with a params file)
ARTEFACTS = {"grammar_nlu": ("lexicon",), "zero_shot": ("base_model",), "finetuned": ("base_model", "adapter"),
             "hybrid": ("base_model", "adapter"), "constrained": ("base_model", "adapter"),
             "guided": ("lexicon", "base_model", "adapter")}
# relative to the params file's folder
PATH_OPTIONS = ("base_model", "adapter", "lexicon", "draft_lexicon", "frames_lexicon")


class ConfigError(ValueError):
    """A params file, profile or override that cannot be applied; the message names it and the fix."""


# ---------------------------------------------------------------- KEY=VALUE, the one parser


def parse_assignment(item: str, source: str = "override") -> tuple[str, object]:
    """``"train.lora.r=8"`` -> ``("train.lora.r", 8)``: the value is read as YAML (``KEY=`` gives null).

    Example:
        >>> parse_assignment("train.lora.target_modules=[q_proj,v_proj]")
        ('train.lora.target_modules', ['q_proj', 'v_proj'])
    """
    key, sep, value = str(item).partition("=")
    key = key.strip()
    if not sep or not key or " " in key:
        raise ConfigError(f"{source}: expected KEY=VALUE (a dotted key, a YAML value), got {item!r}")
    try:
        return key, yaml.safe_load(value)
    except yaml.YAMLError as err:
        raise ConfigError(f"{source}: the value of {key} is not YAML ({err}); quote it, e.g. {key}='...'") from None


def set_key(mapping: dict, key: str, value, strict: bool = True, source: str = "override") -> None:
    """Set the dotted ``key`` of ``mapping`` in place. ``strict``: the key must exist already (a typo fails)."""
    node = mapping
    parts = key.split(".")
    for i, part in enumerate(parts[:-1]):
        if part not in node and not strict:
            node[part] = {}
        child = node.get(part)
        if not isinstance(child, dict):
            where = ".".join(parts[:i + 1])
            if child is None and part not in node:
                raise ConfigError(f"{source}: unknown key {key!r}: there is no section {where!r}; "
                                  f"known here: {sorted(node)}")
            raise ConfigError(f"{source}: {key!r}: {where!r} is a value, not a section")
        node = child
    if strict and parts[-1] not in node:
        raise ConfigError(f"{source}: unknown key {key!r}; known in its section: {sorted(node)}. "
                          "Fix the key, or add it to the params file first")
    node[parts[-1]] = value


def apply_overrides(mapping: dict, items: Iterable[str], strict: bool = True, source: str = "override") -> dict:
    """A copy of ``mapping`` with every ``KEY=VALUE`` of ``items`` set (see ``parse_assignment``, ``set_key``)."""
    out = copy.deepcopy(mapping)
    for item in items:
        key, value = parse_assignment(item, source)
        set_key(out, key, value, strict, source)
    return out


def format_value(value) -> str:
    """A value as ``parse_assignment`` and ``dvc exp run -S`` (Hydra) both read it back, without spaces.

    Example: format_value(["q_proj", "v_proj"]) == "[q_proj,v_proj]"; format_value(2e-4) == "0.0002"
    """
    if isinstance(value, dict):
        raise ConfigError(f"a mapping is not one value: {value!r}; write its keys one by one")
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(format_value(v) for v in value) + "]"
    if isinstance(value, str):
        plain = value and not any(c in value for c in " ,[]{}()'\"=:#\\") and yaml.safe_load(value) == value
        return value if plain else json.dumps(value)
    text = json.dumps(value)  # true, false, null, numbers
    if isinstance(value, float) and "e" in text and "." not in text:
        text = text.replace("e", ".0e")  # YAML 1.1 reads 1e-05 as a string, 1.0e-05 as a number
    return text


def flatten(mapping: dict, prefix: str = "") -> list[tuple[str, object]]:
    """(dotted key, value) of every leaf; a list or an empty mapping is a leaf."""
    out = []
    for key, value in mapping.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            out += flatten(value, name + ".")
        else:
            out.append((name, value))
    return out


# ---------------------------------------------------------------- files


def read_yaml(path: str | Path) -> dict:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such params file") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a params file is a mapping of sections, got {type(data).__name__}")
    return data


def profile_overrides(profile: str | Path) -> list[str]:
    """A profile (a params-shaped file of the values it changes) as ``KEY=VALUE`` strings, file order."""
    return [f"{key}={format_value(value)}" for key, value in flatten(read_yaml(profile))]


def load(path: str | Path = PARAMS_FILE, profile: str | Path | None = None, overrides: Iterable[str] = ()) -> dict:
    """The params of ``path``, with the profile's overrides, then ``overrides``, applied (keys must exist)."""
    params = read_yaml(path)
    if profile is not None:
        params = apply_overrides(params, profile_overrides(profile), source=f"profile {profile} (on {path})")
    return apply_overrides(params, overrides, source=f"override (on {path})")


def section(params: dict, name: str) -> dict:
    """One section as a dict (dotted names reach nested ones: ``infer.hybrid``); {} when absent."""
    value = params
    for part in name.split("."):
        value = (value or {}).get(part) if isinstance(value, dict) else None
    return dict(value or {})


# ---------------------------------------------------------------- a method's options


def method_section(params: dict, method: str) -> dict:
    """``infer.<method>``, {} when absent (CommandParser rejects an unknown method, naming the known ones)."""
    return section(params, f"infer.{method}")


def parser_options(method: str, params: dict, overrides: Iterable[str] = (), folder: str | Path | None = None,
                   artefacts: bool = False) -> dict:
    """The keyword arguments of ``CommandParser(method, ...)``: ``infer.<method>``, then ``overrides``.

    ``artefacts``: fill in what the pipeline built where the method loads it and the section does not say:
    the lexicon (``lexicon.output``), the adapter (ADAPTER_DIR) and the base model (BASE_MODEL_DIR); and the
    act-or-ask policy a robot gets (``trust.policy.<method>``, robocmd.policy), which the pipeline's stages do not.
    ``folder``: the params file's folder; relative paths written in the file (PATH_OPTIONS) are relative to it.
    ``overrides``: ``KEY=VALUE`` strings relative to the method's section (``beam=16``; guided: ``grammar.beam=16``;
    ``adapter=DIR``, relative to the current directory); new keys are allowed: the method's typed options
    reject unknown ones.
    """
    options = method_section(params, method)
    if artefacts:
        pipeline = {"lexicon": section(params, "lexicon").get("output") or LEXICON_FILE, "adapter": ADAPTER_DIR,
                    "base_model": BASE_MODEL_DIR}
        for name in ARTEFACTS.get(method, ()):
            options.setdefault(name, pipeline[name])
        policy = dict(section(params, "trust.policy").get(method) or {})
        if folder is not None and isinstance(policy.get("verifier"), str) and not Path(policy["verifier"]).is_absolute():
            policy["verifier"] = str(Path(folder) / policy["verifier"])  # the artefact, beside the params file
        if policy:
            options.setdefault("policy", policy)
    if folder is not None:
        for name in PATH_OPTIONS:
            if isinstance(options.get(name), str) and not Path(options[name]).is_absolute():
                options[name] = str(Path(folder) / options[name])
    return apply_overrides(options, overrides, strict=False, source=f"infer.{method} override")


# ---------------------------------------------------------------- profiles -> dvc exp run


def exp_args(profile: str | Path, params: str | Path = PARAMS_FILE) -> list[str]:
    """``["-S", "key=value", ...]`` for ``dvc exp run``: every key the profile sets, checked against ``params``."""
    overrides = profile_overrides(profile)
    load(params, overrides=overrides)  # an unknown key fails here, naming it, before DVC runs anything
    return [arg for item in overrides for arg in ("-S", item)]


def build_parser():
    """``python -m robocmd.config``'s parser (tests/test_readme_commands.py parses the README's lines with it)."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m robocmd.config", description="params files, profiles, overrides")
    ap.add_argument("--params", type=Path, default=PARAMS_FILE, help="the params file (default ./params.yaml)")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("exp-run", help="dvc exp run with the profile's -S arguments (and any further dvc args)")
    run.add_argument("profile", type=Path)
    run.add_argument("dvc_args", nargs=argparse.REMAINDER, help="passed to dvc exp run, e.g. --name llama3")
    args_ = sub.add_parser("exp-args", help="print the profile's -S arguments, one pair per line")
    args_.add_argument("profile", type=Path)
    show = sub.add_parser("show", help="print the params a profile and overrides give, as YAML")
    show.add_argument("profile", type=Path, nargs="?")
    show.add_argument("overrides", nargs="*", metavar="KEY=VALUE")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "show":
            profile = args.profile
            if profile is not None and "=" in str(profile):  # no profile, only overrides
                args.overrides.insert(0, str(profile))
                profile = None
            print(yaml.safe_dump(load(args.params, profile, args.overrides), sort_keys=False), end="")
            return 0
        argv_ = exp_args(args.profile, args.params)
        if args.command == "exp-args":
            print("\n".join(f"{a} {b}" for a, b in zip(argv_[::2], argv_[1::2])))
            return 0
        command = [sys.executable, "-m", "dvc", "exp", "run", *argv_, *args.dvc_args]
        print("robocmd.config: " + " ".join(command[1:]), file=sys.stderr, flush=True)
        return subprocess.call(command)
    except ConfigError as err:
        print(f"robocmd.config: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
