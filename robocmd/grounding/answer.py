"""The answer, read for the choice (phase 4): what a person's answer to a clarification question says: which
candidate, where the thing is, or stop. Its entity is what robocmd.grounding.question gives the choice as
``chosen``; it reads the answer's words with phase 2's names (robocmd.grounding.candidates) and nothing later.

``read_answer(answer, clarification, names)`` -> ``Answer(kind, entities, note)``, where kind is
- "cancel": "never mind", "forget it", "no", "cancel that", "stop": no action;
- "chosen": one candidate ("the one on the table", "in the kitchen", "the second", "that one by the sink",
  "the coffee mug", "the closest one", "either"), or, for an absent thing, the one entity its new words name;
- "several": the answer fits more than one candidate (``entities``: those left, to ask again);
- "located": for an absent thing, where it is ("it's on the table"): ``entities`` are the places named;
- "none": it fits no candidate ("neither", "the one near the oven" when none is), or names nothing the map has;
- "unclear": it says nothing that picks or places ("that one", "hmm"): ask again.
``note`` says why, in words for the person ("None of them is near the oven.").

Candidates are matched on what the question said of them (robocmd.grounding.describe: names only they have, the
nearest landmark, the nearest room) and on the map itself (near within robocmd.grounding.relations.NEAR_DISTANCE),
so an answer about a landmark the question did not mention works too. Ordinals follow the question's order.

    >>> read_answer("the second one", clarification, names).kind                      # doctest: +SKIP
    'chosen'
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from robocmd.grounding.candidates import EntityNames
from robocmd.grounding.relations import NEAR_DISTANCE, distance
from robocmd.grounding.words import DETERMINERS, PREPOSITIONS, singular, words
from robocmd.language.semantic_map import Entity, SemanticMap
from robocmd.text import answer_words

# Whole answers (politeness and "oh", "well" set aside) that call the action off, a bare "no" among them; anywhere in
# an answer, STRONG_CANCEL calls it off whatever else it says ("never mind, i'll get it myself"); the short ones ("no",
# "stop", "nothing") only as the whole answer ("no, the other one" corrects, it does not cancel).
CANCELS = answer_words.CANCELS | answer_words.NOES
STRONG_CANCEL = answer_words.STRONG_CANCEL
ANY = frozenset({"either", "either one", "either of them", "any", "any one", "anyone", "any of them", "whichever",
                 "whichever one", "whichever you like", "it doesn t matter", "doesn t matter", "does not matter",
                 "it does not matter", "you choose", "you pick", "your choice", "don t care", "i don t care",
                 "either is fine", "any is fine", "any will do", "either will do", "whatever"})
NONE = frozenset({"none", "neither", "none of them", "neither of them", "neither one", "not those", "not these",
                  "another one", "a different one", "some other one", "none of those", "neither of those"})
NEAREST = frozenset({"closest", "nearest", "closer", "nearer"})
FARTHEST = frozenset({"farthest", "furthest", "farther", "further"})
# Words around the content of an answer that say nothing about which one ("i mean the one ...", "yes, it's ...").
FILLERS = frozenset({"i", "mean", "meant", "want", "wanted", "need", "would", "like", "d", "please", "thanks",
                     "thank", "you", "oh", "well", "um", "uh", "hmm", "er", "sorry", "actually", "it", "is", "s",
                     "that", "this", "these", "those", "one", "ones", "yes", "yeah", "yep", "ok", "okay", "sure",
                     "right", "just", "robot", "take", "bring", "get", "grab", "use", "pick", "the", "a", "an",
                     "there", "which", "was", "thing", "m", "talking", "about", "re", "ll", "we", "are", "so"})


@dataclass(frozen=True)
class Answer:
    kind: str                            # cancel, chosen, several, located, none, unclear (module docstring)
    entities: tuple[Entity, ...] = ()
    note: str = ""


def read_answer(answer: str, clarification: dict, names: EntityNames | SemanticMap) -> Answer:
    """The answer's kind (module docstring). ``names``: the map's EntityNames, or the map (its names, no lemmas)."""
    if isinstance(names, SemanticMap):
        names = EntityNames(names, {})
    said = words(answer)
    core = " ".join(w for w in said if w not in {"please", "thanks", "thank", "oh", "well", "um", "uh", "robot"})
    core = re.sub(r"^(?:no )+(?=\S)", "", core) if core not in CANCELS else core  # "no, the other ..." corrects
    if core in CANCELS or STRONG_CANCEL.search(core):
        return Answer("cancel", (), "Cancelled: nothing will be done.")
    index = names.index
    candidates = [index.by_atom[c["atom"]] for c in clarification.get("candidates", []) if c["atom"] in index.by_atom]
    if candidates and _strip(core) in ANY:
        return Answer("chosen", (candidates[0],), "Either will do: the first one.")
    if _strip(core) in NONE:
        return Answer("none", (), f"None of them, then. I can't see another {clarification['words']}.")
    if candidates:
        position = answer_words.ordinal(said, len(candidates))
        if position is not None:
            if not 1 <= position <= len(candidates):
                return Answer("none", (), f"There are only {len(candidates)}.")
            return Answer("chosen", (candidates[position - 1],))
        return _pick(said, candidates, clarification, names)
    return _place(said, clarification, names)


def _pick(said: list[str], candidates: list[Entity], clarification: dict, names: EntityNames) -> Answer:
    """Which candidates the answer's names, landmarks and rooms leave."""
    head, places = _phrases(said)
    left, evidence, unknown = list(candidates), False, []
    them = {id(c) for c in candidates}
    described = {c["atom"]: c for c in clarification["candidates"]}
    if head:
        named = names.named(tuple(head))[0]
        mine = [e for e in named if id(e) in them]
        others = [e for e in named if id(e) not in them]
        if mine and len(mine) < len(left):
            left, evidence = [c for c in left if any(c is e for e in mine)], True
        elif not mine and others:  # "the table": said for "the one on the table"
            places.insert(0, ("", head))
        elif not mine:
            by_word = [c for c in left if _has_word(described[c.atom]["names"], head)]
            if by_word:
                left, evidence = by_word, len(by_word) < len(left)
            elif set(head) & (NEAREST | FARTHEST) and (anchor := _anchor(names)):
                far = bool(set(head) & FARTHEST)
                left, evidence = [sorted(left, key=lambda c: distance(c, anchor), reverse=far)[0]], True
            else:
                unknown += [w for w in head if w not in NEAREST | FARTHEST]
    for link, phrase in places:
        landmarks = [e for e in names.named(tuple(phrase))[0] if id(e) not in them]
        if not landmarks:
            unknown += phrase
            continue
        evidence = True
        fits = _at_landmark(left, landmarks, described)
        if not fits:
            return Answer("none", (), f"None of them is {_relation(link)} the {' '.join(phrase)}.")
        left = fits
    if not evidence:
        if unknown:
            return Answer("none", (), f"I don't know {' '.join(unknown)!r} here.")
        return Answer("unclear", tuple(left), "I can't tell which one from that.")
    if len(left) == 1:
        return Answer("chosen", tuple(left))
    return Answer("several", tuple(left), f"That fits {len(left)} of them.")


def _place(said: list[str], clarification: dict, names: EntityNames) -> Answer:
    """An absent thing: new words that name it ("i mean the cup"), or where it is ("it's on the table")."""
    head, places = _phrases(said)
    if head:
        named = list(names.named(tuple(head))[0])
        if named and not places:
            return Answer("chosen" if len(named) == 1 else "several", tuple(named))
        if named and places:
            landmarks = [e for link, p in places for e in names.named(tuple(p))[0] if e not in named]
            near = [e for e in named if any(distance(e, m) <= NEAR_DISTANCE for m in landmarks)] or named
            return Answer("chosen" if len(near) == 1 else "several", tuple(near))
    spots = [e for _, p in places for e in names.named(tuple(p))[0]]
    if spots:
        return Answer("located", tuple(spots), f"I will look for the {clarification['words']} there.")
    if head or places:
        return Answer("none", (), f"I can't find {' '.join(head + [w for _, p in places for w in p])!r} here either.")
    return Answer("unclear", (), "I can't tell where from that.")


def _phrases(said: list[str]) -> tuple[list[str], list[tuple[str, list[str]]]]:
    """(the words before any preposition, content words only; [(preposition, words)] after each)."""
    head: list[str] = []
    places: list[tuple[str, list[str]]] = []
    for word in said:
        if word in PREPOSITIONS:
            if places and not places[-1][1]:  # "next to", "in front of": one link
                places[-1] = (places[-1][0] + " " + word, [])
            else:
                places.append((word, []))
        elif word not in FILLERS and word not in DETERMINERS:
            (places[-1][1] if places else head).append(word)
    return head, [(link, p) for link, p in places if p]


def _at_landmark(candidates: list[Entity], landmarks: list[Entity], described: dict) -> list[Entity]:
    """The candidates the map has near one of ``landmarks``; when none is, those the question described by one of
    them (its nearest landmark, its room: "the one in the kitchen" is nowhere near the kitchen's one point)."""
    near = [c for c in candidates if any(distance(c, m) <= NEAR_DISTANCE for m in landmarks)]
    if near:
        return near
    atoms = {m.atom for m in landmarks}
    return [c for c in candidates
            if any((described[c.atom].get(key) or {}).get("atom") in atoms for key in ("landmark", "room"))]


def _anchor(names: EntityNames) -> Entity | None:
    """Whom "the closest one" is close to: the robot, else the speaker."""
    index = names.index
    return (index.robots or index.speakers or [None])[0]


def _has_word(candidate_names: list[str], head: list[str]) -> bool:
    """Whether a word of the answer is in a name that only this candidate has ("the red one": "red mug")."""
    mine = {singular(w) for n in candidate_names for w in n.split()}
    return any(singular(w) in mine for w in head if w not in NEAREST | FARTHEST)


def _strip(text: str) -> str:
    return re.sub(r"^(?:the |a |an )", "", text)


def _relation(link: str) -> str:
    return link if link and link not in ("of",) else "near"

