"""Running a student's answer so that nothing it does escapes the check: a time limit, the user's own
Ctrl-C told apart from a KeyboardInterrupt the answer raises, and its output held back.

Within :func:`limits`, :class:`TimeUp` is raised in the checking thread once the time limit has
passed, and again every :data:`REPEAT` seconds until the block ends, so an answer that swallows one
(a bare ``except:`` in an endless loop) still stops. In the main thread (a notebook's kernel, a
script) the timer is ``SIGALRM``, which also ends a blocking call such as ``time.sleep``; elsewhere
(another thread, or a platform without ``SIGALRM``) a watchdog thread raises the exception in the
checking thread between two bytecodes, which stops any Python loop but not a blocking C call.

The user's Ctrl-C (the kernel's Interrupt) raises :class:`Interrupted`, a KeyboardInterrupt, so that
the check can report it and then let it stop the notebook, while a KeyboardInterrupt raised by the
answer itself is reported as the answer's doing. (Only the main thread receives signals; elsewhere
the two cannot be told apart, and a KeyboardInterrupt is the answer's.)
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import signal
import threading
import time

#: seconds between two TimeUp exceptions once the limit has passed
REPEAT = 0.25


class TimeUp(BaseException):
    """The check's time limit has passed (a BaseException, so ``except Exception`` in an answer cannot stop it)."""


class Interrupted(KeyboardInterrupt):
    """The user pressed Ctrl-C (interrupted the kernel) while a check ran."""


def _on_alarm(signum, frame):
    raise TimeUp


def _on_interrupt(signum, frame):
    raise Interrupted


@contextlib.contextmanager
def limits(seconds: float):
    """Raise :class:`TimeUp` in this thread after ``seconds``; the user's Ctrl-C raises :class:`Interrupted`."""
    if threading.current_thread() is threading.main_thread() and hasattr(signal, "SIGALRM"):
        with _alarm(seconds):
            yield
    else:
        with _watchdog(seconds):
            yield


@contextlib.contextmanager
def _alarm(seconds: float):
    old_alarm = signal.signal(signal.SIGALRM, _on_alarm)
    old_interrupt = signal.signal(signal.SIGINT, _on_interrupt)
    signal.setitimer(signal.ITIMER_REAL, seconds, REPEAT)
    try:
        yield
    finally:
        interrupted = None
        while True:  # an alarm or a Ctrl-C may arrive while disarming: disarm again, then re-raise the Ctrl-C
            try:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, old_alarm)  # an alarm still pending now goes to the old handler
                signal.signal(signal.SIGINT, old_interrupt)
                break
            except TimeUp:
                continue
            except Interrupted as error:
                interrupted = error
        if interrupted is not None:
            raise interrupted


def _async_raise(thread_id: int, exception) -> None:
    """Raise ``exception`` in thread ``thread_id`` at its next bytecode check."""
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread_id), ctypes.py_object(exception))


@contextlib.contextmanager
def _watchdog(seconds: float):
    target, finished = threading.get_ident(), [False]   # a list item: setting it is one bytecode

    def watch():
        deadline = time.monotonic() + seconds
        while not finished[0]:
            if time.monotonic() >= deadline:
                _async_raise(target, TimeUp)
                deadline += REPEAT
            time.sleep(0.01)

    watcher = threading.Thread(target=watch, name="exercise-time-limit", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        # The watcher may raise once more before it sees `finished`: wait for it to stop, then let that last
        # TimeUp arrive here, where it is caught (a backward jump of the loop is where a thread takes it).
        # It is not withdrawn with PyThreadState_SetAsyncExc(id, NULL): on CPython 3.11 that leaves the
        # interpreter's pending flag set, and the next profiled call (sys.setprofile) never returns.
        while True:
            try:
                finished[0] = True
                watcher.join()
                for _ in range(3):
                    pass
                break
            except TimeUp:
                continue


class CappedText(io.TextIOBase):
    """A text stream that keeps the first ``limit`` characters written to it and counts the rest."""

    def __init__(self, limit: int):
        self.limit, self.kept, self.dropped = limit, [], 0
        self._size = 0

    def writable(self) -> bool:
        return True

    def write(self, text) -> int:
        text = str(text)
        room = max(0, self.limit - self._size)
        self.kept.append(text[:room])
        self._size += min(room, len(text))
        self.dropped += max(0, len(text) - room)
        return len(text)

    def getvalue(self) -> str:
        return "".join(self.kept)
