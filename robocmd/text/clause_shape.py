"""The shape of a clause, word by word: where it opens, what its subject is, which words are verb forms.

robocmd.text.speech_act's tests read a sentence through these (the normalized words of robocmd.text.normalize); they
know word classes (robocmd.text.word_classes) and verb forms (robocmd.text.verb_forms), not speech acts.

Example:
    >>> subject_kind("my sister took the keys".split(), 1), clear_subject("robot put it down".split(), 0)
    ('np', False)
"""

from __future__ import annotations

from robocmd.text.verb_forms import ACTION_VERBS, ING, PAST_ONLY, THIRD_PERSON
from robocmd.text.word_classes import (
    ADVERBS, AUXILIARIES, CLAUSE_WORDS, DETERMINERS, FAMILY, FILLER_PAIRS, FILLERS, JOINED, NEGATIONS, OBJECT_PRONOUNS, PARTICLES,
    PREPOSITIONS, RELATIVES, SUBJECT_PRONOUNS, WH_WORDS,
)

# Words a verb's object or complement starts with: "bring ME", "go TO", "turn ON", "grab THE".
OBJECT_START = DETERMINERS | OBJECT_PRONOUNS | PREPOSITIONS | PARTICLES | frozenset(
    "this that these those everything something anything one".split())
# Closed-class words: never a subject noun, a name or a clause of their own.
CLOSED = (DETERMINERS | PREPOSITIONS | AUXILIARIES | NEGATIONS | RELATIVES | WH_WORDS | ADVERBS
          | frozenset("to and or but if when while because as than so not".split()))
# -ing words that are nouns, not gerunds.
NOT_GERUNDS = frozenset("thing something anything everything nothing morning evening ceiling ring king string "
                        "building wing sibling pudding clothing bedding railing painting spring swing".split())


def expand(words) -> list[str]:
    out: list[str] = []
    for i, word in enumerate(words):
        if word == "lets" and i == 0:
            out += ["let", "'s"]  # "lets go" typed at the start; "lets" after a subject is the verb
        else:
            out += JOINED.get(word, word).split()
    return out


def opening(w: list[str], i: int = 0) -> int:
    """The index of the first word after the fillers from ``i``: "hey robot, no, do n't ..." -> "do"."""
    while i < len(w):
        if i + 1 < len(w) and (w[i], w[i + 1]) in FILLER_PAIRS:
            i += 2
        elif w[i] in FILLERS:
            i += 1
        else:
            break
    return i


def at(w: list[str], i: int) -> str:
    return w[i] if 0 <= i < len(w) else ""


def before_adverbs(w: list[str], j: int) -> int:
    """The index of the word before ``j``, skipping adverbs ("i ALREADY closed" -> "i")."""
    k = j - 1
    while k >= 0 and w[k] in ADVERBS:
        k -= 1
    return k


def chain_start(w: list[str], k: int) -> int:
    """The index of the subject before the auxiliaries ending at ``k``: "the kids HAVE BEEN leaving" -> "kids"."""
    while k >= 0 and (w[k] in AUXILIARIES or w[k] in ADVERBS):
        k -= 1
    return k


def is_gerund(word: str) -> bool:
    return word in ING or (word.endswith("ing") and len(word) > 5 and word not in NOT_GERUNDS)


def verbish(word: str) -> bool:
    """A word that makes a clause: a verb form or a subject pronoun ("i 'm hungry", "i want some fruit")."""
    return (word in AUXILIARIES or word in ACTION_VERBS or word in PAST_ONLY or word in ING or word in THIRD_PERSON
            or word in SUBJECT_PRONOUNS or word == "you")


def plural_noun(word: str) -> bool:
    return (len(word) > 3 and word.endswith("s") and not word.endswith(("ss", "us", "is", "'s"))
            and word not in CLOSED and word not in THIRD_PERSON)


def subject_kind(w: list[str], k: int) -> str | None:
    """What the word at ``k`` is as the subject of the verb after it.

    "pronoun" (i, he, someone), "you", "relative" (who, that), "family" (mom), "np" (a noun after
    a determiner or a possessive: "my sister", "the man from the shop"), "plural" (robots), "name"
    (a bare open-class word: a name or an address, "tom", "robot"), or None (no subject: a
    determiner, a preposition, a verb, nothing).
    """
    if k < 0:
        return None
    word = w[k]
    if word in SUBJECT_PRONOUNS:
        return "pronoun"
    if word == "you":
        return "you"
    if word in RELATIVES:
        return "relative"
    if word in FAMILY:
        return "family"
    if word in CLOSED or word in OBJECT_PRONOUNS or word in PARTICLES:
        return None
    for back in range(k - 1, max(k - 4, -1), -1):  # "my SISTER", "the hotel ROBOT", "my robot VACUUM"
        if w[back] in DETERMINERS or w[back] == "'s":
            return "np"
        if w[back] in CLOSED or w[back] in ACTION_VERBS:
            break
    if word in ACTION_VERBS or word in PAST_ONLY or word in ING or word in THIRD_PERSON or word in FILLERS:
        return None  # a verb, or a bare "robot" / "please": an address, not a subject
    if plural_noun(word):
        return "plural"
    return "name"


def clear_subject(w: list[str], k: int) -> bool:
    """A subject that cannot be an address: not "you", not a bare name ("robot put ..." is a command)."""
    return subject_kind(w, k) in ("pronoun", "relative", "family", "np", "plural")


def span(w: list[str], i: int, n: int) -> str:
    return " ".join(w[i:i + n])


def clause_start(w: list[str], k: int, first: int) -> bool:
    """Whether a clause may open at ``k``: the sentence's first word or right after a clause or filler word."""
    return k == first or (k > 0 and (w[k - 1] in CLAUSE_WORDS or w[k - 1] in FILLERS))
