"""Choose each method's confidence_power and min_confidence on the dev parts (robocmd/evaluation/thresholds.py), after `dvc repro`.

    python scripts/tune_confidence.py                 # every method with dev predictions
    python scripts/tune_confidence.py hybrid --all    # one method, every candidate threshold

Reads data/predictions/<method>/{dev,dev_noncommands}.jsonl and data/split/dev.jsonl only: the test split is
never opened. Prints the calibration exponent and the threshold to copy into params.yaml
(infer.<method>.confidence_power and infer.<method>.min_confidence), with the dev figures at them.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.thresholds import calibrate, choose_threshold


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("methods", nargs="*")
    ap.add_argument("--all", action="store_true", help="print every candidate threshold")
    args = ap.parse_args()
    references = {r["id"]: r["command"] for r in read_jsonl(ROOT / "data/split/dev.jsonl", required=("id", "command"))}
    methods = args.methods or sorted(p.name for p in (ROOT / "data/predictions").iterdir() if (p / "dev.jsonl").is_file())
    print(f"{'method':12} {'confidence_power':>16} {'min_confidence':>14} {'dev EM':>7} {'false abstain':>13} "
          f"{'false action':>12}")
    for method in methods:
        folder = ROOT / f"data/predictions/{method}"
        dev, noncommands = read_jsonl(folder / "dev.jsonl"), read_jsonl(folder / "dev_noncommands.jsonl")
        best = calibrate(dev, references, noncommands)
        rows = choose_threshold(dev, references, noncommands)[1] if args.all else [best]
        for row in rows:
            print(f"{method:12} {best['confidence_power']:16.2f} {math.floor(row['min_confidence'] * 1e4) / 1e4:14.4f} {row['exact_match']:7.3f} "
                  f"{row['false_abstain_rate']:13.3f} {row['false_action_rate']:12.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
