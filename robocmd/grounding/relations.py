"""Spatial relations between entities of a semantic map, from their coordinates.

"The mug on the table" names a mug that is NEAR the table; HuRIC's maps put related entities on
neighbouring cells. ``NEAR_DISTANCE`` was chosen on the TRAINING split only (``fit_near_threshold``
over data/split/train.jsonl): for each gold element whose head is linked to an entity and whose span
links another one ("the book on the table in the kitchen": table -> kitchen), the two are a related
pair; the head and every other entity of the map are unrelated pairs. On train (95 related, 437
unrelated pairs) the threshold with the best TPR - FPR is sqrt(2) = 1.414 (grid neighbours, diagonals
included): 94.7 % of related pairs and 2.3 % of unrelated ones lie within it. 1.5 keeps sqrt(2)
inside whatever the float rounding; the next related distance is 2.83.

    python -c "import json; from robocmd.grounding.relations import fit_near_threshold; \\
        print(fit_near_threshold([json.loads(l) for l in open('data/split/train.jsonl')]))"
"""

from __future__ import annotations

import math

from robocmd.language.semantic_map import Entity

NEAR_DISTANCE = 1.5  # map units; fitted on train (module docstring); sensible range 1 .. 3


def distance(a: Entity, b: Entity) -> float:
    """Euclidean distance between two entities' coordinates."""
    return math.dist((a.coordinates.x, a.coordinates.y, a.coordinates.z),
                     (b.coordinates.x, b.coordinates.y, b.coordinates.z))


def is_near(a: Entity, b: Entity, threshold: float = NEAR_DISTANCE) -> bool:
    """Example: entities at (0, 0, 0) and (1, 1, 0) are near (distance 1.414 <= 1.5); at (0, 0, 0) and (2, 0, 0) far."""
    return distance(a, b) <= threshold


def is_far(a: Entity, b: Entity, threshold: float = NEAR_DISTANCE) -> bool:
    return not is_near(a, b, threshold)


def related_pairs(records: list[dict]) -> tuple[list[float], list[float]]:
    """(related, unrelated) distances from gold records (see the module docstring); use train records only."""
    related, unrelated = [], []
    for record in records:
        coords = {e["atom"]: e["coordinates"] for e in record["map"]["entities"]}
        linked = {g["token"]: g["atom"] for g in record["groundings"]}
        for frame in record["frames"]:
            for element in frame["elements"]:
                head = element.get("atom")
                if head not in coords:
                    continue
                others = {linked[t] for t in element["tokens"] if linked.get(t) in coords} - {head}
                if not others:
                    continue
                for atom, xyz in coords.items():
                    if atom != head:
                        d = math.dist(*((c["x"], c["y"], c["z"]) for c in (coords[head], xyz)))
                        (related if atom in others else unrelated).append(d)
    return related, unrelated


def fit_near_threshold(records: list[dict]) -> float:
    """The distance that best separates related from unrelated pairs (max TPR - FPR; the smallest on ties).

    Example: related at 1.0 and 1.41, unrelated at 1.2 and 5.0: threshold 1.0 gives 1/2 - 0/2 = 0.5,
    1.41 gives 2/2 - 1/2 = 0.5, so 1.0 (the smaller).
    """
    related, unrelated = related_pairs(records)
    if not related or not unrelated:
        raise ValueError("fit_near_threshold: no related or no unrelated pairs; give records with maps and groundings")

    def youden(t: float) -> float:
        return sum(d <= t for d in related) / len(related) - sum(d <= t for d in unrelated) / len(unrelated)

    return max(sorted(set(related)), key=lambda t: (youden(t), -t))
