"""The `robocmd` command line.

    robocmd score data/predictions/grammar_nlu.jsonl        # metrics JSON against data/split/test.jsonl
    robocmd compare data/predictions/finetuned.jsonl data/predictions/hybrid.jsonl  # is B better than A?
    robocmd compare --grounded A/test_map.jsonl B/test_map.jsonl  # ... on grounded exact match (with maps)
    robocmd parse "go to the kitchen"                        # command JSON, with ./params.yaml's settings
    robocmd parse --input commands.txt --output parsed.jsonl # one command per line -> one JSON line per line
    robocmd parse --method guided "go to the kitchen"        # the pipeline's lexicon, adapter and settings
    robocmd parse --params other.yaml --set min_confidence=0.2 "go to the kitchen"
    robocmd parse --map map.json "take the mug"              # grounded: the atoms of the robot's map (groundings.md)
    robocmd parse --input commands.jsonl                     # a line's own "map" grounds that line (else --map's)
    robocmd parse --map map.json --ask "take the mug"        # ask on stderr, read the answers on stdin, then act
    robocmd parse --ask "find the cook and tell him a joke"  # "I can't tell him a joke. Should I still find the cook?"
    robocmd parse --map map.json --full "take the mug" > r.json   # the whole result: references, clarification
    robocmd clarify --result r.json --map map.json "the one on the table"   # the result after the answer
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from robocmd.language.command import canonical_text
from robocmd.parser import DEFAULT_METHOD, METHODS
from robocmd.text.unable import statement


def _score(args) -> int:
    from robocmd.evaluation.scoring import load_references, score_file

    metrics, _ = score_file(args.predictions, load_references(args.reference))
    print(json.dumps(metrics, indent=2))
    return 0


def _compare(args) -> int:
    from robocmd.evaluation.compare import compare_files, format_comparison

    result = compare_files(args.a, args.b, args.reference, resamples=args.resamples, seed=args.seed, grounded=args.grounded)
    print(json.dumps(result, indent=2) if args.json else format_comparison(result))
    return 0


def _parser_options(args) -> dict:
    """The chosen method's options: the params file's ``infer.<method>`` (./params.yaml when it exists, or
    --params), then --set KEY=VALUE, then the explicit flags; says on stderr which file it read."""
    from robocmd import config

    path = args.params or (config.PARAMS_FILE if config.PARAMS_FILE.is_file() else None)
    if path is None:
        print("robocmd parse: no params file: library defaults", file=sys.stderr)
        options = config.parser_options(args.method, {}, args.set)
    else:
        print(f"robocmd parse: settings from {path} (infer.{args.method})", file=sys.stderr)
        options = config.parser_options(args.method, config.load(path), args.set, folder=path.parent, artefacts=True)
    lexicon = "draft_lexicon" if args.method == "constrained" else "lexicon"  # constrained: the lexicon only drafts
    flags = {lexicon: args.lexicon, "base_model": args.base_model, "adapter": args.adapter,
             "min_confidence": args.min_confidence, "confidence_power": args.confidence_power}
    return {**options, **{k: v for k, v in flags.items() if v is not None}}


class MapFileError(ValueError):
    """A --map file that is not a semantic map: the message names the file and what is wrong."""


def read_map_file(path: Path):
    """The SemanticMap of a --map file; MapFileError "map.json: entities[0]: no 'atom'" when it is not one."""
    from robocmd.language.semantic_map import MapError, SemanticMap

    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise MapFileError(f"{path}: cannot read it ({err.strerror if isinstance(err, OSError) else err})") from None
    try:
        return SemanticMap.from_json(text)
    except MapError as err:
        raise MapFileError(f"{path}: not a semantic map: {err}") from None


def _parse(args) -> int:
    from robocmd.inputs import read_input_lines
    from robocmd.language.results import refused
    from robocmd.parser import CommandParser

    if not args.input and not args.text:
        print("robocmd parse: give a command, or --input FILE", file=sys.stderr)
        return 2
    try:  # before loading the method: a wrong map file is the user's to fix, and says so at once
        semantic_map = read_map_file(args.map) if args.map else None
    except MapFileError as err:
        print(f"robocmd parse: --map {err}", file=sys.stderr)
        return 2
    parser = CommandParser(args.method, **_parser_options(args))
    if not args.input:
        return _parse_one(parser, " ".join(args.text), semantic_map, args)
    lines = read_input_lines(args.input)
    readable = [line for line in lines if line.error is None and not line.follow_up]
    # a JSONL line's own "map" is its map (a malformed one refuses that line only); else --map's, if any
    maps = [line.extra.get("map", semantic_map) for line in readable]
    given = maps if any(m is not None for m in maps) else None
    results = dict(zip((line.number for line in readable), parser.predict_many([line.sentence for line in readable], given)))
    rows = []
    by_id: dict[str, tuple[dict, object]] = {}  # an earlier line's id -> (its result, its map), for answers
    for line in lines:  # one output row per input line, in order
        if line.follow_up:
            result, used = _answer(parser, line, by_id, semantic_map)
            row = {**line.extra, **result}
        else:
            result = results[line.number] if line.error is None else refused(line.error)
            used = line.extra.get("map", semantic_map)
            row = {"sentence": line.sentence, **line.extra, **result}
        if "id" in line.extra:
            by_id[str(line.extra["id"])] = (result, used)
        rows.append(json.dumps(row, ensure_ascii=False, default=_map_json) + "\n")
    if args.output:
        args.output.write_text("".join(rows), encoding="utf-8")
    else:
        sys.stdout.writelines(rows)
    return 0


def _parse_one(parser, text: str, semantic_map, args) -> int:
    """One command: its command JSON (--full: the whole result); with --ask, each open question on stderr and
    its answer from stdin, until the command is settled (or cancelled, or stdin ends)."""
    result = parser.predict_many([text], None if semantic_map is None else [semantic_map])[0]
    while args.ask and result.get("clarification"):
        print(result["clarification"]["question"], file=sys.stderr)
        answer = sys.stdin.readline()
        if not answer:
            print("robocmd parse: no answer (end of input): nothing will be done", file=sys.stderr)
            return 3
        answered = parser.clarify(result, answer.strip() or " ", semantic_map)
        if answered.get("error"):
            print(f"robocmd parse: {answered['error']}", file=sys.stderr)
        result = {k: v for k, v in answered.items() if k != "error"}
    if args.full:
        print(json.dumps(result, ensure_ascii=False))
    else:
        print(canonical_text(result["command"]))
    if result.get("unable") and not result.get("clarification") and not result.get("answers"):
        print(f"robocmd parse: {statement(result['unable'])}", file=sys.stderr)  # what it cannot do, in its words
    if result.get("clarification"):
        print(f"robocmd parse: not executable until answered: {result['clarification']['question']} "
              "(--ask to answer here; --full, then robocmd clarify)", file=sys.stderr)
    return 0


def _answer(parser, line, by_id: dict, semantic_map) -> tuple[dict, object]:
    """The result of a JSONL answer line (robocmd.inputs), and the map it was grounded with."""
    from robocmd.language.results import refused

    if line.reply_to not in by_id:
        why = (f"{line.reply_to!r} is the id of no earlier line; an answer line replies to a line above it "
               f"that has that \"id\"")
        return {**refused(f"line {line.number}: reply_to {why}"), "error": f"line {line.number}: reply_to {why}"}, None
    earlier, used = by_id[line.reply_to]
    used = line.extra.get("map", used if used is not None else semantic_map)
    if used is None:
        why = f"line {line.number}: no map to ground the answer with; give the line a \"map\", or --map"
        return {**earlier, "error": why}, None
    return parser.clarify(earlier, line.answer, used), used


def _map_json(value):
    """A SemanticMap (from --map) in an output row: its JSON object."""
    return value.to_json()


def _clarify(args) -> int:
    """`robocmd clarify`: the result after an answer; exit 2 when the result or the answer is not one to take."""
    from robocmd.policy import is_reading_question, take_any_answer

    try:
        text = args.result.read_text(encoding="utf-8").strip().splitlines()
        result = json.loads(text[-1]) if text else None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        print(f"robocmd clarify: --result {args.result}: not a result (one JSON object; the last line of a "
              f"JSONL file): {err}", file=sys.stderr)
        return 2
    if args.map:
        try:
            semantic_map = read_map_file(args.map)
        except MapFileError as err:
            print(f"robocmd clarify: --map {err}", file=sys.stderr)
            return 2
    elif isinstance(result, dict) and "map" in result:
        semantic_map = result["map"]
    elif isinstance(result, dict) and is_reading_question(result):
        semantic_map = None  # which reading: the answer picks one without the map (grounding it needs the map)
    else:
        print("robocmd clarify: no map: give --map (the map the question was asked with)", file=sys.stderr)
        return 2
    answered = take_any_answer(result, " ".join(args.answer), semantic_map)
    if answered.get("error"):
        print(f"robocmd clarify: {args.result}: {answered['error']}", file=sys.stderr)
        return 2
    print(json.dumps(answered, ensure_ascii=False) if args.full else canonical_text(answered["command"]))
    if answered.get("clarification"):
        print(f"robocmd clarify: still not executable: {answered['clarification']['question']}", file=sys.stderr)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The command line's parser (tests/test_readme_commands.py parses the README's lines with it)."""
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
    compare.add_argument("--grounded", action="store_true",
                         help="exact match = frames exact and every gold atom right (predictions made with maps)")
    compare.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    compare.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples (default 2000; 1000 or more)")
    compare.add_argument("--seed", type=int, default=0, help="bootstrap seed (default 0)")
    compare.set_defaults(run=_compare)

    parse = sub.add_parser("parse", help="parse commands into the command language")
    parse.add_argument("text", nargs="*", help="the command (words may be given unquoted)")
    parse.add_argument("--method", default=DEFAULT_METHOD, choices=sorted(METHODS),
                       help=f"the method (default {DEFAULT_METHOD}: the most exact in the cross-validation)")
    parse.add_argument("--input", type=Path, help="a file, one command per line (.jsonl: one {\"sentence\": ...} "
                                               "object per line); writes one JSON line per input line")
    parse.add_argument("--map", type=Path, help="the robot's semantic map (JSON, grammars/semantic_map.schema.json): "
                                                "the command gains the atoms of its elements (grammars/groundings.md); "
                                                "an --input .jsonl line's own \"map\" takes its place for that line")
    parse.add_argument("--output", type=Path, help="where --input results go (default: standard output)")
    parse.add_argument("--params", type=Path, help="the params file whose infer.<method> settings are used "
                                                   "(default: ./params.yaml when it exists, else the library defaults)")
    parse.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="one option of infer.<method>, value as YAML (e.g. beam=16; guided: grammar.beam=16)")
    parse.add_argument("--lexicon", help="grammar_nlu and guided: the lexicon (default: the params file's "
                                         "lexicon.output, else data/lexicon.json); constrained: its parse is the "
                                         "decoder's draft (faster, the same output)")
    parse.add_argument("--base-model", help="LLM methods: base model directory (default models/base)")
    parse.add_argument("--adapter", help="LLM methods (guided too): LoRA adapter directory (default with a params "
                                         "file: the pipeline's, models/adapters/smollm2-lora)")
    parse.add_argument("--min-confidence", type=float,
                       help="below it a command becomes {\"frames\": []}, reason unsure (default: infer.<method>.min_confidence)")
    parse.add_argument("--confidence-power", type=float,
                       help="calibration: confidence = raw ** power (default: infer.<method>.confidence_power)")
    parse.add_argument("--full", action="store_true", help="one command: print the whole result (references, "
                                                       "clarification, executable), not the command alone")
    parse.add_argument("--ask", action="store_true", help="one command: print each open question on stderr and "
                                                      "read its answer from stdin (which thing, with --map: "
                                                      "robocmd.grounding.question; whether to do the rest of a "
                                                      "command the robot can do only part of: robocmd.policy)")
    parse.set_defaults(run=_parse)

    clar = sub.add_parser("clarify", help="answer a result's question: the command grounded, asked again, or cancelled")
    clar.add_argument("answer", nargs="+", help="the person's answer (\"the one on the table\", \"the second\", \"never mind\")")
    clar.add_argument("--result", type=Path, required=True,
                      help="the earlier result: a JSON object (robocmd parse --full), or a JSONL file's last line")
    clar.add_argument("--map", type=Path, help="the map the question was asked with (default: the result's own \"map\")")
    clar.add_argument("--full", action="store_true", help="print the whole result, not the command alone")
    clar.set_defaults(run=_clarify)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except (OSError, ValueError) as err:
        print(f"robocmd {args.command}: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
