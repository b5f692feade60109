"""Evidence too long for a live cell: computed once by the build, read back by the notebooks.

A verdict needs its interval to clear the band's edge (:data:`crawlerlib.course.claims.MARGIN`), and
some need more seeds, a finer grid or a longer budget than a cell may spend in class (five seconds).
Such an experiment is declared once, by name, in this package's module for its act (``act05.py`` …),
as a function of nothing but the course's seeds (:func:`crawlerlib.seeds`, so a run on another seed
base recomputes it on its own seeds) that returns plain data (numbers, lists, dicts)::

    @declare("bo_searches", act=5, description="ten Bayesian searches of 40 evaluations")
    def _():
        ...
        return {"winners": [...]}

``python scripts/evidence.py`` computes every one before the notebooks run (the build and the test
command do); a notebook reads it with :func:`load`.

A stored result is used only by the code that computed it: its file carries a fingerprint of the
experiment's name, the seed base and every source file of the package (:func:`crawlerlib._numba.source_stamp`),
and a file whose fingerprint differs is computed again, in the cell, with a progress bar. So a stale
file is never read, and a notebook opened without a build still runs, only more slowly.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import dataclass

from ... import _numba, paths
from ..._validate import choice

#: every declared experiment, by name
REGISTRY: dict = {}


@dataclass(frozen=True)
class Evidence:
    name: str
    act: int | str
    description: str
    compute: Callable[[], dict]


def declare(name: str, act, description: str):
    """Declare ``compute() -> dict`` (a function of the course's seeds only) as the evidence ``name`` of ``act``."""
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"name={name!r} is invalid: expected an identifier (it names a file)")

    def register(compute):
        if name in REGISTRY:
            raise ValueError(f"name={name!r} is invalid: evidence of that name is declared already")
        REGISTRY[name] = Evidence(name, act, description, compute)
        return compute

    return register


def fingerprint(name: str) -> str:
    """What the stored result depends on: the experiment, the seed base and the package's code."""
    what = f"{name}|{paths.seed_base()}|{_numba.source_stamp()}"
    return hashlib.sha256(what.encode()).hexdigest()


def _path(name: str):
    return paths.results_dir("evidence") / f"{name}.json"


def _declarations() -> None:
    """Import every act's module of this package, which declares its experiments."""
    import importlib
    import pkgutil

    for module in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{module.name}")


def _registered(name: str) -> Evidence:
    _declarations()
    return REGISTRY[choice("name", name, tuple(sorted(REGISTRY)))]


def compute(name: str) -> dict:
    """Run the experiment ``name`` and store its result (returns it)."""
    entry = _registered(name)
    started = time.perf_counter()
    data = entry.compute()
    record = {"fingerprint": fingerprint(name), "seconds": round(time.perf_counter() - started, 2), "data": data}
    _path(name).write_text(json.dumps(record))
    return data


def load(name: str) -> dict:
    """The stored result of ``name`` if the same code on the same seeds computed it, else computed now."""
    entry = _registered(name)
    try:
        record = json.loads(_path(name).read_text())
    except (OSError, ValueError):
        record = {}
    if record.get("fingerprint") == fingerprint(name):
        return record["data"]
    print(f"computing '{entry.name}' ({entry.description}): the build stores it (python scripts/evidence.py)", flush=True)
    return compute(name)


def names() -> list:
    """Every declared experiment's name, in act order."""
    from ..acts import ACTS

    _declarations()
    order = {act.number: k for k, act in enumerate(ACTS)}
    return sorted(REGISTRY, key=lambda n: (order.get(REGISTRY[n].act, len(order)), n))
