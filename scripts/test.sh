#!/usr/bin/env bash
# Run every test: the linter, unit and property tests, every notebook under nbval (executed once:
# the same run writes the executed notebooks the site is built from), the static site, and the
# real-browser tests on JupyterLab and on the site (headless Chromium; the tests start and stop
# their own servers).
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

started=$(date +%s)
last=$started
# each step's own time, printed before the next step's line (the test command's budget is 10 minutes in all)
took() { local now; now=$(date +%s); echo "   ($(( now - last )) s)"; last=$now; }
echo ">> lint (ruff) and the package's layers (import-linter's contract in pyproject.toml)"
ruff check --quiet .
lint-imports --no-cache >build/lint-imports.txt 2>&1 || { cat build/lint-imports.txt; exit 1; }
took
echo ">> numba kernels compiled once into the cache, two processes side by side (scripts/compile_kernels.py)"
python scripts/compile_kernels.py
took
echo ">> unit and property tests (one pytest worker per core; a test file stays on one worker, the longest first)"
python -m pytest tests -q -p no:cacheprovider -n auto --dist loadfile --no-loadscope-reorder
took
echo ">> evidence too long for a live cell (build/evidence/, read back by the notebooks)"
python scripts/evidence.py run
took
echo ">> notebooks (nbval, two at a time; executed once, kept in build/executed/ with cell timings)"
python scripts/notebooks.py run --jobs 2 2>&1 | { grep -v "Kernel is running over TCP" || true; }
took
echo ">> the student edition (solutions stripped) executes, and every check reports 'not yet'"
python scripts/student.py run 2>&1 | { grep -v "Kernel is running over TCP" || true; }
took
echo ">> generated files (README.md results, INSTRUCTORS.md) match this run"
python scripts/website.py check
took
echo ">> static site"
python scripts/website.py build
took
echo ">> browser tests (screenshots in build/artifacts/)"
python -m pytest tests/browser -q -p no:cacheprovider
took
echo ">> all tests passed in $(( $(date +%s) - started )) s"
