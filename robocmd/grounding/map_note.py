"""The map in the prompt: one line naming what the command's words name in the map, and what lies near what.

"bring the book on the table in the kitchen" is a Theme "the book on the table" when the book lies on the
table, and a Theme "the book" with the Goal "on the table" when it does not; only the map tells. The LLM sees
the map as one line after the command (robocmd.llm.prompts.chat_messages), short because every prompt token is
paid for in each training step and each generation:

    Map: book near table; kitchen

- the items are the phrases of the command that name entities of the map (robocmd.grounding.candidates, as the
  grounder reads them), in the command's order, once each; the speaker and the robot are left out ("me",
  "you": always there);
- "A near B": some entity A names lies within the near distance (robocmd.grounding.relations) of one B names;
- a room is one point of a large area, so nearness to it says nothing: rooms are named, never "near";
- "Map: none" when the words name nothing in the map (the map was given, but nothing of it is named).

    >>> from robocmd.language.semantic_map import SemanticMap
    >>> def entity(atom, x):
    ...     return {"atom": atom, "type": atom.split("_")[0].title(), "lexical_references": [atom.split("_")[0]],
    ...             "coordinates": {"x": x, "y": 0, "z": 0}, "contain_ability": False, "support_ability": True}
    >>> m = SemanticMap.from_json({"entities": [entity("book_1", 0), entity("table_1", 1), entity("kitchen_1", 9)]})
    >>> map_note("bring the book on the table in the kitchen", m)
    'Map: book near table; kitchen'
    >>> map_note("go to the garden", m)
    'Map: none'
"""

from __future__ import annotations

import random

from robocmd.grounding.candidates import EntityNames
from robocmd.grounding.map_index import index_of
from robocmd.grounding.words import is_person, is_room, words
from robocmd.language.semantic_map import Entity, SemanticMap

MAX_PHRASE_WORDS = 3  # "living room", "coffee table", "bottle of water": the longest names HuRIC's maps use
MAX_ITEMS = 8          # a long command in a big map: the first phrases it names; the note stays a line


def named_phrases(sentence: str, semantic_map: SemanticMap) -> list[tuple[str, list[Entity]]]:
    """(phrase, the entities it names) for each phrase of ``sentence`` that names entities, in order, once each.

    The longest phrase ending at a word wins ("living room", not "room"); a word inside it names nothing more, and
    a phrase naming the same entities as an earlier one is left out.
    """
    names = EntityNames(semantic_map, {})
    ws = words(sentence)
    found: list[tuple[str, list[Entity]]] = []
    end = len(ws)
    while end > 0:  # right to left, so that the longest phrase ending at a word takes its words
        for start in range(max(0, end - MAX_PHRASE_WORDS), end):  # longest first
            entities, length = names.named(tuple(ws[start:end]))
            if entities and length == end - start:  # the whole window names them, ending at this word
                found.append((" ".join(ws[start:end]), [e for e in entities if not is_person(e)]))
                end = start
                break
        else:
            end -= 1
    once, seen = [], set()
    for phrase, entities in reversed(found):  # "remote" and "controller" naming one entity: the first phrase
        key = frozenset(id(e) for e in entities)
        if entities and key not in seen:
            seen.add(key)
            once.append((phrase, entities))
    return once


def map_note(sentence: str, semantic_map: SemanticMap) -> str:
    """The prompt's map line for ``sentence`` (module docstring)."""
    phrases = named_phrases(sentence, semantic_map)[:MAX_ITEMS]
    if not phrases:
        return "Map: none"
    index = index_of(semantic_map)
    things = [(p, [e for e in es if not is_room(e)]) for p, es in phrases]
    near = {(a, b) for i, (a, a_entities) in enumerate(things) for b, b_entities in things[i + 1:]
            if a_entities and b_entities and index.any_near(a_entities, b_entities)}
    paired = {p for pair in near for p in pair}
    items = []
    for i, (a, _) in enumerate(phrases):  # in the command's order: each pair at its first phrase
        items += [f"{a} near {b}" for b, _ in phrases[i + 1:] if (a, b) in near]
        items += [] if a in paired else [a]
    return "Map: " + "; ".join(items)


def map_notes(sentences: list[str], maps: list[SemanticMap | None]) -> list[str | None]:
    """The map line of each sentence that comes with a map, None for one without."""
    return [None if m is None else map_note(s, m) for s, m in zip(sentences, maps)]


def sampled_map_notes(records: list[dict], sentences: list[str], share: float, seed: int) -> list[str | None]:
    """Training's map lines (train.map_prompt): for a seeded ``share`` of the examples, None for the rest.

    A command's line is read from its own map. A non-command has none, so it borrows the map of a command
    drawn at random: at inference a robot sends its map with every sentence, commands or not, and a model
    that saw the map line with commands only would learn "a map line means a command".
    """
    pool = [r["map"] for r in records if r.get("frames") and r.get("map")]
    if not pool:
        raise ValueError("train.map_prompt > 0, but no training command has a map (the `map` field of data/huric.jsonl)")
    parsed: dict[int, SemanticMap] = {}  # one reading per map object: the examples repeat records
    maps: list[SemanticMap | None] = []
    for i, record in enumerate(records):
        rng = random.Random(f"{seed}/map/{i}")
        if rng.random() >= share:
            maps.append(None)
            continue
        raw = record.get("map") or pool[rng.randrange(len(pool))]
        if id(raw) not in parsed:
            parsed[id(raw)] = SemanticMap.from_json(raw)
        maps.append(parsed[id(raw)])
    return map_notes(sentences, maps)
