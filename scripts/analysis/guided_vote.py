"""Replay selection rules for guided on the CV's out-of-fold answers, outside the test split (no model is run).

    .venv/bin/python scripts/analysis/guided_vote.py        # after .venv/bin/dvc repro cv/dvc.yaml

Rules, each counted as exact matches of the train and dev commands (docs/methods.md, "Designs chosen on the CV"):
- guided_map as it ran (its two sides' calibrated confidences, and the map where the two differ);
- a third voter: where two of grammar_nlu_map, constrained_map and the voter (hybrid_map, finetuned_map) give the
  same command, that command; elsewhere guided_map's;
- the oracle of guided's two sides (grammar_nlu_map, constrained: the decoder reads the words alone): a command
  counts where either side is right (no selector of the two does better).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from robocmd.corpus.jsonl import read_jsonl
from robocmd.evaluation.metrics import exact_match
from robocmd.language.command import canonical_text

ROOT = Path(__file__).resolve().parents[2]


def answers(name: str) -> dict[str, dict | None]:
    return {p["id"]: p.get("command") for p in read_jsonl(ROOT / f"data/cv_pooled/{name}.jsonl", required=("id",))}


def main() -> None:
    test = {r["id"] for r in read_jsonl(ROOT / "data/split/test.jsonl", required=("id",))}
    gold = {r["id"]: r["command"] for r in read_jsonl(ROOT / "data/huric.jsonl", required=("id", "command"))
            if r["id"] not in test}
    said = {n: answers(n) for n in ("guided_map", "grammar_nlu_map", "constrained", "constrained_map", "hybrid_map",
                                    "finetuned_map")}

    def right(command: dict | None, cid: str) -> bool:
        return command is not None and exact_match(command, gold[cid])

    print(f"{len(gold)} train and dev commands, out of fold")
    print(f"guided_map as it ran: {sum(right(said['guided_map'][i], i) for i in gold)}")
    for voter in ("hybrid_map", "finetuned_map"):
        total = 0
        for i in gold:
            votes = Counter(canonical_text(c) for c in (said["grammar_nlu_map"][i], said["constrained_map"][i],
                                                        said[voter][i]) if c is not None)
            text, count = votes.most_common(1)[0] if votes else (None, 0)
            chosen = next(c for c in (said["grammar_nlu_map"][i], said["constrained_map"][i], said[voter][i])
                          if c is not None and canonical_text(c) == text) if count >= 2 else said["guided_map"][i]
            total += right(chosen, i)
        print(f"a third voter, {voter}: {total}")
    oracle = sum(right(said["grammar_nlu_map"][i], i) or right(said["constrained"][i], i) for i in gold)
    print(f"oracle of guided's two sides, grammar_nlu_map and constrained: {oracle}")


if __name__ == "__main__":
    main()
