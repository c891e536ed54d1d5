"""The words of a short answer to a robot's question: calling it off, yes and no, ordinals.

Kept in text/, the bottom layer, so that every layer that reads an answer can share them: the reading question
(robocmd.language.reading_answer) and the referent question (robocmd.grounding.answer, which adds the bare "no",
NOES, to its cancels: to "Should I bring the book?" a "no" is a no, not a cancel).
Words are as ``answer_words`` splits them: lower case, apostrophes as spaces ("don't" -> "don t").
"""

from __future__ import annotations

import re

MAX_ANSWER_CHARS = 500   # an answer longer than this is read from its first 500 characters: bounded work

# A bare "no" and its forms: to a referent question a cancel (robocmd.grounding.answer), to a yes-or-no question a no.
NOES = frozenset({"no", "nope", "nah", "no no", "no thanks", "no thank you"})
# The answers to a yes-or-no question that say no.
NEGATIONS = NOES | frozenset({"not that", "not that one", "wrong", "that s wrong", "incorrect"})
# Whole answers (politeness set aside) that call the action off.
CANCELS = frozenset({
    "cancel", "cancel it", "cancel that", "stop", "stop it", "abort", "never mind", "nevermind", "forget it",
    "forget about it", "forget that", "leave it", "leave it alone", "nothing", "don t", "do not", "dont", "not now",
    "skip it", "skip that", "don t bother", "let it be", "no need", "changed my mind", "i changed my mind",
    "i ve changed my mind", "scratch that", "not anymore", "none of your business", "don t do it", "do nothing",
    "no don t",
})
# Anywhere in an answer, these call it off whatever else it says ("never mind, i'll get it myself").
STRONG_CANCEL = re.compile(r"\b(?:never ?mind|forget (?:it|about it|that|this)|cancel|abort|changed my mind|"
                           r"don ?t (?:bother|worry|do (?:it|that|anything))|do not (?:bother|do (?:it|that))|"
                           r"no need|not needed|scratch that|call it off|i ll do it myself|do nothing)\b")
YES = frozenset({"yes", "yeah", "yep", "yup", "sure", "ok", "okay", "right", "correct", "exactly", "indeed",
                 "please do", "do it", "go ahead", "yes please", "of course", "absolutely", "that s right",
                 "that one", "that s it", "sounds good", "affirmative", "fine", "alright", "all right"})
NONE = frozenset({"none", "neither", "none of them", "neither of them", "neither one", "none of those",
                  "neither of those", "something else", "another one", "a different one"})
# One list for both questions, which of the readings (robocmd.language.reading_answer: at most three) and which of
# the things (robocmd.grounding.answer: as many as the map holds, so up to the tenth).
ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7, "eighth": 8,
            "ninth": 9, "tenth": 10, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4, "5th": 5, "former": 1}
LAST = frozenset({"last", "latter", "final"})
NUMBERED = frozenset({"number", "option", "no", "choice", "reading"})  # "number two", "option 2"
COUNT_WORDS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
               "nine": 9, "ten": 10}
POLITENESS = frozenset({"please", "thanks", "thank", "oh", "well", "um", "uh", "er", "hmm", "robot", "so", "just"})


def answer_words(answer: object) -> list[str]:
    """The words of an answer, lower case, from its first MAX_ANSWER_CHARS characters; [] for what is not text."""
    if not isinstance(answer, str):
        return []
    return re.findall(r"[a-z0-9]+", answer[:MAX_ANSWER_CHARS].lower().replace("\u2019", "'"))


def is_cancel(words: list[str]) -> bool:
    """Whether the answer calls the action off ("never mind", "stop", "forget it, I'll do it myself")."""
    core = " ".join(w for w in words if w not in POLITENESS)
    return core in CANCELS or STRONG_CANCEL.search(core) is not None


def ordinal(words: list[str], count: int) -> int | None:
    """The 1-based position an answer names ("the second one", "number two", "option 2", "2", "the last"), else None."""
    for i, word in enumerate(words):
        if word in ORDINALS:
            return ORDINALS[word]
        if word in LAST:
            return count
        if word in NUMBERED and i + 1 < len(words):
            following = words[i + 1]
            if following.isdigit() and len(following) < 4:
                return int(following)
            if following in COUNT_WORDS:
                return COUNT_WORDS[following]
    core = [w for w in words if w not in POLITENESS and w not in ("the", "one")]
    if len(core) == 1 and core[0].isdigit() and len(core[0]) < 4:
        return int(core[0])
    if len(core) == 1 and core[0] in COUNT_WORDS and core[0] != "one":
        return COUNT_WORDS[core[0]]
    return None
