"""Benchmark robocmd.text.normalize: microseconds per call on the HuRIC sentences, and on their typed variant.

    HURIC_DIR=../shared/huric/en python scripts/bench_normalize.py
"""

from __future__ import annotations

import os
import sys
import time
import warnings

from robocmd.corpus.huric import read_corpus
from robocmd.text.normalize import as_typed, normalize


def main() -> int:
    warnings.simplefilter("ignore")  # the corpus's known semanticHead warnings are not news here
    folder = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("HURIC_DIR", "../shared/huric/en")
    sentences = [r["sentence"] for r in read_corpus(folder)]
    typed = [as_typed(s) for s in sentences]
    for name, inputs in (("HuRIC sentences", sentences), ("as_typed(HuRIC)", typed)):
        rounds = 20
        began = time.perf_counter()
        for _ in range(rounds):
            for s in inputs:
                normalize(s)
        per_call = (time.perf_counter() - began) / (rounds * len(inputs)) * 1e6
        print(f"normalize on {len(inputs)} {name}: {per_call:.1f} us per call")
    return 0


if __name__ == "__main__":
    sys.exit(main())
