"""k-fold cross-validation of the grammar NLU inside the TRAINING split (for tuning nlu params).

    python scripts/cv_nlu.py --folds 5 --param alpha=0.25
    python scripts/cv_nlu.py --map --param map_weight=2   # with each command's semantic map
    python scripts/cv_nlu.py --prior-verbs grammars/frame_verbs.tsv   # the lexicon with FrameNet's verbs added
Each fold counts a lexicon on the other folds and scores the held-out one (EM, similarity,
failed), so a setting is judged on commands its lexicon never saw. ``--map``: each held-out command
is parsed with its record's map (robocmd.grounding.map_fit rescoring). Never reads the test split.
"""

from __future__ import annotations

import argparse
import random

from robocmd.config import apply_overrides
from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import aggregate, score_predictions
from robocmd.nlu.grammar_nlu import GrammarNLU, NLUParams
from robocmd.nlu.lexicon import add_prior_verbs, build_lexicon, load_prior_verbs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", default="data/split/train.jsonl")
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--seed", type=int, default=42)
    ap.add_argument("--map", action="store_true", help="parse each command with its record's semantic map")
    ap.add_argument("--prior-verbs", help="frame<TAB>verb file added to each fold's lexicon (lexicon.prior_verbs)")
    ap.add_argument("--param", action="append", default=[], help="NAME=VALUE (an NLU param, YAML value: robocmd.config)")
    args = ap.parse_args()
    if "test" in args.train:
        raise SystemExit("cross-validate on the training split only")
    params = NLUParams(**apply_overrides({}, args.param, strict=False, source="--param"))
    records = read_jsonl(args.train, required=("id", "sentence", "tokens", "frames", "command"))
    order = list(range(len(records)))
    random.Random(args.seed).shuffle(order)
    prior = load_prior_verbs(args.prior_verbs) if args.prior_verbs else None
    rows, abstained = [], 0
    for k in range(args.folds):
        held = [records[i] for i in order[k::args.folds]]
        rest = [records[i] for j, i in enumerate(order) if j % args.folds != k]
        lexicon = build_lexicon(rest)
        nlu = GrammarNLU(add_prior_verbs(lexicon, prior) if prior else lexicon, params)
        maps = [r["map"] for r in held] if args.map else None
        results = nlu.predict_many([r["sentence"] for r in held], maps=maps)
        preds = [{"id": r["id"], **res} for r, res in zip(held, results)]
        rows += score_predictions(preds, held)
        abstained += sum(1 for p in preds if not p["command"]["frames"])
    agg = aggregate(rows)
    print(f"cv{args.folds}{' map' if args.map else ''} {' '.join(args.param) or 'defaults'}: EM={agg['exact_match']:.3f} "
          f"sim={agg['json_similarity']:.3f} failed={agg['failed_rate']:.3f} no frames={abstained / len(records):.3f}"
          + (f" prior verbs {args.prior_verbs}" if prior else ""))


if __name__ == "__main__":
    main()
