"""The robot's semantic map: the entities a command's words can be grounded to.

The format is grammars/semantic_map.schema.json, exactly what stages/convert.py writes as a record's
``map``:

    {"entities": [{"atom": "book_1484050845354", "type": "Book", "lexical_references": ["book", "novel"],
                   "coordinates": {"x": 2.0, "y": 13.0, "z": 0.0},
                   "contain_ability": false, "support_ability": false}]}

Validated in plain Python (no jsonschema dependency); tests/test_semantic_map.py checks that the
schema file and this validator accept and refuse the same maps. A refused map raises ``MapError``
naming what is wrong and where ("entities[2]: no 'atom'").

Example:
    >>> m = SemanticMap.from_json('{"entities": [{"atom": "mug_1", "type": "Mug", "lexical_references": ["mug"],'
    ...     ' "coordinates": {"x": 1, "y": 2, "z": 0}, "contain_ability": true, "support_ability": false}]}')
    >>> m.entity("mug_1").coordinates
    Coordinates(x=1.0, y=2.0, z=0.0)
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

ENTITY_KEYS = ("atom", "type", "lexical_references", "coordinates", "contain_ability", "support_ability")
AXES = ("x", "y", "z")


class MapError(ValueError):
    """Why an object is not a semantic map: what is wrong and where, e.g. "entities[2]: no 'atom'"."""


@dataclass(frozen=True)
class Coordinates:
    x: float
    y: float
    z: float


@dataclass(frozen=True)
class Entity:
    atom: str
    type: str
    lexical_references: tuple[str, ...]
    coordinates: Coordinates
    contain_ability: bool
    support_ability: bool


@dataclass(frozen=True)
class SemanticMap:
    entities: tuple[Entity, ...] = ()

    @classmethod
    def from_json(cls, value: SemanticMap | dict | str) -> SemanticMap:
        """A map from its JSON text or its parsed object (a SemanticMap is returned as it is)."""
        if isinstance(value, SemanticMap):
            return value
        if isinstance(value, (str, bytes)):
            try:
                value = json.loads(value)
            except json.JSONDecodeError as err:
                raise MapError(f"not JSON: {err}") from None
        return _read_map(value)

    def to_json(self) -> dict:
        """The object ``from_json`` reads (the schema's shape)."""
        return {"entities": [{"atom": e.atom, "type": e.type, "lexical_references": list(e.lexical_references),
                              "coordinates": {a: getattr(e.coordinates, a) for a in AXES},
                              "contain_ability": e.contain_ability, "support_ability": e.support_ability}
                             for e in self.entities]}

    @property
    def atoms(self) -> frozenset[str]:
        return frozenset(e.atom for e in self.entities)

    def entity(self, atom: str) -> Entity | None:
        return next((e for e in self.entities if e.atom == atom), None)


# ---------------------------------------------------------------- validation


def _read_map(obj) -> SemanticMap:
    if not isinstance(obj, dict):
        raise MapError(f"a semantic map is an object {{\"entities\": [...]}}, not {type(obj).__name__}")
    _no_unknown_keys(obj, ("entities",), "the map")
    if "entities" not in obj:
        raise MapError("the map has no 'entities'; write {\"entities\": []} for an empty map")
    if not isinstance(obj["entities"], list):
        raise MapError(f"'entities' is {type(obj['entities']).__name__}, not a list")
    entities = []
    seen: dict[str, int] = {}
    for i, raw in enumerate(obj["entities"]):
        entity = _read_entity(raw, f"entities[{i}]")
        if entity.atom in seen:
            raise MapError(f"entities[{i}]: atom {entity.atom!r} is also entities[{seen[entity.atom]}]'s; "
                           "atoms must be unique")
        seen[entity.atom] = i
        entities.append(entity)
    return SemanticMap(tuple(entities))


def _read_entity(raw, where: str) -> Entity:
    if not isinstance(raw, dict):
        raise MapError(f"{where}: an entity is an object, not {type(raw).__name__}")
    _no_unknown_keys(raw, ENTITY_KEYS, where)
    for key in ENTITY_KEYS:
        if key not in raw:
            raise MapError(f"{where}: no {key!r}")
    for key in ("atom", "type"):
        if not isinstance(raw[key], str) or not raw[key]:
            raise MapError(f"{where}: {key!r} is {raw[key]!r}; write a non-empty string")
    refs = raw["lexical_references"]
    if not isinstance(refs, list) or not all(isinstance(r, str) and r for r in refs):
        raise MapError(f"{where}: 'lexical_references' is {refs!r}; write a list of non-empty strings")
    for key in ("contain_ability", "support_ability"):
        if not isinstance(raw[key], bool):
            raise MapError(f"{where}: {key!r} is {raw[key]!r}; write true or false")
    return Entity(raw["atom"], raw["type"], tuple(refs), _read_coordinates(raw["coordinates"], f"{where}.coordinates"),
                  raw["contain_ability"], raw["support_ability"])


def _read_coordinates(raw, where: str) -> Coordinates:
    if not isinstance(raw, dict):
        raise MapError(f"{where}: write an object {{\"x\": ..., \"y\": ..., \"z\": ...}}, not {type(raw).__name__}")
    _no_unknown_keys(raw, AXES, where)
    values = []
    for axis in AXES:
        if axis not in raw:
            raise MapError(f"{where}: no {axis!r}")
        value = raw[axis]
        # a bool is an int in Python but not a number in JSON
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise MapError(f"{where}.{axis}: {value!r} is not a number")
        # NaN and infinity are no position (every distance to them is NaN or infinite); Python's JSON reader
        # accepts NaN and Infinity, JSON itself does not
        try:
            number = float(value)
        except OverflowError:  # an integer beyond any float
            number = math.inf
        if not math.isfinite(number):
            raise MapError(f"{where}.{axis}: {value!r} is not a finite number; write the entity's position")
        values.append(number)
    return Coordinates(*values)


def _no_unknown_keys(obj: dict, allowed: tuple[str, ...], where: str) -> None:
    unknown = sorted(set(obj) - set(allowed))
    if unknown:
        raise MapError(f"{where}: unknown key {unknown[0]!r}; allowed: {', '.join(allowed)}")
