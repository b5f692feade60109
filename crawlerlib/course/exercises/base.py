"""What every exercise's checker shares: the exercise itself, the result of a check, the safe call of a
student's answer, and the readers that turn what it returned into a number, an index or an array, or
say why it is not one.

A checker is a function of the answer that returns ``(passed, diagnosis)`` or raises :class:`Wrong`
with the diagnosis. It calls the answer only through :func:`call`, which reports (as :class:`Wrong`)
a missing answer, a signature that does not fit, an exception of any kind, a call of the library's
own answer, a changed input and a None return; and it reads what came back only through the readers
(:func:`real`, :func:`whole`, :func:`array`, ...), which compare its type and shape before any value.
"""

from __future__ import annotations

import contextlib
import copy
import inspect
import math
import numbers
import re
import sys
import traceback
from dataclasses import dataclass, field

import numpy as np

from .guard import Interrupted, TimeUp


@dataclass(frozen=True)
class Exercise:
    """An exercise: its id (``"act.number"``), title, the checker and a hint.

    ``signature`` is how the check calls the answer, as the notebook's scaffold declares it.
    ``answer_in`` names the library functions that compute the answer (dotted, under ``crawlerlib``):
    the student's page must not name them before the exercise, and an answer that calls one fails.
    ``forms`` are other ways to write the answer in code, which the student's page must not show either
    (``tests/test_giveaways.py`` looks for them, beside the solution's own code).
    """

    id: str
    title: str
    checker: object  # callable(answer) -> (passed, diagnosis)
    hint: str
    signature: str
    answer_in: tuple = ()
    forms: tuple = ()

    @property
    def act(self) -> str:
        """The act's number as text, the part of the id before its dot: ``"3"``, ``"A1"``."""
        return self.id.split(".")[0]

    @property
    def parameters(self) -> list[str]:
        """The names of the answer's parameters, from :attr:`signature`."""
        inside = re.search(r"\((.*)\)", self.signature).group(1)
        return [p.strip() for p in inside.split(",") if p.strip()]


def exercise(id: str, title: str, *, hint: str, signature: str, answer_in=(), forms=()):
    """Declare the decorated checker as exercise ``id``, with its title, hint and signature beside it."""
    def declare(checker) -> Exercise:
        return Exercise(id, title, checker, hint, signature, tuple(answer_in), tuple(forms))
    return declare


@dataclass(frozen=True, eq=False)
class Result:
    """The outcome of a check: ``passed`` and the message shown (its first line starts with ✓ or ✗).

    ``answer`` is the function that was checked. :func:`~crawlerlib.course.exercises.check` prints the
    message; in Jupyter the result then shows nothing more when it is a cell's value (the message once,
    not the message and then this object), and its message when it is shown again later.
    """

    exercise: str
    passed: bool
    message: str
    answer: object = field(default=None, repr=False)
    _printed: list = field(default_factory=lambda: [False], repr=False)

    def __str__(self) -> str:
        return self.message

    def _ipython_display_(self) -> None:
        if self._printed[0]:
            self._printed[0] = False   # the check has just printed it
            return
        print(self.message)


class Wrong(Exception):
    """Raised inside a checker to report a diagnosis."""


NOT_YET = "not yet: your function returned None (it still holds the `...` stub?)"

#: the exercise being checked, for call(): its signature and the library functions the answer must not call
_checking: list = []


@contextlib.contextmanager
def checking(spec: Exercise):
    _checking.append(spec)
    try:
        yield
    finally:
        _checking.pop()


# ---------------------------------------------------------------- describing what came back

def show(value, limit: int = 70) -> str:
    """A short, safe text for ``value``: never long, never an error."""
    try:
        if isinstance(value, np.ndarray):
            if value.size > 12:
                return f"an array of shape {value.shape} ({value.dtype})"
            text = np.array2string(value, precision=4, separator=", ", threshold=12)
        elif isinstance(value, float):
            text = f"{value:.6g}"
        else:
            text = repr(value)
    except BaseException:  # a repr that fails or is interrupted
        text = f"<a {type(value).__name__} that cannot be shown>"
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit - 1] + "…"


def kind(value) -> str:
    """What ``value`` is, in a few words: "None", "a str", "an array of shape (3,)", "a list of 4 items"."""
    if value is None:
        return "None"
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    if isinstance(value, (list, tuple, dict, set)):
        try:
            return f"a {type(value).__name__} of {len(value)} item{'s' if len(value) != 1 else ''}"
        except BaseException:
            pass
    name = type(value).__name__
    return f"a{'n' if name[:1].lower() in 'aeiou' else ''} {name}"


def _is_real(value) -> bool:
    return isinstance(value, (numbers.Real, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def real(got, what: str = "a number") -> float:
    """``got`` as a float if it is one real, finite number (a 0-d array too); otherwise :class:`Wrong`."""
    if isinstance(got, np.ndarray) and got.shape == () and got.dtype.kind in "iuf":
        got = got[()]
    if not _is_real(got):
        if isinstance(got, (bool, np.bool_)):
            raise Wrong(f"expected {what}, got the bool {got}")
        if isinstance(got, (np.ndarray, list, tuple)):
            raise Wrong(f"expected {what}, a single number; got {kind(got)}: {show(got)}")
        raise Wrong(f"expected {what}, got {kind(got)}: {show(got)}")
    value = float(got)
    if math.isnan(value):
        raise Wrong(f"expected {what}, got NaN (a 0/0 or a NaN in the input to your arithmetic?)")
    if math.isinf(value):
        raise Wrong(f"expected {what}, got {value} (a division by zero?)")
    return value


def whole(got, what: str = "an int") -> int:
    """``got`` as an int if it is a whole number of an integer type; otherwise :class:`Wrong`."""
    if isinstance(got, np.ndarray) and got.shape == () and got.dtype.kind in "iu":
        got = got[()]
    if isinstance(got, (int, np.integer)) and not isinstance(got, (bool, np.bool_)):
        return int(got)
    if _is_real(got) and float(got).is_integer():
        raise Wrong(f"expected {what}, got the float {show(got)}: return an int (int(...))")
    if isinstance(got, (np.ndarray, list, tuple)):
        raise Wrong(f"expected {what}, a single number; got {kind(got)}: {show(got)}")
    raise Wrong(f"expected {what}, got {kind(got)}: {show(got)}")


def array(got, shape: tuple, what: str = "an array") -> np.ndarray:
    """``got`` as a float array of ``shape`` if it is one (an array or a list of real numbers), finite;
    otherwise :class:`Wrong`, naming the shape or the first bad entry."""
    if isinstance(got, (list, tuple)):
        if not all(_is_real(x) or isinstance(x, (list, tuple, np.ndarray)) for x in got):
            raise Wrong(f"expected {what} of shape {shape}, got {kind(got)}: {show(got)}")
        try:
            got = np.asarray(got)
        except (ValueError, TypeError):
            raise Wrong(f"expected {what} of shape {shape}, got a ragged {type(got).__name__}") from None
    elif not isinstance(got, np.ndarray):
        if _is_real(got):
            raise Wrong(f"expected {what} of shape {shape}, got a single number, {show(got)}")
        raise Wrong(f"expected {what} of shape {shape}, got {kind(got)}: {show(got)}")
    if got.shape != tuple(shape):
        raise Wrong(f"expected {what} of shape {tuple(shape)}, got shape {got.shape}")
    if got.dtype.kind not in "iuf":
        raise Wrong(f"expected {what} of numbers, got an array of dtype {got.dtype}")
    got = got.astype(float)
    bad = np.flatnonzero(~np.isfinite(got))
    if bad.size:
        index = np.unravel_index(bad[0], got.shape) if got.ndim > 1 else int(bad[0])
        raise Wrong(f"{what} has {bad.size} entr{'y' if bad.size == 1 else 'ies'} that are not finite "
                    f"({got.flat[bad[0]]} at index {index})")
    return got


def choice(got, options, what: str = "one of") -> object:
    """``got`` if it is one of ``options`` (compared by type and value; a word without regard to case or the
    spaces around it, so "More" is "more"), as the option itself; otherwise :class:`Wrong`."""
    for option in options:
        if type(got) is type(option) and got == option:
            return got
        if isinstance(got, str) and isinstance(option, str) and got.strip().casefold() == option.casefold():
            return option
    raise Wrong(f"expected {what} {', '.join(map(repr, options))}; got {kind(got)}: {show(got)}")


def close(a, b, tol=1e-9) -> bool:
    """Whether two numbers or arrays of the same shape agree within ``tol`` (never raises)."""
    try:
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return a.shape == b.shape and bool(np.allclose(a, b, rtol=0, atol=tol))
    except BaseException:
        return False


# ---------------------------------------------------------------- calling the answer

def _fits(answer, args) -> str | None:
    """Why ``answer`` cannot take ``args``, or None."""
    try:
        signature = inspect.signature(answer)
    except (TypeError, ValueError):
        return None   # a builtin or an object without a signature: the call will tell
    try:
        signature.bind(*args)
    except TypeError:
        spec = _checking[-1] if _checking else None
        name = getattr(answer, "__name__", "your function")
        expected = f": the check calls it as {spec.signature}" if spec else f" with {len(args)} arguments"
        return f"{name}{signature} does not take the arguments the check passes{expected}"
    return None


def _where(error, answer) -> str:
    """' (line N: <code>)' of the answer's code where ``error`` was raised, if the traceback reaches it."""
    code = getattr(answer, "__code__", None)
    frames = traceback.extract_tb(error.__traceback__)
    mine = [f for f in frames if code is not None and f.filename == code.co_filename]
    if not mine:
        return ""
    frame = mine[-1]
    return f" (line {frame.lineno}: {show(frame.line, 60)})" if frame.line else f" (line {frame.lineno})"


def resolve(dotted: str):
    """The object that a dotted name under crawlerlib names, or None. A part before the last is a module
    where there is one (``hpo.pbt.exploit_explore``: the module pbt, not the function hpo.pbt); the last
    part is an attribute first (``planning.value_iteration``: the function, not its module)."""
    import importlib

    parts = dotted.removeprefix("crawlerlib.").split(".")
    obj, path = importlib.import_module("crawlerlib"), "crawlerlib"
    for k, part in enumerate(parts):
        path += "." + part
        module = None
        if k < len(parts) - 1 or not hasattr(obj, part):
            try:
                module = importlib.import_module(path)
            except ImportError:
                module = None
        if module is not None:
            obj = module
        elif hasattr(obj, part):
            obj = getattr(obj, part)
        else:
            return None
    return obj


def _library_codes() -> dict:
    """{code object: dotted name} of the library functions the current exercise's answer must not call."""
    if not _checking:
        return {}
    codes = {}
    for dotted in _checking[-1].answer_in:
        obj = resolve(dotted)
        obj = obj.fget if isinstance(obj, property) else obj
        obj = getattr(obj, "py_func", obj)   # a numba function's Python source
        code = getattr(obj, "__code__", None)
        if code is not None:
            codes[code] = dotted
    return codes


def _same(before, after) -> bool:
    try:
        if isinstance(before, np.ndarray):
            return (isinstance(after, np.ndarray) and before.shape == after.shape and before.dtype == after.dtype
                    and bool(np.array_equal(before, after, equal_nan=True)))
        return type(before) is type(after) and bool(before == after)
    except BaseException:
        return False


def call(answer, *args, allow_none: bool = False, may_change=()):
    """``answer(*args)``, or :class:`Wrong` with the diagnosis of what went wrong.

    A missing answer, a non-function, a signature that cannot take ``args``, any exception (SystemExit
    and KeyboardInterrupt included), a call of the library's own answer, a change to an argument
    (except those named in ``may_change``) and (unless ``allow_none``) a None return are reported.
    The time limit and the user's Ctrl-C pass through, to :func:`~crawlerlib.course.exercises.check`.
    """
    if answer is None or answer is Ellipsis:
        raise Wrong("not yet: the answer is None (replace the `...` or `None` with your code)")
    if not callable(answer):
        raise Wrong(f"expected a function, got {kind(answer)}: {show(answer)}")
    reason = _fits(answer, args)
    if reason:
        raise Wrong(reason)
    names = _checking[-1].parameters if _checking else []
    names = names + [f"argument {k + 1}" for k in range(len(names), len(args))]
    mutable = [k for k, a in enumerate(args) if isinstance(a, (np.ndarray, list, dict, set))]
    before = {k: copy.deepcopy(args[k]) for k in mutable}
    codes, called = _library_codes(), []

    def spy(frame, event, arg):
        if event == "call" and frame.f_code in codes:
            called.append(codes[frame.f_code])

    previous = sys.getprofile()
    try:
        if codes:
            sys.setprofile(spy)
        try:
            out = answer(*args)
        finally:
            if codes:
                sys.setprofile(previous)
    except (TimeUp, Interrupted):
        raise
    except SystemExit as error:
        raise Wrong(f"your function called sys.exit() or exit() (SystemExit: {show(error.code, 40)}): return the "
                    "value instead") from None
    except KeyboardInterrupt:
        raise Wrong("your function raised KeyboardInterrupt itself (the check goes on; your Ctrl-C would stop it)") from None
    except RecursionError:
        raise Wrong("your function raised RecursionError: it calls itself without end") from None
    except BaseException as error:  # the student's code failed: report it, do not raise
        last = traceback.format_exception_only(type(error), error)[-1].strip()
        raise Wrong(f"your function raised {show(last, 160)}{_where(error, answer)}") from None
    if called:
        raise Wrong(f"your function calls {called[0]}, the library's own answer: the exercise is to write it yourself")
    changed = [k for k in mutable if not _same(before[k], args[k])]
    if out is None and not allow_none:
        if changed:
            raise Wrong(f"your function changed `{names[changed[0]]}` in place but returned None: end it with "
                        f"`return {names[changed[0]]}`")
        raise Wrong(NOT_YET)
    changed = [k for k in changed if names[k] not in may_change]
    if changed:
        name = names[changed[0]]
        raise Wrong(f"your function changed its input `{name}`: it must leave it as it was (work on a copy, "
                    f"e.g. np.array({name}, dtype=float))")
    return out


def matching(answers, variants: dict, same=None):
    """The first name of ``variants`` ({name: expected values, one per case}) that ``answers`` match on
    every case, or None: the likely mistake behind a wrong answer."""
    same = same or (lambda a, b: close(a, b))
    for name, values in variants.items():
        try:
            if all(same(a, v) for a, v in zip(answers, values, strict=True)):
                return name
        except BaseException:
            continue
    return None


def number_or_none(got, what: str = "a number"):
    """None, or ``got`` read by :func:`real`."""
    return None if got is None else real(got, what)


def whole_or_none(got, what: str = "an int"):
    """None, or ``got`` read by :func:`whole`."""
    return None if got is None else whole(got, what)
