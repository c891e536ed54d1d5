"""The words the grounder reads: word classes of a mention, the names of a map's entity, singular forms.

A resource of every phase of the grounding (robocmd.grounding's docstring draws them), of the map index
(map_index), map fit and the map note: one reading of words for all of them.

    >>> words("the bath-tub's tap"), singular("batteries"), written_forms(["bed", "room"])
    (['the', 'bath', 'tub', 'tap'], 'battery', ['bed room', 'bedroom'])
"""

from __future__ import annotations

import re

from robocmd.language.semantic_map import Entity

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
# Superlatives of place ("the closest mug"): the mention reads "the one nearest to you" as a pronoun with them, the
# determiners choose by distance with them (robocmd.grounding.determiners).
NEAREST = frozenset({"closest", "nearest"})
FARTHEST = frozenset({"farthest", "furthest"})
SUPERLATIVES = NEAREST | FARTHEST
SPEAKER_WORDS = frozenset({"me", "myself", "i"})
ROBOT_WORDS = frozenset({"you", "yourself"})
PEOPLE_TYPES = frozenset({"person", "robot"})
# A room's coordinates are one point of a large area: being "far" from it says nothing.
ROOM_TYPES = frozenset({"kitchen", "garden", "studio", "hall", "corridor", "house", "building"})
MIN_COMPOUND_PART = 3  # "handbag" is a bag; shorter tails ("tv" in "stv") say nothing


def words(text: str) -> list[str]:
    """Lower-case words; "_" and "-" join nothing ("bath-tub" -> "bath tub"); "tv's" -> "tv"."""
    text = re.sub(r"'s\b", "", text.lower())
    return re.findall(r"[a-z0-9]+", text)


def strip_determiners(found: list[str]) -> list[str]:
    while found and found[0] in DETERMINERS:
        found = found[1:]
    return found


def singular(word: str) -> str:
    """Example: lights -> light, batteries -> battery, couches -> couch, glass -> glass."""
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "sses", "xes")):
        return word[:-2]
    if word.endswith("s") and not word.endswith("ss") and len(word) > 3:
        return word[:-1]
    return word


def written_forms(phrase: list[str]) -> list[str]:
    """A phrase with spaces, and written together ("bed room" -> "bedroom")."""
    return [" ".join(phrase)] + (["".join(phrase)] if len(phrase) > 1 else [])


def entity_names(entity: Entity) -> set[str]:
    """Its lexical references and its type, lower case, words split ("LivingRoom" -> "living room")."""
    kind = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", entity.type)
    return {" ".join(words(n)) for n in (*entity.lexical_references, kind) if words(n)}


def atom_stem(entity: Entity) -> str:
    """book_1484050845354 -> "book"; living_room_17 -> "livingroom" (HuRIC's atoms are stem_timestamp)."""
    stem = re.sub(r"_\d+$", "", entity.atom.lower())
    return stem.replace("_", "")


def is_speaker(entity: Entity) -> bool:
    return "me" in entity.lexical_references or atom_stem(entity) == "me"


def is_robot(entity: Entity) -> bool:
    return entity.type.lower() == "robot" or "you" in entity.lexical_references


def is_person(entity: Entity) -> bool:
    return entity.type.lower() in PEOPLE_TYPES or is_speaker(entity) or is_robot(entity)


def is_room(entity: Entity) -> bool:
    """By its type. Example: Bedroom, LivingRoom, Laundry_room and Kitchen are rooms; Table and Couch are not."""
    kind = re.sub(r"[^a-z]", "", entity.type.lower())
    return kind.endswith("room") or kind in ROOM_TYPES
