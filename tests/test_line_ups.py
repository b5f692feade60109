"""A line-up's summaries stored by one act and read by another (act 14 → act 15): read back exactly, and only
for the same crawler, methods, seeds and code."""

import numpy as np

from crawlerlib import CrawlerMDP, experiments, planning


def test_stored_summaries_come_back_equal_and_only_for_the_same_line_up(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    mdp = CrawlerMDP(5, 7)
    methods = (experiments.Method("ε-greedy", "q_learning", 3000, experiments.RECIPE),
               experiments.Method("R-MAX", "r_max", 1000, dict(optimistic_reward=1.0), "model-based"))
    v_star = planning.max_mean_cycle(mdp)
    summaries = experiments.summarize_methods(mdp, methods, experiments.run_methods(mdp, methods, [0, 1]), v_star)
    key = experiments.fingerprint(mdp, methods, [0, 1])
    assert experiments.load_summaries("line", key) is None  # nothing stored yet
    experiments.save_summaries("line", key, summaries)
    back = experiments.load_summaries("line", key)
    for a, b in zip(summaries, back):
        assert (a.label, a.family, a.budget, a.t85, a.v_star) == (b.label, b.family, b.budget, b.t85, b.v_star)
        assert np.array_equal(a.max_v, b.max_v) and np.array_equal(a.greedy_v, b.greedy_v)
    assert experiments.fingerprint(mdp, methods, [0, 2]) != key                       # other seeds
    assert experiments.fingerprint(CrawlerMDP(5, 8), methods, [0, 1]) != key          # another crawler
    assert experiments.fingerprint(mdp, methods[:1], [0, 1]) != key                    # other methods
    assert experiments.load_summaries("line", experiments.fingerprint(mdp, methods, [0, 2])) is None
    (tmp_path / "build" / "line-ups" / "line.json").write_text("{not json")
    assert experiments.load_summaries("line", key) is None  # a damaged file means: train again
