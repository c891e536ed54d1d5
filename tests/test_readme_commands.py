"""Every command that README.md and the docs/ pages show is walked: parsed as its tool parses it, and checked
against what it names.

The walk reads the ```bash blocks, the ``$ `` lines of indented examples and the commands of the tables. For each:
- it runs from a new shell as written: ``.venv/bin/python``, ``.venv/bin/dvc``, ``.venv/bin/robocmd``; a bare
  ``python``, ``dvc`` or ``robocmd`` (which needs ``source .venv/bin/activate``) fails;
- ``robocmd ...`` and ``python -m robocmd.config ...`` go through the tool's own argparse parser;
- ``python scripts/X.py --flag`` needs the script, and every flag in its ``--help``;
- ``dvc repro X`` / ``dvc exp run X -S key=value`` need the pipeline file or stage, and each key in params.yaml;
- a path under data/, models/, metrics/ or plots/ must be an output of a stage (dvc.yaml, cv/dvc.yaml) or tracked.
Beside the walk: every script is named in the README or a docs page, every relative link of a page resolves, and the
README stays a quick start (its length, its first screen, the test command CI runs).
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

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
README = (ROOT / "README.md").read_text(encoding="utf-8")
# pages linked before they are written (by others); a link to one of them resolves once the page exists
PENDING_PAGES = {"docs/reproducibility.md", "docs/clarification.md"}
VENV_BIN = ".venv/bin/"
VENV_TOOLS = {"python", "dvc", "robocmd", "accelerate"}   # what the environment provides: always through .venv/bin/
TABLE_COMMAND = re.compile(
    r"\| `((?:[A-Z_]+=\S+ )*(?:taskset -c \d+ )?(?:\.venv/bin/)?(?:python|dvc|robocmd|bash) [^`]+)` \|")
OUTPUT_ROOTS = ("data/", "models/", "metrics/", "plots/")
# tools whose lines name no project file or option to check (their own documentation covers them)
PLAIN_TOOLS = {"git", "pip", "echo", "cp", "export"}
DVC_OWN = {("exp", "show"), ("metrics", "diff"), ("metrics", "show"), ("plots", "show"), ("remote", "add"),
           ("push",), ("pull",), ("status",), ("queue", "start"), ("queue", "status")}
DVC_VALUED = {"-S", "--set-param", "-n", "--name", "-j", "--jobs"}   # options of repro / exp run that take a value


def readme_commands(text: str = README) -> list[str]:
    """The command lines of one page."""
    lines = [line for block in re.findall(r"```(?:bash|sh)\n(.*?)```", text, re.S) for line in block.splitlines()]
    lines += [m.group(1) for m in re.finditer(r"^\s{2,}\$ (.*)$", text, re.M)]
    lines += TABLE_COMMAND.findall(text)
    return [line.strip() for line in lines if line.strip() and not line.strip().startswith("#")]


def page_commands() -> list[tuple[str, str]]:
    """(page, line) for every command line of README.md and docs/*.md."""
    return [(str(page.relative_to(ROOT)), line) for page in PAGES for line in readme_commands(page.read_text("utf-8"))]


def commands(line: str) -> list[list[str]]:
    """The argv of each command of a line (joined by && or ;), comments, leading VAR=value and taskset dropped."""
    words = shlex.split(line, comments=True)
    out, current = [], []
    for word in words + ["&&"]:
        if word in ("&&", ";"):
            while current and re.fullmatch(r"[A-Z_]+=\S*", current[0]):
                current.pop(0)
            if current[:2] == ["taskset", "-c"]:
                current = current[3:]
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
def script_help(script: str, *subcommand: str) -> str:
    done = subprocess.run([sys.executable, script, *subcommand, "--help"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300,
                          env={"PATH": "/usr/bin:/bin"})  # scripts import the installed (editable) package
    assert done.returncode == 0, f"{script} --help failed: {done.stderr[-500:]}"
    return done.stdout


def check_python(argv: list[str]) -> None:
    if argv[1] == "-m":
        module, rest = argv[2], argv[3:]
        if module == "robocmd.config":
            from robocmd import config

            config.build_parser().parse_args(rest)
        elif module == "robocmd.evaluation.gpsr":
            from robocmd.evaluation import gpsr

            gpsr.build_parser().parse_args(rest)
        else:
            assert module == "pytest", f"python -m {module}: not a module this walk knows"
        return
    script, rest = argv[1], argv[2:]
    assert (ROOT / script).is_file(), f"{script} does not exist"
    flags = [w.split("=")[0] for w in rest if w.startswith("--")]
    if flags and script.startswith("scripts/"):
        # a script of subcommands (scripts/bench.py nlu --repeat 3): the flags are the subcommand's
        subcommand = rest[:1] if rest and not rest[0].startswith("-") and "=" not in rest[0] else []
        missing = [f for f in flags if f not in script_help(script, *subcommand)]
        assert not missing, f"{script} has no option {missing}"


def check_dvc(argv: list[str]) -> None:
    words = argv[1:]
    if words[:1] == ["repro"] or words[:2] == ["exp", "run"]:
        rest = words[1:] if words[0] == "repro" else words[2:]
        settings = [rest[i + 1] for i, w in enumerate(rest) if w == "-S"]
        targets = [w for i, w in enumerate(rest) if not w.startswith("-") and (i == 0 or rest[i - 1] not in DVC_VALUED)]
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
    assert tool not in VENV_TOOLS, f"{tool}: write {VENV_BIN}{tool}, so that it runs in a new shell, no activation"
    assert tool != "source", f"source {argv[1:]}: no activation step; the environment's programs are {VENV_BIN}*"
    tool = tool.removeprefix(VENV_BIN)
    for word in argv[1:]:
        check_path(word)
    if tool == "robocmd":
        from robocmd import cli

        cli.build_parser().parse_args(argv[1:])
    elif tool == "python":
        check_python(argv)
    elif tool == "dvc":
        check_dvc(argv)
    elif tool == "bash":
        assert (ROOT / argv[1]).is_file(), f"{tool} {argv[1]}: no such file"
    elif tool == "accelerate":
        script = next(w for w in argv[2:] if w.endswith(".py"))   # after the launcher's own options
        assert argv[1] == "launch" and (ROOT / script).is_file(), f"accelerate: no script {script}"
    else:
        assert tool in PLAIN_TOOLS, f"{tool}: a command this walk does not know; add a rule for it"


def test_the_walk_finds_the_commands_of_every_page():
    found = dict.fromkeys(page for page, _ in page_commands())
    assert "README.md" in found and "docs/speed.md" in found and "docs/training.md" in found
    readme = readme_commands()
    assert any(line.startswith("bash scripts/setup.sh ") for line in readme)
    lines = [line for _, line in page_commands()]
    assert any(line.startswith(".venv/bin/robocmd parse --input one.txt") for line in lines)   # an indented $ line
    assert any(line.startswith("taskset -c 0 .venv/bin/python scripts/bench.py nlu") for line in lines)   # a table's
    assert commands("X=1 python a.py --n 3 && echo hi  # note") == [["python", "a.py", "--n", "3"], ["echo", "hi"]]
    assert commands("taskset -c 0 .venv/bin/python a.py") == [[".venv/bin/python", "a.py"]]


def test_the_walk_catches_a_wrong_command():
    for wrong in (".venv/bin/robocmd parse --no-such-flag x", ".venv/bin/dvc exp run -S train.no_such_key=1",
                  ".venv/bin/python scripts/nothing.py",
                  ".venv/bin/robocmd score data/predictions/no_method/test.jsonl",
                  "python scripts/docs_tables.py", "dvc repro", "robocmd parse x", "source .venv/bin/activate"):
        with pytest.raises((AssertionError, SystemExit)):
            for argv in commands(wrong):
                check(argv)


@pytest.mark.parametrize(("page", "line"), page_commands(), ids=[f"{p}: {line[:60]}" for p, line in page_commands()])
def test_page_command(page, line):
    for argv in commands(line):
        check(argv)


def test_every_script_is_named_in_the_readme_or_a_docs_page():
    """What a user runs (scripts/) and the analyses behind a decision (scripts/analysis/) alike."""
    text = "\n".join(page.read_text(encoding="utf-8") for page in PAGES)
    scripts = [p for p in sorted((ROOT / "scripts").rglob("*")) if p.is_file() and p.suffix in (".py", ".sh")]
    missing = [str(p.relative_to(ROOT)) for p in scripts if str(p.relative_to(ROOT)) not in text]
    assert not missing, f"no page names {missing}: add each to the page of its topic and to docs/layout.md"


def test_every_link_of_a_page_resolves():
    broken = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            if re.match(r"\w+://", target):
                continue
            path = (page.parent / target).resolve()
            name = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)
            if not path.exists() and name not in PENDING_PAGES:
                broken.append(f"{page.relative_to(ROOT)} -> {target}")
    assert not broken, f"links to nothing: {broken}"


def test_the_readme_is_a_quick_start():
    """At most 220 lines; the first screen holds the set-up command, the test command and where the results are; the
    test command is the one CI runs."""
    lines = README.splitlines()
    assert len(lines) <= 220, f"README.md has {len(lines)} lines: move the depth to a docs/ page"
    first_screen = "\n".join(lines[:40])
    assert "bash scripts/setup.sh" in first_screen and ".venv/bin/python -m pytest -q" in first_screen
    assert "Where the results are" in first_screen
    ci = (ROOT / ".ci/run").read_text(encoding="utf-8")
    assert re.search(r"^(?:\S*/)?python -m pytest -q$", ci, re.MULTILINE), ".ci/run runs another test command"
