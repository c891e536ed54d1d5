"""The ceiling of combining methods: per command, the best of their scores (an oracle selector).

    python scripts/analysis/oracle.py grammar_nlu constrained     # reads data/scores/<method>/test.jsonl
    python scripts/analysis/oracle.py grammar_nlu constrained --set dev
No real selector can beat this figure, so it bounds what any ensemble of these methods can reach.
"""

from __future__ import annotations

import argparse
import statistics

from robocmd.corpus.jsonl import read_jsonl


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("methods", nargs="+")
    ap.add_argument("--scores", default="data/scores", help="folder of the evaluate stage's per-command scores")
    ap.add_argument("--set", default="test", help="which evaluation set (test or typed)")
    args = ap.parse_args()
    scores = {m: {r["id"]: r for r in read_jsonl(f"{args.scores}/{m}/{args.set}.jsonl", required=("id", "exact", "similarity"))}
              for m in args.methods}
    ids = sorted(set.intersection(*(set(s) for s in scores.values())))
    if not ids:
        raise SystemExit(f"no command is scored for all of {args.methods}")
    for m, s in scores.items():
        print(f"{m:>14}: EM {statistics.mean(s[i]['exact'] for i in ids):.3f}  "
              f"similarity {statistics.mean(s[i]['similarity'] for i in ids):.3f}")
    best = [max((s[i] for s in scores.values()), key=lambda r: (r["similarity"], r["exact"])) for i in ids]
    print(f"{'oracle':>14}: EM {statistics.mean(r['exact'] for r in best):.3f}  "
          f"similarity {statistics.mean(r['similarity'] for r in best):.3f}  ({len(ids)} commands)")


if __name__ == "__main__":
    main()
