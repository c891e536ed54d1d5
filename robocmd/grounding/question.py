"""Phase 6 of the grounding, the question: a grounded result that asks when it must, and the answer to its
question, taken.

``settle(command, sentence, map)`` is what the parser adds to a result when the robot gives its map: phases 1-4
(robocmd.grounding.choice) ground the command's values, phase 5 (status) says which are open, and this one asks
the first open question, in sentence order, of an element the action needs (every entry that is ambiguous or
absent, and not a pronoun):

    {"command": {"frames": [...], "groundings": [...]},     # groundings: as robocmd.grounding.choice gives them
     "references": [...],                                   # every element that names a thing: its status
     "clarification": {... "question": "Which mug do you mean: ...?"} or None,
     "executable": false}                                   # true only with frames and no open question

``clarify(result, answer, map)`` takes the person's answer (robocmd.grounding.answer) and gives the next result:
grounded with the chosen entity (pronouns that stood for it follow it), asking again with the candidates left
when the answer fits several, saying so when it fits none, and ``{"frames": []}`` with ``"cancelled": true``
on a cancel: no action. Answers already taken stay in ``chosen`` and ``located``, so that a second question
keeps the first answer. A malformed call (no clarification, an answer that is not text, another map) gets a
result that says why in ``error``, never an exception. The answer re-enters at the choice (phase 4): its entity
is ``chosen`` for that element, and phases 1-6 run again. The shape: grammars/clarification.schema.json
(grammars/groundings.md, "Ask, don't guess"); a clarification:

    {"frame": 0, "frame_name": "Taking", "element": "Theme", "index": 0, "value": "the mug", "reason": "ambiguous",
     "words": "mug", "question": "Which mug do you mean: the one near the sink, or the one on the table?",
     "candidates": [...], "asked": 1, "pending": 0}

    >>> first = parser.predict_many(["take the mug"], [robot_map])[0]                   # doctest: +SKIP
    >>> first["clarification"]["question"]                                              # doctest: +SKIP
    'Which mug do you mean: the one near the sink, or the one on the table?'
    >>> clarify(first, "the one on the table", robot_map)["command"]["groundings"]      # doctest: +SKIP
    [{'Theme': 'mug_2'}]
"""

from __future__ import annotations

from robocmd.grounding.answer import read_answer
from robocmd.grounding.choice import Key, groundings_of, read_values
from robocmd.grounding.describe import describe_candidates
from robocmd.grounding.map_index import index_of
from robocmd.grounding.status import references
from robocmd.grounding.words import singular
from robocmd.language.semantic_map import MapError, SemanticMap

MAX_ANSWER_CHARS = 1000  # as the parser's MAX_CHARS: an answer is one utterance
MAX_LISTED = 5  # candidates a question reads out; the rest stay in "candidates", in rank order


def settle(command: dict, sentence: str, semantic_map: SemanticMap, chosen: list[dict] = (),
           located: list[dict] = (), asked: int = 1) -> dict:
    """The grounded part of a result (module docstring). ``chosen``: [{"frame", "element", "index", "atom"}]
    answered before; ``located``: [{"frame", "element", "index", "near": [atoms]}] (an absent thing placed)."""
    index = index_of(semantic_map)
    picks = {_key(c): index.by_atom[c["atom"]] for c in chosen if c["atom"] in index.by_atom}
    readings = read_values(command, sentence, semantic_map, picks)
    refs = references(command, readings, semantic_map)
    placed = {_key(p): p["near"] for p in located}
    for ref in refs:
        if ref["status"] == "absent" and _key(ref) in placed:
            ref["status"], ref["near"] = "located", placed[_key(ref)]
    question = clarification(command, refs, asked)
    grounded = {**command, "groundings": groundings_of(command, readings)}
    return {"command": grounded, "references": refs, "clarification": question,
            "executable": bool(command["frames"]) and question is None}


def clarify(result: dict, answer, semantic_map) -> dict:
    """The result after ``answer`` to its clarification (module docstring)."""
    if not isinstance(result, dict):
        return _error({}, f"clarify: the result is a {type(result).__name__}, not a parser result (a dict)")
    question = result.get("clarification")
    if not isinstance(question, dict) or not question.get("question"):
        return _error(result, "clarify: the result has no open clarification: nothing to answer "
                              "(a result asks only when it has a \"clarification\"; check \"executable\")")
    if not isinstance(answer, str) or not answer.strip():
        return _error(result, f"clarify: the answer is {answer!r}; give the person's words as text")
    if len(answer) > MAX_ANSWER_CHARS:
        return _error(result, f"clarify: the answer is longer than {MAX_ANSWER_CHARS} characters")
    if semantic_map is None:
        return _error(result, "clarify: no semantic map; give the map the question was asked with")
    try:
        semantic_map = SemanticMap.from_json(semantic_map)
    except MapError as err:
        return _error(result, f"clarify: semantic map: {err}")
    index = index_of(semantic_map)
    missing = [c["atom"] for c in question.get("candidates", []) if c.get("atom") not in index.by_atom]
    if missing:
        return _error(result, f"clarify: candidate {missing[0]!r} is not in this map; give the map the question "
                              "was asked with")
    command = result.get("command") or {}
    if not command.get("frames"):
        return _error(result, "clarify: the result has no frames to ground")
    sentence = result.get("normalized", "")
    read = read_answer(answer, question, semantic_map)  # the answer's EntityNames: built there (phase 2)
    taken = {"answer": answer, "kind": read.kind, **({"note": read.note} if read.note else {})}
    answers = [*result.get("answers", []), taken]
    attempts = [*result.get("attempts", []), {"kind": "clarify", "output": None, "error": None,
                                              "answer": answer, "outcome": read.kind}]
    base = {**result, "answers": answers, "attempts": attempts}
    where = {"frame": question["frame"], "element": question["element"], "index": question["index"]}
    chosen, located = list(result.get("chosen", [])), list(result.get("located", []))
    if read.kind == "cancel":
        return {**base, "command": {"frames": [], "groundings": []}, "references": [], "clarification": None,
                "executable": False, "cancelled": True}
    if read.kind == "chosen":
        chosen.append({**where, "atom": read.entities[0].atom})
    elif read.kind == "located":
        located.append({**where, "near": [e.atom for e in read.entities]})
    else:  # several, none, unclear: the same element, asked again
        again = dict(question, asked=question.get("asked", 1) + 1)
        if read.kind == "several":
            again["candidates"] = describe_candidates(list(read.entities), index)
            again["reason"] = "ambiguous"
        if again["candidates"]:
            again["question"] = f"{read.note} {which_question(again['words'], again['candidates'])}".strip()
        else:  # absent, still: where is it?
            again["question"] = f"{read.note} Where is the {again['words']}?".strip()
        return {**base, "clarification": again, "executable": False}
    return {**base, **settle(command, sentence, semantic_map, chosen, located), "chosen": chosen, "located": located}


def clarification(command: dict, refs: list[dict], asked: int = 1) -> dict | None:
    """The first open question (module docstring), or None when every element the action needs is settled."""
    open_refs = [r for r in refs if r["status"] in ("ambiguous", "absent") and "same_as" not in r]
    if not open_refs:
        return None
    ref = open_refs[0]
    frame = command["frames"][ref["frame"]]
    question = (which_question(ref["words"], ref["candidates"]) if ref["status"] == "ambiguous"
                else absent_question(ref["words"]))
    return {"frame": ref["frame"], "frame_name": frame["frame"], "element": ref["element"], "index": ref["index"],
            "value": ref["value"], "reason": ref["status"], "words": ref["words"], "question": question,
            "candidates": ref.get("candidates", []), "asked": asked, "pending": len(open_refs) - 1}


def which_question(words: str, candidates: list[dict]) -> str:
    """Example: which_question("mug", [{"description": "the one near the sink"}, {"description": "the one on the
    table"}]) == "Which mug do you mean: the one near the sink, or the one on the table?" """
    described = [c["description"] for c in candidates]
    if len(described) > MAX_LISTED:  # nobody weighs 40 options read aloud: the first few, and how to say another
        return (f"Which {words} do you mean? I can see {len(described)}: {', '.join(described[:MAX_LISTED])}, "
                "or another: say where it is.")
    listed = described[0] if len(described) == 1 else ", ".join(described[:-1]) + ", or " + described[-1]
    return f"Which {words} do you mean: {listed}?"


def absent_question(words: str) -> str:
    """Example: absent_question("mug") == "I can't see a mug here. Where is it?"; "keys": "any keys ... are they?" """
    last = words.split()[-1] if words else ""
    if last.endswith("s") and not last.endswith("ss") and singular(last) != last:
        return f"I can't see any {words} here. Where are they?"
    article = "an" if words[:1] in "aeiou" else "a"
    return f"I can't see {article} {words} here. Where is it?"


def _key(entry: dict) -> Key:
    return entry["frame"], entry["element"], entry["index"]


def _error(result: dict, why: str) -> dict:
    """The result as it was (nothing acted on, nothing changed), with ``error`` saying why."""
    attempts = [*result.get("attempts", []), {"kind": "clarify", "output": None, "error": why}]
    return {**result, "error": why, "attempts": attempts, "executable": bool(result.get("executable", False))}
