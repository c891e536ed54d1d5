"""HuRIC's Being_located clauses the grammar's frames never read: a trailing statement of where a thing is, joined to
the command without "and" ("find the black pen it should be on the nightstand"), and a relative clause that places an
element's head ("the mug that is on the table"). grammar_nlu separates the first before parsing and adds a
Being_located frame for each of the second after the frame that holds it, as HuRIC annotates them.
"""

from __future__ import annotations

from robocmd.grounding.map_fit import LOCATIVE

RELATIVES = frozenset({"that", "which"})
COPULAS = frozenset({"is", "are", "'s"})
SUBJECTS = frozenset({"it", "they"})
MODALS = frozenset({"should", "must", "might", "may", "could", "will"})


def separate_located_statement(words: list[str]) -> list[str]:
    """``words`` with a "," before a trailing statement of where a thing is, which HuRIC's speakers join to the
    command without "and" ("find the black pen it should be on the nightstand"), and without its modal, which fills
    no element; the grammar then reads the statement as a clause of its own (a Being_located frame, as HuRIC
    annotates 3 of 3 such statements in the 590 train and dev commands). Only the first such statement: a pronoun
    subject, an optional modal, a copula, a locative word.

    Example: separate_located_statement("search for the scissors they should be in the drawer".split())
             == "search for the scissors , they be in the drawer".split()
    """
    for k in range(1, len(words) - 2):
        if words[k] in SUBJECTS and words[k - 1] not in ("and", ",", "then"):
            j = k + 1 + (words[k + 1] in MODALS)
            if j + 1 < len(words) and words[j] in COPULAS | {"be"} and words[j + 1] in LOCATIVE:
                return [*words[:k], ",", words[k], *words[j:]]
    return words


def located_clauses(values: dict[str, list[str]]) -> list[dict]:
    """A Being_located frame for each relative clause that places an element's head, HuRIC's way:
    "the mug that is on the table" -> {"Theme": "that", "Location": "on the table"}, after the frame that
    holds it (9 of 9 such clauses in the 590 train and dev commands; the grammar's frames never read one).
    The Location runs from the locative word to the value's end."""
    frames = []
    for value in (v for vs in values.values() for v in vs):
        w = value.split()
        for k in range(1, len(w) - 2):
            if w[k] in RELATIVES and w[k + 1] in COPULAS and w[k + 2] in LOCATIVE:
                frames.append({"frame": "Being_located", "elements": {"Theme": [w[k]], "Location": [" ".join(w[k + 2:])]}})
                break
    return frames
