import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from helpers import TinyMDP  # noqa: E402

from crawlerlib import CrawlerMDP  # noqa: E402


@pytest.fixture(scope="session")
def mdp():
    return CrawlerMDP()


@pytest.fixture(scope="session")
def small_mdp():
    return CrawlerMDP(n_arm=9, n_hand=13)


@pytest.fixture
def chain():
    # 0 -a0-> 1 -a0-> 2 -a0-> 0 pays 1 per step on 1->2; action 1 stays put for 0.2
    T = [[1, 0], [2, 1], [0, 2]]
    R = [[0.0, 0.2], [1.0, 0.2], [0.0, 0.2]]
    return TinyMDP(T, R)
