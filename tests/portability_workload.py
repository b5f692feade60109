"""Short runs of every float-heavy computation of the course, each reduced to a SHA-256 of its results.

``python tests/portability_workload.py [NAME ...]`` prints a JSON object {name: hash}.
``tests/test_every_machine.py`` runs it under emulations of other CPUs (OpenBLAS kernels, numba's
generic CPU, glibc and NumPy without AVX2/FMA, one thread) and requires the same hashes everywhere.
Each entry is small (well under a second once compiled); together they touch every agent, planner,
search and learner whose floats reach a printed number, a figure or a verdict.
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np


def _digest(*values) -> str:
    h = hashlib.sha256()

    def feed(v):
        if isinstance(v, dict):
            for key in sorted(v):
                h.update(str(key).encode())
                feed(v[key])
        elif isinstance(v, (list, tuple)):
            for item in v:
                feed(item)
        elif v is None:
            h.update(b"None")
        else:
            a = np.asarray(v)
            if a.dtype == object:
                for item in a.ravel():
                    feed(item)
            else:
                h.update(str(a.dtype).encode() + str(a.shape).encode())
                h.update(np.ascontiguousarray(a).tobytes())

    for v in values:
        feed(v)
    return h.hexdigest()


def _runs(r):
    return r.rewards, r.Q


def mdp_tables():
    from crawlerlib import CrawlerMDP

    out = []
    for mdp in (CrawlerMDP(), CrawlerMDP(9, 13), CrawlerMDP(9, 13, slip=0.3)):
        out += [mdp.T, mdp.R]
        if mdp.slip:
            out += [mdp.probabilities, mdp.outcome_rewards]
    return _digest(out)


def planners():
    from crawlerlib import CrawlerMDP, metrics, planning

    mdp = CrawlerMDP()
    vi = planning.value_iteration(mdp, gamma=0.99)
    cycle = planning.limit_cycle(mdp, vi.policy)
    small = CrawlerMDP(9, 13)
    values = planning.policy_values(small, planning.value_iteration(small, gamma=0.9).policy, gamma=0.9)
    Q = np.zeros((small.n_states, 4))
    Q[:, 0] = 1.0  # ties everywhere but in one column: a Markov chain for greedy_v
    Q[::3, 2] = 1.0
    return _digest(vi.V, vi.Q, vi.iterations, planning.max_mean_cycle(mdp), cycle.states, cycle.mean_reward,
                   planning.rollout(mdp, vi.policy, steps=500), values, metrics.greedy_velocity(small, Q))


def stochastic_planners():
    from crawlerlib import CrawlerMDP, planning

    mdp = CrawlerMDP(9, 13, slip=0.3)
    evi = planning.expected_value_iteration(mdp, gamma=0.95)
    exact = planning.policy_values_exact(mdp, evi.policy, gamma=0.95)
    gain = planning.average_reward(mdp)
    return _digest(evi.V, evi.policy, exact, gain.gain, gain.policy)


def q_learning():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP()
    out = []
    for kwargs in (dict(), dict(exploration="boltzmann", tau=0.05), dict(exploration="count", beta=0.5),
                   dict(exploration="ucb", c=1.0), dict(alpha=agents.schedules.exponential(0.5, 0.05, 10_000))):
        out += _runs(agents.q_learning(mdp, budget=20_000, seeds=[0, 1], **kwargs))
    out += _runs(agents.q_learning(CrawlerMDP(9, 13, slip=0.2), budget=10_000, seeds=[0, 1]))
    return _digest(out)


def model_based_tabular():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP()
    return _digest(_runs(agents.dyna_q(mdp, budget=5_000, seeds=[0, 1], n_planning=10, kappa=1e-3)),
                   _runs(agents.prioritized_sweeping(mdp, budget=5_000, seeds=[0, 1], n_planning=10)),
                   _runs(agents.r_max(mdp, budget=3_000, seeds=[0, 1])),
                   _runs(agents.r_max(CrawlerMDP(9, 13, slip=0.2), budget=2_000, seeds=[0], m=3)),
                   _runs(agents.replay_q_learning(mdp, budget=5_000, seeds=[0, 1])))


def dqn():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP(9, 13)
    out = []
    for features in ("angles", "one_hot"):
        for implementation in ("numba", "numpy"):
            out += _runs(agents.dqn(mdp, budget=1_500, seeds=[0, 1], features=features, hidden=(16, 16),
                                    implementation=implementation, warmup=200, target_sync=500))
    out += _runs(agents.dqn(mdp, budget=2_000, seeds=[0], dtype=np.float64, warmup=200, reward_window=50))
    return _digest(out)


def policy_gradients():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP(9, 13)
    return _digest(_runs(agents.reinforce(mdp, budget=4_000, seeds=[0, 1])),
                   _runs(agents.reinforce(mdp, budget=4_000, seeds=[0], features="angles")),
                   _runs(agents.ppo(mdp, budget=4_000, seeds=[0, 1])),
                   _runs(agents.ppo(mdp, budget=4_000, seeds=[0], features="angles")),
                   _runs(agents.reinforce(CrawlerMDP(), budget=2_000, seeds=[0])))


def world_model():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP(9, 13)
    plan = agents.model_based(mdp, budget=1_000, seeds=[0, 1], round_steps=500, fit_steps=50, hidden=(16, 16))
    dyna = agents.model_based(mdp, budget=1_000, seeds=[0], use="dyna", round_steps=500, fit_steps=50, hidden=(16, 16))
    return _digest(_runs(plan), plan.model["believed_v"], plan.model["true_v"], _runs(dyna))


def gaussian_process():
    from crawlerlib import elementary, hpo

    rng = np.random.default_rng(0)
    X = rng.uniform(size=(25, 3))
    y = np.sin(6 * X[:, 0]) + X[:, 1] ** 2 - X[:, 2] + 0.05 * rng.normal(size=25)
    gp = hpo.GaussianProcess().fit(X, y, restarts=2, seed=1)
    mean, var = gp.predict(rng.uniform(size=(300, 3)))
    # the objective's own logarithm is the correctly rounded one: NumPy's log10 is SIMD code chosen per CPU (its
    # AVX-512 loop gives other last bits than its AVX2 one), and this hashes the search, not the objective
    log10 = float(elementary.log(10.0))
    result = hpo.bayes_opt(lambda p: -(p["a"] - 0.3) ** 2 - (float(elementary.log(p["b"])) / log10 - 1) ** 2,
                           {"a": (0, 1), "b": (1, 1000)},
                           log=("b",), n_init=5, n_iter=6, seed=3, n_candidates=300, restarts=2)
    return _digest(gp.length_scales, gp.variance, gp.noise, mean, var, result.U, result.y,
                   hpo.latin_hypercube(10, 3, seed=4))


def searches_and_fits():
    from crawlerlib import CrawlerMDP, hpo
    from crawlerlib.hpo.pbt import exploit_explore

    mdp = CrawlerMDP(9, 13)
    configs = [dict(budget=6_000, eps_decay=d) for d in (500, 2_000, 5_000)]
    result = hpo.sweep(mdp, configs, seeds=[0, 1, 2], progress=False)
    B = np.array([10e3, 30e3, 50e3, 100e3, 250e3])
    y = 645 * B ** 0.39 * (1 + 0.05 * np.sin(B))
    reps = np.vstack([y * (1 + 0.03 * np.cos(k * B)) for k in range(1, 6)])
    power, saturation = hpo.fit_power_law(B, y, replicates=reps), hpo.fit_saturation(B, y, replicates=reps)
    band = hpo.evolve_band(lambda v: -np.abs(np.log(v / 30_000.0)), 1_000.0, 100_000.0, population=8, generations=3, seed=2)
    pbt = hpo.pbt(mdp, variant="pure", members=4, budget=4_000, interval=1_000, seed=5)
    # rankings with ties among many members (PBT's tournament, the band's survivors): NumPy's default
    # argsort is SIMD code per CPU and orders ties differently from 20 elements on (seen in act 6)
    tied = np.repeat(np.arange(8.0), 8)[np.random.default_rng(0).permutation(64)]
    tournament = exploit_explore(tied, [dict(alpha=0.5, gamma=0.9)] * 64, np.random.default_rng(1))
    tied_band = hpo.evolve_band(lambda v: np.floor(4 * v / 100_000.0), 1_000.0, 100_000.0, population=40, generations=2,
                                seed=3)
    return _digest(result.values("mean_v"), result.values("max_v"), [vars(power), vars(saturation)], vars(band),
                   pbt.velocity, pbt.rewards, repr(tournament), vars(tied_band))


def classic_control():
    from crawlerlib import classic

    out = []
    for task in classic.TASKS:
        q = classic.q_learning(task, 20, [0, 1], bins=2)
        out += [q.returns, q.policy, classic.greedy_returns(task, q.policy, bins=2, episodes=5)]
        for learner in (classic.reinforce, classic.ppo):
            runs = learner(task, 8, [0])
            out += [runs.returns, runs.policy]
    state = np.array([0.3, -0.2, 1.1, -2.0])
    for _ in range(50):
        state, _, _ = classic.step("Acrobot-v1", state, 2)
    return _digest(out, state, classic.observe("Acrobot-v1", state))


def widgets():
    from crawlerlib.widgets import bandits, policies

    q = np.array([0.1, 0.5, 0.45, -0.2, 0.0, 0.3])
    p = policies.softmax_probabilities(q, 0.1)
    means = bandits.testbed(seed=1)
    return _digest(p, policies.normalized_entropy(p), policies.epsilon_greedy_probabilities(q, 0.2),
                   bandits.cumulative_regrets(means, horizon=300, runs=20, seed=2))


def statistics():
    from crawlerlib import metrics

    rng = np.random.default_rng(9)
    values = rng.normal(size=17)
    s = metrics.summarize(values)
    rewards = rng.normal(0.3, 1, size=(3, 5_000))
    return _digest(vars(s) if hasattr(s, "__dict__") else tuple(s), metrics.max_velocity(rewards),
                   metrics.steps_or_never(metrics.steps_to_fraction(rewards, 0.4, window=500), 5_000))


def canaries():
    """What the emulations change, computed the CPU-dependent way: BLAS products, glibc's exp, NumPy's SIMD exp
    (its AVX-512 loop differs from its AVX2 one in the last bits; on an AVX2 CPU its baseline agrees). Not part of
    the course's numbers; the test checks that they DO differ under the emulations that target them, so
    that a hash left equal means the course is portable, not that the emulation did nothing."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(64, 64)), rng.normal(size=(64, 64))
    import math

    xs = rng.uniform(-20, 20, 20_000).tolist()
    return {"blas": _digest(a @ b, np.linalg.cholesky(a @ a.T + 64 * np.eye(64))),
            "libm": _digest(np.array([math.exp(x) for x in xs])), "numpy_simd": _digest(np.exp(np.array(xs)))}


def machine():
    """How this process runs: the BLAS libraries and kernels, NumPy's enabled SIMD features, numba's CPU."""
    import numba
    from threadpoolctl import threadpool_info

    return {"blas": sorted(f"{i.get('internal_api')}:{i.get('architecture')}:{i.get('num_threads')}" for i in threadpool_info()
                           if i.get("user_api") == "blas"),
            "numpy_dispatch": numpy_dispatch(), "numba_cpu": numba.config.CPU_NAME or "host"}


def numpy_dispatch() -> list:
    """The SIMD targets NumPy compiled in beyond its baseline that it uses on this CPU (X86_V3 … on NumPy
    2.4, AVX2, FMA3 … before); ``NPY_DISABLE_CPU_FEATURES`` takes these names."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__ as dispatch
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # NumPy < 2
        from numpy.core._multiarray_umath import __cpu_dispatch__ as dispatch
        from numpy.core._multiarray_umath import __cpu_features__ as features
    return [name for name in dispatch if features.get(name)]


WORKLOAD = {f.__name__: f for f in (mdp_tables, planners, stochastic_planners, q_learning, model_based_tabular, dqn,
                                     policy_gradients, world_model, gaussian_process, searches_and_fits, classic_control,
                                     widgets, statistics)}


#: the numba kernels whose floating-point loops LLVM vectorises (the matrix products, the elementary functions,
#: the tabular and classic-control loops), for the emulation that compiles them afresh for a generic CPU
KERNELS = ("q_learning", "dqn", "world_model", "classic_control", "policy_gradients")


def main(names) -> None:
    names = list(KERNELS) if names == ["kernels"] else names
    unknown = set(names) - set(WORKLOAD)
    if unknown:
        sys.exit(f"unknown workload entries {sorted(unknown)}; known: {sorted(WORKLOAD)} (or 'kernels')")
    print(json.dumps({"results": {name: WORKLOAD[name]() for name in (names or WORKLOAD)},
                      "canaries": canaries(), "machine": machine()}, indent=1))


if __name__ == "__main__":
    main(sys.argv[1:])
