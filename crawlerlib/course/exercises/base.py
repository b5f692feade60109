"""What every exercise's checker shares: the exercise itself, the result of a check, and the
safe call of a student's answer."""

from __future__ import annotations

import traceback
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Result:
    """The outcome of a check: ``passed`` and the message shown (its first line starts with ✓ or ✗)."""

    exercise: str
    passed: bool
    message: str

    def __str__(self) -> str:
        return self.message


@dataclass(frozen=True)
class Exercise:
    """An exercise: its id (``"act.number"``), title, the checker and a hint."""

    id: str
    title: str
    checker: object  # callable(answer) -> (passed, diagnosis)
    hint: str

    @property
    def act(self) -> str:
        """The act's number as text, the part of the id before its dot: ``"3"``, ``"A1"``."""
        return self.id.split(".")[0]


def exercise(id: str, title: str, *, hint: str):
    """Declare the decorated checker as exercise ``id``, with its title and hint beside it."""
    def declare(checker) -> Exercise:
        return Exercise(id, title, checker, hint)
    return declare


class Wrong(Exception):
    """Raised inside a checker to report a diagnosis."""


NOT_YET = "not yet: your function returned None (it still holds the `...` stub?)"


def call(answer, *args, allow_none: bool = False):
    """``answer(*args)``; a missing answer, a non-function, a raised error or (unless ``allow_none``) a
    None return becomes :class:`Wrong` with its diagnosis."""
    if answer is None:
        raise Wrong("not yet: the answer is None (replace the `...` or `None` with your code)")
    if not callable(answer):
        raise Wrong(f"expected a function, got {type(answer).__name__}")
    try:
        out = answer(*args)
    except Exception as error:  # the student's code failed: report it, do not raise
        last = traceback.format_exception_only(type(error), error)[-1].strip()
        raise Wrong(f"your function raised {last}") from None
    if out is None and not allow_none:
        raise Wrong(NOT_YET)
    return out


def close(a, b, tol=1e-9) -> bool:
    try:
        return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=0, atol=tol))
    except (TypeError, ValueError):
        return False
