"""Check that the decoder's shortcuts change nothing: constrained decoding with and without them, on every command.

    python scripts/check_fast_forward.py --adapter models/adapters/smollm2-lora
    python scripts/check_fast_forward.py --input data/split/train.jsonl --n 66 --set dtype=float32
    python scripts/check_fast_forward.py --adapter A --drafts data/lexicon.json --batch-size 1
    python scripts/check_fast_forward.py --set speculative=false      # fast-forward alone

The shortcuts: fast-forward (a token the grammar forces is appended without a forward pass) and
speculative drafts (the text the grammar forces, the command's words inside a value, the last replies, and with
--drafts LEXICON grammar_nlu's parse, as constrained's draft_lexicon and guided do), each checked by
the model in one pass. The reference asks the model for every token, one step at a time.
--batch-size 1 decodes one command at a time, as a robot asks.

Options are params.yaml ``infer.constrained`` (then ``--set KEY=VALUE``). Both runs decode the
same batches greedily. Prints the count of token-identical outputs, the forward passes and the
time of each run, and the first differences. The two can differ only by float rounding: a
multi-token forward pass rounds differently from one-token passes, which can flip a near-tie
between two allowed tokens (more likely in bf16).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import robocmd.decoding.generate as generate_module
from robocmd import config
from robocmd.corpus.jsonl import read_jsonl
from robocmd.llm.constrained import load_constrained
from robocmd.text.normalize import normalize


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adapter")
    ap.add_argument("--input", type=Path, default=Path("data/huric.jsonl"), help="all 656 HuRIC commands by default")
    ap.add_argument("--n", type=int, default=None, help="only the first N commands")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--drafts", type=Path, help="a lexicon: grammar_nlu's parse is a draft too (constrained's draft_lexicon)")
    ap.add_argument("--batch-size", type=int, help="commands per batch (default: infer.constrained.batch_size)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an LLMOptions field, value as YAML (robocmd.config)")
    args = ap.parse_args(argv)

    options = config.parser_options("constrained", config.load(args.params), args.set)
    for parser_option in config.PARSER_OPTIONS:  # the parser's options, not the decoder's
        options.pop(parser_option, None)
    if args.batch_size:
        options["batch_size"] = args.batch_size
    if args.adapter:
        options["adapter"] = args.adapter
    options["progress"] = False
    sentences = [normalize(r["sentence"]).text for r in read_jsonl(args.input, required=("sentence",))][:args.n]
    method = load_constrained(**options)
    drafts = None
    if args.drafts:
        from robocmd.nlu.grammar_nlu import load_grammar_nlu

        nlu = load_grammar_nlu(args.drafts)
        drafts = [nlu.predict(s)["output"] for s in sentences]

    passes = [0]
    forward = generate_module._forward

    def counted(*a, **k):
        passes[0] += 1
        return forward(*a, **k)

    generate_module._forward = counted
    runs = {}
    for first in (True, False):  # True: the shortcuts as configured; False: the reference, one token a step
        passes[0] = 0
        start = time.perf_counter()
        if first:
            generations, _ = method.generate(sentences, drafts=drafts)
        else:
            generations, _ = method.generate(sentences, fast_forward=False, speculative=False)
        runs[first] = (generations, time.perf_counter() - start, passes[0])
    fast, step = runs[True][0], runs[False][0]
    same = [f.tokens == s.tokens for f, s in zip(fast, step)]
    tokens = sum(g.new_tokens for g in fast)
    forced = sum(sum(g.forced) for g in fast)
    names = ("shortcuts", "step_by_step")
    print(json.dumps({
        "commands": len(sentences), "identical": sum(same), "options": {k: v for k, v in options.items() if k != "progress"},
        "tokens": tokens, "forced_tokens": forced,
        **({} if drafts is None else {"draft_is_the_output": sum(f.text == d for f, d in zip(fast, drafts))}),
        names[0]: {"seconds": round(runs[True][1], 1), "forward_passes": runs[True][2]},
        names[1]: {"seconds": round(runs[False][1], 1), "forward_passes": runs[False][2]},
    }))
    for i in [i for i, ok in enumerate(same) if not ok][:5]:
        print(json.dumps({"sentence": sentences[i], names[0]: fast[i].text, names[1]: step[i].text}))


if __name__ == "__main__":
    main()
