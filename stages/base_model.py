"""DVC stage `base_model`: params ``base.model`` -> models/base, a plain model directory (safetensors + tokenizer)."""

from __future__ import annotations

import sys

from _params import BASE_MODEL, section

from robocmd.llm.models import ModelSourceError, materialize_base_model

OUT = BASE_MODEL


def main() -> None:
    name = section("base").get("model")
    if not name:
        sys.exit("base_model: params.yaml has no base.model; set it to smollm2-135m-instruct, a hub id or a local dir")
    try:
        path = materialize_base_model(str(name), OUT)
    except ModelSourceError as err:
        sys.exit(f"base_model: {err}")
    print(f"base_model: {name} -> {path}")


if __name__ == "__main__":
    main()
