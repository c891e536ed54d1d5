"""The frame's DVC stages run for real (`dvc repro`) in a temporary copy of the project."""

import json
import shutil
import subprocess
import sys

import pytest
import yaml
from conftest import ROOT, venv_env, write_corpus

from robocmd.cli import main as cli


def _copy_project(dst):
    for name in ("dvc.yaml", "params.yaml", "pyproject.toml"):
        shutil.copy(ROOT / name, dst / name)
    for name in ("stages", "robocmd", "grammars", "data/noncommands"):
        shutil.copytree(ROOT / name, dst / name, ignore=shutil.ignore_patterns("__pycache__"), symlinks=True)


def _run(args, cwd):
    env = venv_env()
    env.pop("HURIC_DIR", None)  # these tests read the fixture corpus named in params
    result = subprocess.run(args, cwd=cwd, capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


@pytest.fixture
def project(tmp_path):
    project = tmp_path / "project"
    project.mkdir()
    _copy_project(project)
    corpus = write_corpus(tmp_path / "huric")
    params = yaml.safe_load((project / "params.yaml").read_text())
    params["convert"]["huric_dir"] = str(corpus)
    params["split"].update(test_size=0.4, dev_size=0.34)  # 5 commands -> 2 test, 1 dev, 2 train
    (project / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))
    stages = yaml.safe_load((project / "dvc.yaml").read_text())["stages"]
    frame = {k: stages[k] for k in ("convert", "split")}
    (project / "dvc.yaml").write_text(yaml.safe_dump({"stages": frame}, sort_keys=False))
    _run(["git", "init", "-q"], project)
    _run([sys.executable, "-m", "dvc", "init", "-q"], project)
    return project


def test_dvc_repro_frame_stages(project):
    out = _run([sys.executable, "-m", "dvc", "repro"], project)
    assert "convert: 5 commands" in out and "split: 2 train / 1 dev / 2 test" in out
    test = [json.loads(line) for line in (project / "data/split/test.jsonl").read_text().splitlines()]
    first = (project / "data/split/test.jsonl").read_bytes()
    assert len(test) == 2 and json.loads((project / "metrics/details/corpus.json").read_text())["commands"] == 5
    assert "up to date" in _run([sys.executable, "-m", "dvc", "repro"], project)
    # forced rerun gives byte-identical files
    _run([sys.executable, "-m", "dvc", "repro", "-f", "split"], project)
    assert (project / "data/split/test.jsonl").read_bytes() == first

    # the gold references scored as predictions: exact 1.0; empty outputs: 0.0 and failed 1.0
    gold = project / "gold.jsonl"
    gold.write_text("".join(json.dumps({"id": r["id"], "sentence": r["sentence"], "output": "", "command": r["command"],
                                        "attempts": []}) + "\n" for r in test))
    none = project / "none.jsonl"
    none.write_text("".join(json.dumps({"id": r["id"], "sentence": r["sentence"], "output": "", "command": None,
                                        "attempts": []}) + "\n" for r in test))
    ref = str(project / "data/split/test.jsonl")
    scores = _run([sys.executable, "-m", "robocmd.cli", "score", str(gold), "--reference", ref], project)
    assert json.loads(scores)["exact_match"] == 1.0
    scores = json.loads(_run([sys.executable, "-m", "robocmd.cli", "score", str(none), "--reference", ref], project))
    assert (scores["exact_match"], scores["failed_rate"]) == (0.0, 1.0)


def test_score_cli_reports_broken_file(tmp_path, capsys):
    ref = tmp_path / "ref.jsonl"
    ref.write_text('{"id": "1", "command": {"frames": []}}\n')
    broken = tmp_path / "p.jsonl"
    broken.write_text("{oops\n")
    assert cli(["score", str(broken), "--reference", str(ref)]) == 1
    assert "p.jsonl, line 1: not valid JSON" in capsys.readouterr().err


def test_outputs_shared_through_a_local_remote(project, tmp_path):
    """What a team does with adapters and data: dvc push to a remote, dvc pull in another checkout."""
    dvc = [sys.executable, "-m", "dvc"]
    _run([*dvc, "repro"], project)
    _run([*dvc, "remote", "add", "-d", "team", str(tmp_path / "remote")], project)
    _run([*dvc, "push"], project)
    before = (project / "data/split/train.jsonl").read_bytes()
    shutil.rmtree(project / "data/split")  # the DVC outputs; data/noncommands is git's
    (project / "data/huric.jsonl").unlink()
    _run([*dvc, "pull"], project)
    assert (project / "data/split/train.jsonl").read_bytes() == before
    assert "up to date" in _run([*dvc, "status"], project)
