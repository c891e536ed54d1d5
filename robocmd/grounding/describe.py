"""What tells candidates apart in the map, in words a person would use: a name, a landmark, a room.

``describe_candidates(candidates, index)`` gives each candidate of an ambiguous element:
- ``names``: its names that no other candidate has ("coffee mug" beside a plain "mug");
- ``landmark``: the nearest entity that is not a candidate, a person, the robot or a room, with the relation
  a person would say: "on" a thing that supports others, "in" one that contains them, "near" another, all
  within robocmd.grounding.relations.NEAR_DISTANCE; "nearest" beyond it;
- ``room``: the nearest room (robocmd.grounding.map_fit.is_room; a room is one point of its area in the map);
- ``description``: the first of these that only this candidate has, as "the coffee mug", "the one on the
  table", "the one in the kitchen"; else where it is ("the one at x 3, y 4").

    >>> [c["description"] for c in describe_candidates([mug_1, mug_2], index)]       # doctest: +SKIP
    ['the one near the sink', 'the one on the table']
"""

from __future__ import annotations

import math
import re
from collections import Counter

from robocmd.grounding.map_index import CELL, MapIndex, cell_of
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.words import is_person, is_room
from robocmd.language.semantic_map import Entity

MAX_DESCRIBED = 12  # candidates described by landmark and room; the rest by a name only they have, or the position
MAX_RINGS = 64  # beyond this many cubes around, the nearest landmark is searched in the whole map


def spoken_name(entity: Entity) -> str:
    """How to say an entity: its first lexical reference, else its type in words. Example: LivingRoom -> "living room"."""
    if entity.lexical_references:
        return " ".join(entity.lexical_references[0].lower().split())
    return re.sub(r"(?<=[a-z])(?=[A-Z])", " ", entity.type).lower().replace("_", " ")


def rank(candidates: list[Entity], index: MapIndex) -> list[Entity]:
    """Nearest the robot first when the map has one robot (the one it would reach first); else the map's order."""
    if len(index.robots) != 1:
        return list(candidates)
    robot = index.robots[0]
    return sorted(candidates, key=lambda c: distance(c, robot))


def describe_candidates(candidates: list[Entity], index: MapIndex) -> list[dict]:
    """Each candidate's names, landmark, room and description (module docstring), in the candidates' order.
    Counts, not pairs; and past the first MAX_DESCRIBED (a big map: "the chair" names hundreds), only a name or
    the position: the question reads out the first few (robocmd.grounding.question.MAX_LISTED)."""
    them = {id(c) for c in candidates}
    name_count = Counter(n for c in candidates for n in index.names[id(c)])
    found = []
    for k, c in enumerate(candidates):
        names = sorted((n for n in index.names[id(c)] if name_count[n] == 1), key=lambda n: (-len(n.split()), n))
        described = k < MAX_DESCRIBED
        landmark = nearest(c, index, lambda e: id(e) not in them and not is_person(e) and not is_room(e)) \
            if described else None
        room = nearest(c, index, lambda e: id(e) not in them and is_room(e)) if described and index.rooms else None
        found.append({"atom": c.atom, "names": names,
                      "landmark": None if landmark is None else _landmark(c, landmark),
                      "room": None if room is None else {"atom": room.atom, "name": spoken_name(room)}})
    marks = Counter(c["landmark"]["atom"] for c in found if c["landmark"])
    rooms = Counter(c["room"]["atom"] for c in found if c["room"])
    every = len(candidates) <= MAX_DESCRIBED  # the counts cover every candidate
    for c in found:
        c["description"] = _description(c, marks, rooms, every, index, them)
    seen = Counter(c["description"] for c in found)
    for c, entity in zip(found, candidates):  # two alike descriptions ("near the table", two tables), or none
        if not c["description"] or seen[c["description"]] > 1:
            c["description"] = _at(entity)
    return [{"atom": c["atom"], "description": c["description"], "names": c["names"], "landmark": c["landmark"],
             "room": c["room"]} for c in found]


def nearest(entity: Entity, index: MapIndex, fits) -> Entity | None:
    """The nearest entity for which ``fits`` holds (not ``entity`` itself; the map's order breaks a tie); rings of
    grid cubes outwards, so that a map of thousands is not read whole (the first ring that holds one, and the
    next), the whole map only beyond MAX_RINGS."""
    x, y, _ = cell_of(entity)
    best, best_d = None, math.inf
    for ring in range(MAX_RINGS):
        if best is not None and best_d <= (ring - 1) * CELL:  # nothing unread is nearer than (ring - 1) cubes
            return best
        for key in _ring(x, y, index.levels, ring):
            for e in index.grid.get(key, ()):
                if e is not entity and fits(e) and ((d := distance(entity, e)) < best_d or (
                        d == best_d and index.order[id(e)] < index.order[id(best)])):
                    best, best_d = e, d
    everything = [(distance(entity, e), index.order[id(e)], e) for e in index.entities if e is not entity and fits(e)]
    return min(everything, key=lambda t: t[:2])[2] if everything else None


def _ring(x: int, y: int, levels: list[int], r: int):
    """The cubes whose (x, y) lie at Chebyshev distance exactly ``r`` from (x, y), at every height that holds
    entities: whatever lies beyond ring r is more than r cubes away, whatever its height."""
    span = range(-r, r + 1)
    for dx in span:
        for dy in span:
            if max(abs(dx), abs(dy)) == r:
                for z in levels:
                    yield (x + dx, y + dy, z)


def _landmark(entity: Entity, landmark: Entity) -> dict:
    d = distance(entity, landmark)
    if d > NEAR_DISTANCE:
        relation = "nearest"
    elif landmark.support_ability:
        relation = "on"
    elif landmark.contain_ability:
        relation = "in"
    else:
        relation = "near"
    return {"atom": landmark.atom, "name": spoken_name(landmark), "relation": relation, "distance": round(d, 3)}


def _description(c: dict, marks: Counter, rooms: Counter, every: bool, index: MapIndex, them: set[int]) -> str:
    """The first thing only this candidate has: a name; a landmark no other candidate has (``every``: the counts
    cover all of them), or that it alone is near in the map (the other mug is "nearest" the same sink, but far
    from it); a room no other's. "" when none."""
    if c["names"]:
        return f"the {c['names'][0]}"
    landmark = c["landmark"]
    if landmark:
        alone = every and marks[landmark["atom"]] == 1
        if alone or (landmark["relation"] != "nearest" and _near_count(index.by_atom[landmark["atom"]], index, them) == 1):
            return f"the one {landmark['relation']} the {landmark['name']}"
    room = c["room"]
    if room and every and rooms[room["atom"]] == 1:
        return f"the one in the {room['name']}"
    return ""  # filled in with the position (describe_candidates)


def _near_count(mark: Entity, index: MapIndex, them: set[int]) -> int:
    """How many candidates lie within NEAR_DISTANCE of ``mark``: the grid's cubes around it, not every candidate."""
    return sum(1 for e in index.around(mark) if id(e) in them and distance(mark, e) <= NEAR_DISTANCE)


def _at(entity: Entity) -> str:
    c = entity.coordinates
    return f"the one at x {_number(c.x)}, y {_number(c.y)}"


def _number(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else f"{v:.1f}"
