"""The evaluation plots: similarity curve per method, outcome counts, reliability of confidences.

Written twice: as CSV for `dvc plots show` / `dvc plots diff`, and as PNG for people.
The CSV shapes follow what DVC's built-in templates can draw. Those templates colour by revision,
not by a data column, so a long file (one `method` column) would draw every method as one series.
- similarity.csv is wide: ``share_of_commands`` and one column per method. A top-level dvc.yaml plot
  with ``y: {plots/similarity.csv: [method, ...]}`` draws one line per method.
- outcomes.csv is wide, one row per method: ``method`` and a count per outcome. One bar plot per
  outcome (``x: exact, y: method``) compares the methods on that outcome.
- reliability.csv is long (method, bin, mean confidence, accuracy, count): only methods whose
  predictions carry a ``confidence`` appear. reliability.png draws them against the diagonal.
"""

from __future__ import annotations

import csv
from pathlib import Path

from robocmd.evaluation.metrics import outcome
from robocmd.evaluation.stats import expected_calibration_error, reliability_bins
from robocmd.files import atomic_write

OUTCOMES = ("exact", "similar", "dissimilar", "failed")
OUTCOME_LABELS = {"exact": "exact", "similar": "similarity >= 0.75", "dissimilar": "similarity < 0.75", "failed": "failed"}
OUTCOME_COLORS = {"exact": "#2a9d8f", "similar": "#8ab17d", "dissimilar": "#e9c46a", "failed": "#e76f51"}
RELIABILITY_BINS = 10  # 66 commands: about 7 outputs a bin if confidences spread evenly
RELIABILITY_COLUMNS = ("method", "bin_lower", "bin_upper", "bin_center", "accuracy", "count")


def outcome_counts(scores: list[dict]) -> dict[str, int]:
    """Example: outcome_counts([{"success": True, "exact": True, "similarity": 1.0}])
        == {"exact": 1, "similar": 0, "dissimilar": 0, "failed": 0}"""
    counts = {k: 0 for k in OUTCOMES}
    for s in scores:
        counts[outcome(s)] += 1
    return counts


def outcome_shares(scores: list[dict]) -> dict[str, float]:
    counts = outcome_counts(scores)
    return {k: v / len(scores) if scores else 0.0 for k, v in counts.items()}


def similarity_curves(scores_by_method: dict[str, list[dict]]) -> dict[str, list[float]]:
    """Each method's similarities, highest first: the curve at x = i / n is the i-th best command."""
    return {m: sorted((s["similarity"] for s in scores), reverse=True) for m, scores in scores_by_method.items()}


def write_similarity(scores_by_method: dict[str, list[dict]], path: Path, methods: list[str] | None = None) -> None:
    """plots/similarity.csv: ``share_of_commands``, then one column per method (sorted similarity).

    ``methods``: the columns, in order (default: the methods scored). A listed method without scores
    gets an empty column, so a dvc.yaml plot naming every method of evaluate.methods still finds its
    field when one method's predictions are not there yet.
    Example: {"a": [sim 1.0, sim 0.5]} -> rows "share_of_commands,a", "0.5,1.0", "1.0,0.5"
    """
    curves = similarity_curves(scores_by_method)
    columns = list(methods) if methods is not None else list(curves)
    columns += [m for m in curves if m not in columns]
    n = max((len(c) for c in curves.values()), default=0)
    with atomic_write(path) as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(["share_of_commands", *columns])
        for i in range(n):
            writer.writerow([round((i + 1) / n, 4),
                             *(round(curves[m][i], 4) if i < len(curves.get(m, ())) else "" for m in columns)])


def write_outcomes(scores_by_method: dict[str, list[dict]], path: Path) -> None:
    """plots/outcomes.csv: one row per method, ``method`` and the count of each outcome.

    Example: {"a": [exact, failed]} -> rows "method,exact,similar,dissimilar,failed", "a,1,0,0,1"
    """
    with atomic_write(path) as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(["method", *OUTCOMES])
        for m, scores in scores_by_method.items():
            counts = outcome_counts(scores)
            writer.writerow([m, *(counts[k] for k in OUTCOMES)])


def _rated(scores: list[dict]) -> list[dict]:
    """The score rows that carry a confidence."""
    return [s for s in scores if s.get("confidence") is not None]


def reliability_rows(scores_by_method: dict[str, list[dict]], bins: int = RELIABILITY_BINS) -> list[dict]:
    """One row per method and non-empty confidence bin; accuracy is the share of exact matches.

    Score rows without a ``confidence`` are left out, and so is a method with none at all.
    Example: {"a": [conf 0.9 exact, conf 0.95 not exact]} (bins=10)
        -> [{"method": "a", "bin_lower": 0.9, "bin_upper": 1.0, "bin_center": 0.925, "accuracy": 0.5, "count": 2}]
    """
    rows = []
    for m, scores in scores_by_method.items():
        rated = _rated(scores)
        for b in reliability_bins([s["confidence"] for s in rated], [s["exact"] for s in rated], bins):
            if b["count"]:
                rows.append({"method": m, "bin_lower": round(b["lower"], 4), "bin_upper": round(b["upper"], 4),
                             "bin_center": round(b["confidence"], 4), "accuracy": round(b["accuracy"], 4),
                             "count": b["count"]})
    return rows


def write_reliability(scores_by_method: dict[str, list[dict]], path: Path, bins: int = RELIABILITY_BINS) -> None:
    """plots/reliability.csv (``reliability_rows``) and, beside it, reliability.png: accuracy against
    mean confidence per bin, with the diagonal a calibrated method lies on and each method's ECE."""
    path = Path(path)
    rows = reliability_rows(scores_by_method, bins)
    with atomic_write(path) as handle:
        writer = csv.DictWriter(handle, fieldnames=RELIABILITY_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot([0, 1], [0, 1], color="grey", linestyle="--", linewidth=1, label="calibrated")
    rated = {m: _rated(scores) for m, scores in scores_by_method.items()}
    for m, mine in ((m, [r for r in rows if r["method"] == m]) for m in rated if rated[m]):
        ece = expected_calibration_error([s["confidence"] for s in rated[m]], [s["exact"] for s in rated[m]], bins)
        ax.plot([r["bin_center"] for r in mine], [r["accuracy"] for r in mine], marker="o",
                label=f"{m} (ECE {ece:.3f}, n={len(rated[m])})")
    if not rows:
        ax.text(0.5, 0.5, "no method reports a confidence", ha="center", va="center", color="grey")
    ax.set(xlabel="mean confidence in bin", ylabel="exact match in bin", xlim=(0, 1), ylim=(-0.02, 1.02),
           title="Reliability of confidences")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    _save(fig, path.with_suffix(".png"))


def write_plots(scores_by_method: dict[str, list[dict]], out_dir: Path, methods: list[str] | None = None) -> None:
    """plots/similarity.csv, plots/outcomes.csv, plots/reliability.csv, and the PNGs similarity.png,
    outcomes.png, reliability.png. ``methods``: every method dvc.yaml plots name (evaluate.methods),
    scored or not (``write_similarity``)."""
    out_dir = Path(out_dir)
    write_similarity(scores_by_method, out_dir / "similarity.csv", methods)
    methods = list(scores_by_method)
    write_outcomes(scores_by_method, out_dir / "outcomes.csv")
    write_reliability(scores_by_method, out_dir / "reliability.csv")

    plt = _pyplot()
    curves = similarity_curves(scores_by_method)
    fig, ax = plt.subplots(figsize=(7, 4))
    for m in methods:
        ys = curves[m]
        ax.step([(i + 1) / len(ys) for i in range(len(ys))], ys, where="post", label=m)
    ax.set(xlabel="share of test commands", ylabel="JSON similarity (sorted)", ylim=(-0.02, 1.02), xlim=(0, 1),
           title="JSON similarity per command")
    ax.grid(alpha=0.3)
    if methods:
        ax.legend(loc="lower left")
    _save(fig, out_dir / "similarity.png")

    shares = {m: outcome_shares(scores) for m, scores in scores_by_method.items()}
    fig, ax = plt.subplots(figsize=(7, 0.6 * max(len(methods), 1) + 1.5))
    left = [0.0] * len(methods)
    for k in OUTCOMES:
        widths = [shares[m][k] for m in methods]
        ax.barh(methods, widths, left=left, color=OUTCOME_COLORS[k], label=OUTCOME_LABELS[k])
        left = [a + b for a, b in zip(left, widths)]
    ax.set(xlabel="share of test commands", xlim=(0, 1), title="Outcome per method")
    ax.invert_yaxis()
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=4, fontsize=8)
    _save(fig, out_dir / "outcomes.png")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")  # no display on CI machines
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    with atomic_write(path, "wb") as handle:
        fig.savefig(handle, format="png", dpi=110)
    plt.close(fig)
