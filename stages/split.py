"""DVC stage `split`: data/huric.jsonl + the non-command set -> data/split/*.jsonl.

- test.jsonl: the seeded 10 % test split (seed 42: the same 66 commands as the study's protocol);
  it reports and is never tuned on.
- train.jsonl / dev.jsonl: the rest, with a seeded dev part (about 10 %) for every tuning decision.
- test_typed.jsonl: the test commands as a person types them (robocmd.text.normalize.as_typed), same gold.
- test_wrapped.jsonl: the test commands with politeness and address words added (robocmd.corpus.wrapping,
  seeded by split.seed and each id), same gold.
- noncommands_{train,dev,test}.jsonl: the non-command set, split by category; its train part joins
  training with the target {"frames": []}.
"""

from __future__ import annotations

from dataclasses import dataclass

from _params import ROOT, load_params

from robocmd.corpus.jsonl import read_jsonl, write_jsonl
from robocmd.corpus.noncommands import CATEGORIES, read_noncommands, split_noncommands
from robocmd.corpus.splitting import shuffled_ids, train_test_split
from robocmd.corpus.wrapping import wrapped
from robocmd.text.normalize import as_typed


@dataclass
class SplitParams:
    seed: int
    test_size: float
    dev_size: float
    noncommands: str
    noncommand_dev: float
    noncommand_test: float
    max_commands: int | None = None


def main() -> None:
    params = load_params("split", SplitParams)
    records = read_jsonl(ROOT / "data/huric.jsonl", required=("id", "sentence", "frames", "command"))
    if not records:
        raise SystemExit(f"{ROOT / 'data/huric.jsonl'}: no commands; rerun `dvc repro convert` on a non-empty corpus")
    if params.max_commands:  # a reduced pipeline (CI): a seeded sample of the corpus
        keep = set(shuffled_ids(records, params.seed + 1)[: params.max_commands])
        records = [r for r in records if r["id"] in keep]
    rest, test = train_test_split(records, params.test_size, params.seed)
    train, dev = train_test_split(rest, params.dev_size, params.seed)
    out = ROOT / "data/split"
    write_jsonl(out / "train.jsonl", train)
    write_jsonl(out / "dev.jsonl", dev)
    write_jsonl(out / "test.jsonl", test)
    write_jsonl(out / "test_typed.jsonl", ({**r, "sentence": as_typed(r["sentence"])} for r in test))
    write_jsonl(out / "test_wrapped.jsonl", ({**r, "sentence": wrapped(r, params.seed)} for r in test))

    noncommands = read_noncommands(ROOT / params.noncommands)
    if params.max_commands:  # the same number, spread over the categories so that every part has each one
        per_category = max(3, params.max_commands // len(CATEGORIES))
        keep = {i for c in CATEGORIES
                for i in shuffled_ids([r for r in noncommands if r["category"] == c], params.seed + 1)[:per_category]}
        noncommands = [r for r in noncommands if r["id"] in keep]
    parts = split_noncommands(noncommands, params.seed, params.noncommand_dev, params.noncommand_test)
    for part, rows in parts.items():
        write_jsonl(out / f"noncommands_{part}.jsonl", ({**r, "frames": []} for r in rows))  # trains to no frames
    print(f"split: {len(train)} train / {len(dev)} dev / {len(test)} test; non-commands "
          + " / ".join(f"{len(rows)} {part}" for part, rows in parts.items()))


if __name__ == "__main__":
    main()
