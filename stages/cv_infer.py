"""DVC stage `cv_infer@<i>` (cv/dvc.yaml): every method on the commands of cross-validation fold i.

Everything a method learns comes from the other folds: the grammar NLU's lexicon (counted here, as
stages/lexicon.py does, with the same prior verbs) and the fold's LoRA adapter (cv_train@<i>, models/cv/<i>/adapter). Every method in
cv.methods parses fold i's commands -> data/cv/<i>/predictions/<method>.jsonl and data/cv/<i>/scores/; each
method in cv.map_methods parses them a second time with each command's semantic map, as "<method>_map".
Wall seconds per method -> data/cv/<i>/times.json (the adapter's training: models/cv/<i>/train.json).
"""

from __future__ import annotations

import sys
import time

from _cv import cv_params, fold_records
from _params import ROOT, section

from robocmd.corpus.jsonl import write_json, write_jsonl
from robocmd.evaluation.metrics import score_predictions
from robocmd.evaluation.scoring import prediction_row
from robocmd.nlu.lexicon import save_lexicon, training_lexicon
from robocmd.parser import CommandParser

NEEDS_ADAPTER = {"finetuned", "hybrid", "constrained", "guided"}
NEEDS_LEXICON = {"grammar_nlu", "guided"}


def main(fold: int) -> None:
    params = cv_params()
    train_records, test_records = fold_records(params, fold)
    out = ROOT / f"data/cv/{fold}"
    print(f"cv fold {fold}: {len(train_records)} train / {len(test_records)} test", flush=True)
    lexicon, adapter = out / "lexicon.json", ROOT / f"models/cv/{fold}/adapter"
    prior_verbs = section("lexicon").get("prior_verbs")
    save_lexicon(training_lexicon(train_records, prior_verbs and ROOT / prior_verbs), lexicon)
    sentences, maps = [r["sentence"] for r in test_records], [r.get("map") for r in test_records]
    times = {}
    for method in params.methods:
        options = section(f"infer.{method}")
        models = {**({"lexicon": str(lexicon)} if method in NEEDS_LEXICON else {}),
                  **({"adapter": str(adapter)} if method in NEEDS_ADAPTER else {}),
                  # a lexicon that drafts or licenses frames is the fold's too, never the pipeline's (counted on the
                  # train split, this fold's commands among them)
                  **{key: str(lexicon) for key in ("draft_lexicon", "frames_lexicon") if options.get(key)}}
        # every method grounds with the fold's type vocabulary (its training folds' maps: data/lexicon.json's
        # counts the train split, this fold's commands among them)
        parser = CommandParser(method, strict=True, type_vocabulary=str(lexicon), **{**options, **models})
        for name, with_maps in [(method, None)] + ([(f"{method}_map", maps)] if method in params.map_methods else []):
            start = time.perf_counter()
            rows = [prediction_row(r, res) for r, res in zip(test_records, parser.predict_many(sentences, with_maps))]
            times[name] = round(time.perf_counter() - start, 1)
            write_jsonl(out / f"predictions/{name}.jsonl", rows)
            write_jsonl(out / f"scores/{name}.jsonl", score_predictions(rows, test_records, source=f"cv fold {fold}"))
            print(f"cv fold {fold}: {name} in {times[name]:.1f} s", flush=True)
    write_json(out / "times.json", times)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/cv_infer.py FOLD")
    main(int(sys.argv[1]))
