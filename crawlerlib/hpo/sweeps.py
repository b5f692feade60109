"""Sweeps: a list of configurations, each trained on the same seeds, summarised per run."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .. import _validate, agents, metrics, stats
from ..progress import progress_bar
from ..tables import start_state, tables

METRICS = ("max_v", "mean_v", "greedy_v")


@dataclass(frozen=True)
class SweepResult:
    """Per-run results of a sweep: arrays of shape (n_configs, n_seeds).

    Attributes
    ----------
    configs : list of dict
        The keyword arguments of each configuration.
    seeds : ndarray
    max_v, mean_v, greedy_v : ndarray
        ``greedy_v`` is NaN unless the sweep was asked for it (``greedy=True``: an exact Markov-chain solve
        per run, often the slowest part of a sweep of short runs).
    t85 : ndarray of float
        Steps to 85 % of ``v_star`` (NaN where never, or if no ``v_star`` was given).
    """

    configs: list
    seeds: np.ndarray
    max_v: np.ndarray
    mean_v: np.ndarray
    greedy_v: np.ndarray
    t85: np.ndarray

    def values(self, metric: str) -> np.ndarray:
        if metric not in METRICS + ("t85",):
            raise ValueError(f"metric={metric!r} is invalid: expected one of {METRICS + ('t85',)}")
        if metric == "greedy_v" and np.isnan(self.greedy_v).all():
            raise ValueError("metric='greedy_v' is invalid for this sweep: it was run without greedy=True")
        return getattr(self, metric)

    def rows(self) -> list[dict]:
        """Tidy rows: one dict per (configuration, seed)."""
        return [dict(config, seed=int(seed), max_v=self.max_v[i, j], mean_v=self.mean_v[i, j],
                     greedy_v=self.greedy_v[i, j], t85=self.t85[i, j])
                for i, config in enumerate(self.configs) for j, seed in enumerate(self.seeds)]

    def column(self, key: str) -> np.ndarray:
        """The value of configuration key ``key`` for every configuration."""
        return np.array([config[key] for config in self.configs])


def sweep(mdp, configs, seeds, agent: str = "q_learning", v_star: float | None = None,
          progress: bool = True, greedy: bool = False, executor=None, seeds_per_task: int | None = None) -> SweepResult:
    """Train ``agent`` with every configuration in ``configs`` on every seed.

    Parameters
    ----------
    mdp : CrawlerMDP
    configs : list of dict
        Keyword arguments for the agent, each including ``budget``.
    seeds : iterable of ints
        The same seeds for every configuration (common random numbers sharpen comparisons).
    agent : str
        A name in :data:`crawlerlib.agents.REGISTRY`.
    v_star : float, optional
        The optimum, for t85.
    progress : bool
        Show a progress bar over configurations.
    greedy : bool
        Also compute every run's greedy_v.
    executor : concurrent.futures.Executor, optional
        Runs each configuration as a task (:func:`sweep_task`) there: a ``ProcessPoolExecutor``, a
        dask.distributed ``Client.get_executor()``, a Ray adapter. A task returns the configuration's
        metrics, not its reward arrays. By default the configurations train here, one after the other
        (each on all cores). The numbers are the same either way: every run depends on its seed alone.
    seeds_per_task : int ≥ 1, optional
        With an executor, split each configuration's seeds into tasks of this many (default: all of
        them in one task), so that a population of many seeds spreads over the workers too.
    """
    spec = agents.get(agent).spec  # refuses a name outside the registry, naming agent=
    progress, greedy = _validate.flag("progress", progress), _validate.flag("greedy", greedy)
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ValueError(f"executor={executor!r} is invalid: expected a concurrent.futures.Executor (or None)")
    if isinstance(configs, (dict, str)):
        raise ValueError(f"configs={configs!r} is invalid: expected a list of dicts of keyword arguments")
    try:
        configs = list(configs)
    except TypeError:
        raise ValueError(f"configs={configs!r} is invalid: expected a list of dicts of keyword arguments") from None
    if not configs:
        raise ValueError("configs=[] is invalid: expected at least one configuration")
    for config in configs:
        if not isinstance(config, dict) or "budget" not in config:
            raise ValueError(f"configs entry {config!r} is invalid: expected a dict of keyword arguments with a 'budget'")
        own = {"mdp", "seeds"} & set(config)
        if own:  # the sweep passes these itself, the same for every configuration
            raise ValueError(f"configs entry {config!r} is invalid: {sorted(own)} are sweep's own arguments "
                             "(pass mdp and seeds to sweep, once for every configuration)")
        hyperparameters = {key: value for key, value in config.items() if key not in ("budget", "progress")}
        unknown = set(hyperparameters) - set(spec.constraints())
        if unknown:
            raise ValueError(f"configs entry {config!r} is invalid: {agent} takes no {sorted(unknown)}")
        budget = config["budget"]
        if isinstance(budget, bool) or not isinstance(budget, int) or budget < metrics.WINDOW:
            raise ValueError(f"configs entry {config!r} is invalid: its budget must be an integer >= {metrics.WINDOW} "
                             "(a sweep's metrics need that many steps)")
        try:  # every configuration checked against the agent's spec before any trains
            spec.validate(hyperparameters, agent=agent, budget=budget)
        except ValueError as error:
            raise ValueError(f"configs entry {config!r} is invalid: {error}") from None
    tables(mdp), start_state(mdp, None)
    seeds = _validate.seeds(seeds)
    if v_star is not None:
        v_star = _validate.real("v_star", v_star, low=0.0, low_open=True)
    if seeds_per_task is not None:
        seeds_per_task = _validate.positive_int("seeds_per_task", seeds_per_task)
    shape = (len(configs), len(seeds))
    out = {name: np.full(shape, np.nan) for name in METRICS + ("t85",)}
    bar = progress_bar(progress, len(configs), "sweep", "config")
    step = len(seeds) if seeds_per_task is None else seeds_per_task
    shares = [slice(k, k + step) for k in range(0, len(seeds), step)]
    futures = None if executor is None else [[executor.submit(sweep_task, agent, mdp, config, seeds[part], v_star, greedy)
                                              for part in shares] for config in configs]
    try:
        for i, config in enumerate(configs):
            for j, part in enumerate(shares):
                try:
                    task = (sweep_task(agent, mdp, config, seeds[part], v_star, greedy) if futures is None
                            else futures[i][j].result())
                except Exception as error:  # the agent's own error and traceback, with the configuration it came from
                    error.add_note(f"(while hpo.sweep trained configs[{i}] = {config!r})")
                    raise
                for name, values in task.items():
                    out[name][i, part] = values
            bar.update()
    except BaseException:
        for future in (f for row in futures or () for f in row):
            future.cancel()
        raise
    finally:
        bar.close()
    return SweepResult(configs, seeds, **out)


def sweep_task(agent: str, mdp, config: dict, seeds, v_star: float | None, greedy: bool) -> dict:
    """One configuration of a sweep: train it on ``seeds`` and return its metrics per seed
    (``{"max_v", "mean_v", and "greedy_v" and "t85" when asked}``), not the reward arrays."""
    runs = agents.get(agent)(mdp, seeds=seeds, **config)
    out = dict(zip(("max_v", "mean_v"), metrics.population_velocities(runs.rewards)))
    if greedy:
        out["greedy_v"] = metrics.greedy_velocity(mdp, runs.Q)
    if v_star is not None:
        out["t85"] = np.array([np.nan if t is None else t for t in metrics.steps_to_fraction(runs.rewards, v_star)])
    return out


@dataclass(frozen=True)
class Optimum:
    """The best configuration of a noisy sweep, with its uncertainty.

    Attributes
    ----------
    index : int
        Index of the configuration with the best seed-averaged metric.
    value : float
        Its seed-averaged metric.
    ci : tuple
        Bootstrap interval (over seeds) of the best configuration's *key*, e.g. its decay.
    p_best : ndarray
        For every configuration, the fraction of bootstrap resamples in which it was best.
    """

    index: int
    value: float
    ci: tuple
    p_best: np.ndarray


def _trimmed(trim, values: np.ndarray, metric: str) -> float:
    """``trim`` checked: the share of seeds cut from each end before averaging, in [0, 0.5)."""
    trim = _validate.real("trim", trim, low=0.0, high=0.5, high_open=True)
    if trim > 0 and np.isnan(values).any():
        raise ValueError(f"trim={trim} is invalid for this sweep: its {metric} has missing values (NaN), and a trimmed "
                         "mean needs every seed's; use trim=0")
    return trim


def _seed_average(values: np.ndarray, trim: float, axis: int) -> np.ndarray:
    """The mean over seeds (NaN skipped), or with ``trim`` > 0 the trimmed mean (:func:`.stats.trimmed_mean`)."""
    return np.nanmean(values, axis=axis) if trim == 0 else stats.trimmed_mean(values, trim, axis=axis)


def bootstrap_winners(result: SweepResult, metric: str = "mean_v", n_boot: int = 1000, seed: int = 0,
                      trim: float = 0.0) -> np.ndarray:
    """Index of the best configuration in each of ``n_boot`` resamples of the seeds (with replacement), by the
    mean over a resample's seeds (``trim`` > 0: the trimmed mean, see :func:`best_config`)."""
    if not isinstance(result, SweepResult):
        raise ValueError(f"result={result!r} is invalid: expected a SweepResult (from hpo.sweep)")
    values = result.values(metric)
    trim = _trimmed(trim, values, metric)
    n_boot = _validate.positive_int("n_boot", n_boot)
    _validate.memory(values.size * n_boot * 8.0 * (2 if trim else 1), f"n_boot={n_boot}")  # every seed, per resample
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    picks = stats.resample(rng, values.shape[1], n_boot)
    # all resamples at once: means[c, b] is configuration c's mean over resample b's seeds, each summed along
    # a contiguous last axis as the resample-by-resample loop summed it (the same floats, tested)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a configuration all NaN in a resample: NaN, skipped below
        means = _seed_average(values[:, picks], trim, axis=2)
    if np.isnan(means).all(axis=0).any():
        raise ValueError(f"result's {metric} is invalid: a resample of the seeds has no value for any configuration")
    return np.nanargmax(means, axis=0)


def best_config(result: SweepResult, key: str, metric: str = "mean_v", n_boot: int = 1000, seed: int = 0,
                confidence: float = stats.CONFIDENCE, trim: float = 0.0) -> Optimum:
    """The configuration with the best mean over seeds, not the single luckiest run, and how sure
    we are: seeds are resampled with replacement and the argmax recomputed ``n_boot`` times.

    ``trim`` in [0, 0.5) cuts that share of the seeds from each end of every configuration's values before
    averaging (a trimmed mean; 0.1 of 10 seeds drops the best and the worst). On few seeds, a metric with a rare,
    large outlier (one run in hundreds that lucks into a gait) can make a configuration best by its plain mean
    alone; the trimmed mean is not moved by one such run."""
    if not isinstance(result, SweepResult):
        raise ValueError(f"result={result!r} is invalid: expected a SweepResult (from hpo.sweep)")
    if not isinstance(key, str) or any(key not in config for config in result.configs):
        raise ValueError(f"key={key!r} is invalid: expected a configuration key, one of {sorted(result.configs[0])}")
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    values = result.values(metric)
    trim = _trimmed(trim, values, metric)
    means = _seed_average(values, trim, axis=1)
    index = int(np.nanargmax(means))
    winners = bootstrap_winners(result, metric, n_boot, seed, trim)
    keys = result.column(key).astype(float)
    lo, hi = stats.percentile_interval(keys[winners], confidence)
    p_best = np.bincount(winners, minlength=len(result.configs)) / n_boot
    return Optimum(index, float(means[index]), (float(lo), float(hi)), p_best)
