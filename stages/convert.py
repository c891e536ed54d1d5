"""DVC stage `convert`: HuRIC .hrc XML -> data/huric.jsonl (+ corpus statistics in metrics/details/corpus.json).

    python stages/convert.py            # reads convert.huric_dir, or $HURIC_DIR when set
"""

from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass

from _params import ROOT, load_params

from robocmd.corpus.huric import HuricError, corpus_counts, gold_command, read_corpus, resolve_corpus_dir
from robocmd.corpus.jsonl import write_json, write_jsonl
from robocmd.language.command import CommandError


@dataclass
class ConvertParams:
    huric_dir: str


def main() -> None:
    params = load_params("convert", ConvertParams)
    try:
        folder = resolve_corpus_dir(ROOT / params.huric_dir)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            records = read_corpus(folder)
    except HuricError as err:
        sys.exit(f"convert: {err}")
    if caught:  # one line, not one per element: the corpus has a dozen of these
        print(f"convert: {len(caught)} warning(s); the first: {caught[0].message}")
    for record in records:  # every gold reference must be a valid command, or the action list is wrong
        try:
            record["command"] = gold_command(record)
        except CommandError as err:
            sys.exit(f"{folder}, command {record['id']}: its gold frames are not a valid command ({err}); "
                     "extend grammars/actions.yaml")
    write_jsonl(ROOT / "data/huric.jsonl", records)
    counts = corpus_counts(records)
    write_json(ROOT / "metrics/details/corpus.json", counts)
    entities = sum(len(r["map"]["entities"]) for r in records)
    links = sum(len(r["groundings"]) for r in records)
    elements = [e for r in records for f in r["frames"] for e in f["elements"]]
    print(f"convert: {counts['commands']} commands, {counts['frame_types']} frames, "
          f"{counts['element_types']} element types, {entities} map entities, {links} groundings "
          f"({sum(1 for e in elements if e['atom'])} of {len(elements)} elements grounded) from {folder}")


if __name__ == "__main__":
    main()
