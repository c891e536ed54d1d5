"""DVC stage `lexicon`: the grammar NLU's lexicon, counted on the training split only.

Reads lexicon.train (data/split/train.jsonl) and lexicon.prior_verbs (grammars/frame_verbs.tsv: FrameNet's verbs of
each frame, added only where training never saw the verb), writes lexicon.output (data/lexicon.json). The records are
counted without their wrapper words (robocmd.text.wrappers.strip_record), the surface CommandParser gives the method.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from _params import ROOT, load_params

from robocmd.corpus.jsonl import read_jsonl
from robocmd.nlu.lexicon import save_lexicon, training_lexicon


@dataclass(frozen=True)
class LexiconParams:
    train: str   # the TRAINING split; never dev or test
    output: str
    prior_verbs: str | None = None   # frame<TAB>verb file (grammars/frame_verbs.tsv): verbs training never saw


def main() -> None:
    params = load_params("lexicon", LexiconParams)
    if Path(params.train).stem != "train":
        raise SystemExit(f"lexicon.train is {params.train}: the lexicon must be counted on the training split only")
    records = read_jsonl(ROOT / params.train, required=("id", "tokens", "frames"))
    lexicon = training_lexicon(records, params.prior_verbs and ROOT / params.prior_verbs)
    save_lexicon(lexicon, ROOT / params.output)
    print(f"lexicon: {len(records)} training commands -> {len(lexicon['verbs'])} verbs, "
          f"{len(lexicon['frames'])} frames ({len(lexicon.get('prior_verbs', []))} verbs from {params.prior_verbs}) -> {params.output}")


if __name__ == "__main__":
    main()
