"""How much one retraining moves a figure, and whether a difference between two runs beats it.

A LoRA adapter trained with another ``train.seed`` (its data order and LoRA init) gives other replies on a few
commands. Before a team calls adapter B better than adapter A from ``dvc metrics diff``, the difference must be
larger than what a reseed alone does. ``seed_spread`` summarises the figures of runs that differ only in the
seed (``scripts/seed_spread.py collect``: DVC experiments queued with ``dvc exp run --queue -S train.seed=N``);
``within_spread`` says whether a difference is inside that spread.

The rule is deliberately plain: a difference is "within the seed spread" when its size is at most the range
(max - min) that the seeds gave for that figure. With 3 seeds the range under-estimates the spread more often
than not, so a difference just above it is a reason to run the CV's paired test (``robocmd compare`` on
``data/cv_pooled``), not a proof.

Example:
    >>> spread = spread_of([0.697, 0.682, 0.697])
    >>> spread["min"], spread["max"], round(spread["range"], 3)
    (0.682, 0.697, 0.015)
    >>> within_spread(-0.015, spread), within_spread(0.03, spread)
    (True, False)
"""

from __future__ import annotations

from statistics import mean

# the methods a training run changes (grammar_nlu reads no adapter; zero_shot the base model only)
TRAINED_METHODS = ("finetuned", "hybrid", "constrained", "guided")
# the figures of metrics/details/<method>.json a seed sweep reports: (name, section, key)
FIGURES = (("test_em", "test", "exact_match"), ("dev_em", "dev", "exact_match"),
           ("test_failed", "test", "failed_rate"), ("em_map", "map", "exact_match"))


def spread_of(values: list[float]) -> dict:
    """mean, min, max, range and the values themselves, rounded to 4 places (a 66-command EM step is 0.015)."""
    if not values:
        raise ValueError("no runs to take a spread of: give the figures of at least one run")
    r = lambda v: round(v, 4)  # noqa: E731
    return {"mean": r(mean(values)), "min": r(min(values)), "max": r(max(values)),
            "range": r(max(values) - min(values)), "values": [r(v) for v in values]}


def seed_spread(runs: dict[int, dict[str, dict]], precision: str) -> dict:
    """The spread of each trained method's figures over runs keyed by seed: {seed: {method: details}}.

    ``details`` is a method's metrics/details/<method>.json. Returns the metrics/seed_spread.json object:
    {"seeds": [...], "precision": ..., "methods": {method: {figure: spread_of(...)}}}.
    """
    if len(runs) < 2:
        raise ValueError(f"a spread needs runs of at least 2 seeds, got {sorted(runs)}")
    seeds = sorted(runs)
    methods = {}
    for method in TRAINED_METHODS:
        missing = [s for s in seeds if method not in runs[s]]
        if missing:
            raise ValueError(f"seed(s) {missing} have no figures for {method}: rerun those experiments whole")
        methods[method] = {name: spread_of([runs[s][method][section][key] for s in seeds])
                           for name, section, key in FIGURES}
    return {"seeds": seeds, "precision": precision, "methods": methods}


def within_spread(difference: float, spread: dict) -> bool:
    """Whether ``difference`` (B - A of one figure) is no larger than the seeds' range for it."""
    return abs(difference) <= spread["range"] + 5e-5   # the figures are rounded to 4 places


# dvc metrics diff's (file, key) of a headline figure -> the spread's figure name
HEADLINE = {"metrics/em.json": "test_em", "metrics/failed.json": "test_failed", "metrics/em_map.json": "em_map"}


def judge_diff(diff: dict, spread: dict) -> list[dict]:
    """Each trained method's headline change in ``dvc metrics diff --json`` output, judged against ``spread``.

    ``diff``: {file: {method: {"old", "new", "diff"}}}. Returns one row per changed figure:
    {"file", "method", "old", "new", "diff", "range", "verdict"}, the verdict "within seed spread" or
    "beyond seed spread (check with the CV's paired test)".
    """
    rows = []
    for file, figure in HEADLINE.items():
        for method, change in sorted(diff.get(file, {}).items()):
            if method not in spread["methods"] or change.get("diff") in (None, 0):
                continue
            rng = spread["methods"][method][figure]["range"]
            verdict = ("within seed spread" if within_spread(change["diff"], spread["methods"][method][figure])
                       else "beyond seed spread (check with the CV's paired test)")
            rows.append({"file": file, "method": method, "old": change.get("old"), "new": change.get("new"),
                         "diff": change["diff"], "range": rng, "verdict": verdict})
    return rows
