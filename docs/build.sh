#!/usr/bin/env bash
# The documentation site: docs/ -> site/ with Sphinx, every warning an error; the tutorials
# (docs/tutorials/) run during the build. Needs the [docs] extra:
#   .venv/bin/pip install -e ".[docs]" && bash docs/build.sh
# PYTHON chooses the interpreter (default: .venv/bin/python, else python3).
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-.venv/bin/python}
[[ -x $python ]] || python=python3
export MPLBACKEND=Agg OPENBLAS_NUM_THREADS=1
exec "$python" -m sphinx -W --keep-going -q -b html -d build/doctrees docs site "$@"
