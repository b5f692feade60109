"""The course's exercises: a checker per exercise that knows the right answer and, when an answer is
wrong, names the likely mistake.

In a notebook::

    from crawlerlib import exercises
    exercises.check("3.1", q_update)     # prints ✓ … or ✗ … with a diagnosis; never raises
    exercises.hint("3.1")                 # a hint, only when asked for

Each checker computes the ground truth independently of the student's code (the library, dynamic
programming, or a closed form) on its own test cases, and tries the answer on them. The first line
printed starts with ``✓`` when every case is right and with ``✗`` otherwise. An unfinished answer
(a function still returning ``None``, the student edition's stub) reports "not yet"; an answer
that raises reports the exception. :func:`last` returns the latest result of an exercise, which the
instructor edition asserts.

The exercises, by id (act.number): see :data:`EXERCISES`.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass

import numpy as np

from . import metrics, physics, planning
from .mdp import CrawlerMDP


@dataclass(frozen=True)
class Result:
    """The outcome of a check: ``passed`` and the message shown (its first line starts with ✓ or ✗)."""

    exercise: str
    passed: bool
    message: str

    def __str__(self) -> str:
        return self.message


@dataclass(frozen=True)
class Exercise:
    """An exercise: its id (``"act.number"``), title, the checker and a hint."""

    id: str
    title: str
    checker: object  # callable(answer) -> (passed, diagnosis)
    hint: str


class _Wrong(Exception):
    """Raised inside a checker to report a diagnosis."""


def _call(answer, *args, allow_none: bool = False):
    if answer is None:
        raise _Wrong("not yet: the answer is None (replace the `...` or `None` with your code)")
    if not callable(answer):
        raise _Wrong(f"expected a function, got {type(answer).__name__}")
    try:
        out = answer(*args)
    except Exception as error:  # the student's code failed: report it, do not raise
        last = traceback.format_exception_only(type(error), error)[-1].strip()
        raise _Wrong(f"your function raised {last}") from None
    if out is None and not allow_none:
        raise _Wrong(NOT_YET)
    return out


NOT_YET = "not yet: your function returned None (it still holds the `...` stub?)"


def _close(a, b, tol=1e-9) -> bool:
    try:
        return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=0, atol=tol))
    except (TypeError, ValueError):
        return False


# --- act 2: the four cases of the displacement ------------------------------------------------------

def _moves(n: int = 400, seed: int = 2):
    rng = np.random.default_rng(seed)
    th = rng.uniform(*physics.ARM_RANGE, (n, 2))
    ph = rng.uniform(*physics.HAND_RANGE, (n, 2))
    return th[:, 0], ph[:, 0], th[:, 1], ph[:, 1]


def _check_displacement(answer):
    th0, ph0, th1, ph1 = _moves()
    x0, y0 = physics.tip_position(th0, ph0)
    x1, y1 = physics.tip_position(th1, ph1)
    truth = physics.displacement(th0, ph0, th1, ph1)
    cases = {"on the ground throughout (y1 < 0, y0 ≤ 0)": (y1 < 0) & (y0 <= 0),
             "coming down (y1 < 0, y0 > 0)": (y1 < 0) & (y0 > 0),
             "in the air throughout (y1 ≥ 0, y0 ≥ 0)": (y1 >= 0) & (y0 >= 0),
             "lifting off (y1 ≥ 0, y0 < 0)": (y1 >= 0) & (y0 < 0)}
    wrong = []
    for k in range(len(th0)):
        got = _call(answer, float(th0[k]), float(ph0[k]), float(th1[k]), float(ph1[k]))
        if not _close(got, truth[k], 1e-7):
            wrong.append(k)
    if not wrong:
        return True, f"all {len(th0)} moves, across the four cases, give the right Δ"
    bad_cases = [name for name, mask in cases.items() if mask[wrong].any()]
    k = wrong[0]
    got = float(_call(answer, float(th0[k]), float(ph0[k]), float(th1[k]), float(ph1[k])))
    sign = " (the sign is flipped: Δ is d0 − d1 when the tip pushes back)" if _close(got, -truth[k], 1e-7) else ""
    return False, (f"{len(wrong)} of {len(th0)} moves are wrong, in the case(s): {'; '.join(bad_cases)}. "
                   f"For example θ0={th0[k]:.3f}, φ0={ph0[k]:.3f} → θ1={th1[k]:.3f}, φ1={ph1[k]:.3f}: "
                   f"expected {truth[k]:.4f}, got {got:.4f}{sign}")


# --- act 3: the Q-learning update ----------------------------------------------------------------

def _update_cases():
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.normal(size=(6, 4))
        yield Q, int(rng.integers(6)), int(rng.integers(4)), float(rng.normal()), int(rng.integers(6)), \
            float(rng.uniform(0.1, 1)), float(rng.uniform(0.5, 0.99))


def _check_q_update(answer):
    for Q, s, a, r, s2, alpha, gamma in _update_cases():
        truth = Q[s, a] + alpha * (r + gamma * Q[s2].max() - Q[s, a])
        got = _call(answer, Q.copy(), s, a, r, s2, alpha, gamma)
        got = np.asarray(got, dtype=float)
        value = float(got[s, a]) if got.ndim == 2 else float(got)
        if _close(value, truth):
            continue
        guesses = {"γ is missing from the target": Q[s, a] + alpha * (r + Q[s2].max() - Q[s, a]),
                   "the target uses Q(s', a) instead of max over a' of Q(s', a')": Q[s, a] + alpha * (r + gamma * Q[s2, a] - Q[s, a]),
                   "α is missing: the entry jumps to the target": r + gamma * Q[s2].max(),
                   "the error has its sign flipped": Q[s, a] - alpha * (r + gamma * Q[s2].max() - Q[s, a]),
                   "the target uses max over a' of Q(s, a'), the current state instead of the next":
                       Q[s, a] + alpha * (r + gamma * Q[s].max() - Q[s, a])}
        diagnosis = next((name for name, v in guesses.items() if _close(value, v)), None)
        return False, (f"Q(s, a) after the update should be {truth:.4f}, got {value:.4f}"
                       + (f": {diagnosis}" if diagnosis else ""))
    return True, "the update matches Q ← Q + α (r + γ max Q(s′, ·) − Q) on 20 random cases"


def _check_epsilon_greedy(answer):
    cases = [(np.array([1.0, 2.0, 0.5, 2.0]), 0.1), (np.array([0.0, 0.0, 0.0, 0.0]), 0.3),
             (np.array([3.0, 1.0, 2.0]), 0.0), (np.array([1.0, 5.0, 5.0, 5.0, -1.0]), 0.5), (np.array([2.0, 1.0]), 1.0)]
    for q, eps in cases:
        greedy = q == q.max()
        truth = eps / q.size + (1 - eps) * greedy / greedy.sum()
        got = np.asarray(_call(answer, q.copy(), eps), dtype=float)
        if got.shape != q.shape:
            return False, f"expected one probability per action, shape {q.shape}; got shape {got.shape}"
        if _close(got, truth):
            continue
        lowest = eps / q.size + (1 - eps) * (np.arange(q.size) == np.argmax(q))
        if _close(got, lowest):
            return False, (f"for q = {q.tolist()} the greedy mass goes to the lowest index only: ties must share it "
                           "(the course's agents break ties uniformly at random)")
        if not np.isclose(got.sum(), 1.0):
            return False, f"for q = {q.tolist()}, ε = {eps} the probabilities sum to {got.sum():.3f}, not 1"
        return False, f"for q = {q.tolist()}, ε = {eps}: expected {np.round(truth, 3).tolist()}, got {np.round(got, 3).tolist()}"
    return True, "ε-greedy probabilities right on 5 cases, ties included"


# --- act 11: value iteration ----------------------------------------------------------------------

def _check_value_iteration(answer):
    mdp = CrawlerMDP(9, 13)
    T, R = np.asarray(mdp.T), np.asarray(mdp.R)
    truth = planning.value_iteration(mdp, gamma=0.9, tol=1e-10).V
    got = np.asarray(_call(answer, T.copy(), R.copy(), 0.9, 1e-10), dtype=float)
    if got.shape == T.shape:
        if _close(got.max(axis=1), truth, 1e-6):
            return False, "you returned Q (one value per state and action); the exercise asks for V(s) = max_a Q(s, a)"
        return False, f"expected V of shape {truth.shape}, got Q-shaped {got.shape}"
    if got.shape != truth.shape:
        return False, f"expected V of shape {truth.shape}, got {got.shape}"
    if _close(got, truth, 1e-6):
        return True, "V matches the library's value iteration on the 9 × 13 crawler (γ = 0.9, max |ΔV| ≤ 1e-6)"
    no_gamma = planning.value_iteration(mdp, gamma=0.0, tol=1e-10).V
    if _close(got, no_gamma, 1e-6):
        return False, "your V equals the best one-step reward: the backup R + γ V(T) lost its γ V(T) term"
    return False, f"V differs from value iteration by up to {np.abs(got - truth).max():.4g} (did it converge to tol?)"


# --- act 14: t85 ----------------------------------------------------------------------------------

def _check_t85(answer):
    rng = np.random.default_rng(14)
    v_star = 0.9
    traces = [np.concatenate([rng.uniform(0, 0.2, 3000), rng.uniform(0.8, 1.0, 4000)]),
              rng.uniform(0, 0.3, 5000),
              np.concatenate([np.zeros(1500), np.full(2500, 0.95)])]
    answers = [_call(answer, trace.copy(), v_star, allow_none=True) for trace in traces]  # None is "never"
    if all(got is None for got in answers):
        raise _Wrong(NOT_YET)
    for trace, got in zip(traces, answers):
        truth = metrics.steps_to_fraction(trace, v_star)
        if isinstance(got, float) and np.isnan(got):
            got = None
        if got == truth or (got is not None and truth is not None and int(got) == truth):
            continue
        if truth is None:
            return False, f"this trace never reaches 85 % of v* in a 1000-step window: expected None, got {got}"
        if got is not None and int(got) == truth - 1:
            return False, f"off by one: expected step {truth}, got {got} (t counts steps from 1, the window ends at t)"
        if got is not None and int(got) == truth - 1000:
            return False, f"expected step {truth}, got {got}: that is where the window *starts*; t85 is where it ends"
        return False, f"expected t85 = {truth}, got {got}"
    return True, "t85 right on 3 traces, 'never' included"


# --- act 9: what γ prefers -------------------------------------------------------------------------

def _gait_value(rewards, gamma):
    rewards = np.asarray(rewards, dtype=float)
    return float(np.sum(gamma ** np.arange(len(rewards)) * rewards) / (1 - gamma ** len(rewards)))


GAITS = {"a short gait, paid at once": [2.0, 0.0], "a long gait, paid late": [0.0, 0.0, 0.0, 0.0, 0.0, 5.0],
         "an even gait": [0.4, 0.4, 0.4], "a gait with a backward step": [1.5, -0.5, 0.0, 0.6]}


def _check_gait_value(answer):
    for name, rewards in GAITS.items():
        for gamma in (0.5, 0.9, 0.95, 0.99):
            truth = _gait_value(rewards, gamma)
            got = _call(answer, list(rewards), gamma)
            if _close(got, truth, 1e-6 * max(1.0, abs(truth))):
                continue
            lap = float(np.sum(gamma ** np.arange(len(rewards)) * np.asarray(rewards)))
            flat = float(np.mean(rewards) / (1 - gamma))
            if _close(got, lap, 1e-6 * max(1.0, abs(lap))):
                return False, f"{name}, γ = {gamma}: you summed one lap ({lap:.4f}); the gait repeats forever ({truth:.4f})"
            if _close(got, flat, 1e-6 * max(1.0, abs(flat))):
                return False, (f"{name}, γ = {gamma}: you used the mean reward / (1 − γ) = {flat:.4f}: under discounting "
                               f"the order of the rewards matters ({truth:.4f})")
            return False, f"{name}, γ = {gamma}: expected {truth:.4f}, got {float(got):.4f}"
    return True, "V of a repeated gait, Σ γ^k r_k over one lap / (1 − γ^L), right for 4 gaits at 4 discounts"


#: gait a pays soon but averages less; gait b averages more but pays late: γ decides between them
EARLY, LATE = [1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 6.0]


def _check_preferred_gait(answer):
    short, long_ = EARLY, LATE
    for gamma in (0.5, 0.8, 0.9, 0.95, 0.99):
        truth = "a" if _gait_value(short, gamma) >= _gait_value(long_, gamma) else "b"
        got = _call(answer, list(short), list(long_), gamma)
        if got == truth:
            continue
        by_average = "a" if np.mean(short) >= np.mean(long_) else "b"
        if got == by_average:
            return False, (f"at γ = {gamma} you chose by the average reward per step (what Karp's v* ranks); "
                           "the discounted objective can prefer the other gait")
        return False, f"at γ = {gamma}: expected {truth!r}, got {got!r}"
    return True, "the preferred gait is right at 5 discounts: low γ prefers the reward that comes soon, high γ the faster gait"


# --- act 12: UCB1 and the count bonus ------------------------------------------------------------

def _check_ucb1(answer):
    cases = [(np.array([0.5, 0.2, 0.9]), np.array([3, 0, 5]), 8, 1.0),
             (np.array([0.5, 0.2, 0.9]), np.array([3, 2, 5]), 10, 1.0),
             (np.array([0.1, 0.6, 0.3, 0.2]), np.array([10, 40, 2, 8]), 60, 2.0),
             (np.array([1.0, 1.0]), np.array([4, 4]), 8, 0.0),
             (np.array([0.0, 1.0]), np.array([1, 10]), 100, 1.0)]  # ln t and log10 t choose differently here
    for q, n, t, c in cases:
        got = _call(answer, q.copy(), n.copy(), t, c)
        untried = np.flatnonzero(n == 0)
        if untried.size:
            if got in untried:
                continue
            return False, f"q = {q.tolist()}, N = {n.tolist()}: an untried action ({untried.tolist()}) must come first"
        score = q + c * np.sqrt(np.log(t) / n)
        best = np.flatnonzero(np.isclose(score, score.max()))
        if got in best:
            continue
        log10 = q + c * np.sqrt(np.log10(t) / n)
        if got in np.flatnonzero(np.isclose(log10, log10.max())):
            return False, f"q = {q.tolist()}, N = {n.tolist()}, t = {t}: UCB1's bonus uses the natural log, ln t"
        return False, f"q = {q.tolist()}, N = {n.tolist()}, t = {t}, c = {c}: expected one of {best.tolist()}, got {got}"
    return True, "UCB1's choice right on 4 cases: untried first, then argmax Q + c·√(ln t / N)"


def _check_count_bonus(answer):
    rng = np.random.default_rng(12)
    for _ in range(10):
        r, n, beta, gamma, nxt = float(rng.normal()), int(rng.integers(1, 50)), float(rng.uniform(0.1, 1)), 0.99, float(rng.normal())
        truth = r + beta / np.sqrt(n) + gamma * nxt
        got = _call(answer, r, n, beta, gamma, nxt)
        if _close(got, truth):
            continue
        if _close(got, r + beta / n + gamma * nxt):
            return False, f"N = {n}: the bonus is β/√N, not β/N (it must shrink slowly, like a confidence interval)"
        if _close(got, r + gamma * nxt):
            return False, "the bonus is missing from the target"
        return False, f"expected r + β/√N + γ·max Q(s′) = {truth:.4f}, got {float(got):.4f}"
    return True, "the count-bonus target r + β/√N(s,a) + γ max Q(s′, ·) is right on 10 cases"


# --- act 4: a seed-averaged optimum ---------------------------------------------------------------

#: decay × seed scores where the luckiest single run and the best average disagree
SWEEP_DECAYS = [5_000, 15_000, 30_000, 60_000]
SWEEP_SCORES = np.array([[0.01, 0.02, 0.01, 0.02, 0.00],
                         [0.05, 0.80, 0.02, 0.03, 0.04],   # one lucky seed
                         [0.30, 0.35, 0.32, 0.36, 0.31],   # the best on average
                         [0.20, 0.25, 0.22, 0.30, 0.28]])


def _check_best_decay(answer):
    truth = SWEEP_DECAYS[int(np.argmax(SWEEP_SCORES.mean(axis=1)))]
    got = _call(answer, list(SWEEP_DECAYS), SWEEP_SCORES.copy())
    if got == truth:
        return True, f"the seed-averaged optimum is decay {truth:,}: the lucky single run at 15,000 does not fool it"
    if got == SWEEP_DECAYS[int(np.argmax(SWEEP_SCORES.max(axis=1)))]:
        return False, "you picked the configuration of the single best run: average over seeds first, then take the argmax"
    if got in range(len(SWEEP_DECAYS)):
        return False, f"you returned an index ({got}); return the decay itself"
    return False, f"expected decay {truth:,}, got {got!r}"


# --- act 8: a power-law fit -----------------------------------------------------------------------

def _check_power_law(answer):
    B = np.array([10_000, 25_000, 50_000, 100_000, 250_000], dtype=float)
    y = 645 * B ** 0.39 * np.array([1.05, 0.97, 1.02, 0.96, 1.01])
    b, log_a = np.polyfit(np.log(B), np.log(y), 1)
    truth = (float(np.exp(log_a)), float(b))
    got = _call(answer, B.copy(), y.copy())
    try:
        a_got, b_got = (float(v) for v in got)
    except (TypeError, ValueError):
        return False, f"expected a pair (a, b), got {got!r}"
    if np.isclose(a_got, truth[0], rtol=1e-6) and np.isclose(b_got, truth[1], rtol=1e-6):
        return True, f"a = {truth[0]:.1f}, b = {truth[1]:.3f}: a least-squares line in log-log space"
    if np.isclose(a_got, truth[1], rtol=1e-6) and np.isclose(b_got, truth[0], rtol=1e-6):
        return False, "a and b are swapped: y = a·B^b, and the slope in log-log space is b"
    if np.isclose(a_got, log_a, rtol=1e-6):
        return False, f"you returned log a ({log_a:.3f}); a is its exponential, {truth[0]:.1f}"
    return False, f"expected (a, b) ≈ ({truth[0]:.1f}, {truth[1]:.3f}), got ({a_got:.4g}, {b_got:.4g}); fit log y = log a + b log B"


# --- act 10: the DQN's TD targets -----------------------------------------------------------------

def _check_td_targets(answer):
    rng = np.random.default_rng(10)
    rewards, q_next, gamma = rng.normal(size=8), rng.normal(size=(8, 4)), 0.99
    truth = rewards + gamma * q_next.max(axis=1)
    got = np.asarray(_call(answer, rewards.copy(), q_next.copy(), gamma), dtype=float)
    if got.shape != truth.shape:
        return False, f"expected one target per transition, shape {truth.shape}; got {got.shape} (max over the actions, axis 1)"
    if _close(got, truth):
        return True, "y_j = r_j + γ max_a Q⁻(s′_j, a) for the 8 transitions of the batch"
    if _close(got, rewards + q_next.max(axis=1)):
        return False, "γ is missing from the targets"
    if _close(got, rewards + gamma * q_next.mean(axis=1)):
        return False, "you averaged over the next actions; Q-learning's target takes the max"
    return False, f"expected {np.round(truth, 3).tolist()}, got {np.round(got, 3).tolist()}"


# --- act 13: R-MAX's optimism -----------------------------------------------------------------------

def _check_optimistic_q(answer):
    rng = np.random.default_rng(13)
    V = rng.normal(size=5)
    for known, r_hat, s_next in ((True, 0.3, 2), (False, 0.0, 0), (True, -0.1, 4), (False, 0.7, 1)):
        for r_max, gamma in ((1.0, 0.99), (2.1, 0.9)):
            truth = r_hat + gamma * V[s_next] if known else r_max / (1 - gamma)
            got = _call(answer, known, r_hat, s_next, V.copy(), r_max, gamma)
            if _close(got, truth):
                continue
            if not known and _close(got, r_max):
                return False, ("an unknown pair is worth R_max *forever*: R_max / (1 − γ), the value of "
                               "collecting R_max at every step, not R_max once")
            if not known and _close(got, 0.0):
                return False, "an unknown pair must look as good as possible (that is the optimism), not worthless"
            return False, f"known={known}, R̂={r_hat}, γ={gamma}: expected {truth:.4f}, got {float(got):.4f}"
    return True, "Q̂ right for known pairs (R̂ + γ V(ŝ′)) and unknown ones (R_max / (1 − γ))"


EXERCISES = {e.id: e for e in (
    Exercise("2.1", "the four cases of the displacement", _check_displacement,
             "Compute the tip before and after with physics.tip_position, then d = √(x² + y²). Decide the case from the "
             "signs of y0 and y1 as in the table above; the crossing point x_c comes from the end that is in the air."),
    Exercise("3.1", "the Q-learning update", _check_q_update,
             "The target is r + γ · max over a' of Q[s_next, a']. Move Q[s, a] a fraction α of the way towards it, "
             "and return the table."),
    Exercise("3.2", "ε-greedy probabilities with random ties", _check_epsilon_greedy,
             "Every action gets ε/n. The remaining 1 − ε is shared equally by the actions whose Q equals the maximum."),
    Exercise("4.1", "a seed-averaged optimum", _check_best_decay,
             "Average each row (one configuration) over its seeds, then take the configuration with the best mean."),
    Exercise("8.1", "a power-law fit", _check_power_law,
             "Take logs: log y = log a + b log B is a straight line. np.polyfit(log B, log y, 1) gives (b, log a)."),
    Exercise("9.1", "the discounted value of a repeated gait", _check_gait_value,
             "Repeating a lap of L rewards forever: the laps' values form a geometric series with ratio γ^L."),
    Exercise("9.2", "which gait γ prefers", _check_preferred_gait,
             "Use your gait_value from 9.1 on both gaits and compare; return 'a' or 'b'."),
    Exercise("10.1", "the TD targets of a batch", _check_td_targets,
             "One target per transition: its reward plus γ times the largest of its next state's Q-values (axis 1)."),
    Exercise("11.1", "value iteration", _check_value_iteration,
             "Start from V = 0. Repeat V ← max over a of (R + γ V[T]) until the largest change is below tol. "
             "R + γ V[T] is an (n_states, 4) array: NumPy indexing does the whole sweep at once."),
    Exercise("12.1", "UCB1's choice", _check_ucb1,
             "First any action with N = 0. Otherwise the argmax of q + c·√(ln t / N), with the natural log."),
    Exercise("12.2", "the count-bonus target", _check_count_bonus,
             "The bonus β/√N(s, a) is added to the reward inside the target: r + bonus + γ · max Q(s′, ·)."),
    Exercise("13.1", "R-MAX's optimistic value of a pair", _check_optimistic_q,
             "A known pair is valued by its model, R̂ + γ V(ŝ′). An unknown one as if it paid R_max at every step forever."),
    Exercise("14.1", "t85 of a trace", _check_t85,
             "The trailing mean at step t covers steps t − 999 … t. np.convolve or a cumulative sum gives all of them; "
             "return the first t where it reaches 0.85 · v*, or None."),
)}

_last: dict = {}


def check(exercise: str, answer) -> Result:
    """Check ``answer`` for ``exercise`` (an id of :data:`EXERCISES`); print and return the result."""
    if exercise not in EXERCISES:
        raise ValueError(f"exercise={exercise!r} is invalid: expected one of {sorted(EXERCISES)}")
    spec = EXERCISES[exercise]
    try:
        passed, diagnosis = spec.checker(answer)
    except _Wrong as wrong:
        passed, diagnosis = False, str(wrong)
    result = Result(exercise, passed, f"{'✓' if passed else '✗'} Exercise {exercise} ({spec.title}): {diagnosis}")
    _last[exercise] = result
    print(result.message)
    return result


def hint(exercise: str) -> str:
    """Print and return the hint of ``exercise``."""
    if exercise not in EXERCISES:
        raise ValueError(f"exercise={exercise!r} is invalid: expected one of {sorted(EXERCISES)}")
    text = f"Hint for exercise {exercise}: {EXERCISES[exercise].hint}"
    print(text)
    return text


def last(exercise: str) -> Result | None:
    """The latest result of ``exercise`` in this session (None if it was never checked)."""
    return _last.get(exercise)
