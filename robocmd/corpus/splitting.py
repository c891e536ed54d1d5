"""The seeded train/test split (and optional k folds), identical on every machine.

Only ``random.Random(seed)`` over ids in sorted order decides membership: no hash or set
order, so the same corpus and seed give byte-identical files everywhere.
"""

from __future__ import annotations

import random


def shuffled_ids(records: list[dict], seed: int) -> list[str]:
    ids = sorted(r["id"] for r in records)
    random.Random(seed).shuffle(ids)
    return ids


def train_test_split(records: list[dict], test_size: float, seed: int) -> tuple[list[dict], list[dict]]:
    """Records stay in corpus order inside each part.

    Example: 656 records, test_size 0.1 -> round(65.6) = 66 test, 590 train.
    """
    if not 0 < test_size < 1:
        raise ValueError(f"split.test_size must be between 0 and 1, got {test_size}")
    n_test = round(len(records) * test_size)
    if not 0 < n_test < len(records):
        raise ValueError(f"{len(records)} records with test_size {test_size} leave an empty part; use a larger corpus")
    test_ids = set(shuffled_ids(records, seed)[:n_test])
    return [r for r in records if r["id"] not in test_ids], [r for r in records if r["id"] in test_ids]


def k_folds(records: list[dict], k: int, seed: int) -> list[tuple[list[dict], list[dict]]]:
    """k (train, test) pairs whose test parts partition the records (round-robin over the shuffle)."""
    if k < 2 or k > len(records):
        raise ValueError(f"split.folds must be 0 (off) or between 2 and {len(records)}, got {k}")
    order = shuffled_ids(records, seed)
    folds = []
    for i in range(k):
        test_ids = set(order[i::k])
        folds.append(([r for r in records if r["id"] not in test_ids], [r for r in records if r["id"] in test_ids]))
    return folds
