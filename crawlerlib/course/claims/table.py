"""The claim-check table of one act: a row per claim, its verdict computed by the rule."""

from __future__ import annotations

import numbers
import os
from dataclasses import asdict, dataclass, field

import numpy as np

from ..acts import ACTS
from . import markdown, registry
from .rule import BY_CONSTRUCTION, HOLDS, INCONCLUSIVE, PARTLY, VERDICTS, Part, combine, is_verdict, settled_in


def _text(name: str, value) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"{name}={value!r} is invalid: expected a non-empty string")
    return value

#: set to 1 by the build, the test command and CI (scripts/notebooks.py and scripts/student.py, which the
#: kernels inherit it from): there a verdict other than the expected one fails the run. Anywhere else (a
#: person's JupyterLab) it is shown, with the measurement that decided it, and the notebook goes on.
STRICT = "CRAWLERLIB_STRICT"


def strict() -> bool:
    """Whether a changed verdict must fail (see :data:`STRICT`)."""
    return os.environ.get(STRICT, "") == "1"


def _changed_notice(changed: list) -> str:
    lines = ["> **⚠ This machine computed another verdict than the course expected** for "
             f"{', '.join(c[0] for c in changed)}. The lesson goes on; what was expected, what was computed, and the "
             "measurement that decided:", ">"]
    for cid, want, got, evidence in changed:
        lines.append(f"> * **{cid}**: expected *{want}*, computed *{got}*: {evidence}")
    lines += [">", "> The course's numbers depend on the seed alone, so this should not happen: please report it with "
              "the output of `python -c \"import crawlerlib; print(crawlerlib.__version__)\"` and your CPU. (The "
              "build and CI stop here instead: they set CRAWLERLIB_STRICT=1.)"]
    return "\n".join(lines)


def _identify(claim_id, claim) -> None:
    """A row's ID and claim, checked before anything else about it (so an error names them first)."""
    if not isinstance(claim_id, str) or not claim_id.strip() or claim_id != claim_id.strip():
        raise ValueError(f"claim_id={claim_id!r} is invalid: expected a non-empty string such as 'C3.1'")
    _text("claim", claim)


def _check_reading(claim_id: str, quote, course_reading) -> None:
    """A row of the study quotes the sentence it tests; a row of the course's own reading says it is one."""
    if not isinstance(course_reading, (bool, np.bool_)):
        raise ValueError(f"course_reading={course_reading!r} is invalid: expected True or False")
    if not isinstance(quote, str):
        raise ValueError(f"quote={quote!r} is invalid: expected the study's sentence, as a string")
    if not course_reading and not quote.strip():
        raise ValueError(f"{claim_id}: quote= must give the study's sentence this row tests (or course_reading=True "
                         "for a reading of the course's own)")
    if course_reading and quote.strip():
        raise ValueError(f"{claim_id}: a row of the course's own reading quotes no sentence of the study")


def _show(markdown_text: str) -> None:
    try:
        from IPython import get_ipython
        from IPython.display import Markdown, display
    except ImportError:
        get_ipython = None
    if get_ipython is not None and get_ipython() is not None:
        display(Markdown(markdown_text))
    else:
        print(markdown_text)


@dataclass
class Claim:
    """One row of an act's claim check.

    ``quote`` is the study's own sentence the row tests (its band reads that sentence); a row of the
    course's own reading, stronger or different, has ``course_reading`` set and no quote. ``margin`` is
    the smallest margin of its parts (see :attr:`.rule.Part.margin`); ``settle`` says, for an
    inconclusive row, what evidence would decide it.
    """

    claim_id: str
    claim: str
    reported: str
    measured: str
    verdict: str
    criterion: str = ""
    setup: str = ""
    note: str = ""
    parts: list = field(default_factory=list)
    quote: str = ""
    course_reading: bool = False
    settle: str = ""
    margin: float | None = None

    def evidence(self) -> str:
        return "; ".join(Part(**p).describe() for p in self.parts) or self.measured


@dataclass
class ClaimCheck:
    """The claim-check table of one act.

    Each notebook builds one, adds a row per claim, records it in the course's registry
    (:meth:`save`), displays it (:meth:`show`), and asserts every verdict (:meth:`expect`),
    which prints the deciding measurement when one changes, so CI notices.
    """

    act: int | str
    title: str
    rows: list = field(default_factory=list)

    def __post_init__(self):
        numbers_ = [a.number for a in ACTS]
        act = self.act
        if isinstance(act, numbers.Integral) and not isinstance(act, (bool, np.bool_)):
            act = int(act)
        elif not isinstance(act, str):
            act = None
        if act not in numbers_:
            raise ValueError(f"act={self.act!r} is invalid: expected one of the course's acts, {numbers_}")
        self.act = act
        _text("title", self.title)

    def _append(self, row: Claim) -> Claim:
        if any(r.claim_id == row.claim_id for r in self.rows):
            raise ValueError(f"claim_id={row.claim_id!r} is invalid: this act already has a row with that ID")
        self.rows.append(row)
        return row

    def add(self, claim_id: str, claim: str, reported, parts, *, setup: str, measured: str | None = None,
            note: str = "", quote: str = "", course_reading: bool = False, settle: str = "") -> Claim:
        """A measured claim: its verdict is computed from ``parts`` (one :class:`Part` or a list).

        ``measured`` is the text of the measurement column (by default each part's estimate and
        interval). For a "partly holds" verdict the note names the parts that hold and fail.
        ``quote`` is the study's sentence (required unless ``course_reading``); ``settle``, for a row
        that comes out inconclusive, what would decide it (required then).
        """
        _identify(claim_id, claim)
        if isinstance(parts, Part):
            parts = [parts]
        elif isinstance(parts, (list, tuple)) and all(isinstance(p, Part) for p in parts):
            parts = list(parts)
        else:
            raise ValueError(f"parts={parts!r} is invalid: expected a Part or a list of Parts (from near, between, "
                             "at_least, at_most)")
        if not isinstance(setup, str) or not setup.strip():
            raise ValueError(f"setup={setup!r} is invalid: state the experiment's budget, seeds and settings")
        if measured is not None:
            _text("measured", measured)
        if not isinstance(note, str):
            raise ValueError(f"note={note!r} is invalid: expected a string")
        verdict = combine(parts)
        if measured is None:
            measured = "; ".join(f"{p.label} {p.measured()}" for p in parts)
        if verdict == PARTLY:
            held = ", ".join(p.label for p in parts if p.verdict == HOLDS)
            failed = ", ".join(p.label for p in parts if p.verdict != HOLDS)
            note = (note + " " if note else "") + f"Holds: {held}. Does not: {failed}."
        criterion = "; ".join(f"{p.label} {p.criterion}" if len(parts) > 1 else p.criterion for p in parts)
        _check_reading(claim_id, quote, course_reading)
        if not isinstance(settle, str):
            raise ValueError(f"settle={settle!r} is invalid: expected a sentence saying what would decide the row")
        if verdict == INCONCLUSIVE and not settle.strip():
            close = [p.label for p in parts if p.too_close]
            why = "too close to call: " + ", ".join(close) if close else "an interval straddles its band"
            if strict():  # the course's own run: an inconclusive row must say what would decide it
                raise ValueError(f"{claim_id} is inconclusive ({why}): settle= must say what evidence would decide it "
                                 "(more seeds, a longer budget, a finer grid…)")
            settle = f"not stated ({why})"
        margin = min(p.margin for p in parts)
        return self._append(Claim(claim_id, claim, str(reported), measured, verdict, criterion, setup, note,
                                  [asdict(p) for p in parts], quote, bool(course_reading), settle,
                                  None if margin == float("inf") else round(margin, 3)))

    def by_construction(self, claim_id: str, claim: str, reported, measured, *, holds: bool, setup: str,
                        note: str = "", quote: str = "", course_reading: bool = False) -> Claim:
        """A claim true by definition of the model; ``holds`` is the shown check (it must be true)."""
        _identify(claim_id, claim)
        if not isinstance(holds, (bool, np.bool_)):  # 'False' is a true string
            raise ValueError(f"holds={holds!r} is invalid: expected True or False, the result of the shown check")
        if not holds:
            raise AssertionError(f"{claim_id}: a claim true by construction failed its check ({measured})")
        _check_reading(claim_id, quote, course_reading)
        return self._append(Claim(claim_id, claim, str(reported), str(measured), BY_CONSTRUCTION,
                                  "true by definition of the model", setup, note, [], quote, bool(course_reading)))

    def settled(self, claim_id: str, claim: str, reported, act: int, *, measured: str = "", note: str = "",
                quote: str = "", course_reading: bool = False) -> Claim:
        """A claim this act cannot test yet."""
        _identify(claim_id, claim)
        _check_reading(claim_id, quote, course_reading)
        return self._append(Claim(claim_id, claim, str(reported), measured or "—", settled_in(act),
                                  f"measured in act {act}", "", note, [], quote, bool(course_reading)))

    def __getitem__(self, claim_id: str) -> Claim:
        for r in self.rows:
            if r.claim_id == claim_id:
                return r
        raise KeyError(claim_id)

    def expect(self, verdicts: dict) -> list:
        """Check every row's verdict (``{claim ID: verdict}``, covering every row of the act).

        The notebooks call this after the table, so that a change anywhere in the library that moves a
        deciding measurement across its band fails the build, the test command and CI with that
        measurement named (:data:`STRICT`). In a person's JupyterLab it is shown instead, plainly, and
        the notebook goes on. Returns the changed rows as (claim ID, expected, computed, evidence).
        """
        if not isinstance(verdicts, dict):
            raise ValueError(f"verdicts={verdicts!r} is invalid: expected a dict {{claim ID: verdict}}")
        wrong = [v for v in verdicts.values() if not is_verdict(v)]
        if wrong:
            raise ValueError(f"verdicts is invalid: {wrong[0]!r} is not a verdict (expected one of {list(VERDICTS)})")
        ids = {r.claim_id for r in self.rows}
        if set(verdicts) != ids:
            raise AssertionError(f"expect() must cover exactly this act's rows: missing {sorted(ids - set(verdicts))}, "
                                 f"unknown {sorted(set(verdicts) - ids)}")
        changed = [(cid, want, self[cid].verdict, self[cid].evidence())
                   for cid, want in verdicts.items() if self[cid].verdict != want]
        if changed and strict():
            raise AssertionError("verdicts changed:\n" + "\n".join(f"{cid}: expected {want!r}, computed {got!r} from {why}"
                                                                     for cid, want, got, why in changed))
        if changed:
            _show(_changed_notice(changed))
        return changed

    def markdown(self) -> str:
        """The table as Markdown."""
        return markdown.table([asdict(r) for r in self.rows])

    def save(self):
        """Record this act's rows in the registry (replacing the act's earlier rows); returns its path."""
        return registry.save_act(self.act, self.title, [asdict(r) for r in self.rows])

    def show(self) -> None:
        """Display the table (Markdown); it writes nothing (:meth:`save` records it)."""
        from IPython.display import Markdown, display

        display(Markdown(self.markdown()))
