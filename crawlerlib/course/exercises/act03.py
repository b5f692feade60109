"""Act 3, First contact: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, array, call, close, exercise, kind, matching, real, show


def _update_cases():
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.normal(size=(6, 4))
        yield Q, int(rng.integers(6)), int(rng.integers(4)), float(rng.normal()), int(rng.integers(6)), \
            float(rng.uniform(0.1, 1)), float(rng.uniform(0.5, 0.99))


def judge_table_update(got, Q, given, s, a, truth, guesses: dict, what: str = "the update") -> str | None:
    """Why ``got``, the table an answer returned after updating the pair (s, a) of the table ``Q``, is
    wrong, or None if it is right. ``given`` is the table the answer received, after the call (it may
    have been updated in place, or left alone); ``truth`` is the right new Q(s, a); ``guesses`` maps a
    likely mistake to the Q(s, a) it would give."""
    if not isinstance(got, np.ndarray) and not isinstance(got, (list, tuple)):
        try:
            value = float(got)
        except BaseException:
            value = None
        if value is not None and close(value, truth):
            return (f"you returned only the new value of Q(s, a) ({show(got)}); return the whole table with Q[s, a] "
                    "updated (the loop replaces its table by what you return)")
    if np.shape(got) == Q.shape[1:] and close(got, Q[s] + (np.arange(Q.shape[1]) == a) * (truth - Q[s, a])):
        return "you returned the row Q[s] only; return the whole table, with Q[s, a] updated"
    got = array(got, Q.shape, "the Q-table")
    expected = Q.copy()
    expected[s, a] = truth
    if not (close(given, Q, 0) or close(given, got, 0)):
        return ("you changed the table you were given and returned a different one: update Q[s, a] in place and "
                "return Q, or return an updated copy and leave Q alone")
    if not close(got[s, a], truth):
        diagnosis = next((name for name, v in guesses.items() if close(got[s, a], v)), None)
        return (f"Q(s, a) after {what} should be {truth:.4f}, got {got[s, a]:.4f}" + (f": {diagnosis}" if diagnosis else ""))
    others = np.ones(Q.shape, dtype=bool)
    others[s, a] = False
    if close(got[others], expected[others]):
        return None
    if np.all(got[others] == 0) and not np.all(Q[others] == 0):
        return ("Q[s, a] is right, but every other entry of the table is 0: you built a new table (np.zeros) "
                "instead of updating the one you were given")
    row = np.zeros(Q.shape, dtype=bool)
    row[s] = True
    if close(got[~row], expected[~row]):
        return (f"Q[s, a] is right, but the other actions of state s changed too (Q[{s}] was "
                f"{np.round(Q[s], 3).tolist()}, now {np.round(got[s], 3).tolist()}): only the pair (s, a) that was tried "
                "is updated")
    i, j = np.argwhere(others & ~np.isclose(got, expected, rtol=0, atol=1e-9))[0]
    return (f"Q[s, a] is right, but other entries changed too (Q[{i}, {j}] was {Q[i, j]:.4f}, now {got[i, j]:.4f}): "
            "only the pair (s, a) that was tried is updated")


@exercise("3.1", "the Q-learning update", signature="q_update(Q, s, a, r, s_next, alpha, gamma)",
          hint="The target is what this step paid plus the discounted value of the best action from where it led. "
               "Move Q[s, a] a fraction α of the way towards it, leave every other entry alone, and return the table.")
def q_update(answer):
    for Q, s, a, r, s2, alpha, gamma in _update_cases():
        truth = Q[s, a] + alpha * (r + gamma * Q[s2].max() - Q[s, a])
        given = Q.copy()
        got = call(answer, given, s, a, r, s2, alpha, gamma, may_change=("Q",))
        guesses = {"γ is missing from the target": Q[s, a] + alpha * (r + Q[s2].max() - Q[s, a]),
                   "the target uses Q(s', a) instead of max over a' of Q(s', a')": Q[s, a] + alpha * (r + gamma * Q[s2, a] - Q[s, a]),
                   "α is missing: the entry jumps to the target": r + gamma * Q[s2].max(),
                   "the error has its sign flipped": Q[s, a] - alpha * (r + gamma * Q[s2].max() - Q[s, a]),
                   "the target uses max over a' of Q(s, a'), the current state instead of the next":
                       Q[s, a] + alpha * (r + gamma * Q[s].max() - Q[s, a]),
                   "the target uses the largest entry of the whole table, not of the next state's row":
                       Q[s, a] + alpha * (r + gamma * Q.max() - Q[s, a]),
                   "the target lost γ·max Q(s′, ·), the value of what follows": Q[s, a] + alpha * (r - Q[s, a]),
                   "the update is left out: Q(s, a) did not change": Q[s, a]}
        wrong = judge_table_update(got, Q, given, s, a, truth, guesses)
        if wrong:
            return False, wrong
    return True, "the update matches Q ← Q + α (r + γ max Q(s′, ·) − Q) on 20 random tables, every other entry unchanged"


@exercise("3.3", "ε-greedy probabilities with random ties", signature="epsilon_greedy_probabilities(q, epsilon)",
          answer_in=("widgets.policies.epsilon_greedy_probabilities",),
          hint="Two ways to pick an action: at random with probability ε (every action equally likely), or greedily "
               "with probability 1 − ε. If several actions tie for the best, the greedy pick is one of them at random.")
def epsilon_greedy(answer):
    cases = [(np.array([1.0, 2.0, 0.5, 2.0]), 0.1), (np.array([0.0, 0.0, 0.0, 0.0]), 0.3),
             (np.array([3.0, 1.0, 2.0]), 0.0), (np.array([1.0, 5.0, 5.0, 5.0, -1.0]), 0.5), (np.array([2.0, 1.0]), 1.0),
             (np.array([0.2, 0.9, 0.4, 0.1]), 0.2)]
    answers, truths = [], []
    for q, eps in cases:
        got = call(answer, q.copy(), eps)
        if isinstance(got, (int, np.integer)) and not isinstance(got, bool):
            raise Wrong(f"you returned one action ({got}); return the probability of every action, an array like q")
        answers.append(array(got, q.shape, "one probability per action"))
        greedy = q == q.max()
        truths.append(eps / q.size + (1 - eps) * greedy / greedy.sum())
    if all(close(g, t) for g, t in zip(answers, truths)):
        return True, "ε-greedy probabilities right on 6 cases, ties included"

    def lowest(q, eps):
        return eps / q.size + (1 - eps) * (np.arange(q.size) == np.argmax(q))

    def others(q, eps):  # ε over the non-greedy actions only
        greedy = q == q.max()
        rest = (~greedy).sum()
        return np.where(greedy, (1 - eps) / greedy.sum() if rest else 1 / q.size, eps / rest if rest else 0.0)

    def no_exploration_share(q, eps):  # the greedy actions get 1 − ε and nothing else
        greedy = q == q.max()
        return np.where(greedy, (1 - eps) / greedy.sum(), eps / q.size)

    variants = {"the greedy mass goes to the lowest index only: tied actions must share it (the course's agents "
                "break ties uniformly at random)": [lowest(q, e) for q, e in cases],
                "the exploring share ε must be spread over every action, the greedy ones included (ε/n each)":
                    [others(q, e) for q, e in cases],
                "a greedy action also gets its ε/n from exploring: it is chosen when exploring picks it too":
                    [no_exploration_share(q, e) for q, e in cases],
                "ε and 1 − ε are swapped: the agent explores (uniformly) with probability ε and is greedy with 1 − ε":
                    [(1 - e) / q.size + e * (q == q.max()) / (q == q.max()).sum() for q, e in cases]}
    likely = matching(answers, variants)
    for (q, eps), got, want in zip(cases, answers, truths):
        if close(got, want):
            continue
        if likely:
            return False, f"for q = {q.tolist()}, ε = {eps}: {likely}"
        if not np.isclose(got.sum(), 1.0):
            return False, f"for q = {q.tolist()}, ε = {eps} the probabilities sum to {got.sum():.3f}, not 1"
        return False, (f"for q = {q.tolist()}, ε = {eps}: expected {np.round(want, 3).tolist()}, "
                       f"got {np.round(got, 3).tolist()}")
    raise Wrong(f"unexpected answer: {kind(answers)}")


# ---------------------------------------------------------------- 3.2: derive before running

def _explorations(budget: int, floor: float = 0.05, share: float = 0.6) -> float:
    """Σ ε_t over the run: ε falls linearly from 1 to ``floor`` over round(share · budget) steps, then stays."""
    decay = int(round(share * budget))
    ramp = sum(1.0 + (floor - 1.0) * (t / decay) for t in range(decay))
    return ramp + (budget - decay) * floor


EXPLORATION_BUDGETS = (30_000, 100_000, 1_000, 50_000)


@exercise("3.2", "how many random moves, before running", signature="random_moves(budget)",
          hint="At step t the agent moves at random with probability ε_t, so the expected count is the sum of ε_t over the "
               "run. Split the run where ε stops falling: what is ε's average over the first part, and what is it after?")
def random_moves(answer):
    answers = [real(call(answer, budget), "an expected number of steps") for budget in EXPLORATION_BUDGETS]
    truth = [_explorations(b) for b in EXPLORATION_BUDGETS]

    def same(a, b):
        return abs(a - b) <= 0.01 * abs(b)  # a derivation by hand (the ramp's average) is within 1 %

    if all(same(g, t) for g, t in zip(answers, truth)):
        tail = 30_000 - int(round(0.6 * 30_000))
        return True, (f"right: at 30,000 steps about {truth[0]:,.0f} random moves, {truth[0] / 30_000:.0%} of the run, "
                      f"{tail * 0.05:,.0f} of them in the last {tail:,} steps, after ε reached its floor")
    variants = {
        "you left out the last 40 % of the run: ε stays at 0.05 there, so one step in twenty is still random":
            [0.6 * b * 0.525 for b in EXPLORATION_BUDGETS],
        "you averaged ε over the whole run as if it fell all the way: it reaches its floor at 60 % of the run and stays":
            [b * 0.525 for b in EXPLORATION_BUDGETS],
        "you counted every step of the decay as random: ε falls from 1 to 0.05 during it, half of them on average":
            [0.6 * b + 0.4 * b * 0.05 for b in EXPLORATION_BUDGETS],
        "you counted only the random moves that differ from the greedy one (¾ of them): the question counts every "
        "step at which the agent draws its move at random":
            [0.75 * t for t in truth],
        "you returned the share of random steps; the question asks for their number": [t / b for t, b in zip(truth, EXPLORATION_BUDGETS)],
        "you let ε fall to 0 and stop there: it falls to its floor, 0.05, and stays there for the last 40 % of the run":
            [0.3 * b for b in EXPLORATION_BUDGETS],
    }
    likely = matching(answers, variants, same)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not same(g, t))
    return False, f"at {EXPLORATION_BUDGETS[k]:,} steps: " + (
        f"{likely} (expected about {truth[k]:,.0f}, got {answers[k]:,.0f})" if likely
        else f"expected about {truth[k]:,.0f} random moves, got {answers[k]:,.0f}")


EXERCISES = (q_update, random_moves, epsilon_greedy)  # in the page's order
