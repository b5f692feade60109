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


#: the test file with the longest single test (it compiles every kernel for a generic CPU: about two minutes),
#: given to a pytest-xdist worker first, so that the other worker takes the short files meanwhile instead of one
#: worker running it alone at the end (measured: it was the last file running, for its last 134 s, on 2 cores)
LONGEST = "test_every_machine.py"


def pytest_collection_modifyitems(config, items):
    """With ``--dist loadfile --no-loadscope-reorder`` (scripts/test.sh) pytest-xdist hands out whole files in this
    order: :data:`LONGEST` first, then files with more tests before files with fewer (xdist's own order), each
    file's tests in their written order. Without that flag the order is pytest's."""
    if getattr(config.option, "loadscopereorder", True):
        return
    counts: dict = {}
    for item in items:
        counts[item.path] = counts.get(item.path, 0) + 1
    items.sort(key=lambda item: (item.path.name != LONGEST, -counts[item.path], str(item.path)))
