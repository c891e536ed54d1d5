"""A command with politeness and address words added, as people say it: the `em_wrapped` test variant.

``wrap(sentence, rng)`` adds one or two wrappers, each in its own place: an address before
("robot, ", "hey robot ", "hey ", a name and a comma: "Michael, "), "please " before, and
" please" or " thanks" after. The command itself does not change, so the gold command stays
the same, and a method that is stable under added words answers the same.

"could you please " is not among them: HuRIC annotates the "you" of "can you ..." as an element
(93 of 93 times, scripts/check_wrapper_words.py), so the gold of a sentence with it added would
not be the gold of the sentence without it.

A place that the sentence already fills is not used: no address before "robot ...", "please ..."
or "john can you ...", no "please " before "please ..." or "can you ...", nothing after "... please"
or "... thank you"; with "please " before, the word after is " thanks". ``wrapped(record, seed)`` draws from a generator seeded by the seed and the
record's id, so the variant is the same on every run and does not depend on the order of the split.

Example:
    >>> import random
    >>> wrap("bring me the book", random.Random(0))
    'John, please bring me the book'
"""

from __future__ import annotations

import random

ADDRESSES = ("robot, ", "hey robot ", "hey ", "Michael, ", "John, ", "Anna, ")
BEFORE = ("please ",)
AFTER = (" please", " thanks")
_ADDRESS_WORDS = frozenset("robot hey hi michael john anna sorry".split())
_OPENERS = frozenset("please can could would will may".split())
_CLOSERS = frozenset("please thanks you now".split())


def wrap(sentence: str, rng: random.Random) -> str:
    """``sentence`` with one or two wrappers, drawn with ``rng``; the sentence itself unchanged."""
    words = sentence.split()
    places = []
    if words and words[0] not in _ADDRESS_WORDS | {"please"} and not (len(words) > 1 and words[1] in _OPENERS):
        places.append("address")
    if words and words[0] not in _OPENERS and words[0] not in _ADDRESS_WORDS:
        places.append("before")
    if words and words[-1] not in _CLOSERS:
        places.append("after")
    if not places:
        return sentence
    chosen = set(rng.sample(places, min(len(places), rng.choice((1, 2)))))
    text = sentence
    if "before" in chosen:
        text = rng.choice(BEFORE) + text
    if "address" in chosen:
        address = rng.choice(ADDRESSES)
        text = address + text
    if "after" in chosen:
        text = text + (" thanks" if "before" in chosen else rng.choice(AFTER))  # one "please" is enough
    return text[0].upper() + text[1:]


def wrapped(record: dict, seed: int) -> str:
    """The record's sentence wrapped, the same for the same seed and id whatever the order of the records."""
    return wrap(record["sentence"], random.Random(f"wrap:{seed}:{record['id']}"))
