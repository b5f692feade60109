"""A learned world model (appendix A3): a small MLP from (joint angles, action) to (next angles, Δx).

R-MAX (act 13) keeps its model as a table: it knows exactly the pairs it has tried and nothing
about the others. A learned model is a function: trained on the pairs tried, it predicts every
pair, including the ones never tried, because neighbouring angles move alike. This module has

* :class:`WorldModel`: one MLP per seed (act 10's network and Adam, trained by the jitted loops of
  :mod:`._mlp_kernel`, one model per core), inputs the two angles scaled to [−1, 1] and the action
  one-hot, outputs the change of each angle (in buckets) and Δx; :meth:`WorldModel.tables` rounds its
  predictions to the nearest bucket, giving tables T̂, R̂ for every pair;
* :func:`model_errors`: how far T̂, R̂ are from the true tables, on the pairs seen and the others;
* :func:`model_based`: the learning loop. In rounds of ``round_steps`` real steps: act ε-greedily,
  refit the model on every pair tried so far, then either plan on T̂, R̂ by value iteration and act
  on the plan (``use="plan"``: the model as a simulator), or keep Q-learning and add ``imagined``
  Q-updates per real step on pairs drawn from the model (``use="dyna"``: Dyna with a learned model).

The floor must be firm: a pair's outcome, observed once, is then its outcome for ever.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from .. import _validate
from .._numba import jit
from ..constraints import Flag, Interval, Options, Widths
from ..metrics import greedy_velocity
from ..parallel import new_stop_flag, run_all
from ..planning import max_mean_cycle, value_iteration
from ..progress import progress_bar
from ..rng import randint, seed_states
from ..tables import tables
from ._core import Runs, check_memory, prepare, row_max
from ._mlp_kernel import new_workspace, predict_into, regression_steps
from .deep_q import MLP, Adam, _flat_layout
from .qlearning import q_learning_segment
from .spec import Hyperparameters, agent, discount, hyperparameter, probability

USES = ("plan", "dyna")
#: Adam steps per compiled call of a fit (a few milliseconds), between which Ctrl-C is seen
FIT_CHUNK = 256


def _crawler_geometry(mdp) -> None:
    """Refuse an MDP without the crawler's joint grid (an EmpiricalModel, say): the model's inputs are its angles."""
    if not all(hasattr(mdp, name) for name in ("n_arm", "n_hand", "decode", "grid_positions")):
        raise ValueError(f"mdp={mdp!r} is invalid: a world model needs an MDP with n_arm, n_hand, decode and grid_positions "
                         "(a CrawlerMDP), "
                         "whose joint angles are the model's inputs")


#: the largest Adam step size the world model takes: each step moves a weight by about lr
MAX_LR = 1.0


def model_inputs(mdp) -> np.ndarray:
    """The model's input for every pair (s, a), row s · n_actions + a: [arm, hand] in [−1, 1], one-hot a."""
    T, _ = tables(mdp)
    _crawler_geometry(mdp)
    n_states, n_actions = T.shape
    return np.hstack([np.repeat(mdp.grid_positions(), n_actions, axis=0), np.tile(np.eye(n_actions), (n_states, 1))])


def training_pairs(seen) -> tuple[np.ndarray, np.ndarray]:
    """``(counts, pairs)`` of the pairs each run has tried, from ``seen`` (bool, (n_runs, n_states, n_actions)):
    ``pairs[k, :counts[k]]`` are run k's rows s · n_actions + a, in order (the rest of the row is 0)."""
    flat = np.asarray(seen, dtype=bool).reshape(len(seen), -1)
    counts = flat.sum(axis=1)
    pairs = np.zeros((len(flat), max(int(counts.max()), 1)), np.int64)
    for k, row in enumerate(flat):
        pairs[k, :counts[k]] = np.flatnonzero(row)
    return counts, pairs


class WorldModel:
    """A population of MLP dynamics models, one per seed, over the pairs of ``mdp``.

    The targets of pair (s, a) with outcome (s′, r) are (Δarm, Δhand, r): the change of each angle's
    bucket and the displacement. Each model's parameters are one flat vector (the layout of
    :mod:`._mlp_kernel`); :attr:`params` gives them layer by layer.
    """

    def __init__(self, mdp, seeds, hidden=(64, 64), lr: float = 3e-3):
        T, _ = tables(mdp)
        _crawler_geometry(mdp)
        seeds = _validate.seeds(seeds)
        hidden = _validate.widths("hidden", hidden, high=4096)
        self.lr = _validate.real("lr", lr, low=0.0, high=MAX_LR, low_open=True)
        sizes = (6, *hidden, 3)  # [arm, hand] and the one-hot action in; Δarm, Δhand, r out
        n_params = sum(a * b + b for a, b in zip(sizes[:-1], sizes[1:]))
        check_memory(len(seeds) * n_params * 4 * 4.0, f"hidden={hidden} with {len(seeds)} seeds")  # θ, its gradient, Adam's m, v
        self.n_arm, self.n_hand, self.decode = mdp.n_arm, mdp.n_hand, mdp.decode
        self.n_states, self.n_actions = T.shape
        self.inputs = model_inputs(mdp).astype(np.float32)  # single precision: the small products run twice as fast
        rngs = [np.random.default_rng(np.random.SeedSequence([int(s), 3])) for s in seeds]
        initial = MLP((self.inputs.shape[1], *hidden, 3), rngs, dtype=np.float32)  # act 10's He initialisation
        self.sizes = np.array(initial.sizes, dtype=np.int64)
        self.w_at, self.b_at, n_params = _flat_layout(initial.sizes)
        self.theta = np.empty((len(seeds), n_params), dtype=np.float32)
        for k in range(len(self.sizes) - 1):
            self.theta[:, self.w_at[k]:self.b_at[k]] = initial.params[2 * k].reshape(len(seeds), -1)
            self.theta[:, self.b_at[k]:self.b_at[k] + self.sizes[k + 1]] = initial.params[2 * k + 1]
        self.m, self.v = np.zeros_like(self.theta), np.zeros_like(self.theta)
        self.adam_t = np.zeros((len(seeds), 1), dtype=np.int64)
        self.n_models = len(seeds)

    @property
    def params(self) -> list:
        """``[W1, b1, W2, b2, …]``, W of shape (n_models, fan_in, fan_out), b (n_models, fan_out): views of θ."""
        out = []
        for k in range(len(self.sizes) - 1):
            fan_in, fan_out = self.sizes[k], self.sizes[k + 1]
            out.append(self.theta[:, self.w_at[k]:self.b_at[k]].reshape(self.n_models, fan_in, fan_out))
            out.append(self.theta[:, self.b_at[k]:self.b_at[k] + fan_out])
        return out

    def targets(self, pairs, next_states, rewards) -> np.ndarray:
        """(Δarm, Δhand, r) of observed transitions: pairs are rows s · n_actions + a."""
        s = np.asarray(pairs) // self.n_actions
        (i, j), (i2, j2) = self.decode(s), self.decode(np.asarray(next_states))
        return np.stack([i2 - i, j2 - j, rewards], axis=-1).astype(np.float32)

    def fit(self, pairs, targets, counts, steps: int, batch: int, rngs) -> float:
        """``steps`` Adam steps on the mean squared error, each on a minibatch of ``batch`` of each model's
        ``counts[k]`` data (rows ``pairs[k, :counts[k]]``, targets ``targets[k, :counts[k]]``), drawn with
        model k's own generator ``rngs[k]`` (so a model's training does not depend on the others').
        Returns the last minibatch's mean loss over the models, before its step."""
        steps = _validate.integer("steps", steps, low=0, high=10**7)
        batch = _validate.integer("batch", batch, low=1, high=10**6)
        _validate.memory(self.n_models * steps * batch * 8.0, f"steps={steps} with batch={batch} for {self.n_models} models")
        counts = np.asarray(counts)
        if len(rngs) != self.n_models or counts.shape != (self.n_models,) or (counts < 1).any():
            raise ValueError(f"rngs and counts are invalid: expected {self.n_models} generators and {self.n_models} "
                             "positive counts, one per model")
        self._check_data(pairs, targets, counts)
        # each model's minibatch indices, as one draw per step would give them (the same stream)
        picks = [(rng.random((steps, batch)) * counts[k]).astype(np.int64) for k, rng in enumerate(rngs)]
        pairs, targets = np.ascontiguousarray(pairs, dtype=np.int64), np.ascontiguousarray(targets, dtype=np.float32)
        losses = np.zeros(self.n_models)
        grads = np.zeros_like(self.theta)
        stop = new_stop_flag()

        def train(k):
            workspace = new_workspace(self.sizes, batch, False, self.theta[k, :1])
            for lo in range(0, steps, FIT_CHUNK):  # a compiled call per chunk, so that Ctrl-C is seen between them
                if stop[0]:
                    return
                losses[k] = regression_steps(self.theta[k], grads[k], self.m[k], self.v[k], self.adam_t[k], self.sizes,
                                             self.w_at, self.b_at, self.inputs, pairs[k], targets[k],
                                             picks[k][lo:lo + FIT_CHUNK], self.lr, Adam.BETA1, Adam.BETA2, Adam.EPS,
                                             workspace)

        run_all(train, self.n_models, stop=stop)
        return float(losses.mean()) if steps else 0.0

    def _check_data(self, pairs, targets, counts) -> None:
        """Refuse training data a model cannot index: each model's first ``counts[k]`` pairs must be pairs of the MDP."""
        n_pairs = self.n_states * self.n_actions
        pairs = _validate.int_array("pairs", pairs, ndim=2)
        if pairs.shape[0] != self.n_models or not np.issubdtype(np.asarray(counts).dtype, np.integer) \
                or counts.max() > pairs.shape[1]:
            raise ValueError(f"pairs of shape {pairs.shape} is invalid with counts={counts.tolist()}: expected integer "
                             f"counts and ({self.n_models}, n) pairs with n >= every count, one row of pair indices per model")
        used = np.arange(pairs.shape[1]) < counts[:, None]
        if pairs[used].min() < 0 or pairs[used].max() >= n_pairs:
            raise ValueError(f"pairs is invalid: pair indices s · n_actions + a must lie in [0, {n_pairs - 1}]")
        _validate.float_array("targets", targets, shape=(self.n_models, pairs.shape[1], 3))

    def predict(self) -> np.ndarray:
        """The raw predictions (n_models, n_pairs, 3) for every pair."""
        out = np.empty((self.n_models, self.inputs.shape[0], 3), dtype=np.float32)
        for k in range(self.n_models):
            predict_into(self.theta[k], self.sizes, self.w_at, self.b_at, self.inputs, out[k])
        return out

    def tables(self) -> tuple[np.ndarray, np.ndarray]:
        """T̂ (n_models, n_states, n_actions) with each angle rounded to the nearest bucket in range, and R̂."""
        out = self.predict()
        if not np.isfinite(out).all():  # the weights have diverged: a table of NaN is no model
            raise ValueError(f"lr={self.lr!r} is invalid: the world model's training diverged (its predictions are NaN "
                             "or infinite); lower lr")
        s = np.arange(self.n_states * self.n_actions) // self.n_actions
        i, j = self.decode(s)
        i2 = np.clip(np.rint(i + out[:, :, 0]), 0, self.n_arm - 1).astype(np.int64)
        j2 = np.clip(np.rint(j + out[:, :, 1]), 0, self.n_hand - 1).astype(np.int64)
        shape = (self.n_models, self.n_states, self.n_actions)
        return (i2 * self.n_hand + j2).reshape(shape), out[:, :, 2].reshape(shape).astype(np.float64)


def model_errors(mdp, T_hat, R_hat, seen) -> dict:
    """How far a model's tables are from the true ones, on the pairs ``seen`` (bool, like T) and the rest.

    Returns the share of pairs whose predicted next state is wrong and the root-mean-square error of the
    predicted reward, each over the seen pairs and the unseen ones (NaN where there are none).
    """
    T, R = tables(mdp)
    T_hat = _validate.int_array("T_hat", T_hat, low=0, high=T.shape[0] - 1, ndim=2)
    R_hat = _validate.float_array("R_hat", R_hat, shape=T.shape)  # a NaN prediction is no error to measure
    seen = np.asarray(seen)
    if seen.dtype != np.bool_:  # 0.5 is not a yes
        raise ValueError(f"seen of dtype {seen.dtype} is invalid: expected a boolean array (True where a pair was tried)")
    if T_hat.shape != T.shape or seen.shape != T.shape:
        raise ValueError(f"T_hat, R_hat and seen of shapes {T_hat.shape}, {R_hat.shape}, {seen.shape} are invalid: "
                         f"expected {T.shape}")

    def part(mask):
        if not mask.any():
            return np.nan, np.nan
        return float(np.mean(T_hat[mask] != T[mask])), float(np.sqrt(np.mean((R_hat[mask] - R[mask]) ** 2)))

    (wrong_seen, rmse_seen), (wrong_unseen, rmse_unseen) = part(seen), part(~seen)
    return dict(wrong_next_seen=wrong_seen, wrong_next_unseen=wrong_unseen, reward_rmse_seen=rmse_seen,
                reward_rmse_unseen=rmse_unseen, share_seen=float(seen.mean()))


@jit
def imagined_updates(Q, T_hat, R_hat, n, alpha, gamma, rng):
    """``n`` Q-learning updates on pairs drawn uniformly from all pairs, with the model's outcomes."""
    n_states, n_actions = Q.shape
    for _ in range(n):
        s, a = randint(rng, n_states), randint(rng, n_actions)
        Q[s, a] += alpha * (R_hat[s, a] + gamma * row_max(Q, T_hat[s, a]) - Q[s, a])


#: imagined updates per compiled call (a few milliseconds), so that Ctrl-C is seen between calls
IMAGINED_CHUNK = 2**20


@dataclass(frozen=True, kw_only=True)
class ModelBased(Hyperparameters):
    """The world-model agent's hyperparameters (see :func:`model_based`)."""

    use: str = hyperparameter("plan", Options(USES))
    round_steps: int = hyperparameter(2000, Interval(int, 1, 10**9))
    epsilon: float = probability(0.1)
    alpha: float = hyperparameter(0.5, Interval(float, 0.0, 1.0, closed="right"))
    gamma: float = discount()
    imagined: int = hyperparameter(10, Interval(int, 0, 10_000))
    fit_steps: int = hyperparameter(300, Interval(int, 1, 1_000_000))
    batch: int = hyperparameter(128, Interval(int, 1, 100_000))
    hidden: tuple = hyperparameter((64, 64), Widths(4096))
    lr: float = hyperparameter(3e-3, Interval(float, 0.0, MAX_LR, closed="right"))
    trust_seen: bool = hyperparameter(False, Flag())


@agent(ModelBased)
def model_based(mdp, budget: int, seeds, hp: ModelBased, progress: bool) -> Runs:
    """Learn the crawler with an MLP world model, one run per seed (the models train together).

    The hyperparameters (``use`` … ``trust_seen``) are keyword only, declared in :class:`ModelBased`.

    Parameters
    ----------
    mdp : CrawlerMDP with a firm floor
    budget : int ≥ 1
        Real steps per run.
    seeds : iterable of distinct non-negative ints
    use : {'plan', 'dyna'}
        ``plan``: after each round, value iteration on the model's tables (γ) gives Q, and the agent acts
        ε-greedily on it. ``dyna``: Q-learning (α, γ) on the real steps, plus ``imagined`` updates per real
        step on pairs drawn from the model, after each round.
    round_steps : int ≥ 1
        Real steps between model fits.
    epsilon, alpha, gamma : float
    imagined : int ≥ 0
        Imagined updates per real step (``dyna``).
    fit_steps, batch : int ≥ 1
        Adam steps per round, and minibatch size.
    hidden, lr
        The MLP's hidden layer sizes and Adam's step size.
    trust_seen : bool
        Plan with the observed outcome on the pairs tried, and the model's prediction only on the others
        (by default the model's tables are its predictions everywhere).
    progress : bool
        Show a progress bar over rounds.

    Returns
    -------
    Runs
        ``model`` holds, per round, the real steps so far (``steps``), the errors of :func:`model_errors`
        per run (``errors``, a list of lists of dicts), the model's own v̂* by Karp on its tables
        (``believed_v``) and the true velocity of its greedy policy (``true_v``), each (n_rounds, n_runs).
    """
    setup = prepare(mdp, budget, seeds, firm_floor="the world-model agent")
    _crawler_geometry(mdp)
    T, R, start, seeds, stop = setup.T, setup.R, setup.start, setup.seeds, setup.stop
    use, round_steps, epsilon, alpha, gamma, imagined = hp.use, hp.round_steps, hp.epsilon, hp.alpha, hp.gamma, hp.imagined
    fit_steps, batch, hidden, lr, trust_seen = hp.fit_steps, hp.batch, hp.hidden, hp.lr, hp.trust_seen
    setup.check_memory(budget * 8.0 + T.size * 40.0)
    # a fit's minibatch through the layers: inputs, each layer's activations and their gradients, per model
    setup.check_memory(batch * (sum(hidden) + 9) * 4 * 4.0, f"batch={batch} with hidden={hidden} for {len(seeds)} seeds")
    model = WorldModel(mdp, seeds, hidden=hidden, lr=lr)

    n = len(seeds)
    rewards, Q, N = np.zeros((n, budget)), np.zeros((n,) + T.shape), np.zeros((n,) + T.shape, np.int64)
    rngs = seed_states(seeds)
    fit_rngs = [np.random.default_rng(np.random.SeedSequence([int(seed), 4])) for seed in seeds]
    states = np.full(n, start)
    history = dict(steps=[], errors=[], believed_v=[], true_v=[])
    learn_alpha = alpha if use == "dyna" else 0.0  # the planner does not learn from single steps: it re-plans
    bounds = list(range(0, budget, round_steps)) + [budget]
    bar = progress_bar(progress, len(bounds) - 1, f"world model ({use})", "round")
    values = np.zeros((n, T.shape[0]))
    try:
        for lo, hi in zip(bounds[:-1], bounds[1:]):
            def segment(k, lo=lo, hi=hi):  # on a worker thread, so that Ctrl-C raises the stop flag the segment polls
                states[k] = q_learning_segment(setup.outcomes, int(states[k]), hi - lo, alpha=learn_alpha, gamma=gamma, epsilon=epsilon,
                                               rng=rngs[k], Q=Q[k], N=N[k], rewards=rewards[k, lo:hi], stop=stop)

            run_all(segment, n, stop=stop)
            # every pair tried so far, with its (deterministic) outcome, is the training set
            seen = N > 0
            counts, pairs = training_pairs(seen)
            model.fit(pairs, model.targets(pairs, T.ravel()[pairs], R.ravel()[pairs]), counts, fit_steps, batch, fit_rngs)
            T_hat, R_hat = model.tables()
            errors = [model_errors(mdp, T_hat[k], R_hat[k], seen[k]) for k in range(n)]  # of the model itself
            if trust_seen:
                T_hat, R_hat = np.where(seen, T, T_hat), np.where(seen, R, R_hat)
            believed, true_v = [], []
            for k in range(n):
                imagined_world = SimpleNamespace(T=T_hat[k], R=R_hat[k], start=start)
                if use == "plan":
                    plan = value_iteration(imagined_world, gamma=gamma, tol=1e-6, V0=values[k])
                    values[k], Q[k] = plan.V, plan.Q
                else:
                    total = imagined * (hi - lo)  # in chunks: the same draws and updates, one stream per run
                    for done in range(0, total, IMAGINED_CHUNK):
                        imagined_updates(Q[k], T_hat[k], R_hat[k], min(IMAGINED_CHUNK, total - done), alpha, gamma, rngs[k])
                believed.append(max_mean_cycle(imagined_world))
                true_v.append(float(greedy_velocity(mdp, Q[k])))
            history["steps"].append(hi)
            history["errors"].append(errors)
            history["believed_v"].append(believed)
            history["true_v"].append(true_v)
            bar.update(1)
    finally:  # on Ctrl-C too: the bar's line is finished before anything else is printed
        bar.close()
    history["believed_v"], history["true_v"] = np.array(history["believed_v"]), np.array(history["true_v"])
    config = dict(agent=f"world_model_{use}", budget=budget, **hp.as_dict())
    return Runs(rewards, Q, N, seeds, np.zeros((n, 0, T.shape[0])), config, history)
