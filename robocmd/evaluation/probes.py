"""The standing probes, scored by stage `probes` (stages/probes.py) into metrics/probes.json: asking back and the
determiners on the sets of robocmd.evaluation.probe_sets, the grounder alone on gold frames, and the realizer's round
trip. Counts, not rates, so that `dvc metrics diff` shows what moved and docs_tables writes "0.999 (3953/3957)".

Each scorer takes the results a parser gave (or ``settle`` on the gold frames), never the parser's class: the
parser sits above this layer, and the stage builds it.

- ``clarify_counts``: end to end, the target element is the predicted one with the gold value's words (at the gold
  frame position and element name when there is one there); a case whose frames have no such element is
  ``not_reached`` and left out of the rates. Ambiguous by construction (twin, named, triple with no word that
  picks): ``asks`` (the element ambiguous or absent and the command not executable), ``guesses`` (its groundings
  hold an atom), ``both_named`` (the question lists the original and the twin, each with its own description).
  Asked when it should not: ``unique_asked`` of ``unique`` (HuRIC's own maps); ``picked_right`` of ``picked`` (a
  landmark of the element or its frame is near the original). ``told_right`` of ``told``: absent and ambiguous told
  apart. Answers: ``answer_<kind>_ok`` of ``answer_<kind>`` per kind (RESOLVING resolve after one; still_several,
  none and malformed must not), ``cancel_acted`` (must be 0), ``answers_not_first`` (another element asked first).
- ``determiner_counts``: ``<kind>_right`` of ``<kind>``: indefinites act, grounded to one of the two; plurals ground
  both; superlatives the expected one; definite singulars still ask (ambiguous, not executable, no atom).
- ``grounding_counts``: the gold frames grounded on the command's map (the gold spans): accuracy over the gold
  elements with a grounded head (robocmd.evaluation.metrics.grounding_accuracy), right of those whose gold atom is
  in the map (HuRIC grounds pronouns to atoms its maps do not list), wrong atoms (another atom than the gold one; a
  miss that asks is not wrong), and the failures per kind (KINDS).
- ``round_trip_counts``: each gold command said in plain words (robocmd.language.realize, without its sentence),
  parsed back, and the commands whose frames (names, in order) equal the gold's.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Callable

from robocmd.corpus.huric import gold_command
from robocmd.evaluation.metrics import grounding_accuracy
from robocmd.grounding.choice import ground
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.mention import read_mention
from robocmd.grounding.question import settle
from robocmd.grounding.words import ROBOT_WORDS, SPEAKER_WORDS, entity_names, words
from robocmd.language.command import element_values
from robocmd.language.realize import realize
from robocmd.language.semantic_map import SemanticMap

RESOLVING = ("landmark", "room", "demonstrative", "ordinal", "name", "located", "cancel")
DETERMINER_KINDS = ("indefinite", "plural", "superlative", "definite")
KINDS = ("pronoun", "me/you", "not in map", "same type", "multi-word", "no lexical match")


def gold_results(cases: list[dict]) -> list[dict]:
    """Each case's gold frames grounded on its map, in the shape of a parser's result: the grounder alone."""
    out = []
    for case in cases:
        frames = {"frames": case["gold"]["frames"]}
        out.append({"command": frames, "normalized": case["sentence"], "attempts": [],
                    **settle(frames, case["sentence"], SemanticMap.from_json(case["map"]))})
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


def atoms_of(result: dict, ref: dict) -> list[str]:
    """The atoms the result grounds ``ref``'s element to, in order."""
    groundings = result["command"].get("groundings") or []
    if ref["frame"] >= len(groundings):
        return []
    return element_values(groundings[ref["frame"]].get(ref["element"]) or [])


def atom_of(result: dict, ref: dict) -> str | None:
    found = atoms_of(result, ref)
    return found[ref["index"]] if ref["index"] < len(found) else None


def clarify_counts(cases: list[dict], results: list[dict], clarify: Callable[[dict, object, dict], dict]) -> dict:
    """The counts of the module docstring; ``clarify(result, answer, map)``: the parser's answer to an answer."""
    n: dict[str, int] = defaultdict(int)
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
        _follow_ups(case, result, ref, clarify, n)
    return dict(sorted(n.items()))


def _both_named(case: dict, ref: dict) -> bool:
    twins = case["twin"] if isinstance(case["twin"], list) else [case["twin"]]
    wanted = {case["target"]["atom"], *twins}
    described = {c["atom"]: c["description"] for c in ref.get("candidates", []) if isinstance(c, dict)}
    return ref["status"] == "ambiguous" and wanted <= set(described) and all(described[a] for a in wanted) \
        and len({described[a] for a in wanted}) == len(wanted)


def _follow_ups(case: dict, result: dict, ref: dict, clarify, n: dict) -> None:
    question = result.get("clarification")
    for follow in case.get("follow_ups", []):
        kind = follow["kind"]
        # a question about something else comes first: another referent, or whether to do the part the robot can
        # ("I can't clean the mirror. Should I still ...?", robocmd.policy.hold_back)
        if not question or (question.get("frame"), question.get("element"), question.get("index")) != \
                (ref["frame"], ref["element"], ref["index"]):
            n["answers_not_first"] += 1
            continue
        n[f"answer_{kind}"] += 1
        after = clarify(result, follow["answer"], case["map"])
        ok = _answered(follow, question, after, ref)
        if ok and "then" in follow:
            ok = _answered(follow["then"], after["clarification"],
                           clarify(after, follow["then"]["answer"], case["map"]), ref)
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


def _determiner_right(case: dict, result: dict, ref: dict) -> bool:
    atoms, pair = atoms_of(result, ref), {case["target"]["atom"], case["twin"]}
    if case["kind"] == "indefinite":
        return ref["status"] == "grounded" and len(atoms) == 1 and atoms[0] in pair
    if case["kind"] == "plural":
        return set(atoms) == pair and len(atoms) == 2
    if case["kind"] == "superlative":
        return ref["status"] == "grounded" and atoms == [case["expect"]]
    return ref["status"] == "ambiguous" and not result.get("executable") and not atoms


def determiner_counts(cases: list[dict], results: list[dict]) -> dict:
    n: dict[str, int] = defaultdict(int)
    n["cases"] = len(cases)
    n["not_reached"] = 0
    for case, result in zip(cases, results):
        ref = target_ref(case, result)
        if ref is None:
            n["not_reached"] += 1
            continue
        n[case["kind"]] += 1
        n[f"{case['kind']}_right"] += _determiner_right(case, result, ref)
    return dict(sorted(n.items()))


def failure_kind(value: str, atom: str, semantic_map: SemanticMap) -> str:
    """Why the grounder missed a gold atom: the first of KINDS that applies (module docstring)."""
    mention = read_mention(value)
    if mention.pronoun:
        return "pronoun"
    if len(mention.head) == 1 and mention.head[0] in SPEAKER_WORDS | ROBOT_WORDS:
        return "me/you"
    entity = semantic_map.entity(atom)
    if entity is None:
        return "not in map"
    if sum(1 for e in semantic_map.entities if e.type == entity.type) > 1:
        return "same type"
    if any(" " in name for name in entity_names(entity)):
        return "multi-word"
    return "no lexical match"


def grounding_failures(records: list[dict],
                       vocabulary: dict[str, set[str]] | None = None) -> tuple[float, list[dict], list[bool]]:
    """(grounding accuracy, every gold atom missed with its kind, whether each gold atom in the map was named)."""
    golds, preds, failures, in_map = [], [], [], []
    for record in records:
        gold = gold_command(record, grounded=True)
        semantic_map = SemanticMap.from_json(record["map"])
        use_vocabulary(semantic_map, vocabulary)
        predicted = {"frames": gold["frames"], "groundings": ground(gold, record["tokens"], semantic_map)}
        golds.append(gold)
        preds.append(predicted)
        for i, links in enumerate(gold["groundings"]):
            for element, atoms in links.items():
                said = element_values(predicted["groundings"][i].get(element) or [])
                values = element_values(gold["frames"][i]["elements"][element])
                for k, atom in enumerate(element_values(atoms)):
                    right = k < len(said) and said[k] == atom
                    if semantic_map.entity(atom) is not None:
                        in_map.append(right)
                    if not right:
                        failures.append({"id": record["id"], "sentence": record["sentence"], "element": element,
                                         "value": values[k], "gold": atom, "in_map": semantic_map.entity(atom) is not None,
                                         "predicted": said[k] if k < len(said) else None,
                                         "kind": failure_kind(values[k], atom, semantic_map)})
    return grounding_accuracy(preds, golds), failures, in_map


def grounding_counts(records: list[dict], vocabulary: dict[str, set[str]] | None = None) -> dict:
    """Example: grounding_counts(train)["in_map_right"] == 961 of ["in_map"] == 976 on HuRIC's train + dev."""
    accuracy, failures, in_map = grounding_failures(records, vocabulary)
    kinds = Counter(f["kind"] for f in failures)
    wrong = [f for f in failures if f["predicted"] is not None]
    return {"commands": len(records), "elements": _elements(records), "accuracy": accuracy, "in_map": len(in_map),
            "in_map_right": sum(in_map), "wrong": len(wrong), "wrong_in_map": sum(f["in_map"] for f in wrong),
            "failures": {kind: kinds[kind] for kind in KINDS}}


def _elements(records: list[dict]) -> int:
    """The gold elements with a grounded head (each value of a linked element counts once)."""
    return sum(len(element_values(atoms)) for r in records for links in gold_command(r, grounded=True)["groundings"]
               for atoms in links.values())


def frame_names(command: dict) -> list[str]:
    return [f["frame"] for f in command.get("frames", [])]


def round_trip_counts(records: list[dict], parse: Callable[[str], dict]) -> tuple[dict, list[tuple]]:
    """({"commands", "right"}, the misses as (record, what was said, the command parsed back)); ``parse(text)``: the
    parser's command for a text, without a map (the realized words alone must carry the frames)."""
    misses = []
    for record in records:
        said = realize(record["command"])
        back = parse(said)
        if frame_names(back) != frame_names(record["command"]):
            misses.append((record, said, back))
    return {"commands": len(records), "right": len(records) - len(misses)}, misses
