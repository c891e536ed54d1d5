"""guided with the robot's map: the two selection designs compared on dev (docs/grounding.md).

    python scripts/analysis/eval_map_designs.py              # dev (59 commands), after `dvc repro`

The decoder's answers do not depend on the map (it reads the words alone; the map only changes grammar_nlu's
parse, which is the decoder's draft: speed, not output), so they are read from the pipeline's guided dev
predictions, and only grammar_nlu is rerun, with each command's map. The designs:
- "confidence": the calibrated confidences decide, as without a map (grammar_nlu's parse now with the map);
- "map fit" (shipped): when the two answers differ, the one the map bears out better (robocmd.grounding.map_fit.MapFit)
  wins, and the confidences decide a tie.
Reads data/split/dev.jsonl, data/lexicon.json and data/predictions/guided/dev.jsonl; never the test split.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # scripts/analysis/X.py -> the repository root

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import exact_match
from robocmd.guided import GuidedMethod
from robocmd.language.command import EMPTY_COMMAND, validate
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import load_grammar_nlu


def frames(command: dict | None) -> dict | None:
    return None if command is None else {"frames": command["frames"]}


def stored_reply(said: dict, select: dict) -> dict:
    """The decoder's answer as guided saw it, rebuilt from the stored trace; its confidence is already on the
    calibrated scale (the select attempt's), hence llm_power 1 below."""
    decoded = next(a for a in said["attempts"] if a["kind"] == "constrained")
    command = validate(decoded["output"]) if decoded["output"] else EMPTY_COMMAND
    return {"output": decoded["output"], "command": command, "attempts": [decoded],
            "confidence": select["confidences"]["constrained"]}


def main() -> int:
    dev = read_jsonl(ROOT / "data/split/dev.jsonl", required=("id", "sentence", "command"))
    stored = {p["id"]: p for p in read_jsonl(ROOT / "data/predictions/guided/dev.jsonl", required=("id", "attempts"))}
    settings = config.section(config.load(ROOT / config.PARAMS_FILE), "infer.guided")
    nlu = load_grammar_nlu(str(ROOT / "data/lexicon.json"), **settings["grammar"])
    guided = GuidedMethod(nlu, None, settings["grammar_power"], 1.0)  # the shipped selection rule, GuidedMethod._select
    right = {"no map": 0, "confidence": 0, "map fit": 0}
    for record in dev:
        said = stored[record["id"]]
        gold = record["command"]
        right["no map"] += exact_match(frames(said["command"]), gold)
        select = next((a for a in said["attempts"] if a["kind"] == "select"), None)
        if select is None:  # refused before the method (speech act, input): the same answer with a map
            right["confidence"] += exact_match(frames(said["command"]), gold)
            right["map fit"] += exact_match(frames(said["command"]), gold)
            continue
        # the sentence as the method saw it (after normalizing and stripping added words), with the map
        semantic_map = SemanticMap.from_json(record["map"]) if record.get("map") else None
        parse = nlu.predict_many([said.get("stripped", said["normalized"])], [semantic_map])[0]
        reply = stored_reply(said, select)
        right["confidence"] += exact_match(frames(guided._select(parse, reply)["command"]), gold)
        right["map fit"] += exact_match(frames(guided._select(parse, reply, semantic_map)["command"]), gold)
    for design, n in right.items():
        print(f"guided, {design:10}: dev EM {n}/{len(dev)} = {n / len(dev):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
