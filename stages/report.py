"""DVC stage `report`: metrics/details/<method>.json -> the headline table and the plots across methods.

The table is one small file per figure with one key per method (metrics/em.json: {"grammar_nlu": 0.712, ...}),
so that `dvc metrics show` prints one row per figure and one column per method, and stays narrow however many
figures are added. A figure with one value per category (false_action_by_category) is a folder of such files,
one per category (metrics/false_action_by_category/prohibition.json: {"grammar_nlu": 0.0, ...}), so that it too
prints as rows (one per category) in the method columns; a nested file would print method x category columns.
dvc.yaml declares the flat files as the metrics, the headline that `dvc metrics show` prints within 120 columns,
and the category folder as a plain output, read on demand (`dvc metrics show metrics/false_action_by_category`).
The methods are those of dvc.yaml's `evaluated`, in that order.
"""

from __future__ import annotations

import json

import yaml
from _params import ROOT

from robocmd.corpus.jsonl import read_jsonl, write_json
from robocmd.evaluation.plots import write_plots
from robocmd.evaluation.scoring import headline


def methods() -> list[str]:
    dvc = yaml.safe_load((ROOT / "dvc.yaml").read_text(encoding="utf-8"))
    return [m for entry in dvc["vars"] if isinstance(entry, dict) and "evaluated" in entry for m in entry["evaluated"]]


def main() -> None:
    details = {m: json.loads((ROOT / f"metrics/details/{m}.json").read_text(encoding="utf-8")) for m in methods()
               if (ROOT / f"metrics/details/{m}.json").is_file()}
    rows = {m: headline(d) for m, d in details.items()}
    for figure, value in next(iter(rows.values()), {}).items():
        if isinstance(value, dict):
            for key in value:
                write_json(ROOT / f"metrics/{figure}/{key}.json", {m: rows[m][figure].get(key) for m in rows})
        else:
            write_json(ROOT / f"metrics/{figure}.json", {m: rows[m][figure] for m in rows})
    scores = {m: read_jsonl(ROOT / f"data/scores/{m}/test.jsonl") for m in details}
    write_plots(scores, ROOT / "plots", methods=methods())
    print("report: " + ", ".join(f"{m} EM {r['em']:.3f}" for m, r in rows.items()))


if __name__ == "__main__":
    main()
