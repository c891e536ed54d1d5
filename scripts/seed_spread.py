"""The spread of one training (seeds), and whether a `dvc metrics diff` beats it.

    # the sweep, as a team would queue it: one experiment per seed, run one after the other
    .venv/bin/dvc exp run --queue -S train.seed=43 -n fp32-seed43     # and so on, one per seed
    .venv/bin/dvc queue start -j 1            # ~40 min a seed on a 2-core CPU; `dvc queue status` to follow
    .venv/bin/python scripts/seed_spread.py collect fp32-seed42 fp32-seed43 fp32-seed44   # -> metrics/seed_spread.json

    # is a change (workspace against HEAD, or two revisions) more than a reseed does?
    .venv/bin/python scripts/seed_spread.py diff                # like `dvc metrics diff`, judged
    .venv/bin/python scripts/seed_spread.py diff main my-exp    # any two git revisions or experiment names

`collect` reads each experiment's metrics/details/<method>.json from its git commit (an experiment name or any
revision) and its train.seed and train.precision from its params.yaml; all runs must share the precision.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robocmd.evaluation.spread import TRAINED_METHODS, judge_diff, seed_spread  # noqa: E402

OUT = ROOT / "metrics/seed_spread.json"


def git(*args: str) -> str:
    done = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"git {' '.join(args)}: {done.stderr.strip()}")
    return done.stdout


def resolve(name: str) -> str:
    """An experiment name (refs/exps/.../<name>) or any git revision -> a commit."""
    for line in git("for-each-ref", "--format=%(objectname) %(refname)", "refs/exps").splitlines():
        sha, ref = line.split(" ", 1)
        if ref.rsplit("/", 1)[-1] == name:
            return sha
    return git("rev-parse", "--verify", f"{name}^{{commit}}").strip()


def run_figures(rev: str) -> tuple[int, str, dict]:
    """(train.seed, train.precision, {method: details}) of one revision."""
    params = yaml.safe_load(git("show", f"{rev}:params.yaml"))["train"]
    details = {m: json.loads(git("show", f"{rev}:metrics/details/{m}.json")) for m in TRAINED_METHODS}
    return int(params["seed"]), params["precision"], details


def collect(names: list[str], out: Path) -> dict:
    runs, precisions = {}, set()
    for name in names:
        seed, precision, details = run_figures(resolve(name))
        if seed in runs:
            raise SystemExit(f"{name}: seed {seed} is already given by another run; give each seed once")
        runs[seed] = details
        precisions.add(precision)
    if len(precisions) != 1:
        raise SystemExit(f"the runs mix precisions {sorted(precisions)}: a seed spread compares one precision")
    spread = seed_spread(runs, precisions.pop())
    out.write_text(json.dumps(spread, indent=2) + "\n")
    return spread


def diff(revs: list[str], spread_file: Path) -> list[dict]:
    if not spread_file.is_file():
        raise SystemExit(f"{spread_file} is missing: run `scripts/seed_spread.py collect` on a seed sweep first")
    done = subprocess.run([sys.executable, "-m", "dvc", "metrics", "diff", "--json", *revs], cwd=ROOT,
                          capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"dvc metrics diff: {done.stderr.strip()}")
    return judge_diff(json.loads(done.stdout or "{}"), json.loads(spread_file.read_text()))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("collect", help="the seeds' spread -> metrics/seed_spread.json")
    c.add_argument("runs", nargs="+", help="experiment names or git revisions, one per seed")
    c.add_argument("--out", type=Path, default=OUT)
    d = sub.add_parser("diff", help="dvc metrics diff, each trained method's change judged against the spread")
    d.add_argument("revs", nargs="*", help="as `dvc metrics diff`: none (HEAD vs workspace), one or two")
    d.add_argument("--spread", type=Path, default=OUT)
    args = parser.parse_args(argv)
    if args.command == "collect":
        spread = collect(args.runs, args.out)
        print(f"seeds {spread['seeds']} ({spread['precision']}) -> {args.out}")
        for method, figures in spread["methods"].items():
            print(f"  {method:12} " + "  ".join(f"{k} {v['mean']:.3f} [{v['min']:.3f}, {v['max']:.3f}]"
                                                for k, v in figures.items()))
        return 0
    rows = diff(args.revs, args.spread)
    if not rows:
        print("no trained method's exact match, failed rate or em_map changed")
    for row in rows:
        print(f"{row['file']:24} {row['method']:12} {row['old']} -> {row['new']} ({row['diff']:+.4f}; "
              f"seed range {row['range']:.4f}): {row['verdict']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
