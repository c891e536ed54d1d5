"""Which entities of the map a mention's words name, and which of several it means.

``EntityNames(semantic_map, lemmas)`` reads names from the map's index (robocmd.grounding.map_index, built once
per map object) and a sentence's lemmas (surface -> lemma, for singular forms). ``choose(mention)`` gives every
entity the words leave in the running, most telling evidence first (robocmd.grounding.ground's docstring, step
3); ``resolve(mention)`` gives the one entity, or None when none or several are left: the grounder never guesses.

    >>> names = EntityNames(semantic_map, {})                                   # doctest: +SKIP
    >>> [e.atom for e in names.choose(read_mention("the mug")).entities]        # doctest: +SKIP
    ['mug_1', 'mug_2']                          # two mugs, no word tells them apart: ambiguous
    >>> names.resolve(read_mention("the mug on the table")).atom                # doctest: +SKIP
    'mug_2'                                     # the one near the table
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.map_index import MapIndex, index_of
from robocmd.grounding.mention import Mention
from robocmd.grounding.words import (
    MIN_COMPOUND_PART,
    ROBOT_WORDS,
    SPEAKER_WORDS,
    atom_stem,
    is_robot,
    is_speaker,
    singular,
    written_forms,
)
from robocmd.language.semantic_map import Entity, SemanticMap


@dataclass(frozen=True)
class Choice:
    """What a mention's words leave: ``entities`` (one: grounded; none: absent; several: ambiguous), the words
    that named them (``words``: the head phrase read, after "of" when the head names nothing), and whether the
    mention is "me" or "you" (``person``: the map's speaker or robot, never asked about)."""
    entities: tuple[Entity, ...]
    words: tuple[str, ...]
    person: bool = False


class EntityNames:
    """Which entities a phrase names, and which one of several a mention means."""

    def __init__(self, semantic_map: SemanticMap | tuple[Entity, ...], lemmas: dict[str, str]):
        if not isinstance(semantic_map, SemanticMap):  # a bare tuple of entities: an index of its own
            semantic_map = SemanticMap(tuple(semantic_map))
        self.index: MapIndex = index_of(semantic_map)
        self.entities = self.index.entities
        self.lemmas = lemmas
        self.exact = self.index.exact
        self.singular = self.index.singular_with(lemmas)
        self.words = self.index.words

    def _singular(self, phrase: str) -> str:
        *first, last = phrase.split(" ")
        return " ".join([*first, self.lemmas.get(last) or singular(last)])

    def named(self, words: tuple[str, ...]) -> tuple[list[Entity], int]:
        """(entities, length of the phrase) named by the longest run of ``words`` ending at its last word;
        when nothing ends there, at the word before, and so on ("the sink nearest", "the mobile phone")."""
        for end in range(len(words), 0, -1):
            for table, form in ((self.exact, lambda p: p), (self.singular, self._singular)):
                for start in range(end):
                    for phrase in written_forms(list(words[start:end])):
                        found = table.get(form(phrase))
                        if found:
                            return found, end - start
            # a compound whose last part is a name: "sunglasses" (glasses), "handbag" (bag)
            word = words[end - 1]
            for split in range(1, len(word) - MIN_COMPOUND_PART + 1):
                found = self.words.get(word[split:]) or self.words.get(singular(word[split:]))
                if found:
                    return found, 1
        return [], 0

    def resolve(self, mention: Mention, context: list[Entity] = ()) -> Entity | None:
        """The one entity the mention means, or None (none, or several: never a guess)."""
        found = self.choose(mention, context).entities
        return found[0] if len(found) == 1 else None

    def choose(self, mention: Mention, context: list[Entity] = ()) -> Choice:
        """Every entity the words leave (class docstring). ``context``: what the frame's other elements say
        about where the thing is ("take the box FROM THE TABLE": the box near the table), read last."""
        head, rest = mention.head, list(mention.rest)
        if len(head) == 1 and head[0] in SPEAKER_WORDS | ROBOT_WORDS:
            person = self._person(head[0])
            return Choice((person,) if person else (), head, True)
        candidates, length = self.named(head)
        while not candidates and rest and rest[0][0] == "of":  # "the center of the dining room"
            head, rest = rest[0][1], rest[1:]
            candidates, length = self.named(head)
        if len(candidates) <= 1:
            return Choice(tuple(candidates), head)
        # several entities answer to the phrase: narrow down, most telling evidence first
        phrase = "".join(head[len(head) - length:])
        for narrow in (lambda c: [e for e in c if not is_speaker(e) and not is_robot(e)],
                       lambda c: [e for e in c if atom_stem(e) == phrase],
                       lambda c: self._near_landmark(c, [e for _, p in rest for e in self.named(p)[0]]),
                       lambda c: self._named_by_modifier(c, head[: len(head) - length]),
                       lambda c: self._near_landmark(c, list(context)) if context else []):
            narrowed = narrow(candidates)
            if len(narrowed) == 1:
                return Choice(tuple(narrowed), head)
            if narrowed:
                candidates = narrowed
        return Choice(tuple(candidates), head)

    def _near_landmark(self, candidates: list[Entity], named: list[Entity]) -> list[Entity]:
        """The candidates near an entity of ``named`` (not one of them); of several, the nearest."""
        them = {id(c) for c in candidates}
        landmarks = [e for e in named if id(e) not in them]
        if not landmarks:
            return []
        near = [(d, c) for d, c in zip(self.index.nearest_within(candidates, landmarks), candidates) if d is not None]
        if not near:
            return []
        best = min(d for d, _ in near)
        return [c for d, c in near if d == best]

    def _named_by_modifier(self, candidates: list[Entity], modifiers: tuple[str, ...]) -> list[Entity]:
        return [c for c in candidates if any(m in self.index.names[id(c)] or m == atom_stem(c) for m in modifiers)]

    def _person(self, word: str) -> Entity | None:
        found = self.index.speakers if word in SPEAKER_WORDS else self.index.robots
        return found[0] if len(found) == 1 else None
