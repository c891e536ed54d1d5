"""A value's words as the grounder reads them: its head phrase, the phrases after it, or a pronoun.

    >>> read_mention("on the big table near the door")
    Mention(head=('big', 'table'), rest=(('near', ('door',)),), pronoun=False)
    >>> read_mention("this one").pronoun
    True
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.words import CLAUSE_WORDS, LEADING_ADVERBS, PREPOSITIONS, PRONOUNS, strip_determiners, words


@dataclass(frozen=True)
class Mention:
    """The words of a value as the grounder reads them."""
    head: tuple[str, ...]                   # the head phrase ("big", "table")
    rest: tuple[tuple[str, tuple[str, ...]], ...]  # the later phrases, each after its word (("near", ("door",)),)
    pronoun: bool                           # the value is a pronoun ("it", "on it", "this one")


def read_mention(value: str) -> Mention:
    """Example: read_mention("on the big table near the door") == Mention(("big", "table"), (("near", ("door",)),), False)"""
    found = words(value)
    while len(found) > 1 and (found[0] in PREPOSITIONS or found[0] in LEADING_ADVERBS):
        found = found[1:]
    if found in (["this", "one"], ["that", "one"]) or (len(found) == 1 and found[0] in PRONOUNS):
        return Mention(tuple(found), (), True)
    phrases: list[tuple[str, list[str]]] = [("", [])]
    for word in found:
        if word in PREPOSITIONS or (word in CLAUSE_WORDS and phrases[-1][1]):
            if strip_determiners(phrases[-1][1]):
                phrases.append((word, []))
            else:  # "to the front of the fridge": nothing before "of" but a determiner and "front"
                phrases[-1] = (word, [])
        else:
            phrases[-1][1].append(word)
    cleaned = [(link, tuple(strip_determiners(p))) for link, p in phrases]
    cleaned = [(link, p) for link, p in cleaned if p] or [("", ())]
    return Mention(cleaned[0][1], tuple(cleaned[1:]), False)
