"""Claim checks: the study's reported value beside the course's measurement, and a verdict.

Each notebook builds a :class:`ClaimCheck`, adds one row per claim and calls
:meth:`ClaimCheck.show`, which renders the table and records it in ``build/claims/`` so the
course can gather every act's verdicts into one table.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field

from .paths import build_dir

HOLDS = "holds"
PARTLY = "partly holds"
FAILS = "does not hold"
LATER = "settled later"


def within(measured: float, reported: float, rel: float) -> bool:
    """Whether ``measured`` is within a relative tolerance ``rel`` of ``reported``."""
    return math.isclose(measured, reported, rel_tol=rel)


@dataclass
class Claim:
    claim_id: str
    claim: str
    reported: str
    measured: str
    verdict: str
    note: str = ""


@dataclass
class ClaimCheck:
    """The claim-check table of one act."""

    act: int
    title: str
    rows: list = field(default_factory=list)

    def add(self, claim_id: str, claim: str, reported, measured, verdict: str, note: str = "") -> Claim:
        if verdict not in (HOLDS, PARTLY, FAILS) and not verdict.startswith(LATER):
            raise ValueError(f"verdict={verdict!r} is invalid: expected holds, partly holds, does not hold or 'settled later …'")
        row = Claim(claim_id, claim, str(reported), str(measured), verdict, note)
        self.rows.append(row)
        return row

    def markdown(self) -> str:
        icon = {HOLDS: "✅", PARTLY: "⚠️", FAILS: "❌"}
        lines = ["| claim | the study reported | the course measured | verdict |", "| --- | --- | --- | --- |"]
        for r in self.rows:
            mark = icon.get(r.verdict, "⏭")
            note = f"<br><small>{r.note}</small>" if r.note else ""
            lines.append(f"| **{r.claim_id}** {r.claim} | {r.reported} | {r.measured} | {mark} {r.verdict}{note} |")
        return "\n".join(lines)

    def save(self):
        path = build_dir("claims") / f"act_{self.act:02d}.json"
        path.write_text(json.dumps({"act": self.act, "title": self.title, "claims": [asdict(r) for r in self.rows]},
                                   indent=2, ensure_ascii=False))
        return path

    def show(self):
        """Record the table under ``build/claims/`` and display it (Markdown)."""
        self.save()
        from IPython.display import Markdown, display

        display(Markdown(self.markdown()))
