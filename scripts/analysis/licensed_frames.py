"""Decode the CV's folds with `constrained` naming only the frames that the fold's lexicon licenses, and replay guided.

    .venv/bin/python scripts/analysis/licensed_frames.py [--folds 0 1 ...]   # after dvc repro cv/dvc.yaml

The design it measures (``infer.constrained.frames_lexicon``): the decoder's per-command grammar names only the frames
that the verbs of grammar_nlu's lexicon found in the command evoke (robocmd.nlu.lexicon.licensed_frames; every frame
when none is found). Each fold decodes its own commands with its own adapter (models/cv/<i>/adapter) and its own
lexicon (data/cv/<i>/lexicon.json, counted on the other folds), with each command's map as the CV's `constrained_map`
does; the replies then go through
guided's selection (robocmd.guided) with the fold's grammar. Prints, over the train and dev commands (out of fold),
how many `constrained_map` and `guided_map` get right as stored and with licensed frames, and each command that moved.
The replies are written to data/analysis/licensed_frames/<i>.jsonl (untracked).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from robocmd.corpus.jsonl import read_jsonl, write_jsonl
from robocmd.evaluation.metrics import exact_match
from robocmd.guided import GuidedMethod
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import load_grammar_nlu
from robocmd.parser import CommandParser

ROOT = Path(__file__).resolve().parents[2]


def frames(command: dict) -> dict:
    return {"frames": command["frames"]}


class Replies:
    """guided's decoder side, answering with replies decoded before (GuidedMethod reads options.draft_hint)."""

    class options:  # noqa: N801
        draft_hint = False

    def __init__(self, by_sentence: dict[str, dict]):
        self.by_sentence = by_sentence

    def predict_many(self, sentences, drafts=None, notes=None):
        return [self.by_sentence[s] for s in sentences]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--folds", type=int, nargs="*")
    ap.add_argument("--all-frames", action="store_true", help="no licensing: must reproduce the stored figures")
    args = ap.parse_args()
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    guided = params["infer"]["guided"]
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    gold = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))}
    counts = dict.fromkeys(["constrained_map stored", "constrained_map licensed", "guided_map stored",
                            "guided_map licensed", "commands"], 0)
    moved = []
    out = ROOT / "data/analysis/licensed_frames"
    for fold in args.folds if args.folds is not None else params["cv"]["folds"]:
        lexicon_path = ROOT / f"data/cv/{fold}/lexicon.json"
        stored = {name: {r["id"]: r for r in read_jsonl(ROOT / f"data/cv/{fold}/predictions/{name}.jsonl",
                                                        required=("id", "command"))}
                  for name in ("constrained_map", "guided_map")}
        ids = list(stored["constrained_map"])
        sentences = [gold[i]["sentence"] for i in ids]
        maps = [gold[i].get("map") for i in ids]
        licensing = {} if args.all_frames else {"frames_lexicon": str(lexicon_path)}
        parser = CommandParser("constrained", strict=True, **{**params["infer"]["constrained"], **licensing,
                                                               "adapter": str(ROOT / f"models/cv/{fold}/adapter")})
        results = parser.predict_many(sentences, maps)
        write_jsonl(out / f"{fold}.jsonl", [{"id": i, **r} for i, r in zip(ids, results)])
        # guided: its selection over the fold's grammar (with the map) and these replies, as the parser gives them
        nlu = load_grammar_nlu(lexicon_path, **guided["grammar"])
        stripped = [stored["guided_map"][i].get("stripped", stored["guided_map"][i]["normalized"]) for i in ids]
        # the decoder as guided calls it: on the stripped words, its own confidence (guided calibrates it)
        reply_of = dict(zip(stripped, parser.method.predict_many(stripped)))
        method = GuidedMethod(nlu, Replies(reply_of), guided["grammar_power"], guided["llm_power"])
        selected = method.predict_many(stripped, [SemanticMap.from_json(m) if m else None for m in maps])
        for i, r, g in zip(ids, results, selected):
            if i in test:
                continue
            ref = gold[i]["command"]
            row = {name: exact_match(frames(stored[name][i]["command"]), ref) for name in stored}
            new = {"constrained_map": exact_match(frames(r["command"]), ref), "guided_map": exact_match(frames(g["command"]), ref)}
            counts["commands"] += 1
            for name in stored:
                counts[f"{name} stored"] += row[name]
                counts[f"{name} licensed"] += new[name]
                if row[name] != new[name]:
                    moved.append((name, "won" if new[name] else "lost", i, gold[i]["sentence"]))
        print(f"fold {fold}: {counts}", flush=True)
    for name, how, i, sentence in moved:
        print(f"  {name} {how} {i}: {sentence}")


if __name__ == "__main__":
    main()
