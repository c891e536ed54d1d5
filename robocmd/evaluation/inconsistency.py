"""Annotation inconsistency: commands that the corpus annotates two ways, and the ceiling that follows.

Rule (reproducible, no hand labels). Two commands are *alike* when nothing a parser reads tells them apart:
- the same **shape of words**: each token as its lemma (verbs) or lower-cased form (function words), every
  determiner as ``D`` and every run of nouns, adjectives and numbers as one slot ``N`` ("bring my red mug to
  the kitchen" -> ``bring D N to D N``);
- the same **map relations** where they decide attachment: for each "N <preposition> (D) N" of the shape
  whose two slots are grounded in the record's map, whether the two entities are near
  (robocmd.grounding.relations.is_near). shared/design.md: "the book on the table" is one element when they
  are near, a Goal when far; so two commands that differ there are not alike.

Their gold is compared as exact match compares it: the frames in order, each frame's element names and
the slot span of each value. A group of alike commands with more than one gold reading is *inconsistent*.
Any method that reads words and map gives one reading per group, so at best it matches the group's most
frequent reading: every other member is an unavoidable error, and

    ceiling = 1 - unavoidable errors / commands.

Example (HuRIC, all 656 commands: the one inconsistent group): "get me the wallet on the pillow" and "get me my
catalogue on the bedside table" are alike (``get me D N on D N``, both pairs near), but the first has Theme "the
wallet on the pillow" and the second Theme "my catalogue" + Source "on the bedside table": one of the two is an
unavoidable error.

    python scripts/annotation_ceiling.py   # -> metrics/details/annotation_ceiling.json
"""

from __future__ import annotations

from collections import defaultdict

from robocmd.grounding.relations import is_near
from robocmd.language.semantic_map import SemanticMap

CONTENT_TAGS = ("NN", "JJ", "CD")  # prefixes of the Penn tags collapsed into one slot
SLOT = "N"
DETERMINER = "D"
DETERMINERS = frozenset({"the", "a", "an", "my", "your", "his", "her", "our", "their", "this", "that", "these",
                         "those", "some"})


def _is_content(token: dict) -> bool:
    return token.get("pos", "").startswith(CONTENT_TAGS)


def slots(record: dict) -> tuple[tuple[str, ...], dict[int, int]]:
    """(the shape of words, token id -> slot index).

    Example: tokens bring/VB the/DT red/JJ mug/NN -> (("bring", "D", "N"), {1: 0, 2: 1, 3: 2, 4: 2})
    """
    shape: list[str] = []
    slot_of: dict[int, int] = {}
    previous_content = False
    for token in record["tokens"]:
        content = _is_content(token)
        if not (content and previous_content):  # a run of content words is one slot
            if content:
                shape.append(SLOT)
            elif token.get("pos", "").startswith("VB"):
                shape.append((token.get("lemma") or token["surface"]).lower())
            else:
                word = token["surface"].lower()
                shape.append(DETERMINER if word in DETERMINERS else word)
        slot_of[token["id"]] = len(shape) - 1
        previous_content = content
    return tuple(shape), slot_of


def reading(record: dict, slot_of: dict[int, int]) -> tuple:
    """The gold as exact match sees it, over slots: ((frame, ((element, first slot, last slot), ...)), ...).
    Elements keep their order within a frame type as exact match does (element name, then position)."""
    frames = []
    for frame in record["frames"]:
        elements = []
        for element in frame["elements"]:
            positions = [slot_of[t] for t in element["tokens"] if t in slot_of]
            span = (min(positions), max(positions)) if positions else (None, None)
            elements.append((element["type"], *span))
        frames.append((frame["frame"], tuple(sorted(elements, key=lambda e: (e[0], e[1] is None, e[1] or 0)))))
    return tuple(frames)


def map_relations(record: dict, shape: tuple[str, ...], slot_of: dict[int, int]) -> tuple:
    """For each "N <preposition> (D) N" of the shape whose two slots are grounded in the record's map:
    (slot a, slot b, near?). Unrelated pairs are left out: they decide no attachment. ``shape`` and ``slot_of``
    are what ``slots(record)`` gives."""
    if not record.get("map"):
        return ()
    entities = {e.atom: e for e in SemanticMap.from_json(record["map"]).entities}
    grounded: dict[int, object] = {}
    for link in record.get("groundings", []):
        entity = entities.get(link["atom"])
        if entity is not None and link["token"] in slot_of:
            grounded.setdefault(slot_of[link["token"]], entity)
    out = []
    for a, entity in grounded.items():
        b = a + 2 + (a + 2 < len(shape) and shape[a + 2] == DETERMINER)
        linker = shape[a + 1] if a + 1 < len(shape) else None
        if linker not in (None, SLOT, DETERMINER) and b in grounded and shape[b] == SLOT:
            out.append((a, b, is_near(entity, grounded[b])))
    return tuple(sorted(out))


def alike_key(record: dict) -> tuple:
    """What a parser reads of a command: its shape of words and the map's near/far among its slots."""
    shape, slot_of = slots(record)
    return shape, map_relations(record, shape, slot_of)


def inconsistent_groups(records: list[dict]) -> list[dict]:
    """The groups of alike commands with more than one gold reading, largest first; each with its readings'
    ids (most frequent reading first) and its unavoidable errors (members outside the most frequent reading)."""
    groups: dict[tuple, dict[tuple, list[str]]] = defaultdict(lambda: defaultdict(list))
    for record in records:
        shape, slot_of = slots(record)
        groups[(shape, map_relations(record, shape, slot_of))][reading(record, slot_of)].append(record["id"])
    out = []
    for (shape, _), by_reading in groups.items():
        if len(by_reading) < 2:
            continue
        ranked = sorted(by_reading.values(), key=lambda ids: (-len(ids), ids[0]))
        size = sum(len(ids) for ids in ranked)
        out.append({"shape": " ".join(shape), "commands": size, "readings": ranked,
                    "unavoidable": size - len(ranked[0])})
    return sorted(out, key=lambda g: (-g["commands"], g["shape"]))


def ceiling(records: list[dict]) -> dict:
    """The annotation-inconsistency figures of ``records``: groups, commands in them, unavoidable errors, and
    the exact-match ceiling 1 - unavoidable / commands."""
    if not records:
        raise ValueError("ceiling: no records; give the corpus (data/huric.jsonl)")
    groups = inconsistent_groups(records)
    unavoidable = sum(g["unavoidable"] for g in groups)
    return {"commands": len(records), "inconsistent_groups": len(groups),
            "commands_in_inconsistent_groups": sum(g["commands"] for g in groups),
            "unavoidable_errors": unavoidable, "ceiling": round(1 - unavoidable / len(records), 4),
            "groups": groups}


def unavoidable_ids(groups: list[dict]) -> set[str]:
    """The ids outside their group's most frequent reading (the taxonomy's "annotation inconsistency"), from
    ``inconsistent_groups`` (or ``ceiling(...)["groups"]``)."""
    return {i for g in groups for ids in g["readings"][1:] for i in ids}
