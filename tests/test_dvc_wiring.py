"""dvc.yaml tells the truth: every project file a stage's command imports or reads is one of its deps.

A stage whose deps miss a module it runs is not rerun when that module changes, and DVC's cache then
holds results of code that no longer exists. The imports are derived from the code (ast), transitively,
lazy imports inside functions included; a grammar or action-list file named in a module counts as read.
"""

from __future__ import annotations

import ast
import re
import shlex
from pathlib import Path

import pytest
import yaml
from conftest import ROOT

DATA_FILE = re.compile(r"^([\w-]+\.(?:lark|yaml))$")


def _package_exports() -> dict[str, str]:
    """robocmd/__init__.py's EXPORTS table: `from robocmd import CommandParser` loads robocmd.parser (PEP 562)."""
    for node in ast.parse((ROOT / "robocmd" / "__init__.py").read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "EXPORTS" for t in node.targets):
            return ast.literal_eval(node.value)
    return {}


EXPORTS = _package_exports()


def _module_path(name: str) -> Path | None:
    head = name.split(".")[0]
    if name.startswith("robocmd.") and name.count(".") == 1 and name.split(".")[1] in EXPORTS:
        name = EXPORTS[name.split(".")[1]]
    if head == "robocmd":
        parts = name.split(".")
        for candidate in (ROOT.joinpath(*parts).with_suffix(".py"), ROOT.joinpath(*parts, "__init__.py")):
            if candidate.is_file():
                return candidate
        return None
    candidate = ROOT / "stages" / f"{name}.py"  # stages import their siblings (_params, _cv) by bare name
    return candidate if candidate.is_file() else None


def _is_main_block(node) -> bool:
    return (isinstance(node, ast.If) and isinstance(node.test, ast.Compare) and isinstance(node.test.left, ast.Name)
            and node.test.left.id == "__name__")


def project_files(script: Path) -> set[Path]:
    """The script, the project modules it imports transitively, and the grammar files they name.

    An imported module's `if __name__ == "__main__":` block does not run on import, so it is skipped.
    """
    seen: set[Path] = set()
    todo = [script]
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        if path != script:
            tree.body = [node for node in tree.body if not _is_main_block(node)]
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Constant) and isinstance(node.value, str) and DATA_FILE.match(node.value):
                if (ROOT / "grammars" / node.value).is_file():
                    seen.add(ROOT / "grammars" / node.value)
            for name in names:
                found = _module_path(name)
                if found and found not in seen:
                    todo.append(found)
                parts = name.split(".")
                for k in range(1, len(parts)) if parts[0] == "robocmd" else ():
                    if (init := ROOT.joinpath(*parts[:k], "__init__.py")).is_file():
                        todo.append(init)  # importing robocmd.x.y runs robocmd/__init__.py and robocmd/x/__init__.py first
    return seen


def stages() -> list[tuple[str, str, list[str]]]:
    """(name, cmd, deps relative to the repo root) of every stage of dvc.yaml and cv/dvc.yaml, foreach expanded."""
    from dvc.repo import Repo

    repo = Repo(str(ROOT))
    out = []
    for stage in repo.index.stages:
        cmd = stage.cmd if isinstance(stage.cmd, str) else " ".join(stage.cmd)
        deps = [str(Path(d.fs_path).resolve().relative_to(ROOT)) for d in stage.deps]
        out.append((stage.addressing, cmd, deps))
    return out


def covered(path: Path, deps: list[str]) -> bool:
    rel = str(path.relative_to(ROOT))
    return any(rel == d or rel.startswith(d.rstrip("/") + "/") for d in deps)


STAGES = stages()


@pytest.mark.parametrize("name,cmd,deps", STAGES, ids=[s[0] for s in STAGES])
def test_stage_deps_cover_what_its_command_runs(name, cmd, deps):
    words = shlex.split(cmd)
    assert words[0] == "python" and words[1].startswith("stages/"), f"{name}: expected `python stages/X.py ...`"
    missing = sorted(str(p.relative_to(ROOT)) for p in project_files(ROOT / words[1]) if not covered(p, deps))
    assert not missing, f"{name}: dvc.yaml deps lack {missing}"


def test_every_method_has_infer_and_evaluate_stages_from_one_list():
    methods = next(v["methods"] for v in yaml.safe_load((ROOT / "dvc.yaml").read_text())["vars"] if "methods" in v)
    names = {s[0] for s in STAGES}
    from robocmd.parser import METHODS

    assert set(methods) <= set(METHODS)
    for m in methods:
        assert {f"infer@{m}", f"evaluate@{m}"} <= names, m


def test_the_import_walk_finds_lazy_imports_and_grammar_files(tmp_path):
    """A known answer: the parser module imports robocmd.language.command (which names actions.yaml) at the top, and
    each method inside its loader (a lazy import), which the walk follows too."""
    found = {str(p.relative_to(ROOT)) for p in project_files(ROOT / "robocmd" / "parser.py")}
    assert {"robocmd/parser.py", "robocmd/language/command.py", "grammars/actions.yaml", "robocmd/nlu/grammar_nlu.py",
            "robocmd/guided.py", "robocmd/llm/methods.py", "robocmd/llm/constrained.py"} <= found
    nlu = ROOT / "robocmd" / "nlu" / "grammar_nlu.py"
    assert not covered(nlu, ["robocmd/parser.py", "robocmd/language/command.py"])
    assert covered(nlu, ["robocmd"]) and covered(nlu, ["robocmd/nlu"])
