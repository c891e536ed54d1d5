"""Check that the guided method's draft (the grammar's parse, speculative decoding) changes nothing but speed.

    PYTHONPATH=. python scripts/check_draft_hint.py                       # all 656 HuRIC commands, batched
    PYTHONPATH=. python scripts/check_draft_hint.py --n 60 --batch-size 1 # one command at a time, as a robot asks

Both runs decode the same commands greedily with the guided adapter (params.yaml ``infer.guided``, then
``--set KEY=VALUE``), once with ``draft_hint`` and once without. Prints the count of token-identical outputs,
the forward passes and the seconds of each run, and the first differences. As with fast-forward, the two can
differ only by float rounding: a pass over many tokens rounds differently from one-token passes.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import yaml

import robocmd.generate as generate_module
from robocmd.guided import load_guided
from robocmd.jsonl import read_jsonl
from robocmd.normalize import normalize

PARSER_OPTIONS = ("min_confidence", "confidence_power")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adapter", default="models/adapters/smollm2-guided")
    ap.add_argument("--input", type=Path, default=Path("data/huric.jsonl"), help="all 656 HuRIC commands by default")
    ap.add_argument("--n", type=int, default=None, help="only the first N commands")
    ap.add_argument("--batch-size", type=int, default=None, help="commands per call (default: all in one call)")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an LLMOptions field, value as YAML")
    args = ap.parse_args(argv)

    options = {k: v for k, v in yaml.safe_load(args.params.read_text(encoding="utf-8"))["infer"]["guided"].items()
               if k not in PARSER_OPTIONS}
    options.update({k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in args.set)})
    options.update(adapter=args.adapter, progress=False)
    sentences = [normalize(r["sentence"]).text for r in read_jsonl(args.input, required=("sentence",))][:args.n]
    method = load_guided(**options)
    chunk = args.batch_size or len(sentences)

    passes = [0]
    forward = generate_module._forward

    def counted(*a, **k):
        passes[0] += 1
        return forward(*a, **k)

    generate_module._forward = counted
    runs = {}
    for draft in (True, False):
        method.decoder.options.draft_hint = draft
        passes[0] = 0
        start = time.perf_counter()
        results = [r for i in range(0, len(sentences), chunk) for r in method.predict_many(sentences[i:i + chunk])]
        runs[draft] = (results, time.perf_counter() - start, passes[0])
    with_draft, without = runs[True][0], runs[False][0]
    same = [a["output"] == b["output"] for a, b in zip(with_draft, without)]
    copied = sum(r["output"] == r["attempts"][0]["output"] for r in with_draft)
    print(json.dumps({
        "commands": len(sentences), "identical": sum(same), "copied_the_hint": copied, "batch": chunk,
        "draft_hint": {"seconds": round(runs[True][1], 1), "forward_passes": runs[True][2]},
        "no_draft": {"seconds": round(runs[False][1], 1), "forward_passes": runs[False][2]},
    }))
    for i in [i for i, ok in enumerate(same) if not ok][:5]:
        print(json.dumps({"sentence": sentences[i], "draft_hint": with_draft[i]["output"], "no_draft": without[i]["output"]}))


if __name__ == "__main__":
    main()
