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

from robocmd.grounding.map_index import CELL, MapIndex, cell_of
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.words import is_person, is_room
from robocmd.language.semantic_map import Entity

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
    them = {id(c) for c in candidates}
    found = []
    for c in candidates:
        others = [o for o in candidates if o is not c]
        names = sorted((n for n in index.names[id(c)] if not any(n in index.names[id(o)] for o in others)),
                       key=lambda n: (-len(n.split()), n))
        landmark = nearest_landmark(c, index, them)
        room = min((r for r in index.rooms if id(r) not in them), key=lambda r: distance(c, r), default=None)
        found.append({"atom": c.atom, "names": names,
                      "landmark": None if landmark is None else _landmark(c, landmark),
                      "room": None if room is None else {"atom": room.atom, "name": spoken_name(room)}})
    for c, entity in zip(found, candidates):
        others = [o for o in candidates if o is not entity]
        c["description"] = _description(c, [o for o in found if o is not c], entity, others, index)
    seen: dict[str, int] = {}
    for c in found:  # two alike descriptions ("near the table", two tables), or none: say where
        seen[c["description"]] = seen.get(c["description"], 0) + 1
    for c, entity in zip(found, candidates):
        if not c["description"] or seen[c["description"]] > 1:
            c["description"] = _at(entity)
    return [{"atom": c["atom"], "description": c["description"], "names": c["names"], "landmark": c["landmark"],
             "room": c["room"]} for c in found]


def nearest_landmark(entity: Entity, index: MapIndex, exclude: set[int]) -> Entity | None:
    """The nearest entity that is not in ``exclude`` (ids), a person, the robot or a room; rings of grid cubes
    outwards, so that a map of thousands is not read whole (the first ring that holds one, and the next)."""
    def fits(e: Entity) -> bool:
        return id(e) not in exclude and e is not entity and not is_person(e) and not is_room(e)

    x, y, _ = cell_of(entity)
    best, best_d = None, math.inf
    for ring in range(MAX_RINGS):
        if best is not None and best_d <= (ring - 1) * CELL:  # nothing unread is nearer than (ring - 1) cubes
            return best
        for key in _ring(x, y, index.levels, ring):
            for e in index.grid.get(key, ()):
                if fits(e) and ((d := distance(entity, e)) < best_d or (d == best_d and index.order[id(e)]
                                                                        < index.order[id(best)])):
                    best, best_d = e, d
    everything = [(distance(entity, e), index.order[id(e)], e) for e in index.entities if fits(e)]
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


def _description(c: dict, others: list[dict], entity: Entity, other_entities: list[Entity], index: MapIndex) -> str:
    """The first thing only this candidate has: a name; a landmark that is no other's, or that it alone is near
    (the other mug is "nearest" the same sink, but far from it); a room no other's. "" when none."""
    if c["names"]:
        return f"the {c['names'][0]}"
    landmark = c["landmark"]
    if landmark:
        mark = index.by_atom[landmark["atom"]]
        alone = all(o["landmark"] is None or o["landmark"]["atom"] != landmark["atom"] for o in others)
        only_near = landmark["relation"] != "nearest" and all(distance(o, mark) > NEAR_DISTANCE for o in other_entities)
        if alone or only_near:
            return f"the one {landmark['relation']} the {landmark['name']}"
    room = c["room"]
    if room and all(o["room"] is None or o["room"]["atom"] != room["atom"] for o in others):
        return f"the one in the {room['name']}"
    return ""  # filled in with the position (describe_candidates)


def _at(entity: Entity) -> str:
    c = entity.coordinates
    return f"the one at x {_number(c.x)}, y {_number(c.y)}"


def _number(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else f"{v:.1f}"
