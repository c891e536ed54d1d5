"""Phase 1 of the grounding, the mention: a value's words as the grounder reads them: its head phrase, the phrases
after it, or a pronoun; and the words around the head that say how many (its determiners, and what follows it,
which phase 3, robocmd.grounding.determiners, reads).

    >>> read_mention("on the big table near the door")
    Mention(head=('big', 'table'), rest=(('near', ('door',)),), pronoun=False, determiners=('the',), after=('near', 'door'))
    >>> read_mention("this one").pronoun
    True
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.words import (
    CLAUSE_WORDS,
    LEADING_ADVERBS,
    PREPOSITIONS,
    PRONOUNS,
    SUPERLATIVES,
    strip_determiners,
    words,
)


@dataclass(frozen=True)
class Mention:
    """The words of a value as the grounder reads them."""
    head: tuple[str, ...]                   # the head phrase ("big", "table")
    rest: tuple[tuple[str, tuple[str, ...]], ...]  # the later phrases, each after its word (("near", ("door",)),)
    pronoun: bool                           # the value is a pronoun ("it", "on it", "this one")
    determiners: tuple[str, ...] = ()       # the words before the head: ("the", "two"); "one of the": ("one", "the")
    after: tuple[str, ...] = ()             # the words after the head ("nearest to you"), for the superlatives


def read_mention(value: str) -> Mention:
    """Example: read_mention("on the big table near the door") == Mention(("big", "table"), (("near", ("door",)),), False,
    ("the",), ("near", "door"))"""
    found = words(value)
    while len(found) > 1 and (found[0] in PREPOSITIONS or found[0] in LEADING_ADVERBS):
        found = found[1:]
    if found in (["this", "one"], ["that", "one"]) or (len(found) == 1 and found[0] in PRONOUNS):
        return Mention(tuple(found), (), True)
    phrases: list[tuple[str, list[str]]] = [("", [])]
    dropped: list[str] = []  # determiners of a phrase that became no phrase ("one of the mugs", "both of them")
    for word in found:
        if word in PREPOSITIONS or (word in CLAUSE_WORDS and phrases[-1][1]):
            if strip_determiners(phrases[-1][1]):
                phrases.append((word, []))
            else:  # "to the front of the fridge": nothing before "of" but a determiner and "front"
                dropped += phrases[-1][1]
                phrases[-1] = (word, [])
        else:
            phrases[-1][1].append(word)
    cleaned = [(link, tuple(strip_determiners(p)), tuple(p[: len(p) - len(strip_determiners(p))]))
               for link, p in phrases]
    cleaned = [c for c in cleaned if c[1]] or [("", (), ())]
    head = cleaned[0][1]
    # a head of superlatives and "one" alone ("the one nearest to you") stands for a thing said before it
    if head and all(w in SUPERLATIVES for w in head) and "one" in (*dropped, *cleaned[0][2]):
        return Mention(head, (), True, (*dropped, *cleaned[0][2]), tuple(found[found.index(head[-1]) + 1:]))
    after = tuple(w for link, p, _ in cleaned[1:] for w in (link, *p))
    return Mention(head, tuple((link, p) for link, p, _ in cleaned[1:]), False, (*dropped, *cleaned[0][2]), after)
