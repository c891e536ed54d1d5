import copy
import json

import pytest
from conftest import entity_xml, hrc, semantic_map_xml, write_corpus
from fixtures.json_schema import accepts

from robocmd.corpus.huric import read_corpus
from robocmd.language.command import GRAMMARS_DIR
from robocmd.language.semantic_map import Coordinates, MapError, SemanticMap

SCHEMA = json.loads((GRAMMARS_DIR / "semantic_map.schema.json").read_text(encoding="utf-8"))

MUG = {"atom": "mug_1", "type": "Mug", "lexical_references": ["mug", "cup"],
       "coordinates": {"x": 1.0, "y": 2.5, "z": 0.0}, "contain_ability": True, "support_ability": False}
ROOM = {"atom": "livingroom_2", "type": "Living_room", "lexical_references": ["living room"],
        "coordinates": {"x": -4, "y": 0, "z": 1}, "contain_ability": False, "support_ability": False}


def _schema_accepts(value) -> bool:
    return accepts(value, SCHEMA)


def _python_accepts(value) -> bool:
    try:
        SemanticMap.from_json(value)
    except MapError:
        return False
    return True


def _without(entity: dict, key: str) -> dict:
    return {k: v for k, v in entity.items() if k != key}


def _with(entity: dict, path: str, value) -> dict:
    out = copy.deepcopy(entity)
    *parents, last = path.split(".")
    target = out
    for p in parents:
        target = target[p]
    target[last] = value
    return out


GOOD = [
    {"entities": []},
    {"entities": [MUG]},
    {"entities": [MUG, ROOM]},                       # integer coordinates are numbers too
    {"entities": [_with(MUG, "lexical_references", [])]},
]
BAD = [
    [MUG],                                           # not an object
    {},                                              # no entities
    {"entities": {"mug_1": MUG}},                    # entities not a list
    {"entities": [MUG], "robot": "r_1"},             # unknown top-level key
    {"entities": ["mug_1"]},                         # entity not an object
    *({"entities": [_without(MUG, key)]} for key in MUG),   # each required key missing in turn
    {"entities": [_with(MUG, "atom", "")]},
    {"entities": [_with(MUG, "atom", 7)]},
    {"entities": [_with(MUG, "type", None)]},
    {"entities": [_with(MUG, "lexical_references", "mug")]},
    {"entities": [_with(MUG, "lexical_references", ["mug", ""])]},
    {"entities": [_with(MUG, "lexical_references", ["mug", 3])]},
    {"entities": [_with(MUG, "coordinates", [1, 2, 0])]},
    {"entities": [_with(MUG, "coordinates", {"x": 1, "y": 2})]},
    {"entities": [_with(MUG, "coordinates.x", "1.0")]},
    {"entities": [_with(MUG, "coordinates.y", True)]},
    {"entities": [_with(MUG, "coordinates.angle", 0.0)]},
    {"entities": [_with(MUG, "contain_ability", "true")]},
    {"entities": [_with(MUG, "support_ability", 0)]},
    {"entities": [_with(MUG, "colour", "red")]},
]


@pytest.mark.parametrize("value", GOOD + BAD)
def test_schema_and_validator_agree(value):
    assert _schema_accepts(value) == _python_accepts(value)


def test_the_cases_cover_both_verdicts():
    assert all(_python_accepts(v) for v in GOOD) and not any(_python_accepts(v) for v in BAD)


@pytest.mark.parametrize("value, message", [
    ({"entities": [MUG, _without(MUG, "atom")]}, r"entities\[1\]: no 'atom'"),
    ({"entities": [_with(MUG, "coordinates.x", "1.0")]}, r"entities\[0\]\.coordinates\.x: '1\.0' is not a number"),
    ({"entities": [_with(MUG, "colour", "red")]}, r"entities\[0\]: unknown key 'colour'"),
    ({"entities": [MUG, ROOM, MUG]}, r"entities\[2\]: atom 'mug_1' is also entities\[0\]'s"),  # Python only
    ("{\"entities\": [", "not JSON"),
    ({"entities": None}, "'entities' is NoneType, not a list"),
])
def test_error_says_what_and_where(value, message):
    with pytest.raises(MapError, match=message):
        SemanticMap.from_json(value)


def test_map_error_is_a_value_error():
    assert issubclass(MapError, ValueError)


def test_text_dict_and_map_give_the_same_map():
    m = SemanticMap.from_json({"entities": [MUG, ROOM]})
    assert SemanticMap.from_json(json.dumps({"entities": [MUG, ROOM]})) == m
    assert SemanticMap.from_json(m) is m
    assert m.atoms == {"mug_1", "livingroom_2"}
    assert m.entity("livingroom_2").coordinates == Coordinates(-4.0, 0.0, 1.0)
    assert m.entity("nowhere") is None
    assert SemanticMap.from_json(m.to_json()) == m


def test_reads_what_convert_writes(tmp_path):
    text = hrc("8", "take the mug", [("Taking", [1], [("Theme", [2, 3], 3)])],
               semantic_map_xml([entity_xml("mug_1", "Mug", ["mug", "cup"], (1, 2.5, 0), contain="true")], [(3, "mug_1")]))
    write_corpus(tmp_path, {"m/8.hrc": text})
    (record,) = read_corpus(tmp_path)
    m = SemanticMap.from_json(json.dumps(record["map"]))
    assert m.to_json() == record["map"] == {"entities": [MUG]}
