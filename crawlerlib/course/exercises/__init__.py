"""The course's exercises: a checker per exercise that knows the right answer and, when an answer is
wrong, names the likely mistake.

In a notebook::

    from crawlerlib.course import exercises
    exercises.check("3.1", q_update)     # prints ✓ … or ✗ … with a diagnosis; never raises
    exercises.hint("3.1")                 # a hint, only when asked for

Each checker computes the ground truth independently of the student's code (the library, dynamic
programming, or a closed form) on its own test cases, and tries the answer on them. The first line
printed starts with ``✓`` when every case is right and with ``✗`` otherwise. An unfinished answer
(a function still returning ``None``, the student edition's stub) reports "not yet"; an answer
that raises reports the exception. :func:`last` returns the latest result of an exercise, which the
instructor edition asserts.

Each act's exercises are in a module of their own (``act03``, …, ``a1``), each checker beside its
title and hint; :data:`EXERCISES` gathers them by id, in the order of the acts.
"""

from __future__ import annotations

from . import a1, a2, a3, act01, act02, act03, act04, act05, act06, act07, act08, act09, act10, act11, act12, act13, act14, act15, act16
from .base import Exercise, Result, Wrong

_BY_ACT = (act01, act02, act03, act04, act05, act06, act07, act08, act09, act10, act11, act12, act13, act14, act15, act16, a1, a2, a3)

#: every exercise by id, in the order of the acts
EXERCISES = {e.id: e for module in _BY_ACT for e in module.EXERCISES}

_last: dict = {}


def of_act(number) -> list[Exercise]:
    """The exercises of act ``number`` (3, or "A1"), in order."""
    return [e for e in EXERCISES.values() if e.act == str(number)]


def _get(exercise: str) -> Exercise:
    if exercise not in EXERCISES:
        raise ValueError(f"exercise={exercise!r} is invalid: expected one of {sorted(EXERCISES)}")
    return EXERCISES[exercise]


def check(exercise: str, answer) -> Result:
    """Check ``answer`` for ``exercise`` (an id of :data:`EXERCISES`); print and return the result."""
    spec = _get(exercise)
    try:
        passed, diagnosis = spec.checker(answer)
    except Wrong as wrong:
        passed, diagnosis = False, str(wrong)
    result = Result(exercise, passed, f"{'✓' if passed else '✗'} Exercise {exercise} ({spec.title}): {diagnosis}")
    _last[exercise] = result
    print(result.message)
    return result


def hint(exercise: str) -> str:
    """Print and return the hint of ``exercise``."""
    text = f"Hint for exercise {exercise}: {_get(exercise).hint}"
    print(text)
    return text


def last(exercise: str) -> Result | None:
    """The latest result of ``exercise`` in this session (None if it was never checked)."""
    return _last.get(exercise)


__all__ = ["EXERCISES", "Exercise", "Result", "check", "hint", "last", "of_act"]
