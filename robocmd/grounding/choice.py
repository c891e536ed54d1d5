"""Phase 4 of the grounding, the choice: the atom, in the robot's semantic map, of each element of a command.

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
   then the one a modifier names ("the kitchen table"), then the one near what the frame's Source or
   Location (a Sought_entity's Ground) names ("take the box from the table"); still several: the
   determiners may say which or how many ("a mug", "both mugs", robocmd.grounding.determiners); else no
   atom, never a guess (``read_values`` says which, robocmd.grounding.status says so in the result);
4. pronouns (it, them, that, this one, ...) take the atom of the most recent earlier element of
   another frame, in sentence order, that names an object (not a person, not in a locative role such
   as Goal or Source; else the most recent earlier one of any role); when that element is ambiguous, the
   pronoun is too (no atom: it is the same unknown thing, never an older one); "me" and "you"
   name the map's speaker (an entity answering to "me") and robot (type Robot, or answering to "you").
Steps 1, 2-3 and the determiners are phases 1-3 (robocmd.grounding.mention, candidates, determiners); this module
puts them together per value and per command, and takes the entity a person's answer chose (``chosen``).

Built on HuRIC's train split (stage probes gives the figures on gold spans: robocmd/evaluation/probes.py). The map
is read through its index (robocmd.grounding.map_index), built once per SemanticMap object: pass the same object
for every command and a map of thousands of entities grounds in milliseconds.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from robocmd.grounding.candidates import EntityNames, Match
from robocmd.grounding.determiners import decide, quantity
from robocmd.grounding.mention import Mention, read_mention
from robocmd.grounding.words import is_person, words
from robocmd.language.command import element_values
from robocmd.language.semantic_map import Entity, SemanticMap

# An antecedent is an object: of the elements said before a pronoun, those in these roles name places
# and landmarks ("take the plates from the table and put them ...": them = the plates).
LOCATIVE_ROLES = frozenset({"Goal", "Source", "Ground", "Location", "Place", "Area", "Path", "Containing_object",
                            "Direction"})
# (the element of a thing, the elements of the same frame that say where it is: near it), as in map_fit
WHERE_ROLES = {"Theme": ("Source", "Location"), "Sought_entity": ("Ground",)}

Key = tuple[int, str, int]  # (frame position, element, value index)


@dataclass(frozen=True)
class Choice:
    """What a mention's words leave, the determiners read: ``entities`` (one: grounded; none: absent; several:
    ambiguous), the words that named them (``words``: the head phrase read, after "of" when the head names
    nothing), and whether the mention is "me" or "you" (``person``: the map's speaker or robot, never asked
    about)."""
    entities: tuple[Entity, ...]
    words: tuple[str, ...]
    person: bool = False
    match: Match | None = None  # how the head's words named the entities (before any narrowing)
    # the determiners chose among several (robocmd.grounding.determiners): why, in words, and the entities they
    # chose among; ``entities`` then holds the one chosen, or, for a plural ("both mugs"), every one of them
    decided: str | None = None
    among: tuple[Entity, ...] = ()

    @property
    def every(self) -> bool:
        """A plural's entities, all meant: grounded together, a list of atoms."""
        return self.decided == "every one"


def choose(names: EntityNames, mention: Mention, context: list[Entity] = ()) -> Choice:
    """What the words leave (phase 2's candidates), then, of several, what the determiners choose (phase 3):
    "a mug", "both mugs", "the closest mug". ``context``: as EntityNames.candidates."""
    found = names.candidates(mention, context)
    if len(found.entities) > 1:
        how = quantity(mention.determiners, found.words, found.match.plural, mention.after)
        decided = decide(how, list(found.entities), names.index.robots, names.index.speakers)
        if decided is not None:
            return Choice(decided[0], found.words, match=found.match, decided=decided[1], among=found.entities)
    return Choice(found.entities, found.words, found.person, found.match)


def resolve(names: EntityNames, mention: Mention, context: list[Entity] = ()) -> Entity | None:
    """The one entity the mention means, or None (none, or several: never a guess)."""
    found = choose(names, mention, context).entities
    return found[0] if len(found) == 1 else None


@dataclass(frozen=True)
class Reading:
    """What the grounder made of one value: ``entity`` when it is grounded; else ``choice`` says what the words
    left (several entities, or none), or, for a pronoun, ``antecedent`` the value it stands for."""
    key: Key
    value: str
    mention: Mention
    entity: Entity | None
    choice: Choice | None = None            # None for a pronoun
    antecedent: Key | None = None           # a pronoun's: the value said before it that it stands for
    together: tuple[Entity, ...] = ()       # a plural's entities, every one meant ("both mugs"; "them" after it)


def ground(command: dict, sentence: str | Iterable[dict], semantic_map: SemanticMap | dict | str) -> list[dict]:
    """The groundings of ``command``'s frames: one object per frame, element -> atom, grounded elements only.

    ``sentence``: the command's text, or its tokens (dicts with ``surface`` and ``lemma``; their lemmas
    then serve for singular forms). ``semantic_map``: a SemanticMap or its JSON (MapError when malformed).
    An element with several values gets a list of atoms only when every value is grounded.
    """
    return groundings_of(command, read_values(command, sentence, semantic_map))


def groundings_of(command: dict, readings: list[Reading]) -> list[dict]:
    """The ``groundings`` list of a command from its values' readings (grammars/groundings.md)."""
    atoms: dict[Key, str | list[str]] = {r.key: r.entity.atom for r in readings if r.entity is not None}
    atoms.update({r.key: [e.atom for e in r.together] for r in readings if r.together})
    groundings = []
    for i, frame in enumerate(command["frames"]):
        grounded = {}
        for element, raw in frame["elements"].items():
            found = [atoms.get((i, element, k)) for k in range(len(element_values(raw)))]
            if isinstance(raw, str) and found[0]:  # one value: its atom, or a plural's list of atoms
                grounded[element] = found[0]
            elif all(isinstance(a, str) for a in found):  # several values: one atom each (a plural among them: none)
                grounded[element] = found
        groundings.append(grounded)
    return groundings


def read_values(command: dict, sentence: str | Iterable[dict], semantic_map: SemanticMap | dict | str,
                chosen: dict[Key, Entity] | None = None) -> list[Reading]:
    """Every value of ``command``, read against the map, in sentence order. ``chosen``: values whose entity is
    already known (the answer to a question: robocmd.grounding.question); pronouns after them follow them."""
    semantic_map = SemanticMap.from_json(semantic_map)
    text, lemmas = _sentence(sentence)
    # every value once, in sentence order, so that a pronoun finds the element said before it
    values = [((i, element, k), value) for i, frame in enumerate(command["frames"])
              for element, raw in frame["elements"].items() for k, value in enumerate(element_values(raw))]
    values.sort(key=lambda v: _position(text, v[1]))
    # phase 1 for every value first (a mention is its words alone), then the map's names: phase by phase
    mentions = {key: read_mention(value) for key, value in values}
    names = EntityNames(semantic_map, lemmas)
    chosen = chosen or {}
    readings: list[Reading] = []
    said: list[tuple[Key, Entity | None]] = []  # values named so far (None: ambiguous, or a plural), for pronouns
    by_key: dict[Key, Reading] = {}
    for key, value in values:
        mention = mentions[key]
        if mention.pronoun and key not in chosen:
            antecedent = _antecedent(said, key[0])
            entity = None if antecedent is None else dict(said)[antecedent]
            source = by_key.get(antecedent) if antecedent else None
            together = source.together if source is not None and key not in chosen else ()
            if entity is None and source is not None and source.choice is not None and not together \
                    and len(source.choice.entities) > 1 and (mention.determiners or mention.after):
                # "the one nearest to you": the superlative chooses among the thing said before it
                decided = decide(quantity(mention.determiners, mention.head, False, mention.after),
                                 list(source.choice.entities), names.index.robots, names.index.speakers)
                entity = decided[0][0] if decided is not None and len(decided[0]) == 1 else None
            readings.append(Reading(key, value, mention, entity, None, antecedent, together))
        else:
            choice = choose(names, mention, _where(command, key, names, mentions))
            entity = chosen.get(key) or (choice.entities[0] if len(choice.entities) == 1 else None)
            together = choice.entities if choice.every and key not in chosen else ()
            readings.append(Reading(key, value, mention, entity, choice, together=together))
            if entity is None and len(choice.entities) < 2:
                continue
        by_key[key] = readings[-1]
        if readings[-1].entity is not None or readings[-1].choice is not None:
            said.append((key, readings[-1].entity))
    return readings


def _where(command: dict, key: Key, names: EntityNames, mentions: dict[Key, Mention]) -> list[Entity]:
    """The entities the frame's other elements name as where the value's thing is (WHERE_ROLES); ``mentions``:
    every value's, read once (phase 1)."""
    i, element, _ = key
    elements = command["frames"][i]["elements"]
    return [e for role in WHERE_ROLES.get(element, ()) for k in range(len(element_values(elements.get(role, []))))
            for e in choose(names, mentions[(i, role, k)]).entities]


def _antecedent(said: list[tuple[Key, Entity | None]], frame: int) -> Key | None:
    """The value a pronoun of frame ``frame`` stands for: the last object said before it, else the last
    thing said; never one of its own frame ("leave the box on it": it is not the box). A value that is
    still ambiguous (entity None) counts as said: the pronoun is that same thing."""
    things = [(key, e) for key, e in said if key[0] != frame and (e is None or not is_person(e))]
    objects = [key for key, e in things if key[1] not in LOCATIVE_ROLES]
    return (objects or [key for key, _ in things] or [None])[-1]


def _sentence(sentence: str | Iterable[dict]) -> tuple[str, dict[str, str]]:
    """(lower-case text, surface -> lemma) of a text or of a record's tokens."""
    if isinstance(sentence, str):
        return " ".join(words(sentence)), {}
    tokens = list(sentence)
    lemmas = {t["surface"].lower(): t["lemma"].lower() for t in tokens if t.get("lemma")}
    return " ".join(w for t in tokens for w in words(t["surface"])), lemmas


def _position(text: str, value: str) -> int:
    """Where a value starts in the sentence (word boundary); values not found go last, in command order."""
    found = re.search(r"(?:^| )" + re.escape(" ".join(words(value))) + r"(?: |$)", text)
    return found.start() if found else len(text) + 1
