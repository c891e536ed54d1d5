"""Phase 2 of the grounding, the candidates: which entities of the map a mention's words name, and which of them
the rest of the words leave.

``EntityNames(semantic_map, lemmas)`` reads names from the map's index (robocmd.grounding.map_index, built once
per map object) and a sentence's lemmas (surface -> lemma, for singular forms). ``named(words)`` gives the entities
a phrase names; ``candidates(mention)`` every entity the mention's words leave in the running, most telling
evidence first (robocmd.grounding.choice's docstring, step 3). Several left: the determiners (phase 3) may say
which, and the choice (phase 4) says what is grounded; this phase never guesses.

    >>> names = EntityNames(semantic_map, {})                                   # doctest: +SKIP
    >>> [e.atom for e in names.candidates(read_mention("the mug")).entities]    # doctest: +SKIP
    ['mug_1', 'mug_2']                          # two mugs, no word tells them apart
    >>> [e.atom for e in names.candidates(read_mention("the mug on the table")).entities]  # doctest: +SKIP
    ['mug_2']                                   # the one near the table
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.map_index import MapIndex, index_of
from robocmd.grounding.meaning import LEVELS, LISTED, TYPE_VOCABULARY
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
class Candidates:
    """What a mention's words leave: ``entities`` (one: grounded; none: absent; several: the determiners may
    choose), the words that named them (``words``: the head phrase read, after "of" when the head names nothing),
    whether the mention is "me" or "you" (``person``: the map's speaker or robot, never asked about) and how the
    head's words named the entities, before any narrowing (``match``)."""
    entities: tuple[Entity, ...]
    words: tuple[str, ...]
    person: bool = False
    match: Match | None = None


@dataclass(frozen=True)
class Match:
    """How a phrase named its entities: ``level`` (``listed``, ``synonym``, ``kind of``, ``type vocabulary``),
    ``words`` (the run of the phrase that matched: "sofa"), ``plural`` (that run's last word was read in its
    singular: "mugs") and, by meaning, ``names``: per entity (in ``entities``' order) its name or type word
    that the words met ("couch"). ``length``: how many words the run has (0: nothing named)."""
    entities: list[Entity]
    length: int
    level: str
    words: str
    plural: bool
    names: tuple[str, ...] = ()


class EntityNames:
    """Which entities a phrase names, and which of them a mention's words leave."""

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
        found = self.named_match(words)
        return found.entities, found.length

    def named_match(self, words: tuple[str, ...]) -> Match:
        """``named``, with how the words matched (``Match``). At each end, first the words an entity lists (exact,
        then singular, then a compound's tail: "handbag" -> bag), then, at the last word only, by meaning
        (robocmd.grounding.meaning: synonym, kind of, type vocabulary), each level over every run ending there,
        longest first. Before all that, a run of several words that ends at the last one and that no entity lists
        is read by meaning as one ("my mobile phone": WordNet's mobile_phone, a synonym of cellphone)."""
        for end in range(len(words), 0, -1):
            # a compound that WordNet knows ("mobile phone", "kitchen table") is one word: by meaning it names what
            # it means before its last word alone names what lists that word ("phone"), unless an entity lists it
            if end == len(words) and end > 1:
                for start in range(end - 1):
                    if any(self.exact.get(p) or self.singular.get(self._singular(p))
                           for p in written_forms(list(words[start:end]))):
                        break
                    meant = self._meant(words[start:end], whole=True)
                    if meant is not None:
                        return Match(meant.entities, end - start, meant.level, meant.words, meant.plural, meant.names)
            for table, form in ((self.exact, lambda p: p), (self.singular, self._singular)):
                for start in range(end):
                    for phrase in written_forms(list(words[start:end])):
                        found = table.get(form(phrase))
                        if found:
                            return Match(found, end - start, LISTED, phrase, table is not self.exact)
            # a compound whose last part is a name: "sunglasses" (glasses), "handbag" (bag)
            word = words[end - 1]
            for split in range(1, len(word) - MIN_COMPOUND_PART + 1):
                found = self.words.get(word[split:]) or self.words.get(singular(word[split:]))
                if found:
                    return Match(found, 1, LISTED, word[split:], self.words.get(word[split:]) is None)
            # by meaning only at the phrase's last word, its head noun: an earlier word is a modifier ("the washing
            # line" is no kind of washing), which names a thing only when an entity lists it ("the sink nearest")
            meant = self._meant(words) if end == len(words) else None
            if meant is not None:
                return meant
        return Match([], 0, LISTED, "", False)

    def _meant(self, words: tuple[str, ...], whole: bool = False) -> Match | None:
        """The entities the words ending at their last one name by meaning, at the first level with any."""
        meanings = self.index.meanings()
        for level in LEVELS:
            for start in range(1 if whole else len(words)):
                phrase = " ".join(words[start:])
                hits = meanings.match(phrase, level, self._singular(phrase))
                if hits:
                    last = words[-1]
                    plural = self._singular(last) != last and not (level != TYPE_VOCABULARY
                                                                   and meanings.is_lemma(last))
                    found = self.index.sorted(e for e, _ in hits)
                    named_as = {id(e): name for e, name in hits}
                    return Match(found, len(words) - start, level, phrase, plural,
                                 tuple(named_as[id(e)] for e in found))
        return None

    def candidates(self, mention: Mention, context: list[Entity] = ()) -> Candidates:
        """Every entity the words leave (module docstring). ``context``: what the frame's other elements say
        about where the thing is ("take the box FROM THE TABLE": the box near the table), read last."""
        head, rest = mention.head, list(mention.rest)
        if len(head) == 1 and head[0] in SPEAKER_WORDS | ROBOT_WORDS:
            person = self._person(head[0])
            return Candidates((person,) if person else (), head, True)
        match = self.named_match(head)
        while not match.entities and rest and rest[0][0] == "of":  # "the center of the dining room"
            head, rest = rest[0][1], rest[1:]
            match = self.named_match(head)
        candidates, length = match.entities, match.length
        if len(candidates) <= 1:
            return Candidates(tuple(candidates), head, match=match)
        # several entities answer to the phrase: narrow down, most telling evidence first
        phrase = "".join(head[len(head) - length:])
        # the words before the name; a compound read by meaning ("coffee cup", "mobile phone") is all name, but its
        # first words still tell apart the things it means ("coffee": the cup that lists it)
        modifiers = head[: len(head) - length] or (head[:-1] if match.level != LISTED else ())
        for narrow in (lambda c: [e for e in c if not is_speaker(e) and not is_robot(e)],
                       lambda c: [e for e in c if atom_stem(e) == phrase],
                       lambda c: self._near_landmark(c, [e for _, p in rest for e in self.named(p)[0]]),
                       lambda c: self._named_by_modifier(c, modifiers),
                       lambda c: self._near_landmark(c, list(context)) if context else []):
            narrowed = narrow(candidates)
            if len(narrowed) == 1:
                return Candidates(tuple(narrowed), head, match=match)
            if narrowed:
                candidates = narrowed
        return Candidates(tuple(candidates), head, match=match)  # still several: phase 3's to choose, if it can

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
