"""The claim tables as Markdown: one act's table, the course-wide table, the vocabulary."""

from __future__ import annotations

from ..acts import ACT_NUMBERS
from .registry import all_claims, missing_acts
from .rule import BY_CONSTRUCTION, FAILS, HOLDS, INCONCLUSIVE, MARGIN, PARTLY, VERDICTS, is_decided

_ICONS = {HOLDS: "✅", PARTLY: "⚠️", FAILS: "❌", INCONCLUSIVE: "❔", BY_CONSTRUCTION: "📐"}


def icon(verdict: str) -> str:
    return _ICONS.get(verdict, "⏭")


def table(rows: list[dict], with_act: bool = False) -> str:
    """A table of claim rows (dicts of :class:`~crawlerlib.course.claims.table.Claim`, with ``act`` if ``with_act``)."""
    head = "| act | claim | the study reported | the course measured | verdict |" if with_act else \
        "| claim | the study reported | the course measured | verdict |"
    lines = [head, "| --- " * (5 if with_act else 4) + "|"]
    for r in rows:
        bits = [f"needs {r['criterion']}" if is_decided(r["verdict"]) and r.get("criterion") else "",
                margin_text(r) if is_decided(r["verdict"]) else "",
                f"to settle: {r['settle']}" if r["verdict"] == INCONCLUSIVE and r.get("settle") else "",
                f"setup: {r['setup']}" if r.get("setup") else "", r.get("note", "")]
        small = "".join(f"<br><small>{b}</small>" for b in bits if b)
        act = f"{r['act']} | " if with_act else ""
        claim = (f"*(the course's reading)* {r['claim']}" if r.get("course_reading") else r["claim"])
        if r.get("quote"):
            claim += f"<br><small>the study: “{r['quote']}”</small>"
        lines.append(f"| {act}**{r['claim_id']}** {claim} | {r['reported']} | {r['measured']} | "
                     f"{icon(r['verdict'])} {r['verdict']}{small} |")
    if any(r.get("margin") is not None for r in rows):
        lines += ["", MARGIN_NOTE]
    return "\n".join(lines)


#: what the tables' "margin … w" means, printed under every table that shows one
MARGIN_NOTE = (f"*margin x w*: how far the deciding interval lies from its band's nearest edge, in widths w of that "
               f"interval (a 90 % interval 0.2 wide whose end is 0.1 inside the band has margin 0.5 w). Below {MARGIN:g} w "
               "an interval is too close to its edge to decide: that part is then inconclusive (the course's one verdict rule).")


def margin_text(row: dict) -> str:
    """"margin 0.84 w": how far the part nearest its band's edge lies from it, in widths of its interval."""
    margin = row.get("margin")
    if margin is None:
        return "margin: exact" if row.get("parts") else ""
    return f"margin {margin:.2f} w" + (" (too close to call)" if 0 <= margin < MARGIN else "")


def vocabulary_table() -> str:
    """The verdict vocabulary with each verdict's definition (Markdown)."""
    lines = ["| verdict | meaning |", "| --- | --- |"]
    lines += [f"| {icon(v if not v.endswith('N') else 'settled')} {v} | {text} |" for v, text in VERDICTS.items()]
    return "\n".join(lines)


def registry_table(expected=ACT_NUMBERS) -> str:
    """The course-wide claims table (Markdown), with a note naming acts that have not run."""
    rows = all_claims()
    text = table(rows, with_act=True) if rows else "*No act has recorded its claims yet.*"
    missing = missing_acts(expected)
    if missing:
        text += ("\n\n> **Not yet run:** act" + ("s " if len(missing) > 1 else " ") + ", ".join(map(str, missing)) +
                 ". Run the whole course (`bash scripts/build.sh`) to fill in their claims.")
    return text
