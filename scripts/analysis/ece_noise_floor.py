"""The ECE a perfectly calibrated method would score on the test split: the noise floor of the ECE target.

    python scripts/analysis/ece_noise_floor.py constrained hybrid guided

For each method, its test confidences (after `dvc repro`) are taken as the true probabilities of being
right: 2,000 seeded draws of the 66 outcomes, each scored with the same 10-bin ECE as the metrics. A figure
near the target means that even a perfect calibration would miss the target about as often as it meets it.
"""

from __future__ import annotations

import argparse
import random
import statistics

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.stats import expected_calibration_error


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("methods", nargs="+")
    ap.add_argument("--draws", type=int, default=2000)
    ap.add_argument("--bins", type=int, default=10)
    ap.add_argument("--target", type=float, default=0.10)
    args = ap.parse_args()
    for method in args.methods:
        confidences = [r["confidence"] for r in read_jsonl(f"data/predictions/{method}/test.jsonl", required=("confidence",))]
        rng = random.Random(0)
        eces = sorted(expected_calibration_error(confidences, [rng.random() < c for c in confidences], args.bins)
                      for _ in range(args.draws))
        print(f"{method:12} {len(confidences)} commands: perfectly calibrated ECE mean {statistics.mean(eces):.3f}, "
              f"median {eces[len(eces) // 2]:.3f}, 95th percentile {eces[int(0.95 * len(eces))]:.3f}, "
              f"P(ECE <= {args.target}) {sum(e <= args.target for e in eces) / len(eces):.2f}")


if __name__ == "__main__":
    main()
