"""Every command the README shows is walked: parsed as its tool parses it, and checked against what it names.

The walk reads the ```bash blocks, the ``$ `` lines of indented examples and the commands of the tables. For each:
- ``robocmd ...`` and ``python -m robocmd.config ...`` go through the tool's own argparse parser;
- ``python scripts/X.py --flag`` needs the script, and every flag in its ``--help``;
- ``dvc repro X`` / ``dvc exp run X -S key=value`` need the pipeline file or stage, and each key in params.yaml;
- a path under data/, models/, metrics/ or plots/ must be an output of a stage (dvc.yaml, cv/dvc.yaml) or tracked.
Nothing long runs here: tests/test_pipeline_reduced.py runs the pipeline these commands drive, reduced.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from functools import cache

import pytest
import yaml
from conftest import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")
TABLE_COMMAND = re.compile(r"\| `((?:[A-Z_]+=\S+ )*(?:python|dvc|robocmd|bash) [^`]+)` \|")
OUTPUT_ROOTS = ("data/", "models/", "metrics/", "plots/")
# tools whose lines name no project file or option to check (their own documentation covers them)
PLAIN_TOOLS = {"git", "pip", "echo", "cp", "export"}
DVC_OWN = {("exp", "show"), ("metrics", "diff"), ("metrics", "show"), ("plots", "show"), ("remote", "add"),
           ("push",), ("pull",), ("status",)}


def readme_commands(text: str = README) -> list[str]:
    lines = [line for block in re.findall(r"```(?:bash|sh)\n(.*?)```", text, re.S) for line in block.splitlines()]
    lines += [m.group(1) for m in re.finditer(r"^\s{2,}\$ (.*)$", text, re.M)]
    lines += TABLE_COMMAND.findall(text)
    return [line.strip() for line in lines if line.strip() and not line.strip().startswith("#")]


def commands(line: str) -> list[list[str]]:
    """The argv of each command of a line (joined by && or ;), comments and leading VAR=value dropped."""
    words = shlex.split(line, comments=True)
    out, current = [], []
    for word in words + ["&&"]:
        if word in ("&&", ";"):
            while current and re.fullmatch(r"[A-Z_]+=\S*", current[0]):
                current.pop(0)
            if current:
                out.append(current)
            current = []
        else:
            current.append(word)
    return out


@cache
def read_yaml(name: str) -> dict:
    return yaml.safe_load((ROOT / name).read_text())


def _lookup(variables: dict, name: str):
    node = variables
    for part in name.split("."):
        node = node[part]
    return node


def _resolved(variables: dict, match: re.Match) -> str:
    try:
        return str(_lookup(variables, match.group(1)))
    except (KeyError, TypeError):  # a foreach placeholder (item, key): matched against the items below
        return match.group(0)


@cache
def stage_outputs() -> list[re.Pattern]:
    """Each stage's outs as a pattern: vars resolved, ``${item}``/``${key}`` one of the stage's foreach items."""
    params = read_yaml("params.yaml")
    found = []
    for name in ("dvc.yaml", "cv/dvc.yaml"):
        pipeline = read_yaml(name)
        variables = {k: v for entry in pipeline.get("vars", []) if isinstance(entry, dict) for k, v in entry.items()}
        variables = {**params, **variables}
        for stage in pipeline["stages"].values():
            body, items = stage.get("do", stage), stage.get("foreach")
            if isinstance(items, str):
                items = _lookup(variables, items.strip("${}"))
            choices = "|".join(re.escape(str(i)) for i in (items or []))
            for out in body.get("outs", []) + body.get("metrics", []) + body.get("plots", []):
                path = str(next(iter(out)) if isinstance(out, dict) else out)
                path = re.sub(r"\$\{([\w.]+)\}", lambda m: _resolved(variables, m), path)
                pattern = re.escape(path)
                pattern = re.sub(r"\\\$\\\{(item|key)\\\}", f"(?:{choices})", pattern)
                found.append(re.compile(pattern + r"(/.*)?"))
    return found


def check_path(word: str) -> None:
    """A pipeline path that a user reads must be made by a stage (or be in git)."""
    if not word.startswith(OUTPUT_ROOTS) or not re.fullmatch(r"[\w./-]+", word):  # a pattern (dvc --drop) is no path
        return
    tracked = subprocess.run(["git", "ls-files", "--error-unmatch", word], cwd=ROOT, capture_output=True).returncode == 0
    assert tracked or any(p.fullmatch(word) for p in stage_outputs()), f"{word}: no stage writes it"


def params_key_exists(key: str) -> bool:
    node = read_yaml("params.yaml")
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


@cache
def script_help(script: str) -> str:
    done = subprocess.run([sys.executable, script, "--help"], cwd=ROOT, capture_output=True, text=True, timeout=300,
                          env={"PATH": "/usr/bin:/bin"})  # scripts import the installed (editable) package
    assert done.returncode == 0, f"{script} --help failed: {done.stderr[-500:]}"
    return done.stdout


def check_python(argv: list[str]) -> None:
    if argv[1] == "-m":
        module, rest = argv[2], argv[3:]
        if module == "robocmd.config":
            from robocmd import config

            config.build_parser().parse_args(rest)
        else:
            assert module == "pytest", f"python -m {module}: not a module this walk knows"
        return
    script, rest = argv[1], argv[2:]
    assert (ROOT / script).is_file(), f"{script} does not exist"
    flags = [w.split("=")[0] for w in rest if w.startswith("--")]
    if flags and script.startswith("scripts/"):
        missing = [f for f in flags if f not in script_help(script)]
        assert not missing, f"{script} has no option {missing}"


def check_dvc(argv: list[str]) -> None:
    words = argv[1:]
    if words[:1] == ["repro"] or words[:2] == ["exp", "run"]:
        rest = words[1:] if words[0] == "repro" else words[2:]
        settings = [rest[i + 1] for i, w in enumerate(rest) if w == "-S"]
        targets = [w for i, w in enumerate(rest) if not w.startswith("-") and (i == 0 or rest[i - 1] != "-S")]
        for target in targets:
            stages = read_yaml("dvc.yaml")["stages"]
            assert (ROOT / target).is_file() or target.split("@")[0] in stages, f"dvc: no pipeline or stage {target}"
        for setting in settings:
            key = setting.split("=")[0]
            assert params_key_exists(key), f"dvc -S {setting}: params.yaml has no {key}"
        return
    assert any(tuple(words[: len(own)]) == own for own in DVC_OWN), f"dvc {' '.join(words)}: not a walked DVC command"


def check(argv: list[str]) -> None:
    tool = argv[0]
    for word in argv[1:]:
        check_path(word)
    if tool == "robocmd":
        from robocmd import cli

        cli.build_parser().parse_args(argv[1:])
    elif tool in ("python", ".venv/bin/python"):
        check_python(argv)
    elif tool == "dvc":
        check_dvc(argv)
    elif tool in ("bash", "source"):
        assert (ROOT / argv[1]).is_file() or argv[1] == ".venv/bin/activate", f"{tool} {argv[1]}: no such file"
        if argv[1] == ".venv/bin/activate":  # made by the set-up command the README gives first
            assert ".venv" in (ROOT / "scripts/setup.sh").read_text()
    elif tool == "accelerate":
        assert argv[1] == "launch" and (ROOT / argv[2]).is_file()
    else:
        assert tool in PLAIN_TOOLS, f"{tool}: a command this walk does not know; add a rule for it"


def test_the_walk_finds_the_readme_commands():
    found = readme_commands()
    assert "bash scripts/setup.sh          # .venv with CPU torch + robocmd, then `dvc repro`: every stage, embedded model" in found
    assert any(line.startswith("robocmd parse --input one.txt") for line in found)  # an indented $ line
    assert any("scripts/bench_constrained.py" in line for line in found)                # a table's command
    assert commands("X=1 python a.py --n 3 && echo hi  # note") == [["python", "a.py", "--n", "3"], ["echo", "hi"]]


def test_the_walk_catches_a_wrong_command():
    for wrong in ("robocmd parse --no-such-flag x", "dvc exp run -S train.no_such_key=1", "python scripts/nothing.py",
                  "robocmd score data/predictions/no_method/test.jsonl"):
        with pytest.raises((AssertionError, SystemExit)):
            for argv in commands(wrong):
                check(argv)


@pytest.mark.parametrize("line", readme_commands())
def test_readme_command(line):
    for argv in commands(line):
        check(argv)
