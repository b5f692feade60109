"""The course's registry of claims, ``build/claims/registry.json``: every act's rows, as its
notebook last recorded them, read by the synthesis act, the README and the site."""

from __future__ import annotations

import json
import os

from ...paths import locked, results_dir
from ..acts import ACT_NUMBERS
from .rule import SETTLED


def registry_path():
    return results_dir("claims") / "registry.json"


def load_registry(path=None) -> dict:
    """The registry as ``{act (str): {"act", "title", "claims": [...]}}``; empty if nothing has run."""
    path = registry_path() if path is None else path
    if not path.exists():
        return {}
    return json.loads(path.read_text())


def save_act(act, title: str, rows: list[dict]):
    """Write one act's rows (dicts of :class:`~crawlerlib.course.claims.table.Claim`) into the registry,
    replacing its earlier rows; returns the registry's path. Acts that save at the same time (notebooks run
    side by side) take turns, so none loses another's rows."""
    path = registry_path()
    with locked(path.parent):
        registry = load_registry()
        registry[str(act)] = {"act": act, "title": title, "claims": rows}
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(dict(sorted(registry.items(), key=lambda kv: _act_order(kv[0]))), indent=2,
                                  ensure_ascii=False))
        tmp.replace(path)
    return path


def _act_order(key: str):
    return (0, int(key)) if key.isdigit() else (1, key)


def all_claims(path=None) -> list[dict]:
    """Every recorded claim row, in act order, each with its ``act`` and the act's ``title``."""
    rows = []
    for entry in load_registry(path).values():
        rows += [dict(claim, act=entry["act"], title=entry["title"]) for claim in entry["claims"]]
    return rows


def missing_acts(expected=ACT_NUMBERS) -> list:
    """Acts that have not recorded their claims yet."""
    recorded = set(load_registry())
    return [act for act in expected if str(act) not in recorded]


def verdict_counts(path=None) -> dict:
    """How many recorded claims have each verdict (every "settled in act N" counted together)."""
    counts: dict = {}
    for r in all_claims(path):
        key = "settled later" if r["verdict"].startswith(SETTLED) else r["verdict"]
        counts[key] = counts.get(key, 0) + 1
    return counts


def compare(first: dict, second: dict) -> list[tuple[str, str, str]]:
    """Rows whose verdict differs between two registries: ``[(claim ID, first, second)]``."""
    def verdicts(registry):
        return {c["claim_id"]: c["verdict"] for entry in registry.values() for c in entry["claims"]}
    a, b = verdicts(first), verdicts(second)
    return [(cid, a.get(cid, "missing"), b.get(cid, "missing")) for cid in sorted(set(a) | set(b), key=claim_order)
            if a.get(cid) != b.get(cid)]


def audit(path=None) -> list[str]:
    """What is wrong with the recorded rows under today's verdict rule, one line each (empty when nothing is).

    Each measured row's verdict is recomputed from its stored parts (so a part within
    :data:`~crawlerlib.course.claims.rule.MARGIN` of an edge cannot decide it, even in a registry written by
    other code or an older rule); every row quotes the study or says it is the course's own reading; an
    inconclusive row says what would settle it.
    """
    from .rule import INCONCLUSIVE, Part, combine

    problems = []
    for row in all_claims(path):
        cid = row["claim_id"]
        if row.get("parts"):
            parts = [Part(**p) for p in row["parts"]]
            if combine(parts) != row["verdict"]:
                problems.append(f"{cid}: recorded '{row['verdict']}', the rule gives '{combine(parts)}' from "
                                + "; ".join(p.describe() for p in parts))
        if not row.get("quote", "").strip() and not row.get("course_reading", False):
            problems.append(f"{cid}: neither quotes the study nor says it is the course's own reading")
        if row["verdict"] == INCONCLUSIVE and not row.get("settle", "").strip():
            problems.append(f"{cid}: inconclusive, and nothing says what would settle it")
    return problems


def claim_order(cid: str):
    head, _, tail = cid.partition(".")
    return (head[1:].isdigit() and int(head[1:]) or 99, head, int(tail) if tail.isdigit() else 0)
