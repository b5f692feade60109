"""Appendix A1's evidence: the drop of R-MAX (m = 1) and Q-learning from a firm floor to a slippery one, and
the flag maze's late spreads on more seeds than the page trains.

Claim A1.4 compares two medians of bimodal scores (Q-learning either crawls at about half of v* or not at
all), which the 5 and 10 seeds a live cell can afford leave undecided. On 100 seeds each the difference of the
mean drops came out between 10 and 19 points on five seed bases, its interval ±6 points around a band edge at 10;
on 400, between 13 and 18, ±3, still within a quarter width of the edge on two bases of five. 1,600 seeds halve
that again. They train in chunks of 400, so that no more than 400 runs' rewards (320 MB) are held at once.
"""

from __future__ import annotations

from ... import agents, metrics, planning
from ...mdp import CrawlerMDP
from ...seeding import seeds
from .. import flag_maze
from . import declare

#: the slips compared, the seeds of each learner, and the learners' budgets (those of the appendix's table)
SLIPS, RUNS, CHUNK = (0.0, 0.2), 1_600, 400


@declare("a1_one_visit_drop", act="A1", description=f"R-MAX m = 1 and Q-learning at slip 0 and 0.2, {RUNS} seeds each")
def one_visit_drop() -> dict:
    scores = {}
    for p in SLIPS:
        world = CrawlerMDP(slip=p)
        gain = planning.average_reward(world, tol=1e-9).gain
        learners = {"R-MAX m = 1": lambda chunk, world=world: agents.r_max(world, 30_000, seeds=chunk, optimistic_reward=1.0, m=1),
                    "Q-learning": lambda chunk, world=world: agents.q_learning(world, 100_000, seeds=chunk, alpha=0.5, gamma=0.99)}
        for name, learner in learners.items():
            scores[f"{name}|{p}"] = [score for start in range(0, RUNS, CHUNK)
                                     for score in (100 * metrics.max_velocity(learner(seeds(CHUNK, start=start)).rewards)
                                                   / gain).tolist()]
    return {"slips": list(SLIPS), "runs": RUNS, "scores": scores}


#: 400 seeds left A1.2's return part within a quarter width of its edge on four of five seed bases (lower ends
#: 0.093–0.133 against 0.1, estimates 0.12–0.15); seven times the seeds narrow its interval by √7 ≈ 2.6.
#: The page's seeds are the first 400; these follow them, within the spacing of the seed bases (10,000)
MAZE_MORE_SEEDS, MAZE_SEEDS_FROM = 2_400, 1_000


@declare("a1_maze_spreads", act="A1",
         description=f"the flag maze's late spreads of return and steps, {MAZE_MORE_SEEDS} more seeds a setting")
def maze_spreads() -> dict:
    maze = flag_maze.FlagMaze(slip=0.1)
    more = seeds(MAZE_MORE_SEEDS, start=MAZE_SEEDS_FROM)
    out = {"seeds": MAZE_MORE_SEEDS, "returns": {}, "steps": {}}
    for name, (alpha, epsilon) in flag_maze.SETTINGS.items():
        returns, steps = flag_maze.late_spreads(maze, more, alpha=alpha, epsilon=epsilon)
        out["returns"][name], out["steps"][name] = returns.tolist(), steps.tolist()
    return out
