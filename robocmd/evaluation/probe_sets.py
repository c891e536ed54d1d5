"""The probe sets, built from the splits by stage `probe_sets` (stages/probe_sets.py), scored by stage `probes`
(robocmd.evaluation.probes): clarification (issue 28) and determiners (issue 40).

Clarification, ``clarify_cases``: maps made ambiguous or incomplete, and answers to the question.

For each gold element of a split whose head is linked to an entity of the command's map (not a pronoun, not "me" or
"you", not a state or a manner):
- ``unique``: the map as it is, when no other entity shares a name with the gold one: the referent is unique,
  nothing should be asked;
and, when the grounder names it on the gold spans of the unchanged map:
- ``twin``: the map with one more entity, a twin of the gold one (same type, same names, a new atom in HuRIC's
  style, stem_timestamp), put far from every other entity. Expected ``ambiguous``, unless the command's words
  pick the original: a landmark named in the element ("the phone near the tv") or in the frame's Source,
  Location or Ground ("take the box from the table") lies within NEAR_DISTANCE of it; then ``grounded``
  (the twin is far from everything, so no such landmark is near it). When such a landmark is elsewhere in the
  sentence (gold: "take the cover" + Goal "on the bed"), a method may attach it to the element: ``attachment``,
  in neither rate; when the element's determiners decide among the two ("find a cup", "take the plates": an
  indefinite, a plural, a superlative; robocmd.grounding.determiners), ``determiner``, in neither rate either
  (determiner_cases measures those); each element is tagged ``bare`` (its words are the head phrase alone:
  "the vase") or ``modified``;
- ``named``: the same twin, which has one more name, an adjective before its first name ("red mug"), so that
  a name tells the two apart;
- ``triple``: two twins side by side, far away, and a new landmark between them, for "still several";
- ``absent``: the map without the gold entity and every entity the head phrase names, listed or by meaning (with
  data/lexicon.json's type vocabulary, as the parser): nothing fits.

Answers (``follow_ups``; ``expect``: the atom it should ground, "cancel", "again" (asked again, fewer candidates),
"none" (fits none, asked again), "located" (an absent thing placed) or "error"):
- landmark: "the one on/near the L", L an entity within NEAR_DISTANCE of the original (on: L supports things);
- room: "the one in the R", R the original's nearest room, when it is not the twin's;
- demonstrative: "that one by the L";
- ordinal: "the first one", "the second" (expect ``{"ordinal": n}``: the question's n-th candidate);
- name: "the red mug", "the red one" (named twins);
- cancel: "never mind", "forget it", "no", ...;
- none: "the one near the E", E an entity near neither candidate and the landmark of none;
- still several: "the one near the crate" (triple), then "the second one";
- malformed: "", 42 (an error, never a crash);
- absent: "it is on the L" / "it's in the R" (located), "never mind".
Seeded; every choice is a function of the record, so the set is the same on every run.

Determiners, ``determiner_cases``: maps where two entities fit the words, and what the words say.

For each gold element of a split on which clarify_cases builds its twins (a gold element linked to a thing of the
map, grounded right on the gold spans), whose value is a bare definite ("the vase": "the" and the head phrase, nothing
after it, its last word not a plural: "the plates" is already "every one") in a frame with no Source, Location or
Ground (a landmark there would pick one), the map gets a twin of the gold entity (same type and names, a new atom, far
from every entity: _twin), and the sentence one of four rewrites of the value:
- ``indefinite``: "a vase" / "an apple": expect an action, grounded to one of the two;
- ``plural``: "both vases": expect both atoms, a list;
- ``superlative``: "the closest vase" and "the farthest vase", only where the map holds one robot: expect the
  one nearer (farther from) the robot;
- ``definite``: "the vase", unchanged: expect a question, as before.
The gold frames carry the rewritten value, so the cases serve the grounder alone (--spans gold) and end to end.
Deterministic: every case is a function of its record.
"""

from __future__ import annotations

import json
import random
import re

from robocmd.corpus.huric import gold_command
from robocmd.grounding.candidates import EntityNames
from robocmd.grounding.choice import WHERE_ROLES, ground
from robocmd.grounding.describe import spoken_name
from robocmd.grounding.determiners import quantity
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.mention import read_mention
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.status import NOT_THINGS
from robocmd.grounding.words import (
    ROBOT_WORDS,
    SPEAKER_WORDS,
    entity_names,
    is_person,
    is_robot,
    is_room,
    singular,
    words,
)
from robocmd.language.command import element_values
from robocmd.language.semantic_map import SemanticMap

ADJECTIVES = ("red", "blue", "old", "small", "big", "green", "white", "black")
CANCELS = ("never mind", "forget it", "no", "cancel that", "no thanks, forget it", "stop", "nevermind",
           "forget about it", "don't bother")
NEW_LANDMARKS = ("crate", "basket", "stool", "lamp", "vase", "plant", "box", "bucket")


def targets(record: dict, semantic_map: SemanticMap):
    """(gold command, frame position, element, value index, value, gold entity, whether the grounder names it on the
    gold spans) of the elements the set is built on: every gold element linked to a thing of the map."""
    gold = gold_command(record, grounded=True)
    grounded = ground(gold, record["tokens"], semantic_map)
    for i, frame in enumerate(gold["frames"]):
        for element, raw in frame["elements"].items():
            atoms = element_values(gold["groundings"][i].get(element) or [])
            said = element_values(grounded[i].get(element) or [])
            for k, value in enumerate(element_values(raw)):
                mention = read_mention(value)
                if element in NOT_THINGS or mention.pronoun or set(mention.head) & (SPEAKER_WORDS | ROBOT_WORDS):
                    continue
                entity = semantic_map.entity(atoms[k]) if k < len(atoms) else None
                if entity is None or is_person(entity):
                    continue
                yield gold, i, element, k, value, entity, k < len(said) and said[k] == entity.atom


def clarify_cases(records: list[dict], split: str, vocabulary: dict[str, set[str]] | None,
                  seed: int = 28) -> list[dict]:
    """The clarification cases of one split (module docstring), numbered ``<split>-<n>``; ``vocabulary``: the
    lexicon's type vocabulary, which the parser grounds with (an absent thing is one no entity names by it either)."""
    cases = []
    for record in records:
        semantic_map = SemanticMap.from_json(record["map"])
        for gold, i, element, k, value, entity, right in targets(record, semantic_map):
            rng = random.Random(f"{seed}/{record['id']}/{i}/{element}/{k}")
            base = {"split": split, "id": record["id"], "sentence": record["sentence"], "tokens": record["tokens"],
                    "gold": gold, "target": {"frame": i, "element": element, "index": k, "value": value,
                                             "atom": entity.atom}}
            mention = read_mention(value)
            shape = "bare" if not mention.rest and len(mention.head) <= len(_name_words(entity, mention)) else "modified"
            names = {n for e in semantic_map.entities for n in entity_names(e) if e is not entity}
            if not names & entity_names(entity):  # every such element, named by the grounder or not
                cases.append({**base, "kind": "unique", "shape": shape, "map": record["map"], "expect": "grounded"})
            if not right:  # the twins and the absent cases are built on what the grounder names as it is
                continue
            cases += _twins(base, record, semantic_map, entity, element, i, shape, rng)
            cases.append(_absent(base, record, semantic_map, entity, mention, rng, vocabulary))
    for n, case in enumerate(cases):
        case["case"] = f"{split}-{n}"
    return cases


def _twins(base, record, semantic_map, entity, element, i, shape, rng) -> list[dict]:
    twin = _twin(entity, semantic_map, 1)
    with_twin = _map_with(record["map"], [twin])
    picked = _picking_landmark(base["gold"], i, element, base["target"]["value"], semantic_map, entity)
    # a landmark near the original elsewhere in the sentence ("take the cover | on the bed", gold: a Goal) may
    # pick it in a method's reading: neither ambiguous nor picked by construction, so left out of both
    expect = "grounded" if picked else "attachment" if _near_in_sentence(record, semantic_map, entity) else "ambiguous"
    if expect == "ambiguous" and _words_decide(semantic_map, base["target"]["value"]):
        expect = "determiner"  # "find a cup", "take the plates": the words say which, or how many (issue 40)
    follow = _answers(semantic_map, entity, twin, rng) if expect == "ambiguous" else []
    adjective = rng.choice([a for a in ADJECTIVES if a not in " ".join(entity_names(entity))])
    first = (entity.lexical_references or [entity.type.lower()])[0]
    named = {**twin, "lexical_references": [*twin["lexical_references"], f"{adjective} {first}"]}
    named_follow = [] if expect != "ambiguous" else [{"kind": "name", "answer": f"the {adjective} {first}", "expect": twin["atom"]},
                                      {"kind": "name", "answer": f"the {adjective} one", "expect": twin["atom"]}]
    a, b = _twin(entity, semantic_map, 1), _twin(entity, semantic_map, 2)
    b["coordinates"] = {**a["coordinates"], "x": a["coordinates"]["x"] + 2.0}
    taken = {n for e in semantic_map.entities for n in entity_names(e)}
    crate_name = next((n for n in NEW_LANDMARKS if n not in taken), None)
    cases = [{**base, "kind": "twin", "shape": shape, "map": with_twin, "twin": twin["atom"], "expect": expect,
              "follow_ups": follow},
             {**base, "kind": "named", "shape": shape, "map": _map_with(record["map"], [named]), "twin": twin["atom"],
              "expect": expect, "follow_ups": named_follow}]
    if crate_name and expect == "ambiguous":
        crate = {**a, "atom": f"{crate_name}_{_stamp(semantic_map, 3)}", "type": crate_name.capitalize(),
                 "lexical_references": [crate_name], "support_ability": True,
                 "coordinates": {**a["coordinates"], "x": a["coordinates"]["x"] + 1.0}}
        cases.append({**base, "kind": "triple", "shape": shape, "map": _map_with(record["map"], [a, b, crate]),
                      "twin": [a["atom"], b["atom"]], "expect": "ambiguous",
                      "follow_ups": [{"kind": "still_several", "answer": f"the one near the {crate_name}",
                                      "expect": "again", "then": {"answer": "the second one", "expect": {"ordinal": 2}}}]})
    return cases


def _answers(semantic_map: SemanticMap, entity, twin: dict, rng) -> list[dict]:
    """The follow-ups of a twin case (module docstring)."""
    out = [{"kind": "ordinal", "answer": rng.choice(["the first one", "the first", "number one"]), "expect": {"ordinal": 1}},
           {"kind": "ordinal", "answer": rng.choice(["the second one", "the second", "the last one"]), "expect": {"ordinal": 2}},
           {"kind": "cancel", "answer": rng.choice(CANCELS), "expect": "cancel"},
           {"kind": "malformed", "answer": rng.choice(["", "   ", 42, None]), "expect": "error"}]
    others = [e for e in semantic_map.entities if e is not entity and not is_person(e)]
    near = sorted((e for e in others if not is_room(e) and distance(e, entity) <= NEAR_DISTANCE
                   and not entity_names(e) & entity_names(entity)), key=lambda e: distance(e, entity))
    if near:
        landmark = _say(near[0])
        relation = "on" if near[0].support_ability else "near"
        out += [{"kind": "landmark", "answer": f"the one {relation} the {landmark}", "expect": entity.atom},
                {"kind": "demonstrative", "answer": f"that one by the {landmark}", "expect": entity.atom}]
    rooms = [e for e in semantic_map.entities if is_room(e) and e is not entity]
    if rooms and not is_room(entity):  # "the kitchen in the kitchen" says nothing
        room = min(rooms, key=lambda r: distance(r, entity))
        twin_room = min(rooms, key=lambda r: _dist_xyz(r, twin["coordinates"]))
        if room is not twin_room:
            out.append({"kind": "room", "answer": f"the one in the {_say(room)}", "expect": entity.atom})
    far = [e for e in others if not is_room(e) and distance(e, entity) > NEAR_DISTANCE and e not in near
           and not entity_names(e) & entity_names(entity)]
    if far:
        # not the landmark the question may describe either candidate by (the nearest to each)
        marks = [e for e in others if not is_room(e) and not entity_names(e) & entity_names(entity)]
        described = {id(min(marks, key=lambda e: distance(e, entity))),
                     id(min(marks, key=lambda e: _dist_xyz(e, twin["coordinates"])))}
        far = [e for e in far if id(e) not in described and _dist_xyz(e, twin["coordinates"]) > NEAR_DISTANCE]
        if far:
            out.append({"kind": "none", "answer": f"the one near the {_say(rng.choice(far))}", "expect": "none"})
    return out


def _absent(base, record, semantic_map: SemanticMap, entity, mention, rng, vocabulary) -> dict:
    gone = {id(entity)} | {id(e) for e in semantic_map.entities if entity_names(e) & entity_names(entity)}
    # every entity the head names, listed or by meaning (robocmd.grounding.meaning): once the listed ones are gone
    # a synonym, a kind of it or a word of its type may name another, so again until nothing is named
    for _ in range(8):
        left = SemanticMap(tuple(e for e in semantic_map.entities if id(e) not in gone))
        use_vocabulary(left, vocabulary)
        named = EntityNames(left, {}).named(mention.head)[0]
        if not named:
            break
        gone |= {id(e) for e in named}
    kept = [e for e in semantic_map.entities if id(e) not in gone]
    follow = [{"kind": "cancel", "answer": rng.choice(CANCELS), "expect": "cancel"}]
    near = sorted((e for e in kept if not is_room(e) and not is_person(e) and distance(e, entity) <= NEAR_DISTANCE),
                  key=lambda e: distance(e, entity))
    if near:
        follow.append({"kind": "located", "answer": f"it is on the {_say(near[0])}", "expect": "located",
                       "near": near[0].atom})
    rooms = [e for e in kept if is_room(e)]
    if rooms:
        room = min(rooms, key=lambda r: distance(r, entity))
        follow.append({"kind": "located", "answer": f"it's in the {_say(room)}", "expect": "located", "near": room.atom})
    return {**base, "kind": "absent", "shape": "", "expect": "absent", "follow_ups": follow,
            "map": {"entities": [e for e, kept_e in zip(record["map"]["entities"], semantic_map.entities)
                                 if id(kept_e) not in gone]}}


def _words_decide(semantic_map: SemanticMap, value: str) -> bool:
    """Whether the value's determiners decide among several fitting entities (robocmd.grounding.determiners: an
    indefinite, a plural or a quantifier, a superlative), so that the grounder does not ask."""
    mention = read_mention(value)
    plural = EntityNames(semantic_map, {}).named_match(mention.head).plural
    return quantity(mention.determiners, mention.head, plural, mention.after).kind is not None


def _picking_landmark(gold, i, element, value, semantic_map, entity) -> bool:
    """Whether the element's own phrases, or its frame's Source / Location / Ground, name an entity (not one with
    the gold one's names) within NEAR_DISTANCE of the gold entity."""
    names = EntityNames(semantic_map, {})
    phrases = [p for _, p in read_mention(value).rest]
    elements = gold["frames"][i]["elements"]
    phrases += [read_mention(v).head for role in WHERE_ROLES.get(element, ()) for v in element_values(elements.get(role, []))]
    mine = entity_names(entity)
    return any(distance(e, entity) <= NEAR_DISTANCE for p in phrases for e in names.named(tuple(p))[0]
               if e is not entity and not entity_names(e) & mine)


def _near_in_sentence(record: dict, semantic_map: SemanticMap, entity) -> bool:
    """Whether a phrase after a preposition anywhere in the sentence names an entity near ``entity``."""
    names = EntityNames(semantic_map, {})
    mine = entity_names(entity)
    return any(distance(e, entity) <= NEAR_DISTANCE for _, p in read_mention(record["sentence"]).rest
               for e in names.named(tuple(p))[0] if e is not entity and not entity_names(e) & mine)


def _twin(entity, semantic_map: SemanticMap, n: int) -> dict:
    """A copy of ``entity`` with a new atom (stem_timestamp, as HuRIC's), far from every entity of the map."""
    xs = [e.coordinates.x for e in semantic_map.entities]
    ys = [e.coordinates.y for e in semantic_map.entities]
    stem = re.sub(r"_\d+$", "", entity.atom)
    return {"atom": f"{stem}_{_stamp(semantic_map, n)}", "type": entity.type,
            "lexical_references": list(entity.lexical_references),
            "coordinates": {"x": max(xs) + 10.0, "y": max(ys) + 10.0, "z": entity.coordinates.z},
            "contain_ability": entity.contain_ability, "support_ability": entity.support_ability}


def _stamp(semantic_map: SemanticMap, n: int) -> int:
    stamps = [int(m.group(1)) for e in semantic_map.entities if (m := re.search(r"_(\d+)$", e.atom))]
    return max(stamps, default=1484050000000) + 1000 + n


def _map_with(raw_map: dict, extra: list[dict]) -> dict:
    return {"entities": [*raw_map["entities"], *extra]}


def _name_words(entity, mention) -> tuple[str, ...]:
    """The longest name of the entity that ends the head phrase (to tell "the vase" from "the big vase")."""
    best: tuple[str, ...] = ()
    for name in entity_names(entity):
        words = tuple(name.split())
        if mention.head[-len(words):] == words and len(words) > len(best):
            best = words
    return best or mention.head[-1:]


def _say(entity) -> str:
    return spoken_name(entity)


def _dist_xyz(entity, xyz: dict) -> float:
    c = entity.coordinates
    return ((c.x - xyz["x"]) ** 2 + (c.y - xyz["y"]) ** 2 + (c.z - xyz["z"]) ** 2) ** 0.5


# ---- determiners

WHERE = ("Source", "Location", "Ground")


def plural(word: str) -> str:
    """Example: plural("glass") == "glasses", plural("battery") == "batteries", plural("mug") == "mugs"."""
    if word.endswith(("s", "x", "z", "ch", "sh")):
        return word + "es"
    if word.endswith("y") and word[-2:-1] not in tuple("aeiou"):
        return word[:-1] + "ies"
    return word + "s"


def determiner_cases(records: list[dict], split: str) -> list[dict]:
    """The determiner cases of one split (module docstring), numbered ``<split>-<n>``."""
    cases = []
    for record in records:
        semantic_map = SemanticMap.from_json(record["map"])
        robots = [e for e in semantic_map.entities if is_robot(e)]
        for gold, i, element, k, value, entity, right in targets(record, semantic_map):
            said = words(value)
            mention = read_mention(value)
            # a plural already ("the plates", "the keys") has no singular to rewrite: left out
            if not right or said != ["the", *mention.head] or mention.rest or singular(said[-1]) != said[-1] or isinstance(
                    gold["frames"][i]["elements"][element], list) or set(WHERE) & set(gold["frames"][i]["elements"]):
                continue
            found = re.search(r"(?<![a-z])" + re.escape(value) + r"(?![a-z])", record["sentence"], flags=re.IGNORECASE)
            if found is None:
                continue
            twin = _twin(entity, semantic_map, 1)
            raw_map = _map_with(record["map"], [twin])
            head = " ".join(mention.head)
            last = mention.head[-1]
            variants = [("indefinite", f"{'an' if head[0] in 'aeiou' else 'a'} {head}", "one"),
                        ("plural", "both " + " ".join([*mention.head[:-1], plural(last)]), "both"),
                        ("definite", f"the {head}", "ask")]
            if len(robots) == 1:
                twin_entity = SemanticMap.from_json({"entities": [twin]}).entities[0]
                near = sorted([entity, twin_entity], key=lambda e: distance(e, robots[0]))
                if distance(near[0], robots[0]) != distance(near[1], robots[0]):
                    variants += [("superlative", f"the closest {head}", near[0].atom),
                                 ("superlative", f"the farthest {head}", near[1].atom)]
            for kind, new_value, expect in variants:
                sentence = record["sentence"][: found.start()] + new_value + record["sentence"][found.end():]
                frames = json.loads(json.dumps(gold["frames"]))
                frames[i]["elements"][element] = new_value
                cases.append({"split": split, "id": record["id"], "kind": kind, "sentence": sentence,
                              "gold": {"frames": frames}, "map": raw_map,
                              "target": {"frame": i, "element": element, "index": k, "value": new_value,
                                         "atom": entity.atom},
                              "twin": twin["atom"], "expect": expect})
    for n, case in enumerate(cases):
        case["case"] = f"{split}-{n}"
    return cases
