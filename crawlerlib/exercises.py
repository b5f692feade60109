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


# --- appendix A1: a slippery move ------------------------------------------------------------------

def _check_slippery_backup(answer):
    from .mdp import CrawlerMDP
    from .physics import SLIP_ACTION

    rng = np.random.default_rng(21)
    mdp = CrawlerMDP(5, 7)
    for _ in range(12):
        p, gamma = float(rng.uniform(0.05, 0.5)), 0.9
        V = rng.normal(size=mdp.n_states)
        s, a = int(rng.integers(mdp.n_states)), int(rng.integers(4))
        slipped = SLIP_ACTION[a]
        truth = (1 - p) * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + p * (mdp.R[s, slipped] + gamma * V[mdp.T[s, slipped]])
        got = _call(answer, mdp.T, mdp.R, V, s, a, p, gamma)
        if _close(got, truth):
            continue
        if _close(got, mdp.R[s, a] + gamma * V[mdp.T[s, a]]):
            return False, "you left out the slip: with probability p the move made is the next one of the cycle"
        if _close(got, p * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + (1 - p) * (mdp.R[s, slipped] + gamma * V[mdp.T[s, slipped]])):
            return False, "the weights are swapped: the commanded move happens with probability 1 − p"
        inverse = [1, 0, 3, 2][a]
        if _close(got, (1 - p) * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + p * (mdp.R[s, inverse] + gamma * V[mdp.T[s, inverse]])):
            return False, "a slip is not the opposite move: it is the next of arm up → hand up → arm down → hand down"
        return False, f"(s, a) = ({s}, {a}), p = {p:.2f}: expected {truth:.4f}, got {float(got):.4f}"
    return True, "the backup of a slippery move, (1 − p)·[r + γV(s′)] + p·[r̃ + γV(s̃′)], is right on 12 cases"


# --- appendix A2: the score function of a softmax policy ------------------------------------------

def _check_log_softmax_gradient(answer):
    from .agents.policy_gradient import log_policy_gradient, policy_probabilities

    rng = np.random.default_rng(22)
    for _ in range(10):
        d, n_actions = int(rng.integers(2, 7)), int(rng.integers(2, 5))
        theta, phi_s, a = rng.normal(size=(d, n_actions)), rng.normal(size=d), int(rng.integers(n_actions))
        truth = log_policy_gradient(theta, phi_s, a)
        got = _call(answer, theta.copy(), phi_s.copy(), a)
        if np.shape(got) != truth.shape:
            return False, f"the gradient has the shape of θ, {truth.shape}; got {np.shape(got)}"
        if _close(got, truth):
            continue
        p = policy_probabilities(theta, phi_s[None, :])[0]
        e = np.eye(n_actions)[a]
        if _close(got, -truth):
            return False, "the sign is flipped: it is φ(s)(e_a − π)ᵀ, which raises the chosen action's probability"
        if _close(got, np.outer(phi_s, e)):
            return False, "the −π part is missing: the log of the softmax's normaliser depends on θ too"
        if _close(got, np.outer(phi_s, e - phi_s @ theta)):
            return False, "you subtracted the logits φᵀθ; subtract the probabilities π = softmax(φᵀθ)"
        if _close(got, np.outer(phi_s, p * (e - p))):
            return False, "that is the gradient of π(a|s), not of log π(a|s): divide by π(a|s)"
        return False, f"θ of shape {theta.shape}, a = {a}: the largest error is {np.abs(np.asarray(got) - truth).max():.3g}"
    return True, "∇_θ log π(a|s) = φ(s)(e_a − π(·|s))ᵀ is right on 10 random cases"


# --- appendix A3: a learned model's prediction as a table entry ------------------------------------

def _check_predicted_next_state(answer):
    rng = np.random.default_rng(23)
    cases = [(0, -0.8, -0.9), (6 * 7 - 1, 0.9, 0.7)]  # corners pushed outwards: the clip matters
    cases += [(int(rng.integers(42)), float(rng.uniform(-1.4, 1.4)), float(rng.uniform(-1.4, 1.4))) for _ in range(30)]
    n_arm, n_hand = 6, 7
    for s, d_arm, d_hand in cases:
        d_arm, d_hand = (d if abs(abs(d) % 1 - 0.5) > 0.05 else d + 0.1 for d in (d_arm, d_hand))  # no ties at .5
        i, j = divmod(s, n_hand)
        i2, j2 = min(max(int(np.rint(i + d_arm)), 0), n_arm - 1), min(max(int(np.rint(j + d_hand)), 0), n_hand - 1)
        truth = i2 * n_hand + j2
        got = _call(answer, s, d_arm, d_hand, n_arm, n_hand)
        try:
            got = int(got)
        except (TypeError, ValueError):
            return False, f"expected a state index (an int), got {got!r}"
        if got == truth:
            continue
        raw_i, raw_j = int(np.rint(i + d_arm)), int(np.rint(j + d_hand))
        if got == raw_i * n_hand + raw_j or not 0 <= got < n_arm * n_hand:
            return False, (f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): a joint cannot go past its last bucket; "
                           "clip each angle to its range before combining them")
        if got == int(np.clip(np.floor(i + d_arm), 0, n_arm - 1)) * n_hand + int(np.clip(np.floor(j + d_hand), 0, n_hand - 1)):
            return False, f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): round to the nearest bucket, do not truncate"
        if got == i2 * n_arm + j2 or got == j2 * n_arm + i2:
            return False, "the state index is arm · n_hand + hand (the hand varies fastest)"
        return False, f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): expected state {truth}, got {got}"
    return True, "the predicted next state (rounded, clipped, re-indexed) is right on 32 cases, corners included"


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


# --- act 1: distance --------------------------------------------------------------------------------

def _check_steps_to(answer):
    rng = np.random.default_rng(1)
    cases = ((np.full(100, 0.5), 10.0), (rng.uniform(0, 1, 500), 120.0), (np.full(50, 0.1), 100.0),
             (np.array([1.0, -0.5, 1.0, 1.0]), 2.0))
    answers = [_call(answer, rewards.copy(), distance, allow_none=True) for rewards, distance in cases]  # None: never
    if all(got is None for got in answers):
        raise _Wrong(NOT_YET)
    for (rewards, distance), got in zip(cases, answers):
        truth = planning.steps_to_distance(rewards, distance)
        if got == truth:
            continue
        if truth is not None and got == truth - 1:
            return False, f"off by one: the body first reaches x = {distance} after step {truth} (steps count from 1), got {got}"
        if truth is None:
            return False, f"this trace never reaches x = {distance}: expected None, got {got}"
        return False, f"expected {truth} steps to reach x = {distance}, got {got}"
    return True, "the steps to a distance are right on 4 traces, 'never' and a backward step included"


# --- act 5: Expected Improvement ----------------------------------------------------------------------

def _check_ei(answer):
    # Φ and φ as the library's expected_improvement computes them, not scipy.stats.norm (0.4 s to import)
    from scipy.special import ndtr

    from .hpo.bayesopt import normal_pdf

    for mean, std, best in ((0.5, 0.2, 0.4), (0.3, 0.1, 0.4), (0.2, 0.5, 0.25), (0.9, 0.05, 0.4), (0.4, 0.3, 0.4)):
        z = (mean - best) / std
        truth = (mean - best) * ndtr(z) + std * normal_pdf(z)
        got = _call(answer, mean, std, best)
        if _close(got, truth, 1e-9):
            continue
        if _close(got, (mean - best) * ndtr(z), 1e-9):
            return False, (f"μ = {mean}, σ = {std}: the σ·φ(z) term is missing, so a point below the incumbent but very "
                           "uncertain gets no credit for what it might turn out to be")
        if _close(got, ndtr(z), 1e-9):
            return False, "that is the probability of improvement, Φ(z); EI weighs it by how much is gained"
        zv = (mean - best) / std ** 2
        if _close(got, (mean - best) * ndtr(zv) + std ** 2 * normal_pdf(zv), 1e-9):
            return False, "you used the variance where the standard deviation σ belongs"
        return False, f"μ = {mean}, σ = {std}, best = {best}: expected EI = {truth:.5f}, got {float(got):.5f}"
    return True, "EI = (μ − best)·Φ(z) + σ·φ(z) right at 5 points, z = (μ − best)/σ"


# --- act 6: PBT's truncation selection ------------------------------------------------------------------

def _check_truncation(answer):
    scores = np.array([0.30, 0.05, 0.70, 0.12, 0.44, 0.01, 0.66, 0.20])
    order = np.argsort(scores)
    truth = (set(order[:2].tolist()), set(order[-2:].tolist()))
    got = _call(answer, scores.copy(), 0.25)
    try:
        losers, winners = (set(int(i) for i in part) for part in got)
    except (TypeError, ValueError):
        return False, f"expected a pair (losers, winners) of index lists, got {got!r}"
    if (losers, winners) == truth:
        return True, "the bottom quarter (members 5 and 1) is replaced from the top quarter (members 6 and 2)"
    if (winners, losers) == truth:
        return False, "losers and winners are swapped: the bottom quarter copies from the top, not the other way round"
    return False, f"expected losers {sorted(truth[0])} and winners {sorted(truth[1])}, got {sorted(losers)} and {sorted(winners)}"


# --- act 7: the cliff ---------------------------------------------------------------------------------

def _check_cliff(answer):
    decays = np.array([10_000, 20_000, 30_000, 40_000, 50_000, 60_000, 70_000])
    cases = ((np.array([0.0, 0.0, 0.01, 0.02, 0.31, 0.35, 0.36]), 0.15), (np.array([0.0, 0.2, 0.3, 0.3, 0.3, 0.3, 0.3]), 0.15),
             (np.zeros(7), 0.15))
    answers = [_call(answer, decays.copy(), v.copy(), threshold, allow_none=True) for v, threshold in cases]  # None: no cliff
    if all(got is None for got in answers):
        raise _Wrong(NOT_YET)
    for (velocity, threshold), got in zip(cases, answers):
        above = np.flatnonzero(velocity >= threshold)
        truth = int(decays[above[0]]) if above.size else None
        if got == truth:
            continue
        if truth is not None and got == above[0]:
            return False, f"you returned the index {got}; return the decay, {truth:,}"
        if truth is not None and above[0] > 0 and got == int(decays[above[0] - 1]):
            return False, f"that is the last decay *below* the cliff; the cliff is the first one at or above it, {truth:,}"
        return False, f"expected {truth}, got {got}"
    return True, "the cliff is found on 3 sweeps, one with no cliff at all"


# --- act 15: the ladder -------------------------------------------------------------------------------

def _check_ladder(answer):
    percents = {"ε-greedy": 46.0, "count bonus": 47.0, "Dyna-Q": 91.0, "R-MAX": 101.0, "UCB1": 5.0}
    truth = sorted(percents, key=percents.get, reverse=True)
    got = _call(answer, dict(percents))
    got = list(got)
    if got == truth:
        return True, "the ladder, best first: " + " > ".join(truth)
    if got == truth[::-1]:
        return False, "the ladder is upside down: rank by % of v*, highest first"
    return False, f"expected {truth}, got {got}"


# --- act 2: the state index -------------------------------------------------------------------------

def _check_encode(answer):
    for n_arm, n_hand in ((36, 52), (9, 13), (5, 3)):
        mdp = CrawlerMDP(n_arm, n_hand)
        for i, j in ((0, 0), (n_arm - 1, n_hand - 1), (n_arm // 2, n_hand // 2), (1, 2 % n_hand)):
            truth = mdp.encode(i, j)
            got = _call(answer, i, j, n_arm, n_hand)
            if got == truth:
                continue
            if got == j * n_arm + i:
                return False, f"({i}, {j}) on {n_arm} × {n_hand}: you ran the arm fastest; the spec runs the hand fastest, s = i·n_hand + j"
            return False, f"({i}, {j}) on {n_arm} × {n_hand}: expected state {truth}, got {got}"
    return True, "s = i·n_hand + j right at both resolutions and the corners"


# --- act 6: PBT's perturbation of γ -------------------------------------------------------------------

def _check_perturb_gamma(answer):
    for gamma, factor in ((0.95, 1.25), (0.99, 0.8), (0.9, 1.25), (0.999, 1.25)):
        truth = 1 - (1 - gamma) * factor
        got = _call(answer, gamma, factor)
        if _close(got, truth, 1e-12):
            continue
        if _close(got, gamma * factor, 1e-12):
            return False, (f"γ = {gamma} × {factor} = {gamma * factor:.4f}: multiplying γ itself can push it past 1; "
                           "PBT perturbs the horizon, 1 − γ")
        return False, f"γ = {gamma}, factor {factor}: expected {truth:.5f}, got {float(got):.5f}"
    return True, "γ is perturbed through its horizon, 1 − (1 − γ)·factor, so it stays below 1"


# --- act 8: the saturation law -----------------------------------------------------------------------

def _check_saturation(answer):
    for B, t_inf, k in ((10_000, 42_000, 30_000), (250_000, 42_000, 30_000), (1e9, 50_000, 10_000)):
        truth = t_inf * B / (B + k)
        got = _call(answer, B, t_inf, k)
        if _close(got, truth, 1e-6 * truth):
            continue
        if _close(got, t_inf * k / (B + k), 1e-6 * truth):
            return False, "B and K are swapped in the numerator: decay* = T∞·B/(B + K) grows with B towards T∞"
        return False, f"B = {B:,}: expected {truth:,.0f}, got {float(got):,.0f}"
    return True, "decay*(B) = T∞·B/(B + K): proportional to B when B ≪ K, T∞ when B ≫ K"


# --- act 10: the Huber loss -----------------------------------------------------------------------

def _check_huber_grad(answer):
    delta = np.array([-3.0, -1.0, -0.4, 0.0, 0.2, 0.99, 1.5, 10.0])
    truth = np.clip(delta, -1.0, 1.0)
    got = np.asarray(_call(answer, delta.copy()), dtype=float)
    if got.shape == delta.shape and _close(got, truth):
        return True, "the Huber loss's gradient is the error clipped to [−1, 1]: large errors cannot blow up a step"
    if got.shape == delta.shape and _close(got, delta):
        return False, "that is the squared error's gradient (the error itself); Huber clips it at ±1"
    if got.shape == delta.shape and _close(got, np.where(np.abs(delta) <= 1, 0.5 * delta ** 2, np.abs(delta) - 0.5)):
        return False, "you returned the loss itself; the exercise asks for its gradient with respect to the error"
    return False, f"expected {truth.tolist()}, got {got.tolist()}"


# --- act 11: Karp's recurrence -----------------------------------------------------------------------

def _random_graphs():
    rng = np.random.default_rng(11)
    for n in (3, 5, 7):
        yield rng.integers(0, n, (n, 2)), rng.normal(size=(n, 2))


def _check_karp(answer):
    for T, R in _random_graphs():
        class Tables:
            pass

        tables = Tables()
        tables.T, tables.R = T, R
        truth = planning.max_mean_cycle(tables)
        got = _call(answer, T.copy(), R.copy())
        if _close(got, truth, 1e-9):
            continue
        if _close(got, R.max(), 1e-9):
            return False, "that is the best single reward, not the best cycle's mean: a reward counts only if the walk can repeat it"
        return False, f"on a random {T.shape[0]}-state graph: expected v* = {truth:.5f}, got {float(got):.5f}"
    return True, "Karp's max over v of min over k of (D_n(v) − D_k(v))/(n − k) matches the library on 3 random graphs"


# --- act 13: one Dyna planning update -----------------------------------------------------------------

def _check_dyna_step(answer):
    rng = np.random.default_rng(13)
    for _ in range(10):
        Q, nxt, rew = rng.normal(size=(5, 4)), rng.integers(0, 5, (5, 4)), rng.normal(size=(5, 4))
        s, a, alpha, gamma = int(rng.integers(5)), int(rng.integers(4)), 0.5, 0.99
        truth = Q[s, a] + alpha * (rew[s, a] + gamma * Q[nxt[s, a]].max() - Q[s, a])
        got = np.asarray(_call(answer, Q.copy(), nxt.copy(), rew.copy(), s, a, alpha, gamma), dtype=float)
        value = float(got[s, a]) if got.ndim == 2 else float(got)
        if _close(value, truth):
            continue
        if _close(value, Q[s, a] + alpha * (rew[s, a] + gamma * Q[s].max() - Q[s, a])):
            return False, "the max is over the *model's* next state, model_next[s, a], not over s itself"
        return False, f"expected Q(s, a) = {truth:.4f} after the planning update, got {value:.4f}"
    return True, "a planning update is a Q-learning update on a transition replayed from the model"


# --- act 14: a median with "never" ---------------------------------------------------------------------

def _check_median_t85(answer):
    cases = ([8000, None, 9000], [8000, None, None], [5000, 6000, 7000, None], [None, None])
    answers = [_call(answer, list(values), allow_none=True) for values in cases]  # None: the median run never gets there
    if all(got is None for got in answers):
        raise _Wrong(NOT_YET)
    for values, got in zip(cases, answers):
        steps = np.array([np.inf if v is None else v for v in values], dtype=float)
        median = np.median(steps)
        truth = None if not np.isfinite(median) else float(median)
        if (got is None and truth is None) or (got is not None and truth is not None and _close(got, truth)):
            continue
        kept = [v for v in values if v is not None]
        if kept and got is not None and _close(got, np.median(kept)):
            return False, (f"for {values} you dropped the runs that never got there: a 'never' is a very late "
                           "time, not a missing one, or the median flatters the method")
        return False, f"for {values}: expected {truth}, got {got}"
    return True, "'never' counts as infinitely late: the median is None when most runs never reach 85 %"


EXERCISES = {e.id: e for e in (
    Exercise("1.1", "steps to a distance", _check_steps_to,
             "Keep a running sum of the rewards (np.cumsum) and return the first step, counting from 1, where it reaches the "
             "distance; None if it never does."),
    Exercise("2.1", "the four cases of the displacement", _check_displacement,
             "Compute the tip before and after with physics.tip_position, then d = √(x² + y²). Decide the case from the "
             "signs of y0 and y1 as in the table of section 1; the crossing point x_c comes from the end that is in the air."),
    Exercise("2.2", "the state index", _check_encode,
             "The arm bucket i changes slowest: each i covers n_hand consecutive states."),
    Exercise("3.1", "the Q-learning update", _check_q_update,
             "The target is r + γ · max over a' of Q[s_next, a']. Move Q[s, a] a fraction α of the way towards it, "
             "and return the table."),
    Exercise("3.2", "ε-greedy probabilities with random ties", _check_epsilon_greedy,
             "Every action gets ε/n. The remaining 1 − ε is shared equally by the actions whose Q equals the maximum."),
    Exercise("4.1", "a seed-averaged optimum", _check_best_decay,
             "Average each row (one configuration) over its seeds, then take the configuration with the best mean."),
    Exercise("5.1", "Expected Improvement at a point", _check_ei,
             "With z = (μ − best)/σ: EI = (μ − best)·Φ(z) + σ·φ(z). Φ(z) = ½(1 + erf(z/√2)) (scipy.special.erf) and "
             "φ(z) = exp(−z²/2)/√(2π); scipy.stats.norm's cdf and pdf are the same two functions."),
    Exercise("6.1", "PBT's truncation selection", _check_truncation,
             "Sort the members by score. With n members and quantile q, the n·q lowest are losers and the n·q highest winners."),
    Exercise("6.2", "PBT's perturbation of γ", _check_perturb_gamma,
             "Perturb the horizon 1 − γ by the factor, then turn it back into a discount."),
    Exercise("7.1", "locating the cliff", _check_cliff,
             "The first decay, in increasing order, whose velocity reaches the threshold; None if none does."),
    Exercise("8.1", "a power-law fit", _check_power_law,
             "Take logs: log y = log a + b log B is a straight line. np.polyfit(log B, log y, 1) gives (b, log a)."),
    Exercise("8.2", "the saturation law", _check_saturation,
             "T∞·B/(B + K): what happens when B is much smaller than K, and when it is much larger?"),
    Exercise("9.1", "the discounted value of a repeated gait", _check_gait_value,
             "Repeating a lap of L rewards forever: the laps' values form a geometric series with ratio γ^L."),
    Exercise("9.2", "which gait γ prefers", _check_preferred_gait,
             "Use your gait_value from 9.1 on both gaits and compare; return 'a' or 'b'."),
    Exercise("10.1", "the TD targets of a batch", _check_td_targets,
             "One target per transition: its reward plus γ times the largest of its next state's Q-values (axis 1)."),
    Exercise("10.2", "the Huber loss's gradient", _check_huber_grad,
             "d/dδ of ½δ² is δ; of |δ| − ½ it is sign(δ). Huber switches at |δ| = 1: np.clip."),
    Exercise("11.1", "value iteration", _check_value_iteration,
             "Start from V = 0. Repeat V ← max over a of (R + γ V[T]) until the largest change is below tol. "
             "R + γ V[T] is an (n_states, 4) array: NumPy indexing does the whole sweep at once."),
    Exercise("11.2", "Karp's recurrence", _check_karp,
             "D_0 = 0; D_k(v) = max over edges u → v of D_{k−1}(u) + r. Then v* = max over v of min over k < n of "
             "(D_n(v) − D_k(v)) / (n − k), skipping −∞ entries."),
    Exercise("12.1", "UCB1's choice", _check_ucb1,
             "First any action with N = 0. Otherwise the argmax of q + c·√(ln t / N), with the natural log."),
    Exercise("12.2", "the count-bonus target", _check_count_bonus,
             "The bonus β/√N(s, a) is added to the reward inside the target: r + bonus + γ · max Q(s′, ·)."),
    Exercise("13.1", "R-MAX's optimistic value of a pair", _check_optimistic_q,
             "A known pair is valued by its model, R̂ + γ V(ŝ′). An unknown one as if it paid R_max at every step forever."),
    Exercise("13.2", "one Dyna planning update", _check_dyna_step,
             "Read (ŝ′, r̂) from the model for the pair, then do the Q-learning update of exercise 3.1 with them."),
    Exercise("14.2", "a median with 'never'", _check_median_t85,
             "Replace None by infinity, take the median, and turn an infinite median back into None."),
    Exercise("15.1", "ranking the ladder", _check_ladder,
             "sorted() with key=percents.get and reverse=True."),
    Exercise("A1.1", "the backup of a slippery move", _check_slippery_backup,
             "Two outcomes: the move a itself with probability 1 − p, and physics.SLIP_ACTION[a] with probability p. "
             "Each contributes its reward plus γ times the value of the state it leads to."),
    Exercise("A2.1", "the score function of a softmax policy", _check_log_softmax_gradient,
             "log π(a|s) = φ(s)ᵀθ_a − log Σ_b exp(φ(s)ᵀθ_b). The first term's gradient is φ(s) in column a; "
             "the second's is φ(s) times π(b|s) in every column b."),
    Exercise("A3.1", "a model's prediction as a table entry", _check_predicted_next_state,
             "divmod(s, n_hand) gives (arm, hand). Add each predicted change, round with np.rint, clip to "
             "[0, n − 1], and return arm · n_hand + hand."),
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
