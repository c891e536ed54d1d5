"""The map index (robocmd.grounding.map_index): built once per map object, and the grounder's answers unchanged."""

from __future__ import annotations

import json
import random

import pytest
from conftest import ROOT

from robocmd.grounding import map_index
from robocmd.grounding.candidates import EntityNames
from robocmd.grounding.choice import ground, resolve
from robocmd.grounding.map_fit import MapFit
from robocmd.grounding.map_index import index_of
from robocmd.grounding.mention import read_mention
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.words import entity_names, singular, written_forms
from robocmd.language.semantic_map import MapError, SemanticMap

NAMES = [["mug"], ["cup", "mug"], ["table"], ["kitchen table"], ["book"], ["books"], ["sink"], ["glasses"],
         ["bag"], ["handbag"], ["living room"], ["lights"]]


def random_map(n: int, seed: int, side: float = 12.0) -> SemanticMap:
    rng = random.Random(seed)
    return SemanticMap.from_json({"entities": [
        {"atom": f"e_{k}", "type": rng.choice(["Thing", "Mug", "Table", "LivingRoom"]),
         "lexical_references": rng.choice(NAMES),
         "coordinates": {"x": round(rng.uniform(-side, side), 1), "y": round(rng.uniform(-side, side), 1), "z": 0.0},
         "contain_ability": rng.random() < 0.3, "support_ability": rng.random() < 0.3} for k in range(n)]})


def test_the_index_is_built_once_per_map_object_and_ignored_by_equality():
    m = random_map(20, 0)
    assert index_of(m) is index_of(m) and MapFit(m).index is index_of(m) is EntityNames(m, {}).index
    assert m == SemanticMap.from_json(m.to_json())  # the cached index is no field
    assert index_of(SemanticMap.from_json(m.to_json())) is not index_of(m)


@pytest.mark.parametrize("lemmas", [{}, {"books": "book", "lights": "light", "glasses": "glass", "mugs": "mug"}])
def test_the_singular_table_is_the_one_built_with_the_sentence_lemmas(lemmas):
    m = random_map(60, 1)
    table: dict[str, list] = {}
    for e in m.entities:  # the unindexed grounder's table, built with the lemmas
        for name in entity_names(e):
            for form in written_forms(name.split()):
                *first, last = form.split(" ")
                key = " ".join([*first, lemmas.get(last) or singular(last)])
                if e not in table.setdefault(key, []):
                    table[key].append(e)
    names = EntityNames(m, lemmas)
    for key, found in table.items():
        assert names.singular.get(key) == found, key


@pytest.mark.parametrize("seed", range(4))
def test_the_grid_answers_as_comparing_every_pair(seed, monkeypatch):
    m = random_map(400, seed)
    index = index_of(m)
    points, among = list(m.entities[:150]), list(m.entities[150:])
    brute = [min(distance(p, a) for a in among) for p in points]
    monkeypatch.setattr(map_index, "BRUTE_FORCE_PAIRS", 0)  # the grid, always
    assert index.nearest_within(points, among) == [d if d <= NEAR_DISTANCE else None for d in brute]
    assert index.any_near(points[:3], among) == any(d <= NEAR_DISTANCE for d in brute[:3])


def test_groundings_are_the_same_with_the_grid_on_every_huric_map(monkeypatch):
    path = ROOT / "data/huric.jsonl"
    if not path.is_file():
        pytest.skip("data/huric.jsonl is missing: run stages/convert.py")
    from robocmd.corpus.huric import gold_command

    records = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]
    brute = [ground(gold_command(r, grounded=True), r["tokens"], r["map"]) for r in records]
    monkeypatch.setattr(map_index, "BRUTE_FORCE_PAIRS", 0)
    assert [ground(gold_command(r, grounded=True), r["tokens"], r["map"]) for r in records] == brute


def test_a_big_map_grounds_what_its_words_name():
    m = SemanticMap.from_json({"entities": [*random_map(3000, 5, side=200).to_json()["entities"],
        {"atom": "vase_1", "type": "Vase", "lexical_references": ["vase"], "coordinates": {"x": 500, "y": 500, "z": 0},
         "contain_ability": True, "support_ability": False}]})
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the vase"}}]}
    assert ground(command, "take the vase", m) == [{"Theme": "vase_1"}]
    assert resolve(EntityNames(m, {}), read_mention("the mug")) is None  # hundreds of mugs: never a guess


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf"), 10 ** 400])
def test_a_coordinate_that_is_not_a_finite_number_is_a_map_error(value):
    raw = {"entities": [{"atom": "a_1", "type": "A", "lexical_references": ["a"],
                         "coordinates": {"x": 0, "y": value, "z": 0}, "contain_ability": False, "support_ability": False}]}
    with pytest.raises(MapError, match=r"entities\[0\]\.coordinates\.y: .* is not a finite number"):
        SemanticMap.from_json(raw)
    with pytest.raises(MapError, match="not a finite number"):
        SemanticMap.from_json(json.dumps(raw).replace("Infinity", "Infinity"))  # JSON text: NaN, Infinity
