"""The LLM methods with the robot's map: their answers re-attached by map fit (robocmd.grounding.reattach), on dev and CV.

    python scripts/analysis/eval_reattach.py                       # finetuned, hybrid, constrained, guided
    python scripts/analysis/eval_reattach.py constrained --show    # and each command it changes

The LLM methods decode from the words alone, so their answers with a map are their answers without one, then
re-attached; this replays the re-attachment on the predictions already made:
- dev: data/predictions/<method>/dev.jsonl, with each dev command's map (59 commands);
- CV: the 5-fold CV's out-of-fold predictions (data/cv_pooled/<method>.jsonl) of the train and dev commands only
  (590; the test split's 66 are left out).
Per method: exact match without and with the re-attachment, and the commands it wins and loses. Never reads
a test answer.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import exact_match
from robocmd.grounding.map_fit import MapFit
from robocmd.grounding.reattach import reattach

ROOT = Path(__file__).resolve().parents[2]  # scripts/analysis/X.py -> the repository root
METHODS = ("finetuned", "hybrid", "constrained", "guided")


def replay(predictions: list[dict], records: dict[str, dict], show: bool) -> tuple[int, int, int, int]:
    """(commands, exact without, won, lost) over the predictions whose record has a map."""
    n = exact = won = lost = 0
    for p in predictions:
        record = records.get(p["id"])
        if record is None:
            continue
        n += 1
        command = p.get("command") or {"frames": []}
        new = reattach(command, MapFit(record["map"])) if record.get("map") and command["frames"] else command
        before, after = exact_match(command, record["command"]), exact_match(new, record["command"])
        exact += before
        won += after and not before
        lost += before and not after
        if show and new is not command:
            print(f"    {p['id']} {'won' if after > before else 'lost' if before > after else 'same'}: "
                  f"{record['sentence']}")
    return n, exact, won, lost


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("methods", nargs="*", default=list(METHODS))
    ap.add_argument("--show", action="store_true", help="print each command the re-attachment changes")
    args = ap.parse_args()
    dev = {r["id"]: r for r in read_jsonl(ROOT / "data/split/dev.jsonl")}
    test_ids = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    outside_test = {r["id"]: r for r in read_jsonl(ROOT / "data/huric.jsonl") if r["id"] not in test_ids}
    print(f"{'method':12} {'set':4} {'commands':>8} {'EM words only':>13} {'EM re-attached':>14} {'won':>4} {'lost':>4}")
    for method in args.methods:
        for name, path, records in (("dev", ROOT / f"data/predictions/{method}/dev.jsonl", dev),
                                    ("CV", ROOT / f"data/cv_pooled/{method}.jsonl", outside_test)):
            if not path.is_file():
                print(f"{method:12} {name:4} (no {path.relative_to(ROOT)})")
                continue
            n, exact, won, lost = replay(read_jsonl(path), records, args.show)
            print(f"{method:12} {name:4} {n:8d} {exact / n:13.3f} {(exact + won - lost) / n:14.3f} {won:4d} {lost:4d}")


if __name__ == "__main__":
    main()
