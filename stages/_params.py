"""What every stage starts with: the checkout on sys.path, and params.yaml read one way.

`from _params import ROOT, load_params` is each stage's first project import. It puts this
checkout first on ``sys.path``, so a stage runs the ``robocmd`` that DVC hashed (also under
``dvc exp run --temp`` or in a copied tree), never another installed copy.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import TypeVar

import yaml

T = TypeVar("T")
ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def read_params(path: Path = ROOT / "params.yaml") -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8")) or {}


def section(name: str, path: Path = ROOT / "params.yaml") -> dict:
    """One section of params.yaml as a dict (dotted names reach nested ones: ``infer.hybrid``)."""
    value = read_params(path)
    for part in name.split("."):
        value = (value or {}).get(part)
    return dict(value or {})


def load_params(name: str, cls: type[T], path: Path = ROOT / "params.yaml") -> T:
    """A section of params.yaml as the dataclass ``cls``; an unknown key fails loudly, naming the known ones."""
    values = section(name, path)
    fields = {f.name for f in dataclasses.fields(cls)}
    unknown = set(values) - fields
    if unknown:
        raise SystemExit(f"{path}: unknown key(s) {sorted(unknown)} in section {name!r}; known: {sorted(fields)}")
    return cls(**values)
