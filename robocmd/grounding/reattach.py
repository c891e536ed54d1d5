"""A method that reads the words alone, given the robot's map: re-attach a locative phrase where the map says so.

Words cannot tell "take the mug on the table in the living room" (Taking: one whole Theme) from "take the book
on the table near the wine glass" (Bringing: Theme "the book on the table", Goal "near the wine glass"); the
map can (robocmd.grounding.map_fit). The LLM methods decode from the words, as they were trained, so their
answer is one of the two readings. ``alternatives(command)`` gives, for each Taking or Bringing frame, the
other readings:
- the Theme cut before one of its inner locative phrases, which becomes the Goal (Taking -> Bringing; only a
  frame with no Goal yet);
- a locative Goal joined to the Theme (Bringing -> Taking; only a frame with no element beside the two).

``reattach(command, fit)`` keeps the command unless a valid alternative fits the map strictly better
(``MapFit``: +1 per relation the map bears out, -1 per one it contradicts), and then takes the best, the first
one on a tie. Without a map nothing changes. Chosen on the 5-fold CV's out-of-fold answers of the 590 train and
dev commands (docs/grounding.md, "Each method reads the map"): constrained, finetuned and hybrid each win 6 commands and lose 1;
on guided's map answers, which already chose among the grammar's readings by the map, it wins 0 and loses 1,
so guided does not use it.

Example (a book at (1, 1), a table at (1, 2), a wine glass at (9, 9)):
    reattach({"frames": [{"frame": "Taking", "elements": {"Theme": "the book on the table near the wine glass"}}]},
             MapFit(semantic_map))
    == {"frames": [{"frame": "Bringing", "elements": {"Theme": "the book on the table",
                                                     "Goal": "near the wine glass"}}]}
"""

from __future__ import annotations

from robocmd.grounding.map_fit import LOCATIVE, MapFit
from robocmd.grounding.words import PREPOSITIONS
from robocmd.language.command import is_valid

FRAMES = ("Taking", "Bringing")


def _with_frame(command: dict, index: int, frame: dict) -> dict:
    frames = command["frames"]
    return {**command, "frames": [*frames[:index], frame, *frames[index + 1:]]}


def alternatives(command: dict) -> list[dict]:
    """The other attachments of each Taking / Bringing frame's locative phrases (module docstring), in order."""
    out = []
    for i, frame in enumerate(command["frames"]):
        elements = frame["elements"]
        theme, goal = elements.get("Theme"), elements.get("Goal")
        if frame["frame"] not in FRAMES or not isinstance(theme, str):
            continue
        words = theme.split()
        if goal is None:
            for k in range(1, len(words)):
                if words[k] in LOCATIVE and words[k - 1] not in PREPOSITIONS:  # "next to": cut before "next" only
                    rest = {role: value for role, value in elements.items() if role != "Theme"}
                    out.append(_with_frame(command, i, {"frame": "Bringing", "elements": {
                        **rest, "Theme": " ".join(words[:k]), "Goal": " ".join(words[k:])}}))
        elif frame["frame"] == "Bringing" and isinstance(goal, str) and set(elements) == {"Theme", "Goal"} \
                and goal.split()[0] in LOCATIVE:
            out.append(_with_frame(command, i, {"frame": "Taking", "elements": {"Theme": f"{theme} {goal}"}}))
    return out


def reattach(command: dict, fit: MapFit) -> dict:
    """``command``, or the valid alternative that ``fit`` scores strictly higher (the best; the first on a tie)."""
    best, best_fit = command, None
    for alternative in alternatives(command):
        if not is_valid(alternative):
            continue
        best_fit = fit(command) if best_fit is None else best_fit
        score = fit(alternative)
        if score > best_fit:
            best, best_fit = alternative, score
    return best
