"""Should CommandParser strip wrappers (robocmd.text.wrappers)? grammar_nlu's dev EM with and without, on wrapped input.

    python scripts/measure_wrappers.py

Dev commands (data/split/dev.jsonl) three ways: as they are, with "please " before, and wrapped as
the em_wrapped variant wraps the test split (robocmd.corpus.wrapping, seed split.seed). Each is parsed by
grammar_nlu (params.yaml infer.grammar_nlu) three ways: no stripping; stripping at inference with the
lexicon counted on the training split as it is; stripping at inference with the lexicon counted on
the stripped training split (what the pipeline does when the parser strips). Exact match against the gold.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import yaml

from robocmd.corpus.jsonl import read_jsonl
from robocmd.corpus.wrapping import wrapped
from robocmd.evaluation.metrics import exact_match
from robocmd.nlu.lexicon import build_lexicon, save_lexicon
from robocmd.parser import CommandParser
from robocmd.text.normalize import normalize
from robocmd.text.wrappers import commas, strip_record, strip_wrappers


def main() -> None:
    params = yaml.safe_load(Path("params.yaml").read_text(encoding="utf-8"))
    options = params["infer"]["grammar_nlu"]
    train = read_jsonl("data/split/train.jsonl", required=("id", "tokens", "frames"))
    dev = read_jsonl("data/split/dev.jsonl", required=("id", "sentence", "command"))
    inputs = {
        "as is": [r["sentence"] for r in dev],
        "please + command": ["please " + r["sentence"] for r in dev],
        "wrapped (em_wrapped)": [wrapped(r, params["split"]["seed"]) for r in dev],
    }
    with tempfile.TemporaryDirectory() as folder:
        plain_lexicon, stripped_lexicon = Path(folder) / "plain.json", Path(folder) / "stripped.json"
        save_lexicon(build_lexicon(train), plain_lexicon)
        save_lexicon(build_lexicon([strip_record(r) for r in train]), stripped_lexicon)

        def parser(lexicon: Path) -> CommandParser:  # the parser's own stripping off: this script does it
            return CommandParser("grammar_nlu", lexicon=str(lexicon), wrappers=False, **options)

        parsers = {
            "no stripping": (parser(plain_lexicon), False),
            "strip, lexicon as is": (parser(plain_lexicon), True),
            "strip, stripped lexicon": (parser(stripped_lexicon), True),
        }
        print(f"grammar_nlu, dev EM over {len(dev)} commands")
        print(f"{'':24s}" + "".join(f"{name:>26s}" for name in parsers))
        for input_name, texts in inputs.items():
            row = []
            for parser, strip in parsers.values():
                seen = [" ".join(strip_wrappers(normalize(t).words, commas(t, normalize(t)))) if strip else t for t in texts]
                commands = parser.parse_many(seen)
                row.append(sum(exact_match(c, r["command"]) for c, r in zip(commands, dev)) / len(dev))
            print(f"{input_name:24s}" + "".join(f"{v:26.3f}" for v in row))


if __name__ == "__main__":
    main()
