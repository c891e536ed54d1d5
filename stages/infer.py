"""DVC stage `infer_<method>`: data/split/test.jsonl -> data/predictions/<method>.jsonl.

    python stages/infer.py grammar_nlu
    python stages/infer.py finetuned adapter=models/adapters/smollm2-lora

Options come from params.yaml `infer.<method>`, then KEY=VALUE arguments (dvc.yaml passes paths that
other stages own this way, so each is written once); the same CommandParser serves the CLI.
"""

from __future__ import annotations

import sys
import time

import yaml
from _params import ROOT

from robocmd.jsonl import read_jsonl, write_jsonl
from robocmd.parser import CommandParser, is_failure


def main(method: str, overrides: list[str]) -> None:
    params = yaml.safe_load((ROOT / "params.yaml").read_text(encoding="utf-8"))
    options = dict((params.get("infer") or {}).get(method) or {})
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep:
            sys.exit(f"infer: expected KEY=VALUE, got {item!r}")
        options[key] = yaml.safe_load(value)
    records = read_jsonl(ROOT / "data/split/test.jsonl", required=("id", "sentence"))
    parser = CommandParser(method, **options)
    start = time.perf_counter()
    results = parser.predict_many([r["sentence"] for r in records])
    seconds = time.perf_counter() - start
    # a fallback is written as command null, so that the metrics count it as a failed output
    write_jsonl(ROOT / f"data/predictions/{method}.jsonl",
                ({"id": r["id"], "sentence": r["sentence"], **res, "command": None if is_failure(res) else res["command"]}
                 for r, res in zip(records, results)))
    print(f"infer {method}: {len(records)} commands in {seconds:.1f} s ({len(records) / seconds:.1f}/s)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python stages/infer.py METHOD [KEY=VALUE ...]")
    main(sys.argv[1], sys.argv[2:])
