"""The guided method's training hints: grammar_nlu's parse of each training command, cross-fitted.

A hint written by a lexicon that counted the very command would be right far more often than
at inference, and the adapter would learn to copy it blindly; so each training command's hint
comes from a lexicon counted on the other folds. The adapter's folder then stores the grammar
that writes its hints at inference (``save_hint_grammar``): the full training lexicon and its params.
"""

from __future__ import annotations

import json
import random
import shutil
from pathlib import Path

HINT_FILES = ("lexicon.json", "guided.json")  # beside the adapter: the lexicon and grammar params of its hints


def save_hint_grammar(adapter: str | Path, lexicon: str | Path, grammar: dict) -> None:
    """Store, in the adapter's folder, the grammar whose parses the adapter reads: the lexicon and its params."""
    adapter = Path(adapter)
    shutil.copyfile(lexicon, adapter / HINT_FILES[0])
    (adapter / HINT_FILES[1]).write_text(json.dumps({"grammar": grammar}, indent=2) + "\n")


def fold_of(records: list[dict], folds: int, seed: int) -> list[int]:
    """A seeded fold id per record, folds as equal as can be."""
    order = list(range(len(records)))
    random.Random(seed).shuffle(order)
    fold = [0] * len(records)
    for rank, i in enumerate(order):
        fold[i] = rank % folds
    return fold


def cross_fitted_hints(records: list[dict], folds: int = 5, seed: int = 42, **nlu_params) -> list[dict]:
    """The grammar's parse of every training record, each from a lexicon counted on the other folds' commands.

    ``records``: training records (sentence, tokens, frames; non-commands have no frames);
    ``nlu_params``: robocmd.nlu.NLUParams fields, the ones the method runs with. Sentences are
    normalized first, as the parser does at inference.
    """
    from robocmd.lexicon import build_lexicon
    from robocmd.nlu import GrammarNLU, NLUParams
    from robocmd.normalize import normalize

    if folds < 2:
        raise ValueError(f"guided hints need at least 2 folds, got {folds}")
    fold = fold_of(records, folds, seed)
    hints: list[dict | None] = [None] * len(records)
    for k in range(folds):
        lexicon = build_lexicon([r for r, f in zip(records, fold) if f != k and r["frames"]])
        nlu = GrammarNLU(lexicon, NLUParams(**nlu_params))
        for i, r in enumerate(records):
            if fold[i] == k:
                hints[i] = nlu.predict(normalize(r["sentence"]).text)["command"]
    return hints
