"""The realizer's round trip: each gold command of HuRIC said in plain words (robocmd.language.realize), parsed back by
grammar_nlu, and the share whose frames (names, in order) equal the gold's. Per split; designs are chosen on train and
dev, test is reported apart.

    .venv/bin/python scripts/check_realizer.py                # data/split/{train,dev,test}.jsonl, data/lexicon.json
    .venv/bin/python scripts/check_realizer.py --failures 40  # and the first 40 failures of each split
The lexicon is data/lexicon.json when it exists, else counted here on the training split as stage `lexicon` counts
it (robocmd.nlu.lexicon.training_lexicon with params.yaml's lexicon.prior_verbs); no dvc. grammar_nlu runs with its
default NLUParams, without the map: the realized sentence alone must carry the frames. The realizer is given no
sentence (its own verbs only), as a question offering two readings of one sentence would say them.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robocmd.config import read_yaml
from robocmd.corpus.jsonl import read_jsonl
from robocmd.language.realize import VERBS, realize
from robocmd.nlu.grammar_nlu import GrammarNLU
from robocmd.nlu.lexicon import load_lexicon, training_lexicon

SPLITS = ("train", "dev", "test")


def lexicon_for(path: Path, split_dir: Path) -> tuple[dict, str]:
    if path.exists():
        return load_lexicon(path), str(path)
    prior = read_yaml(ROOT / "params.yaml")["lexicon"].get("prior_verbs")
    records = read_jsonl(split_dir / "train.jsonl", required=("id", "tokens", "frames"))
    return training_lexicon(records, prior and ROOT / prior), f"counted on {split_dir / 'train.jsonl'}"


def frame_names(command: dict) -> list[str]:
    return [f["frame"] for f in command.get("frames", [])]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--split-dir", default=str(ROOT / "data/split"))
    ap.add_argument("--lexicon", default=str(ROOT / "data/lexicon.json"))
    ap.add_argument("--failures", type=int, default=15, help="failures listed per split")
    args = ap.parse_args()
    split_dir = Path(args.split_dir)
    lexicon, source = lexicon_for(Path(args.lexicon), split_dir)
    nlu = GrammarNLU.from_lexicon(lexicon)
    print(f"lexicon: {source}")

    # The verb table beside training's most frequent verb of each frame (robocmd/language/realize.py says why).
    counts: dict[str, Counter] = {}
    for verb, frames in lexicon["verbs"].items():
        for frame, n in frames.items():
            counts.setdefault(frame, Counter())[verb] += n
    for frame, verb in sorted(VERBS.items()):
        top = counts.get(frame, Counter()).most_common(1)
        mark = "" if top and top[0][0] == verb else "   (differs)"
        print(f"  {frame:26s} {verb:10s} training's most frequent: {top[0] if top else '-'}{mark}")

    for split in SPLITS:
        records = read_jsonl(split_dir / f"{split}.jsonl", required=("id", "sentence", "command"))
        failures = []
        for record in records:
            said = realize(record["command"])
            back = nlu.predict(said)["command"]
            if frame_names(back) != frame_names(record["command"]):
                failures.append((record, said, back))
        right = len(records) - len(failures)
        print(f"\n{split}: {right} of {len(records)} round trips give the gold's frames: {right / len(records):.3f}")
        for record, said, back in failures[:args.failures]:
            print(f"  {record['id']}: {record['sentence']!r}\n    said {said!r}\n"
                  f"    gold {frame_names(record['command'])}  back {frame_names(back)}  {json.dumps(back['frames'])}")


if __name__ == "__main__":
    main()
