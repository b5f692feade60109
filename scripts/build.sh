#!/usr/bin/env bash
# Build the course: set up the environment, execute every notebook (writing figures/ and the
# claims registry), regenerate the README's course map and results, and build the static site.
source "$(dirname "$0")/_env.sh"
echo ">> numba kernels compiled once into the cache, two processes side by side (scripts/compile_kernels.py)"
python scripts/compile_kernels.py
echo ">> evidence too long for a live cell (build/evidence/, read back by the notebooks)"
python scripts/evidence.py run
echo ">> executing the notebooks (under nbval, so a failing cell fails the build)"
python scripts/notebooks.py run "$@" 2>&1 | { grep -v "Kernel is running over TCP" || true; }
echo ">> the student edition (build/student/)"
python scripts/student.py build
echo ">> README: course map and results"
python scripts/website.py readme
echo ">> static site"
python scripts/website.py build
echo ">> figures in figures/, executed notebooks in build/executed/, site in build/site/_build/html/index.html"
