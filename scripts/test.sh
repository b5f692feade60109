#!/usr/bin/env bash
# Run every test: unit and property tests, every notebook under nbval, and the real-browser
# tests (JupyterLab + headless Chromium, started and stopped by the tests themselves).
source "$(dirname "$0")/_env.sh"

if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo ">> installing Debian's chromium for the browser tests"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >/dev/null 2>&1 \
      || echo "   (could not install chromium: the browser tests will be skipped)"
  else
    echo ">> no chromium found and not root: the browser tests will be skipped"
  fi
fi

echo ">> unit and property tests"
python -m pytest tests -q -p no:cacheprovider
echo ">> notebooks (nbval)"
python scripts/notebooks.py convert >/dev/null
python -m pytest --nbval-lax --nbval-kernel-name crawlerlib --nbval-cell-timeout 600 \
  -p no:cacheprovider -q build/notebooks
echo ">> browser tests (screenshots in build/artifacts/)"
python -m pytest tests/browser -q -p no:cacheprovider
