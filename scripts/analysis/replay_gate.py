"""Choose guided's decoder gate (robocmd/decoder_gate.py) out of fold, by replaying guided on the CV's stored replies.

    .venv/bin/python scripts/analysis/replay_gate.py            # after dvc repro cv/dvc.yaml
    .venv/bin/python scripts/analysis/replay_gate.py --replies data/cv_replies   # replies stored elsewhere: DIR/<fold>.jsonl

The gate decides from the grammar's side alone, and the decoder's reply does not depend on the grammar (the parse is
only its draft; speculative decoding keeps the greedy output), so the CV's stored replies of ``constrained`` (the same
decoder, adapter and options as guided's: tests/test_params_defaults.py) stand in for the model. Each fold's grammar
reads its own lexicon (data/cv/<i>/lexicon.json, counted on the other folds). For every command, with and without its
map: the grammar's parse, guided's answer without the gate, and what the gate sees.

The choice: for each fold, on the OTHER folds' train and dev commands (never the test split), the thresholds that
answer the most commands without the decoder (with and without the map together) and lose at most 2 in 656 net
against guided without the gate, with the map and without it each (MAX_LOSS); then scored on the fold's own commands. The shipped values (params.yaml infer.guided.gate) are
the same choice on all 590 train and dev commands, with the ``confidence_scale`` whose pooled cross-fitted ECE is
least. Prints each fold, the pooled result over the 656 and over the
590, and the pooled cross-fitted ECE of guided's confidence with the gate (as stages/cv_report.py computes it).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "stages"))

from _cv import cv_params, fold_records  # noqa: E402

from robocmd.corpus.jsonl import read_jsonl  # noqa: E402
from robocmd.decoder_gate import DecoderGate  # noqa: E402
from robocmd.evaluation.metrics import exact_match  # noqa: E402
from robocmd.evaluation.stats import expected_calibration_error  # noqa: E402
from robocmd.evaluation.thresholds import cross_fitted_powers  # noqa: E402
from robocmd.grounding.map_index import use_vocabulary  # noqa: E402
from robocmd.grounding.type_vocabulary import read_type_vocabulary  # noqa: E402
from robocmd.guided import GuidedMethod, side_confidence  # noqa: E402
from robocmd.language.command import EMPTY_COMMAND  # noqa: E402
from robocmd.language.confidence import calibrated  # noqa: E402
from robocmd.language.semantic_map import SemanticMap  # noqa: E402
from robocmd.nlu.grammar_nlu import load_grammar_nlu  # noqa: E402
from robocmd.nlu.lexicon import save_lexicon, training_lexicon  # noqa: E402

CONFIDENCES = [None] + [round(0.3 + 0.05 * k, 2) for k in range(15)]   # min_confidence: off, 0.30 .. 1.00
# The grammar abstains at two levels (robocmd.nlu.trust.abstain_confidence): sure (0.9 raw, 0.76 calibrated: no action
# verb, no statement) or unsure (0.5 raw, 0.17: the shape of an imperative whose verb training lacked, which the
# decoder may know). Gating the sure ones only: 0.75; off: None.
ABSTAIN_CONFIDENCES = [None, 0.75]
# The net loss a choice may cost on the commands it is fitted on: the "at most 2 of the CV's 656".
MAX_LOSS = 2 / 656


class StoredReplies:
    """One fold's constrained decoder, answering with the replies the CV stored (its raw, uncalibrated confidence:
    guided's side_confidence raises it to llm_power)."""

    class options:  # noqa: N801 -- GuidedMethod reads decoder.options.draft_hint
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


def fold_lexicon(params, fold: int, grammar: dict):
    path = ROOT / f"data/cv/{fold}/lexicon.json"
    if path.exists():
        return load_grammar_nlu(path, **grammar)
    import tempfile

    prior = yaml.safe_load((ROOT / "params.yaml").read_text())["lexicon"].get("prior_verbs")
    train, _ = fold_records(params, fold)
    with tempfile.TemporaryDirectory() as folder:  # counted and written as stages/cv_infer.py does
        save_lexicon(training_lexicon(train, prior and ROOT / prior), Path(folder) / "lexicon.json")
        return load_grammar_nlu(Path(folder) / "lexicon.json", **grammar)


def observations(replies_dir: Path | None, folds: list[int] | None = None) -> list[dict]:
    """One row per command and map setting: what the gate sees, and whether each answer is right."""
    params = cv_params()
    guided = yaml.safe_load((ROOT / "params.yaml").read_text())["infer"]["guided"]
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    rows = []
    for fold in folds or params.folds:
        _, records = fold_records(params, fold)
        gold = {r["id"]: r for r in records}
        stored = read_jsonl(replies_dir / f"{fold}.jsonl" if replies_dir else
                            ROOT / f"data/cv/{fold}/predictions/constrained.jsonl", required=("id", "attempts"))
        stored = [s for s in stored if any(a["kind"] == "constrained" for a in s["attempts"])]
        nlu = fold_lexicon(params, fold, guided["grammar"])
        method = GuidedMethod(nlu, StoredReplies(stored), guided["grammar_power"], guided["llm_power"])
        sentences = [s.get("stripped", s["normalized"]) for s in stored]
        for with_map in (True, False):
            maps = [SemanticMap.from_json(gold[s["id"]]["map"]) if with_map else None for s in stored]
            for semantic_map in filter(None, maps):  # the fold's type vocabulary, as the parser gives it (stages/cv_infer.py)
                use_vocabulary(semantic_map, read_type_vocabulary(nlu.lexicon))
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
        print(f"fold {fold}: {len(stored)} commands replayed", file=sys.stderr, flush=True)
    return rows


def gated(row: dict, gate: DecoderGate) -> bool:
    key = (gate.min_confidence, gate.min_map_fit, gate.min_abstain_confidence)
    memo = row.setdefault("memo", {})
    if key not in memo:
        memo[key] = gate.reason(row["parse"], row["confidence"], row["map_object"]) is not None
    return memo[key]


def tally(rows: list[dict], gate: DecoderGate) -> dict:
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
    without it each (ties: the fewer lost, then the stricter confidence, then gating the sure abstentions)."""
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


SCALES = (1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7)


def choose_scale(rows: list[dict], gate: DecoderGate, folds: list[int]) -> DecoderGate:
    """The gate with the confidence_scale whose pooled cross-fitted ECE over ``rows`` (each map setting apart, summed)
    is the least."""
    def cost(scale):
        scaled = DecoderGate(**{**gate.__dict__, "confidence_scale": scale})
        return sum(ece([r for r in rows if r["map"] == m], scaled, folds) for m in (True, False))
    return DecoderGate(**{**gate.__dict__, "confidence_scale": min(SCALES, key=cost)})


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


def noncommands(gate: DecoderGate, part: str) -> dict:
    """The non-commands of one part (data/split/noncommands_<part>.jsonl) that guided answers without the decoder:
    those the parser answers before any method (a prohibition, a report, ...) and those the gate passes, with the
    pipeline's lexicon (counted on the train split); and how many of the gated ones would be acted on."""
    from robocmd.parser import CommandParser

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
    return {"part": part, "non-commands": len(rows), "answered before the method": before, "gated": passed,
            "without the decoder": round((before + passed) / len(rows), 3), "gated and acted on": acted}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replies", type=Path, help="a folder of <fold>.jsonl constrained replies (default: the CV's)")
    ap.add_argument("--folds", help="the folds to replay, e.g. 0,1 (default: cv.folds)")
    args = ap.parse_args(argv)
    rows = observations(args.replies, [int(f) for f in args.folds.split(",")] if args.folds else None)
    folds = sorted({r["fold"] for r in rows})
    design = [r for r in rows if not r["test"]]
    print("fold | chosen min_confidence, min_abstain_confidence | held-out fold (train+dev, map and no map): "
          "gated, won, lost")
    total = {"won": 0, "lost": 0, "gated": 0, "commands": 0}
    for fold in folds:
        gate = choose([r for r in design if r["fold"] != fold])
        t = tally([r for r in design if r["fold"] == fold], gate)
        for key in total:
            total[key] += t[key]
        print(f"{fold} | {gate.min_confidence}, {gate.min_abstain_confidence} | {t['gated']} of {t['commands']}, "
              f"+{t['won']} -{t['lost']}")
    print(f"out of fold, 590 x 2: gated {total['gated']} of {total['commands']} "
          f"({total['gated'] / total['commands']:.3f}), won {total['won']}, lost {total['lost']}")
    shipped = choose_scale(design, choose(design), folds)
    print(f"shipped (all 590): min_confidence {shipped.min_confidence}, "
          f"min_abstain_confidence {shipped.min_abstain_confidence}, confidence_scale {shipped.confidence_scale}")
    for with_map in (True, False):
        name = "guided_map" if with_map else "guided"
        part = [r for r in rows if r["map"] == with_map]
        before, after = tally(part, DecoderGate()), tally(part, shipped)
        print(f"{name}, all {len(part)} commands: right {before['right']} -> {after['right']} "
              f"({after['right'] / len(part):.4f}; +{after['won']} -{after['lost']}), gated {after['gated']} "
              f"({after['gated'] / len(part):.3f}); cross-fitted ECE {ece(part, DecoderGate(), folds):.4f} -> "
              f"{ece(part, shipped, folds):.4f}")
        for r in part:
            through = gated(r, shipped)
            if not through:
                continue
            if r["parse_right"] != r["ungated_right"]:
                print(f"  {'won' if r['parse_right'] else 'lost'} {r['id']} (fold {r['fold']}"
                      f"{', test' if r['test'] else ''}): {r['parse']['output']}")
    for part in ("dev", "test"):
        print(noncommands(shipped, part))


if __name__ == "__main__":
    main()
