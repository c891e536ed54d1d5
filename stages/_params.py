"""Read one section of params.yaml into a typed dataclass; unknown keys fail loudly."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TypeVar

import yaml

T = TypeVar("T")
ROOT = Path(__file__).resolve().parent.parent


def load_params(section: str, cls: type[T], path: Path = ROOT / "params.yaml") -> T:
    raw = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    values = dict(raw.get(section) or {})
    fields = {f.name for f in dataclasses.fields(cls)}
    if "seed" in fields and "seed" not in values:
        values["seed"] = raw.get("base", {}).get("seed")
    unknown = set(values) - fields
    if unknown:
        raise SystemExit(f"{path}: unknown key(s) {sorted(unknown)} in section {section!r}; known: {sorted(fields)}")
    return cls(**values)
