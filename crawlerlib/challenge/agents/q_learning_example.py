"""An example challenge agent: tabular ε-greedy Q-learning, in plain Python (the course's recipe).

Copy this file, change it, and grade it: ``crawler challenge run my_agent.py``.
"""

import random


class QLearning:
    def __init__(self, n_states, n_actions, seed, budget, alpha=0.5, gamma=0.99):
        self.rng = random.Random(seed)
        self.Q = [[0.0] * n_actions for _ in range(n_states)]
        self.n_actions, self.alpha, self.gamma = n_actions, alpha, gamma
        self.decay, self.t = 0.6 * budget, 0  # ε from 1 to 0.05 over 60 % of the budget, then constant

    def greedy(self, state):
        row = self.Q[state]
        best = max(row)
        return [a for a in range(self.n_actions) if row[a] == best]  # every tied action: ties are random

    def act(self, state):
        epsilon = max(0.05, 1.0 - 0.95 * self.t / self.decay)
        self.t += 1
        if self.rng.random() < epsilon:
            return self.rng.randrange(self.n_actions)
        return self.rng.choice(self.greedy(state))

    def observe(self, state, action, reward, next_state):
        target = reward + self.gamma * max(self.Q[next_state])
        self.Q[state][action] += self.alpha * (target - self.Q[state][action])


def make_agent(n_states, n_actions, seed, *, info=None):
    budget = info["budget"] if info else 30_000
    return QLearning(n_states, n_actions, seed, budget)
