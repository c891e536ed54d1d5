"""Calibration of the two confidences an LLM method can report, on TRAINING commands (never test).

    python scripts/analysis/confidence_ece.py --adapter models/adapters/smollm2-lora --methods constrained,hybrid

Per method, every command is parsed once; each result's attempts carry ``p_sequence`` (the
probability of the whole reply) and ``p_min_token`` (that of its least likely free token),
of the reply the method used. A command counts as correct when its command equals the gold
one exactly. Prints, per confidence, the expected calibration error over ``--bins`` equal-width
bins (sum over bins of |accuracy - mean confidence| x share of commands; target <= 0.10), the
AUROC of confidence for correct vs wrong, and the accuracy. A model trained on these commands
is more sure of them than of new ones, so the dev split is the place for the final threshold.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from robocmd import config
from robocmd.corpus.jsonl import read_jsonl
from robocmd.parser import CommandParser


def ece(pairs: list[tuple[float, bool]], bins: int) -> float:
    """Expected calibration error. Example: [(0.9, True), (0.9, False)] in one bin: |0.5 - 0.9| = 0.4."""
    total = 0.0
    for b in range(bins):
        inside = [(p, ok) for p, ok in pairs if b / bins <= p < (b + 1) / bins or (b == bins - 1 and p == 1.0)]
        if inside:
            accuracy = sum(ok for _, ok in inside) / len(inside)
            total += abs(accuracy - sum(p for p, _ in inside) / len(inside)) * len(inside) / len(pairs)
    return total


def auroc(pairs: list[tuple[float, bool]]) -> float:
    """P(a correct command's confidence > a wrong one's), ties half."""
    good = [p for p, ok in pairs if ok]
    bad = [p for p, ok in pairs if not ok]
    if not good or not bad:
        return float("nan")
    return sum((g > b) + 0.5 * (g == b) for g in good for b in bad) / (len(good) * len(bad))


def used_attempt(result: dict) -> dict | None:
    kinds = [a for a in result["attempts"] if a.get("kind") in ("prompt", "feedback", "constrained")]
    return kinds[-1] if kinds and result["attempts"][-1].get("kind") != "fallback" else None


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adapter", required=True)
    ap.add_argument("--methods", default="constrained,hybrid")
    ap.add_argument("--input", type=Path, default=Path("data/split/train.jsonl"))
    ap.add_argument("--n", type=int, default=None)
    ap.add_argument("--bins", type=int, default=10)
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    args = ap.parse_args(argv)

    params = config.load(args.params)
    records = list(read_jsonl(args.input, required=("sentence", "command")))[:args.n]
    for method in args.methods.split(","):
        parser = CommandParser(method, **{**config.parser_options(method, params), "adapter": args.adapter, "progress": False})
        results = parser.predict_many([r["sentence"] for r in records])
        out = {"method": method, "commands": len(records)}
        for key in ("p_sequence", "p_min_token"):
            pairs = []
            for record, result in zip(records, results):
                attempt = used_attempt(result)
                pairs.append((attempt[key] if attempt else 0.0, attempt is not None and result["command"] == record["command"]))
            out[key] = {"ece": round(ece(pairs, args.bins), 4), "auroc": round(auroc(pairs), 4),
                        "mean": round(sum(p for p, _ in pairs) / len(pairs), 4)}
        out["accuracy"] = round(sum(r["command"] == rec["command"] for r, rec in zip(results, records)) / len(records), 4)
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
