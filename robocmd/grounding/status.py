"""Phase 5 of the grounding, the status: ask, don't guess; the grounding status of every element that names a thing.

The choice (phase 4, robocmd.grounding.choice) gives an element an atom only when its words name one entity of the
map. A robot must also tell "which one?" from "there is none". ``references(command, readings, map)`` says, per value:
- ``grounded``: one atom, the one ``groundings`` holds;
- ``ambiguous``: several entities fit the words equally; ``candidates`` lists them, ranked (nearest the robot
  first, when the map has one robot; else in the map's order), each with what tells it apart: a name only it has,
  the nearest landmark, the nearest room (robocmd.grounding.describe);
- ``absent``: nothing in the map fits; ``words`` are the words that found nothing.
A pronoun that stands for an ambiguous element is ambiguous too (``same_as`` names that element): one answer
settles both. Elements that name no thing (Manner "slowly", Operational_state "on", Goal "here", "me" and "you")
get no entry.

Phase 6 (robocmd.grounding.question) turns the first open entry into the question to ask.
"""

from __future__ import annotations

from robocmd.grounding.choice import Reading
from robocmd.grounding.describe import describe_candidates, rank
from robocmd.grounding.map_index import index_of
from robocmd.language.semantic_map import SemanticMap

# Elements whose value is a state, a manner or an amount, never a thing of the map.
NOT_THINGS = frozenset({"Operational_state", "Desired_state", "Manner", "Direction", "Angle", "Degree", "Speed",
                        "Category", "Time", "Duration", "Frequency", "Distance", "Message", "Topic", "Purpose"})
# Words that name a place by its relation to the speaker or the robot, or nothing in particular: a head made of
# these alone ("here", "the left side", "something") names no entity, so nothing is absent when the map lacks it.
NO_ENTITY_WORDS = frozenset({
    "here", "there", "where", "left", "right", "side", "front", "back", "behind", "ahead", "forward", "forwards",
    "backward", "backwards", "around", "away", "down", "up", "over", "inside", "outside", "in", "out", "middle",
    "center", "centre", "corner", "top", "bottom", "way", "direction", "everywhere", "somewhere", "anywhere",
    "nowhere", "place", "position", "spot", "area", "something", "anything", "everything", "nothing", "stuff",
    "thing", "things", "whatever", "all", "lot", "bit", "meters", "metres", "meter", "metre", "steps", "step",
    "degrees", "him", "her", "them", "us", "someone", "somebody", "anyone", "anybody", "everybody", "everyone",
    "upstairs", "downstairs", "home", "again", "now", "please",
})


def references(command: dict, readings: list[Reading], semantic_map: SemanticMap) -> list[dict]:
    """One entry per value that names a thing, in sentence order (module docstring)."""
    index = index_of(semantic_map)
    by_key = {r.key: r for r in readings}
    out = []
    for reading in readings:
        i, element, k = reading.key
        if element in NOT_THINGS:
            continue
        entry = {"frame": i, "element": element, "index": k, "value": reading.value}
        if reading.choice is None:  # a pronoun
            source = by_key.get(reading.antecedent) if reading.antecedent else None
            said = {"match": {"how": "pronoun"}}
            if source is not None:
                said["same_as"] = {"frame": source.key[0], "element": source.key[1], "index": source.key[2]}
            if reading.together:
                out.append({**entry, "status": "grounded", "atoms": [e.atom for e in reading.together], **said})
            elif reading.entity is not None:
                out.append({**entry, "status": "grounded", "atom": reading.entity.atom, **said})
            elif source is not None and source.choice is not None and len(source.choice.entities) > 1:
                same = {"frame": source.key[0], "element": source.key[1], "index": source.key[2]}
                out.append({**entry, "status": "ambiguous", "same_as": same,
                            "candidates": [c["atom"] for c in _candidates(source, index)]})
            continue
        choice = reading.choice
        if reading.together:
            out.append({**entry, "status": "grounded", "atoms": [e.atom for e in reading.together],
                        **how_matched(reading)})
        elif reading.entity is not None:
            if not choice.person:
                out.append({**entry, "status": "grounded", "atom": reading.entity.atom, **how_matched(reading)})
        elif choice.person:
            continue
        elif len(choice.entities) > 1:
            out.append({**entry, "status": "ambiguous", "words": " ".join(choice.words),
                        "candidates": _candidates(reading, index)})
        elif names_a_thing(choice.words):
            out.append({**entry, "status": "absent", "words": " ".join(choice.words)})
    return out


def how_matched(reading: Reading) -> dict:
    """How a grounded value's words named its entity: ``match`` (``how``: listed, synonym, kind of, type
    vocabulary, or answer when a person's answer chose it; ``words``: the words that matched; ``name``: by
    meaning, the entity's own word they met) and, when the determiners chose among several, ``chose``
    (``why``: "any one: the nearest to the robot", "every one", "nearest to the robot", ...; ``among``: the atoms
    they chose among)."""
    choice, match = reading.choice, reading.choice.match
    if reading.entity is not None and reading.entity not in choice.entities:  # an answer chose it
        return {"match": {"how": "answer"}}
    if match is None or not match.entities:
        return {}
    found = {"how": match.level, "words": match.words}
    if match.names:
        named = dict(zip((e.atom for e in match.entities), match.names))
        first = (reading.entity or choice.entities[0]).atom
        found["name"] = named.get(first, match.names[0])
    out = {"match": found}
    if choice.decided:
        out["chose"] = {"why": choice.decided, "among": [e.atom for e in choice.among]}
    return out


def names_a_thing(words: tuple[str, ...]) -> bool:
    """Whether a head phrase that names nothing in the map would name a thing if the map had it: some word of it
    is neither a place relative to someone ("here", "the left side") nor indefinite ("something"), nor a number,
    nor a word that names nothing at all (robocmd.reading_words.holds_no_noun: "maybe possibly" read as an Agent is
    no referent, and the robot never asks "I can't see a maybe possibly here")."""
    from robocmd.reading_words import holds_no_noun

    return any(w not in NO_ENTITY_WORDS and not w.isdigit() and not holds_no_noun(w) for w in words)


def _candidates(reading: Reading, index) -> list[dict]:
    return describe_candidates(rank(list(reading.choice.entities), index), index)
