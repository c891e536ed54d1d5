#!/usr/bin/env bash
# From a fresh clone to results: install (scripts/install.sh), then run the whole pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
. "${VENV:-.venv}/bin/activate"
[ -d .git ] || git init -q
dvc repro
dvc metrics show
