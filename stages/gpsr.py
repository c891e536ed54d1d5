"""DVC stage `gpsr`: the parser on the GPSR paraphrases' train split (issue 46) -> metrics/gpsr.json, metrics/gpsr_figures.json.

Each method of ``gpsr.methods`` (grammar_nlu, guided), loaded once by ``CommandParser.from_params`` with params.yaml's
settings (strict: a crash fails the stage), parses the split's 1,245 scored commands in batches of ``gpsr.batch``,
once per setting of ``gpsr.maps`` (false: no map; true: the arena map of the knowledge base). The rule:
robocmd/evaluation/gpsr.py. What it writes:

- metrics/gpsr.json, the headline row of `dvc metrics show` (one key per method, in the method columns): the share
  of the framed commands scored right action and named things kept, without a map;
- metrics/gpsr_figures.json, every figure of every run (``<method>`` and ``<method>_map``): acted, right, kept, both,
  per action; the frame-less commands' acted, read-as-another-action and says-what-it-cannot-do shares, and the
  share of the mixed ones (a part the frames hold, one they do not) whose doable frames are held back (`dvc metrics show
  metrics/gpsr_figures.json`; the README's table, scripts/docs_tables.py).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

from _params import PARAMS, ROOT, load_params

from robocmd import config
from robocmd.corpus.jsonl import write_json
from robocmd.evaluation.gpsr import GpsrError, figures, format_figures, load_setup, run
from robocmd.parser import CommandParser

HEADLINE = "metrics/gpsr.json"
FIGURES_FILE = "metrics/gpsr_figures.json"


@dataclass(frozen=True)
class GpsrParams:
    dir: str | None = None                          # the GPSR folder: para_train.txt, objects.xml, names.xml, locations.xml
    methods: list[str] = field(default_factory=lambda: ["grammar_nlu", "guided"])
    maps: list[bool] = field(default_factory=lambda: [False, True])   # each method without, then with, the arena map
    batch: int = 99                                 # commands per parse_many call (guided batches them for the model)
    limit: int | None = None                        # the first N commands only (reduced runs); null = all


def run_name(method: str, with_map: bool) -> str:
    return f"{method}_map" if with_map else method


def main() -> None:
    params = load_params("gpsr", GpsrParams)
    if not params.dir:
        sys.exit(f"gpsr: {PARAMS.name} has no gpsr.dir; set it to the folder of the GPSR paraphrases and knowledge base "
                 "(gpsr: {dir: ../shared/gpsr})")
    lexicon = config.section(config.load(PARAMS), "lexicon")
    try:
        setup = load_setup(ROOT / params.dir, ROOT / (lexicon.get("output") or config.LEXICON_FILE),
                           ROOT / (lexicon.get("prior_verbs") or "grammars/frame_verbs.tsv"), params.limit)
    except GpsrError as err:
        sys.exit(f"gpsr: {err}")
    framed = sum(c.framed for c in setup.commands)
    print(f"gpsr: {len(setup.commands)} commands of {params.dir} ({framed} framed, {len(setup.commands) - framed} "
          f"frame-less; {setup.unknown} UNKNOWN forms left out)", flush=True)
    runs, seconds = {}, {}
    for method in params.methods:
        started = time.perf_counter()
        # the readings alone: act or ask (trust.policy) changes no frame, and its verifier is the CV's (act_or_ask)
        parser = CommandParser.from_params(method, PARAMS, strict=True, policy=None)
        print(f"gpsr {method}: loaded in {time.perf_counter() - started:.1f} s", flush=True)
        for with_map in params.maps:
            name = run_name(method, with_map)
            started = time.perf_counter()
            scores, _ = run(parser.predict_many, setup, with_map, params.batch,
                            progress=lambda line, name=name: print(f"gpsr {name}: {line}", flush=True))
            seconds[name] = round(time.perf_counter() - started, 1)
            runs[name] = figures(scores)
            print(f"{format_figures(name, runs[name])}\n({seconds[name]:.0f} s)", flush=True)
    write_json(ROOT / FIGURES_FILE, {"data": params.dir, "commands": len(setup.commands), "framed": framed,
                                     "frameless": len(setup.commands) - framed, "unknown_left_out": setup.unknown,
                                     "runs": runs})
    write_json(ROOT / HEADLINE, {m: runs[m]["both"] for m in params.methods if m in runs})
    print(f"gpsr: -> {HEADLINE}, {FIGURES_FILE} (parse time: " + ", ".join(f"{k} {v:.0f} s" for k, v in seconds.items()) + ")")


if __name__ == "__main__":
    main()
