"""The course's exercises: a checker per exercise that knows the right answer and, when an answer is
wrong, names the likely mistake.

In a notebook::

    from crawlerlib.course import exercises
    exercises.check("3.1", q_update)     # prints ✓ … or ✗ … with a diagnosis, once; never raises
    exercises.hint("3.1")                 # a hint, only when asked for
    exercises.ready("3.1", q_update)      # True if q_update passes (checking it if it was not checked)

Each checker computes the ground truth independently of the student's code (the library, dynamic
programming, or a closed form) on its own test cases, tries the answer on them, and compares the
whole of what it returns (its type, its shape, every value) and what it did to its inputs. The first
line printed starts with ``✓`` when every case is right and with ``✗`` otherwise. An unfinished
answer (a function still returning ``None``, the student edition's stub) reports "not yet".

A check never raises for anything the answer does: an exception of any kind (``SystemExit`` and
``KeyboardInterrupt`` included), a value of any type, NaN, a huge array, or an endless loop, which
the time limit (:data:`TIME_LIMIT`) stops. The user's own Ctrl-C stops a check too: it is reported,
and then stops the notebook as an interrupt does. Output the answer prints is shown after the
verdict, capped like the message.

:func:`last` returns the latest result of an exercise, which the instructor edition asserts; a
failed or interrupted check replaces an earlier ✓ (``last(id).passed`` is then False).

Each act's exercises are in a module of their own (``act03``, …, ``a1``), each checker beside its
title, hint and signature; :data:`EXERCISES` gathers them by id, in the order of the acts.
"""

from __future__ import annotations

import contextlib
import warnings

from . import a1, a2, a3, act01, act02, act03, act04, act05, act06, act07, act08, act09, act10, act11, act12, act13, act14, act15, act16
from .base import Exercise, Result, Wrong, checking, show
from .guard import CappedText, Interrupted, TimeUp, limits

_BY_ACT = (act01, act02, act03, act04, act05, act06, act07, act08, act09, act10, act11, act12, act13, act14, act15, act16, a1, a2, a3)

#: every exercise by id, in the order of the acts
EXERCISES = {e.id: e for module in _BY_ACT for e in module.EXERCISES}

#: seconds a check may run. Measured on the course's 2-core machine: the instructor solutions take
#: well under a second each, and 11.1's plain-Python value iteration (the slowest answer a student is
#: likely to write) 0.40 s; but a check's first call may compile the library kernels it compares with
#: (numba, a few seconds on a cold cache), and at a load of 10-20 on two cores 11.1, 16.1 and A2.1 ran
#: past 10 s. Thirty seconds leaves room for both and still tells a student whose function never
#: returns what happened (and Ctrl-C stops a check at once).
TIME_LIMIT = 30.0
#: characters of a message, and of the output an answer printed, shown at most
MESSAGE_LIMIT = 600

_last: dict = {}


def of_act(number) -> list[Exercise]:
    """The exercises of act ``number`` (3, or "A1"), in order."""
    return [e for e in EXERCISES.values() if e.act == str(number)]


def _get(exercise: str) -> Exercise:
    if exercise not in EXERCISES:
        raise ValueError(f"exercise={exercise!r} is invalid: expected one of {sorted(EXERCISES)}")
    return EXERCISES[exercise]


def _cap(text: str, limit: int = MESSAGE_LIMIT) -> str:
    return text if len(text) <= limit else text[:limit - 1] + "…"


def _judge(spec: Exercise, answer, time_limit: float) -> tuple[bool, str, list[str]]:
    """(passed, diagnosis, notes) of one check, the notes being what the answer printed and, for a failed
    check, the first warning it raised; raises only the user's Ctrl-C."""
    printed = CappedText(MESSAGE_LIMIT)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            with limits(time_limit), checking(spec), contextlib.redirect_stdout(printed), \
                    contextlib.redirect_stderr(printed):
                passed, diagnosis = spec.checker(answer)
        except Wrong as wrong:
            passed, diagnosis = False, str(wrong)
        except TimeUp:
            passed, diagnosis = False, (f"stopped after {time_limit:g} s: your function did not return (an endless "
                                        "loop? a while loop whose condition never changes?)")
        except Interrupted:
            raise
        except BaseException as error:  # what the answer returned broke the check's own comparison
            passed, diagnosis = False, (f"the check could not read what your function returned "
                                        f"({type(error).__name__}: {show(str(error), 120)})")
    notes = []
    if printed.getvalue().strip():
        more = f" … ({printed.dropped:,} more characters)" if printed.dropped else ""
        notes.append(f"Your function printed: {_cap(' '.join(printed.getvalue().split()), 300)}{more}")
    if not passed and caught:
        notes.append(f"It warned: {caught[0].category.__name__}: {_cap(' '.join(str(caught[0].message).split()), 150)}")
    return bool(passed), str(diagnosis), notes


def check(exercise: str, answer, *, time_limit: float = TIME_LIMIT) -> Result:
    """Check ``answer`` for ``exercise`` (an id of :data:`EXERCISES`); print the result once and return it.

    Never raises for what the answer does. The user's Ctrl-C is reported (the exercise's :func:`last`
    is then a ✗) and raised again, so that it stops the notebook as an interrupt does.
    """
    spec = _get(exercise)
    try:
        passed, diagnosis, notes = _judge(spec, answer, time_limit)
    except Interrupted:
        result = Result(exercise, False, f"✗ Exercise {exercise} ({spec.title}): interrupted (Ctrl-C); not checked",
                        answer)
        _last[exercise] = result
        print(result.message)
        raise
    result = Result(exercise, passed, _cap(f"{'✓' if passed else '✗'} Exercise {exercise} ({spec.title}): {diagnosis}"),
                    answer)
    _last[exercise] = result
    print("\n  ".join([result.message] + notes))
    result._printed[0] = True
    return result


def hint(exercise: str) -> None:
    """Print the hint of ``exercise``."""
    print(f"Hint for exercise {exercise}: {_get(exercise).hint}")


def last(exercise: str) -> Result | None:
    """The latest result of ``exercise`` in this session (None if it was never checked)."""
    return _last.get(exercise)


def ready(exercise: str, answer) -> bool:
    """Whether ``answer`` passes ``exercise``: the latest check's verdict if it checked this very function,
    otherwise a new check (printed). A cell that runs the student's function calls this, so that it does
    not depend on the check cell having run, nor trust a ✓ earned by an earlier version of the function."""
    result = _last.get(exercise)
    if result is None or result.answer is not answer:
        result = check(exercise, answer)
    return result.passed


__all__ = ["EXERCISES", "TIME_LIMIT", "Exercise", "Result", "check", "hint", "last", "of_act", "ready"]
