"""The grounder: the atom, in the robot's semantic map, of each element of a command.

    >>> ground({"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}}]},
    ...        "take the mug on the table", semantic_map)                         # doctest: +SKIP
    [{'Theme': 'mug_2'}]          # of the two mugs, the one near the table

Any method's frames will do: only the element values are read. Per value:
1. its head phrase: the words before its first preposition, clause word ("that is ...") or conjunction,
   a leading preposition and determiners dropped ("on the big table near the door" -> "big table");
   through "of" when the words before it name nothing in the map ("the center of the dining room");
2. the entities that phrase names: the longest run of words ending at its last word that equals a
   lexical reference or the type of an entity ("living room" before "room"), written together
   too ("bed room" = "bedroom"); exact words first, then singular forms ("lights" -> "light"), then
   a compound's tail ("handbag" -> "bag"); nothing ends there: the same at the word before;
3. several entities named: drop the speaker and the robot unless the phrase is "me"/"you", then keep
   the one whose atom's stem is the phrase ("person" -> person_1, not me_2), then the one near
   (robocmd.grounding.relations) an entity the rest of the value names ("the mug on the table"),
   then the one a modifier names ("the kitchen table"); still several: no atom, never a guess;
4. pronouns (it, them, that, this one, ...) take the atom of the most recent earlier element of
   another frame, in sentence order, that names an object (not a person, not in a locative role such
   as Goal or Source; else the most recent earlier one of any role); "me" and "you"
   name the map's speaker (an entity answering to "me") and robot (type Robot, or answering to "you").

Built on HuRIC's train split (scripts/check_grounding.py gives the figures on gold spans).
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.language.command import element_values
from robocmd.language.semantic_map import Entity, SemanticMap

# Words that end a head phrase; a run of them may also open a value ("in front of the tv").
PREPOSITIONS = frozenset([
    "on", "in", "at", "near", "to", "from", "of", "with", "into", "onto", "towards", "toward", "under",
    "underneath", "behind", "beside", "besides", "by", "inside", "outside", "for", "through", "between",
    "among", "next", "close", "front", "top", "over", "above", "below", "across", "along", "around", "against",
    "beneath", "upon", "off", "out", "via", "within", "without", "up", "down",
])
DETERMINERS = frozenset([
    "the", "a", "an", "this", "that", "these", "those", "my", "your", "his", "her", "our", "their", "its",
    "some", "any", "all", "both", "each", "every", "another", "other", "one", "two", "three", "four", "five",
    "six", "seven", "eight", "nine", "ten", "few", "several", "many", "much", "more", "most", "please",
])
# Words after which a head phrase has ended: a clause ("the coke that is in the kitchen") or a second
# conjunct ("the laptop and the book": the first is the head, as HuRIC annotates it).
CLAUSE_WORDS = frozenset([
    "that", "which", "who", "whom", "whose", "where", "when", "is", "are", "was", "were", "and", "or", "but",
])
# Adverbs that may open a value before its preposition ("away from the oven", "straight to the hall").
LEADING_ADVERBS = frozenset([
    "away", "straight", "directly", "back", "just",
])
PRONOUNS = frozenset([
    "it", "them", "they", "that", "this", "these", "those", "one",
])
# An antecedent is an object: of the elements said before a pronoun, those in these roles name places
# and landmarks ("take the plates from the table and put them ...": them = the plates).
LOCATIVE_ROLES = frozenset({"Goal", "Source", "Ground", "Location", "Place", "Area", "Path", "Containing_object",
                            "Direction"})
SPEAKER_WORDS = frozenset({"me", "myself", "i"})
ROBOT_WORDS = frozenset({"you", "yourself"})
PEOPLE_TYPES = frozenset({"person", "robot"})
MIN_COMPOUND_PART = 3  # "handbag" is a bag; shorter tails ("tv" in "stv") say nothing


@dataclass(frozen=True)
class Mention:
    """The words of a value as the grounder reads them."""
    head: tuple[str, ...]                   # the head phrase ("big", "table")
    rest: tuple[tuple[str, tuple[str, ...]], ...]  # the later phrases, each after its word (("near", ("door",)),)
    pronoun: bool                           # the value is a pronoun ("it", "on it", "this one")


def ground(command: dict, sentence: str | Iterable[dict], semantic_map: SemanticMap | dict | str) -> list[dict]:
    """The groundings of ``command``'s frames: one object per frame, element -> atom, grounded elements only.

    ``sentence``: the command's text, or its tokens (dicts with ``surface`` and ``lemma``; their lemmas
    then serve for singular forms). ``semantic_map``: a SemanticMap or its JSON (MapError when malformed).
    An element with several values gets a list of atoms only when every value is grounded.
    """
    entities = SemanticMap.from_json(semantic_map).entities
    text, lemmas = _sentence(sentence)
    names = EntityNames(entities, lemmas)
    # every value once, in sentence order, so that a pronoun finds the element said before it
    values = [(i, element, k, value) for i, frame in enumerate(command["frames"])
              for element, raw in frame["elements"].items() for k, value in enumerate(element_values(raw))]
    values.sort(key=lambda v: _position(text, v[3]))
    atoms: dict[tuple[int, str, int], str] = {}
    said: list[tuple[int, str, Entity]] = []  # (frame position, role, entity) named so far, for pronouns
    for i, element, k, value in values:
        mention = read_mention(value)
        entity = _antecedent(said, i) if mention.pronoun else names.resolve(mention)
        if entity is not None:
            atoms[(i, element, k)] = entity.atom
            said.append((i, element, entity))
    groundings = []
    for i, frame in enumerate(command["frames"]):
        grounded = {}
        for element, raw in frame["elements"].items():
            found = [atoms.get((i, element, k)) for k in range(len(element_values(raw)))]
            if all(found):
                grounded[element] = found[0] if isinstance(raw, str) else found
        groundings.append(grounded)
    return groundings


def read_mention(value: str) -> Mention:
    """Example: read_mention("on the big table near the door") == Mention(("big", "table"), (("near", ("door",)),), False)"""
    words = _words(value)
    while len(words) > 1 and (words[0] in PREPOSITIONS or words[0] in LEADING_ADVERBS):
        words = words[1:]
    if words in (["this", "one"], ["that", "one"]) or (len(words) == 1 and words[0] in PRONOUNS):
        return Mention(tuple(words), (), True)
    phrases: list[tuple[str, list[str]]] = [("", [])]
    for word in words:
        if word in PREPOSITIONS or (word in CLAUSE_WORDS and phrases[-1][1]):
            if _strip_determiners(phrases[-1][1]):
                phrases.append((word, []))
            else:  # "to the front of the fridge": nothing before "of" but a determiner and "front"
                phrases[-1] = (word, [])
        else:
            phrases[-1][1].append(word)
    phrases = [(link, tuple(_strip_determiners(p))) for link, p in phrases]
    phrases = [(link, p) for link, p in phrases if p] or [("", ())]
    return Mention(phrases[0][1], tuple(phrases[1:]), False)


def _antecedent(said: list[tuple[int, str, Entity]], frame: int) -> Entity | None:
    """The entity a pronoun of frame ``frame`` stands for: the last object said before it, else the last
    thing said; never one of its own frame ("leave the box on it": it is not the box)."""
    things = [(role, e) for i, role, e in said if i != frame and not _is_person(e)]
    objects = [e for role, e in things if role not in LOCATIVE_ROLES]
    return (objects or [e for _, e in things] or [None])[-1]


# ---------------------------------------------------------------- names of the map's entities


class EntityNames:
    """Which entities a phrase names, and which one of several a mention means."""

    def __init__(self, entities: tuple[Entity, ...], lemmas: dict[str, str]):
        self.entities = entities
        self.lemmas = lemmas
        self.exact: dict[str, list[Entity]] = {}
        self.singular: dict[str, list[Entity]] = {}
        self.words: dict[str, list[Entity]] = {}  # one-word names, for compounds
        for entity in entities:
            for name in _entity_names(entity):
                for form in _written_forms(name.split()):
                    _add(self.exact, form, entity)
                    _add(self.singular, self._singular(form), entity)
                if " " not in name and len(name) >= MIN_COMPOUND_PART:
                    _add(self.words, name, entity)

    def _singular(self, phrase: str) -> str:
        *first, last = phrase.split(" ")
        return " ".join([*first, self.lemmas.get(last) or _singular(last)])

    def named(self, words: tuple[str, ...]) -> tuple[list[Entity], int]:
        """(entities, length of the phrase) named by the longest run of ``words`` ending at its last word;
        when nothing ends there, at the word before, and so on ("the sink nearest", "the mobile phone")."""
        for end in range(len(words), 0, -1):
            for table, form in ((self.exact, lambda p: p), (self.singular, self._singular)):
                for start in range(end):
                    for phrase in _written_forms(list(words[start:end])):
                        found = table.get(form(phrase))
                        if found:
                            return found, end - start
            # a compound whose last part is a name: "sunglasses" (glasses), "handbag" (bag)
            word = words[end - 1]
            for split in range(1, len(word) - MIN_COMPOUND_PART + 1):
                found = self.words.get(word[split:]) or self.words.get(_singular(word[split:]))
                if found:
                    return found, 1
        return [], 0

    def resolve(self, mention: Mention) -> Entity | None:
        head, rest = mention.head, list(mention.rest)
        if len(head) == 1 and head[0] in SPEAKER_WORDS | ROBOT_WORDS:
            return self._person(head[0])
        candidates, length = self.named(head)
        while not candidates and rest and rest[0][0] == "of":  # "the center of the dining room"
            head, rest = rest[0][1], rest[1:]
            candidates, length = self.named(head)
        if len(candidates) <= 1:
            return candidates[0] if candidates else None
        # several entities answer to the phrase: narrow down, most telling evidence first
        phrase = "".join(head[len(head) - length:])
        for narrow in (lambda c: [e for e in c if not _is_speaker(e) and not _is_robot(e)],
                       lambda c: [e for e in c if _atom_stem(e) == phrase],
                       lambda c: self._near_landmark(c, rest),
                       lambda c: self._named_by_modifier(c, head[: len(head) - length])):
            narrowed = narrow(candidates)
            if len(narrowed) == 1:
                return narrowed[0]
            if narrowed:
                candidates = narrowed
        return None

    def _near_landmark(self, candidates: list[Entity], rest: list[tuple[str, ...]]) -> list[Entity]:
        """The candidates near what the rest of the value names; of several, the nearest."""
        landmarks = [e for _, phrase in rest for e in self.named(phrase)[0] if e not in candidates]
        near = [(min(distance(c, m) for m in landmarks), c) for c in candidates if landmarks]
        near = [(d, c) for d, c in near if d <= NEAR_DISTANCE]
        if not near:
            return []
        best = min(d for d, _ in near)
        return [c for d, c in near if d == best]

    def _named_by_modifier(self, candidates: list[Entity], modifiers: tuple[str, ...]) -> list[Entity]:
        return [c for c in candidates if any(m in _entity_names(c) or m == _atom_stem(c) for m in modifiers)]

    def _person(self, word: str) -> Entity | None:
        found = [e for e in self.entities if (_is_speaker(e) if word in SPEAKER_WORDS else _is_robot(e))]
        return found[0] if len(found) == 1 else None


def _entity_names(entity: Entity) -> set[str]:
    """Its lexical references and its type, lower case, words split ("LivingRoom" -> "living room")."""
    kind = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", entity.type)
    return {" ".join(_words(n)) for n in (*entity.lexical_references, kind) if _words(n)}


def _written_forms(words: list[str]) -> list[str]:
    """A phrase with spaces, and written together ("bed room" -> "bedroom")."""
    return [" ".join(words)] + (["".join(words)] if len(words) > 1 else [])


def _is_speaker(entity: Entity) -> bool:
    return "me" in entity.lexical_references or _atom_stem(entity) == "me"


def _is_robot(entity: Entity) -> bool:
    return entity.type.lower() == "robot" or "you" in entity.lexical_references


def _is_person(entity: Entity) -> bool:
    return entity.type.lower() in PEOPLE_TYPES or _is_speaker(entity) or _is_robot(entity)


def _atom_stem(entity: Entity) -> str:
    """book_1484050845354 -> "book"; living_room_17 -> "livingroom" (HuRIC's atoms are stem_timestamp)."""
    stem = re.sub(r"_\d+$", "", entity.atom.lower())
    return stem.replace("_", "")


# ---------------------------------------------------------------- words


def _words(text: str) -> list[str]:
    """Lower-case words; "_" and "-" join nothing ("bath-tub" -> "bath tub"); "tv's" -> "tv"."""
    text = re.sub(r"'s\b", "", text.lower())
    return re.findall(r"[a-z0-9]+", text)


def _strip_determiners(words: list[str]) -> list[str]:
    while words and words[0] in DETERMINERS:
        words = words[1:]
    return words


def _singular(word: str) -> str:
    """Example: lights -> light, batteries -> battery, couches -> couch, glass -> glass."""
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "sses", "xes")):
        return word[:-2]
    if word.endswith("s") and not word.endswith("ss") and len(word) > 3:
        return word[:-1]
    return word


def _add(table: dict[str, list[Entity]], key: str, entity: Entity) -> None:
    found = table.setdefault(key, [])
    if entity not in found:
        found.append(entity)


def _sentence(sentence: str | Iterable[dict]) -> tuple[str, dict[str, str]]:
    """(lower-case text, surface -> lemma) of a text or of a record's tokens."""
    if isinstance(sentence, str):
        return " ".join(_words(sentence)), {}
    tokens = list(sentence)
    lemmas = {t["surface"].lower(): t["lemma"].lower() for t in tokens if t.get("lemma")}
    return " ".join(w for t in tokens for w in _words(t["surface"])), lemmas


def _position(text: str, value: str) -> int:
    """Where a value starts in the sentence (word boundary); values not found go last, in command order."""
    found = re.search(r"(?:^| )" + re.escape(" ".join(_words(value))) + r"(?: |$)", text)
    return found.start() if found else len(text) + 1
