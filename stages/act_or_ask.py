"""DVC stage `act_or_ask` (cv/dvc.yaml): the shipped policy on dev and test, run as a robot integrator runs it.

``CommandParser.from_params("guided")`` with params.yaml's settings: the policy on (trust.policy.guided) and the
verifier the CV shipped (models/verifier.json). Each command of the dev and test splits is parsed with its map; the
non-commands' dev and test parts (prohibitions among them) without one. Per split (metrics/act_or_ask.json):
- commands: acted on, right among acted (frames exact), grounded-right among acted (every gold atom named too),
  help rate (asked to confirm, to choose, or to say it again), the right reading acted on or offered;
- non-commands: the share acted on, and the share asked about (a reading question of the policy): both should be 0;
- the verifier's time: its p50 per command beside guided's own p50, one command at a time, in this one run (CPU
  named), on the first TIMED test commands.
"""

from __future__ import annotations

import statistics
import time

from _params import PARAMS, ROOT
from _trust import frames_exact

from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.evaluation.metrics import grounded_exact_match
from robocmd.evaluation.scoring import grounded_reference
from robocmd.machine import machine_info
from robocmd.parser import CommandParser

TIMED = 24
ASKED = ("choose", "confirm", "repeat")


def command_figures(records: list[dict], results: list[dict]) -> dict:
    """The figures of one split's commands (module docstring)."""
    acted, right, grounded, helped, success = 0, 0, [], 0, 0
    for record, result in zip(records, results):
        command, gold = result["command"], record["command"]
        verdict = result.get("policy")
        if verdict == "act" and command["frames"]:
            acted += 1
            ok = frames_exact(command, gold)
            right += ok
            success += ok
            reference = grounded_reference(record)
            if reference.get("groundings"):
                grounded.append(grounded_exact_match(command, reference))
        elif verdict in ASKED:
            helped += 1
            shown = (result.get("clarification") or {}).get("readings") or []
            success += any(frames_exact(r["command"], gold) for r in shown)
    n = len(records)
    return {"commands": n, "acted": acted, "acted_rate": round(acted / n, 4),
            "acted_right": round(right / acted, 4) if acted else None,
            "acted_right_grounded": round(sum(grounded) / len(grounded), 4) if grounded else None,
            "help_rate": round(helped / n, 4), "success": round(success / n, 4)}


def noncommand_figures(records: list[dict], results: list[dict]) -> dict:
    prohibitions = [r for rec, r in zip(records, results) if rec.get("category") == "prohibition"]
    asked = [r for r in results if r.get("policy") in ASKED]
    acted = [r for r in results if r.get("policy") == "act"]
    return {"commands": len(records), "acted": len(acted), "asked": len(asked),
            "prohibitions": len(prohibitions),
            "prohibitions_asked": sum(r.get("policy") in ASKED for r in prohibitions),
            "prohibitions_acted": sum(r.get("policy") == "act" for r in prohibitions)}


def timing(parser: CommandParser, records: list[dict]) -> dict:
    """guided's p50 per command (policy and verifier included) and the verifier's own, one command at a time."""
    whole, verifier = [], []
    for record in records[:TIMED]:
        started = time.perf_counter()
        result = parser.predict_many([record["sentence"]], [record.get("map")])[0]
        whole.append(time.perf_counter() - started)
        started = time.perf_counter()
        parser.verifier.score(result)
        verifier.append(time.perf_counter() - started)
    return {"commands": len(whole), "cpu": machine_info()["cpu_model"],
            "guided_p50_ms": round(1000 * statistics.median(whole), 2),
            "verifier_p50_ms": round(1000 * statistics.median(verifier), 3)}


def main() -> None:
    parser = CommandParser.from_params("guided", PARAMS, strict=True)
    if not parser.policy.active:
        raise SystemExit("act_or_ask: trust.policy.guided is off in params.yaml; this stage measures the policy on")
    report = {"policy": {**vars(parser.policy), "verifier": parser.policy.verifier and "models/verifier.json"}}
    for split in ("dev", "test"):
        records = read_jsonl(ROOT / f"data/split/{split}.jsonl", required=("id", "sentence", "command"))
        results = parser.predict_many([r["sentence"] for r in records], [r.get("map") for r in records])
        report[split] = command_figures(records, results)
        others = read_jsonl(ROOT / f"data/split/noncommands_{split}.jsonl", required=("id", "sentence"))
        report[f"noncommands_{split}"] = noncommand_figures(others, parser.predict_many([r["sentence"] for r in others]))
        print(f"act_or_ask {split}: {report[split]}; non-commands {report[f'noncommands_{split}']}", flush=True)
    if parser.verifier is not None:
        report["time"] = timing(parser, read_jsonl(ROOT / "data/split/test.jsonl"))
        print(f"act_or_ask time: {report['time']}", flush=True)
    write_json(ROOT / "metrics/act_or_ask.json", report)


if __name__ == "__main__":
    main()
