"""Speculative drafts for the decoding loop (robocmd.decoding.generate): what a reply is likely to say next.

Greedy decoding feeds a row's draft tokens with its next step and keeps them as far as the model would
have chosen them itself, so a right guess costs no forward pass of its own and a wrong one costs nothing
but the positions (the output is the greedy output, token for token). Every source of drafts is a
``Drafter``: ``continuation(reply, limit)`` proposes at most ``limit`` tokens after the reply so far.

The sources, in the one order ``chain`` puts them (the first that proposes anything wins):
1. the constraint's forced text (``Constraint.forced_text``: what the grammar admits one way only) is fed
   before any drafter is asked, since it is certain (robocmd.decoding.generate);
2. a draft reply (``DraftText``): a parse of the command (guided's grammar_nlu parse, or constrained's
   lexicon parse) or a hint;
3. the command's own words (``CopyIndex``, robocmd.llm.constrained.CommandCopies), at most ``COPY_DRAFT`` tokens
   a step, with the last replies (``ReplyMemory``: the command language's recurring structure) as their
   fallback.
``speculative: false`` (robocmd.llm.methods.LLMOptions) builds no drafter, so no source is consulted.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

DRAFT_MATCH = 3  # tokens: after a disagreement, the draft resumes where it holds the reply's last 3 tokens
COPY_DRAFT = 8   # tokens copied from the command per step: a value rarely has more words, and the pass costs more per token


def draft_continuation(draft: Sequence[int], reply: Sequence[int], limit: int) -> list[int]:
    """What the draft says comes next after the reply so far, at most ``limit`` tokens.

    While the reply is the draft's start, the rest of the draft. After the reply left it (another
    element name, say), the draft's text after the last place where it holds the reply's last
    ``DRAFT_MATCH`` tokens (the same value, the next frame), so one disagreement does not cost
    the rest of the draft; nothing when there is no such place.

    Example: draft 1 2 3 4 5 6: after the reply 1 2 (its start), 3 4 5 6; after 1 2 9 3 4 5, which
    left it, [6] (the draft holds 3 4 5, then 6); after 1 2 9 4 5, nothing (no 9 4 5 in the draft).
        >>> draft_continuation([1, 2, 3, 4, 5, 6], [1, 2], 9), draft_continuation([1, 2, 3, 4, 5, 6], [1, 2, 9, 3, 4, 5], 9)
        ([3, 4, 5, 6], [6])
        >>> draft_continuation([1, 2, 3, 4, 5, 6], [1, 2, 9, 4, 5], 9)
        []
    """
    if limit <= 0:
        return []
    n = len(reply)
    if list(draft[:n]) == list(reply):
        return list(draft[n:n + limit])
    if n < DRAFT_MATCH:
        return []
    tail = list(reply[-DRAFT_MATCH:])
    for i in range(len(draft) - DRAFT_MATCH, -1, -1):
        if list(draft[i:i + DRAFT_MATCH]) == tail:
            return list(draft[i + DRAFT_MATCH:i + DRAFT_MATCH + limit])
    return []


class CopyIndex:
    """Where a reply may copy its command from: the token n-grams of ``sequences`` and what follows each.

    The values of a command are spans of its words, so once a reply is inside a value, the
    command's next words are the likeliest continuation (prompt-lookup decoding). ``sequences``
    are token sequences the reply may copy (robocmd.llm.constrained: the command's words as they
    tokenize inside a JSON value); ``continuation`` finds the longest suffix of the reply, up to
    ``DRAFT_MATCH`` tokens, at its first place in them, and proposes what follows it there.

    Example: sequences [[5, 6, 7, 8]]: after a reply ending 9 6, [7, 8]; after 9, nothing.
        >>> CopyIndex([[5, 6, 7, 8]]).continuation([9, 6], 4), CopyIndex([[5, 6, 7, 8]]).continuation([9], 4)
        ([7, 8], [])
    """

    def __init__(self, sequences: Sequence[Sequence[int]], fallback: CopyIndex | None = None):
        self.sequences = [list(s) for s in sequences]
        self.fallback = fallback  # asked when no suffix of the reply is in these sequences
        self._build()

    def _build(self) -> None:
        self.index: dict[tuple[int, ...], tuple[int, int]] = {}  # n-gram -> (sequence, end) of its first place
        for k, seq in enumerate(self.sequences):
            for end in range(1, len(seq)):  # an n-gram at the very end has nothing after it
                for n in range(1, min(DRAFT_MATCH, end) + 1):
                    self.index.setdefault(tuple(seq[end - n:end]), (k, end))

    def continuation(self, reply: Sequence[int], limit: int) -> list[int]:
        for n in range(min(DRAFT_MATCH, len(reply)), 0, -1):
            found = self.index.get(tuple(reply[-n:]))
            if found is not None:
                k, end = found
                return self.sequences[k][end:end + max(limit, 0)]
        return self.fallback.continuation(reply, limit) if self.fallback is not None else []


class ReplyMemory(CopyIndex):
    """The last ``size`` replies as a ``CopyIndex``, the newest first: the structure of the command language
    (``"}}]}`` after a last value, ``","`` then an element's name) recurs from one reply to the next.
    ``generate`` adds each reply as it finishes, so one call of many commands drafts from the earlier ones.
    """

    def __init__(self, size: int):
        super().__init__([])
        self.size = size

    def add(self, tokens: Sequence[int]) -> None:
        if self.size > 0 and tokens:
            self.sequences = ([list(tokens)] + self.sequences)[:self.size]
            self._build()  # ~1 ms for 16 replies


class Drafter(Protocol):
    def continuation(self, reply: Sequence[int], limit: int) -> list[int]:
        """At most ``limit`` tokens that are likely to follow ``reply``; [] for no guess."""


class DraftText:
    """A whole expected reply (token ids) as a drafter: ``draft_continuation`` of it."""

    def __init__(self, tokens: Sequence[int]):
        self.tokens = list(tokens)

    def continuation(self, reply: Sequence[int], limit: int) -> list[int]:
        return draft_continuation(self.tokens, reply, limit)


class Limited:
    """A drafter that proposes at most ``most`` tokens a step."""

    def __init__(self, drafter: Drafter, most: int):
        self.drafter, self.most = drafter, most

    def continuation(self, reply: Sequence[int], limit: int) -> list[int]:
        return self.drafter.continuation(reply, min(limit, self.most))


class Chain:
    """Drafters in priority order: the first one's non-empty continuation.

    Example: Chain([DraftText([1, 2, 3]), CopyIndex([[7, 8, 9]])]): after [1], [2, 3] (the draft); after
    [5, 8], [9] (the draft has no 5 8, the copies do).
        >>> c = Chain([DraftText([1, 2, 3]), CopyIndex([[7, 8, 9]])])
        >>> c.continuation([1], 5), c.continuation([5, 8], 5)
        ([2, 3], [9])
    """

    def __init__(self, drafters: Sequence[Drafter]):
        self.drafters = list(drafters)

    def continuation(self, reply: Sequence[int], limit: int) -> list[int]:
        for drafter in self.drafters:
            got = drafter.continuation(reply, limit)
            if got:
                return got
        return []


def chain(draft: Sequence[int] | None, copies: Drafter | None) -> Chain:
    """One row's drafters in the module docstring's order: its draft reply, then its command's copies."""
    return Chain([*([DraftText(draft)] if draft is not None else []),
                  *([Limited(copies, COPY_DRAFT)] if copies is not None else [])])
