"""Claim checks: the study's reported value beside the course's measurement, and one verdict rule.

Every claim is an experiment. A notebook measures each part of a claim, with its uncertainty
(a bootstrap interval over seeds, or an exact number), and states the *band* of values that
agree with the claim: "within ±20 % of the reported 0.38", "at most 0", "at least 0.9 · v*".
The verdict then follows from one rule, the same for every row of the course:

========================  =============================================================
``holds``                 the whole interval lies inside the band
``does not hold``         the whole interval lies outside the band
``inconclusive``          the interval reaches both inside and outside the band
``partly holds``          the claim has parts; at least one holds and one does not
``by construction``       true by definition of the model; shown, not counted as evidence
``settled in act N``      a claim an earlier act cannot yet test
========================  =============================================================

A claim of several parts holds if all hold, partly holds if some hold and some do not (the
note names which), does not hold if none holds and one fails, and is inconclusive otherwise.

Each notebook builds a :class:`ClaimCheck`, adds one row per claim and calls
:meth:`ClaimCheck.show`, which renders the table and records it in the registry,
``build/claims/registry.json``; :meth:`ClaimCheck.expect` then asserts every verdict, printing
the deciding measurement when one changes, so CI notices.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field

import numpy as np

from . import _validate
from .paths import results_dir

HOLDS = "holds"
PARTLY = "partly holds"
FAILS = "does not hold"
INCONCLUSIVE = "inconclusive"
BY_CONSTRUCTION = "by construction"
_SETTLED = "settled in act "

#: the vocabulary, each verdict with its definition (shown on the site's claims page)
VERDICTS = {
    HOLDS: "the measurement's whole uncertainty interval lies inside the row's tolerance band, "
           "so the study's number (or its conclusion) is reproduced",
    PARTLY: "the claim has parts; at least one holds and at least one does not, and the note names them",
    FAILS: "the whole interval lies outside the band: the number is not reproduced, or the course's "
           "evidence refutes the conclusion",
    INCONCLUSIVE: "the interval reaches both inside and outside the band: the data cannot decide",
    BY_CONSTRUCTION: "true by definition of the model (a count, the determinism of a deterministic "
                     "table); shown for completeness, not counted as evidence",
    _SETTLED + "N": "a claim this act cannot test yet; the act named settles it",
}

#: the confidence of every bootstrap interval a verdict is computed from
CONFIDENCE = 0.90


def within(measured: float, reported: float, rel: float) -> bool:
    """Whether ``measured`` is within a relative tolerance ``rel`` of ``reported`` (for prose, not verdicts)."""
    return math.isclose(measured, reported, rel_tol=rel)


def settled_in(act: int) -> str:
    """The verdict ``settled in act N``."""
    return _SETTLED + str(_validate.integer("act", act, low=1, high=15))


def is_verdict(text: str) -> bool:
    return text in VERDICTS or (isinstance(text, str) and text.startswith(_SETTLED) and text[len(_SETTLED):].isdigit())


def bootstrap_interval(values, statistic=np.median, confidence: float = CONFIDENCE, n_boot: int = 2000,
                       seed: int = 0) -> tuple[float, float, float]:
    """``(estimate, low, high)``: ``statistic`` of ``values`` with a percentile-bootstrap interval over them."""
    v = _validate.float_array("values", values, min_size=1).ravel()
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    n_boot = _validate.positive_int("n_boot", n_boot)
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    replicates = statistic(v[rng.integers(0, v.size, size=(n_boot, v.size))], axis=1)
    low, high = np.quantile(replicates, [(1 - confidence) / 2, (1 + confidence) / 2])
    return float(statistic(v)), float(low), float(high)


def bootstrap_groups(groups, statistic, confidence: float = CONFIDENCE, n_boot: int = 2000,
                     seed: int = 0) -> tuple[float, float, float]:
    """``(estimate, low, high)`` of ``statistic(*groups)``, resampling each group independently.

    For a comparison of independent samples, e.g. a ratio of medians
    ``bootstrap_groups([a, b], lambda a, b: np.median(a) / np.median(b))``.
    """
    arrays = [_validate.float_array(f"groups[{k}]", g, min_size=1).ravel() for k, g in enumerate(groups)]
    if not arrays:
        raise ValueError("groups=[] is invalid: expected at least one sample")
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    n_boot = _validate.positive_int("n_boot", n_boot)
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    replicates = [statistic(*(g[rng.integers(0, g.size, g.size)] for g in arrays)) for _ in range(n_boot)]
    low, high = np.quantile(replicates, [(1 - confidence) / 2, (1 + confidence) / 2])
    estimate = float(statistic(*arrays))
    return estimate, float(min(low, estimate)), float(max(high, estimate))


def proportion(outcomes, confidence: float = CONFIDENCE) -> tuple[float, float, float]:
    """``(share, low, high)`` of the true outcomes among ``outcomes`` (bools), with the exact
    Clopper-Pearson interval of a binomial proportion.

    For a share of seeds, unlike a bootstrap: none of 10 seeds failing does not prove a failure
    rate of 0, it bounds it (below 26 % at 90 % confidence), and the interval says so.
    """
    # the quantiles of the Beta distributions, as scipy.stats.beta.ppf computes them (the same function
    # underneath), without importing scipy.stats (0.4 s)
    from scipy.special import betaincinv

    x = np.asarray(outcomes)
    if x.ndim != 1 or x.size == 0 or x.dtype != np.bool_:
        raise ValueError(f"outcomes={outcomes!r} is invalid: expected a non-empty 1-D array of bools")
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    k, n, tail = int(x.sum()), int(x.size), (1 - confidence) / 2
    low = 0.0 if k == 0 else float(betaincinv(k, n - k + 1, tail))
    high = 1.0 if k == n else float(betaincinv(k + 1, n - k, 1 - tail))
    return k / n, low, high


def grid_optimum(grid, index: int, ci) -> tuple[float, float, float]:
    """``(estimate, low, high)`` of an optimum found on a grid: the winner's bootstrap interval ``ci``,
    widened to the neighbouring grid points.

    The best point of a sweep only says the optimum lies somewhere between its two neighbours:
    the grid's resolution is part of the measurement's uncertainty, however many seeds there are.
    """
    g = _validate.float_array("grid", grid, ndim=1, min_size=1)
    if not np.all(np.diff(g) > 0):
        raise ValueError("grid is invalid: expected strictly increasing values")
    index = _validate.integer("index", index, low=0, high=g.size - 1)
    low, high = (_validate.real(f"ci[{k}]", x) for k, x in enumerate(ci))
    return float(g[index]), float(min(low, g[max(index - 1, 0)])), float(max(high, g[min(index + 1, g.size - 1)]))


def ratio_of(a, b) -> tuple[float, float, float]:
    """``(a/b, low, high)`` for two positive ``(estimate, low, high)`` measurements: the widest ratio their intervals allow."""
    (ae, al, ah), (be, bl, bh) = _measurement("a", a), _measurement("b", b)
    if min(al, bl) <= 0:
        raise ValueError(f"a={a!r}, b={b!r} is invalid: a ratio of intervals needs positive values")
    return ae / be, al / bh, ah / bl


def _measurement(name: str, measured) -> tuple[float, float, float]:
    """A float (exact), per-seed values (median, bootstrap interval) or ``(estimate, low, high)``."""
    if isinstance(measured, tuple) and len(measured) == 3:
        est, low, high = (_validate.real(f"{name}[{k}]", x) for k, x in enumerate(measured))
        if not low <= est <= high:
            raise ValueError(f"{name}={measured!r} is invalid: expected (estimate, low, high) with low <= estimate <= high")
        return est, low, high
    if np.ndim(measured) == 0:
        x = _validate.real(name, measured)
        return x, x, x
    return bootstrap_interval(_validate.float_array(name, measured, min_size=1))


@dataclass(frozen=True)
class Part:
    """One measurable part of a claim: an estimate, its interval, and the band that agrees with the claim."""

    label: str
    estimate: float
    low: float
    high: float
    band_low: float
    band_high: float
    criterion: str

    @property
    def verdict(self) -> str:
        if self.band_low <= self.low and self.high <= self.band_high:
            return HOLDS
        if self.high < self.band_low or self.low > self.band_high:
            return FAILS
        return INCONCLUSIVE

    def describe(self) -> str:
        interval = "" if self.low == self.high else f" [{_fmt(self.low)}, {_fmt(self.high)}]"
        return f"{self.label}: {_fmt(self.estimate)}{interval}, needs {self.criterion} → {self.verdict}"


def _fmt(x: float) -> str:
    if x == math.inf or x == -math.inf:
        return "∞" if x > 0 else "−∞"
    if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
        return f"{x:,.0f}" if abs(x) >= 1e4 else f"{x:.2e}"
    return f"{x:.3g}"


def _bound(name: str, value) -> float:
    """A band edge: any real number, ±inf allowed, NaN refused."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or math.isnan(value):
        raise ValueError(f"{name}={value!r} is invalid: expected a real number (±inf allowed)")
    return float(value)


def between(label: str, measured, low: float, high: float, criterion: str | None = None) -> Part:
    """The claim holds for values in ``[low, high]``.

    ``measured`` is an exact number, per-seed values (their median, with a bootstrap interval)
    or an ``(estimate, low, high)`` triple computed elsewhere.
    """
    if not isinstance(label, str) or not label:
        raise ValueError(f"label={label!r} is invalid: expected a non-empty string naming what is measured")
    low, high = _bound("low", low), _bound("high", high)
    if low > high:
        raise ValueError(f"low={low} is invalid: it must not exceed high={high}")
    est, lo, hi = _measurement("measured", measured)
    return Part(label, est, lo, hi, low, high, criterion or f"a value in [{_fmt(low)}, {_fmt(high)}]")


def near(label: str, measured, reported: float, *, rel: float | None = None, tol: float | None = None) -> Part:
    """The claim holds within a relative (``rel``) or absolute (``tol``) tolerance of ``reported``."""
    reported = _validate.real("reported", reported)
    if (rel is None) == (tol is None):
        raise ValueError(f"rel={rel!r}, tol={tol!r} is invalid: give exactly one of rel and tol")
    if rel is not None:
        width = abs(reported) * _validate.real("rel", rel, low=0.0, low_open=True)
        text = f"within ±{rel * 100:g} % of {_fmt(reported)}"
    else:
        width = _validate.real("tol", tol, low=0.0)
        text = f"within ±{_fmt(width)} of {_fmt(reported)}"
    return between(label, measured, reported - width, reported + width, text)


def at_least(label: str, measured, threshold: float, criterion: str | None = None) -> Part:
    return between(label, measured, threshold, math.inf, criterion or f"≥ {_fmt(threshold)}")


def at_most(label: str, measured, threshold: float, criterion: str | None = None) -> Part:
    return between(label, measured, -math.inf, threshold, criterion or f"≤ {_fmt(threshold)}")


def combine(parts) -> str:
    """The verdict of a claim made of ``parts`` (see the module docstring)."""
    verdicts = [p.verdict for p in parts]
    if not verdicts:
        raise ValueError("parts=[] is invalid: a measured claim needs at least one part")
    if all(v == HOLDS for v in verdicts):
        return HOLDS
    if HOLDS in verdicts and FAILS in verdicts:
        return PARTLY
    if FAILS in verdicts and HOLDS not in verdicts:
        return FAILS
    return INCONCLUSIVE


@dataclass
class Claim:
    claim_id: str
    claim: str
    reported: str
    measured: str
    verdict: str
    criterion: str = ""
    setup: str = ""
    note: str = ""
    parts: list = field(default_factory=list)

    def evidence(self) -> str:
        return "; ".join(Part(**p).describe() for p in self.parts) or self.measured


@dataclass
class ClaimCheck:
    """The claim-check table of one act."""

    act: int
    title: str
    rows: list = field(default_factory=list)

    def _append(self, row: Claim) -> Claim:
        if any(r.claim_id == row.claim_id for r in self.rows):
            raise ValueError(f"claim_id={row.claim_id!r} is invalid: this act already has a row with that ID")
        self.rows.append(row)
        return row

    def add(self, claim_id: str, claim: str, reported, parts, *, setup: str, measured: str | None = None,
            note: str = "") -> Claim:
        """A measured claim: its verdict is computed from ``parts`` (one :class:`Part` or a list).

        ``measured`` is the text of the measurement column (by default each part's estimate and
        interval). For a "partly holds" verdict the note names the parts that hold and fail.
        """
        parts = [parts] if isinstance(parts, Part) else list(parts)
        if not all(isinstance(p, Part) for p in parts):
            raise ValueError(f"parts={parts!r} is invalid: expected Part objects (from near, between, at_least, at_most)")
        if not setup:
            raise ValueError(f"setup={setup!r} is invalid: state the experiment's budget, seeds and settings")
        verdict = combine(parts)
        if measured is None:
            measured = "; ".join(f"{p.label} {_fmt(p.estimate)}" + ("" if p.low == p.high else
                                 f" [{_fmt(p.low)}, {_fmt(p.high)}]") for p in parts)
        if verdict == PARTLY:
            held = ", ".join(p.label for p in parts if p.verdict == HOLDS)
            failed = ", ".join(p.label for p in parts if p.verdict != HOLDS)
            note = (note + " " if note else "") + f"Holds: {held}. Does not: {failed}."
        criterion = "; ".join(f"{p.label} {p.criterion}" if len(parts) > 1 else p.criterion for p in parts)
        return self._append(Claim(claim_id, claim, str(reported), measured, verdict, criterion, setup, note,
                                  [asdict(p) for p in parts]))

    def by_construction(self, claim_id: str, claim: str, reported, measured, *, holds: bool, setup: str,
                        note: str = "") -> Claim:
        """A claim true by definition of the model; ``holds`` is the shown check (it must be true)."""
        if not holds:
            raise AssertionError(f"{claim_id}: a claim true by construction failed its check ({measured})")
        return self._append(Claim(claim_id, claim, str(reported), str(measured), BY_CONSTRUCTION,
                                  "true by definition of the model", setup, note))

    def settled(self, claim_id: str, claim: str, reported, act: int, *, measured: str = "", note: str = "") -> Claim:
        """A claim this act cannot test yet."""
        return self._append(Claim(claim_id, claim, str(reported), measured or "—", settled_in(act),
                                  f"measured in act {act}", "", note))

    def __getitem__(self, claim_id: str) -> Claim:
        for r in self.rows:
            if r.claim_id == claim_id:
                return r
        raise KeyError(claim_id)

    def expect(self, verdicts: dict) -> None:
        """Assert every row's verdict (``{claim ID: verdict}``, covering every row of the act).

        The notebooks call this after the table, so that a change anywhere in the library that
        moves a deciding measurement across its band fails CI with that measurement named.
        """
        ids = {r.claim_id for r in self.rows}
        if set(verdicts) != ids:
            raise AssertionError(f"expect() must cover exactly this act's rows: missing {sorted(ids - set(verdicts))}, "
                                 f"unknown {sorted(set(verdicts) - ids)}")
        changed = [f"{cid}: expected {want!r}, computed {self[cid].verdict!r} from {self[cid].evidence()}"
                   for cid, want in verdicts.items() if self[cid].verdict != want]
        if changed:
            raise AssertionError("verdicts changed:\n" + "\n".join(changed))

    def markdown(self) -> str:
        return _table([asdict(r) for r in self.rows])

    def save(self):
        """Write this act's rows into the registry (replacing the act's earlier rows); returns its path."""
        registry = load_registry()
        registry[str(self.act)] = {"act": self.act, "title": self.title, "claims": [asdict(r) for r in self.rows]}
        path = registry_path()
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(dict(sorted(registry.items(), key=lambda kv: _act_order(kv[0]))), indent=2,
                                  ensure_ascii=False))
        tmp.replace(path)
        return path

    def show(self):
        """Record the table under ``build/claims/`` and display it (Markdown)."""
        self.save()
        from IPython.display import Markdown, display

        display(Markdown(self.markdown()))


def _act_order(key: str):
    return (0, int(key)) if key.isdigit() else (1, key)


_ICONS = {HOLDS: "✅", PARTLY: "⚠️", FAILS: "❌", INCONCLUSIVE: "❔", BY_CONSTRUCTION: "📐"}


def _icon(verdict: str) -> str:
    return _ICONS.get(verdict, "⏭")


def _table(rows: list[dict], with_act: bool = False) -> str:
    head = "| act | claim | the study reported | the course measured | verdict |" if with_act else \
        "| claim | the study reported | the course measured | verdict |"
    lines = [head, "| --- " * (5 if with_act else 4) + "|"]
    for r in rows:
        decided = r["verdict"] != BY_CONSTRUCTION and not r["verdict"].startswith(_SETTLED)
        bits = [f"needs {r['criterion']}" if decided and r.get("criterion") else "",
                f"setup: {r['setup']}" if r.get("setup") else "", r.get("note", "")]
        small = "".join(f"<br><small>{b}</small>" for b in bits if b)
        act = f"{r['act']} | " if with_act else ""
        lines.append(f"| {act}**{r['claim_id']}** {r['claim']} | {r['reported']} | {r['measured']} | "
                     f"{_icon(r['verdict'])} {r['verdict']}{small} |")
    return "\n".join(lines)


def vocabulary_table() -> str:
    """The verdict vocabulary with each verdict's definition (Markdown)."""
    lines = ["| verdict | meaning |", "| --- | --- |"]
    lines += [f"| {_icon(v if not v.endswith('N') else 'settled')} {v} | {text} |" for v, text in VERDICTS.items()]
    return "\n".join(lines)


def registry_path():
    return results_dir("claims") / "registry.json"


def load_registry(path=None) -> dict:
    """The registry as ``{act (str): {"act", "title", "claims": [...]}}``; empty if nothing has run."""
    path = registry_path() if path is None else path
    if not path.exists():
        return {}
    return json.loads(path.read_text())


def all_claims(path=None) -> list[dict]:
    """Every recorded claim row, in act order, each with its ``act`` and the act's ``title``."""
    rows = []
    for entry in load_registry(path).values():
        rows += [dict(claim, act=entry["act"], title=entry["title"]) for claim in entry["claims"]]
    return rows


def missing_acts(expected=range(1, 16)) -> list:
    """Acts that have not recorded their claims yet."""
    recorded = set(load_registry())
    return [act for act in expected if str(act) not in recorded]


def registry_table(expected=range(1, 16)) -> str:
    """The course-wide claims table (Markdown), with a note naming acts that have not run."""
    rows = all_claims()
    text = _table(rows, with_act=True) if rows else "*No act has recorded its claims yet.*"
    missing = missing_acts(expected)
    if missing:
        text += ("\n\n> **Not yet run:** act" + ("s " if len(missing) > 1 else " ") + ", ".join(map(str, missing)) +
                 ". Run the whole course (`bash scripts/build.sh`) to fill in their claims.")
    return text


def verdict_counts(path=None) -> dict:
    """How many recorded claims have each verdict (every "settled in act N" counted together)."""
    counts: dict = {}
    for r in all_claims(path):
        key = "settled later" if r["verdict"].startswith(_SETTLED) else r["verdict"]
        counts[key] = counts.get(key, 0) + 1
    return counts


def compare(first: dict, second: dict) -> list[tuple[str, str, str]]:
    """Rows whose verdict differs between two registries: ``[(claim ID, first, second)]``."""
    def verdicts(registry):
        return {c["claim_id"]: c["verdict"] for entry in registry.values() for c in entry["claims"]}
    a, b = verdicts(first), verdicts(second)
    return [(cid, a.get(cid, "missing"), b.get(cid, "missing")) for cid in sorted(set(a) | set(b), key=_claim_order)
            if a.get(cid) != b.get(cid)]


def _claim_order(cid: str):
    head, _, tail = cid.partition(".")
    return (head[1:].isdigit() and int(head[1:]) or 99, head, int(tail) if tail.isdigit() else 0)
