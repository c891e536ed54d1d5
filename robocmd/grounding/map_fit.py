"""How well a reading of the grammar NLU fits the robot's semantic map (method ``grammar_nlu`` with a map).

Words alone cannot tell "take the mug on the table in the living room" (Taking: one whole Theme) from
"take the book on the table near the wine glass" (Bringing: Theme "the book on the table", Goal "near
the wine glass"); the map can. In HuRIC's gold commands (issue #19, train split):
- a locative phrase inside an element ("the mug ON THE TABLE") names an entity near the element's
  head: 120 of 120 such pairs lie within robocmd.grounding.relations.NEAR_DISTANCE;
- a Source names an entity near the Theme (33 of 33): what is taken is where it is taken from; so do a
  Ground near the Sought_entity ("find the keys in the kitchen") and a Location near a Theme ("there is
  some bread on the desk");
- a Goal names one far from the Theme (140 of 143 beyond NEAR_DISTANCE): nothing is brought where it
  already is. Exempt: a room (the map places a room at one point of a large area) and a region of a
  landmark ("to the left of the television", "to the side of the bathtub": a few steps may do).
- a thing is brought to a person as its Beneficiary, not its Goal: of the train and dev commands' elements that
  name a person of the map, 46 are a Bringing's Beneficiary and none a Goal of a frame that moves a thing, so
  a Goal that names a person counts -1 when the frame moves a Theme ("take the screwdriver to daniele");
- a Containing_object names a thing that can contain others, a Container_portal one that cannot (the map's
  contain_ability): 9 of 9 and 6 of 6 of the train and dev commands ("close the cabinet", "close the blinds").

``MapFit(map)(command)`` counts, over these relations, +1 for each that the map bears out and -1 for each
it contradicts; a relation whose words name no entity of the map counts 0 (no evidence, no penalty).
Names are read as the grounder reads them (robocmd.grounding.choice), and an ambiguous name (two mugs)
counts as near when ANY of its entities is near: a reading fits when some grounding of it does.

Example (a mug at (1, 1), a table at (1, 2), a kitchen far away):
    fit = MapFit(semantic_map)
    fit({"frames": [{"frame": "Taking", "elements": {"Theme": "the mug on the table"}}]}) == 1       # near: +1
    fit({"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Goal": "on the table"}}]}) == -1
"""

from __future__ import annotations

from robocmd.grounding.candidates import EntityNames
from robocmd.grounding.mention import read_mention
from robocmd.grounding.words import PREPOSITIONS, ROOM_TYPES, is_person, is_room  # noqa: F401  (is_room: read from here too)
from robocmd.grounding.words import words as _words
from robocmd.language.command import element_values
from robocmd.language.semantic_map import Entity, SemanticMap

# (the element of the thing, the elements that say where it is now: near it)
NEAR_ROLES = (("Theme", ("Source", "Location")), ("Sought_entity", ("Ground",)))
# an element that names what can hold things (True: "close the cabinet") or an opening or cover that cannot
# ("close the blinds"): train and dev commands, 9 of 9 Containing_objects and 6 of 6 Container_portals
CONTAINER_ROLES = {"Containing_object": True, "Container_portal": False}
# the elements of a thing that is moved, whose Goal is where it is not yet (far from it); not Attaching's
# Item ("connect the microwave to the socket": attached, so near)
MOVED_ROLES = ("Theme", "Cotheme")
# The first word of a preposition run that places a thing ("on", "next to", "in front of"); a phrase
# after "of", "for", "from", "to" or "with" inside an element says something else ("the bottle of wine",
# "the dining room from the living room").
LOCATIVE = frozenset({"on", "in", "at", "near", "by", "beside", "besides", "inside", "under", "underneath",
                      "behind", "above", "below", "over", "upon", "beneath", "onto", "into", "within",
                      "against", "around", "along", "next", "close", "top", "front"})
def inner_phrases(value: str) -> list[tuple[tuple[str, ...], list[str]]]:
    """The phrases after a value's first one, each with the run of prepositions that opens it.

    Example: inner_phrases("on the mug next to the plate of pasta")
             == [(("next", "to"), ["the", "plate"]), (("of",), ["pasta"])]
    """
    phrases: list[tuple[tuple[str, ...], list[str]]] = [((), [])]
    for word in _words(value):
        if word in PREPOSITIONS:
            if phrases[-1][1]:
                phrases.append(((word,), []))
            else:  # a run of prepositions ("next to", "in front of") opens one phrase
                phrases[-1] = ((*phrases[-1][0], word), [])
        else:
            phrases[-1][1].append(word)
    return [p for p in phrases if p[1]][1:]


class MapFit:
    """The map-consistency count of a command's frames (module docstring); built once per map."""

    def __init__(self, semantic_map: SemanticMap | dict | str):
        # the map's index (robocmd.grounding.map_index): built once per SemanticMap object, whatever the readings
        self.names = EntityNames(SemanticMap.from_json(semantic_map), {})
        self.index = self.names.index

    def __call__(self, command: dict) -> int:
        return sum(self._frame(frame["elements"]) for frame in command["frames"])

    def names_something(self, command: dict) -> bool:
        """Whether some element of the command names an entity of the map ("the fridge", "the bathroom")."""
        return any(self._read(value)[0] for frame in command["frames"] for raw in frame["elements"].values()
                   for value in element_values(raw))

    def _frame(self, elements: dict) -> int:
        total = 0
        heads: dict[str, list[tuple[list[Entity], bool]]] = {}
        for role, raw in elements.items():
            for value in element_values(raw):
                head, region, landmarks = self._read(value)
                heads.setdefault(role, []).append((head, region))
                if role in CONTAINER_ROLES and head:
                    total += _vote(any(e.contain_ability for e in head) == CONTAINER_ROLES[role])
                # every locative phrase inside a value names something near its head ("the mug on the table")
                total += sum(_vote(self._near(head, landmark)) for landmark in landmarks)
        for thing, located in NEAR_ROLES:
            for obj, _ in heads.get(thing, []):
                total += sum(_vote(self._near(obj, place)) for role in located for place, _ in heads.get(role, []))
        for thing in MOVED_ROLES:
            for obj, _ in heads.get(thing, []):
                for goal, region in heads.get("Goal", []):
                    if any(is_person(g) for g in goal):  # a person is whom it is brought to, not where
                        total += _vote(False)
                        continue
                    if region or any(is_room(g) for g in goal):
                        continue
                    near = self._near(obj, goal)
                    total += _vote(None if near is None else not near)
        return total

    def _read(self, value: str) -> tuple[list[Entity], bool, list[list[Entity]]]:
        """(entities the head phrase names, whether it is a region "the left of" a landmark, entities each
        locative inner phrase names) of one value; [] for a phrase that names nothing. As the grounder
        reads it: "the center of the dining room" names the room (a region of it)."""
        mention = read_mention(value)
        if mention.pronoun:
            return [], False, []
        head, rest, region = mention.head, list(mention.rest), False
        found = self.names.named(head)[0]
        while not found and rest and rest[0][0] == "of":
            head, rest, region = rest[0][1], rest[1:], True
            found = self.names.named(head)[0]
        them = {id(e) for e in found}
        landmarks = [[e for e in self.names.named(tuple(words))[0] if id(e) not in them]
                     for link, words in inner_phrases(value) if link[0] in LOCATIVE]
        return list(found), region, [m for m in landmarks if m]

    def _near(self, a: list[Entity], b: list[Entity]) -> bool | None:
        """Whether some entity of ``a`` is near (NEAR_DISTANCE) some entity of ``b``; None when either names
        nothing. The map's grid answers it when the lists are long (robocmd.grounding.map_index)."""
        if not a or not b:
            return None
        return self.index.any_near(a, b)


def _vote(agrees: bool | None) -> int:
    return 0 if agrees is None else (1 if agrees else -1)
