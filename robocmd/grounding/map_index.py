"""A semantic map, indexed once: its names in hash tables and its positions in a grid, for maps of thousands.

A robot's map holds hundreds to thousands of entities, and every command it is given is grounded against the
same map. Reading the names of every entity again for each command, and comparing every entity with every other,
grows with the square of the map (issue 28: 10.8 s for one parse at 5,000 entities). ``index_of(map)`` builds
the index the first time it is asked for a map, keeps it on that SemanticMap object, and gives it back for every
later command with the same object; so a robot parses its map once (SemanticMap.from_json) and passes the object.

What is indexed (the grounder, robocmd.grounding.candidates, reads nothing else, so its answers are those of the
unindexed code, entity for entity and in the same order):
- names: each entity's names (lexical references and type, robocmd.grounding.words.entity_names) in every
  written form, exact and with the last word singular; one-word names, for compounds ("handbag" -> "bag");
  which names end in a word, so that a sentence's own lemmas can re-key them (``singular_with``);
- positions: a grid of cubes whose side is a little over the near distance, so that every entity within
  that distance of a point lies in the 27 cubes around it (``within``);
- the speaker ("me"), the robot ("you") and the rooms;
- on first need, what the names mean (robocmd.grounding.meaning: WordNet's senses, and the type vocabulary that
  ``use_vocabulary`` gives the map: the parser gives its lexicon's).

    >>> from robocmd.language.semantic_map import SemanticMap
    >>> m = SemanticMap.from_json({"entities": [{"atom": "mug_1", "type": "Mug", "lexical_references": ["mug"],
    ...     "coordinates": {"x": 0, "y": 0, "z": 0}, "contain_ability": True, "support_ability": False}]})
    >>> [e.atom for e in index_of(m).exact["mug"]], index_of(m) is index_of(m)
    (['mug_1'], True)
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from robocmd.grounding.meaning import Meanings
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.wordnet import WordNet
from robocmd.grounding.words import (
    MIN_COMPOUND_PART,
    entity_names,
    is_robot,
    is_room,
    is_speaker,
    singular,
    written_forms,
)
from robocmd.language.semantic_map import Entity, SemanticMap

# A cube a hair wider than the near distance: a point within NEAR_DISTANCE of another is then at most one cube
# away on each axis, whatever the float rounding of the division.
CELL = NEAR_DISTANCE * (1 + 1e-6)
# Below this many pairs, comparing every pair is quicker than asking the grid (HuRIC's maps: a few dozen).
BRUTE_FORCE_PAIRS = 256
_ATTRIBUTE = "_robocmd_index"  # where the index is kept on the SemanticMap object


def index_of(semantic_map: SemanticMap) -> MapIndex:
    """The map's index, built on first use and kept on the (frozen, immutable) map object."""
    found = semantic_map.__dict__.get(_ATTRIBUTE)
    if found is None:
        found = MapIndex(semantic_map.entities)
        object.__setattr__(semantic_map, _ATTRIBUTE, found)  # a cache, not a field: eq and repr ignore it
    return found


def use_vocabulary(semantic_map: SemanticMap, vocabulary: dict[str, set[str]] | None) -> None:
    """Match the map's words with this type vocabulary too (robocmd.grounding.type_vocabulary; the parser gives the
    one of its lexicon). It stays with the map object: the grounder and guided's map fit read the same matching."""
    index = index_of(semantic_map)
    if index.vocabulary != (vocabulary or None):
        index.vocabulary, index._meanings = vocabulary or None, None


class MapIndex:
    """The names and positions of a map's entities (module docstring)."""

    def __init__(self, entities: tuple[Entity, ...]):
        self.entities = entities
        self.order = {id(e): i for i, e in enumerate(entities)}  # the map's order, to keep lists in it
        self.by_atom = {e.atom: e for e in entities}
        self.exact: dict[str, list[Entity]] = {}
        self.singular: dict[str, list[Entity]] = {}
        self.words: dict[str, list[Entity]] = {}  # one-word names, for compounds
        self.ending: dict[str, list[tuple[str, Entity]]] = {}  # last word -> (written form, entity)
        self.names: dict[int, set[str]] = {}
        for entity in entities:
            names = self.names[id(entity)] = entity_names(entity)
            for name in names:
                for form in written_forms(name.split()):
                    _add(self.exact, form, entity)
                    _add(self.singular, _singular_phrase(form, {}), entity)
                    self.ending.setdefault(form.split(" ")[-1], []).append((form, entity))
                if " " not in name and len(name) >= MIN_COMPOUND_PART:
                    _add(self.words, name, entity)
        self.speakers = [e for e in entities if is_speaker(e)]
        self.robots = [e for e in entities if is_robot(e)]
        self.rooms = [e for e in entities if is_room(e)]
        self.grid: dict[tuple[int, int, int], list[Entity]] = {}
        for entity in entities:
            self.grid.setdefault(cell_of(entity), []).append(entity)
        self.levels = sorted({key[2] for key in self.grid})  # the heights that hold entities (HuRIC: one)
        self.vocabulary: dict[str, set[str]] | None = None  # use_vocabulary
        self._meanings: Meanings | None = None

    def meanings(self) -> Meanings:
        """What the map's names mean (robocmd.grounding.meaning), built the first time a phrase is not listed."""
        if self._meanings is None:
            self._meanings = Meanings(self.entities, self.names, WordNet.default(), self.vocabulary)
        return self._meanings

    # ------------------------------------------------------------ names

    def singular_with(self, lemmas: dict[str, str]) -> dict[str, list[Entity]] | _Overlay:
        """The singular table as the unindexed grounder built it with a sentence's ``lemmas`` (surface ->
        lemma): a name whose last word is a surface of the sentence is keyed by that word's lemma."""
        moved = [(form, entity) for surface in lemmas for form, entity in self.ending.get(surface, ())
                 if _singular_phrase(form, lemmas) != _singular_phrase(form, {})]
        return _Overlay(self, moved, lemmas) if moved else self.singular

    def sorted(self, entities: Iterable[Entity]) -> list[Entity]:
        """Entities once each, in the map's order."""
        return sorted({id(e): e for e in entities}.values(), key=lambda e: self.order[id(e)])

    # ------------------------------------------------------------ positions

    def nearest_within(self, points: list[Entity], among: list[Entity]) -> list[float | None]:
        """For each of ``points``, its least distance to an entity of ``among`` when that is at most
        NEAR_DISTANCE, else None: ``min(distance(p, m) for m in among)``, read from the grid when the lists
        are long (the same floats: the same function on the same pairs within reach)."""
        if len(points) * len(among) <= BRUTE_FORCE_PAIRS:
            found = [min((distance(p, m) for m in among), default=math.inf) for p in points]
        else:
            wanted = {id(m) for m in among}
            found = [min((distance(p, m) for m in self.around(p) if id(m) in wanted), default=math.inf)
                     for p in points]
        return [d if d <= NEAR_DISTANCE else None for d in found]

    def any_near(self, a: list[Entity], b: list[Entity]) -> bool:
        """Whether some entity of ``a`` is within NEAR_DISTANCE of some entity of ``b``."""
        small, large = (a, b) if len(a) <= len(b) else (b, a)
        return any(d is not None for d in self.nearest_within(small, large))

    def around(self, entity: Entity) -> Iterable[Entity]:
        """The entities of the 27 cubes around an entity's: all those within NEAR_DISTANCE of it, and some more."""
        x, y, z = cell_of(entity)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    yield from self.grid.get((x + dx, y + dy, z + dz), ())


class _Overlay:
    """The singular table re-keyed for one sentence's lemmas: a few names moved, the rest read from the index."""

    def __init__(self, index: MapIndex, moved: list[tuple[str, Entity]], lemmas: dict[str, str]):
        self.index = index
        self.removed: dict[str, list[Entity]] = {}
        self.added: dict[str, list[Entity]] = {}
        for form, entity in moved:
            self.added.setdefault(_singular_phrase(form, lemmas), []).append(entity)
        # an entity leaves its old key only when none of its other forms still lands there
        for form, entity in moved:
            old = _singular_phrase(form, {})
            stays = any(_singular_phrase(f, lemmas) == old for n in index.names[id(entity)]
                        for f in written_forms(n.split()))
            if not stays:
                self.removed.setdefault(old, []).append(entity)

    def get(self, key: str) -> list[Entity] | None:
        base = self.index.singular.get(key, [])
        if key not in self.removed and key not in self.added:
            return base or None
        gone = {id(e) for e in self.removed.get(key, ())}
        found = self.index.sorted([e for e in base if id(e) not in gone] + self.added.get(key, []))
        return found or None


def _singular_phrase(phrase: str, lemmas: dict[str, str]) -> str:
    *first, last = phrase.split(" ")
    return " ".join([*first, lemmas.get(last) or singular(last)])


def cell_of(entity: Entity) -> tuple[int, int, int]:
    c = entity.coordinates
    return math.floor(c.x / CELL), math.floor(c.y / CELL), math.floor(c.z / CELL)


def _add(table: dict[str, list[Entity]], key: str, entity: Entity) -> None:
    found = table.setdefault(key, [])
    # an entity's forms are added one after another, so it can only be the last one already there (atoms are
    # unique, so no two entities of a map are equal); a scan of the list would make the index quadratic
    if not found or found[-1] is not entity:
        found.append(entity)
