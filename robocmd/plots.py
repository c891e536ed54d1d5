"""The evaluation plots: similarity distribution per method, and outcome bars.

Written twice: as CSV for `dvc plots show` / `dvc plots diff`, and as PNG for people.
"""

from __future__ import annotations

import csv
from pathlib import Path

from robocmd.jsonl import atomic_write
from robocmd.metrics import outcome

OUTCOMES = ("exact", "similar", "dissimilar", "failed")
OUTCOME_LABELS = {"exact": "exact", "similar": "similarity >= 0.75", "dissimilar": "similarity < 0.75", "failed": "failed"}
OUTCOME_COLORS = {"exact": "#2a9d8f", "similar": "#8ab17d", "dissimilar": "#e9c46a", "failed": "#e76f51"}


def outcome_shares(scores: list[dict]) -> dict[str, float]:
    counts = {k: 0 for k in OUTCOMES}
    for s in scores:
        counts[outcome(s)] += 1
    return {k: v / len(scores) if scores else 0.0 for k, v in counts.items()}


def write_plots(scores_by_method: dict[str, list[dict]], out_dir: Path) -> None:
    """plots/similarity.csv (sorted similarity per method, x = share of commands), plots/outcomes.csv,
    and the PNGs similarity.png and outcomes.png."""
    import matplotlib

    matplotlib.use("Agg")  # no display on CI machines
    import matplotlib.pyplot as plt

    methods = list(scores_by_method)
    n = max((len(s) for s in scores_by_method.values()), default=0)
    with atomic_write(out_dir / "similarity.csv") as handle:
        writer = csv.writer(handle)
        writer.writerow(["share_of_commands", *methods])
        curves = {m: sorted((s["similarity"] for s in scores), reverse=True) for m, scores in scores_by_method.items()}
        for i in range(n):
            writer.writerow([round((i + 1) / n, 4), *(round(curves[m][i], 4) if i < len(curves[m]) else "" for m in methods)])
    shares = {m: outcome_shares(scores) for m, scores in scores_by_method.items()}
    with atomic_write(out_dir / "outcomes.csv") as handle:
        writer = csv.writer(handle)
        writer.writerow(["method", *OUTCOMES])
        for m in methods:
            writer.writerow([m, *(round(shares[m][k], 4) for k in OUTCOMES)])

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


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    with atomic_write(path, "wb") as handle:
        fig.savefig(handle, format="png", dpi=110)
    plt.close(fig)
