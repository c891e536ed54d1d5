"""The GPSR knowledge base, the names a command's words hold, and the arena map made of it.

The 2018 generator's knowledge base lies beside para_train.txt in the GPSR folder (robocmd/evaluation/gpsr_split.py):
objects.xml (objects, their categories, where they are kept), names.xml (people's names), locations.xml (rooms and
the places in them). read_kb reads it; KnowledgeBase.named_things and names_in give the names in a command's words,
which the scorer (robocmd/evaluation/gpsr.py) asks an output to keep; arena_map is the semantic map of the arena, as
a robot in it would hold it (the scorer's ``--map``).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from robocmd.evaluation.gpsr_split import DIR_PARAM, KB_FILES, SPLIT_FILE, GpsrError
from robocmd.text.normalize import normalize

# ---------------------------------------------------------------- the knowledge base


@dataclass(frozen=True)
class Place:
    name: str
    room: str
    placement: bool
    beacon: bool


@dataclass(frozen=True)
class KnowledgeBase:
    objects: dict[str, str]                  # object -> its category
    homes: dict[str, tuple[str, str]]        # category -> (its default place, that place's room), as the KB says
    names: tuple[str, ...]                   # people's names, each once, in the file's order
    rooms: tuple[str, ...]
    places: tuple[Place, ...]                # a place in two rooms ("sink") is two

    def named_things(self) -> dict[tuple[str, ...], str]:
        """Each name's words (normalized, as the parser sees them) -> its kind (object, category, name, room, place)."""
        found: dict[tuple[str, ...], str] = {}
        for kind, names in (("object", self.objects), ("category", set(self.objects.values())), ("name", self.names),
                            ("room", self.rooms), ("place", [p.name for p in self.places])):
            for name in names:
                found.setdefault(tuple(normalize(name).text.split()), kind)
        found.pop((), None)
        return found


# the renames locations.xml's comment records ("sideboard -> side table"): objects.xml still uses some old names
_RENAMED = {"sideboard": "side table", "night table": "nightstand", "towel rail": "towel rack", "washbasin": "sink"}


def _xml(path: Path):
    if not path.is_file():
        raise GpsrError(f"{path}: no such file; set {DIR_PARAM} in params.yaml (or --dir) to the folder holding "
                        f"{SPLIT_FILE} and {', '.join(KB_FILES)}")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as err:
        line = err.position[0] if err.position else 0
        raise GpsrError(f"{path}:{line}: not well-formed XML ({err}); restore the file from its source (SOURCE)") from None


def read_kb(folder: str | Path) -> KnowledgeBase:
    """The knowledge base of a GPSR folder (objects.xml, names.xml, locations.xml)."""
    folder = Path(folder)
    objects: dict[str, str] = {}
    homes: dict[str, tuple[str, str]] = {}
    for category in _xml(folder / "objects.xml").iter("category"):
        name = category.get("name", "").strip()
        for obj in category.iter("object"):
            if obj.get("name", "").strip():
                objects.setdefault(obj.get("name").strip(), name)
        where = category.get("defaultLocation", "").strip()
        if name and where:
            homes.setdefault(name, (_RENAMED.get(where, where), category.get("room", "").strip()))
    names = tuple(dict.fromkeys(n.text.strip() for n in _xml(folder / "names.xml").iter("name") if n.text and n.text.strip()))
    rooms, places = [], []
    for room in _xml(folder / "locations.xml").iter("room"):
        rname = room.get("name", "").strip()
        rooms.append(rname)
        for loc in room.iter("location"):
            places.append(Place(loc.get("name", "").strip(), rname, loc.get("isPlacement") == "true",
                                loc.get("isBeacon") == "true"))
    return KnowledgeBase(objects, homes, names, tuple(rooms), tuple(places))


def names_in(words: Sequence[str], things: dict[tuple[str, ...], str]) -> list[tuple[str, ...]]:
    """The knowledge-base names in a sentence's words, longest first at each position, not overlapping.

    Example: names_in("put it on the dining table".split(), {("dining", "table"): "place", ("table",): "place"})
             == [("dining", "table")]
    """
    longest = max((len(t) for t in things), default=0)
    found, i = [], 0
    while i < len(words):
        for n in range(min(longest, len(words) - i), 0, -1):
            if tuple(words[i:i + n]) in things:
                found.append(tuple(words[i:i + n]))
                i += n
                break
        else:
            i += 1
    return found


# ---------------------------------------------------------------- the arena map

ROOM_SIZE = 10.0      # map units: rooms are squares side by side, three to a row
PLACE_RADIUS = 3.5    # the places of a room stand on a circle around its centre (> NEAR_DISTANCE apart)
OBJECT_STEP = 0.1     # the objects of a place stand at it, a little apart
# places things are put in rather than on
CONTAINERS = frozenset({"cabinet", "cupboard", "drawer", "fridge", "freezer", "microwave", "dishwasher", "wardrobe",
                        "dresser", "bookshelf", "washing machine", "bathroom cabinet", "cutlery drawer", "box", "bag",
                        "bowl", "mug", "glass"})


def _atom(name: str, used: dict[str, int]) -> str:
    stem = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_") or "thing"
    used[stem] = used.get(stem, 0) + 1
    return f"{stem}_{used[stem]}"


def _type(name: str) -> str:
    return "".join(w.capitalize() for w in re.split(r"[^A-Za-z0-9]+", name) if w) or "Thing"


def arena_map(kb: KnowledgeBase) -> dict:
    """The semantic map (grammars/semantic_map.schema.json) of the knowledge base's arena, as its robot would hold it.

    Rooms side by side (ROOM_SIZE squares); each room's places on a circle inside it; each object at the place its
    category is kept (objects.xml's defaultLocation in its room, else a place of that name in another room, else the
    centre of its room, or of the first room when locations.xml has no such room), named by its name and its
    category; each person standing at one of the beacons in turn; the speaker
    ("me") and the robot ("you") at the first room's centre. Deterministic: the same files give the same map.
    """
    used: dict[str, int] = {}
    entities: list[dict] = []

    def add(name: str, kind: str, refs: Iterable[str], x: float, y: float, contain: bool = False, support: bool = False):
        entities.append({"atom": _atom(name, used), "type": kind, "lexical_references": list(dict.fromkeys(refs)),
                         "coordinates": {"x": round(x, 3), "y": round(y, 3), "z": 0.0},
                         "contain_ability": contain, "support_ability": support})
        return entities[-1]

    centres: dict[str, tuple[float, float]] = {}
    for i, room in enumerate(kb.rooms):
        cx, cy = (i % 3 + 0.5) * ROOM_SIZE, (i // 3 + 0.5) * ROOM_SIZE
        centres[room] = (cx, cy)
        add(room, _type(room), [room.lower()], cx, cy)
    spots: dict[tuple[str, str], tuple[float, float]] = {}
    beacons: list[tuple[float, float]] = []
    for room in kb.rooms:
        here = [p for p in kb.places if p.room == room]
        cx, cy = centres[room]
        for k, place in enumerate(here):
            angle = 2 * math.pi * k / max(1, len(here))
            x, y = cx + PLACE_RADIUS * math.cos(angle), cy + PLACE_RADIUS * math.sin(angle)
            spots[(place.name, room)] = (x, y)
            if place.beacon:
                beacons.append((x, y))
            inside = place.name in CONTAINERS
            add(place.name, _type(place.name), [place.name.lower()], x, y, contain=inside,
                support=place.placement and not inside)
    placed: dict[tuple[str, str], int] = {}
    for obj, category in kb.objects.items():
        where, room = kb.homes.get(category, ("", ""))
        key = (where, room) if (where, room) in spots else next((k for k in spots if k[0] == where), None)
        if key is None:
            x, y = centres.get(room, centres[kb.rooms[0]] if kb.rooms else (0.0, 0.0))
            key = ("", room)
        else:
            x, y = spots[key]
        k = placed[key] = placed.get(key, 0) + 1
        add(obj, _type(obj), [obj.lower(), category.lower()], x + OBJECT_STEP * k, y, contain=obj in CONTAINERS)
    for k, person in enumerate(kb.names):
        x, y = beacons[k % len(beacons)] if beacons else (0.0, 0.0)
        add(person, "Person", [person.lower()], x, y - OBJECT_STEP)
    x, y = centres[kb.rooms[0]] if kb.rooms else (0.0, 0.0)
    add("me", "Person", ["me"], x, y + 1.0)
    add("robot", "Robot", ["robot", "you", "yourself"], x, y - 1.0)
    return {"entities": entities}
