"""The question a reading's words open before any verdict: a pronoun that stands for nothing.

"put it on the table" said to a robot with nothing said before: "it" has no antecedent in the command, and the
grounding finds none. Acting would put something on the table that nobody named, so the robot asks "What should I
put on the table?" (``clarification`` of reason "pronoun"), unless the caller keeps a dialogue and gives the last
thing named (``referent``: an atom of the map), which "it" then is. The answer ("the mug") takes the pronoun's
place and is grounded against the map like any words (a referent question may follow: "Which mug?").
Only with a map (the result holds ``references``): without one, nothing is grounded, and nothing is asked.
"""

from __future__ import annotations

from robocmd.language.command import canonical_text
from robocmd.reading_words import unresolved_pronouns

PLACE_ELEMENTS = frozenset({"Goal", "Location", "Source", "Ground", "Area", "Path"})
MAX_ANSWER_CHARS = 1000


def pronoun_question(command: dict, frame: int, element: str) -> str:
    """"What should I put on the table?" for Theme "it" of "put it on the table"; "Where should I ...?" for a place."""
    from robocmd.language.realize import confirmation

    rest = dict(command["frames"][frame])
    rest["elements"] = {e: v for e, v in rest["elements"].items() if e != element}
    said = confirmation({"frames": [rest]}).removeprefix("I will ").rstrip(".")  # "put on the table"
    return f"{'Where' if element in PLACE_ELEMENTS else 'What'} should I {said}?"


def word_questions(result: dict, referent: str | None = None, sentence: str | None = None) -> dict:
    """The result with the pronoun question open (module docstring), or the caller's ``referent`` grounding the
    pronoun; unchanged without a map, without frames, or with every pronoun standing for something."""
    command = result.get("command") or {}
    if "references" not in result or not command.get("frames"):
        return result
    sentence = sentence if sentence is not None else result.get("stripped") or result.get("normalized") or ""
    found = unresolved_pronouns(command, result["references"], sentence)
    if not found:
        return result
    i, element, k, value = found[0]
    if referent:
        groundings = [dict(g) for g in command.get("groundings") or [{} for _ in command["frames"]]]
        if i < len(groundings):
            groundings[i].setdefault(element, referent)
        entry = {"frame": i, "element": element, "index": k, "value": value, "status": "grounded", "atom": referent,
                 "match": {"how": "caller"}}
        kept = [r for r in result["references"] if (r["frame"], r["element"], r["index"]) != (i, element, k)]
        return word_questions({**result, "command": {**command, "groundings": groundings},
                               "references": [*kept, entry]}, None, sentence)
    asked = {"reason": "pronoun", "frame": i, "frame_name": command["frames"][i]["frame"], "element": element,
             "index": k, "value": value, "question": pronoun_question(command, i, element), "asked": 1}
    out = {**result, "clarification": asked, "executable": False}
    if result.get("clarification"):
        out["clarification_after"] = result["clarification"]
    return out


def take_pronoun_answer(result: dict, answer, semantic_map=None) -> dict:
    """The result after the answer to a pronoun question: the pronoun's value becomes the answer's words ("the
    mug"), grounded against the map (a referent question may follow), or the action is called off. Never raises."""
    from robocmd.grounding.question import settle
    from robocmd.language.semantic_map import MapError, SemanticMap
    from robocmd.text.answer_words import answer_words, is_cancel
    from robocmd.text.normalize import normalize

    asked = result["clarification"]
    if not isinstance(answer, str) or not answer.strip():
        return {**result, "error": f"clarify: the answer is {answer!r}; give the person's words as text"}
    words = normalize(answer[:MAX_ANSWER_CHARS]).text
    answers = [*result.get("answers", []), {"answer": answer[:MAX_ANSWER_CHARS], "kind": "pronoun"}]
    if is_cancel(answer_words(words)):
        return {**result, "answers": answers, "command": {"frames": []}, "clarification": None, "executable": False,
                "cancelled": True, "references": []}
    frames = [dict(f, elements=dict(f["elements"])) for f in result["command"]["frames"]]
    raw = frames[asked["frame"]]["elements"][asked["element"]]
    frames[asked["frame"]]["elements"][asked["element"]] = (
        [words if k == asked["index"] else v for k, v in enumerate(raw)] if isinstance(raw, list) else words)
    command = {"frames": frames}
    base = {**result, "answers": answers, "command": command, "output": canonical_text(command),
            "clarification": None, "executable": True}
    base.pop("clarification_after", None)
    if semantic_map is None:
        return base
    try:
        used = SemanticMap.from_json(semantic_map)
    except MapError as err:
        return {**result, "error": f"clarify: semantic map: {err}"}
    sentence = f"{result.get('normalized', '')} {words}"
    return word_questions({**base, **settle(command, sentence, used)}, sentence=sentence)
