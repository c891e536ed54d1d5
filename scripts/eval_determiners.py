"""The determiner figures (issue 40) on the cases of scripts/build_determiner_set.py: two entities fit the words.

    python scripts/build_determiner_set.py && python scripts/eval_determiners.py     # train+dev (design), test
    python scripts/eval_determiners.py --spans gold                                  # the grounder alone

End to end (default): each case's sentence through CommandParser (params.yaml's settings, grammar_nlu) with the
case's map; the case's element is the predicted one with the case's words (scripts/eval_clarify.py's target_ref);
a case whose frames lack it is "not reached" and left out of the rates. Figures, per split group:
- indefinites act: the element grounded (not asked about) to one of the two (original, twin); another element of
  the command may still ask ("disconnect a tv from the socket", no socket in the map);
- plurals ground every fitting entity: the element's atoms are both, a list;
- superlatives pick the nearest (farthest) to the robot: the element grounded to the expected atom;
- definite singulars still ask: the element ambiguous, not executable, no atom.
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

from eval_clarify import results_of, target_ref

from robocmd.corpus.jsonl import read_jsonl
from robocmd.parser import CommandParser

FIGURES = (("indefinite", "indefinites act, grounded to one of them", "≥ 0.95"),
           ("plural", "plurals and \"both\" ground every fitting entity", "≥ 0.95"),
           ("superlative", "superlatives of place pick the expected one (the map holds the robot)", "≥ 0.95"),
           ("definite", "definite singulars still ask", "≥ 0.95"))


def atoms_of(result: dict, ref: dict) -> list[str]:
    groundings = result["command"].get("groundings") or []
    if ref["frame"] >= len(groundings):
        return []
    found = groundings[ref["frame"]].get(ref["element"])
    return [] if found is None else [found] if isinstance(found, str) else list(found)


def right(case: dict, result: dict, ref: dict) -> bool:
    atoms, pair = atoms_of(result, ref), {case["target"]["atom"], case["twin"]}
    if case["kind"] == "indefinite":
        return ref["status"] == "grounded" and len(atoms) == 1 and atoms[0] in pair
    if case["kind"] == "plural":
        return set(atoms) == pair and len(atoms) == 2
    if case["kind"] == "superlative":
        return ref["status"] == "grounded" and atoms == [case["expect"]]
    return ref["status"] == "ambiguous" and not result.get("executable") and not atoms


def score(cases: list[dict], results: list[dict]) -> dict:
    n: dict[str, int] = defaultdict(int)
    for case, result in zip(cases, results):
        ref = target_ref(case, result)
        if ref is None:
            n["not_reached"] += 1
            continue
        n[case["kind"]] += 1
        n[f"{case['kind']}_right"] += right(case, result, ref)
    return dict(n)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set-dir", type=Path, default=Path("data/determiners"))
    ap.add_argument("--method", default="grammar_nlu")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--spans", choices=("predicted", "gold"), default="predicted")
    args = ap.parse_args(argv)
    parser = CommandParser.from_params(args.method, args.params)
    for name, splits in {"train+dev (design)": ("train", "dev"), "test (report only)": ("test",)}.items():
        cases = []
        for split in splits:
            path = args.set_dir / f"{split}.jsonl"
            if not path.is_file():
                print(f"eval_determiners: {path} is missing; run `python scripts/build_determiner_set.py`",
                      file=sys.stderr)
                return 1
            cases += read_jsonl(path)
        n = score(cases, results_of(cases, parser if args.spans == "predicted" else None))
        print(f"== {name}, {args.method if args.spans == 'predicted' else 'gold spans'}: {len(cases)} cases, "
              f"{n.get('not_reached', 0)} not reached (frames without the element)")
        for kind, what, target in FIGURES:
            total = n.get(kind, 0)
            rate = f"{n.get(kind + '_right', 0) / total:.3f} ({n.get(kind + '_right', 0)}/{total})" if total else "n/a"
            print(f"  {what} (target {target}): {rate}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
