"""DVC stage `train_guided`: the guided method's adapter (robocmd/guided.py).

    python stages/train_guided.py models/adapters/smollm2-guided

The same LoRA SFT as stage `train` (same train params, same training records), except that each prompt carries
grammar_nlu's parse of its command, cross-fitted: the parse comes from a lexicon counted on the other
`guided.hint_folds` folds of the training commands, so the hints have the errors the grammar makes on unseen
commands. The full training lexicon (guided.lexicon) and the grammar params are stored in the adapter's folder:
they write the hints at inference. The dev and test splits are never read here.
"""

from __future__ import annotations

import sys

from _params import ROOT, section
from train import config, train_adapter, training_records

from robocmd.hints import cross_fitted_hints, save_hint_grammar


def main(out: str) -> None:
    params, train_config, records = section("guided"), config(), training_records()
    hints = cross_fitted_hints(records, folds=params["hint_folds"], seed=train_config.seed, **params["grammar"])
    for record, hint in zip(records, hints):
        record["hint"] = hint
    print(f"train_guided: cross-fitted grammar hints ({params['hint_folds']} folds); "
          f"{sum(bool(h['frames']) for h in hints)} of {len(hints)} with frames", flush=True)
    train_adapter(train_config, records, out, "dvclive/guided", "metrics/details/train_guided.json")
    save_hint_grammar(ROOT / out, ROOT / params["lexicon"], params["grammar"])


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/train_guided.py ADAPTER_DIR")
    main(sys.argv[1])
