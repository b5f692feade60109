"""crawlerlib: the package behind the course *Teaching a Robot Arm to Crawl*.

>>> from crawlerlib import CrawlerMDP, planning, metrics, agents
>>> mdp = CrawlerMDP()                       # 36 × 52 buckets, 1872 states, 4 actions
>>> v_star = planning.max_mean_cycle(mdp)    # Karp's ceiling on velocity
>>> runs = agents.q_learning(mdp, budget=100_000, seeds=range(8), alpha=0.5, gamma=0.99)
>>> metrics.max_velocity(runs.rewards)       # one max_v per seed

Importing the package registers its Gymnasium environments, so after ``import crawlerlib``
(or ``gymnasium.register_envs(crawlerlib)``, the Gymnasium 1.x idiom that keeps linters from
calling the import unused) ``gymnasium.make("crawlerlib/Crawler-v0")`` works.
"""

from . import (
    _numba,  # noqa: F401  (sets numba's cache directory before numba is imported)
    agents,
    gym_env,  # registers crawlerlib/Crawler-v0 and crawlerlib/CrawlerCS188-v0 with Gymnasium
    metrics,
    physics,
    planning,
)
from .mdp import CrawlerMDP
from .seeding import seed, seeds

__version__ = "0.1.0"
__all__ = ["CrawlerMDP", "seed", "seeds", "agents", "gym_env", "metrics", "physics", "planning", "__version__"]
