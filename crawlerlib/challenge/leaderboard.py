"""The leaderboard: an append-only JSON Lines file that loses no row, and its ranked views.

Each grading appends one line (one JSON object). An append is one ``write`` of the whole line on a
descriptor opened with ``O_APPEND``, under an exclusive ``flock``: the kernel places each append at
the end of the file, the lock keeps two graders' lines from interleaving even where a large write
could be split, and ``fsync`` puts it on disk before the grader reports success. Nothing is ever
rewritten, so a crash can at worst leave a torn last line: the next append starts on a new line,
and :func:`read` skips the torn one and counts it.

The board ranks each split apart (a public score and a held-out score are not comparable): complete
rows by their score (:mod:`crawlerlib.challenge.scoring`), then the rows with a failed run, unranked.
The same agent file graded twice on the same split and version appears once, its latest grading.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
import os
from functools import cache
from pathlib import Path

from ..paths import build_dir

#: where the board lives unless a path is given (or ``CRAWLER_CHALLENGE_BOARD`` is set)
BOARD_VARIABLE = "CRAWLER_CHALLENGE_BOARD"
#: the fields every row has (``append`` refuses a row without them)
REQUIRED = ("name", "kind", "sha256", "course_version", "split", "status", "score", "variants", "runs",
            "wall_seconds", "timestamp")


def package_version() -> str:
    """crawlerlib's installed version (from the package's metadata, not from the package's root module)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("crawlerlib")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "0+unknown"


@cache
def course_version() -> str:
    """The package's version and a hash of its source: a row's scores belong to the code that computed them."""
    digest = hashlib.sha256()
    package = Path(__file__).resolve().parents[1]
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes())
    return f"{package_version()}+{digest.hexdigest()[:12]}"


def default_path() -> Path:
    env = os.environ.get(BOARD_VARIABLE)
    return Path(env) if env else build_dir("challenge") / "leaderboard.jsonl"


def _path(path) -> Path:
    if path is None:
        return default_path()
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path={path!r} is invalid: expected a file path")
    return Path(path)


def append(row: dict, path=None) -> Path:
    """Append ``row`` to the board at ``path`` (created if missing) atomically; returns the path."""
    if not isinstance(row, dict) or any(key not in row for key in REQUIRED):
        missing = [key for key in REQUIRED if not isinstance(row, dict) or key not in row]
        raise ValueError(f"row is invalid: it lacks {missing}")
    line = (json.dumps(row, ensure_ascii=False, sort_keys=True, allow_nan=False) + "\n").encode("utf-8")
    path = _path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o644)  # read: the last byte, below
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        end = os.fstat(fd).st_size
        if end and os.pread(fd, 1, end - 1) != b"\n":  # a torn last line (a crash mid-append) stays a line of its own
            line = b"\n" + line
        view = memoryview(line)
        while view:  # one write in practice; a short write (a signal, a full disk) continues under the lock
            view = view[os.write(fd, view):]
        os.fsync(fd)
    finally:
        os.close(fd)  # closing releases the lock
    return path


def read(path=None) -> tuple[list[dict], int]:
    """Every row of the board, in the order appended, and the number of unreadable lines skipped."""
    path = _path(path)
    if not path.exists():
        return [], 0
    rows, bad = [], 0
    with open(path, "rb") as f:
        fcntl.flock(f.fileno(), fcntl.LOCK_SH)  # a reader never sees half of an append
        data = f.read()
    for line in data.splitlines():
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError:
            bad += 1
            continue
        if isinstance(row, dict) and all(key in row for key in REQUIRED):
            rows.append(row)
        else:
            bad += 1
    return rows, bad


def _sort_key(row: dict) -> tuple:
    score = math.inf if row["score"] is None else row["score"]
    return (score, -row.get("tiebreak", 0.0), row["name"])


def ranked(rows, split: str | None = None) -> dict:
    """``{split: [(rank or None, row), …]}``, each split's rows ranked (failed rows last, unranked)."""
    latest = {}
    for row in rows:
        if split is None or row["split"] == split:
            latest[(row["split"], row["sha256"], row["name"], row["course_version"])] = row
    out = {}
    for name in sorted({key[0] for key in latest}, key=lambda s: (not s.startswith("public"), s)):
        group = [row for key, row in latest.items() if key[0] == name]
        complete = sorted((r for r in group if r["status"] == "ok"), key=_sort_key)
        failed = sorted((r for r in group if r["status"] != "ok"), key=lambda r: r["name"])
        out[name] = [(k + 1, r) for k, r in enumerate(complete)] + [(None, r) for r in failed]
    return out


def _cells(rank, row) -> list[str]:
    from .scoring import never_text

    worst = max(row["variants"], key=lambda v: math.inf if v["score"] is None else v["score"])
    budget = worst["budget"]
    t85 = worst["t85"]
    greedy = worst.get("greedy_pct")
    return ["—" if rank is None else str(rank), row["name"], never_text(row["score"], budget),
            f"{never_text(t85['median'], budget)} [{never_text(t85['low'], budget)}, {never_text(t85['high'], budget)}]",
            f"{worst['max_v_pct']['median']:.0f} %", "—" if greedy is None else f"{greedy['median']:.0f} %",
            f"{row['wall_seconds']:.1f} s", "ok" if row["status"] == "ok" else f"failed: {row.get('failure', '')}"[:70]]


HEADER = ["rank", "agent", "score (t85, 90 % upper)", "median t85 [90 % interval]", "max_v % of v*", "greedy_v % of v*",
          "wall", "status"]


def table(rows, split: str | None = None) -> str:
    """The ranked board as plain text, one block per split (the ``crawler challenge board`` view)."""
    blocks = []
    for name, entries in ranked(rows, split).items():
        lines = [[str(c) for c in HEADER]] + [_cells(rank, row) for rank, row in entries]
        widths = [max(len(line[i]) for line in lines) for i in range(len(HEADER))]
        text = "\n".join("  ".join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip() for line in lines)
        variants = ", ".join(v["variant"] for v in entries[0][1]["variants"])
        blocks.append(f"split {name} ({variants}; the score and the columns are those of each agent's weakest variant)\n"
                      + text)
    return "\n\n".join(blocks) if blocks else "(the board is empty)"


def markdown(rows, split: str | None = None) -> str:
    """The ranked board as Markdown tables (the site's page)."""
    blocks = []
    for name, entries in ranked(rows, split).items():
        lines = ["| " + " | ".join(HEADER) + " |", "|" + " --- |" * len(HEADER)]
        lines += ["| " + " | ".join(cell.replace("|", "/") for cell in _cells(rank, row)) + " |" for rank, row in entries]
        blocks.append(f"### Split `{name}`\n\n" + "\n".join(lines))
    return "\n\n".join(blocks) if blocks else "*The board is empty.*"
