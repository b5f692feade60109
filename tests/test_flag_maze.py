"""Appendix A1's flag maze: its outcome tables, its planner's optimum, and the jitted episodic learner."""

import numpy as np
import pytest

from crawlerlib import planning
from crawlerlib.course import flag_maze
from crawlerlib.planning import stochastic
from crawlerlib.rng import seed_states


def test_the_maze_is_a_checked_stochastic_model_whose_slip_is_the_next_move_clockwise():
    maze, firm = flag_maze.FlagMaze(slip=0.1), flag_maze.FlagMaze(slip=0.0)
    nxt, prob, rew = stochastic.outcome_tables(maze)  # validates shapes, states, probabilities
    assert nxt.shape == (flag_maze.N_STATES, 4, 2) and stochastic.is_stochastic(maze)
    assert not stochastic.is_stochastic(firm)
    start = flag_maze.START_CELL
    # from the start (top left corner) "up" bounces back, and its slip "right" moves one column on
    assert nxt[maze.start, 0, 0] == maze.start
    assert nxt[maze.start, 0, 1] == flag_maze.state_index((start[0], start[1] + 1), 0)
    assert (nxt[flag_maze.END] == flag_maze.END).all() and (rew[flag_maze.END] == 0).all()
    # a move pays a flag (+1, the first time), the goal (+10), or nothing
    assert set(np.unique(rew)) == {0.0, 1.0, 10.0}
    collected = maze.flag_count[nxt] - maze.flag_count[np.arange(flag_maze.N_STATES)][:, None, None]
    paid_flag = (rew == 1.0) & (nxt != flag_maze.END)
    assert (collected[paid_flag] == 1).all()


def test_a_far_sighted_plan_on_a_firm_floor_collects_every_flag():
    firm = flag_maze.FlagMaze(slip=0.0)
    policy = planning.expected_value_iteration(firm, gamma=0.99, tol=1e-10).policy
    s, flags, steps = firm.start, 0, 0
    while s != flag_maze.END and steps < flag_maze.MAX_STEPS:
        flags += int(firm.outcome_rewards[s, policy[s], 0] % 10 == 1)
        s, steps = firm.successors[s, policy[s], 0], steps + 1
    assert s == flag_maze.END and flags == 3


def test_late_spreads_are_each_seed_s_own_run_whatever_the_threads():
    maze, seeds = flag_maze.FlagMaze(), [3, 1, 4, 1_000]
    returns, steps = flag_maze.late_spreads(maze, seeds, alpha=0.5, epsilon=0.3, episodes=200, last=50)
    world = maze.world
    for i, rng in enumerate(seed_states(seeds)):
        r, n = flag_maze.q_learning_episodes(world, (200, 0.5, 0.3, 0.99), rng)
        assert returns[i] == r[-50:].std() and steps[i] == n[-50:].std()
        assert (n <= flag_maze.MAX_STEPS).all() and (r <= 13.0).all() and (r[n < flag_maze.MAX_STEPS] >= 10.0).all()
    assert len(set(returns)) > 1  # different seeds, different runs


@pytest.mark.parametrize("kwargs, name", [(dict(alpha=0.0), "alpha="), (dict(alpha=float("nan")), "alpha="),
                                          (dict(epsilon=1.5), "epsilon="), (dict(gamma=1.0), "gamma="),
                                          (dict(episodes=0), "episodes="), (dict(last=301, episodes=300), "last="),
                                          (dict(seeds=[1, 1]), "seeds"), (dict(maze="maze"), "maze=")])
def test_late_spreads_refuses_a_bad_argument_by_name(kwargs, name):
    call = dict(maze=flag_maze.FlagMaze(), seeds=[0], alpha=0.1, epsilon=0.1) | kwargs
    with pytest.raises(ValueError, match=name):
        flag_maze.late_spreads(call.pop("maze"), call.pop("seeds"), **call)
    with pytest.raises(ValueError, match="slip="):
        flag_maze.FlagMaze(slip=1.0)
