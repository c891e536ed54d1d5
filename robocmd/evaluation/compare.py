"""Is method B better than method A, or only luckier? (`robocmd compare A.jsonl B.jsonl`)

Both predictions files are scored on the same test commands, so the comparison is paired:
- the difference of exact match and of JSON similarity, B - A, with a paired-bootstrap 95 % interval
  (robocmd.evaluation.stats.paired_bootstrap). An interval that excludes 0 says the difference holds on
  resampled test splits; one that includes 0 says this split cannot tell the methods apart.
- the exact McNemar p-value on exact match, from the commands where only one method is exact.
- per-command wins: on exact match (one right, the other wrong) and on similarity (strictly higher).

Predictions made with a map carry ``groundings``: exact match and similarity ignore them (robocmd.evaluation.metrics
compares frames), so such files compare as any others. ``grounded=True`` (`--grounded`) makes the exact
match a grounded one: frames exact AND every gold atom right (robocmd.evaluation.metrics.grounded_exact_match, the gold
atoms from the reference records' annotated elements, robocmd.evaluation.scoring.grounded_reference).

On 66 commands a gap of 3 exact matches (4.5 points) is usually inside the interval.
The two tests disagree when few commands are discordant: the percentile bootstrap is too narrow
for rare events. On the 66-command split, 4 commands won by A and none by B already give a
B - A interval below 0 (a resample misses all 4 with probability (62/66)^66 = 1.6 % < 2.5 %),
while McNemar's p is 2 / 2^4 = 0.125; McNemar needs 6 to 0 (p = 0.031). So the exact-match
``conclusion`` calls a method better only when both agree: interval excludes 0 and p < 0.05.
"""

from __future__ import annotations

from pathlib import Path

from robocmd.evaluation.stats import mcnemar_exact, paired_bootstrap


def pair_scores(scores_a: list[dict], scores_b: list[dict], sources: tuple[str, str] = ("A", "B")) -> list[tuple[dict, dict]]:
    """Score rows of the same command side by side, in A's order; the two must cover the same ids.

    Example: pair_scores([{"id": "1", ...}], [{"id": "1", ...}]) -> [({"id": "1", ...}, {"id": "1", ...})]
    """
    by_id = {row["id"]: row for row in scores_b}
    ids_a = [row["id"] for row in scores_a]
    only_a = sorted(set(ids_a) - set(by_id))
    only_b = sorted(set(by_id) - set(ids_a))
    if only_a or only_b or len(by_id) != len(scores_b) or len(set(ids_a)) != len(ids_a):
        raise ValueError(f"cannot pair {sources[0]} with {sources[1]}: ids only in {sources[0]}: {only_a[:5]}, "
                         f"only in {sources[1]}: {only_b[:5]} (or an id repeated); score both on the same split")
    return [(row, by_id[row["id"]]) for row in scores_a]


ALPHA = 0.05  # McNemar significance level, matching the 95 % intervals


def verdict(low: float, high: float) -> str:
    """What a B - A interval says. Example: verdict(-0.02, 0.05) == "includes 0: not distinguishable" """
    if low > 0:
        return "excludes 0: B higher"
    if high < 0:
        return "excludes 0: A higher"
    return "includes 0: not distinguishable"


def conclusion(low: float, high: float, p: float) -> str:
    """Exact match: a method is better only when its interval excludes 0 and McNemar's p < ALPHA.

    Example: conclusion(-0.12, -0.02, 0.125) == "not distinguishable"   (4 to 0 discordant commands)
    """
    if p < ALPHA and low > 0:
        return "B better"
    if p < ALPHA and high < 0:
        return "A better"
    return "not distinguishable"


def _wins(values_a: list[float], values_b: list[float]) -> dict:
    a = sum(1 for x, y in zip(values_a, values_b) if x > y)
    b = sum(1 for x, y in zip(values_a, values_b) if y > x)
    return {"a": a, "b": b, "ties": len(values_a) - a - b}


def compare_scores(scores_a: list[dict], scores_b: list[dict], resamples: int = 2000, seed: int = 0,
                   sources: tuple[str, str] = ("A", "B")) -> dict:
    """The paired comparison of two methods' per-command score rows (robocmd.evaluation.metrics.score_predictions).

    Returns {"a", "b" (the sources), "n", "resamples", "seed",
             "exact_match" and "json_similarity": {"a", "b", "diff" (b - a), "low", "high", "verdict"},
             "mcnemar_p", "exact_wins" and "similarity_wins": {"a", "b", "ties"}};
    "exact_match" also has "conclusion" (``conclusion``: interval and McNemar together).
    """
    pairs = pair_scores(scores_a, scores_b, sources)
    if not pairs:
        raise ValueError(f"{sources[0]} and {sources[1]} score no commands; compare on a non-empty split")
    result: dict = {"a": sources[0], "b": sources[1], "n": len(pairs), "resamples": resamples, "seed": seed}
    columns = {"exact_match": lambda row: 1.0 if row["exact"] else 0.0, "json_similarity": lambda row: row["similarity"]}
    for name, value in columns.items():
        a = [value(x) for x, _ in pairs]
        b = [value(y) for _, y in pairs]
        diff = paired_bootstrap(a, b, resamples=resamples, seed=seed)
        result[name] = {"a": sum(a) / len(a), "b": sum(b) / len(b), **diff,
                        "verdict": verdict(diff["low"], diff["high"])}
        result["exact_wins" if name == "exact_match" else "similarity_wins"] = _wins(a, b)
    result["mcnemar_p"] = mcnemar_exact(result["exact_wins"]["a"], result["exact_wins"]["b"])
    em = result["exact_match"]
    result["exact_match"]["conclusion"] = conclusion(em["low"], em["high"], result["mcnemar_p"])
    return result


def compare_files(path_a: str | Path, path_b: str | Path, reference: str | Path, resamples: int = 2000,
                  seed: int = 0, grounded: bool = False) -> dict:
    """Score two predictions files against ``reference`` (a split file) and compare them; ``grounded``: the
    exact match is grounded (module docstring), ``"grounded": true`` in the result."""
    from robocmd.evaluation.scoring import load_references, score_file

    references = load_references(reference)
    _, scores_a = score_file(path_a, references)
    _, scores_b = score_file(path_b, references)
    if grounded:
        scores_a, scores_b = (_grounded(path, scores, references) for path, scores in ((path_a, scores_a), (path_b, scores_b)))
    result = compare_scores(scores_a, scores_b, resamples=resamples, seed=seed, sources=(str(path_a), str(path_b)))
    return {**result, "reference": str(reference), "grounded": grounded}


def _grounded(path: str | Path, scores: list[dict], references: list[dict]) -> list[dict]:
    """The score rows with ``exact`` made grounded: frames exact and every gold atom right."""
    from robocmd.corpus.jsonl import read_jsonl
    from robocmd.evaluation.metrics import grounded_exact_match
    from robocmd.evaluation.scoring import grounded_reference

    said = {p["id"]: p.get("command") for p in read_jsonl(path, required=("id",))}
    gold = {r["id"]: grounded_reference(r) for r in references}
    return [{**row, "exact": grounded_exact_match(said[row["id"]], gold[row["id"]])} for row in scores]


def format_comparison(result: dict) -> str:
    """A few aligned lines for people; the same figures as the JSON."""
    em, sim = result["exact_match"], result["json_similarity"]
    ew, sw = result["exact_wins"], result["similarity_wins"]
    reference = f" of {result['reference']}" if result.get("reference") else ""
    lines = [
        f"A: {result['a']}",
        f"B: {result['b']}",
        (f"{result['n']} paired commands{reference}; B - A with a 95 % paired-bootstrap interval "
         f"({result['resamples']} resamples, seed {result['seed']})"),
        "",
        f"{'':16} {'A':>6} {'B':>6} {'B - A':>7}   95 % interval",
    ]
    exact = "grounded EM" if result.get("grounded") else "exact match"
    for label, row in ((exact, em), ("JSON similarity", sim)):
        lines.append(f"{label:16} {row['a']:6.3f} {row['b']:6.3f} {row['diff']:+7.3f}   "
                     f"[{row['low']:+.3f}, {row['high']:+.3f}]  {row['verdict']}")
    lines += [
        "",
        f"McNemar exact p (exact match): {result['mcnemar_p']:.4f}   (from the {ew['a'] + ew['b']} commands where only one is exact)",
        f"wins on exact match:  A {ew['a']}, B {ew['b']}, ties {ew['ties']}",
        f"wins on similarity:   A {sw['a']}, B {sw['b']}, ties {sw['ties']}",
        f"{exact}: {em['conclusion']}   (a method is better when its interval excludes 0 and p < {ALPHA})",
    ]
    return "\n".join(lines)
