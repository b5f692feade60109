#!/usr/bin/env bash
# Build the course: set up the environment, execute every notebook (writing figures/ and
# build/claims/), and keep the executed notebooks in build/executed/.
source "$(dirname "$0")/_env.sh"
echo ">> executing the notebooks"
python scripts/notebooks.py execute "$@"
echo ">> figures in figures/, executed notebooks in build/executed/"
