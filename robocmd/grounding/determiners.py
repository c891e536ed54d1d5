"""Phase 3 of the grounding, the determiners: how many things a value's words ask for, and which: "a mug" (any
one), "both mugs" (every one), "the closest mug".

When the words leave several candidates in the map (phase 2: two mugs), "the mug" asks which (phases 5 and 6,
robocmd.grounding.status and question); but the words may already answer that question:
- an indefinite ("a", "an", "some", "any", "either", "one of the ..."): any one will do: the one nearest the robot
  when the map holds one robot, else the first in the map;
- a plural or a quantifier ("the mugs", "both mugs", "all the mugs", "every mug", "the two mugs"): every one of
  them, a list of atoms; when the words say a number ("both": 2, "the two", "3 cups") and it is not the number
  found, the grounder asks;
- a superlative of place ("the closest mug", "the nearest", "the farthest", "the mug nearest to you", "the one
  nearest to me"): by distance to the robot ("to you", or said of no one, when the map holds one robot), or to
  the speaker ("to me", or said of no one in a map without a robot but with one speaker);
- otherwise (a definite singular: "the mug", "this mug") nothing is decided: the grounder asks.
A superlative beats the rest ("the two nearest mugs" is not read: the nearest one); a number beats a plural.
With one entity left, nothing here applies: the grounder grounds it as ever, one atom, whatever the words say (a
map's one entity may stand for a group: HuRIC's "three coffee cups" is one cup entity).

    >>> quantity(("the", "two"), ("mugs",), True)
    Quantity(kind='every', number=2, superlative=None, relative_to=None)
    >>> quantity(("a",), ("mug",), False).kind, quantity(("the",), ("closest", "mug"), False).superlative
    ('one', 'nearest')
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.grounding.relations import distance
from robocmd.grounding.words import NEAREST, SUPERLATIVES
from robocmd.language.semantic_map import Entity

INDEFINITES = frozenset({"a", "an", "some", "any", "either", "another"})
EVERY = frozenset({"both", "all", "every", "each", "these", "those"})
NUMBERS = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10}


@dataclass(frozen=True)
class Quantity:
    """What a value's words say about how many: ``kind`` "one" (any one), "every" (all of them), "nearest" or
    "farthest" (a superlative: ``superlative``), or None (nothing decided); ``number``: the number said, if
    any; ``relative_to``: "me" or "you" when the words say whom the superlative is about."""
    kind: str | None
    number: int | None = None
    superlative: str | None = None
    relative_to: str | None = None


def quantity(determiners: tuple[str, ...], head: tuple[str, ...], plural: bool,
             after: tuple[str, ...] = ()) -> Quantity:
    """The quantity of a value: its ``determiners`` (the words before its head phrase), its ``head`` phrase,
    whether the head's noun was read as a plural, and the words ``after`` the head ("nearest to you")."""
    said = [*determiners, *head, *after]
    superlative = next((w for w in said if w in SUPERLATIVES), None)
    if superlative is not None:
        at = said.index(superlative)
        whom = next((w for w in said[at + 1: at + 4] if w in ("me", "you")), None)
        return Quantity("nearest" if superlative in NEAREST else "farthest", None,
                        "nearest" if superlative in NEAREST else "farthest", whom)
    number = next((NUMBERS.get(w) or (int(w) if w.isdigit() else None) for w in determiners
                   if w in NUMBERS or w.isdigit()), None)
    if "both" in determiners:
        number = 2
    if number is not None:
        return Quantity("every", number) if number > 1 else Quantity("one", 1)
    if any(w in EVERY for w in determiners):
        return Quantity("every")
    if any(w in INDEFINITES for w in determiners) or determiners[:1] == ("one",):  # "some mugs", "one of the mugs"
        return Quantity("one")
    return Quantity("every") if plural else Quantity(None)


def decide(how: Quantity, candidates: list[Entity], robots: list[Entity], speakers: list[Entity]
           ) -> tuple[tuple[Entity, ...], str] | None:
    """(the entities the words mean among several ``candidates``, in the map's order, and why, in words), or None
    when the words leave the choice open (a definite singular; a number other than the number found; a
    superlative with neither robot nor speaker in the map)."""
    robot = robots[0] if len(robots) == 1 else None
    speaker = speakers[0] if len(speakers) == 1 else None
    if how.kind in ("nearest", "farthest"):
        whom, name = ((speaker, "the speaker") if how.relative_to == "me" else (robot, "the robot")
                      if how.relative_to == "you" else (robot, "the robot") if robot else (speaker, "the speaker"))
        if whom is None:
            return None
        ranked = sorted(candidates, key=lambda c: distance(c, whom))
        pick = ranked[0] if how.kind == "nearest" else ranked[-1]
        return (pick,), f"nearest to {name}" if how.kind == "nearest" else f"farthest from {name}"
    if how.kind == "one":
        if robot is not None:
            return (min(candidates, key=lambda c: distance(c, robot)),), "any one: the nearest to the robot"
        return (candidates[0],), "any one: the first in the map"
    if how.kind == "every":
        if how.number is not None and how.number != len(candidates):
            return None
        return tuple(candidates), "every one"
    return None
