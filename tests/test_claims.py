"""The one verdict rule of crawlerlib.course.claims: its laws, its vocabulary, the registry."""

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from crawlerlib import stats
from crawlerlib.course import claims
from crawlerlib.course.claims import BY_CONSTRUCTION, FAILS, HOLDS, INCONCLUSIVE, PARTLY

finite = st.floats(-1e6, 1e6, allow_nan=False)


@given(finite, finite, finite, finite)
def test_a_part_reaches_every_outcome_by_where_its_interval_lies(a, b, c, d):
    low, high = sorted((a, b))
    band_low, band_high = sorted((c, d))
    part = claims.between("x", ((low + high) / 2, low, high), band_low, band_high)
    inside = band_low <= low and high <= band_high
    outside = high < band_low or low > band_high
    width = high - low
    gap = min(max(low - e, e - high) for e in (band_low, band_high))  # from the nearest edge
    clear = width == 0 or gap >= claims.MARGIN * width
    assert part.verdict == (HOLDS if inside and clear else FAILS if outside and clear else INCONCLUSIVE)
    assert part.too_close == ((inside or outside) and not clear)


def test_the_margin_is_the_distance_from_the_nearest_edge_in_widths_of_the_interval():
    assert claims.at_least("x", (1.0, 0.6, 1.4), 0.4).margin == pytest.approx(0.25)  # 0.2 of a width 0.8
    assert claims.at_least("x", (1.0, 0.6, 1.4), 0.38).verdict == HOLDS  # 0.275 widths: clear
    close = claims.at_least("x", (1.0, 0.5, 1.5), 0.4)  # 0.1 of a width 1.0: inside, too close to call
    assert close.margin == pytest.approx(0.1) and close.too_close and close.verdict == INCONCLUSIVE
    assert claims.at_most("x", (1.0, 0.5, 1.5), 0.45).verdict == INCONCLUSIVE  # outside by 0.05 widths
    assert claims.at_most("x", (1.0, 0.5, 1.5), 0.2).verdict == FAILS  # outside by 0.3 widths
    straddles = claims.near("x", (1.0, 0.5, 1.5), 1.0, tol=0.2)
    assert straddles.margin < 0 and not straddles.too_close and straddles.verdict == INCONCLUSIVE
    assert claims.between("n", 16, 16, 16).margin == math.inf and claims.between("n", 16, 16, 16).verdict == HOLDS
    assert "margin 0.10 w" in close.describe() and "too close to call" in close.describe()


def test_all_three_outcomes_of_a_part():
    assert claims.near("v", 0.40, 0.38, rel=0.1).verdict == HOLDS
    assert claims.near("v", 0.06, 0.38, rel=0.2).verdict == FAILS
    assert claims.near("v", (0.40, 0.30, 0.50), 0.38, rel=0.1).verdict == INCONCLUSIVE
    assert claims.at_most("d", (-0.1, -0.2, -0.05), 0).verdict == HOLDS
    assert claims.at_least("d", (-0.1, -0.2, -0.05), 0).verdict == FAILS


def test_per_seed_values_get_a_bootstrap_interval_of_their_median():
    values = np.array([0.40, 0.41, 0.42, 0.39, 0.43, 0.40, 0.41])
    part = claims.near("max_v", values, 0.41, tol=0.05)
    assert part.estimate == pytest.approx(np.median(values)) and part.low < part.estimate < part.high
    assert part.verdict == HOLDS
    spread = claims.near("max_v", [0.1, 0.9, 0.4, 0.5, 0.3], 0.41, tol=0.05)
    assert spread.verdict == INCONCLUSIVE
    est, low, high = stats.bootstrap_interval(values, np.mean, seed=1)
    assert est == pytest.approx(values.mean()) and low <= est <= high


@given(st.lists(st.sampled_from([HOLDS, FAILS, INCONCLUSIVE]), min_size=1, max_size=5))
def test_combining_parts(verdicts):
    bands = {HOLDS: (-2, 4), FAILS: (5, 6), INCONCLUSIVE: (0.5, 1.5)}
    parts = [claims.between(f"p{k}", (1.0, 0.0, 2.0) if v != INCONCLUSIVE else (1.0, 0.0, 2.0), *bands[v])
             for k, v in enumerate(verdicts)]
    assert [p.verdict for p in parts] == verdicts
    got = claims.combine(parts)
    if all(v == HOLDS for v in verdicts):
        assert got == HOLDS
    elif HOLDS in verdicts and FAILS in verdicts:
        assert got == PARTLY
    elif FAILS in verdicts:
        assert got == FAILS
    else:
        assert got == INCONCLUSIVE


def test_partly_holds_names_its_parts_and_rows_carry_setup_and_criterion(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    check = claims.ClaimCheck(act=3, title="First contact")
    row = check.add("C3.1", "two parts", "0.38 and 30k", [claims.near("peak", 0.38, 0.38, rel=0.1),
                                                          claims.near("budget", 60_000, 30_000, rel=0.2)],
                    setup="100k steps, 10 seeds", quote="peak ≈0.38 after 30k")
    assert row.verdict == PARTLY and "Holds: peak" in row.note and "Does not: budget" in row.note
    assert "within ±10 % of 0.38" in row.criterion and row.setup == "100k steps, 10 seeds"
    check.by_construction("C3.2", "1872 states", "1872", "1872", holds=True, setup="the default crawler", quote="1,872 states")
    check.settled("C1.2", "R-MAX", "100 %", 14, quote="R-MAX reaches 100 %")
    md = check.markdown()
    assert "⚠️ partly holds" in md and "setup: 100k steps" in md and "settled in act 14" in md
    assert "the study: “peak ≈0.38 after 30k”" in md and "margin: exact" in md
    saved = json.loads(check.save().read_text())
    assert [c["verdict"] for c in saved["3"]["claims"]] == [PARTLY, BY_CONSTRUCTION, "settled in act 14"]
    assert all(claims.is_verdict(c["verdict"]) for c in saved["3"]["claims"])
    other = claims.ClaimCheck(act=11, title="The reckoning")
    other.add("C11.5", "16-step cycle", "16", claims.between("length", 16, 16, 16), setup="exact", quote="a 16-step cycle")
    other.save()
    check.save()  # saving an act again replaces its rows
    rows = claims.all_claims()
    assert [(r["act"], r["claim_id"]) for r in rows] == [(3, "C3.1"), (3, "C3.2"), (3, "C1.2"), (11, "C11.5")]
    table = claims.registry_table(expected=[3, 11, 15])
    assert table.count("| 3 | **C3") == 2 and "Not yet run:** act 15" in table
    assert claims.verdict_counts() == {PARTLY: 1, BY_CONSTRUCTION: 1, "settled later": 1, HOLDS: 1}


def test_expect_fails_with_the_deciding_measurement(monkeypatch):
    monkeypatch.setenv(claims.STRICT, "1")  # as the build, the test command and CI run
    check = claims.ClaimCheck(act=5, title="BO")
    check.add("C5.4", "BO is not better than the sweep", "0.34 vs 0.38",
              claims.at_most("BO − sweep", (0.1, 0.05, 0.15), 0.0), setup="50k", quote="not better than the sweep")
    check.expect({"C5.4": FAILS})
    with pytest.raises(AssertionError, match=r"C5.4: expected 'holds', computed 'does not hold' from BO − sweep: 0.1 \[0.05, 0.15\]"):
        check.expect({"C5.4": HOLDS})
    with pytest.raises(AssertionError, match="missing"):
        check.expect({})


def test_compare_lists_flipped_verdicts():
    a = {"1": {"claims": [{"claim_id": "C1.1", "verdict": HOLDS}, {"claim_id": "C1.2", "verdict": FAILS}]}}
    b = {"1": {"claims": [{"claim_id": "C1.1", "verdict": INCONCLUSIVE}, {"claim_id": "C1.2", "verdict": FAILS}]}}
    assert claims.compare(a, b) == [("C1.1", HOLDS, INCONCLUSIVE)]
    assert claims.compare(a, a) == []


def test_vocabulary_is_exactly_the_spec():
    assert set(claims.VERDICTS) == {HOLDS, PARTLY, FAILS, INCONCLUSIVE, BY_CONSTRUCTION, "settled in act N"}
    assert "inconclusive" in claims.vocabulary_table()


def test_bad_arguments_raise_value_error(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    with pytest.raises(ValueError, match="rel"):
        claims.near("x", 1.0, 1.0)
    with pytest.raises(ValueError, match="low"):
        claims.between("x", 1.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="high"):
        claims.between("x", 1.0, 0.0, math.nan)
    with pytest.raises(ValueError, match="measured"):
        claims.near("x", math.nan, 1.0, rel=0.1)
    with pytest.raises(ValueError, match="estimate"):
        claims.near("x", (1.0, 2.0, 3.0), 1.0, rel=0.1)
    check = claims.ClaimCheck(act=1, title="t")
    with pytest.raises(ValueError, match="setup"):
        check.add("C1.1", "c", 1, claims.at_least("x", 1.0, 0.0), setup="")
    with pytest.raises(ValueError, match="parts"):
        check.add("C1.1", "c", 1, ["holds"], setup="s")
    check.add("C1.1", "c", 1, claims.at_least("x", 1.0, 0.0), setup="s", quote="q")
    with pytest.raises(ValueError, match="claim_id"):
        check.add("C1.1", "c", 1, claims.at_least("x", 1.0, 0.0), setup="s", quote="q")
    with pytest.raises(AssertionError):
        check.by_construction("C1.2", "c", 1, 1, holds=False, setup="s", quote="q")
    with pytest.raises(ValueError, match="holds='False'"):  # a string is not a check that passed
        check.by_construction("C1.2", "c", 1, 1, holds="False", setup="s", quote="q")
    with pytest.raises(ValueError, match="act"):
        claims.settled_in(0)


finite = st.floats(-100, 100, allow_nan=False)


@given(estimate=finite, below=st.floats(0.01, 10), above=st.floats(0.01, 10), edge=finite, n=st.integers(1, 1000),
       upper=st.booleans())
def test_the_samples_a_part_needs_narrow_its_interval_just_enough_to_decide(estimate, below, above, edge, n, upper):
    """An interval narrowed as 1/√samples around the same estimate clears the edge by MARGIN at the number
    samples_to_decide gives, and not at one sample fewer."""
    bound = claims.at_most if upper else claims.at_least

    def part(scale):
        return bound("x", (estimate, estimate - below * scale, estimate + above * scale), edge)

    needed = part(1.0).samples_to_decide(n)
    if needed is None:  # on the edge, or so near that no budget would do
        assert estimate == edge or (below + above) / abs(estimate - edge) > math.sqrt(claims.rule.BEYOND_ANY_BUDGET / n) / 10
        return
    assert needed >= n and part(math.sqrt(n / needed)).margin >= claims.MARGIN * (1 - 1e-9)
    if needed > n:
        assert part(1.0).margin < claims.MARGIN and part(math.sqrt(n / (needed - 1))).margin < claims.MARGIN * (1 + 1e-9)


def test_samples_to_decide_refuses_a_sample_size_that_is_not_a_positive_integer():
    part = claims.at_least("x", (1.0, 0.5, 1.5), 0.9)
    for bad in (0, -3, 2.5, "10", None):
        with pytest.raises(ValueError, match="n="):
            part.samples_to_decide(bad)
    assert claims.at_least("x", 1.0, 0.9).samples_to_decide(7) == 7  # an exact number decides already
    assert claims.near("x", (1.2, 1.1, 1.3), 1.0, rel=0.25).nearest_edge == 1.25
    assert claims.at_least("x", (0.13, 0.09, 0.16), 0.1).nearest_edge == 0.1


SAVER = """
import os, sys
from crawlerlib.course.claims import registry
print("ready", flush=True)
sys.stdin.readline()
for round in range(40):
    registry.save_act(int(sys.argv[1]), "act", [{"claim_id": f"C{sys.argv[1]}.{round}"}])
"""


def test_acts_saving_at_once_lose_none_of_each_other_s_rows(tmp_path):
    """Notebooks run side by side (``notebooks.py run --jobs 2``) each read, change and replace the registry:
    without the lock, one act's save overwrote another's written a moment before."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "CRAWLERLIB_ROOT": str(tmp_path), "CRAWLERLIB_SEED_BASE": "0"}
    savers = [subprocess.Popen([sys.executable, "-c", SAVER, str(act)], env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               text=True) for act in range(1, 5)]
    for saver in savers:
        assert saver.stdout.readline().strip() == "ready"
    for saver in savers:
        saver.stdin.write("go\n")
        saver.stdin.flush()
    assert [saver.wait(60) for saver in savers] == [0] * 4
    registry = claims.load_registry(tmp_path / "build" / "claims" / "registry.json")
    assert sorted(registry) == ["1", "2", "3", "4"]
    assert [registry[str(act)]["claims"] for act in range(1, 5)] == [[{"claim_id": f"C{act}.39"}] for act in range(1, 5)]
    assert not list((tmp_path / "build" / "claims").glob("*.tmp"))


def test_a_second_seed_set_moves_seeds_and_outputs(tmp_path, monkeypatch):
    from crawlerlib import paths, seeds

    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    assert seeds(3) == range(0, 3) and claims.registry_path() == tmp_path / "build" / "claims" / "registry.json"
    monkeypatch.setenv("CRAWLERLIB_SEED_BASE", "1000")
    assert seeds(3) == range(1000, 1003) and seeds(2, start=100) == range(1100, 1102)
    assert claims.registry_path() == tmp_path / "build" / "seeds-1000" / "claims" / "registry.json"
    assert paths.figures_dir() == tmp_path / "build" / "seeds-1000" / "figures"
    monkeypatch.setenv("CRAWLERLIB_SEED_BASE", "minus one")
    with pytest.raises(ValueError, match="CRAWLERLIB_SEED_BASE"):
        seeds(3)


def test_outside_the_build_a_changed_verdict_is_shown_with_its_measurement_and_the_notebook_goes_on(monkeypatch, capsys):
    monkeypatch.delenv(claims.STRICT, raising=False)  # a person's JupyterLab
    check = claims.ClaimCheck(act=5, title="BO")
    check.add("C5.4", "BO is not better than the sweep", "0.34 vs 0.38",
              claims.at_most("BO − sweep", (0.1, 0.05, 0.15), 0.0), setup="50k", quote="not better than the sweep")
    assert check.expect({"C5.4": FAILS}) == [] and capsys.readouterr().out == ""
    changed = check.expect({"C5.4": HOLDS})  # no exception
    assert [c[:3] for c in changed] == [("C5.4", HOLDS, FAILS)]
    shown = capsys.readouterr().out
    assert "expected *holds*, computed *does not hold*" in shown and "BO − sweep: 0.1 [0.05, 0.15]" in shown
    with pytest.raises(AssertionError, match="missing"):  # a mistake in the notebook itself still fails at once
        check.expect({})
    monkeypatch.setenv(claims.STRICT, "0")
    assert not claims.strict()


def test_the_course_run_is_strict_and_a_run_on_another_seed_set_is_not(monkeypatch):
    from helpers import load_script

    notebooks = load_script("notebooks")
    monkeypatch.setattr(notebooks, "run", lambda names, jobs: 0)
    for base, strict in ((0, True), (10_000, False)):
        # setenv first, so that monkeypatch restores both afterwards (_run sets them in os.environ itself)
        monkeypatch.setenv(claims.STRICT, "0")
        monkeypatch.setenv("CRAWLERLIB_SEED_BASE", "0")
        notebooks._run(type("Args", (), {"seed_base": base, "names": [], "jobs": 2})())
        assert claims.strict() is strict


def test_a_row_quotes_the_study_or_says_it_is_the_courses_reading_and_an_inconclusive_row_says_what_would_settle_it(
        monkeypatch):
    monkeypatch.setenv(claims.STRICT, "1")
    check = claims.ClaimCheck(act=4, title="t")
    holds = claims.near("k", (0.6, 0.58, 0.62), 0.6, rel=0.2)
    with pytest.raises(ValueError, match="quote= must give the study's sentence"):
        check.add("C4.2", "k ≈ 0.6", "0.6", holds, setup="s")
    with pytest.raises(ValueError, match="quotes no sentence"):
        check.add("C4.2", "k ≈ 0.6", "0.6", holds, setup="s", quote="k ≈ 0.6", course_reading=True)
    mine = check.add("C4.9", "a stronger reading", "—", holds, setup="s", course_reading=True)
    assert mine.course_reading and "(the course's reading)" in check.markdown()
    unsure = claims.near("k", (0.6, 0.3, 0.9), 0.6, rel=0.2)
    with pytest.raises(ValueError, match="settle= must say what evidence would decide it"):
        check.add("C4.3", "k ≈ 0.6", "0.6", unsure, setup="s", quote="k ≈ 0.6")
    row = check.add("C4.3", "k ≈ 0.6", "0.6", unsure, setup="s", quote="k ≈ 0.6", settle="four times the seeds")
    assert row.verdict == INCONCLUSIVE and "to settle: four times the seeds" in check.markdown()
    monkeypatch.delenv(claims.STRICT)  # in a person's JupyterLab the lesson goes on, and the row says so
    row = check.add("C4.4", "k ≈ 0.6", "0.6", unsure, setup="s", quote="k ≈ 0.6")
    assert row.settle.startswith("not stated")
    assert check["C4.9"].margin == pytest.approx(2.5)  # 0.1 from the band's edges, an interval 0.04 wide


def test_flips_compares_the_main_run_with_every_other_seed_set(tmp_path, monkeypatch, capsys):
    from helpers import load_script

    notebooks = load_script("notebooks")
    monkeypatch.setattr(notebooks, "ROOT", tmp_path)

    def registry(path, verdicts):
        path.mkdir(parents=True)
        rows = [{"claim_id": cid, "verdict": v} for cid, v in verdicts.items()]
        (path / "registry.json").write_text(json.dumps({"3": {"act": 3, "title": "t", "claims": rows}}))

    registry(tmp_path / "build" / "claims", {"C3.1": HOLDS, "C3.2": FAILS})
    registry(tmp_path / "build" / "seeds-10000" / "claims", {"C3.1": HOLDS, "C3.2": FAILS})
    registry(tmp_path / "build" / "seeds-20000" / "claims", {"C3.1": HOLDS, "C3.2": INCONCLUSIVE})
    assert notebooks.flips([10000]) == 0 and "0 of 2 verdicts differ" in capsys.readouterr().out
    assert notebooks.flips([10000, 20000]) == 1
    out = capsys.readouterr().out
    assert "1 of 2 verdicts differ" in out and "C3.2: 0: does not hold  |  10000: does not hold  |  20000: inconclusive" in out
    with pytest.raises(SystemExit, match="30000"):
        notebooks.flips([30000])


def test_the_registry_audit_recomputes_each_verdict_and_finds_unquoted_and_unsettled_rows(tmp_path):
    close = claims.at_least("x", (1.0, 0.5, 1.5), 0.4)  # inside, but 0.1 widths from the edge: inconclusive
    clear = claims.at_least("x", (1.0, 0.9, 1.1), 0.4)
    rows = [
        {"claim_id": "C3.1", "verdict": HOLDS, "parts": [clear.__dict__], "quote": "the study's words"},
        {"claim_id": "C3.2", "verdict": HOLDS, "parts": [close.__dict__], "quote": "q"},  # an older rule's verdict
        {"claim_id": "C3.3", "verdict": HOLDS, "parts": [clear.__dict__]},  # no quote, not the course's
        {"claim_id": "C3.4", "verdict": INCONCLUSIVE, "parts": [close.__dict__], "quote": "q"},  # nothing settles it
        {"claim_id": "C3.5", "verdict": INCONCLUSIVE, "parts": [close.__dict__], "course_reading": True, "settle": "more"},
    ]
    path = tmp_path / "registry.json"
    path.write_text(json.dumps({"3": {"act": 3, "title": "t", "claims": rows}}))
    problems = claims.audit_registry(path)
    assert [p.split(":")[0] for p in problems] == ["C3.2", "C3.3", "C3.4"], problems
    assert "the rule gives 'inconclusive'" in problems[0] and "too close to call" in problems[0]
