import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import crawlerlib.gym_env  # noqa: F401  (registers the environments)
from crawlerlib import CrawlerMDP
from crawlerlib.gym_env import CrawlerEnv


@pytest.mark.parametrize("env_id", ["crawlerlib/Crawler-v0", "crawlerlib/CrawlerCS188-v0"])
def test_check_env_passes(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)
    assert env.spec.max_episode_steps == 1000


def test_rewards_equal_the_mdp_tables():
    env = CrawlerEnv()
    mdp = CrawlerMDP()
    state, _ = env.reset(seed=0)
    rng = np.random.default_rng(1)
    for a in rng.integers(0, 4, 500):
        expected = mdp.R[state, a], mdp.T[state, a]
        state, reward, terminated, truncated, info = env.step(int(a))
        assert (reward, state) == expected and not terminated and not truncated
    assert info["x"] == pytest.approx(info["x"]) and set(info) >= {"theta", "phi", "x"}


def test_seeded_reset_reproduces_trajectories():
    def trajectory(seed):
        env = CrawlerEnv()
        s, _ = env.reset(seed=seed, options={"random_start": True})
        env.action_space.seed(seed)
        out = [s]
        for _ in range(100):
            s, *_ = env.step(env.action_space.sample())
            out.append(s)
        return out

    assert trajectory(3) == trajectory(3) and trajectory(3) != trajectory(4)


def test_time_limit_truncates_episodes():
    env = gymnasium.make("crawlerlib/CrawlerCS188-v0")
    env.reset(seed=0)
    for _ in range(1000):
        *_, terminated, truncated, _ = env.step(0)
    assert truncated and not terminated


def test_render_draws_the_robot():
    env = CrawlerEnv(9, 13, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (160, 320, 3) and frame.dtype == np.uint8 and frame.std() > 0


def test_bad_arguments():
    with pytest.raises(ValueError, match="render_mode"):
        CrawlerEnv(render_mode="human")
    with pytest.raises(ValueError, match="action"):
        CrawlerEnv().step(7)
