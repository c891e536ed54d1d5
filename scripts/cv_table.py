"""The README's cross-validation tables, from metrics/cv.json (stage cv_report): print them as Markdown.

    python scripts/cv_table.py           # after `dvc repro cv/dvc.yaml`

1. per method, by mean CV exact match: EM with its pooled 95 % interval, the per-fold values, JSON similarity,
   and the ECE as run and cross-fitted (each with its interval);
2. the paired comparisons of every method against the first of the ranking: EM difference (other - first) with
   its paired-bootstrap interval, McNemar p, and the commands each side wins;
3. every pair at once: the EM difference row - column, in points, marked * where the pair is told apart
   (interval without 0 and McNemar p < 0.05).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def interval(entry: dict, key: str = "mean") -> str:
    return f"{entry[key]:.3f} [{entry['low']:.3f}, {entry['high']:.3f}]"


def main() -> int:
    cv = json.loads((ROOT / "metrics/cv.json").read_text())
    methods, ranking = cv["methods"], cv["ranking"]
    print("| method | exact match | per fold | JSON similarity | ECE as run | ECE cross-fitted |\n|---|---|---|---|---|---|")
    for name in ranking:
        m = methods[name]
        print(f"| `{name}` | {interval(m['exact_match'])} | {' '.join(f'{v:.3f}' for v in m['exact_match']['folds'])} "
              f"| {m['json_similarity']['mean']:.3f} | {interval(m['ece'], 'value')} | {interval(m['ece_cross_fitted'], 'value')} |")
    best = ranking[0]
    print(f"\n| `{best}` against | EM difference (other - `{best}`) | McNemar p | wins `{best}` : other | verdict |\n|---|---|---|---|---|")
    for c in cv["comparisons"]:
        if best not in (c["a"], c["b"]):
            continue
        other, sign = (c["b"], 1) if c["a"] == best else (c["a"], -1)
        low, high = sorted((sign * c["low"], sign * c["high"]))
        wins_best, wins_other = (c["wins_a"], c["wins_b"]) if c["a"] == best else (c["wins_b"], c["wins_a"])
        verdict = {"not distinguishable": "not distinguishable", "A better": f"`{c['a']}` better",
                   "B better": f"`{c['b']}` better"}[c["conclusion"]]
        p = f"{c['mcnemar_p']:.3g}" if c["mcnemar_p"] >= 0.001 else "< 0.001"
        print(f"| `{other}` | {sign * c['diff']:+.3f} [{low:+.3f}, {high:+.3f}] | {p} "
              f"| {wins_best} : {wins_other} | {verdict} |")
    pairs = {(c["a"], c["b"]): c for c in cv["comparisons"]}
    print("\n| row - column (points) | " + " | ".join(f"`{n}`" for n in ranking) + " |\n|---|" + "---|" * len(ranking))
    for row in ranking:
        cells = []
        for col in ranking:
            c, sign = (pairs.get((col, row)), 1) if (col, row) in pairs else (pairs.get((row, col)), -1)
            if c is None:
                cells.append("")
                continue
            mark = "*" if c["conclusion"] != "not distinguishable" else ""
            cells.append(f"{100 * sign * c['diff']:+.1f}{mark}")
        print(f"| `{row}` | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
