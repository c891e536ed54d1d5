"""The error taxonomy of a method's answers (robocmd.evaluation.taxonomy), with the annotation-inconsistency ceiling.

    python scripts/error_taxonomy.py data/cv_pooled/guided_map.jsonl          # the CV's out-of-fold answers
    python scripts/error_taxonomy.py data/cv_pooled/*_map.jsonl --json metrics/details/error_taxonomy.json
    python scripts/error_taxonomy.py data/predictions/guided/dev.jsonl        # the main pipeline's dev answers
    python scripts/error_taxonomy.py                                          # the ceiling alone

Only commands outside the test split are counted (``--exclude``; the CV's 590 train and dev commands), since
designs are chosen on them. Prints one markdown table: a row per category, a column per predictions file.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.taxonomy import CATEGORIES, error_report


def method_name(path: Path) -> str:
    """data/cv_pooled/guided_map.jsonl -> guided_map; data/predictions/guided/dev.jsonl -> guided/dev"""
    return path.stem if path.parent.name == "cv_pooled" else f"{path.parent.name}/{path.stem}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("predictions", nargs="*", type=Path, help="prediction files (id, command) of one method each")
    ap.add_argument("--records", default="data/huric.jsonl", help="the corpus with its gold (stage convert)")
    ap.add_argument("--exclude", default="data/split/test.jsonl", help="commands left out (the test split)")
    ap.add_argument("--json", type=Path, help="also write the figures and each category's command ids here")
    args = ap.parse_args()
    records = read_jsonl(args.records, required=("id", "tokens", "frames", "command"))
    left_out = {r["id"] for r in read_jsonl(args.exclude, required=("id",))} if args.exclude else set()
    kept = [r for r in records if r["id"] not in left_out]
    answers = {method_name(path): {p["id"]: p.get("command") for p in read_jsonl(path, required=("id",))}
               for path in args.predictions}
    report = error_report(kept, answers)
    bound, results = report["ceiling"], report["methods"]
    for path in args.predictions:
        if method_name(path) not in results:
            raise SystemExit(f"{path}: none of its ids is among the {len(kept)} commands of {args.records} "
                             f"outside {args.exclude}; give predictions of those commands")
    names = list(results)
    if names:
        print_table(results, names)
    print(f"Annotation inconsistency over the {bound['commands']} commands: {bound['inconsistent_groups']} groups, "
          f"{bound['unavoidable_errors']} unavoidable errors, exact-match ceiling {bound['ceiling']:.4f}.")
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


def print_table(results: dict, names: list[str]) -> None:
    print("| error | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * len(names))
    for category in CATEGORIES:
        print(f"| {category} | " + " | ".join(str(results[n]["categories"][category]["errors"]) for n in names) + " |")
    print("| **wrong, of commands** | " + " | ".join(f"{results[n]['errors']} of {results[n]['commands']}"
                                                     for n in names) + " |\n")


if __name__ == "__main__":
    main()
