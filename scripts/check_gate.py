"""What grammar_nlu's gate turns away, on data that never tunes on test: dev, train out of sample, the non-commands' train and dev parts.

    python scripts/check_gate.py                 # after `dvc repro` (reads data/split/, never a test file)

Prints, for each abstention reason of the gate (robocmd/nlu/trust.py), the HuRIC commands it turns away
(dev with the training lexicon; each training command with a lexicon of the other 4 folds, so that its
words are as new as a test command's) and the non-commands it catches. A reason that turns away real
commands costs false abstentions; one that catches non-commands saves false actions.
"""

from __future__ import annotations

import random
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from robocmd.corpus.jsonl import read_jsonl
from robocmd.nlu.grammar_nlu import GrammarNLU
from robocmd.nlu.lexicon import build_lexicon
from robocmd.text.normalize import normalize


def abstentions(nlu: GrammarNLU, records: list[dict]) -> dict[str, list[str]]:
    found = defaultdict(list)
    for r in records:
        attempt = nlu.predict(normalize(r["sentence"]).text)["attempts"][0]
        if attempt["kind"] == "abstain":
            reason = attempt["error"]  # the verb named in a reason is dropped, so that reasons group
            found["not a command: no known word after the action verb" if "no word after" in reason else reason].append(
                r["sentence"])
    return found


def main() -> None:
    split = ROOT / "data/split"
    train, dev = read_jsonl(split / "train.jsonl"), read_jsonl(split / "dev.jsonl")
    noncommands = read_jsonl(split / "noncommands_train.jsonl") + read_jsonl(split / "noncommands_dev.jsonl")
    full = GrammarNLU(build_lexicon(train))
    commands = defaultdict(list, abstentions(full, dev))
    order = list(range(len(train)))
    random.Random(1).shuffle(order)
    for k in range(5):
        held = set(order[k::5])
        fold = GrammarNLU(build_lexicon([r for i, r in enumerate(train) if i not in held]))
        for reason, sentences in abstentions(fold, [train[i] for i in sorted(held)]).items():
            commands[reason] += sentences
    caught = abstentions(full, noncommands)
    print(f"{len(dev) + len(train)} commands (dev, and train out of sample), {len(noncommands)} non-commands")
    for reason in sorted(set(commands) | set(caught)):
        print(f"- {reason}: turns away {len(commands[reason])} commands {commands[reason][:5]}, "
              f"catches {len(caught[reason])} non-commands {caught[reason][:5]}")


if __name__ == "__main__":
    main()
