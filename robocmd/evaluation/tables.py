"""The tables of figures that README.md and docs/*.md quote, rendered from the files of metrics/: the metrics folder's
parent in, Markdown out. scripts/docs_tables.py writes them into the pages between marker comments, and its --check
(tests/test_docs_tables.py) fails a page that differs.

The test split's figures come from metrics/details/<method>.json (every figure unrounded; the headline files of `dvc
metrics show` round them to 4 places), the cross-validation's from metrics/cv.json and metrics/cv_errors.json (stage
cv_report), the seed spread from metrics/seed_spread.json (a line saying so until it exists), the standing probes'
from metrics/probes.json (stage probes), the GPSR paraphrases' from metrics/gpsr_figures.json (stage gpsr), act or
ask from metrics/cv_verifier.json and metrics/act_or_ask.json (stages cv_verifier, act_or_ask). A column of history (a figure of an older commit) is a constant here that
names its commit.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import yaml


def methods(root: Path) -> list[str]:
    """dvc.yaml's `evaluated`: every method the pipeline scores, in its order."""
    dvc = yaml.safe_load((root / "dvc.yaml").read_text(encoding="utf-8"))
    return [m for entry in dvc["vars"] if isinstance(entry, dict) and "evaluated" in entry for m in entry["evaluated"]]


def details(root: Path) -> dict[str, dict]:
    return {m: json.loads((root / f"metrics/details/{m}.json").read_text(encoding="utf-8")) for m in methods(root)
            if (root / f"metrics/details/{m}.json").is_file()}


def read_cv(root: Path) -> dict:
    return json.loads((root / "metrics/cv.json").read_text(encoding="utf-8"))


def f3(value: float | None) -> str:
    """Example: f3(0.6515151) == "0.652"; f3(None) == "—"."""
    return "—" if value is None else f"{value:.3f}"


def interval(value: float, low: float, high: float) -> str:
    """Example: interval(0.697, 0.5909, 0.803) == "0.697 [0.591, 0.803]"."""
    return f"{value:.3f} [{low:.3f}, {high:.3f}]"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])


# The study's test exact match (Llama-3-8B on a GPU, the same 66 test commands), as it reported them: constants, not
# metrics; the methods it did not run have none.
STUDY_EM = {"grammar_nlu": 0.212, "zero_shot": 0.000, "finetuned": 0.363, "hybrid": 0.485}


def results(root: Path) -> str:
    """The README's table: the CV's exact match (656 commands, without and with the map), then the test split's, and
    the study's test exact match."""
    cv, test = read_cv(root)["methods"], details(root)
    order = [m for m in read_cv(root)["ranking"] if m in test] + [m for m in test if m not in cv]
    rows = []
    for m in order:
        em = cv.get(m, {}).get("exact_match")
        em_map = cv.get(f"{m}_map", {}).get("exact_match")
        t = test[m]["test"]
        rows.append([f"`{m}`", interval(em["mean"], em["low"], em["high"]) if em else "—",
                     interval(em_map["mean"], em_map["low"], em_map["high"]) if em_map else "—",
                     interval(t["exact_match"], t["exact_match_low"], t["exact_match_high"]),
                     interval(t["json_similarity"], t["json_similarity_low"], t["json_similarity_high"]),
                     f3(t["failed_rate"]), f3(STUDY_EM.get(m))])
    return table(["method", "CV exact match (656)", "CV, with the map", "test exact match (66)", "test JSON similarity",
                  "test failed", "the study's test EM"], rows)


def test_split(root: Path) -> str:
    """The test split on both similarity scales: sim scores a failed output 0, sim_valid averages valid outputs only."""
    rows = [[f"`{m}`", interval(t["exact_match"], t["exact_match_low"], t["exact_match_high"]),
             interval(t["json_similarity"], t["json_similarity_low"], t["json_similarity_high"]),
             f3(t["json_similarity_valid"]), f3(t["failed_rate"])]
            for m, t in ((m, d["test"]) for m, d in details(root).items())]
    return table(["method", "exact match", "JSON similarity", "sim_valid", "failed"], rows)


def seed_spread(root: Path) -> str:
    """Each method's exact match over the training seeds of metrics/seed_spread.json, when that file exists."""
    path = root / "metrics/seed_spread.json"
    if not path.is_file():
        return "_No seed spread yet: metrics/seed_spread.json does not exist (docs/reproducibility.md)._"
    spread = json.loads(path.read_text(encoding="utf-8"))

    def cell(entry: dict | None) -> str:
        return "—" if not entry else interval(entry["mean"], entry["min"], entry["max"])

    rows = [[f"`{m}`", cell(figures.get("test_em")), cell(figures.get("dev_em"))]
            for m, figures in spread["methods"].items()]
    seeds = ", ".join(str(s) for s in spread["seeds"])
    return (f"Training seeds {seeds}, {spread.get('precision', '?')}; mean [min, max] over the seeds:\n\n"
            + table(["method", "test EM mean [min, max]", "dev EM mean [min, max]"], rows))


def trust(root: Path) -> str:
    """Test parts: the share of non-commands acted on (overall, and the four kinds that name an action), the share of
    commands turned away, the exact match of the as-typed and wrapped variants, and the ECE."""
    kinds = ("prohibition", "report", "question_about_action", "mention")
    rows = []
    for m, d in details(root).items():
        t = d["trust"]
        by_kind = [f3(t["false_action_by_category"].get(k)) for k in kinds]
        rows.append([f"`{m}`", f3(t["false_action_rate"]), *by_kind, f3(t["false_abstain_rate"]),
                     f3(t["exact_match_typed"]), f3(t["exact_match_wrapped"]), f3(t["ece"])])
    return table(["method", "false action", "prohibition", "report", "question", "mention", "false abstain", "EM typed",
                  "EM wrapped", "ECE"], rows)


def map_test(root: Path) -> str:
    """The test split with each command's map: frames exact, gold grounded elements right, both at once."""
    rows = [[f"`{m}`", f3(d["map"]["exact_match"]), f3(d["map"]["grounding_accuracy"]), f3(d["map"]["grounded_em"])]
            for m, d in details(root).items() if m != "zero_shot"]
    return table(["method (test, with the map)", "em_map (frames exact)", "grounding_accuracy", "grounded_em"], rows)


def cv_methods(root: Path) -> str:
    """Per method, by CV exact match: EM with its pooled 95 % interval, per fold, JSON similarity, ECE as run and
    cross-fitted (each fold's power fitted on the other four), each with its bootstrap interval."""
    cv = read_cv(root)
    rows = []
    for name in cv["ranking"]:
        m = cv["methods"][name]
        em, ece, ecx = m["exact_match"], m["ece"], m["ece_cross_fitted"]
        folds = " ".join(f"{v:.3f}" for v in em["folds"])
        similarity = f"{m['json_similarity']['mean']:.3f}"
        rows.append([f"`{name}`", interval(em["mean"], em["low"], em["high"]), folds, similarity,
                     interval(ece["value"], ece["low"], ece["high"]), interval(ecx["value"], ecx["low"], ecx["high"])])
    return table(["method", "exact match", "per fold", "JSON similarity", "ECE as run", "ECE cross-fitted"], rows)


def cv_best(root: Path) -> str:
    """Every method against the first of the ranking: EM difference with its paired interval, McNemar p, wins."""
    cv = read_cv(root)
    best, rows = cv["ranking"][0], []
    for c in cv["comparisons"]:
        if best not in (c["a"], c["b"]):
            continue
        other, sign = (c["b"], 1) if c["a"] == best else (c["a"], -1)
        low, high = sorted((sign * c["low"], sign * c["high"]))
        wins_best, wins_other = (c["wins_a"], c["wins_b"]) if c["a"] == best else (c["wins_b"], c["wins_a"])
        verdict = {"not distinguishable": "not distinguishable", "A better": f"`{c['a']}` better",
                   "B better": f"`{c['b']}` better"}[c["conclusion"]]
        p = f"{c['mcnemar_p']:.3g}" if c["mcnemar_p"] >= 0.001 else "< 0.001"
        difference = f"{sign * c['diff']:+.3f} [{low:+.3f}, {high:+.3f}]"
        rows.append([f"`{other}`", difference, p, f"{wins_best} : {wins_other}", verdict])
    return table([f"`{best}` against", f"EM difference (other - `{best}`)", "McNemar p", f"wins `{best}` : other",
                  "verdict"], rows)


def cv_pairs(root: Path) -> str:
    """Every pair at once: EM difference row - column in points, * where the pair is told apart."""
    cv = read_cv(root)
    ranking, pairs = cv["ranking"], {(c["a"], c["b"]): c for c in cv["comparisons"]}
    rows = []
    for row in ranking:
        cells = []
        for col in ranking:
            c, sign = (pairs.get((col, row)), 1) if (col, row) in pairs else (pairs.get((row, col)), -1)
            told_apart = c is not None and c["conclusion"] != "not distinguishable"
            cells.append("" if c is None else f"{100 * sign * c['diff']:+.1f}" + ("*" if told_apart else ""))
        rows.append([f"`{row}`"] + cells)
    return table(["row - column (points)"] + [f"`{n}`" for n in ranking], rows)


ERROR_COLUMNS = ("guided_map", "grammar_nlu_map", "constrained_map")  # guided and its two sides, with the map


def cv_errors(root: Path) -> str:
    """guided's errors and its two sides' by category (metrics/cv_errors.json: the CV's out-of-fold answers outside
    the test split), then the annotation-inconsistency ceiling over those commands."""
    path = root / "metrics/cv_errors.json"
    if not path.exists():
        return "(no metrics/cv_errors.json yet: `.venv/bin/dvc repro cv/dvc.yaml` writes it)"
    figures = json.loads(path.read_text())
    methods = {n: figures["methods"][n] for n in ERROR_COLUMNS if n in figures["methods"]}
    rows = [[category] + [str(m["categories"][category]["errors"]) for m in methods.values()]
            for category in next(iter(methods.values()))["categories"]]
    rows.append(["**wrong, of commands**"] + [f"{m['errors']} of {m['commands']}" for m in methods.values()])
    bound = figures["ceiling"]
    return (table(["error"] + [f"`{n}`" for n in methods], rows) +
            f"\n\nAnnotation inconsistency over these {bound['commands']} commands: {_count(bound['inconsistent_groups'], 'group')}"
            f" of twins annotated two ways, {_count(bound['unavoidable_errors'], 'unavoidable error')}, an exact-match "
            f"ceiling of {bound['ceiling']:.4f}.")


def read_gpsr(root: Path) -> dict | None:
    path = root / "metrics/gpsr_figures.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None


NO_GPSR = "_No GPSR figures yet: metrics/gpsr_figures.json does not exist (`.venv/bin/dvc repro gpsr`)._"


def _pair(runs: dict, method: str, pick: Callable[[dict], float | None]) -> str:
    """A method's figure without and with the map: "0.832 / 0.842" (— for a run not made)."""
    return " / ".join(f3(pick(runs[name])) if name in runs else "—" for name in (method, f"{method}_map"))


def _gpsr_methods(runs: dict) -> list[str]:
    return list(dict.fromkeys(name.removesuffix("_map") for name in runs))


def gpsr(root: Path) -> str:
    """The README's GPSR table (stage gpsr): per method, without / with the arena map, the framed commands' acted,
    right action, named things kept and both; the frame-less commands read as another action and those that say
    what the robot cannot do; the mixed ones whose doable part is held back until confirmed."""
    found = read_gpsr(root)
    if found is None:
        return NO_GPSR
    runs = found["runs"]
    rows = [[f"`{m}`", *(_pair(runs, m, lambda r, f=f: r[f]) for f in ("acted", "right", "kept", "both")),
             *(_pair(runs, m, lambda r, f=f: r["frameless"].get(f)) for f in ("another", "stated")),
             _pair(runs, m, lambda r: r.get("mixed", {}).get("held"))] for m in _gpsr_methods(runs)]
    n, other = found["framed"], found["frameless"]
    mixed = next((r["mixed"]["commands"] for r in runs.values() if "mixed" in r), "?")
    return table(["method: no map / map", f"acted ({n})", "right action", "named things kept", "both",
                  f"frame-less ({other}): another action", "says what it cannot do",
                  f"mixed ({mixed}): held back"], rows)


def gpsr_actions(root: Path) -> str:
    """The GPSR figures per action (a form's first command predicate), per method, without / with the arena map."""
    found = read_gpsr(root)
    if found is None:
        return NO_GPSR
    runs = found["runs"]
    first = {}  # action -> its figures in the first run that has it (its count, and whether it is framed)
    for r in runs.values():
        for action, row in r["by_action"].items():
            first.setdefault(action, row)
    rows = []
    for action, row in first.items():
        framed = "right" in row
        for m in _gpsr_methods(runs):
            def cell(name: str, action=action, m=m) -> str:
                return _pair(runs, m, lambda r: r["by_action"].get(action, {}).get(name))
            rows.append([action, str(row["commands"]), f"`{m}`", cell("acted"),
                         *(cell(f) if framed else "—" for f in ("right", "kept", "both")),
                         "—" if framed else cell("another")])
    return table(["action", "commands", "method: no map / map", "acted", "right action", "named things kept", "both",
                  "read as another action"], rows)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def read_probes(root: Path) -> dict:
    return json.loads((root / "metrics/probes.json").read_text(encoding="utf-8"))


def share(n: dict, right: str, total: str) -> str:
    """Example: share({"a": 3953, "b": 3957}, "a", "b") == "0.999 (3953/3957)"; "n/a" with no case."""
    return f"{n.get(right, 0) / n[total]:.3f} ({n.get(right, 0)}/{n[total]})" if n.get(total) else "n/a"


RESOLVING = ("landmark", "room", "demonstrative", "ordinal", "name", "located", "cancel")
# train+dev with the grounder of HEAD f7c1b12 (listed words only), on the set it built: history, not metrics/
CLARIFY_BEFORE = ("1.000 (1608/1608)", "0 of 1608", "1.000 (1608/1608)", "0.025 (18/721)", "0.973 (253/260)",
                  "0.991 (2263/2284)", "0.999 (3964/3968)", "0 of 1173")


def clarify(root: Path) -> str:
    """Asking back (metrics/probes.json clarify): grammar_nlu end to end on the constructed set, beside f7c1b12."""
    groups = read_probes(root)["clarify"]
    for n in groups.values():
        n["resolved"] = sum(n.get(f"answer_{k}", 0) for k in RESOLVING)
        n["resolved_ok"] = sum(n.get(f"answer_{k}_ok", 0) for k in RESOLVING)
    rows = [("ambiguous by construction: asks", "≥ 0.95", lambda n: share(n, "asks", "ambiguous")),
            ("ambiguous: guesses an atom", "0", lambda n: f"{n.get('guesses', 0)} of {n.get('ambiguous', 0)}"),
            ("ambiguous: both candidates named in the question", "≥ 0.95", lambda n: share(n, "both_named", "ambiguous")),
            ("unique referent (HuRIC's maps): asks", "≤ 0.02", lambda n: share(n, "unique_asked", "unique")),
            ("the words pick one: grounded, not asked", "≥ 0.90", lambda n: share(n, "picked_right", "picked")),
            ("absent and ambiguous told apart", "≥ 0.95", lambda n: share(n, "told_right", "told")),
            ("resolved after one answer", "≥ 0.90", lambda n: share(n, "resolved_ok", "resolved")),
            ("cancels that act", "0", lambda n: f"{n.get('cancel_acted', 0)} of {n.get('answer_cancel', 0)}")]
    body = table(["figure", "target", "train+dev before (f7c1b12)", "train+dev", "test"],
                 [[what, target, before, cell(groups["train+dev"]), cell(groups["test"])]
                  for (what, target, cell), before in zip(rows, CLARIFY_BEFORE)])
    n = groups["train+dev"]
    return (body + f"\n\nLeft out of train+dev: {n.get('not_reached', 0)} cases not reached (frames without the element), "
            f"{n.get('determiner', 0)} twins whose determiners decide, {n.get('attachment', 0)} with a landmark elsewhere "
            f"in the sentence.")


# the grounder of HEAD f7c1b12 (listed words only) on the same splits: accuracy, in the map, wrong atoms
GROUNDING_BEFORE = {"train": ("0.916", "0.967", "36"), "dev": ("0.911", "0.981", "6"),
                    "train+dev": ("0.916", "0.968", "42"), "test": ("0.909", "0.948", "2")}


def grounding_gold(root: Path) -> str:
    """The grounder alone on gold frames (metrics/probes.json grounding), beside the grounder of f7c1b12."""
    rows = []
    for split, g in read_probes(root)["grounding"].items():
        accuracy, in_map, wrong = GROUNDING_BEFORE[split]
        name = {"train+dev": "train + dev", "test": "test (once, at the end; never tuned on)"}.get(split, split)
        rows.append([name, str(g["elements"]), f"{accuracy} -> {g['accuracy']:.3f}",
                     f"{in_map} -> {g['in_map_right'] / g['in_map']:.3f} ({g['in_map_right']} of {g['in_map']})",
                     f"{wrong} -> {g['wrong']} (in the map: {g['wrong_in_map']})"])
    return table(["split", "gold elements with a grounded head", "grounding accuracy", "on gold atoms in the map",
                  "wrong atoms"], rows)


def determiners(root: Path) -> str:
    """The determiner cases (metrics/probes.json determiners): grammar_nlu end to end, and the grounder alone."""
    probes = read_probes(root)
    end, gold = probes["determiners"], probes["determiners_gold_spans"]
    what = {"indefinite": "indefinites with several fitting entities act, grounded to one of them",
            "plural": 'plurals and "both" ground every fitting entity',
            "superlative": "superlatives of place pick the nearest (farthest), the map holding the robot",
            "definite": "definite singulars still ask"}
    rows = [[text, "≥ 0.95", share(end["train+dev"], f"{k}_right", k), share(end["test"], f"{k}_right", k),
             share(gold["train+dev"], f"{k}_right", k)] for k, text in what.items()]
    return (table(["figure", "target", "train+dev", "test", "train+dev, the grounder alone (gold spans)"], rows)
            + f"\n\n{end['train+dev']['not_reached']} of {end['train+dev']['cases']} train+dev cases are not reached "
            f"end to end (grammar_nlu's frames lack the element), {end['test']['not_reached']} of {end['test']['cases']} "
            "of test.")


def realizer(root: Path) -> str:
    """The realizer's round trip (metrics/probes.json realizer): same frames, per split."""
    rows = [[split, f"{r['right']} of {r['commands']}", f3(r["right"] / r["commands"])]
            for split, r in read_probes(root)["realizer"].items()]
    return table(["split", "same frames", "share"], rows)


def act_or_ask(root: Path) -> str:
    """Act or ask on the CV (metrics/cv_verifier.json): each form cross-fitted at the shipped epsilon, per fold of the
    shipped form, and the confident errors left; then dev and test as an integrator runs it (metrics/act_or_ask.json)."""
    cv = json.loads((root / "metrics/cv_verifier.json").read_text(encoding="utf-8"))
    shipped = cv["shipped"]["form"]
    forms = {f"act when the {name} reaches t" + (" (shipped)" if name == shipped else ""): f
             for name, f in cv["forms"].items()}
    sets = read_cv(root).get("trust", {}).get(cv["method"])
    if sets:  # stage cv_report's reading sets, at the same epsilon
        forms["act on a one-reading set"] = {**sets, "holds": sum(f["holds"] for f in sets["folds"])}
    rows = []
    for name, f in forms.items():
        asked = f["asked"]
        rows.append([name,
                     f"{f['acted']} of {f['commands']}", f3(f["acted_right"]), f3(f["acted_right_grounded"]),
                     f"{f3(f['help_rate'])} ({asked['confirm']} / {asked['choose']} / {asked['repeat']})",
                     f3(f["success"]), f"{f['holds']} of {len(f['folds'])}"])
    out = [f"CV, {cv['commands']} commands with the map, cross-fitted, epsilon {cv['epsilon']}:", "",
           table(["form", "acted on", "right among acted", "grounded-right among acted",
                  "help rate (confirm / choose / say again)", "right reading acted on or offered",
                  "bound holds (folds)"], rows), ""]
    folds = [[str(i), f"{x['threshold']:.2f}", f"{x['acted']} of {x['commands']}", f3(x["acted_error"]),
              f3(x["bound"]), "yes" if x["holds"] else "no"] for i, x in enumerate(cv["forms"][shipped]["folds"])]
    out += [f"The shipped form ({shipped}) per fold, its threshold calibrated on the other folds:", "",
            table(["fold", "threshold", "acted on", "error among acted", "epsilon + slack", "holds"], folds), ""]
    errors = ", ".join(f"{kind} {e['errors']}" for kind, e in cv["confident_errors"].items()) or "none"
    out.append(f"Confident errors left (acted on and wrong, by kind): {errors}.")
    path = root / "metrics/act_or_ask.json"
    if path.is_file():
        run = json.loads(path.read_text(encoding="utf-8"))
        rows = [[split, f"{run[split]['acted']} of {run[split]['commands']}", f3(run[split]["acted_right"]),
                 f3(run[split]["acted_right_grounded"]), f3(run[split]["help_rate"]), f3(run[split]["success"]),
                 f"{run[f'noncommands_{split}']['asked']} of {run[f'noncommands_{split}']['commands']}",
                 f"{run[f'noncommands_{split}']['prohibitions_asked']} of {run[f'noncommands_{split}']['prohibitions']}"]
                for split in ("dev", "test")]
        out += ["", "`CommandParser.from_params(\"guided\")` with each command's map (stage act_or_ask):", "",
                table(["split", "acted on", "right among acted", "grounded-right among acted", "help rate",
                       "right reading acted on or offered", "non-commands asked about", "prohibitions asked about"],
                      rows)]
        if "time" in run:
            t = run["time"]
            out += ["", f"The verifier's p50: {t['verifier_p50_ms']} ms per command, beside guided's "
                        f"{t['guided_p50_ms']} ms, one command at a time ({t['commands']} test commands, {t['cpu']})."]
    return "\n".join(out)


TABLES: dict[str, Callable[[Path], str]] = {
    "results": results, "seed_spread": seed_spread, "test_split": test_split, "trust": trust, "map_test": map_test,
    "cv_methods": cv_methods, "cv_best": cv_best, "cv_pairs": cv_pairs, "cv_errors": cv_errors,
    "clarify": clarify, "grounding_gold": grounding_gold, "determiners": determiners, "realizer": realizer,
    "gpsr": gpsr, "gpsr_actions": gpsr_actions, "act_or_ask": act_or_ask,
}
GROUPS = {"cv": ["cv_methods", "cv_best", "cv_pairs"]}
