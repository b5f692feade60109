"""A deep Q-network in NumPy (Mnih et al. 2015), small enough to read in one sitting.

Every array carries a leading *seed* axis, so a population of independent networks trains in
one loop with batched matrix products (:mod:`crawlerlib.products`: the textbook sums in a fixed
order, so a network is the same on every CPU, which BLAS's kernels would not make it). The pieces:

* :class:`MLP`: a multilayer perceptron with ReLU hidden layers; ``forward`` keeps what
  ``backward`` needs, and ``backward`` is the chain rule written out layer by layer;
* :class:`Adam`: the Adam optimizer (Kingma & Ba 2015) on a list of parameter arrays;
* :class:`ReplayBuffer`: a ring buffer of transitions, sampled uniformly;
* :func:`dqn`: the training loop, with a target network synced every ``target_sync`` steps::

      a ← ε-greedy in Q(φ(s); θ)            s', r ← env(s, a);   store (s, a, r, s')
      every train_every steps:  sample a batch (s_j, a_j, r_j, s'_j)
          y_j = r_j + γ max_a' Q(φ(s'_j); θ⁻)          (θ⁻: the target network)
          θ ← Adam step on  mean_j  huber(Q(φ(s_j), a_j; θ) − y_j)
      every target_sync steps:  θ⁻ ← θ

That loop is the reference (``implementation="numpy"``). By default :func:`dqn` runs the same
algorithm, on the same random numbers, as one jitted loop per network (:mod:`._dqn_kernel`), the
networks on all cores: several times faster, and in float64 equal to the reference to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..constraints import FloatType, Interval, Optional, Options, Widths
from ..elementary import power
from ..parallel import new_stop_flag, run_all
from ..products import matmul, matmul_nt, matmul_tn
from ..progress import progress_bar
from ._core import Runs, exploration_schedule, prepare
from ._dqn_kernel import dqn_segment, target_table
from .schedules import Schedule
from .spec import Hyperparameters, ScheduleIn, agent, discount, hyperparameter, probability

FEATURES = ("angles", "one_hot")
#: ``numba``: one jitted loop per network (:mod:`._dqn_kernel`), the default; ``numpy``: the
#: population in one NumPy loop of batched products, the readable reference it is tested against
IMPLEMENTATIONS = ("numba", "numpy")
#: each network draws its random numbers a block of steps at a time (both implementations alike)
BLOCK = 4096


def state_features(mdp, kind: str = "angles") -> np.ndarray:
    """Feature vector φ(s) of every state: (n_states, d).

    ``angles``: the arm and hand bucket positions scaled to [−1, 1] (d = 2), the case where
    generalisation between neighbouring states could help. ``one_hot``: d = n_states, a
    lookup table in disguise.
    """
    n_states = np.shape(mdp.R)[0]
    if kind == "one_hot":
        return np.eye(n_states)
    if kind != "angles":
        raise ValueError(f"features={kind!r} is invalid: expected one of {FEATURES}")
    if not hasattr(mdp, "grid_positions"):
        raise ValueError("features='angles' needs an MDP with the crawler's joint grid (grid_positions: a CrawlerMDP)")
    return mdp.grid_positions()


class MLP:
    """A population of MLPs: ``params`` = [W1, b1, W2, b2, …], W of shape (n_nets, fan_in, fan_out)."""

    def __init__(self, sizes, rngs, dtype=np.float64):
        self.sizes = tuple(int(n) for n in sizes)
        if len(self.sizes) < 2 or min(self.sizes) < 1:
            raise ValueError(f"sizes={sizes!r} is invalid: expected at least an input and an output size, all >= 1")
        self.params = []
        for fan_in, fan_out in zip(self.sizes[:-1], self.sizes[1:]):
            scale = np.sqrt(2.0 / fan_in)  # He initialisation for ReLU layers
            self.params.append(np.stack([rng.normal(0.0, scale, (fan_in, fan_out)) for rng in rngs]).astype(dtype))
            self.params.append(np.zeros((len(rngs), fan_out), dtype=dtype))

    def _input_layer(self, x):
        """The first layer's pre-activation x W1 + b1."""
        return matmul(x, self.params[0]) + self.params[1][:, None, :]

    def _input_gradient(self, x, delta):
        """dL/dW1 = xᵀ δ."""
        return matmul_tn(x, delta)

    def forward(self, x):
        """Outputs (n_nets, batch, out) for inputs (n_nets, batch, in), and the cache for backward."""
        n_layers = len(self.params) // 2
        z = self._input_layer(x)
        cache = [x, z]
        for k in range(1, n_layers):
            W, b = self.params[2 * k], self.params[2 * k + 1]
            z = matmul(np.maximum(z, 0.0), W) + b[:, None, :]
            cache.append(z)
        return z, cache

    def backward(self, cache, d_out):
        """Gradients of the loss w.r.t. every parameter, given dL/d(output) of shape (n_nets, batch, out)."""
        grads = [None] * len(self.params)
        n_layers = len(self.params) // 2
        delta = d_out
        for k in reversed(range(1, n_layers)):
            z_in = cache[k]  # the pre-activation of layer k − 1
            grads[2 * k] = matmul_tn(np.maximum(z_in, 0.0), delta)            # dL/dW = h_inᵀ δ
            grads[2 * k + 1] = delta.sum(axis=1)                               # dL/db = Σ_batch δ
            delta = matmul_nt(delta, self.params[2 * k]) * (z_in > 0)          # back through W and ReLU
        grads[0], grads[1] = self._input_gradient(cache[0], delta), delta.sum(axis=1)
        return grads

    def copy_params(self):
        return [p.copy() for p in self.params]


class OneHotMLP(MLP):
    """An MLP on one-hot states, taking state *indices*: the same function as ``MLP`` on ``np.eye(n)[s]``.

    The product one_hot(s) @ W1 is row s of W1, so the first layer is a lookup (an embedding),
    and its gradient touches only the rows of the states in the batch. ``backward`` returns that
    gradient as :class:`SparseRows`; :class:`Adam` then updates only those rows (the "lazy" Adam
    of embedding layers, PyTorch's ``SparseAdam``). That makes a one-hot DQN on 1,872 states as
    fast as the angle DQN; the dense version would spend its time multiplying by zeros.
    """

    def _input_layer(self, x):
        """one_hot(x) W1 + b1 is row x of W1, plus b1: a lookup, for state indices ``x`` (n_nets, batch)."""
        return self.params[0][np.arange(x.shape[0])[:, None], x] + self.params[1][:, None, :]

    def _input_gradient(self, x, delta):
        """dL/dW1[s] is the sum of δ over the batch entries with state s: kept sparse."""
        return SparseRows(x, delta)


class SparseRows:
    """The gradient of a lookup table: ``values[n, j]`` is added to row ``index[n, j]`` of network n."""

    def __init__(self, index, values):
        self.index, self.values = index, values

    def combined(self, n_rows: int):
        """Flat row keys (network · n_rows + row), unique, and the summed gradient of each."""
        keys = (np.arange(self.index.shape[0])[:, None] * n_rows + self.index).ravel()
        unique, inverse = np.unique(keys, return_inverse=True)
        summed = np.zeros((unique.size, self.values.shape[-1]), dtype=self.values.dtype)
        np.add.at(summed, inverse, self.values.reshape(-1, self.values.shape[-1]))
        return unique, summed

    def dense(self, shape):
        out = np.zeros(shape, dtype=self.values.dtype)
        np.add.at(out, (np.arange(self.index.shape[0])[:, None], self.index), self.values)
        return out


class Adam:
    """Adam: m ← β1 m + (1−β1) g;  v ← β2 v + (1−β2) g²;  θ ← θ − lr · m̂ / (√v̂ + ε)."""

    #: Kingma & Ba's defaults, which both implementations of :func:`dqn` train with
    BETA1, BETA2, EPS = 0.9, 0.999, 1e-8

    def __init__(self, params, lr: float = 1e-3, beta1: float = BETA1, beta2: float = BETA2, eps: float = EPS):
        self.lr = _validate.real("lr", lr, low=0.0, low_open=True)
        self.beta1, self.beta2, self.eps = beta1, beta2, eps
        self.m = [np.zeros_like(p) for p in params]
        self.v = [np.zeros_like(p) for p in params]
        self.t = 0

    def step(self, params, grads) -> None:
        self.t += 1
        # the bias corrections m̂ = m/(1−β1ᵗ), v̂ = v/(1−β2ᵗ), folded into one step size
        correction = np.sqrt(1 - power(self.beta2, self.t)) / (1 - power(self.beta1, self.t))
        eps = self.eps * np.sqrt(1 - power(self.beta2, self.t))
        for p, g, m, v in zip(params, grads, self.m, self.v):
            if isinstance(g, SparseRows):  # lazy: only the rows in the batch move (moments included)
                keys, g_rows = g.combined(p.shape[1])
                flat_p, flat_m, flat_v = (a.reshape(-1, a.shape[-1]) for a in (p, m, v))
                flat_m[keys] = self.beta1 * flat_m[keys] + (1 - self.beta1) * g_rows
                flat_v[keys] = self.beta2 * flat_v[keys] + (1 - self.beta2) * np.square(g_rows)
                flat_p[keys] -= (self.lr * correction) * flat_m[keys] / (np.sqrt(flat_v[keys]) + eps)
                continue
            m *= self.beta1
            m += (1 - self.beta1) * g
            v *= self.beta2
            v += (1 - self.beta2) * np.square(g)
            p -= (self.lr * correction) * m / (np.sqrt(v) + eps)


class ReplayBuffer:
    """One ring buffer of (s, a, r, s') per network; when full, a new transition replaces the oldest."""

    def __init__(self, n_nets: int, capacity: int):
        self.capacity = _validate.positive_int("capacity", capacity)
        self.states = np.zeros((n_nets, capacity), dtype=np.int64)
        self.actions = np.zeros((n_nets, capacity), dtype=np.int64)
        self.rewards = np.zeros((n_nets, capacity))
        self.next_states = np.zeros((n_nets, capacity), dtype=np.int64)
        self.size, self.position = 0, 0

    def add(self, s, a, r, s_next) -> None:
        k = self.position
        self.states[:, k], self.actions[:, k], self.rewards[:, k], self.next_states[:, k] = s, a, r, s_next
        self.position = (k + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, uniforms):
        """Indices drawn uniformly from the stored transitions, given uniforms in [0, 1) of shape
        (n_nets, batch) (each network's own random numbers), and the transitions at them."""
        idx = (uniforms * self.size).astype(np.int64)
        rows = np.arange(idx.shape[0])[:, None]
        return idx, (self.states[rows, idx], self.actions[rows, idx], self.rewards[rows, idx], self.next_states[rows, idx])


def _random_block(rng, steps, n_actions, batch, train_every):
    """One network's random numbers for ``steps`` steps: ε draws, random actions, tie-break
    noise, and the uniforms of the minibatches of the gradient steps in the block."""
    return (rng.random(steps), rng.integers(0, n_actions, steps), rng.random((steps, n_actions)),
            rng.random((steps // train_every + 1, batch)))


def _huber_grad(delta, kind):
    return np.clip(delta, -1.0, 1.0) if kind == "huber" else delta


@dataclass(frozen=True, kw_only=True)
class DQN(Hyperparameters):
    """The DQN's hyperparameters (see :func:`dqn`)."""

    hidden: tuple = hyperparameter((64, 64), Widths(4096, empty=True))
    features: str = hyperparameter("angles", Options(FEATURES))
    lr: float = hyperparameter(1e-3, Interval(float, 0.0, None, closed="right"))
    batch: int = hyperparameter(32, Interval(int, 1, ("buffer", 50_000)))
    buffer: int = hyperparameter(50_000, Interval(int, 1))
    target_sync: int = hyperparameter(1_000, Interval(int, 1))
    train_every: int = hyperparameter(4, Interval(int, 1))
    warmup: int = hyperparameter(1_000, Interval(int, 1))
    gamma: float = discount()
    loss: str = hyperparameter("huber", Options(("huber", "mse")))
    eps_start: float = probability(1.0)
    eps_end: float = probability(0.05)
    eps_decay: int | None = hyperparameter(None, Optional(Interval(int, 1)))
    epsilon: Schedule | None = hyperparameter(None, Optional(ScheduleIn(Interval(float, 0.0, 1.0))))
    reward_window: int = hyperparameter(1, Interval(int, 1, "budget"))
    dtype: type = hyperparameter(np.float32, FloatType())
    implementation: str = hyperparameter("numba", Options(IMPLEMENTATIONS))


@agent(DQN)
def dqn(mdp, budget: int, seeds, hp: DQN, progress: bool) -> Runs:
    """Train one DQN per seed on ``mdp``; returns per-step rewards and each network's final Q-table.

    Every hyperparameter (``hidden`` … ``implementation``) is keyword only, declared in :class:`DQN`.

    Parameters
    ----------
    mdp : CrawlerMDP (or any MDP with tables; ``features='one_hot'`` then)
    budget : int ≥ 1
        Environment steps per run.
    seeds : iterable of distinct non-negative ints
    hidden : tuple of ints
        Hidden layer widths (ReLU).
    features : {'angles', 'one_hot'}
        State representation, see :func:`state_features`.
    lr, batch, buffer, target_sync, train_every, warmup
        Adam step size, minibatch size, replay capacity, target-network sync period, steps per
        gradient step, and transitions collected before training starts.
    gamma : float in [0, 1)
    loss : {'huber', 'mse'}
    eps_start, eps_end, eps_decay, epsilon
        The ε schedule, as for :func:`crawlerlib.agents.q_learning`.
    reward_window : int ≥ 1
        Train on the mean Δx of the last ``reward_window`` steps instead of Δx (reward shaping);
        the returned ``rewards`` are always the true Δx.
    dtype : numpy dtype
        Precision of the networks (float32 by default, for speed; the tests check the
        gradients in float64).
    progress : bool
        Show a progress bar (over the networks; over the steps for ``implementation='numpy'``).
    implementation : {'numba', 'numpy'}
        The jitted loop (fast; every network on its own core) or the NumPy reference. Both draw
        the same random numbers; in float64 they train the same networks (to rounding).

    Returns
    -------
    Runs
        ``Q`` is every network's Q(φ(s), ·) over all states at the end; ``config['sync_steps']``
        lists the steps at which the target network was synced.
    """
    setup = prepare(mdp, budget, seeds, firm_floor="dqn")
    T, R, start, seeds = setup.T, setup.R, setup.start, setup.seeds
    hidden, features, lr, buffer, batch = hp.hidden, hp.features, hp.lr, hp.buffer, hp.batch
    target_sync, train_every, warmup, gamma, dtype = hp.target_sync, hp.train_every, hp.warmup, hp.gamma, hp.dtype
    explore = exploration_schedule(budget, hp)
    n, (n_states, n_actions) = len(seeds), T.shape
    capacity = min(buffer, budget)  # never holds more than the run's transitions: the same samples, less memory
    widest = max((n_states if features == "one_hot" else 2, *hidden, n_actions))
    setup.check_memory(budget * 16.0 + capacity * 32.0 + 4096 * batch * 8.0 / train_every + 4 * batch * widest * 8.0
                       + (n_states * max(hidden[0], 1) * 24.0 if features == "one_hot" else 0),
                       f"budget={budget} with {n} seeds, buffer and batch={batch}")
    one_hot = features == "one_hot"
    # a one-hot input is a state index: the network looks rows up instead of multiplying by zeros
    phi = np.arange(n_states) if one_hot else state_features(mdp, features).astype(dtype)

    rngs = [np.random.default_rng(np.random.SeedSequence(int(seed))) for seed in seeds]
    net = (OneHotMLP if one_hot else MLP)((n_states if one_hot else phi.shape[1], *hidden, n_actions), rngs, dtype=dtype)
    epsilons = explore(np.arange(budget))
    settings = dict(T=T, R=R, start=start, phi=phi, one_hot=one_hot, rngs=rngs, epsilons=epsilons, capacity=capacity,
                    batch=batch, train_every=train_every, warmup=warmup, target_sync=target_sync, gamma=gamma,
                    lr=lr, loss=hp.loss, reward_window=hp.reward_window, progress=progress)
    train = _train_numpy if hp.implementation == "numpy" else _train_jitted
    rewards, target_params = train(net, **settings)
    q_table, _ = net.forward(np.broadcast_to(phi, (n, *phi.shape)))
    config = dict(agent="dqn", budget=budget, **hp.as_dict(), schedule=explore,
                  sync_steps=list(range(target_sync, budget + 1, target_sync)))
    visits = np.zeros((n, n_states, n_actions), dtype=np.int64)
    return Runs(rewards, q_table, visits, seeds, np.zeros((n, 0, n_states)), config,
                       dict(target=target_params, params=net.params))


def _train_numpy(net, T, R, start, phi, one_hot, rngs, epsilons, capacity, batch, train_every, warmup, target_sync,
                 gamma, lr, loss, reward_window, progress):
    """The population's steps in one Python loop of batched NumPy products; trains ``net`` in place.

    Returns the true rewards (n_nets, budget) and the target network's final parameters.
    """
    n, budget, dtype = len(rngs), len(epsilons), net.params[0].dtype
    n_actions = T.shape[1]
    target_net = type(net).__new__(type(net))  # the same architecture; its parameters θ⁻ are replaced at every sync
    target_net.params = net.copy_params()
    adam = Adam(net.params, lr=lr)
    memory = ReplayBuffer(n, capacity)
    s = np.full(n, start)
    rewards = np.empty((n, budget))
    recent = np.zeros((n, reward_window))
    bar = progress_bar(progress, budget, "DQN", "step", unit_scale=True)
    for t in range(budget):  # a Python loop: Ctrl-C interrupts it between any two steps
        if t % BLOCK == 0:
            bar.update(min(BLOCK, budget - t))
            draws = [_random_block(rng, BLOCK, n_actions, batch, train_every) for rng in rngs]
            explore_u, random_a, tie_noise, batch_u = (np.stack(parts) for parts in zip(*draws))
        k = t % BLOCK
        q, _ = net.forward(phi[s][:, None] if one_hot else phi[s][:, None, :])
        q = q[:, 0]
        greedy = np.argmax((q == q.max(axis=1, keepdims=True)) * (1.0 + tie_noise[:, k]), axis=1)  # random ties
        a = np.where(explore_u[:, k] < epsilons[t], random_a[:, k], greedy)
        s_next, r = T[s, a], R[s, a]
        rewards[:, t] = r
        recent[:, t % reward_window] = r
        shaped = recent.sum(axis=1) / min(t + 1, reward_window)
        memory.add(s, a, shaped, s_next)
        s = s_next
        if memory.size >= warmup and t % train_every == 0:
            _, (bs, ba, br, bs2) = memory.sample(batch_u[:, k // train_every])
            q_next, _ = target_net.forward(phi[bs2])
            y = (br + gamma * q_next.max(axis=2)).astype(dtype)
            q_all, cache = net.forward(phi[bs])
            chosen = np.take_along_axis(q_all, ba[:, :, None], axis=2)[:, :, 0]
            d_out = np.zeros_like(q_all)
            np.put_along_axis(d_out, ba[:, :, None], (_huber_grad(chosen - y, loss) / batch)[:, :, None], axis=2)
            adam.step(net.params, net.backward(cache, d_out))
        if (t + 1) % target_sync == 0:
            target_net.params = net.copy_params()
    bar.close()
    return rewards, target_net.params


def _flat_layout(sizes):
    """Where each layer's W and b start in the flat parameter vector θ = (W1, b1, W2, b2, …), and its length."""
    w_at, b_at, at = [], [], 0
    for fan_in, fan_out in zip(sizes[:-1], sizes[1:]):
        w_at.append(at)
        at += fan_in * fan_out
        b_at.append(at)
        at += fan_out
    return np.array(w_at, dtype=np.int64), np.array(b_at, dtype=np.int64), at


def _train_jitted(net, T, R, start, phi, one_hot, rngs, epsilons, capacity, batch, train_every, warmup, target_sync,
                  gamma, lr, loss, reward_window, progress):
    """Each network's steps in the jitted loop of :mod:`._dqn_kernel`, the networks on all cores.

    The same contract as :func:`_train_numpy`; ``net.params`` hold the trained networks afterwards.
    """
    n, budget, dtype = len(rngs), len(epsilons), net.params[0].dtype
    sizes = np.array(net.sizes, dtype=np.int64)
    n_layers, n_states, n_actions, width = len(sizes) - 1, T.shape[0], T.shape[1], int(sizes.max())
    w_at, b_at, n_params = _flat_layout(net.sizes)
    theta = np.empty((n, n_params), dtype=dtype)
    for k in range(n_layers):
        theta[:, w_at[k]:b_at[k]] = net.params[2 * k].reshape(n, -1)
        theta[:, b_at[k]:b_at[k] + sizes[k + 1]] = net.params[2 * k + 1]
    target = theta.copy()
    features = np.zeros((1, 1), dtype=dtype) if one_hot else np.ascontiguousarray(phi)  # unused on one-hot states
    rewards = np.empty((n, budget))
    huber = loss == "huber"
    stop = new_stop_flag()
    # dqn_segment's groups of arguments (see its docstring)
    world, layout = (T, R, features, one_hot), (sizes, w_at, b_at)
    settings = (gamma, lr, Adam.BETA1, Adam.BETA2, Adam.EPS, huber, batch, train_every, warmup, target_sync)

    def run_one(i):
        rng = rngs[i]
        grad, m, v = (np.zeros(n_params, dtype=dtype) for _ in range(3))
        adam_t, state, fill = np.zeros(1, dtype=np.int64), np.array([start], dtype=np.int64), np.zeros(2, dtype=np.int64)
        memory = (np.zeros(capacity, dtype=np.int64), np.zeros(capacity, dtype=np.int64), np.zeros(capacity),
                  np.zeros(capacity, dtype=np.int64), fill)
        scratch = (np.zeros((n_layers + 1, width), dtype=dtype), np.zeros(n_states, dtype=np.int8),
                   np.zeros(batch, dtype=np.int64), np.zeros(batch, dtype=np.int64), np.zeros(batch, dtype=np.int64),
                   np.zeros(batch, dtype=dtype))  # z, touched, touched_rows, bs, ba, by
        target_max = np.zeros(n_states, dtype=dtype)
        run = (target_max, state, np.zeros(reward_window), rewards[i], epsilons)
        weights = (theta[i], target[i], grad, m, v, adam_t)
        target_table(target[i], sizes, w_at, b_at, features, one_hot, target_max)
        for t_from in range(0, budget, BLOCK):
            if stop[0]:
                return
            noise = _random_block(rng, BLOCK, n_actions, batch, train_every)  # explore_u, random_a, tie_noise, batch_u
            dqn_segment(t_from, min(t_from + BLOCK, budget), world, layout, weights, memory, run, noise, settings, scratch)

    run_all(run_one, n, progress="DQN" if progress else False, stop=stop)
    params, target_params = [], []
    for k in range(n_layers):
        fan_in, fan_out = sizes[k], sizes[k + 1]
        for flat, out in ((theta, params), (target, target_params)):
            out.append(flat[:, w_at[k]:b_at[k]].reshape(n, fan_in, fan_out).copy())
            out.append(flat[:, b_at[k]:b_at[k] + fan_out].copy())
    net.params = params
    return rewards, target_params
