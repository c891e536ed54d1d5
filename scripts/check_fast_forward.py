"""Check that fast-forward of forced tokens changes nothing: constrained decoding with and without it, on every command.

    PYTHONPATH=. python scripts/check_fast_forward.py --adapter models/adapters/smollm2-lora
    PYTHONPATH=. python scripts/check_fast_forward.py --input data/split/train.jsonl --n 66 --set dtype=float32

Options are params.yaml ``infer.constrained`` (then ``--set KEY=VALUE``). Both runs decode the
same batches greedily; fast-forward appends the tokens the grammar forces (a mask that admits
one token) without a forward pass, step-by-step asks the model for each. Prints the count of
token-identical outputs, the forward passes and the time of each run, and the first differences.
The two can differ only by float rounding: a multi-token forward pass rounds differently from
one-token passes, which can flip a near-tie between two allowed tokens (more likely in bf16).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import yaml

from robocmd.constrained import load_constrained
from robocmd.jsonl import read_jsonl


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adapter")
    ap.add_argument("--input", type=Path, default=Path("data/huric.jsonl"), help="all 656 HuRIC commands by default")
    ap.add_argument("--n", type=int, default=None, help="only the first N commands")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an LLMOptions field, value as YAML")
    args = ap.parse_args(argv)

    options = dict(yaml.safe_load(args.params.read_text(encoding="utf-8"))["infer"]["constrained"])
    options.pop("min_confidence", None)  # the parser's option, not the decoder's
    options.update({k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in args.set)})
    if args.adapter:
        options["adapter"] = args.adapter
    options["progress"] = False
    sentences = [r["sentence"] for r in read_jsonl(args.input, required=("sentence",))][:args.n]
    method = load_constrained(**options)

    runs = {}
    for fast_forward in (True, False):
        before = dict(method.stats)
        start = time.perf_counter()
        generations, _ = method.generate(sentences, fast_forward=fast_forward)
        runs[fast_forward] = (generations, time.perf_counter() - start, method.stats["steps"] - before["steps"])
    fast, step = runs[True][0], runs[False][0]
    same = [f.tokens == s.tokens for f, s in zip(fast, step)]
    tokens = sum(g.new_tokens for g in fast)
    forced = sum(sum(g.forced) for g in fast)
    print(json.dumps({
        "commands": len(sentences), "identical": sum(same), "options": {k: v for k, v in options.items() if k != "progress"},
        "tokens": tokens, "forced_tokens": forced,
        "fast_forward": {"seconds": round(runs[True][1], 1), "forward_passes": runs[True][2]},
        "step_by_step": {"seconds": round(runs[False][1], 1), "forward_passes": runs[False][2]},
    }))
    for i in [i for i, ok in enumerate(same) if not ok][:5]:
        print(json.dumps({"sentence": sentences[i], "fast_forward": fast[i].text, "step_by_step": step[i].text}))


if __name__ == "__main__":
    main()
