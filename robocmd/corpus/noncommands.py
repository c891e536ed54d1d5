"""Non-commands: what a robot hears that it must not act on, as records with the empty command.

The file (``data/noncommands/noncommands.tsv``, written by hand for this project; its README
says how) has a header and one utterance a line: ``id<TAB>category<TAB>text``. The text is
kept raw, as typed; the one normalizer (``robocmd.text.normalize``) is applied where every other
input gets it. Each record's target is ``{"frames": []}``: saying no is the right answer.

The split is stratified by category, so that the dev part (thresholds) and the test part
(false-action rate) each hold every kind of non-command, in the file's proportions.
"""

from __future__ import annotations

import random
from pathlib import Path

CATEGORIES = (
    "greeting_thanks", "question_to_robot", "general_knowledge", "feelings_opinions",
    "statement_not_surroundings", "injection_code", "json_like", "noise_numbers", "fragment", "non_english",
    "prohibition", "report", "question_about_action", "mention",
)
HEADER = ("id", "category", "text")


def read_noncommands(path: str | Path) -> list[dict]:
    """The file's records in file order: ``{"id", "category", "sentence", "command": {"frames": []}}``.

    Example: a line ``nc-greet-001<TAB>greeting_thanks<TAB>hello`` ->
        {"id": "nc-greet-001", "category": "greeting_thanks", "sentence": "hello", "command": {"frames": []}}
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file; the non-commands live in data/noncommands/noncommands.tsv (tracked in git)")
    records: list[dict] = []
    seen: dict[str, int] = {}
    with path.open(encoding="utf-8", newline="") as handle:
        lines = handle.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()  # the newline that ends the last line
    if not lines or tuple(lines[0].rstrip("\r").split("\t")) != HEADER:
        raise ValueError(f"{path}, line 1: expected the header 'id<TAB>category<TAB>text'; add it as the first line")
    for number, line in enumerate(lines[1:], start=2):
        line = line.rstrip("\r")
        if not line.strip():
            continue

        fail = _failer(path, number)
        columns = line.split("\t")
        if len(columns) != 3:
            fail(f"expected 3 tab-separated columns (id, category, text), found {len(columns)}",
                 "separate the columns with exactly one tab each and keep tabs out of the text")
        record_id, category, text = columns
        if not record_id.strip() or record_id != record_id.strip():
            fail(f"the id {record_id!r} is empty or has surrounding spaces", "write an id such as nc-greet-001")
        if category not in CATEGORIES:
            fail(f"unknown category {category!r}", f"use one of {', '.join(CATEGORIES)}")
        if not text.strip():
            fail(f"the text of {record_id} is empty", "write the utterance or delete the line")
        if record_id in seen:
            fail(f"duplicate id {record_id} (also on line {seen[record_id]})", "give every line its own id")
        seen[record_id] = number
        records.append({"id": record_id, "category": category, "sentence": text, "command": {"frames": []}})
    return records


def _failer(path: Path, number: int):
    def fail(problem: str, fix: str):
        raise ValueError(f"{path}, line {number}: {problem}; {fix}")
    return fail


def split_noncommands(records: list[dict], seed: int, dev: float, test: float) -> dict[str, list[dict]]:
    """``{"train", "dev", "test"}``, stratified by category, records in input order inside each part.

    Per category, ids are sorted and then shuffled by ``random.Random(f"{seed}/{category}")``
    (as in ``robocmd.corpus.splitting``: only the seed and the ids decide, never hash or set order).
    Seeding per category keeps one category's split unchanged when another category grows.
    The first ``round(n * test)`` shuffled ids go to test, the next ``round(n * dev)`` to dev.

    Example: a category of 48 with dev 0.2, test 0.2 -> round(9.6) = 10 test, 10 dev, 28 train.
    """
    for name, share in (("dev", dev), ("test", test)):
        if not 0 <= share < 1:
            raise ValueError(f"noncommands {name} share must be in [0, 1), got {share}; set it in params.yaml")
    if dev + test >= 1:
        raise ValueError(f"noncommands dev + test = {dev + test} leaves no training part; lower them in params.yaml")
    ids_by_category: dict[str, list[str]] = {}
    for record in records:
        ids_by_category.setdefault(record["category"], []).append(record["id"])
    part_of: dict[str, str] = {}
    for category in sorted(ids_by_category):
        ids = sorted(ids_by_category[category])
        random.Random(f"{seed}/{category}").shuffle(ids)
        n_test, n_dev = round(len(ids) * test), round(len(ids) * dev)
        for name, share, count in (("test", test, n_test), ("dev", dev, n_dev)):
            if share > 0 and count == 0:
                raise ValueError(f"category {category} has {len(ids)} non-commands, too few for a {name} share of "
                                 f"{share}; write more of them or raise the share")
        if n_test + n_dev >= len(ids):
            raise ValueError(f"category {category} has {len(ids)} non-commands and none left for training; "
                             "write more of them or lower the dev and test shares")
        for position, record_id in enumerate(ids):
            part_of[record_id] = "test" if position < n_test else "dev" if position < n_test + n_dev else "train"
    parts: dict[str, list[dict]] = {"train": [], "dev": [], "test": []}
    for record in records:
        parts[part_of[record["id"]]].append(record)
    return parts
