"""CV stage `cv_replay` (cv/dvc.yaml): guided replayed on the CV's stored decoder replies -> metrics/cv_replay.json.

    .venv/bin/python stages/cv_replay.py                              # after dvc repro cv/dvc.yaml: writes the metrics
    .venv/bin/python stages/cv_replay.py --no-map lone_words=true     # try a grammar setting; prints, writes nothing

The decoder's reply does not depend on the grammar (the parse is only its draft; speculative decoding keeps the
greedy output), so the reply the CV stored for ``constrained`` (data/cv/<i>/predictions/constrained.jsonl: the same
decoder, adapter and options as guided's: tests/test_params_defaults.py) stands in for the model. Each fold's grammar
reads its own lexicon (data/cv/<i>/lexicon.json, counted on the other folds) and gives the map its type vocabulary,
as the stages do. Two choices are made and checked this way, in seconds instead of a CV rerun:

- ``gate``, guided's decoder gate (robocmd/decoder_gate.py, infer.guided.gate) chosen out of fold: for each fold, on
  the OTHER folds' train and dev commands (never the test split), the thresholds that answer the most commands without
  the decoder (with and without the map together) and lose at most MAX_LOSS net against guided without the gate, with
  the map and without it each; then scored on the fold's own commands. ``shipped`` is the same choice on all 590
  train and dev commands, with the ``confidence_scale`` whose pooled cross-fitted ECE is least; then, with it, each
  map setting over all 656 (right, won, lost, gated, the ECE as stages/cv_report.py computes it) and the non-commands
  answered without the decoder.
- ``guided_replay``: guided (params.yaml's grammar and gate) and grammar_nlu's own parse over the train and dev
  commands, as stored and as replayed: an unchanged grammar gives the stored figures, and a grammar or selection
  change is measured here (SETTING=VALUE: a setting of infer.guided.grammar in place of params.yaml's).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import yaml
from _cv import cv_params, fold_records
from _params import ROOT

from robocmd.config import parse_assignment
from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.decoder_gate import DecoderGate
from robocmd.evaluation.metrics import exact_match
from robocmd.evaluation.stats import expected_calibration_error
from robocmd.evaluation.thresholds import cross_fitted_powers
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.type_vocabulary import read_type_vocabulary
from robocmd.guided import GuidedMethod, side_confidence
from robocmd.language.command import EMPTY_COMMAND
from robocmd.language.confidence import calibrated
from robocmd.language.semantic_map import SemanticMap
from robocmd.nlu.grammar_nlu import load_grammar_nlu
from robocmd.nlu.lexicon import save_lexicon, training_lexicon
from robocmd.parser import CommandParser

OUTPUT = ROOT / "metrics/cv_replay.json"
CONFIDENCES = [None] + [round(0.3 + 0.05 * k, 2) for k in range(15)]   # min_confidence: off, 0.30 .. 1.00
# The grammar abstains at two levels (robocmd.nlu.trust.abstain_confidence): sure (0.9 raw, 0.76 calibrated: no action
# verb, no statement) or unsure (0.5 raw, 0.17: the shape of an imperative whose verb training lacked, which the
# decoder may know). Gating the sure ones only: 0.75; off: None.
ABSTAIN_CONFIDENCES = [None, 0.75]
MAX_LOSS = 2 / 656   # the net loss a choice may cost on the commands it is fitted on: "at most 2 of the CV's 656"
SCALES = (1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7)


class StoredReplies:
    """One fold's constrained decoder, answering with the replies the CV stored (its raw, uncalibrated confidence:
    guided's side_confidence raises it to llm_power)."""

    class options:
        draft_hint = False

    def __init__(self, rows: list[dict]):
        self.replies = {}
        for row in rows:
            kept = [a for a in row["attempts"] if a["kind"] not in ("unsure",)]
            self.replies[row.get("stripped", row["normalized"])] = {
                "output": row["output"], "command": row["command"] or EMPTY_COMMAND, "attempts": kept,
                "confidence": row.get("raw_confidence", row.get("confidence"))}

    def predict_many(self, sentences, drafts=None, notes=None):
        return [self.replies[s] for s in sentences]


def frames(command: dict | None) -> dict:
    return {"frames": (command or EMPTY_COMMAND)["frames"]}


def fold_grammar(params, fold: int, grammar: dict):
    """Fold ``fold``'s grammar_nlu: its stored lexicon, else one counted on the other folds as stages/cv_infer.py."""
    path = ROOT / f"data/cv/{fold}/lexicon.json"
    if path.exists():
        return load_grammar_nlu(path, **grammar)
    prior = yaml.safe_load((ROOT / "params.yaml").read_text())["lexicon"].get("prior_verbs")
    train, _ = fold_records(params, fold)
    with tempfile.TemporaryDirectory() as folder:
        save_lexicon(training_lexicon(train, prior and ROOT / prior), Path(folder) / "lexicon.json")
        return load_grammar_nlu(Path(folder) / "lexicon.json", **grammar)


def with_vocabulary(records: list[dict], gold: dict, nlu, with_map: bool) -> list:
    """Each command's map with the fold's type vocabulary, as the parser gives it (stages/cv_infer.py); or None."""
    maps = [SemanticMap.from_json(gold[r["id"]]["map"]) if with_map else None for r in records]
    for semantic_map in filter(None, maps):
        use_vocabulary(semantic_map, read_type_vocabulary(nlu.lexicon))
    return maps


def observations(guided: dict, test: set[str]) -> list[dict]:
    """One row per command and map setting that the decoder answered: what the gate sees, and whether each is right."""
    params = cv_params()
    rows = []
    for fold in params.folds:
        gold = {r["id"]: r for r in fold_records(params, fold)[1]}
        stored = read_jsonl(ROOT / f"data/cv/{fold}/predictions/constrained.jsonl", required=("id", "attempts"))
        stored = [s for s in stored if any(a["kind"] == "constrained" for a in s["attempts"])]
        nlu = fold_grammar(params, fold, guided["grammar"])
        method = GuidedMethod(nlu, StoredReplies(stored), guided["grammar_power"], guided["llm_power"])
        sentences = [s.get("stripped", s["normalized"]) for s in stored]
        for with_map in (True, False):
            maps = with_vocabulary(stored, gold, nlu, with_map)
            parses = nlu.predict_many(sentences, maps if with_map else None)
            answers = method.predict_many(sentences, maps if with_map else None)
            for s, parse, answer, semantic_map in zip(stored, parses, answers, maps):
                reference = gold[s["id"]]["command"]
                rows.append({"fold": fold, "id": s["id"], "test": s["id"] in test, "map": with_map,
                             "parse": parse, "map_object": semantic_map,
                             "confidence": side_confidence(parse, guided["grammar_power"]),
                             "parse_right": exact_match(frames(parse["command"]), reference),
                             "ungated_right": exact_match(frames(answer["command"]), reference),
                             "ungated_confidence": answer["confidence"]})
    return rows


def gated(row: dict, gate: DecoderGate) -> bool:
    key = (gate.min_confidence, gate.min_map_fit, gate.min_abstain_confidence)
    memo = row.setdefault("memo", {})
    if key not in memo:
        memo[key] = gate.reason(row["parse"], row["confidence"], row["map_object"]) is not None
    return memo[key]


def tally(rows: list[dict], gate: DecoderGate) -> dict:
    """Against guided without the gate: commands won and lost, gated (answered by the parse alone), right."""
    won = lost = passed = right = 0
    for row in rows:
        through = gated(row, gate)
        new = row["parse_right"] if through else row["ungated_right"]
        won += new and not row["ungated_right"]
        lost += row["ungated_right"] and not new
        passed += through
        right += new
    return {"won": won, "lost": lost, "gated": passed, "right": right, "commands": len(rows)}


def choose(rows: list[dict]) -> DecoderGate:
    """The thresholds that gate the most commands of ``rows`` and lose at most MAX_LOSS of them net, with the map and
    without it each (ties: the more won net, then the stricter confidence, then gating the sure abstentions)."""
    best, best_key = DecoderGate(enabled=True), None
    for confidence in CONFIDENCES:
        for abstain in ABSTAIN_CONFIDENCES:
            gate = DecoderGate(enabled=True, min_confidence=confidence, min_abstain_confidence=abstain)
            t = tally(rows, gate)
            settings = [[r for r in rows if r["map"] == m] for m in (True, False)]
            if any((c := tally(part, gate))["lost"] - c["won"] > MAX_LOSS * len(part) for part in settings):
                continue  # each of guided_map and guided within the loss it may cost
            key = (t["gated"], t["won"] - t["lost"], confidence or 2.0, abstain is not None)
            if best_key is None or key > best_key:
                best, best_key = gate, key
    return best


def ece(rows: list[dict], gate: DecoderGate, folds: list[int]) -> float:
    """The pooled cross-fitted ECE of guided's confidence with ``gate`` (each fold's power fitted on the others)."""
    raw, exact = [], []
    for fold in folds:
        mine = [r for r in rows if r["fold"] == fold]
        raw.append([(r["confidence"] * gate.confidence_scale if gated(r, gate) else r["ungated_confidence"]) or 0.0
                    for r in mine])
        exact.append([bool(r["parse_right"] if gated(r, gate) else r["ungated_right"]) for r in mine])
    powers = cross_fitted_powers(raw, exact)
    pairs = [(calibrated(c, p), e) for fold_raw, fold_exact, p in zip(raw, exact, powers)
             for c, e in zip(fold_raw, fold_exact)]
    return expected_calibration_error([c for c, _ in pairs], [e for _, e in pairs])


def choose_scale(rows: list[dict], gate: DecoderGate, folds: list[int]) -> DecoderGate:
    """The gate with the confidence_scale whose pooled cross-fitted ECE over ``rows`` (each map setting apart,
    summed) is the least."""
    def cost(scale):
        scaled = DecoderGate(**{**gate.__dict__, "confidence_scale": scale})
        return sum(ece([r for r in rows if r["map"] == m], scaled, folds) for m in (True, False))
    return DecoderGate(**{**gate.__dict__, "confidence_scale": min(SCALES, key=cost)})


def thresholds(gate: DecoderGate) -> dict:
    """The gate's thresholds as metrics: an unset one (None, off) is left out."""
    values = {"min_confidence": gate.min_confidence, "min_abstain_confidence": gate.min_abstain_confidence,
              "confidence_scale": gate.confidence_scale}
    return {k: v for k, v in values.items() if v is not None}


def noncommands(gate: DecoderGate, part: str) -> dict:
    """The non-commands of one part that guided answers without the decoder, with the pipeline's lexicon: those the
    parser answers before any method (a prohibition, a report, ...), those the gate passes, and the gated acted on."""
    options = yaml.safe_load((ROOT / "params.yaml").read_text())["infer"]["grammar_nlu"]
    parser = CommandParser("grammar_nlu", lexicon=str(ROOT / "data/lexicon.json"), **options)
    rows = read_jsonl(ROOT / f"data/split/noncommands_{part}.jsonl", required=("sentence",))
    before = passed = acted = 0
    for out in parser.predict_many([r["sentence"] for r in rows]):
        if not any(a["kind"] in ("grammar", "abstain", "fallback") for a in out["attempts"]) or \
                out["attempts"][0]["kind"] in ("prohibition", "abstain") and out.get("speech_act"):
            before += 1
        elif gate.reason(out, out["confidence"] or 0.0) is not None:
            passed += 1
            acted += bool(out["command"]["frames"])
    return {"noncommands": len(rows), "answered_before_the_method": before, "gated": passed, "gated_acted_on": acted}


def gate_figures(rows: list[dict]) -> dict:
    folds = sorted({r["fold"] for r in rows})
    design = [r for r in rows if not r["test"]]
    out = {"folds": {}, "out_of_fold": {"won": 0, "lost": 0, "gated": 0, "commands": 0}}
    for fold in folds:
        gate = choose([r for r in design if r["fold"] != fold])
        t = tally([r for r in design if r["fold"] == fold], gate)
        out["folds"][str(fold)] = {**thresholds(gate), **{k: t[k] for k in ("gated", "commands", "won", "lost")}}
        for key in out["out_of_fold"]:
            out["out_of_fold"][key] += t[key]
    shipped = choose_scale(design, choose(design), folds)
    out["shipped"] = thresholds(shipped)
    for with_map in (True, False):
        part = [r for r in rows if r["map"] == with_map]
        before, after = tally(part, DecoderGate()), tally(part, shipped)
        out["guided_map" if with_map else "guided"] = {
            "commands": len(part), "right_ungated": before["right"], **after,
            "ece_ungated": ece(part, DecoderGate(), folds), "ece": ece(part, shipped, folds)}
    out["noncommands"] = {part: noncommands(shipped, part) for part in ("dev", "test")}
    return out


def guided_replay(guided: dict, test: set[str], with_map: bool) -> dict:
    """guided (its gate on) and grammar_nlu's parse over the train and dev commands, as stored and as replayed."""
    params = cv_params()
    gold = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))}
    name, suffix = ("guided_map", "_map") if with_map else ("guided", "")
    counts = {"stored": 0, "replayed": 0, "grammar_nlu_stored": 0, "grammar_nlu_replayed": 0,
              "commands": sum(1 for r in gold if r not in test)}
    for fold in params.folds:
        predictions = ROOT / f"data/cv/{fold}/predictions"
        rows = {r["id"]: r for r in read_jsonl(predictions / f"{name}.jsonl", required=("id",))}
        stored_nlu = {r["id"]: r["command"] for r in read_jsonl(predictions / f"grammar_nlu{suffix}.jsonl",
                                                                 required=("id",))}
        replies = read_jsonl(predictions / "constrained.jsonl", required=("id", "attempts"))
        nlu = load_grammar_nlu(ROOT / f"data/cv/{fold}/lexicon.json", **guided["grammar"])
        method = GuidedMethod(nlu, StoredReplies(replies), guided["grammar_power"], guided["llm_power"],
                              DecoderGate.of(guided["gate"]))
        sentences = [r.get("stripped", r["normalized"]) for r in replies]
        maps = with_vocabulary(replies, gold, nlu, with_map) if with_map else None
        for reply, new, parse in zip(replies, method.predict_many(sentences, maps), nlu.predict_many(sentences, maps)):
            if reply["id"] in test:
                continue
            reference = gold[reply["id"]]["command"]
            counts["stored"] += exact_match(frames(rows[reply["id"]]["command"]), reference)
            counts["replayed"] += exact_match(frames(new["command"]), reference)
            counts["grammar_nlu_stored"] += exact_match(frames(stored_nlu[reply["id"]]), reference)
            counts["grammar_nlu_replayed"] += exact_match(frames(parse["command"]), reference)
    return {name: counts}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="*", metavar="SETTING=VALUE", help="a grammar setting to try (prints only)")
    ap.add_argument("--no-map", action="store_true", help="with settings: guided without the map")
    args = ap.parse_args(argv)
    guided = yaml.safe_load((ROOT / "params.yaml").read_text())["infer"]["guided"]
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    if args.settings:  # attach_weight=1.0 lone_words=true pool_prepositions=Path
        for setting in args.settings:
            key, value = parse_assignment(setting, "cv_replay")
            guided["grammar"][key] = str(value).split(",") if key == "pool_prepositions" and not isinstance(value, list) \
                else value
        print(guided_replay(guided, test, not args.no_map))
        return
    figures = {"gate": gate_figures(observations(guided, test)),
               "guided_replay": {**guided_replay(guided, test, True), **guided_replay(guided, test, False)}}
    write_json(OUTPUT, figures)
    shipped, replay = figures["gate"]["shipped"], figures["guided_replay"]
    print(f"cv_replay: shipped gate {shipped}; guided_map stored {replay['guided_map']['stored']}, replayed "
          f"{replay['guided_map']['replayed']} of {replay['guided_map']['commands']} -> {OUTPUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
