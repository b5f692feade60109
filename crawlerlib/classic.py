"""Two Gymnasium classic-control tasks, Acrobot-v1 and MountainCar-v0, for appendix A2.

Gymnasium steps its environments in Python: a few microseconds of physics under tens of
microseconds of wrappers and checks per step. Appendix A2 trains for hundreds of thousands of
steps per seed, so the two tasks' dynamics are written again here as jitted loops, line for line
after Gymnasium's ``mountain_car.py`` and ``acrobot.py`` (one Runge-Kutta-4 step of 0.2 s, the
"book" equations of motion), and tested against Gymnasium's own ``step`` from the same states
(``tests/test_classic.py``; appendix A2 repeats the check on its first page).

Three learners run on them, each an episodic loop:

* :func:`q_learning`: tabular Q-learning on the observation cut into ``bins`` equal bins per
  dimension (the source's discretisation), with exponential decay of α and ε per episode;
* :func:`reinforce`: REINFORCE on a linear softmax over the observation rescaled to [−1, 1] and a
  bias, with the update θ ← θ + α Σ_t γ^t (G_t − b) ∇ log π(a_t|s_t) and b the mean return of the
  previous ``baseline_window`` episodes, each chosen action repeated ``action_repeat`` steps;
* :func:`ppo`: PPO (clipped surrogate, GAE, a linear value function) on the same features.

The gradients are those of :mod:`crawlerlib.agents.policy_gradient`, tested there against finite
differences.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _validate, elementary
from ._numba import jit
from .agents import policy_gradient as pg
from .agents._core import greedy_action, row_max
from .elementary import fast_cos, fast_exp, fast_log, fast_sin
from .parallel import new_stop_flag, run_all
from .rng import randint, seed_states, uniform


@dataclass(frozen=True)
class Task:
    """One task: its Gymnasium id, sizes, time limit, observation bounds and Gymnasium's threshold."""

    name: str
    index: int  # which dynamics the kernels run
    n_state: int  # the internal state the dynamics integrate
    n_actions: int
    max_steps: int  # Gymnasium's TimeLimit
    obs_low: tuple
    obs_high: tuple
    reward_threshold: float  # the return Gymnasium's registry calls "solved"

    @property
    def n_obs(self) -> int:
        return len(self.obs_low)


TASKS = {
    "MountainCar-v0": Task("MountainCar-v0", 0, 2, 3, 200, (-1.2, -0.07), (0.6, 0.07), -110.0),
    "Acrobot-v1": Task("Acrobot-v1", 1, 4, 3, 500, (-1.0, -1.0, -1.0, -1.0, -4 * math.pi, -9 * math.pi),
                       (1.0, 1.0, 1.0, 1.0, 4 * math.pi, 9 * math.pi), -100.0),
}


def lookup(task) -> Task:
    """The :class:`Task` whose Gymnasium id is ``task`` (a key of :data:`TASKS`)."""
    return TASKS[_validate.choice("task", task, tuple(TASKS))]


# --- the dynamics ------------------------------------------------------------------------------

@jit
def _mountain_car_step(state, action):
    """One step of Mountain Car in place on ``state`` = [position, velocity]; returns (reward −1, done)."""
    position, velocity = state[0], state[1]
    velocity += (action - 1) * 0.001 + fast_cos(3 * position) * (-0.0025)
    velocity = min(max(velocity, -0.07), 0.07)
    position += velocity
    position = min(max(position, -1.2), 0.6)
    if position == -1.2 and velocity < 0:
        velocity = 0.0
    state[0], state[1] = position, velocity
    return -1.0, position >= 0.5 and velocity >= 0.0


@jit
def _acrobot_derivatives(y, torque, out):
    """The "book" equations of motion of two unit links (Sutton & Barto's acrobot), as Gymnasium writes them."""
    m1 = m2 = l1 = 1.0
    lc1 = lc2 = 0.5
    inertia1 = inertia2 = 1.0
    g = 9.8
    theta1, theta2, dtheta1, dtheta2 = y[0], y[1], y[2], y[3]
    d1 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * fast_cos(theta2)) + inertia1 + inertia2
    d2 = m2 * (lc2**2 + l1 * lc2 * fast_cos(theta2)) + inertia2
    phi2 = m2 * lc2 * g * fast_cos(theta1 + theta2 - math.pi / 2.0)
    phi1 = (-m2 * l1 * lc2 * dtheta2**2 * fast_sin(theta2) - 2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * fast_sin(theta2)
            + (m1 * lc1 + m2 * l1) * g * fast_cos(theta1 - math.pi / 2) + phi2)
    ddtheta2 = ((torque + d2 / d1 * phi1 - m2 * l1 * lc2 * dtheta1**2 * fast_sin(theta2) - phi2)
                / (m2 * lc2**2 + inertia2 - d2**2 / d1))
    ddtheta1 = -(d2 * ddtheta2 + phi1) / d1
    out[0], out[1], out[2], out[3] = dtheta1, dtheta2, ddtheta1, ddtheta2


@jit
def _wrap(x, low, high):
    """``x`` moved by whole periods ``high − low`` into [low, high] (the acrobot's angles)."""
    while x > high:
        x -= high - low
    while x < low:
        x += high - low
    return x


@jit
def _acrobot_step(state, action):
    """One step of the acrobot in place on ``state`` (θ1, θ2, θ̇1, θ̇2): a fourth-order Runge-Kutta step of
    0.2 s with torque ``action − 1``, angles wrapped, velocities clipped; returns (reward, done).
    """
    dt = 0.2
    torque = action - 1.0
    k1, k2, k3, k4, y = np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    _acrobot_derivatives(state, torque, k1)
    for i in range(4):
        y[i] = state[i] + dt / 2.0 * k1[i]
    _acrobot_derivatives(y, torque, k2)
    for i in range(4):
        y[i] = state[i] + dt / 2.0 * k2[i]
    _acrobot_derivatives(y, torque, k3)
    for i in range(4):
        y[i] = state[i] + dt * k3[i]
    _acrobot_derivatives(y, torque, k4)
    for i in range(4):
        state[i] = state[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])
    state[0] = _wrap(state[0], -math.pi, math.pi)
    state[1] = _wrap(state[1], -math.pi, math.pi)
    state[2] = min(max(state[2], -4 * math.pi), 4 * math.pi)
    state[3] = min(max(state[3], -9 * math.pi), 9 * math.pi)
    terminated = -fast_cos(state[0]) - fast_cos(state[1] + state[0]) > 1.0
    return (0.0 if terminated else -1.0), terminated


@jit
def _step(index, state, action):
    """One step of task ``index`` in place; (reward, terminated)."""
    if index == 0:
        return _mountain_car_step(state, action)
    return _acrobot_step(state, action)


@jit
def _reset(index, state, rng):
    """A new episode's start in ``state``, drawn from ``rng``: task ``index`` 0 is Mountain Car, 1 the acrobot."""
    if index == 0:
        state[0], state[1] = -0.6 + 0.2 * uniform(rng), 0.0
    else:
        for i in range(4):
            state[i] = -0.1 + 0.2 * uniform(rng)


@jit
def _observe(index, state, obs):
    """The observation of ``state`` into ``obs``: Mountain Car's (position, velocity), the acrobot's
    (cos θ1, sin θ1, cos θ2, sin θ2, θ̇1, θ̇2) as Gymnasium gives them.
    """
    if index == 0:
        obs[0], obs[1] = state[0], state[1]
    else:
        obs[0], obs[1] = fast_cos(state[0]), fast_sin(state[0])
        obs[2], obs[3] = fast_cos(state[1]), fast_sin(state[1])
        obs[4], obs[5] = state[2], state[3]


#: the internal states of each task, as its dynamics keep them (Gymnasium's bounds): MountainCar's position
#: and velocity; Acrobot's two angles, wrapped into [−π, π], and two clipped angular velocities
STATE_BOUNDS = {
    "MountainCar-v0": ((-1.2, -0.07), (0.6, 0.07)),
    "Acrobot-v1": ((-math.pi, -math.pi, -4 * math.pi, -9 * math.pi), (math.pi, math.pi, 4 * math.pi, 9 * math.pi)),
}


def step(task: str, state, action: int):
    """One step of the jitted dynamics from ``state`` (Gymnasium's internal state, not the observation),
    which must lie within the task's :data:`STATE_BOUNDS`.

    Returns ``(next_state, reward, terminated)``; ``state`` is not changed.
    """
    t = lookup(task)
    state = _validate.float_array("state", state, shape=(t.n_state,)).copy()
    low, high = STATE_BOUNDS[t.name]
    for i, (x, lo, hi) in enumerate(zip(state, low, high)):
        if not lo <= x <= hi:  # Acrobot's angle wrap would take ~x / 2π passes: never ends at 1e300
            raise ValueError(f"state[{i}]={x!r} is invalid: expected a value in [{lo:.6g}, {hi:.6g}] ({t.name}'s "
                             f"states lie in {list(zip(low, high))})")
    action = _validate.action(action, t.n_actions)
    reward, terminated = _step(t.index, state, action)
    return state, reward, bool(terminated)


def observe(task: str, state) -> np.ndarray:
    """The observation Gymnasium returns in ``state`` (in float64; Gymnasium rounds it to float32)."""
    t = lookup(task)
    state = _validate.float_array("state", state, shape=(t.n_state,))
    obs = np.empty(t.n_obs)
    _observe(t.index, state, obs)
    return obs


# --- learners ----------------------------------------------------------------------------------

@dataclass
class EpisodeRuns:
    """Training runs on a task, one row per seed.

    Attributes
    ----------
    returns : ndarray (n_seeds, episodes)
        Undiscounted return of every training episode (−steps on MountainCar, −steps + 1 on Acrobot).
    policy : ndarray
        The final Q-table (n_seeds, n_cells, n_actions) or policy weights (n_seeds, n_features, n_actions).
    seeds : ndarray of int64
    config : dict
    """

    returns: np.ndarray
    policy: np.ndarray
    seeds: np.ndarray
    config: dict = field(default_factory=dict)


@jit
def _cell(obs, low, high, bins):
    """Index of the grid cell of ``obs``: ``bins`` equal bins per dimension between the bounds."""
    index = 0
    for i in range(obs.shape[0]):
        b = int((obs[i] - low[i]) / (high[i] - low[i]) * bins)
        index = index * bins + min(max(b, 0), bins - 1)
    return index


@jit
def _q_episodes(index, max_steps, low, high, bins, Q, alphas, epsilons, gamma, rng, returns):
    """Episodic ε-greedy Q-learning, one episode per entry of ``alphas``/``epsilons``; ε = 0 with α = 0
    evaluates the greedy policy. A time-limit cut is not a terminal state: its target bootstraps."""
    n_actions = Q.shape[1]
    state, obs = np.empty(4), np.empty(low.shape[0])
    for e in range(alphas.shape[0]):
        _reset(index, state, rng)
        _observe(index, state, obs)
        c, total = _cell(obs, low, high, bins), 0.0
        for _ in range(max_steps):
            if uniform(rng) < epsilons[e]:
                a = randint(rng, n_actions)
            else:
                a = greedy_action(Q, c, rng)  # the agents' tie rule: uniform among the best
            r, terminated = _step(index, state, a)
            _observe(index, state, obs)
            c_next = _cell(obs, low, high, bins)
            target = r if terminated else r + gamma * row_max(Q, c_next)
            Q[c, a] += alphas[e] * (target - Q[c, a])
            c, total = c_next, total + r
            if terminated:
                break
        returns[e] = total


def _decayed(start: float, decay: float, floor: float, episodes: int) -> np.ndarray:
    return np.maximum(floor, start * elementary.power(decay, np.arange(episodes, dtype=float)))


_CHUNK = 50  # episodes per kernel call: Ctrl-C is seen between calls, well within a second


def _episodes_per_core(t, low, high, bins, Q, alphas, epsilons, gamma, rngs, returns):
    """:func:`_q_episodes` for every table ``Q[k]`` with generator ``rngs[k]``, writing ``returns[k]``: one
    table per worker thread (the kernel releases the GIL), in chunks of episodes between which Ctrl-C is seen."""
    stop = new_stop_flag()

    def run(k):
        for lo in range(0, returns.shape[1], _CHUNK):
            if stop[0]:
                return
            hi = min(lo + _CHUNK, returns.shape[1])
            _q_episodes(t.index, t.max_steps, low, high, bins, Q[k], alphas[lo:hi], epsilons[lo:hi], gamma, rngs[k],
                        returns[k, lo:hi])

    run_all(run, len(Q), stop=stop)


def q_learning(task: str, episodes: int, seeds, *, bins: int = 2, alpha: float = 0.1, epsilon: float = 0.1,
               gamma: float = 0.99, alpha_decay: float = 1.0, epsilon_decay: float = 1.0, alpha_min: float = 0.0,
               epsilon_min: float = 0.0) -> EpisodeRuns:
    """Tabular Q-learning on the observation cut into ``bins`` bins per dimension, one run per seed.

    Episode e uses α_e = max(alpha_min, alpha · alpha_decay^e) and ε_e = max(epsilon_min, epsilon ·
    epsilon_decay^e); decays of 1 (the default) keep both constant.
    """
    t = lookup(task)
    episodes = _validate.integer("episodes", episodes, low=1, high=1_000_000)
    seeds = _validate.seeds(seeds)
    bins = _validate.integer("bins", bins, low=1, high=50)
    _validate.memory(len(seeds) * bins ** t.n_obs * t.n_actions * 8.0, f"bins={bins} on {t.n_obs} dimensions")
    alpha, epsilon = _validate.alpha(alpha), _validate.real("epsilon", epsilon, low=0.0, high=1.0)
    gamma = _validate.gamma(gamma)
    decays = {k: _validate.real(k, v, low=0.0, high=1.0, low_open=True) for k, v in
              dict(alpha_decay=alpha_decay, epsilon_decay=epsilon_decay).items()}
    alpha_min = _validate.real("alpha_min", alpha_min, low=0.0, high=alpha)
    epsilon_min = _validate.real("epsilon_min", epsilon_min, low=0.0, high=epsilon)
    alphas = _decayed(alpha, decays["alpha_decay"], alpha_min, episodes)
    epsilons = _decayed(epsilon, decays["epsilon_decay"], epsilon_min, episodes)
    low, high = np.array(t.obs_low), np.array(t.obs_high)
    rngs = seed_states(seeds)
    returns, Q = np.zeros((len(seeds), episodes)), np.zeros((len(seeds), bins ** t.n_obs, t.n_actions))
    _episodes_per_core(t, low, high, bins, Q, alphas, epsilons, gamma, rngs, returns)
    return EpisodeRuns(returns, Q, seeds, dict(agent="q_learning", task=task, episodes=episodes, bins=bins, alpha=alpha,
                                               epsilon=epsilon, gamma=gamma, alpha_min=alpha_min,
                                               epsilon_min=epsilon_min, **decays))


def greedy_returns(task: str, Q, bins: int, episodes: int = 100, seed: int = 0) -> np.ndarray:
    """Returns of ``episodes`` episodes of the greedy policy of each Q-table in ``Q`` (n, cells, actions)."""
    t = lookup(task)
    bins = _validate.integer("bins", bins, low=1, high=50)
    Q = _validate.float_array("Q", Q, shape=(None, bins ** t.n_obs, t.n_actions)).copy()
    episodes = _validate.integer("episodes", episodes, low=1, high=100_000)
    seed = _validate.integer("seed", seed, low=0, high=_validate.MAX_SEED - len(Q) + 1)  # seeds seed … seed + len(Q) − 1
    low, high = np.array(t.obs_low), np.array(t.obs_high)
    rngs = seed_states(np.arange(len(Q)) + seed)
    out = np.zeros((len(Q), episodes))
    zeros = np.zeros(episodes)
    _episodes_per_core(t, low, high, bins, Q, zeros, zeros, 0.99, rngs, out)
    return out


@jit
def _rollout(index, max_steps, low, high, theta, repeat, rng, features, actions, rewards):
    """One episode of the linear softmax policy θ on features [rescaled observation, 1], each chosen
    action held for ``repeat`` steps. Fills the decisions' rows (the row after the last holds the
    final state's features); returns (decisions, undiscounted return, terminated)."""
    n_obs, n_actions = low.shape[0], theta.shape[1]
    state, obs, logits = np.empty(4), np.empty(n_obs), np.empty(n_actions)
    _reset(index, state, rng)
    steps, n, total, terminated = 0, 0, 0.0, False
    while True:
        _observe(index, state, obs)
        for i in range(n_obs):
            features[n, i] = 2.0 * (obs[i] - low[i]) / (high[i] - low[i]) - 1.0
        features[n, n_obs] = 1.0
        if steps >= max_steps or terminated:
            return n, total, terminated
        top = -np.inf
        for a in range(n_actions):
            logits[a] = 0.0
            for i in range(n_obs + 1):
                logits[a] += features[n, i] * theta[i, a]
            top = max(top, logits[a])
        norm = 0.0
        for a in range(n_actions):
            logits[a] = fast_exp(logits[a] - top)
            norm += logits[a]
        u, a = uniform(rng) * norm, 0
        while a < n_actions - 1 and u >= logits[a]:
            u -= logits[a]
            a += 1
        reward = 0.0
        for _ in range(repeat):
            r, terminated = _step(index, state, a)
            reward += r
            steps += 1
            if terminated or steps >= max_steps:
                break
        actions[n], rewards[n] = a, reward
        total += reward
        n += 1


def _policy_setup(task, episodes, seeds, lr, gamma, action_repeat):
    t = lookup(task)
    episodes = _validate.integer("episodes", episodes, low=1, high=1_000_000)
    seeds = _validate.seeds(seeds)
    lr = _validate.real("lr", lr, low=0.0, low_open=True)
    gamma = _validate.gamma(gamma)
    repeat = _validate.integer("action_repeat", action_repeat, low=1, high=t.max_steps)
    buffers = (np.zeros((t.max_steps + 1, t.n_obs + 1)), np.zeros(t.max_steps, np.int64), np.zeros(t.max_steps))
    return t, episodes, seeds, lr, gamma, repeat, np.array(t.obs_low), np.array(t.obs_high), buffers


def reinforce(task: str, episodes: int, seeds, *, lr: float = 0.01, gamma: float = 0.99, action_repeat: int = 1,
              baseline_window: int = 10) -> EpisodeRuns:
    """REINFORCE on a linear softmax policy, one update per episode (the source's version).

    θ ← θ + lr · Σ_t γ^t (G_t − b) ∇ log π(a_t|s_t), with G_t the discounted return from decision t
    and b the mean of G over the previous ``baseline_window`` episodes (0 for the first).
    """
    t, episodes, seeds, lr, gamma, repeat, low, high, (feats, acts, rews) = _policy_setup(
        task, episodes, seeds, lr, gamma, action_repeat)
    window = _validate.integer("baseline_window", baseline_window, low=1, high=10_000)
    returns, thetas = np.zeros((len(seeds), episodes)), np.zeros((len(seeds), t.n_obs + 1, t.n_actions))
    rngs = seed_states(seeds)
    for k in range(len(seeds)):
        theta, recent = thetas[k], []
        for e in range(episodes):
            n, total, _ = _rollout(t.index, t.max_steps, low, high, theta, repeat, rngs[k], feats, acts, rews)
            returns[k, e] = total
            if n == 0:
                continue
            G = pg.discounted_returns(rews[:n], gamma)
            b = np.mean(recent) if recent else 0.0
            weights = pg.discounts(gamma, n) * (G - b)
            theta += lr * n * pg.reinforce_gradient(theta, feats[:n], acts[:n], weights, np.zeros(n))
            recent = (recent + [float(G.mean())])[-window:]
    return EpisodeRuns(returns, thetas, seeds, dict(agent="reinforce", task=task, episodes=episodes, lr=lr, gamma=gamma,
                                                    action_repeat=repeat, baseline_window=window))


def ppo(task: str, episodes: int, seeds, *, lr: float = 0.01, value_lr: float = 0.05, gamma: float = 0.99,
        lam: float = 0.95, clip: float = 0.2, epochs: int = 4, episodes_per_batch: int = 4,
        action_repeat: int = 1) -> EpisodeRuns:
    """PPO on a linear softmax policy and a linear value function over the same features.

    After every ``episodes_per_batch`` episodes: GAE advantages (normalised over the batch; a time-limit
    cut bootstraps from the value of its last state, a terminal state is worth 0), ``epochs`` full-batch
    ascent steps on the clipped surrogate, and one regression step of the value weights.
    """
    t, episodes, seeds, lr, gamma, repeat, low, high, (feats, acts, rews) = _policy_setup(
        task, episodes, seeds, lr, gamma, action_repeat)
    value_lr = _validate.real("value_lr", value_lr, low=0.0)
    lam = _validate.real("lam", lam, low=0.0, high=1.0)
    clip = _validate.real("clip", clip, low=0.0, high=1.0, low_open=True, high_open=True)
    epochs = _validate.integer("epochs", epochs, low=1, high=1000)
    per_batch = _validate.integer("episodes_per_batch", episodes_per_batch, low=1, high=10_000)
    returns, thetas = np.zeros((len(seeds), episodes)), np.zeros((len(seeds), t.n_obs + 1, t.n_actions))
    rngs = seed_states(seeds)
    for k in range(len(seeds)):
        theta, w = thetas[k], np.zeros(t.n_obs + 1)
        batch = []
        for e in range(episodes):
            n, total, terminated = _rollout(t.index, t.max_steps, low, high, theta, repeat, rngs[k], feats, acts, rews)
            returns[k, e] = total
            if n:
                values = pg.features_times(feats[:n], w)
                after = 0.0 if terminated else float(pg.features_times(feats[n:n + 1], w)[0])
                A = pg.advantages_gae(rews[:n], values, after, gamma, lam)
                batch.append((feats[:n].copy(), acts[:n].copy(), A, A + values))
            if len(batch) == per_batch or (e == episodes - 1 and batch):
                phis, actions, A, targets = (np.concatenate(parts) for parts in zip(*batch))
                A = (A - A.mean()) / (A.std() + 1e-8)
                old = fast_log(pg.policy_probabilities(theta, phis)[np.arange(len(actions)), actions])
                for _ in range(epochs):
                    theta += lr * pg.ppo_gradient(theta, old, phis, actions, A, clip)
                w += value_lr * pg.features_transpose_times(phis, targets - pg.features_times(phis, w)) / len(actions)
                batch = []
    return EpisodeRuns(returns, thetas, seeds, dict(agent="ppo", task=task, episodes=episodes, lr=lr, value_lr=value_lr,
                                                    gamma=gamma, lam=lam, clip=clip, epochs=epochs,
                                                    episodes_per_batch=per_batch, action_repeat=repeat))
