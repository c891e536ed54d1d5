"""DVC stage `infer_<method>`: data/split/test.jsonl -> data/predictions/<method>.jsonl.

    python stages/infer.py grammar_nlu

Options come from params.yaml `infer.<method>`; the same CommandParser serves the CLI.
"""

from __future__ import annotations

import sys
import time

import yaml
from _params import ROOT

from robocmd.jsonl import read_jsonl, write_jsonl
from robocmd.parser import CommandParser


def main(method: str) -> None:
    params = yaml.safe_load((ROOT / "params.yaml").read_text(encoding="utf-8"))
    options = dict((params.get("infer") or {}).get(method) or {})
    records = read_jsonl(ROOT / "data/split/test.jsonl", required=("id", "sentence"))
    parser = CommandParser(method, **options)
    start = time.perf_counter()
    results = parser.predict_many([r["sentence"] for r in records])
    seconds = time.perf_counter() - start
    write_jsonl(ROOT / f"data/predictions/{method}.jsonl",
                ({"id": r["id"], "sentence": r["sentence"], **res} for r, res in zip(records, results)))
    print(f"infer {method}: {len(records)} commands in {seconds:.1f} s ({len(records) / seconds:.1f}/s)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/infer.py METHOD")
    main(sys.argv[1])
