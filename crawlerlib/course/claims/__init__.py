"""Claim checks: the study's reported value beside the course's measurement, and one verdict rule.

Every claim is an experiment. The parts of a claim and the rule that turns them into a verdict
are in :mod:`.rule`; an act's table is a :class:`ClaimCheck` (:mod:`.table`); the course's
registry of every act's rows is :mod:`.registry`; :mod:`.markdown` renders the tables.

========================  =============================================================
``holds``                 the whole interval lies inside the band
``does not hold``         the whole interval lies outside the band
``inconclusive``          the interval reaches both inside and outside the band
``partly holds``          the claim has parts; at least one holds and one does not
``by construction``       true by definition of the model; shown, not counted as evidence
``settled in act N``      a claim an earlier act cannot yet test
========================  =============================================================

In a notebook::

    check = ClaimCheck(act=3, title="First contact")
    check.add("C3.1", "...", "0.38", claims.near("max_v", max_v, 0.38, rel=0.2), setup="...")
    check.save()                       # build/claims/registry.json
    check.show()                       # the table
    check.expect({"C3.1": "holds"})    # if a verdict changes: fails in the build and CI (CRAWLERLIB_STRICT=1),
                                       # shows the deciding measurement in a person's JupyterLab
"""

from . import markdown
from .markdown import margin_text, registry_table, vocabulary_table
from .registry import all_claims, compare, load_registry, missing_acts, registry_path, verdict_counts
from .registry import audit as audit_registry
from .rule import (
    BY_CONSTRUCTION,
    FAILS,
    HOLDS,
    INCONCLUSIVE,
    MARGIN,
    PARTLY,
    RULE,
    VERDICTS,
    Part,
    at_least,
    at_most,
    between,
    combine,
    is_decided,
    is_verdict,
    near,
    settled_in,
    within,
)
from .table import STRICT, Claim, ClaimCheck, strict

__all__ = [
    "BY_CONSTRUCTION", "FAILS", "HOLDS", "INCONCLUSIVE", "MARGIN", "PARTLY", "RULE", "STRICT", "VERDICTS",
    "Claim", "ClaimCheck", "Part",
    "all_claims", "at_least", "audit_registry", "at_most", "between", "combine", "compare", "is_decided", "is_verdict", "load_registry",
    "margin_text", "markdown", "missing_acts", "near", "registry_path", "registry_table", "settled_in", "strict",
    "verdict_counts", "vocabulary_table", "within",
]
