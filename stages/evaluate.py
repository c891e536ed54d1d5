"""DVC stage `evaluate@<method>`: data/predictions/<method>/ -> metrics/details/<method>.json and
data/scores/<method>/<set>.jsonl (per-command scores). Every figure: robocmd/evaluation/scoring.py."""

from __future__ import annotations

import sys
from dataclasses import dataclass

from _params import ROOT, load_params

from robocmd.corpus.jsonl import write_json, write_jsonl
from robocmd.evaluation.scoring import evaluate_method


@dataclass
class EvaluateParams:
    resamples: int
    seed: int
    calibration_bins: int


def main(method: str) -> None:
    params = load_params("evaluate", EvaluateParams)
    details, scores = evaluate_method(ROOT / f"data/predictions/{method}", ROOT / "data/split",
                                      params.resamples, params.seed, params.calibration_bins)
    write_json(ROOT / f"metrics/details/{method}.json", details)
    for name, rows in scores.items():
        write_jsonl(ROOT / f"data/scores/{method}/{name}.jsonl", rows)
    test, trust = details["test"], details["trust"]
    print(f"evaluate {method}: EM {test['exact_match']:.3f} [{test['exact_match_low']:.3f}, {test['exact_match_high']:.3f}]  "
          f"similarity {test['json_similarity']:.3f}  failed {test['failed_rate']:.3f}  typed EM {trust['exact_match_typed']:.3f}  "
          f"wrapped EM {trust['exact_match_wrapped']:.3f}  "
          f"with map: EM {details['map']['exact_match']:.3f} grounding {details['map']['grounding_accuracy']:.3f} "
          f"grounded EM {details['map']['grounded_em']:.3f}  "
          f"false action {trust['false_action_rate']:.3f}  false abstain {trust['false_abstain_rate']:.3f}  "
          f"ECE {'n/a' if trust['ece'] is None else format(trust['ece'], '.3f')}  (n={test['n']})")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python stages/evaluate.py METHOD")
    main(sys.argv[1])
