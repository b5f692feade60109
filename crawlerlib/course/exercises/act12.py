"""Act 12, Closing the gap, or trying to: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, call, close, exercise, matching, real, whole


def _ucb_cases():
    """Hand-made cases (an untried action; ln t against log10 t), then random ones with a clear winner."""
    cases = [(np.array([0.5, 0.2, 0.9]), np.array([3, 0, 5]), 8, 1.0),
             (np.array([0.5, 0.2, 0.9]), np.array([3, 2, 5]), 10, 1.0),
             (np.array([0.1, 0.6, 0.3, 0.2]), np.array([10, 40, 2, 8]), 60, 2.0),
             (np.array([0.0, 1.0]), np.array([1, 10]), 100, 1.0),
             (np.array([0.3, 0.5, 0.2]), np.array([0, 4, 0]), 4, 1.0),
             (np.array([0.9, 0.0, 0.8]), np.array([1, 0, 1]), 2, 0.1)]   # untried, though its q is the worst
    rng = np.random.default_rng(12)
    while len(cases) < 30:
        k = int(rng.integers(2, 6))
        q, n = np.round(rng.uniform(0, 1, k), 2), rng.integers(1, 40, k)
        t, c = int(n.sum() + rng.integers(0, 20)), float(rng.choice([0.5, 1.0, 2.0]))
        score = np.sort(q + c * np.sqrt(np.log(t) / n))
        if score[-1] - score[-2] > 1e-3:
            cases.append((q, n, t, c))
    return cases


def _choice(score, n):
    untried = np.flatnonzero(n == 0)
    return set(untried.tolist()) if untried.size else {int(np.argmax(score))}


@exercise("12.1", "UCB1's choice", signature="ucb1_action(q, n, t, c)", answer_in=("agents.exploration.ucb_action",),
          hint="An action never tried has an unbounded bonus, so it comes first. Otherwise each action's score is its "
               "estimate plus an exploration bonus that grows slowly with t and shrinks as the action is tried: which "
               "root and which logarithm does UCB1 use?")
def ucb1(answer):
    cases = _ucb_cases()
    answers = []
    for q, n, t, c in cases:
        got = whole(call(answer, q.copy(), n.copy(), t, c), "an action (an int)")
        if not 0 <= got < len(q):
            raise Wrong(f"q = {q.tolist()}: actions are numbered 0 to {len(q) - 1}, got {got}")
        answers.append(got)
    truth = [_choice(q + c * np.sqrt(np.log(t) / np.maximum(n, 1)), n) for q, n, t, c in cases]
    if all(a in t for a, t in zip(answers, truth)):
        return True, f"UCB1's choice right on {len(cases)} cases: untried first, then argmax Q + c·√(ln t / N)"
    variants = {
        "UCB1's bonus uses the natural log, ln t": [_choice(q + c * np.sqrt(np.log10(t) / np.maximum(n, 1)), n)
                                                  for q, n, t, c in cases],
        "the bonus is c·√(ln t / N), the root of the ratio: you divided √(ln t) by N":
            [_choice(q + c * np.sqrt(np.log(t)) / np.maximum(n, 1), n) for q, n, t, c in cases],
        "the bonus has a square root: c·√(ln t / N), not c·ln t / N": [_choice(q + c * np.log(t) / np.maximum(n, 1), n)
                                                                    for q, n, t, c in cases],
        "you chose by q alone: the bonus c·√(ln t / N) is what makes UCB1 explore": [_choice(q, n) for q, n, t, c in cases],
        "an action never tried must come first (its bonus is unbounded)":
            [{int(np.argmax(q + c * np.sqrt(np.log(t) / np.maximum(n, 1))))} for q, n, t, c in cases],
    }
    likely = matching(answers, variants, lambda a, options: a in options)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if a not in t)
    q, n, t, c = cases[k]
    return False, f"q = {q.tolist()}, N = {n.tolist()}, t = {t}, c = {c}: " + (
        likely or f"expected {' or '.join(map(str, sorted(truth[k])))}, got {answers[k]}")


@exercise("12.2", "the count-bonus target", signature="count_bonus_target(r, n, beta, gamma, next_best)",
          answer_in=("agents.exploration.reward_bonus",),
          hint="The bonus is part of what this step paid: add it to r, before the discounted value of what follows. "
               "It should shrink as N grows, as slowly as a confidence interval does.")
def count_bonus(answer):
    rng = np.random.default_rng(12)
    cases = [(float(rng.normal()), int(rng.integers(2, 50)), float(rng.uniform(0.1, 1)), 0.99, float(rng.normal()))
             for _ in range(10)] + [(0.3, 1, 0.5, 0.9, 1.2)]
    answers = [real(call(answer, *case), "the target, a number") for case in cases]
    truth = [r + beta / np.sqrt(n) + gamma * nxt for r, n, beta, gamma, nxt in cases]
    if all(close(a, t) for a, t in zip(answers, truth)):
        return True, "the count-bonus target r + β/√N(s,a) + γ max Q(s′, ·) is right on 11 cases"
    variants = {"the bonus is β/√N, not β/N (it must shrink slowly, like a confidence interval)":
                [r + beta / n + gamma * nxt for r, n, beta, gamma, nxt in cases],
                "the bonus is missing from the target": [r + gamma * nxt for r, n, beta, gamma, nxt in cases],
                "the bonus must shrink as N grows: β/√N, not β·√N":
                    [r + beta * np.sqrt(n) + gamma * nxt for r, n, beta, gamma, nxt in cases],
                "the bonus is discounted with the next value; it belongs to this step's reward, outside the γ":
                    [r + gamma * (beta / np.sqrt(n) + nxt) for r, n, beta, gamma, nxt in cases],
                "β is missing from the bonus": [r + 1 / np.sqrt(n) + gamma * nxt for r, n, beta, gamma, nxt in cases]}
    likely = matching(answers, variants)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if not close(a, t))
    r, n, beta, gamma, nxt = cases[k]
    return False, likely or (f"r = {r:.3f}, N = {n}, β = {beta:.3f}: expected r + β/√N + γ·max Q(s′) = {truth[k]:.4f}, "
                             f"got {answers[k]:.4f}")


def _tried_shares() -> tuple[float, float]:
    """The median share of the 7,488 pairs UCB1 (c = 1) and ε-greedy try in 100k steps, on five seeds of their own."""
    from ...agents import q_learning
    from ...mdp import CrawlerMDP

    mdp, shares = CrawlerMDP(), []
    for kwargs in ({"exploration": "ucb", "c": 1.0}, {}):
        runs = q_learning(mdp, budget=100_000, seeds=[1201, 1202, 1203, 1204, 1205], alpha=0.5, gamma=0.99, **kwargs)
        shares.append(float(np.median((runs.visits > 0).mean(axis=(1, 2)))))
    return shares[0], shares[1]


@exercise("12.3", "predict, then observe: how much of the crawler does UCB1 explore?", signature="predicted_share()",
          hint="UCB1 tries every untried action of a state before anything else. Does that mean it visits every *state*? "
               "Think of where it starts, what its Q-values are in the flat region around the start, and what "
               "√(ln t / N) does to the pairs it has tried only a few times nearby.")
def ucb1_share(answer):
    guess = real(call(answer), "a share of the pairs, a number between 0 and 1")
    if not 0 <= guess <= 1:
        raise Wrong(f"a share lies between 0 and 1 (0.5 = half of the 7,488 pairs); got {guess:g}")
    ucb, eps = _tried_shares()
    seen = f"UCB1 tries {ucb:.0%} of the pairs in 100k steps (ε-greedy {eps:.0%})"
    if abs(guess - ucb) <= 0.12:
        return True, f"{seen}: your {guess:.0%} is within 12 points. It tries every action of the states it reaches, " \
                     "and it reaches few"
    if guess > ucb:
        why = ("you expected UCB1 to sweep the state space, as 'an untried action first' suggests; but it never gets far: "
               "near the start every Q is about 0, so the bonus decides, and it keeps returning to the least-tried pairs "
               "nearby, whose bonus ln t keeps alive" if guess >= 0.8 else
               "it explores less than that: the bonus keeps it among the states near the start")
    else:
        why = "it explores more than that: every state it reaches has all four actions tried before any is repeated"
    return False, f"{seen}; you predicted {guess:.0%}: {why}"


EXERCISES = (ucb1, count_bonus, ucb1_share)
