# Sourced by build.sh, test.sh and bench.sh: create the project's environment if it is missing
# (or if pyproject.toml changed), install the package with its dev tools and register its
# Jupyter kernel. Needs only Python >= 3.11 with venv and pip.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
VENV=${CRAWLERLIB_VENV:-$ROOT/.venv}
PY=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ]; then
  echo ">> creating the environment in $VENV"
  "$PY" -m venv "$VENV"
fi
stamp="$VENV/.crawlerlib-installed"
want=$(cat pyproject.toml scripts/_env.sh | sha256sum | cut -d' ' -f1)  # the set-up below is part of it
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo ">> installing crawlerlib and its tools (first run takes a few minutes)"
  mkdir -p "$ROOT/build"
  log="$ROOT/build/install.log"
  if ! { "$VENV/bin/python" -m pip install --upgrade pip && "$VENV/bin/python" -m pip install -e ".[dev]"; } >"$log" 2>&1; then
    grep -v "is ignored: it is neither" "$log" | tail -40
    echo "!! installation failed; the full log is $log" >&2
    exit 1
  fi
  # the course's kernel, defined once in scripts/common.py (KERNEL, KERNEL_ENV)
  "$VENV/bin/python" scripts/common.py install-kernel
  echo "$want" > "$stamp"
fi
# The environment's JupyterLab opens the course's .py notebooks as notebooks on double-click
# (jupytext's viewer as the default for Python files), instead of as plain scripts; and it does not
# ask, over the first slide of a class, whether to fetch Jupyter's news (the course runs offline).
lab_settings="$VENV/share/jupyter/lab/settings"
mkdir -p "$lab_settings"
cat > "$lab_settings/overrides.json" <<'JSON'
{
  "@jupyterlab/docmanager-extension:plugin": {
    "defaultViewers": {"python": "Jupytext Notebook"}
  },
  "@jupyterlab/apputils-extension:notification": {
    "fetchNews": "false",
    "checkForUpdates": false
  }
}
JSON
export PATH="$VENV/bin:$PATH"
# Every notebook's kernel imports crawlerlib afresh: its bytecode cache saves compiling ~8,000 lines each
# time (60 ms a kernel). Python writes that cache itself unless PYTHONDONTWRITEBYTECODE is set, as some
# environments do; compileall writes it regardless, and only for files whose source changed.
python -m compileall -q crawlerlib >/dev/null
export MPLBACKEND=Agg
# NumPy's transparent huge pages off, as in the course's kernel (the measured reason is beside KERNEL_ENV in
# scripts/common.py): the scripts and the unit tests run NumPy outside that kernel.
export NUMPY_MADVISE_HUGEPAGE="${NUMPY_MADVISE_HUGEPAGE:-0}"
export PYTHONHASHSEED=0
export CRAWLERLIB_ROOT="$ROOT"
export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$ROOT/build/numba-cache}"
mkdir -p "$ROOT/build" "$NUMBA_CACHE_DIR"
