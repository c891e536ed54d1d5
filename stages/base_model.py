"""DVC stage base_model: params ``base.model`` -> a plain model directory (safetensors + tokenizer).

    PYTHONPATH=. python stages/base_model.py --out models/base
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from robocmd.models import ModelSourceError, materialize_base_model  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--out", type=Path, required=True, help="the model directory to write (dvc.yaml outs)")
    args = parser.parse_args()
    with open(args.params, encoding="utf-8") as handle:
        name = yaml.safe_load(handle)["base"]["model"]
    try:
        path = materialize_base_model(str(name), args.out)
    except ModelSourceError as err:
        sys.exit(f"base_model: {err}")
    print(f"base_model: {name} -> {path}")


if __name__ == "__main__":
    main()
