#!/usr/bin/env bash
# Benchmarks (not tests): see scripts/bench.py.
source "$(dirname "$0")/_env.sh"
python scripts/bench.py "$@"
