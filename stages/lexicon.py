"""DVC stage `lexicon`: the grammar NLU's lexicon, counted on the training split only.

Reads lexicon.train (data/split/train.jsonl), writes lexicon.output (data/lexicon.json). The records are
counted without their wrapper words (robocmd.text.wrappers.strip_record), the surface CommandParser gives the method.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from _params import ROOT, load_params

from robocmd.corpus.jsonl import read_jsonl
from robocmd.nlu.lexicon import build_lexicon, save_lexicon
from robocmd.text.wrappers import strip_record


@dataclass(frozen=True)
class LexiconParams:
    train: str   # the TRAINING split; never dev or test
    output: str


def main() -> None:
    params = load_params("lexicon", LexiconParams)
    if Path(params.train).stem != "train":
        raise SystemExit(f"lexicon.train is {params.train}: the lexicon must be counted on the training split only")
    records = read_jsonl(ROOT / params.train, required=("id", "tokens", "frames"))
    lexicon = build_lexicon([strip_record(r) for r in records])
    save_lexicon(lexicon, ROOT / params.output)
    print(f"lexicon: {len(records)} training commands -> {len(lexicon['verbs'])} verbs, "
          f"{len(lexicon['frames'])} frames -> {params.output}")


if __name__ == "__main__":
    main()
