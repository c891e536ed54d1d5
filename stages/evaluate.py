"""DVC stage `evaluate`: data/predictions/<method>.jsonl -> metrics/<method>.json,
data/scores/<method>.jsonl, plots/{similarity,outcomes}.{csv,png}.

A method listed in evaluate.methods whose predictions file does not exist yet is skipped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from _params import ROOT, load_params

from robocmd.evaluation import load_references, score_file
from robocmd.jsonl import write_json, write_jsonl
from robocmd.plots import write_plots


@dataclass
class EvaluateParams:
    methods: list[str] = field(default_factory=list)


def main() -> None:
    params = load_params("evaluate", EvaluateParams)
    references = load_references(ROOT / "data/split/test.jsonl")
    scores_by_method = {}
    (ROOT / "data/scores").mkdir(parents=True, exist_ok=True)
    for method in params.methods:
        path = ROOT / f"data/predictions/{method}.jsonl"
        if not path.exists():
            print(f"evaluate: {method}: no predictions yet ({path.relative_to(ROOT)}); skipped")
            continue
        metrics, scores = score_file(path, references)
        write_json(ROOT / f"metrics/{method}.json", metrics)
        write_jsonl(ROOT / f"data/scores/{method}.jsonl", scores)
        scores_by_method[method] = scores
        print(f"evaluate: {method}: EM {metrics['exact_match']:.3f}  similarity {metrics['json_similarity']:.3f}  "
              f"failed {metrics['failed_rate']:.3f}  (n={metrics['n']})")
    write_plots(scores_by_method, ROOT / "plots")


if __name__ == "__main__":
    main()
