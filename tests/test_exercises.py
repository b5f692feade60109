"""The exercises' checks can be trusted: for every exercise, the instructor edition's solution
passes, the student edition's stub fails with "not yet", and typical mistakes fail with the
diagnosis that names them; nothing an answer returns or does makes a check raise, hang or print
twice (a property test over every checker). The student edition holds no solution code.
"""

from __future__ import annotations

import _thread
import math
import re
import threading
import time
from pathlib import Path

import jupytext
import numpy as np
import pytest
from helpers import NOTEBOOKS, load_script
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crawlerlib import physics, planning
from crawlerlib.course import exercises
from crawlerlib.course.exercises import MESSAGE_LIMIT

ROOT = Path(__file__).resolve().parents[1]
CHECK = re.compile(r'exercises\.check\("(A?[\d.]+)",\s*(\w+)\)')


def _student_module():
    return load_script("student")


def _exercise_cells():
    """{exercise id: (solution source, function name, earlier solutions of its notebook)} from the tagged cells.

    A later exercise may use an earlier one's function (9.2 uses 9.1's), as in the notebook."""
    found = {}
    for source in NOTEBOOKS:
        cells, earlier = jupytext.read(source).cells, []
        for k, cell in enumerate(cells):
            if "check" in cell.metadata.get("tags", []):
                exercise, name = CHECK.search(cell.source).groups()
                solution = next(c for c in reversed(cells[:k]) if "exercise" in c.metadata.get("tags", []))
                found[exercise] = (solution.source, name, "\n\n".join(earlier))
                earlier.append(solution.source)
    return found


CELLS = _exercise_cells()


def _function(source: str, name: str, earlier: str = ""):
    namespace = {"np": np, "physics": physics}
    exec(compile(earlier + "\n\n" + source, f"<exercise {name}>", "exec"), namespace)
    return namespace[name]


def _solution(exercise):
    solution, name, earlier = CELLS[exercise]
    return _function(solution, name, earlier)


def test_every_registered_exercise_is_in_a_notebook_and_tagged():
    assert set(CELLS) == set(exercises.EXERCISES)
    for solution, _, _ in CELLS.values():
        assert "# BEGIN SOLUTION" in solution and "# END SOLUTION" in solution


@pytest.mark.parametrize("exercise", sorted(CELLS))
def test_the_declared_signature_is_the_scaffolds(exercise):
    solution, name, _ = CELLS[exercise]
    scaffold = re.search(rf"^def ({name}\(.*?\)):", solution, re.M).group(1)
    assert exercises.EXERCISES[exercise].signature == scaffold


@pytest.mark.parametrize("exercise", sorted(CELLS))
def test_the_solution_passes_and_the_stub_does_not(exercise, capsys):
    solution, name, earlier = CELLS[exercise]
    assert exercises.check(exercise, _function(solution, name, earlier)).passed
    assert capsys.readouterr().out.startswith("✓")
    stub = _function(_student_module().strip_solutions(solution), name, earlier)
    result = exercises.check(exercise, stub)
    assert not result.passed and "not yet" in result.message
    assert capsys.readouterr().out.startswith("✗")


def test_every_library_answer_named_by_an_exercise_exists():
    from crawlerlib.course.exercises.base import resolve

    for spec in exercises.EXERCISES.values():
        for name in spec.answer_in:
            assert resolve(name) is not None, (spec.id, name)


# ---------------------------------------------------------------- typical mistakes, each named

def _wrong_displacement(theta0, phi0, theta1, phi1):  # forgets the lift-off case
    x0, y0 = physics.tip_position(theta0, phi0)
    x1, y1 = physics.tip_position(theta1, phi1)
    if y1 < 0 and y0 <= 0:
        return float(np.hypot(x0, y0) - np.hypot(x1, y1))
    if y1 < 0:
        return float(x0 - y0 * (x1 - x0) / (y1 - y0) - np.hypot(x1, y1))
    return 0.0


def _no_gamma(Q, s, a, r, s_next, alpha, gamma):
    Q[s, a] += alpha * (r + Q[s_next].max() - Q[s, a])
    return Q


def _whole_row(Q, s, a, r, s_next, alpha, gamma):  # today's false pass: every action of s moves
    Q[s] += alpha * (r + gamma * Q[s_next].max() - Q[s])
    return Q


def _zero_table(Q, s, a, r, s_next, alpha, gamma):  # today's false pass: a new table, right only at (s, a)
    new = np.zeros_like(Q)
    new[s, a] = Q[s, a] + alpha * (r + gamma * Q[s_next].max() - Q[s, a])
    return new


def _only_the_value(Q, s, a, r, s_next, alpha, gamma):
    return Q[s, a] + alpha * (r + gamma * Q[s_next].max() - Q[s, a])


def _in_place_without_return(Q, s, a, r, s_next, alpha, gamma):
    Q[s, a] += alpha * (r + gamma * Q[s_next].max() - Q[s, a])


def _lowest_index(q, epsilon):
    q = np.asarray(q, dtype=float)
    return epsilon / q.size + (1 - epsilon) * (np.arange(q.size) == np.argmax(q))


def _returns_q(T, R, gamma, tol):
    V = np.zeros(T.shape[0])
    for _ in range(10_000):
        V_new = (R + gamma * V[T]).max(axis=1)
        if np.abs(V_new - V).max() < tol:
            break
        V = V_new
    return R + gamma * V[T]


def _mean_over_actions(T, R, gamma, tol):
    V = np.zeros(T.shape[0])
    while True:
        V_new = (R + gamma * V[T]).mean(axis=1)
        if np.abs(V_new - V).max() < tol:
            return V_new
        V = V_new


def _window_start(rewards, v_star):
    sums = np.convolve(rewards, np.ones(1000), mode="valid")
    hit = np.flatnonzero(sums / 1000 >= 0.85 * v_star)
    return int(hit[0]) if hit.size else None


def _cumulative_mean_t85(rewards, v_star):
    means = np.cumsum(rewards) / np.arange(1, len(rewards) + 1)
    hit = np.flatnonzero(means >= 0.85 * v_star)
    return int(hit[0]) + 1 if hit.size else None


def _one_lap(rewards, gamma):
    return float(np.sum(gamma ** np.arange(len(rewards)) * np.asarray(rewards, dtype=float)))


def _ucb(bonus):
    def choose(q, n, t, c):
        untried = np.flatnonzero(n == 0)
        return int(untried[0]) if untried.size else int(np.argmax(q + c * bonus(t, n)))
    return choose


def _no_slip(T, R, V, s, a, p, gamma):
    return R[s, a] + gamma * V[T[s, a]]


def _score_without_normaliser(theta, phi_s, a):
    return np.outer(phi_s, np.eye(theta.shape[1])[a])


def _score_transposed(theta, phi_s, a):
    z = phi_s @ theta
    p = np.exp(z - z.max()) / np.exp(z - z.max()).sum()
    return np.outer(np.eye(theta.shape[1])[a] - p, phi_s)


def _next_state_unclipped(s, d_arm, d_hand, n_arm, n_hand):
    i, j = divmod(s, n_hand)
    return int(np.rint(i + d_arm)) * n_hand + int(np.rint(j + d_hand))


def _next_state_floor(s, d_arm, d_hand, n_arm, n_hand):
    i, j = divmod(s, n_hand)
    return min(max(int(i + d_arm), 0), n_arm - 1) * n_hand + min(max(int(j + d_hand), 0), n_hand - 1)


def _linear_fit(B, y):
    b, a = np.polyfit(np.log(B), np.log(y), 1)
    return float(b), float(np.exp(a))  # swapped


def _swapped_roles(scores, quantile):
    order = np.argsort(scores)[::-1]
    k = max(1, int(round(quantile * len(scores))))
    return order[:k].tolist(), order[-k:].tolist()


def _the_scores_themselves(scores, quantile):  # the "got [0] and [0]"
    ranked = sorted(scores)
    k = max(1, int(round(quantile * len(scores))))
    return ranked[:k], ranked[-k:]


def _sorts_in_place(scores, quantile):
    scores.sort()
    return [0, 1], [6, 7]


def _cliff_index(decays, velocity, threshold):
    above = np.flatnonzero(np.asarray(velocity) >= threshold)
    return int(above[0]) if above.size else None


def _cliff_strict(decays, velocity, threshold):
    above = np.flatnonzero(np.asarray(velocity) > threshold)
    return int(decays[above[0]]) if above.size else None


def _dyna_wrong_state(Q, model_next, model_reward, s, a, alpha, gamma):
    Q[s, a] += alpha * (model_reward[s, a] + gamma * Q[s].max() - Q[s, a])
    return Q


def _dyna_whole_row(Q, model_next, model_reward, s, a, alpha, gamma):
    Q[s] += alpha * (model_reward[s, a] + gamma * Q[model_next[s, a]].max() - Q[s])
    return Q


def _max_over_states(T, R, gamma, tol):  # the max over axis 0: V gets one entry per action
    V = np.zeros(T.shape[0])
    for _ in range(1000):
        V_new = (R + gamma * V[T]).max(axis=0)
        if np.abs(V_new[:len(V)] - V[:len(V_new)]).max() < tol:
            return V_new
        V = V_new
    return V


def _best_walk(T, R):
    n = T.shape[0]
    D = np.zeros(n)
    for _ in range(n):
        new = np.full(n, -np.inf)
        for u in range(n):
            for a in range(T.shape[1]):
                new[T[u, a]] = max(new[T[u, a]], D[u] + R[u, a])
        D = new
    return float(D[np.isfinite(D)].max() / n)


def _arithmetic_bisection(low, high, ratio):
    probes = 0
    while high / low > ratio:
        low, probes = (low + high) / 2, probes + 1
    return probes


def _karp_without_minus_infinity(T, R):
    """Karp in NumPy with no care for −∞ entries (a state no walk of k steps reaches)."""
    n = T.shape[0]
    D = np.full((n + 1, n), -np.inf)
    D[0] = 0.0
    for k in range(1, n + 1):
        for u in range(n):
            for a in range(T.shape[1]):
                D[k, T[u, a]] = max(D[k, T[u, a]], D[k - 1, u] + R[u, a])
    with np.errstate(invalid="ignore"):
        return float(np.max(np.min((D[n][None, :] - D[:n]) / (n - np.arange(n))[:, None], axis=0)))


def _karp_variant(T, R, skip_zero=False, steps_short=0, stop_early=False):
    """A student's Karp with an off-by-one: k from 1, walks of n − 1 steps in place of n, or k only to n − 2."""
    n = T.shape[0]
    last = n - steps_short
    D = [np.zeros(n)]
    for _ in range(n):
        new = np.full(n, -np.inf)
        for u in range(n):
            for a in range(T.shape[1]):
                new[T[u, a]] = max(new[T[u, a]], D[-1][u] + R[u, a])
        D.append(new)
    candidates = [min([(D[last][v] - D[k][v]) / (last - k) for k in range(int(skip_zero), last - int(stop_early))
                       if np.isfinite(D[k][v])] or [np.inf])
                  for v in range(n) if np.isfinite(D[last][v])]
    return float(max(candidates))


def _median_dropping_never(values):
    kept = [v for v in values if v is not None]
    return float(np.median(kept)) if kept else None


def _full_window_of_gait(explore_steps):
    return explore_steps + 1000


def _median_infinite(values):
    return float(np.median([np.inf if v is None else v for v in values]))


def _preferred_by(score):
    return lambda a, b, gamma: "a" if score(a, gamma) >= score(b, gamma) else "b"


def _median_count(q, n, exactly=False, ways=True):
    """A2.2's sum, with its typical mistakes: only k = (n + 1)/2, or without the C(n, k) ways."""
    from math import comb

    ks = [(n + 1) // 2] if exactly else range((n + 1) // 2, n + 1)
    return sum((comb(n, k) if ways else 1) * q ** k * (1 - q) ** (n - k) for k in ks)


MISTAKES = {
    "1.1": [(lambda r, d: (lambda hit: int(hit[0]) if hit.size else None)(np.flatnonzero(np.cumsum(r) >= d)), "off by one"),
            (lambda r, d: (lambda hit: int(hit[0]) + 1 if hit.size else None)(np.flatnonzero(np.cumsum(np.abs(r)) >= d)),
             "sizes |Δx|"),
            (lambda r, d: (lambda hit: int(hit[0]) + 1 if hit.size else None)(np.flatnonzero(np.cumsum(r) > d)), "(≥, not >)"),
            (lambda r, d: (lambda hit: int(hit[0]) + 1 if hit.size else -1)(np.flatnonzero(np.cumsum(r) >= d)), "expected None")],
    "2.1": [(_wrong_displacement, "lifting off"),
            (lambda *m: -_solution("2.1")(*m), "the sign is flipped")],
    "2.2": [(lambda i, j, n_arm, n_hand: j * n_arm + i, "the hand fastest"),
            (lambda i, j, n_arm, n_hand: i * n_arm + j, "multiplied by n_arm")],
    "3.1": [(_no_gamma, "γ is missing"), (_whole_row, "the other actions of state s changed too"),
            (_zero_table, "every other entry of the table is 0"), (_only_the_value, "only the new value of Q(s, a)"),
            (_in_place_without_return, "returned None: end it with `return Q`")],
    "3.3": [(_lowest_index, "tied actions must share it"),
            (lambda q, e: int(np.argmax(q)), "you returned one action"),
            (lambda q, e: (1 - e) / q.size + e * (q == q.max()) / (q == q.max()).sum(), "ε and 1 − ε are swapped")],
    "4.1": [(lambda d, s: d[int(np.argmax(np.asarray(s).max(axis=1)))], "single best run"),
            (lambda d, s: d[int(np.argmax(np.asarray(s).mean(axis=0)))], "averaged over the configurations (axis=0)"),
            (lambda d, s: d[int(np.argmax(np.median(s, axis=1)))], "best median"),
            (lambda d, s: int(np.argmax(np.asarray(s).mean(axis=1))), "you returned an index")],
    "5.1": [(lambda m, s, b: (m - b) * 0.5 * (1 + __import__("math").erf((m - b) / s / 2 ** 0.5)), "σ·φ(z) term is missing"),
            (lambda m, s, b: _solution("5.1")(b, s, m), "EI for minimisation")],
    "6.1": [(_swapped_roles, "swapped"), (_the_scores_themselves, "holds scores"),
            (_sorts_in_place, "changed its input `scores`")],
    "6.2": [(lambda g, f: g * f, "past 1"), (lambda g, f: (1 - g) * f, "perturbed horizon")],
    "6.3": [(lambda a, b: math.floor(math.log((1 - b) / (1 - a)) / math.log(0.8)), "rounded down"),
            (lambda a, b: math.ceil(math.log((1 - b) / (1 - a)) / math.log(0.8)), "not a negative count"),
            (lambda a, b: int(b > a), "perturbs γ itself"),
            (lambda a, b: max(0, math.ceil(math.log((1 - a) / (1 - b)) / math.log(0.8))), "swapped"),
            (lambda a, b: math.ceil(math.log((1 - b) / (1 - a)) / math.log(1.25)), "a negative count"),
            (lambda a, b: math.log((1 - b) / (1 - a)) / math.log(0.8), "(an int)")],
    "7.1": [(_cliff_index, "index of the decay"), (_cliff_strict, "(≥, not >)")],
    "7.2": [(lambda lo, hi, r: max(0, math.floor(math.log2(math.log(hi / lo) / math.log(r)))), "rounded down"),
            (lambda lo, hi, r: math.ceil(math.log2(math.log(hi / lo) / math.log(r))), "not a negative count"),
            (lambda lo, hi, r: max(0, math.ceil(math.log(hi / lo) / math.log(r))), "grid points a sweep needs"),
            (_arithmetic_bisection, "arithmetic midpoint")],
    "8.3": [(lambda a, b: a ** (1 / b), "solves B^b = a"), (lambda a, b: a ** (1 / (b - 1)), "sign is flipped"),
            (lambda a, b: math.log(a) / (1 - b), "returned log B"), (lambda a, b: a / (1 - b), "divides where")],
    "8.1": [(_linear_fit, "swapped"), (lambda B, y: tuple(np.polyfit(B, y, 1)), "log-log space")],
    "8.2": [(lambda B, t_inf, k: t_inf * k / (B + k), "swapped"), (lambda B, t_inf, k: B / (B + k), "T∞ is missing")],
    "9.1": [(_one_lap, "you summed one lap"), (lambda r, g: float(np.mean(r)) / (1 - g), "mean reward / (1 − γ)"),
            (lambda r, g: _one_lap(r, g) / (1 - g), "γ^L times the one before")],
    "9.2": [(_preferred_by(lambda r, g: np.mean(r)), "average reward per step"),
            (_preferred_by(lambda r, g: np.sum(r)), "what one lap pays in total"),  # the misdiagnosis
            (_preferred_by(_one_lap), "one discounted lap")],
    "10.1": [(lambda r, q, g: r + g * q.mean(axis=1), "takes the max"), (lambda r, q, g: r + g * q.max(axis=0), "axis=1"),
             (lambda r, q, g: r + g * q.max(), "whole batch")],
    "10.2": [(lambda d: np.asarray(d, dtype=float), "squared error"), (np.sign, "gradient of |δ| everywhere"),
             (lambda d: np.where(np.abs(d) <= 1, 0.5 * d ** 2, np.abs(d) - 0.5), "the loss itself")],
    "10.3": [(lambda b, t, c: b * c / t, "only with chance 1/capacity"), (lambda b, t, c: b * t, "not multiply"),
             (lambda b, t, c: c / t, "how many training steps"), (lambda b, t, c: b, "batch size alone"),
             (lambda b, t, c: b // t, "integer division"),
             (lambda b, t, c: c / t * (1 - (1 - 1 / c) ** b), "with replacement")],
    "11.1": [(_returns_q, "you returned Q"), (_mean_over_actions, "uniformly random policy"),  # the misdiagnosis
             (lambda T, R, g, tol: R.max(axis=1), "lost its γ V(T) term"),
             (_max_over_states, "the max over the actions, axis=1")],
    "11.2": [(lambda T, R: float(R.max()), "best single reward"), (_best_walk, "best n-step walk"),
             (lambda T, R: _karp_variant(T, R, skip_zero=True), "off-by-one in k"),
             (lambda T, R: _karp_variant(T, R, steps_short=1), "off-by-one in k"),
             (lambda T, R: _karp_variant(T, R, stop_early=True), "stopping before k = n − 1"),
             (_karp_without_minus_infinity, "got NaN")],
    "11.3": [(lambda: 1851, "costs more sweeps"), (lambda: 2051, "not the cost of a factor 10"),
             (lambda: 2080, "two factors of 10")],  # group c (issue 28)
    "12.1": [(_ucb(lambda t, n: np.sqrt(np.log10(t) / n)), "natural log"),
             (_ucb(lambda t, n: np.sqrt(np.log(t)) / n), "you divided √(ln t) by N"),  # today's false pass
             (lambda q, n, t, c: int(np.argmax(q + c * np.sqrt(np.log(t) / np.maximum(n, 1)))), "never tried must come first")],
    "12.2": [(lambda r, n, b, g, x: r + b / n + g * x, "not β/N"),
             (lambda r, n, b, g, x: r + g * (b / np.sqrt(n) + x), "outside the γ")],
    "12.3": [(lambda: 0.95, "sweep the state space"), (lambda: 0.01, "explores more than that")],  # group c (issue 28)
    "13.1": [(lambda k, r, s, V, rm, g: r + g * V[s] if k else rm, "forever"),
             (lambda k, r, s, V, rm, g: r + g * V[s] if k else g * rm / (1 - g), "the first step pays R_max too")],
    "13.2": [(_dyna_wrong_state, "model's"), (_dyna_whole_row, "the other actions of state s changed too")],
    "13.3": [(lambda: ("fewer", "never"), "learns more of the world"), (lambda: ("more", "sooner"), "unfinished")],  # group c
    "14.1": [(_window_start, "where the window *starts*"), (_cumulative_mean_t85, "mean of all the steps so far")],
    "14.2": [(_median_dropping_never, "dropped the runs"), (_median_infinite, "not infinity")],
    "14.3": [(lambda: 5, "line 5 is right"), (lambda: 9, "come from the model")],  # group c (issue 28)
    "15.1": [(lambda p: sorted(p, key=p.get), "upside down"), (lambda p: dict(p), "you returned a dict"),
             (lambda p: sorted(p), "alphabetically")],
    "15.2": [(lambda r, c: int(np.ceil(np.log(1 - c) / np.log(1 - r))), "two-sided"),  # group c (issue 28)
             (lambda r, c: int(np.ceil(3 / r)), "rule of three")],  # group c (issue 28)
    "A1.1": [(_no_slip, "you left out the slip"),
             (lambda T, R, V, s, a, p, g: (1 - p) * (R[s, a] + V[T[s, a]]) + p * (R[s, physics.SLIP_ACTION[a]]
                                                                            + V[T[s, physics.SLIP_ACTION[a]]]), "γ is missing")],
    "A2.1": [(_score_without_normaliser, "−π part is missing"), (_score_transposed, "transpose")],
    "A3.1": [(_next_state_unclipped, "clip each angle"), (_next_state_floor, "round to the nearest bucket")],
    "A1.2": [(lambda p, m: 1 - (1 - p) ** m, "at least one visit slipped"), (lambda p, m: 1 - p * m, "they do not add"),
             (lambda p, m: 1 - p, "that is one visit")],
    "A2.2": [(lambda q, n: q ** n, "all n escape"), (lambda q, n: _median_count(q, n, exactly=True), "exactly (n + 1)/2"),
             (lambda q, n: _median_count(q, n, ways=False), "C(n, k) ways")],
    "A3.2": [(lambda n, k: n / k, "no repeats"), (lambda n, k: (1 - 1 / k) ** n, "*never* tried")],
    "16.1": [(_full_window_of_gait, "85 % of it is enough")],
    "1.2": [(lambda: 90.0, "more steps did not help"), (lambda: 0.47, "a fraction")],  # group a (issue 28): act 1
    "2.3": [(lambda: 0.66, "share of *states*"), (lambda: 0.3, "fewer moves pay")],  # group a: act 2
    "3.2": [(lambda b: 0.6 * b * 0.525, "last 40 %"), (lambda b: b * 0.525, "reaches its floor at 60 %"),
            (lambda b: 0.3 * b, "you let ε fall to 0")],  # group a: act 3
    "4.2": [(lambda: 1.25, "proportional law"), (lambda: 65_000.0, "a decay in steps")],  # group a: act 4
    "5.2": [(lambda p: 0.5 <= p <= 1, "p > 1/2"), (lambda p: 0.5 < p < 1, "p ≤ 1, not p < 1")],  # group a: act 5
}
MISTAKE_CASES = [(e, k) for e in sorted(MISTAKES) for k in range(len(MISTAKES[e]))]


def test_every_exercise_has_typical_mistakes():
    assert set(MISTAKES) == set(exercises.EXERCISES)


@pytest.mark.parametrize("exercise, k", MISTAKE_CASES)
def test_a_typical_mistake_is_named(exercise, k):
    answer, diagnosis = MISTAKES[exercise][k]
    result = exercises.check(exercise, answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_an_update_equal_up_to_rounding_passes():
    def reordered(Q, s, a, r, s_next, alpha, gamma):  # (1 − α)Q + α·target: the same update, other roundings
        Q[s, a] = (1 - alpha) * Q[s, a] + alpha * (r + gamma * Q[s_next].max())
        return Q

    def copied(Q, s, a, r, s_next, alpha, gamma):  # a new table, the given one left alone
        new = Q.copy()
        new[s, a] += alpha * (r + gamma * Q[s_next].max() - Q[s, a])
        return new

    assert exercises.check("3.1", reordered).passed
    assert exercises.check("3.1", copied).passed


def test_expected_improvement_written_with_scipy_stats_passes():
    """The check computes Φ and φ from their formulas; an answer written with scipy.stats.norm is as right."""
    from scipy.stats import norm

    def with_scipy_stats(mean, std, best):
        z = (mean - best) / std
        return (mean - best) * norm.cdf(z) + std * norm.pdf(z)

    result = exercises.check("5.1", with_scipy_stats)
    assert result.passed, result.message


def test_an_answer_that_calls_the_librarys_own_answer_fails():
    def library_vi(T, R, gamma, tol):
        class Tables:
            pass
        tables = Tables()
        tables.T, tables.R, tables.start = T, R, 0
        tables.n_states, tables.n_actions = T.shape
        return planning.value_iteration(tables, gamma=gamma, tol=tol).V

    result = exercises.check("11.1", library_vi)
    assert not result.passed and "planning.value_iteration, the library's own answer" in result.message
    steps = exercises.check("1.1", lambda rewards, distance: planning.steps_to_distance(rewards, distance))
    assert not steps.passed and "the library's own answer" in steps.message


def test_a_wrong_signature_is_explained():
    result = exercises.check("3.1", lambda Q, s, a: Q)
    assert not result.passed and "q_update(Q, s, a, r, s_next, alpha, gamma)" in result.message


# ---------------------------------------------------------------- nothing an answer does breaks a check

class _Explosive:
    """A value every use of which raises ``error``."""

    def __init__(self, error):
        self.error = error

    def _boom(self, *args, **kwargs):
        raise self.error

    __eq__ = __ne__ = __lt__ = __gt__ = __le__ = __ge__ = __bool__ = __float__ = __int__ = __index__ = _boom
    __len__ = __iter__ = __getitem__ = __array__ = __repr__ = __str__ = __format__ = __hash__ = _boom
    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = __truediv__ = __abs__ = __neg__ = _boom


ERRORS = st.sampled_from([ValueError("bad"), TypeError("bad"), ZeroDivisionError(), IndexError(), MemoryError(),
                          RecursionError(), SystemExit(3), KeyboardInterrupt(), GeneratorExit(), StopIteration(),
                          BaseException("odd"), ValueError("x" * 100_000), AssertionError()])
HUGE = st.sampled_from([np.zeros(10 ** 6), list(range(10 ** 5)), "x" * 10 ** 6, np.zeros((700, 700)),
                        {k: k for k in range(10 ** 4)}, np.full(10 ** 5, np.nan)])
SCALARS = (st.none() | st.booleans() | st.integers(-10 ** 30, 10 ** 30) | st.floats(allow_nan=True, allow_infinity=True)
           | st.text(max_size=12) | st.binary(max_size=8) | st.complex_numbers() | st.just(Ellipsis)
           | st.sampled_from([np.nan, np.inf, -np.inf, np.float64(1.5), np.int64(3), np.bool_(True), np.array(2.0),
                              np.array([1, 2, 3]), np.array([True, False]), np.array(["a", "b"]), np.array([1.0, np.nan]),
                              np.empty((0, 4)), np.ones((6, 4)), np.ones(117), object(), int, np.float64]))
VALUES = st.recursive(SCALARS | HUGE | ERRORS.map(_Explosive),
                      lambda inner: st.lists(inner, max_size=4) | st.tuples(inner, inner)
                      | st.dictionaries(st.text(max_size=3), inner, max_size=3),
                      max_leaves=6)


def _returning(value):
    return lambda *args: value


def _raising(error):
    def answer(*args):
        raise error
    return answer


def _vandal(value):
    def answer(*args):  # scribbles over every array it is given, then returns garbage
        for arg in args:
            if isinstance(arg, np.ndarray) and arg.size and arg.dtype.kind == "f":
                arg[...] = np.nan
            elif isinstance(arg, (list, dict)):
                arg.clear()
        return value
    return answer


def _chatty(value):
    def answer(*args):
        print("debug " * 5_000)
        return value
    return answer


ANSWERS = (VALUES.map(_returning) | ERRORS.map(_raising) | VALUES.map(_vandal) | VALUES.map(_chatty)
           | st.sampled_from([lambda *args: args[0], lambda *args: args[-1], lambda: None, lambda x: x, print, len])
           | VALUES)  # not a function at all


@pytest.mark.parametrize("exercise", sorted(exercises.EXERCISES))
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                                                  HealthCheck.function_scoped_fixture])
@given(answer=ANSWERS)
def test_no_answer_breaks_a_check(exercise, answer, capsys):
    """Whatever an answer returns or does, the check reports ✗ once, with a capped message, and remembers it."""
    capsys.readouterr()
    result = exercises.check(exercise, answer)
    out = capsys.readouterr().out
    assert not result.passed and result.message.startswith(f"✗ Exercise {exercise} ")
    assert len(result.message) <= MESSAGE_LIMIT
    assert out.startswith(result.message) and out.count(f"Exercise {exercise} (") == 1
    assert len(out) < 3 * MESSAGE_LIMIT
    assert exercises.last(exercise) is result


def _loop(*args):
    while True:
        pass


def _stubborn(*args):  # swallows the first interruption and loops again
    try:
        while True:
            pass
    except BaseException:
        pass
    while True:
        pass


@pytest.mark.parametrize("answer", [_loop, _stubborn, lambda *args: time.sleep(60)])
def test_an_endless_answer_is_stopped_by_the_time_limit(answer, capsys):
    exercises.check("3.1", _solution("3.1"))
    assert exercises.last("3.1").passed
    result = exercises.check("3.1", answer, time_limit=0.5)
    assert not result.passed and "stopped after 0.5 s" in result.message
    assert not exercises.last("3.1").passed  # the earlier ✓ is gone


def test_the_time_limit_works_off_the_main_thread(capsys):
    results = []
    worker = threading.Thread(target=lambda: results.append(exercises.check("9.1", _loop, time_limit=0.5)))
    worker.start()
    worker.join(timeout=30)
    assert not worker.is_alive() and "stopped after 0.5 s" in results[0].message
    assert exercises.check("9.1", _solution("9.1")).passed  # and nothing is left pending in the main thread


def test_the_users_ctrl_c_stops_a_check_and_is_not_swallowed(capsys):
    exercises.check("10.2", _solution("10.2"))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        exercises.check("10.2", _loop, time_limit=20)
    timer.join()
    assert "interrupted (Ctrl-C)" in capsys.readouterr().out
    assert not exercises.last("10.2").passed
    assert exercises.check("10.2", _solution("10.2")).passed  # the check's handlers are restored


def test_an_answers_own_exit_or_interrupt_is_reported(capsys):
    for error, words in ((SystemExit(0), "sys.exit()"), (KeyboardInterrupt(), "raised KeyboardInterrupt itself")):
        result = exercises.check("6.2", _raising(error))
        assert not result.passed and words in result.message


def test_what_the_answer_prints_comes_after_the_verdict(capsys):
    def noisy(gamma, factor):
        print("trying", gamma)
        return 1 - (1 - gamma) * factor

    assert exercises.check("6.2", noisy).passed
    out = capsys.readouterr().out
    assert out.startswith("✓") and "Your function printed: trying 0.95" in out


def test_a_check_shows_its_message_once_in_jupyter(capsys):
    from IPython.core.formatters import DisplayFormatter

    result = exercises.check("6.2", None)
    assert capsys.readouterr().out.count("Exercise 6.2") == 1
    assert DisplayFormatter().format(result) == ({}, {})  # the cell's value adds nothing after the printed message
    assert capsys.readouterr().out == ""
    DisplayFormatter().format(result)  # shown again later (exercises.last("6.2") in a cell): the message
    assert capsys.readouterr().out.startswith("✗ Exercise 6.2")


def test_ready_checks_the_function_it_is_given(capsys):
    right, wrong = _solution("3.1"), _whole_row
    exercises.check("3.1", right)
    assert exercises.ready("3.1", right) and capsys.readouterr().out.count("✓") == 1  # not checked again
    assert not exercises.ready("3.1", wrong)        # a changed function is checked afresh, not trusted
    assert "✗ Exercise 3.1" in capsys.readouterr().out


def test_hints_are_there_on_request_and_unknown_ids_are_refused(capsys):
    for exercise in exercises.EXERCISES:
        assert exercises.hint(exercise) is None
        assert capsys.readouterr().out.startswith(f"Hint for exercise {exercise}")
    with pytest.raises(ValueError, match="exercise="):
        exercises.check("99.9", None)


# ---------------------------------------------------------------- the student edition

def test_the_student_edition_holds_no_solution_and_no_instructor_cell(tmp_path):
    student = _student_module()
    texts = []  # each notebook converted once: the edition is a pure function of its source
    for source in NOTEBOOKS:
        notebook = student.student_notebook(source)
        text = "\n".join(cell.source for cell in notebook.cells)
        assert "BEGIN SOLUTION" not in text and "END SOLUTION" not in text
        assert not any("instructor" in cell.metadata.get("tags", []) for cell in notebook.cells)
        texts.append(text)
    assert len(texts) >= 18


def test_the_student_run_executes_the_page_as_far_as_an_answer_reaches():
    import nbformat

    student = _student_module()

    def notebook(*cells):
        nb = nbformat.v4.new_notebook()
        for source, tags in cells:
            cell = nbformat.v4.new_code_cell(source)
            cell.metadata["tags"] = tags
            nb.cells.append(cell)
        return nb

    def run(*cells):
        reduced, through = student.runnable(notebook(*cells))
        return [c.source for c in reduced.cells], through

    setup = ("import numpy as np", [])
    exercise = ("def my_step(x):\n    ...", ["exercise"])
    check = ('exercises.check("3.1", my_step)', ["check"])
    heavy = ("train_for_an_hour()", [])
    assert run(setup, exercise, check, heavy) == ([setup[0], exercise[0], check[0]], 0)
    uses = ("curve = loop(my_step)", [])
    assert run(setup, exercise, check, uses) == ([setup[0], exercise[0], check[0], uses[0]], 4)
    # what a cell that used the answer computed reaches the cells that read it, and a module it calls stays clean
    plot = ("np.plot(curve)", [])
    later = ("late = np.mean(np.arange(3))", [])
    assert run(setup, exercise, uses, plot, heavy, later, check) == (
        [setup[0], exercise[0], uses[0], plot[0], check[0]], 4)
    # a comprehension's or a lambda's own variables are not the page's
    assert run(setup, exercise, ("xs = [my_step(k) for k in range(3)]", []), ("ks = [k for k in range(9)]", []),
               ("f = lambda xs: xs", []), check)[1] == 3
    assert run(setup, exercise, ("xs = [my_step(k) for k in range(3)]", []), ("total = sum(xs)", []), check)[1] == 4
    # a cell changed in place (an item set, a method called) by one that used the answer is reached too
    assert run(setup, exercise, ("rows = []", []), ("rows.append(my_step(1))", []), ("print(rows)", []), check)[1] == 5
    assert run(setup, exercise, ("%timeit my_step(1)", []), check)[1] == 3  # a magic line runs code too
    assert run(("%matplotlib inline\nimport numpy as np", []), exercise, check, heavy)[1] == 0
    # a check's kept result, and the exercises module where every check records one, reach later cells
    assert run(setup, exercise, ("result = exercises.check('3.1', my_step)", ["check"]), heavy, ("print(result)", []))[1] == 5
    assert run(setup, exercise, check, heavy, ('assert exercises.last("3.1").passed', []))[1] == 5
    assert run(setup, exercise, check, ("def broken(:", []))[1] == 4  # a cell that does not parse: the page runs to the end
    assert run(exercise, check) == ([exercise[0], check[0]], 0)  # an exercise as the first cell runs once
    reaching = {p.stem: student.runnable(student.student_notebook(p))[1] for p in NOTEBOOKS}
    assert reaching["03_first_contact"] > 0 and reaching["11_reckoning"] > 0  # their algorithm runs on the answer


def test_a_word_answer_is_read_without_regard_to_case_or_spaces():
    from crawlerlib.course.exercises.base import Wrong, choice

    assert choice(" More ", ("fewer", "same", "more")) == "more"
    assert choice("SOONER", ("sooner", "later")) == "sooner"
    with pytest.raises(Wrong, match="expected"):
        choice("mor", ("fewer", "same", "more"))
    with pytest.raises(Wrong):
        choice(1, ("1", "2"))  # a number is not the word
