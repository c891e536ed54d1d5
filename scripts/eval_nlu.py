"""Accuracy of the grammar NLU on a split (EM, JSON similarity, failed) and a dump of the misses.

    python scripts/eval_nlu.py --input data/split/train.jsonl --out /tmp/nlu/train.jsonl
    python scripts/eval_nlu.py --map          # dev, each command parsed with its record's semantic map
The lexicon is data/lexicon.json (counted on the training split); score the test split for
reporting only, tune on the training split.
"""

from __future__ import annotations

import argparse
import json
import time

from robocmd.config import apply_overrides
from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import aggregate, score_predictions
from robocmd.nlu.grammar_nlu import load_grammar_nlu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lexicon", default="data/lexicon.json")
    ap.add_argument("--input", default="data/split/dev.jsonl", help="dev for tuning; the test split only reports")
    ap.add_argument("--out", default=None, help="write per-command predictions and scores (JSONL)")
    ap.add_argument("--map", action="store_true", help="parse each command with its record's map (robocmd.grounding.map_fit)")
    ap.add_argument("--param", action="append", default=[], help="NAME=VALUE (an NLU param, YAML value: robocmd.config)")
    args = ap.parse_args()
    params = apply_overrides({}, args.param, strict=False, source="--param")
    nlu = load_grammar_nlu(args.lexicon, **params)
    records = read_jsonl(args.input, required=("id", "sentence", "command"))
    t0 = time.perf_counter()
    results = nlu.predict_many([r["sentence"] for r in records], maps=[r.get("map") for r in records] if args.map else None)
    elapsed = time.perf_counter() - t0
    preds = [{"id": r["id"], **res} for r, res in zip(records, results)]
    rows = score_predictions(preds, records)
    agg = aggregate(rows)
    print(f"{args.input}{' with maps' if args.map else ''}: n={agg['n']} EM={agg['exact_match']:.3f} sim={agg['json_similarity']:.3f} "
          f"failed={agg['failed_rate']:.3f} empty={sum(1 for r in results if not r['command']['frames'])} "
          f"({len(records) / elapsed:.1f} commands/s)")
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            for r, res, s in zip(records, results, rows):
                f.write(json.dumps({"id": r["id"], "sentence": r["sentence"], "gold": r["command"],
                                    "pred": res["command"], "error": res["attempts"][0]["error"],
                                    "exact": s["exact"], "similarity": s["similarity"]}) + "\n")


if __name__ == "__main__":
    main()
