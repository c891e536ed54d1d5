"""Ask, don't guess (issue 28): the figures on the constructed set of scripts/build_clarify_set.py.

    python scripts/build_clarify_set.py && python scripts/eval_clarify.py       # train+dev (design), test (report)
    python scripts/eval_clarify.py --spans gold                                 # the grounder alone, on gold frames
    python scripts/eval_clarify.py --method guided --limit 5                    # another method, a few cases

End to end (default): each case's sentence through CommandParser (params.yaml's settings, grammar_nlu) with the
case's map; the target element is the predicted one with the gold value's words (at the gold frame position and
element name when there is one there); a case whose frames have no such element is "not reached" and left out of
the rates.
Figures, per split group:
- ambiguous by construction (twin, named, triple with no word that picks): asks (the element is ambiguous or
  absent and the command not executable), guesses (its groundings hold an atom), both named (the question about
  it lists the original and the twin, each with its own description);
- asked when it should not: unique referents of HuRIC's own maps; and words that pick one (the twin is there, but
  a landmark of the element or of its frame is near the original): grounded with the original, not asked;
- absent and ambiguous told apart: the status is the constructed one (absent cases and ambiguous twins);
- answers: resolved after one answer (landmark, room, demonstrative, ordinal, name, located, cancel), per kind,
  and the ones that must not resolve: still several (asked again with fewer, then resolved by "the second one"),
  fits none (asked again), malformed (an error, the result otherwise unchanged); and cancels that act (must be 0).
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.grounding.clarify import settle
from robocmd.grounding.words import words
from robocmd.language.command import element_values
from robocmd.language.semantic_map import SemanticMap
from robocmd.parser import CommandParser

RESOLVING = ("landmark", "room", "demonstrative", "ordinal", "name", "located", "cancel")


def results_of(cases: list[dict], parser: CommandParser | None) -> list[dict]:
    """The first result of every case: through the parser, or (parser None) the gold frames grounded."""
    maps = [SemanticMap.from_json(c["map"]) for c in cases]
    if parser is not None:
        return parser.predict_many([c["sentence"] for c in cases], maps)
    out = []
    for case, semantic_map in zip(cases, maps):
        frames = {"frames": case["gold"]["frames"]}
        out.append({"command": frames, "normalized": case["sentence"], "attempts": [],
                    **settle(frames, case["sentence"], semantic_map)})
    return out


def target_ref(case: dict, result: dict) -> dict | None:
    """The result's entry for the case's element: the same words, at the gold position when there is one there.
    An element with other words is another element (a parse error: "move the bin ... to the studio" read as one
    Goal, "the trash bin from the kitchen to the studio"), so the case is not reached."""
    t = case["target"]
    wanted = words(t["value"])
    refs = [r for r in result.get("references") or [] if words(r["value"]) == wanted]
    same = [r for r in refs if (r["frame"], r["element"], r["index"]) == (t["frame"], t["element"], t["index"])]
    return (same or refs or [None])[0]


def atom_of(result: dict, ref: dict) -> str | None:
    groundings = result["command"].get("groundings") or []
    if ref["frame"] >= len(groundings):
        return None
    found = element_values(groundings[ref["frame"]].get(ref["element"]) or [])
    return found[ref["index"]] if ref["index"] < len(found) else None


def score(cases: list[dict], results: list[dict], parser: CommandParser) -> dict:
    n = defaultdict(int)
    for case, result in zip(cases, results):
        ref = target_ref(case, result)
        if ref is None:
            n["not_reached"] += 1
            continue
        kind, expect = case["kind"], case["expect"]
        asked = ref["status"] in ("ambiguous", "absent") and not result.get("executable")
        if kind == "unique":
            n["unique"] += 1
            n["unique_asked"] += asked
            continue
        if expect in ("attachment", "determiner"):
            n[expect] += 1
            continue
        if kind == "absent":
            n["told"] += 1
            n["told_right"] += ref["status"] == "absent"
            n["absent_asked"] += asked
        elif expect == "grounded":
            n["picked"] += 1
            n["picked_right"] += ref["status"] == "grounded" and atom_of(result, ref) == case["target"]["atom"]
        else:
            n["ambiguous"] += 1
            n["asks"] += asked
            n["guesses"] += atom_of(result, ref) is not None
            n["told"] += 1
            n["told_right"] += ref["status"] == "ambiguous"
            n["both_named"] += _both_named(case, ref)
        _follow_ups(case, result, ref, parser, n)
    return dict(n)


def _both_named(case: dict, ref: dict) -> bool:
    twins = case["twin"] if isinstance(case["twin"], list) else [case["twin"]]
    wanted = {case["target"]["atom"], *twins}
    described = {c["atom"]: c["description"] for c in ref.get("candidates", []) if isinstance(c, dict)}
    return ref["status"] == "ambiguous" and wanted <= set(described) and all(described[a] for a in wanted) \
        and len({described[a] for a in wanted}) == len(wanted)


def _follow_ups(case: dict, result: dict, ref: dict, parser: CommandParser, n: dict) -> None:
    question = result.get("clarification")
    for follow in case.get("follow_ups", []):
        kind = follow["kind"]
        if not question or (question["frame"], question["element"], question["index"]) != \
                (ref["frame"], ref["element"], ref["index"]):
            n["answers_not_first"] += 1
            continue
        n[f"answer_{kind}"] += 1
        after = parser.clarify(result, follow["answer"], case["map"])
        ok = _answered(follow, question, after, ref)
        if ok and "then" in follow:
            ok = _answered(follow["then"], after["clarification"], parser.clarify(after, follow["then"]["answer"],
                                                                             case["map"]), ref)
        n[f"answer_{kind}_ok"] += ok
        if kind == "cancel" and after["command"]["frames"]:
            n["cancel_acted"] += 1


def _answered(follow: dict, question: dict, after: dict, ref: dict) -> bool:
    expect = follow["expect"]
    if expect == "error":
        return bool(after.get("error")) and after.get("clarification") == question
    if expect == "cancel":
        return after.get("cancelled") is True and not after["command"]["frames"] and not after["executable"]
    if expect in ("again", "none"):
        again = after.get("clarification")
        return bool(again) and again["element"] == question["element"] and atom_of(after, ref) is None and (
            expect == "none" or len(again["candidates"]) < len(question["candidates"]))
    if expect == "located":
        found = [r for r in after.get("references", []) if (r["frame"], r["element"], r["index"])
                 == (question["frame"], question["element"], question["index"])]
        return bool(found) and found[0]["status"] == "located" and follow["near"] in found[0]["near"]
    if isinstance(expect, dict) and expect["ordinal"] > len(question["candidates"]):
        return False  # asked as absent, or with fewer candidates: no such one to pick
    atom = question["candidates"][expect["ordinal"] - 1]["atom"] if isinstance(expect, dict) else expect
    return atom_of(after, ref) == atom and (after.get("clarification") or {}).get("element") != question["element"]


def report(name: str, n: dict) -> list[str]:
    def rate(a: str, b: str) -> str:
        return f"{n.get(a, 0) / n[b]:.3f} ({n.get(a, 0)}/{n[b]})" if n.get(b) else "n/a"

    lines = [(f"== {name}: {n.get('ambiguous', 0)} ambiguous, {n.get('picked', 0)} picked by words, "
              f"{n.get('unique', 0)} unique, {n.get('told', 0) - n.get('ambiguous', 0)} absent; "
              f"{n.get('not_reached', 0)} not reached (frames without the element), {n.get('attachment', 0)} with a "
              f"landmark elsewhere in the sentence, {n.get('determiner', 0)} whose determiners decide (left out)"),
             (f"ambiguous: asks {rate('asks', 'ambiguous')}, guesses {rate('guesses', 'ambiguous')}, "
              f"both candidates named {rate('both_named', 'ambiguous')}"),
             (f"unique referent: asks {rate('unique_asked', 'unique')}; words pick one: grounded, not asked "
              f"{rate('picked_right', 'picked')}"),
             f"absent vs ambiguous told apart {rate('told_right', 'told')}"]
    done = sum(n.get(f"answer_{k}_ok", 0) for k in RESOLVING)
    total = sum(n.get(f"answer_{k}", 0) for k in RESOLVING)
    lines.append(f"resolved after one answer {done / total:.3f} ({done}/{total})" if total else "no answers")
    lines.append("  per kind: " + ", ".join(f"{k} {rate(f'answer_{k}_ok', f'answer_{k}')}"
                                            for k in (*RESOLVING, "still_several", "none", "malformed")))
    lines.append(f"  cancels that act: {n.get('cancel_acted', 0)}; answers not asked first (another element "
                 f"first): {n.get('answers_not_first', 0)}")
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set-dir", type=Path, default=Path("data/clarify"))
    ap.add_argument("--method", default="grammar_nlu")
    ap.add_argument("--params", type=Path, default=Path("params.yaml"))
    ap.add_argument("--spans", choices=("predicted", "gold"), default="predicted")
    ap.add_argument("--limit", type=int, help="the first N cases of each split only (a slow method)")
    args = ap.parse_args(argv)
    parser = CommandParser.from_params(args.method, args.params)
    groups = {"train+dev (design)": ("train", "dev"), "test (report only)": ("test",)}
    for name, splits in groups.items():
        cases = []
        for split in splits:
            path = args.set_dir / f"{split}.jsonl"
            if not path.is_file():
                print(f"eval_clarify: {path} is missing; run `python scripts/build_clarify_set.py`", file=sys.stderr)
                return 1
            cases += read_jsonl(path)[: args.limit]
        results = results_of(cases, parser if args.spans == "predicted" else None)
        print("\n".join(report(f"{name}, {args.method if args.spans == 'predicted' else 'gold spans'}",
                               score(cases, results, parser))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
