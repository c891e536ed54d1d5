"""Words a map does not list, matched by what they mean: a synonym, a kind of the thing, a word of its type.

People do not read the map before they speak: "the sofa" is the entity whose lexical references say "couch".
When no entity of the map lists a phrase (robocmd.grounding.candidates tries that first), ``Meanings(index)`` says which
entities it names, level by level; the first level with any entity wins, and several entities at one level are
ambiguous, as listed words are (the grounder asks):
1. ``synonym``: a sense of the phrase is a sense of one of the entity's names (its lexical references and type):
   "sofa" -> couch (WordNet's synset sofa, couch, lounge);
2. ``kind of``: a sense of the phrase has, within MAX_HYPERNYM_STEPS hypernym steps, a sense of one of the entity's
   names: "laptop" -> computer (laptop, portable computer, personal computer, digital computer, computer);
   "paperback" -> book;
3. ``type vocabulary``: the phrase is a word that the training maps list for entities of the entity's type
   (robocmd.grounding.type_vocabulary: Pillow lists "cushion" in other maps). Last, because it is the weakest:
   counted from one corpus's maps, where WordNet is curated for the language (chosen on train + dev:
   docs/grounding.md, "Words the map does not list").
Only noun senses of things a map can hold are read (THING_LEXNAMES: artifacts, objects, people, animals, plants,
food, substances and places), and only a word's first MAX_SENSES of them (WordNet orders a word's senses by how
often they are used): "couch" as a coat of paint, "pot" as marijuana, "man" as a game piece never match.

The tables are built once per map index, the first time a phrase misses the listed words (the WordNet files are
read once per process: robocmd.grounding.wordnet).

    >>> index_of(semantic_map).meanings().match("sofa", SYNONYM)        # doctest: +SKIP
    [(Entity(atom='couch_1', ...), 'couch')]
"""

from __future__ import annotations

from robocmd.grounding.wordnet import WordNet
from robocmd.language.semantic_map import Entity

SYNONYM, KIND_OF, TYPE_VOCABULARY, LISTED = "synonym", "kind of", "type vocabulary", "listed"
LEVELS = (SYNONYM, KIND_OF, TYPE_VOCABULARY)  # after ``listed`` (robocmd.grounding.candidates), in this order
# The lexicographer files of nouns that name something a robot's map can hold (WordNet's lexnames(5)); an
# abstraction ("table" as an array of numbers, "trash" as nonsense) is never an entity of a map.
THING_LEXNAMES = frozenset({"noun.artifact", "noun.object", "noun.person", "noun.animal", "noun.plant", "noun.food",
                            "noun.substance", "noun.location", "noun.body"})
# Chosen on train + dev (scripts/check_grounding.py, docs/grounding.md): a word's most frequent senses only, and a
# few hypernym steps (laptop -> computer is 4); beyond that WordNet's chains reach "device", "container", "covering",
# which name half of a map.
MAX_SENSES = 3
MAX_HYPERNYM_STEPS = 4


class Meanings:
    """Which entities of one map a phrase names by meaning (module docstring)."""

    def __init__(self, entities: tuple[Entity, ...], names: dict[int, set[str]], wordnet: WordNet | None,
                 vocabulary: dict[str, set[str]] | None):
        self.wordnet = wordnet
        # entities with the same names and type mean the same: one group each, so that a map of thousands of copies
        # of a few kinds is read once per kind (a group's entities are in the map's order)
        groups: dict[tuple[frozenset[str], str], int] = {}
        self.members: list[list[Entity]] = []
        for entity in entities:
            key = (frozenset(names[id(entity)]), entity.type)
            if key not in groups:
                groups[key] = len(self.members)
                self.members.append([])
            self.members[groups[key]].append(entity)
        self.by_synset: dict[str, list[tuple[int, str]]] = {}  # a sense of a group's name -> (group, that name)
        self.by_word: dict[str, list[tuple[int, str]]] = {}    # a type-vocabulary word -> (group, the word)
        # a robot parses many commands against one map, and a parser asks about the same phrase in each of its
        # readings: what a phrase names, at each level, is kept (the tables above never change)
        self._found: dict[tuple[str, str, str | None], list[tuple[Entity, str]]] = {}
        for (kind_names, kind), group in groups.items():
            for name in sorted(kind_names):
                for offset in self.senses(name):
                    _add(self.by_synset, offset, group, name)
            for word in sorted((vocabulary or {}).get(kind, ())):
                _add(self.by_word, word, group, word)

    def senses(self, phrase: str) -> tuple[str, ...]:
        """The phrase's first MAX_SENSES senses that name a thing (THING_LEXNAMES)."""
        if self.wordnet is None:
            return ()
        things = [o for o in self.wordnet.senses(phrase) if self.wordnet.synset(o).lexname in THING_LEXNAMES]
        return tuple(things[:MAX_SENSES])

    def match(self, phrase: str, level: str, singular: str | None = None) -> list[tuple[Entity, str]]:
        """[(entity, the name or word it matched)] that ``phrase`` names at ``level`` (LEVELS); [] for none.
        ``singular``: the phrase's singular form, for the type vocabulary (WordNet finds base forms itself)."""
        key = (phrase, level, singular)
        found = self._found.get(key)
        if found is None:
            found = self._found[key] = self._match(phrase, level, singular)
        return found

    def _match(self, phrase: str, level: str, singular: str | None) -> list[tuple[Entity, str]]:
        if level == TYPE_VOCABULARY:
            return self._entities(self.by_word.get(phrase) or (self.by_word.get(singular) or [] if singular else []))
        if not self.by_synset:
            return []
        own = self.senses(phrase)
        if level == SYNONYM:
            return self._entities([hit for offset in own for hit in self.by_synset.get(offset, ())])
        found, frontier, seen = [], list(own), set(own)
        for _ in range(MAX_HYPERNYM_STEPS):
            frontier = [h for offset in frontier for h in self.wordnet.synset(offset).hypernyms if h not in seen]
            seen.update(frontier)
            found += [hit for offset in frontier for hit in self.by_synset.get(offset, ())]
        return self._entities(found)

    def _entities(self, hits: list[tuple[int, str]]) -> list[tuple[Entity, str]]:
        """Each entity of the groups hit once, with the first name it matched."""
        out: dict[int, tuple[Entity, str]] = {}
        for group, name in hits:
            for entity in self.members[group]:
                out.setdefault(id(entity), (entity, name))
        return list(out.values())

    def is_lemma(self, word: str) -> bool:
        """Whether WordNet has the word itself as a noun ("trousers", "glasses"), not only its base form."""
        return self.wordnet is not None and bool(self.wordnet.senses_as_is(word))


def _add(table: dict[str, list[tuple[int, str]]], key: str, group: int, name: str) -> None:
    found = table.setdefault(key, [])
    if not found or found[-1][0] != group:  # a group's names are added one after another
        found.append((group, name))
