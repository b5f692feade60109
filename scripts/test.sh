#!/usr/bin/env bash
# Run every test: unit and property tests, then every notebook under nbval.
source "$(dirname "$0")/_env.sh"
echo ">> unit and property tests"
python -m pytest tests -q -p no:cacheprovider
echo ">> notebooks (nbval)"
python scripts/notebooks.py convert >/dev/null
python -m pytest --nbval-lax --nbval-kernel-name crawlerlib --nbval-cell-timeout 600 \
  -p no:cacheprovider -q build/notebooks
