"""Acrobot-v1 and MountainCar-v0 as jitted dynamics (appendix A2): the same next states as Gymnasium's own
``step`` from the same states, and the learners on them reproducible, learning where they should."""

import gymnasium
import numpy as np
import pytest

from crawlerlib import classic


@pytest.mark.parametrize("name", sorted(classic.TASKS))
def test_one_step_equals_gymnasiums_from_the_same_state(name):
    env, rng = gymnasium.make(name).unwrapped, np.random.default_rng(4)
    checked = ended = 0
    for episode in range(8):
        env.reset(seed=episode)
        for _ in range(classic.TASKS[name].max_steps):
            before, action = np.array(env.state, dtype=float), int(rng.integers(3))
            ours, reward, terminated = classic.step(name, before, action)
            obs, gym_reward, gym_terminated, _, _ = env.step(action)
            assert np.allclose(ours, np.array(env.state, dtype=float), rtol=0, atol=1e-12)
            assert (reward, terminated) == (gym_reward, gym_terminated)
            assert np.allclose(classic.observe(name, ours), obs, atol=1e-6)  # Gymnasium rounds to float32
            checked += 1
            if gym_terminated:
                ended += 1
                break
    assert checked > 1000


def test_the_goal_and_the_walls_of_mountain_car():
    state, reward, done = classic.step("MountainCar-v0", [0.499, 0.05], 2)
    assert done and reward == -1.0 and state[0] == pytest.approx(0.499 + state[1])
    state, _, done = classic.step("MountainCar-v0", [-1.19, -0.07], 0)
    assert state[0] == -1.2 and state[1] == 0.0 and not done  # the left wall stops the car
    start = np.array([-0.5, 0.01])
    classic.step("MountainCar-v0", start, 2)
    assert np.array_equal(start, [-0.5, 0.01])  # the caller's state is not changed


def test_the_sign_of_the_velocity_drives_up_the_hill_and_doing_nothing_does_not():
    push_with_velocity = np.zeros((1, 4, 3))
    push_with_velocity[0, [0, 2], 0] = push_with_velocity[0, [1, 3], 2] = 1.0  # cells (x bin, v bin): v < 0 left, else right
    coast = np.zeros((1, 4, 3))
    coast[0, :, 1] = 1.0
    assert classic.greedy_returns("MountainCar-v0", push_with_velocity, bins=2, episodes=20).mean() > -130
    assert (classic.greedy_returns("MountainCar-v0", coast, bins=2, episodes=20) == -200).all()


def test_q_learning_is_reproducible_per_seed_and_decay_reaches_its_floor():
    a = classic.q_learning("Acrobot-v1", 60, seeds=[3, 4], alpha=0.5, epsilon=0.5, alpha_decay=0.9, alpha_min=0.05)
    b = classic.q_learning("Acrobot-v1", 60, seeds=[4], alpha=0.5, epsilon=0.5, alpha_decay=0.9, alpha_min=0.05)
    assert np.array_equal(a.returns[1], b.returns[0]) and np.array_equal(a.policy[1], b.policy[0])
    assert a.policy.shape == (2, 64, 3) and (a.returns <= 0).all() and (a.returns >= -500).all()
    assert np.allclose(classic._decayed(0.5, 0.9, 0.05, 60)[-1], 0.05)


def test_q_learning_with_decay_learns_to_swing_the_acrobot_up():
    runs = classic.q_learning("Acrobot-v1", 600, seeds=[0, 1, 2], alpha=0.5, epsilon=0.5, alpha_decay=0.995,
                              epsilon_decay=0.995, alpha_min=0.01)
    greedy = classic.greedy_returns("Acrobot-v1", runs.policy, bins=2, episodes=30).mean(axis=1)
    assert np.median(greedy) > -300, greedy  # a random policy almost never ends within 500 steps


def test_ppo_learns_acrobot_and_the_policy_learners_are_reproducible():
    a = classic.ppo("Acrobot-v1", 300, seeds=[0], lr=3.0)
    assert a.returns[0, -30:].mean() > a.returns[0, :30].mean() + 50
    for learner in (classic.reinforce, classic.ppo):
        one = learner("MountainCar-v0", 5, seeds=[1, 2], action_repeat=5)
        two = learner("MountainCar-v0", 5, seeds=[2], action_repeat=5)
        assert np.array_equal(one.returns[1], two.returns[0]) and one.policy.shape == (2, 3, 3)


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="task"):
        classic.q_learning("CartPole-v1", 10, [0])
    with pytest.raises(ValueError, match="state"):
        classic.step("Acrobot-v1", [0.0, 0.0], 1)
    with pytest.raises(ValueError, match="bins"):
        classic.q_learning("Acrobot-v1", 10, [0], bins=40)  # 40⁶ cells: refused before allocating


def test_the_learners_hyperparameters_are_keyword_only():
    # as the crawler's agents: task, episodes and seeds by position, every hyperparameter by name
    import inspect

    for learner in (classic.q_learning, classic.reinforce, classic.ppo):
        positional = [p.name for p in inspect.signature(learner).parameters.values() if p.kind is not p.KEYWORD_ONLY]
        assert positional == ["task", "episodes", "seeds"], learner.__name__
    with pytest.raises(TypeError):
        classic.q_learning("Acrobot-v1", 10, [0], 2)  # bins=2 by position binds nothing silently
