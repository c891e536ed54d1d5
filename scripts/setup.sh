#!/usr/bin/env bash
# From a fresh clone to results: install (scripts/install.sh), then run the whole pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
venv="${VENV:-.venv}"   # no activation: install.sh makes the environment's programs put its bin/ first on PATH
[ -d .git ] || git init -q
# A team that shares its cache through a DVC remote (docs/reproducibility.md): pull what is computed, rerun the rest.
if [ -n "$("$venv/bin/dvc" remote list 2>/dev/null)" ]; then
  "$venv/bin/dvc" pull || echo "setup: dvc pull failed; dvc repro recomputes what is missing" >&2
else  # a cache shared on disk (dvc cache dir): take what it holds; a new clone's empty cache holds nothing
  "$venv/bin/dvc" checkout >/dev/null 2>&1 || true
fi
"$venv/bin/dvc" repro
"$venv/bin/dvc" metrics show
