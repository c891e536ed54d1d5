"""What every stage starts with: the checkout on sys.path, and params.yaml read one way (robocmd.config).

`from _params import ROOT, load_params` is each stage's first project import. It puts this
checkout first on ``sys.path``, so a stage runs the ``robocmd`` that DVC hashed (also under
``dvc exp run --temp`` or in a copied tree), never another installed copy.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")
ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from robocmd import config  # after the checkout is first on sys.path

PARAMS = ROOT / config.PARAMS_FILE
BASE_MODEL = ROOT / config.BASE_MODEL_DIR  # stage base_model's output, the training's base


def read_params(path: Path = PARAMS) -> dict:
    return config.load(path)


def section(name: str, path: Path = PARAMS) -> dict:
    """One section of params.yaml as a dict (dotted names reach nested ones: ``infer.hybrid``)."""
    return config.section(read_params(path), name)


def load_params(name: str, cls: type[T], path: Path = PARAMS) -> T:
    """A section of params.yaml as the dataclass ``cls``; an unknown key fails loudly, naming the known ones."""
    values = section(name, path)
    fields = {f.name for f in dataclasses.fields(cls)}
    unknown = set(values) - fields
    if unknown:
        raise SystemExit(f"{path}: unknown key(s) {sorted(unknown)} in section {name!r}; known: {sorted(fields)}")
    return cls(**values)
