"""DVC stage `lexicon`: the grammar NLU's lexicon, counted on the training split only.

    python stages/lexicon.py            # reads params.yaml section `lexicon`
Reads lexicon.train (data/split/train.jsonl), writes lexicon.output (data/lexicon.json).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from robocmd.jsonl import read_jsonl  # noqa: E402
from robocmd.lexicon import build_lexicon, save_lexicon  # noqa: E402


@dataclass(frozen=True)
class LexiconParams:
    train: str = "data/split/train.jsonl"   # the TRAINING split; never the test split
    output: str = "data/lexicon.json"


def main(params_path: str = "params.yaml") -> None:
    raw = (yaml.safe_load(Path(params_path).read_text(encoding="utf-8")) or {}).get("lexicon") or {}
    params = LexiconParams(**raw)  # an unknown key fails loudly here
    if "test" in Path(params.train).name:
        raise SystemExit(f"lexicon.train is {params.train}: the lexicon must be counted on the training split only")
    records = read_jsonl(params.train, required=("id", "tokens", "frames"))
    lexicon = build_lexicon(records)
    save_lexicon(lexicon, params.output)
    print(f"lexicon: {len(records)} training commands -> {len(lexicon['verbs'])} verbs, "
          f"{len(lexicon['frames'])} frames -> {params.output}")


if __name__ == "__main__":
    main(*sys.argv[1:])
