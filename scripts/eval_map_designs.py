"""guided with the robot's map: the two selection designs compared on dev (the README, "Grounded commands").

    python scripts/eval_map_designs.py              # dev (59 commands), after `dvc repro`

The decoder's answers do not depend on the map (it reads the words alone; the map only changes grammar_nlu's
parse, which is the decoder's draft: speed, not output), so they are read from the pipeline's guided dev
predictions, and only grammar_nlu is rerun, with each command's map. The designs:
- "confidence": the calibrated confidences decide, as without a map (grammar_nlu's parse now with the map);
- "map fit" (shipped): when the two answers differ, the one the map bears out better (robocmd.nlu_map.MapFit)
  wins, and the confidences decide a tie.
Reads data/split/dev.jsonl, data/lexicon.json and data/predictions/guided/dev.jsonl; never the test split.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "stages")]

from infer import build_parser  # noqa: E402

from robocmd import config  # noqa: E402
from robocmd.command import validate  # noqa: E402
from robocmd.jsonl import read_jsonl  # noqa: E402
from robocmd.metrics import exact_match  # noqa: E402
from robocmd.nlu_map import MapFit  # noqa: E402


def frames(command: dict | None) -> dict | None:
    return None if command is None else {"frames": command["frames"]}


def main() -> int:
    dev = read_jsonl(ROOT / "data/split/dev.jsonl", required=("id", "sentence", "command"))
    stored = {p["id"]: p for p in read_jsonl(ROOT / "data/predictions/guided/dev.jsonl", required=("id", "attempts"))}
    grammar_power = config.section(config.load(ROOT / config.PARAMS_FILE), "infer.guided")["grammar_power"]
    nlu = build_parser("grammar_nlu", ["lexicon=data/lexicon.json"])
    parses = nlu.predict_many([r["sentence"] for r in dev], [r.get("map") for r in dev])
    right = {"no map": 0, "confidence": 0, "map fit": 0}
    for record, parse in zip(dev, parses):
        said = stored[record["id"]]
        select = next((a for a in said["attempts"] if a["kind"] == "select"), None)
        gold = record["command"]
        right["no map"] += exact_match(frames(said["command"]), gold)
        if select is None:  # refused before the method (speech act, input): the same answer with a map
            right["confidence"] += exact_match(frames(said["command"]), gold)
            right["map fit"] += exact_match(frames(said["command"]), gold)
            continue
        decoded = next(a for a in said["attempts"] if a["kind"] == "constrained")
        reply = validate(decoded["output"]) if decoded["output"] else None
        grammar = parse["command"] if parse["command"]["frames"] else None
        grammar_conf = parse.get("raw_confidence", parse["confidence"]) ** grammar_power if grammar else 0.0
        by_confidence = grammar if grammar_conf > select["confidences"]["constrained"] else reply
        by_fit = by_confidence
        if record.get("map") and grammar and reply and grammar["frames"] != reply["frames"]:
            fit = MapFit(record["map"])
            if fit(grammar) != fit(reply):
                by_fit = grammar if fit(grammar) > fit(reply) else reply
        right["confidence"] += exact_match(frames(by_confidence), gold)
        right["map fit"] += exact_match(frames(by_fit), gold)
    for design, n in right.items():
        print(f"guided, {design:10}: dev EM {n}/{len(dev)} = {n / len(dev):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
