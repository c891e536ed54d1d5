"""The `robocmd` command line.

    robocmd score data/predictions/grammar_nlu.jsonl        # metrics JSON against data/split/test.jsonl
    robocmd compare data/predictions/finetuned.jsonl data/predictions/hybrid.jsonl  # is B better than A?
    robocmd parse "go to the kitchen"                        # command JSON
    robocmd parse --input commands.txt --output parsed.jsonl # one command per line -> JSONL
    robocmd parse --method guided --lexicon data/lexicon.json --adapter models/adapters/smollm2-lora "go to the kitchen"
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from robocmd.command import canonical_text


def _score(args) -> int:
    from robocmd.evaluation import load_references, score_file

    metrics, _ = score_file(args.predictions, load_references(args.reference))
    print(json.dumps(metrics, indent=2))
    return 0


def _compare(args) -> int:
    from robocmd.compare import compare_files, format_comparison

    result = compare_files(args.a, args.b, args.reference, resamples=args.resamples, seed=args.seed)
    print(json.dumps(result, indent=2) if args.json else format_comparison(result))
    return 0


def _parse(args) -> int:
    from robocmd.parser import CommandParser

    lexicon = "draft_lexicon" if args.method == "constrained" else "lexicon"  # constrained: the lexicon only drafts
    options = {k: v for k, v in {lexicon: args.lexicon, "base_model": args.base_model,
                                 "adapter": args.adapter}.items() if v is not None}
    parser = CommandParser(args.method, min_confidence=args.min_confidence, confidence_power=args.confidence_power,
                           **options)
    if args.input:
        lines = [line.rstrip("\n") for line in Path(args.input).read_text(encoding="utf-8").splitlines()]
        lines = [line for line in lines if line.strip()]
        results = parser.predict_many(lines)
        rows = [json.dumps({"sentence": line, **result}, ensure_ascii=False) + "\n" for line, result in zip(lines, results)]
        if args.output:
            args.output.write_text("".join(rows), encoding="utf-8")
        else:
            sys.stdout.writelines(rows)
        return 0
    if not args.text:
        print("robocmd parse: give a command, or --input FILE", file=sys.stderr)
        return 2
    print(canonical_text(parser.parse(" ".join(args.text))))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="robocmd", description="Robot command understanding on HuRIC.")
    sub = ap.add_subparsers(dest="command", required=True)

    score = sub.add_parser("score", help="score a predictions JSONL file; prints the metrics JSON")
    score.add_argument("predictions", type=Path)
    score.add_argument("--reference", type=Path, default=Path("data/split/test.jsonl"),
                       help="reference split (default: data/split/test.jsonl)")
    score.set_defaults(run=_score)

    compare = sub.add_parser("compare", help="is method B better than method A on the same commands? "
                                             "paired bootstrap intervals, McNemar test, per-command wins")
    compare.add_argument("a", type=Path, help="predictions JSONL of method A")
    compare.add_argument("b", type=Path, help="predictions JSONL of method B")
    compare.add_argument("--reference", type=Path, default=Path("data/split/test.jsonl"),
                         help="reference split (default: data/split/test.jsonl)")
    compare.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    compare.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples (default 2000; 1000 or more)")
    compare.add_argument("--seed", type=int, default=0, help="bootstrap seed (default 0)")
    compare.set_defaults(run=_compare)

    parse = sub.add_parser("parse", help="parse commands into the command language")
    parse.add_argument("text", nargs="*", help="the command (words may be given unquoted)")
    parse.add_argument("--method", default="grammar_nlu")
    parse.add_argument("--input", type=Path, help="a text file, one command per line; writes JSONL")
    parse.add_argument("--output", type=Path, help="where --input results go (default: standard output)")
    parse.add_argument("--lexicon", help="grammar_nlu and guided: the lexicon (default data/lexicon.json); constrained: "
                                         "its parse is the decoder's draft (faster, the same output)")
    parse.add_argument("--base-model", help="LLM methods: base model directory or hub id (default models/base)")
    parse.add_argument("--adapter", help="LLM methods (guided too): LoRA adapter directory")
    parse.add_argument("--min-confidence", type=float, default=0.0,
                       help="below it a command becomes {\"frames\": []}, reason unsure (params.yaml infer.<method>.min_confidence)")
    parse.add_argument("--confidence-power", type=float, default=1.0,
                       help="calibration: confidence = raw ** power (params.yaml infer.<method>.confidence_power)")
    parse.set_defaults(run=_parse)

    args = ap.parse_args(argv)
    try:
        return args.run(args)
    except (OSError, ValueError) as err:
        print(f"robocmd {args.command}: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
