"""DVC stage `infer@<method>`: the method on every evaluation set -> data/predictions/<method>/<set>.jsonl.

    python stages/infer.py grammar_nlu lexicon=data/lexicon.json
    python stages/infer.py finetuned adapter=models/adapters/smollm2-lora

Options come from params.yaml `infer.<method>`, then KEY=VALUE arguments (dvc.yaml passes the artefact each
method loads this way, so its path is written once), through robocmd.config, as the CLI's. The same CommandParser
serves robots and the CLI; here it runs strict, so an exception inside a method fails the stage instead of being
cached as failed outputs.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from _params import PARAMS, ROOT

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl, write_jsonl
from robocmd.evaluation.scoring import prediction_row
from robocmd.parser import CommandParser

# set name -> the split file it reads. test, typed, wrapped, test_map and noncommands report; dev and dev_noncommands tune.
SETS = {
    "test": "data/split/test.jsonl",
    "test_map": "data/split/test.jsonl",   # the same commands, each parsed with its record's semantic map (MAP_SETS)
    "typed": "data/split/test_typed.jsonl",
    "wrapped": "data/split/test_wrapped.jsonl",
    "noncommands": "data/split/noncommands_test.jsonl",
    "dev": "data/split/dev.jsonl",
    "dev_noncommands": "data/split/noncommands_dev.jsonl",
}
MAP_SETS = {"test_map"}  # sets parsed with each record's ``map``: groundings, and grammar_nlu lets the map choose


def build_parser(method: str, overrides: list[str], params: Path = PARAMS) -> CommandParser:
    """The stage's parser: ``infer.<method>`` of ``params``, then the KEY=VALUE ``overrides`` dvc.yaml passes."""
    options = config.parser_options(method, config.load(params), overrides, folder=Path(params).parent)
    # every method grounds test_map with the lexicon stage's type vocabulary (counted on the train split)
    return CommandParser(method, strict=True, type_vocabulary=ROOT / config.LEXICON_FILE, **options)


def main(method: str, overrides: list[str]) -> None:
    try:
        parser = build_parser(method, overrides)
    except config.ConfigError as err:
        sys.exit(f"infer: {err}")
    records = {name: read_jsonl(ROOT / path, required=("id", "sentence")) for name, path in SETS.items()}
    flat = [r for rows in records.values() for r in rows]
    maps = [r.get("map") if name in MAP_SETS else None for name, rows in records.items() for r in rows]
    start = time.perf_counter()
    results = iter(parser.predict_many([r["sentence"] for r in flat], maps))  # one call: the model batches across sets
    seconds = time.perf_counter() - start
    for name, rows in records.items():
        write_jsonl(ROOT / f"data/predictions/{method}/{name}.jsonl",
                    (prediction_row(r, res) for r, res in zip(rows, results)))
    print(f"infer {method}: {len(flat)} inputs ({', '.join(f'{len(v)} {k}' for k, v in records.items())}) "
          f"in {seconds:.1f} s ({len(flat) / seconds:.1f}/s)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python stages/infer.py METHOD [KEY=VALUE ...]")
    main(sys.argv[1], sys.argv[2:])
