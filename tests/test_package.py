"""robocmd as a robot integrator gets it: a plain (non-editable) wheel, installed elsewhere.

The wheel is built from a copy of the project files (so a stale ``build/`` of the checkout
cannot leak into it), installed with ``--no-deps`` into a fresh venv that borrows the running
environment's site-packages for the dependencies, and used from a directory outside the
checkout. If the action list or the grammars were read from the source tree, or the lexicon
defaulted into it, these calls would fail there.
"""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import pytest
from test_nlu import rec

from robocmd.nlu.lexicon import build_lexicon, save_lexicon

ROOT = Path(__file__).resolve().parent.parent

TRAIN = [
    rec("go to the hall", ("Motion", "go", [("Goal", "to the hall")])),
    rec("go into the garage", ("Motion", "go", [("Goal", "into the garage")])),
    rec("grab the mug", ("Taking", "grab", [("Theme", "the mug")])),
]


def _run(args: list, cwd: Path) -> subprocess.CompletedProcess:
    # without PYTHONPATH: the tests run with PYTHONPATH=checkout, which would import robocmd from there
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run([str(a) for a in args], check=False, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The python of a venv with the robocmd wheel installed (not editable); returns its bin/."""
    tmp = tmp_path_factory.mktemp("package")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    for name in ("robocmd", "grammars"):  # symlinks=True: robocmd/grammars stays the link it is in git
        shutil.copytree(ROOT / name, src / name, symlinks=True, ignore=shutil.ignore_patterns("__pycache__"))
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", tmp / "dist",
                  src], cwd=tmp)
    assert built.returncode == 0, built.stdout + built.stderr
    wheel = next((tmp / "dist").glob("robocmd-*.whl"))
    env = tmp / "venv"
    venv.create(env, system_site_packages=True, with_pip=False)
    # The dependencies come from the running environment: a venv made from a venv sees only the
    # base interpreter's packages, so name this one's site-packages in a .pth (plain path lines:
    # .pth files there, like an editable robocmd's finder, are not run).
    py = env / "bin" / "python"
    purelib = _run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=tmp).stdout.strip()
    (Path(purelib) / "_running_env.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    installed = _run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "-q", wheel], cwd=tmp)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    return env / "bin"


@pytest.fixture(scope="module")
def outside(tmp_path_factory) -> Path:
    """A working directory outside the checkout, with a lexicon counted from TRAIN."""
    work = tmp_path_factory.mktemp("robot")
    save_lexicon(build_lexicon(TRAIN), work / "lexicon.json")
    return work


def test_installed_package_reads_its_own_data(installed, outside):
    """robocmd comes from the venv, not the checkout, and its action list and grammars load from there."""
    code = textwrap.dedent(f"""
        import json, pathlib, robocmd
        from robocmd.language.command import load_action_list, validate
        from robocmd.nlu.grammar_nlu import load_grammar_nlu
        here = pathlib.Path(robocmd.__file__).resolve()
        assert not here.is_relative_to({str(ROOT)!r}), here
        actions = load_action_list()
        validate('{{"frames":[]}}')
        nlu = load_grammar_nlu("lexicon.json")
        print(json.dumps({{"file": str(here), "motion": actions.element_rules["Motion"],
                          "command": nlu.predict("grab the cup")["command"]}}))
    """)
    result = _run([installed / "python", "-c", code], cwd=outside)
    assert result.returncode == 0, result.stderr
    got = json.loads(result.stdout)
    assert got["file"].startswith(str(installed.parent))
    assert got["motion"] == ["Theme", "Source", "Goal", "Path", "Direction", "Area", "Distance", "Manner"]  # actions.yaml
    assert got["command"] == {"frames": [{"frame": "Taking", "elements": {"Theme": "the cup"}}]}


def test_installed_cli_parses(installed, outside):
    """Training saw Motion's Goal opened by "to", so "go to the kitchen" is Motion with that Goal."""
    result = _run([installed / "robocmd", "parse", "--method", "grammar_nlu", "--lexicon", "lexicon.json",
                   "go to the kitchen"], cwd=outside)
    assert result.returncode == 0, result.stderr
    assert result.stdout == '{"frames":[{"frame":"Motion","elements":{"Goal":"to the kitchen"}}]}\n'


def test_installed_cli_without_lexicon_says_the_fix(installed, outside):
    """No data/lexicon.json in the current directory: the error names that path and both fixes; the default
    method (guided) without an adapter names what to pass."""
    result = _run([installed / "robocmd", "parse", "--method", "grammar_nlu", "go to the kitchen"], cwd=outside)
    assert result.returncode == 1
    assert f"data/lexicon.json (in {outside})" in result.stderr
    assert "dvc repro lexicon" in result.stderr and "--lexicon PATH" in result.stderr
    result = _run([installed / "robocmd", "parse", "go to the kitchen"], cwd=outside)
    assert result.returncode == 1 and "guided needs the constrained decoder's LoRA adapter" in result.stderr
