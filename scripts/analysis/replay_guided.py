"""Replay guided (with the map, or --no-map without) on the CV's folds with today's grammar and the decoder replies the CV stored.

    .venv/bin/python scripts/analysis/replay_guided.py [--no-map] [SETTING=VALUE ...]   # after dvc repro cv/dvc.yaml

SETTING=VALUE: a grammar setting of infer.guided.grammar to try in place of params.yaml's (lone_words=true).

A change to the grammar side (robocmd/nlu) moves guided's answers only through the grammar's parse and its
confidence: the decoder's reply is the same (the parse is only its draft, and speculative decoding keeps the
greedy output), so the reply the CV stored for ``constrained`` (data/cv/<i>/predictions/constrained.jsonl: the same
decoder, adapter and options as guided's, which the decoder gate leaves without a reply where the grammar stands
alone) stands in for the model, as in scripts/analysis/replay_gate.py. Each fold's grammar reads its own lexicon
(data/cv/<i>/lexicon.json, counted on the other folds) and gives the map its type vocabulary, as the stages do; guided
runs with params.yaml's decoder gate. Prints, over the train and dev commands (out of fold), how many guided_map and
grammar_nlu's own parse get right, as stored and as replayed, and the commands that moved; the replay of an unchanged
grammar gives the stored guided figures.
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml
from replay_gate import StoredReplies, frames  # the same stand-in for the decoder (scripts/analysis/)

from robocmd.corpus.jsonl import read_jsonl
from robocmd.decoder_gate import DecoderGate
from robocmd.evaluation.metrics import exact_match
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.type_vocabulary import read_type_vocabulary
from robocmd.guided import GuidedMethod
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import load_grammar_nlu

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    guided = params["infer"]["guided"]
    with_map = "--no-map" not in sys.argv
    name = "guided_map" if with_map else "guided"
    for setting in [a for a in sys.argv[1:] if a != "--no-map"]:  # grammar settings to try: attach_weight=1.0 lone_words=true pool_prepositions=Path
        key, value = setting.split("=")
        guided["grammar"][key] = yaml.safe_load(value) if key != "pool_prepositions" else value.split(",")
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    gold = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))}
    counts = {f"{name} stored": 0, f"{name} replayed": 0, f"grammar_nlu{name[6:]} stored": 0,
              f"grammar_nlu{name[6:]} replayed": 0}
    changed = []
    for fold in params["cv"]["folds"]:
        rows = {r["id"]: r for r in read_jsonl(ROOT / f"data/cv/{fold}/predictions/{name}.jsonl", required=("id",))}
        stored_nlu = {r["id"]: r["command"] for r in read_jsonl(ROOT / f"data/cv/{fold}/predictions/grammar_nlu{name[6:]}.jsonl",
                                                                required=("id",))}
        replies = read_jsonl(ROOT / f"data/cv/{fold}/predictions/constrained.jsonl", required=("id", "attempts"))
        nlu = load_grammar_nlu(ROOT / f"data/cv/{fold}/lexicon.json", **guided["grammar"])
        method = GuidedMethod(nlu, StoredReplies(replies), guided["grammar_power"], guided["llm_power"],
                              DecoderGate.of(guided["gate"]))
        sentences = [r.get("stripped", r["normalized"]) for r in replies]
        maps = [SemanticMap.from_json(gold[r["id"]]["map"]) if with_map else None for r in replies]
        for semantic_map in filter(None, maps):  # the fold's type vocabulary, as the parser gives it (stages/cv_infer.py)
            use_vocabulary(semantic_map, read_type_vocabulary(nlu.lexicon))
        replayed = method.predict_many(sentences, maps if with_map else None)
        parses = nlu.predict_many(sentences, maps if with_map else None)
        for reply, new, parse in zip(replies, replayed, parses):
            row = rows[reply["id"]]
            if row["id"] in test:
                continue
            reference = gold[row["id"]]["command"]
            old_right = exact_match(frames(row["command"]), reference)
            new_right = exact_match(frames(new["command"]), reference)
            counts[f"{name} stored"] += old_right
            counts[f"{name} replayed"] += new_right
            counts[f"grammar_nlu{name[6:]} stored"] += exact_match(frames(stored_nlu[row["id"]]), reference)
            counts[f"grammar_nlu{name[6:]} replayed"] += exact_match(frames(parse["command"]), reference)
            if old_right != new_right:
                changed.append((row["id"], "won" if new_right else "lost", row["sentence"]))
        print(f"fold {fold} replayed", file=sys.stderr, flush=True)
    total = sum(1 for r in gold if r not in test)
    for name, right in counts.items():
        print(f"{name}: {right} of {total}")
    for cid, how, sentence in changed:
        print(f"  {how} {cid}: {sentence}")


if __name__ == "__main__":
    main()
