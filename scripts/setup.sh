#!/usr/bin/env bash
# From a fresh clone to results: install (scripts/install.sh), then run the whole pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
venv="${VENV:-.venv}"   # no activation: install.sh makes the environment's programs put its bin/ first on PATH
[ -d .git ] || git init -q
"$venv/bin/dvc" repro
"$venv/bin/dvc" metrics show
