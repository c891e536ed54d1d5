"""Choose each method's confidence_power and min_confidence on the dev parts (robocmd/evaluation/thresholds.py), after `dvc repro`.

    python scripts/tune_confidence.py                 # every method with dev predictions
    python scripts/tune_confidence.py hybrid --all    # one method, every candidate threshold

Reads data/predictions/<method>/{dev,dev_noncommands}.jsonl and data/split/dev.jsonl only: the test split is
never opened. For grammar_nlu, whose run takes seconds, it also parses the training split out of fold (5 folds,
each with the lexicon of the other four, as stages/lexicon.py counts it) and keeps only the thresholds that turn
away at most ``--max-false-abstain`` (0.03) of those commands: 59 dev commands say too little about that share. Prints the calibration exponent and the threshold to copy into params.yaml
(infer.<method>.confidence_power and infer.<method>.min_confidence), with the dev figures at them.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.thresholds import calibrate, choose_threshold, raw_confidence
from robocmd.language.confidence import calibrated


def grammar_nlu_out_of_fold(folds: int = 5, seed: int = 42) -> list[dict]:
    """grammar_nlu's uncalibrated predictions on the training split, each fold parsed with the lexicon of the others."""
    import random
    import tempfile

    from robocmd import config
    from robocmd.nlu.lexicon import save_lexicon, training_lexicon
    from robocmd.parser import CommandParser

    params = config.load(ROOT / "params.yaml")
    options = {**config.section(params, "infer.grammar_nlu"), "confidence_power": 1.0, "min_confidence": 0.0}
    prior = params["lexicon"].get("prior_verbs")
    records = read_jsonl(ROOT / "data/split/train.jsonl", required=("id", "sentence", "tokens", "frames", "command"))
    order = list(range(len(records)))
    random.Random(seed).shuffle(order)
    out = []
    with tempfile.TemporaryDirectory() as folder:
        for k in range(folds):
            held = [records[i] for i in order[k::folds]]
            rest = [records[i] for j, i in enumerate(order) if j % folds != k]
            save_lexicon(training_lexicon(rest, prior and ROOT / prior), f"{folder}/{k}.json")
            parser = CommandParser("grammar_nlu", **{**options, "lexicon": f"{folder}/{k}.json"})
            out += [{"id": r["id"], **p} for r, p in zip(held, parser.predict_many([r["sentence"] for r in held]))]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("methods", nargs="*")
    ap.add_argument("--all", action="store_true", help="print every candidate threshold")
    ap.add_argument("--max-false-abstain", type=float, default=0.03,
                    help="the most of the commands a threshold may turn away: grammar_nlu's out-of-fold training commands, the other methods' dev commands")
    args = ap.parse_args()
    references = {r["id"]: r["command"] for r in read_jsonl(ROOT / "data/split/dev.jsonl", required=("id", "command"))}
    methods = args.methods or sorted(p.name for p in (ROOT / "data/predictions").iterdir() if (p / "dev.jsonl").is_file())
    print(f"{'method':12} {'confidence_power':>16} {'min_confidence':>14} {'dev EM':>7} {'false abstain':>13} "
          f"{'false action':>12} {'out-of-fold false abstain':>25}")
    for method in methods:
        folder = ROOT / f"data/predictions/{method}"
        dev, noncommands = read_jsonl(folder / "dev.jsonl"), read_jsonl(folder / "dev_noncommands.jsonl")
        held_out = grammar_nlu_out_of_fold() if method == "grammar_nlu" else None
        best = calibrate(dev, references, noncommands, held_out, args.max_false_abstain)
        rows = [best]
        if args.all:  # every candidate on the calibrated scale, the excluded ones too
            recal = lambda p: {**p, "confidence": calibrated(raw_confidence(p), best["confidence_power"])}  # noqa: E731
            rows = choose_threshold([recal(p) for p in dev], references, [recal(p) for p in noncommands],
                                    None if held_out is None else [recal(p) for p in held_out])[1]
        for row in rows:
            oof = row.get("held_out_false_abstain")
            print(f"{method:12} {best['confidence_power']:16.2f} {math.floor(row['min_confidence'] * 1e4) / 1e4:14.4f} {row['exact_match']:7.3f} "
                  f"{row['false_abstain_rate']:13.3f} {row['false_action_rate']:12.3f} {'' if oof is None else f'{oof:.3f}':>25}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
