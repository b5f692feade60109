import numpy as np
import pytest

from crawlerlib.hpo import pbt


def test_pure_never_copies_a_q_table_and_baseline_always_does(small_mdp):
    pure = pbt(small_mdp, "pure", members=8, budget=4000, interval=500, seed=1)
    base = pbt(small_mdp, "baseline", members=8, budget=4000, interval=500, seed=1)
    assert pure.lineage and not any(e["copied_q"] for e in pure.lineage)
    assert base.lineage and all(e["copied_q"] for e in base.lineage)
    assert len(base.lineage) == 2 * 7  # a quarter of 8 members replaced after each of 7 tournaments


def test_exploit_copies_the_winners_hyperparameters_then_perturbs_them(small_mdp):
    result = pbt(small_mdp, "pure", members=8, budget=3000, interval=500, seed=2)
    for event in result.lineage:
        k = event["step"] // result.interval  # the segment after the tournament
        winner = result.hyper[k - 1][event["winner"]]
        after = result.hyper[k][event["loser"]]
        assert after == event["after"]
        assert np.isclose(after["alpha"] / winner["alpha"], 0.8) or np.isclose(after["alpha"] / winner["alpha"], 1.25) \
            or after["alpha"] in (0.01, 1.0)


def test_members_keep_their_own_bodies(small_mdp):
    # the Q-table is copied, but rewards continue from each member's own state: traces differ right after a copy
    result = pbt(small_mdp, "baseline", members=4, budget=2000, interval=500, seed=3)
    event = result.lineage[0]
    step = event["step"]
    loser, winner = result.rewards[event["loser"], 0], result.rewards[event["winner"], 0]
    assert not np.array_equal(loser[step:step + 50], winner[step:step + 50])


def test_multi_seed_members_have_sub_agents_and_long_runs_longer(small_mdp):
    multi = pbt(small_mdp, "multi", members=4, budget=2000, interval=500, sub_agents=3)
    long = pbt(small_mdp, "long", members=4, budget=2000, interval=500, long_factor=2)
    assert multi.rewards.shape == (4, 3, 2000) and long.rewards.shape == (4, 1, 4000)
    assert np.allclose(multi.velocity[:, 0], multi.rewards[:, :, :500].mean(axis=(1, 2)))


def test_pbt_is_reproducible_by_seed(small_mdp):
    a = pbt(small_mdp, "pure", members=4, budget=2000, interval=500, seed=5)
    b = pbt(small_mdp, "pure", members=4, budget=2000, interval=500, seed=5)
    assert np.array_equal(a.rewards, b.rewards) and a.lineage == b.lineage


@pytest.mark.parametrize("kwargs, name", [(dict(variant="greedy"), "variant"), (dict(members=2), "members"),
                                          (dict(interval=10**6), "interval"), (dict(budget=0), "budget"),
                                          (dict(quantile=0.7), "quantile")])
def test_bad_arguments_raise(small_mdp, kwargs, name):
    with pytest.raises(ValueError, match=name):
        pbt(small_mdp, **(dict(budget=1000, interval=500) | kwargs))


def test_pbt_runs_are_the_runs_of_the_plain_loop(small_mdp):
    from crawlerlib.hpo import pbt_runs

    settings = dict(members=4, budget=2_000, interval=500)
    side_by_side = pbt_runs(small_mdp, "baseline", [3, 4, 5], **settings)
    one_by_one = [pbt(small_mdp, "baseline", seed=s, **settings) for s in (3, 4, 5)]
    for a, b in zip(side_by_side, one_by_one):
        assert np.array_equal(a.rewards, b.rewards) and a.lineage == b.lineage and a.hyper == b.hyper
    assert not np.array_equal(side_by_side[0].rewards, side_by_side[1].rewards)
    with pytest.raises(ValueError, match="seed"):
        pbt_runs(small_mdp, "pure", [0], seed=1)
    with pytest.raises(ValueError, match="variant"):
        pbt_runs(small_mdp, "greedy", [0], **settings)
    with pytest.raises(ValueError, match="workers"):
        pbt(small_mdp, "pure", workers=0, **settings)
