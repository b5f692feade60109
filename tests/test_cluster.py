"""Sweeps and gradings on a real cluster: a dask.distributed LocalCluster (two worker processes, loopback
only, no dashboard) runs them through ``Client.get_executor()`` and gives the in-process numbers."""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import replace

import distributed  # a dev dependency: without it this test fails, it is not skipped
import numpy as np
import pytest

from crawlerlib import CrawlerMDP, challenge, hpo, planning
from crawlerlib.challenge.splits import Split, Variant


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()


def grading_digest(grading) -> str:
    runs = [replace(s, seconds=0.0, loop_seconds=None) for s in grading.scores]
    return hashlib.sha256(json.dumps([r.row(True) for r in runs], sort_keys=True).encode()).hexdigest()


@pytest.fixture(scope="module")
def executor():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1", protocol="tcp") as cluster, distributed.Client(cluster) as client:
        executor = client.get_executor()
        workers = {executor.submit(os.getpid, pure=False).result() for _ in range(8)}
        assert os.getpid() not in workers  # the tasks run in the cluster's processes, not here
        yield executor


def test_any_executor_gives_the_in_process_sweep_and_a_bad_one_is_refused():
    from concurrent.futures import ThreadPoolExecutor

    mdp = CrawlerMDP(9, 13)
    configs = [dict(budget=2000, eps_decay=d) for d in (500, 1500)]
    here = hpo.sweep(mdp, configs, seeds=[0, 1], progress=False)
    with ThreadPoolExecutor(2) as pool:
        there = hpo.sweep(mdp, configs, seeds=[0, 1], progress=False, executor=pool, seeds_per_task=1)
    assert digest(here.max_v, here.mean_v) == digest(there.max_v, there.mean_v)
    with pytest.raises(ValueError, match="executor="):
        hpo.sweep(mdp, configs, seeds=[0], executor="dask")
    with pytest.raises(ValueError, match="seeds_per_task="):
        hpo.sweep(mdp, configs, seeds=[0], executor=None, seeds_per_task=0)


def test_a_sweep_on_the_cluster_gives_the_in_process_numbers(executor):
    mdp = CrawlerMDP(9, 13)
    configs = [dict(budget=3000, eps_decay=d) for d in (500, 2000)]
    kwargs = dict(seeds=[0, 1, 2], v_star=planning.max_mean_cycle(mdp), progress=False, greedy=True)
    here = hpo.sweep(mdp, configs, **kwargs)
    there = hpo.sweep(mdp, configs, executor=executor, seeds_per_task=2, **kwargs)
    assert digest(here.max_v, here.mean_v, here.greedy_v, here.t85) == digest(there.max_v, there.mean_v, there.greedy_v, there.t85)


def test_a_grading_on_the_cluster_gives_the_in_process_scores(executor):
    split = Split("test", (Variant("tiny", 9, 13, 0.0, 2000, (0, 1)), Variant("tiny slippery", 9, 13, 0.1, 2000, (3,))))
    agent = challenge.AgentFile.read(challenge.example_path())
    here, there = challenge.grade(agent, split), challenge.grade(agent, split, executor=executor)
    assert there.ok and grading_digest(here) == grading_digest(there)
    base_here = challenge.grade_baseline("baseline: Dyna-Q n = 50", split)
    base_there = challenge.grade_baseline("baseline: Dyna-Q n = 50", split, executor=executor)
    assert grading_digest(base_here) == grading_digest(base_there)
