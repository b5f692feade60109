# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     notebook_metadata_filter: -jupytext.text_representation.jupytext_version,-jupytext.text_representation.format_version
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python (crawlerlib)
#     language: python
#     name: crawlerlib
# ---

# %% [markdown] slideshow={"slide_type": "slide"}
# # Appendix A1 · A slippery floor
#
# Every act so far had a deterministic robot: press "hand down" and the hand goes down. Real
# floors slip. Here, with probability p, the commanded move is replaced by the next one of the cycle
# arm up → hand up → arm down → hand down → arm up (the rule of a maze in one of the course's
# source documents, where an agent slips with probability 0.1). Each pair (s, a) now has two possible
# outcomes, and everything the course computed exactly has to be computed *in expectation*.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# > **New words in this appendix**
# > * **slip**: with probability p the move carried out is not the one commanded but the next of the cycle.
# > * **stochastic MDP**: one where a pair (s, a) has several possible outcomes, each with its probability.
# > * **outcome table**: for every pair, its outcomes' next states, probabilities and rewards.
# > * **expected reward**: a pair's rewards averaged over its outcomes, weighted by their probabilities.
# > * **gain**: a policy's long-run average reward per step; on the crawler, its velocity.
# > * **relative value iteration**: value iteration without discount, re-centred at a reference state each sweep;
# >   the amount it re-centres by converges to the best gain.
# > * **lazy chain**: the same MDP where every step stays put with probability 1 − τ; it has the same best policies
# >   and the gain scaled by τ, and no cycle of fixed length, so the iteration settles.
#
# **You will learn**
#
# * to write a stochastic MDP's transition probabilities and expected rewards, and plan on them;
# * why Karp's maximum mean cycle no longer gives the best velocity, and what does (relative value iteration);
# * how Q-learning, Dyna-Q and R-MAX degrade when the world stops being deterministic;
# * what a small maze with a slippery floor says about γ, ε and the learning rate.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import inspect

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from tqdm.auto import tqdm

from crawlerlib import CrawlerMDP, agents, metrics, physics, planning, plotting, seed, seeds, stats
from crawlerlib.course import claims, evidence, exercises, flag_maze, recap
from crawlerlib.course.claims import ClaimCheck
from crawlerlib.rng import randint, seed_states, uniform

plotting.use_course_style()
SLIPS = [0.0, 0.05, 0.1, 0.2]
firm = CrawlerMDP()
v_star = planning.max_mean_cycle(firm)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The slip rule, exactly
#
# `CrawlerMDP(slip=p)` keeps the tables `T` and `R` of the moves themselves and adds, for every
# pair, its two outcomes: the commanded move with probability 1 − p, and the slipped move with
# probability p. Its expected reward is (1 − p)·R(s, a) + p·R(s, ã), with ã the next move of the cycle.
# These outcome tables are the course's one model of a slippery floor: the planners below sum over
# them, and the learners that walk on a slippery floor (Q-learning, Dyna-Q, R-MAX) sample their steps
# from them (one uniform number u per step; the move slips when u < p), so a planner and a learner
# cannot disagree about what the floor does. The learners whose model keeps one outcome per pair refuse
# a slippery floor instead.

# %% slideshow={"slide_type": "subslide"}
slippery = CrawlerMDP(slip=0.1)
nxt, prob, rew = planning.stochastic.outcome_tables(slippery)
s0 = slippery.start
rows = ["| commanded move | carried out (p) → state, Δx | slipped (p) → state, Δx | expected Δx |", "| --- | --- | --- | ---: |"]
for a in range(4):
    rows.append(f"| {physics.ACTION_NAMES[a]} | {physics.ACTION_NAMES[a]} ({prob[s0, a, 0]:.2f}) → {slippery.decode(nxt[s0, a, 0])}, "
                f"{rew[s0, a, 0]:+.3f} | {physics.ACTION_NAMES[physics.SLIP_ACTION[a]]} ({prob[s0, a, 1]:.2f}) → "
                f"{slippery.decode(nxt[s0, a, 1])}, {rew[s0, a, 1]:+.3f} | {slippery.expected_rewards[s0, a]:+.3f} |")
stochastic_rows = np.allclose(prob.sum(axis=2), 1.0) and (prob >= 0).all()
display(Markdown("From the start state " + str(slippery.decode(s0)) + ", slip 0.1:\n\n" + "\n".join(rows)
                 + f"\n\nEvery row of the {slippery.n_states * 4:,} pairs' outcome probabilities sums to 1: "
                 f"{'a stochastic matrix' if stochastic_rows else 'NOT a stochastic matrix'}."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Planning in expectation
#
# The Bellman optimality equation now averages over the outcomes:
#
# $$Q^*(s, a) = \sum_{k} p_k \,\big[r_k + \gamma \max_{a'} Q^*(s'_k, a')\big].$$
#
# **Why Karp no longer applies.** On a firm floor a policy *chooses* its cycle, and Karp finds the
# best cycle of the graph. With a slip the robot cannot follow a cycle: every move may land it
# elsewhere, and what a policy controls is a Markov chain over states. Its velocity is the chain's
# long-run average reward, its **gain**. The best gain is found by **relative value iteration**:
# iterate the undiscounted backup h ← max_a Σ p_k (r_k + h(s′_k)) and subtract h at a reference state
# each time, so the values stay bounded; the amount subtracted converges to the gain. (A "lazy" chain,
# which stays put with probability ½, makes the iteration converge even on a firm floor, where every
# policy is periodic.)

# %% slideshow={"slide_type": "subslide"}
gains = {p: planning.average_reward(CrawlerMDP(slip=p), tol=1e-9) for p in tqdm(SLIPS, desc="optimal gains", leave=False)}
discounted = {p: planning.expected_value_iteration(CrawlerMDP(slip=p), gamma=0.99, tol=1e-8) for p in SLIPS}
rows = ["| slip p | optimal gain (relative value iteration) | % of the firm floor's v\\* | (1 − γ)·V\\*(start), γ = 0.99 |",
        "| ---: | ---: | ---: | ---: |"]
for p in SLIPS:
    rows.append(f"| {p} | {gains[p].gain:.4f} | {100 * gains[p].gain / v_star:.0f} % | {(1 - 0.99) * discounted[p].V[firm.start]:.4f} |")
karp_agrees = abs(gains[0.0].gain - v_star) < 1e-8
display(Markdown("\n".join(rows) + f"\n\nAt p = 0 relative value iteration gives {gains[0.0].gain:.6f}, Karp {v_star:.6f}: "
                 + ("the same number, computed by a method that also works when moves slip." if karp_agrees else "they DISAGREE.")))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(6.5, 4))
ax.plot(SLIPS, [gains[p].gain for p in SLIPS], "o-", color="k", label="optimal gain (exact)")
ax.axhline(v_star, color="gray", ls=":", label=f"firm floor v* = {v_star:.3f} (Karp)")
ax.set(xlabel="slip probability p", ylabel="best long-run velocity", ylim=(0, 1.0),
       title="How much a slippery floor costs the best possible crawl")
ax.legend()
fig.tight_layout()
plotting.save(fig, "slip_gain.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise A1.1: one backup on a slippery floor.** Write the value of commanding move `a` in
# state `s` when the floor slips with probability `p`: the move itself with probability 1 − p, the
# next move of the cycle (`physics.SLIP_ACTION[a]`) with probability p, each worth its reward plus
# γ times the value `V` of the state it leads to. This is one entry of the backup above.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def slippery_backup(T, R, V, s, a, p, gamma):
    """Σ over the two outcomes of commanding a in s: probability × (reward + γ V(next state))."""
    # BEGIN SOLUTION
    slipped = physics.SLIP_ACTION[a]
    carried = R[s, a] + gamma * V[T[s, a]]
    return (1 - p) * carried + p * (R[s, slipped] + gamma * V[T[s, slipped]])
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("A1.1", slippery_backup)
# exercises.hint("A1.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A1.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Relative value iteration, by hand.** The table of gains above came from `planning.average_reward`. Here is the
# whole method on the page, on the outcome tables of section 1: back up h over every pair's outcomes without
# discount, take the best move, make the chain lazy, and re-centre at a reference state. When h stops changing
# but for a constant, that constant is the lazy chain's gain, τ times the real one.

# %% slideshow={"slide_type": "subslide"}
def relative_value_iteration(mdp, tau=0.5, tol=1e-9, max_sweeps=100_000):
    """(best gain, sweeps) of ``mdp`` by relative value iteration on the lazy chain."""
    nxt, prob, rew = planning.stochastic.outcome_tables(mdp)  # (state, move, outcome) arrays
    h = np.zeros(nxt.shape[0])
    for sweep in range(1, max_sweeps + 1):
        best = (prob * (rew + h[nxt])).sum(axis=2).max(axis=1)  # max over moves of Σ over outcomes p·(r + h(next))
        lazy = tau * best + (1 - tau) * h  # stay put with probability 1 − τ
        change = lazy - h
        if change.max() - change.min() < tol:  # the same change everywhere: h is settled, up to a constant
            return (change.max() + change.min()) / 2 / tau, sweep
        h = lazy - lazy[0]  # re-centre at the reference state 0, so that h stays bounded
    raise RuntimeError(f"relative value iteration did not settle in {max_sweeps} sweeps")


rvi_gain, rvi_sweeps = relative_value_iteration(slippery)
rvi_agrees = abs(rvi_gain - gains[0.1].gain) < 1e-7
display(Markdown(f"Slip 0.1: the gain by hand, after {rvi_sweeps:,} sweeps, and `planning.average_reward`'s "
                 + ("agree to within 10⁻⁷." if rvi_agrees else f"DISAGREE ({rvi_gain:.6f} against {gains[0.1].gain:.6f}).")))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Does the determinism probe of act 11 notice?** It walks at random and checks that every pair
# always gave the same outcome.

# %% slideshow={"slide_type": "subslide"}
probes = {p: planning.determinism_probe(CrawlerMDP(slip=p), steps=200_000, seed=seed(11)) for p in (0.0, 0.1)}
display(Markdown(" ".join(
    f"Slip {p}: {r.deterministic_fraction:.3f} of the repeated pairs always gave the same outcome, and the rebuilt "
    f"model disagrees with the tables on {r.table_mismatches:,} pairs." for p, r in probes.items())
    + " The probe detects the slip at once: a table of one outcome per pair no longer describes the world."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The learners on a slippery floor
#
# The agents of the acts, unchanged but for the floor: they choose a move, the move may slip, and
# they learn about the move they chose. Q-learning (100,000 steps) and Dyna-Q (n = 50, 30,000 steps)
# with the recipe of act 9; R-MAX with m = 1, the tuned R_max = 1 (30,000 steps), which trusts one
# visit per pair, and with m = 3, which averages three. 10 seeds each (5 for R-MAX, whose planning after
# every new pair makes it the slowest; the claim check reads 1,600 seeds of R-MAX m = 1 and Q-learning, computed
# in the build); every score as a percentage of the *slippery* optimum, the gain at that p.

# %% slideshow={"slide_type": "-"}
LEARNERS = {
    "Q-learning": lambda m: agents.q_learning(m, 100_000, seeds=seeds(10), alpha=0.5, gamma=0.99),
    "Dyna-Q n = 50": lambda m: agents.dyna_q(m, 30_000, seeds=seeds(10), n_planning=50, alpha=0.5, gamma=0.99),
    "R-MAX m = 1": lambda m: agents.r_max(m, 30_000, seeds=seeds(5), optimistic_reward=1.0, m=1),
    "R-MAX m = 3": lambda m: agents.r_max(m, 30_000, seeds=seeds(5), optimistic_reward=1.0, m=3),
}
score = {name: {} for name in LEARNERS}
last_learned = {}  # R-MAX: per seed, the step after which its last pair became known
recorded = {}  # R-MAX m = 3 at each slip: the m outcomes it recorded of every pair, and which pairs it knows


def train_learners(slips):
    """Every learner at every slip of ``slips``: max_v as a percentage of that floor's optimal gain."""
    for p in tqdm(slips, desc="slips", leave=False):
        world = CrawlerMDP(slip=p)
        for name, train in LEARNERS.items():
            run = train(world)
            score[name][p] = 100 * metrics.max_velocity(run.rewards) / gains[p].gain
            if name.startswith("R-MAX"):
                last_learned[name, p] = run.model["known_at"].max(axis=(1, 2))
            if name == "R-MAX m = 3":
                recorded[p] = run.model["outcomes"], run.model["known"]


train_learners(SLIPS[:1])  # one slip per cell, so that each cell runs in a couple of seconds

# %% slideshow={"slide_type": "-"}
train_learners(SLIPS[1:2])

# %% slideshow={"slide_type": "-"}
train_learners(SLIPS[2:3])

# %% slideshow={"slide_type": "subslide"}
train_learners(SLIPS[3:])
rows = ["| learner | " + " | ".join(f"p = {p}" for p in SLIPS) + " |", "| --- |" + " ---: |" * len(SLIPS)]
for name in LEARNERS:
    rows.append(f"| {name} | " + " | ".join(f"{np.median(score[name][p]):.0f} %" for p in SLIPS) + " |")
display(Markdown("Median max_v as a percentage of the optimal gain at each slip:\n\n" + "\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(7.5, 4.2))
for name, color in zip(LEARNERS, ["#1f77b4", "#9467bd", "#d62728", "#ff7f0e"]):
    q25, q50, q75 = np.array([np.quantile(score[name][p], [0.25, 0.5, 0.75]) for p in SLIPS]).T
    ax.plot(SLIPS, q50, "o-", color=color, label=name)
    ax.fill_between(SLIPS, q25, q75, color=color, alpha=0.15)
ax.axhline(100, color="k", ls="--", lw=1, label="the optimum at each p")
ax.set(xlabel="slip probability p", ylabel="max_v, % of the slippery optimum (median, IQR)", ylim=(0, 110),
       title="Learners on a slippery floor: who loses what")
ax.legend(fontsize=8, loc="lower left")
fig.tight_layout()
plotting.save(fig, "slip_learners.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise A1.2: how often does a model of m visits miss the slip?** R-MAX with m = 3 records three outcomes
# of a pair before it trusts it. On a floor that slips with probability p, independently at every step, what is
# the chance that all m recorded outcomes are the commanded move, so that the model has seen no slip at all for
# that pair? Predict it on paper for p = 0.2 and m = 3 before you write the function; the cell after the check
# compares it with what R-MAX actually recorded.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def none_slipped(p, m):
    """The chance that m independent visits of a pair, each slipping with probability p, show no slip."""
    # BEGIN SOLUTION
    return (1 - p) ** m
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("A1.2", none_slipped)
# exercises.hint("A1.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A1.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
outcomes, known = recorded[SLIPS[-1]]
floor = CrawlerMDP(slip=SLIPS[-1])
commanded, slipped_to = floor.T, floor.T[:, physics.SLIP_ACTION]
telling = known & (commanded != slipped_to)[None]  # known pairs whose slip lands elsewhere: a slip can be seen
unslipped = (outcomes == commanded[None, :, :, None]).all(axis=3)
observed_share = unslipped[telling].mean()
if exercises.ready("A1.2", none_slipped):  # your function of exercise A1.2
    three_agree = none_slipped(SLIPS[-1], 3)
    prediction = (f"Your `none_slipped({SLIPS[-1]}, 3)` predicts {100 * three_agree:.1f} % of pairs with no slip among "
                  f"their three outcomes; R-MAX recorded none on {100 * observed_share:.1f} % of the "
                  f"{int(telling.sum()):,} known pairs whose slip lands elsewhere (5 seeds), "
                  + ("the prediction within the sampling noise of that many pairs."
                     if abs(three_agree - observed_share) < 3 * np.sqrt(three_agree * (1 - three_agree) / telling.sum())
                     else "further apart than the sampling noise of that many pairs: the visits are not independent "
                          "draws, or the pairs R-MAX came to know are not a fair sample."))
else:
    three_agree = None
    prediction = (f"At p = {SLIPS[-1]}, R-MAX with m = 3 recorded three outcomes with no slip on {100 * observed_share:.1f} % "
                  "of the pairs it knows (those whose slip lands elsewhere); exercise A1.2 predicts that share.")
display(Markdown(prediction))

# %% slideshow={"slide_type": "subslide"}
drop = {name: np.median(score[name][0.0]) - np.median(score[name][0.2]) for name in LEARNERS}
most = max(drop, key=drop.get)
display(Markdown(
    "From p = 0 to p = 0.2 the median score, as a share of each floor's own optimum, changes by "
    + ", ".join(f"{-d:+.0f} points for {name}" for name, d in drop.items()) + f". {most} loses most. "
    "Two different things go wrong. Dyna-Q's model keeps the latest outcome of each pair and replays it fifty times a "
    "step as if it were certain, and R-MAX with m = 1 fixes a pair's outcome at its first visit: both plan on a model "
    "that is wrong, by construction, on the pairs whose one recorded outcome was a slip. R-MAX with m = 3 does not "
    "assume determinism: it averages three outcomes. Its trouble is the price of that average. Three draws are a "
    f"coarse estimate of a 20 % slip (on {100 * observed_share:.0f} % of the pairs it knows, all three show none), and every "
    "pair must be *chosen* three times before it is trusted, with the floor sending the robot elsewhere one time in "
    f"five: at p = 0.2 its last pair becomes known at step {np.median(last_learned['R-MAX m = 3', 0.2]):,.0f} of 30,000 "
    f"(median), against {np.median(last_learned['R-MAX m = 3', 0.0]):,.0f} at p = 0, so it is still exploring, by "
    "design, when the budget ends. Q-learning never trusted a model: its step size α averages the outcomes it sees, and "
    "its score (low, for the reasons of acts 3 to 12) hardly moves."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. A worked example: the flag maze
#
# The source's maze is a 4 × 5 grid with obstacles, three flags, a start and a goal; moves are up,
# right, down, left; with probability 0.1 a move slips to the next one clockwise (up → right, as its
# example says); a move into an obstacle or the border bounces back. It gives neither the layout nor
# the rewards, so **this layout and these rewards are the course's design**: +1 for each flag the
# first time it is reached, +10 on reaching the goal, which ends the episode. The maze lives in
# `crawlerlib.course.flag_maze` (the build trains thousands of seeds on it for the claims below); a state
# is a (cell, flags collected) pair, and `flag_maze.move` is the whole rule of one move:

# %% slideshow={"slide_type": "subslide"}
display(Markdown(f"```python\n{inspect.getsource(flag_maze.move)}```"))
END = flag_maze.END


def episodes(maze, policy, n, rng):
    """(flags collected, steps) of ``n`` episodes of ``policy`` (an array, or a callable of state and rng)."""
    out = []
    for _ in range(n):
        s, steps, collected = maze.start, 0, 0
        while s != END and steps < 200:
            a = policy[s] if isinstance(policy, np.ndarray) else policy(s, rng)
            k = 1 if rng.random() < maze.probabilities[s, a, 1] else 0
            nxt_s = maze.successors[s, a, k]
            collected += int(maze.outcome_rewards[s, a, k] % 10 == 1)
            s, steps = nxt_s, steps + 1
        out.append((collected, steps))
    return np.array(out)


maze = flag_maze.FlagMaze(slip=0.1)
rng = np.random.default_rng(seed(3))
plans = {g: planning.expected_value_iteration(maze, gamma=g, tol=1e-10) for g in (0.9, 0.99)}
outcome = {g: episodes(maze, plans[g].policy, 2000, rng) for g in plans}
display(Markdown("\n".join(["| γ | flags collected (mean of 2,000 episodes) | steps to the goal (mean) |", "| ---: | ---: | ---: |"]
                           + [f"| {g} | {o[:, 0].mean():.2f} | {o[:, 1].mean():.1f} |" for g, o in outcome.items()])
                 + "\n\n```\n" + "\n".join(flag_maze.LAYOUT) + "\n```\nS start, G goal, F flag, # obstacle."))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Q-learning in the maze, and what ε and α do.** An episodic Q-learner on the same maze: ε-greedy
# with random ties, 1,500 episodes, γ = 0.99. We measure how much an episode still swings at the end
# of training: the standard deviation over the last 300 episodes of its return and of its number of
# steps to the goal (the source's two measures), for a small and a large ε and a small and a large
# learning rate, over 400 seeds here (and thousands more in the build, for the claims). The learner is
# written twice: in plain Python below, as it reads in a textbook, and jitted with numba in
# `flag_maze.q_learning_episodes` (the same steps, the tie among the best moves picked by a loop instead
# of an array), which makes thousands of seeds of 1,500 episodes affordable; both draw from the course's
# seeded generator, and they are checked to give the same returns, bit for bit, before the fast one is used.

# %% slideshow={"slide_type": "subslide"}
def maze_q_learning(maze, episodes_n, alpha, epsilon, gamma, rng):
    """Episodic ε-greedy Q-learning on the maze; the return and the number of steps of every episode.
    ``rng`` is a generator row of ``crawlerlib.rng.seed_states``."""
    Q, returns, lengths = np.zeros((flag_maze.N_STATES, 4)), np.zeros(episodes_n), np.zeros(episodes_n)
    for e in range(episodes_n):
        s, total, steps = maze.start, 0.0, 0
        while s != END and steps < flag_maze.MAX_STEPS:
            if uniform(rng) < epsilon:
                a = randint(rng, 4)
            else:
                best = np.flatnonzero(Q[s] == Q[s].max())  # ties broken at random
                a = int(best[randint(rng, len(best))])
            k = 1 if uniform(rng) < maze.probabilities[s, a, 1] else 0
            s_next, r = maze.successors[s, a, k], maze.outcome_rewards[s, a, k]
            td_error = r + (0.0 if s_next == END else gamma * Q[s_next].max()) - Q[s, a]
            Q[s, a] += alpha * td_error
            s, total, steps = s_next, total + r, steps + 1
        returns[e], lengths[e] = total, steps
    return returns, lengths


MAZE_RUNS = 400
plain = maze_q_learning(maze, 60, 0.6, 0.5, 0.99, seed_states([seed(5)])[0])
fast = flag_maze.q_learning_episodes(maze.world, (60, 0.6, 0.5, 0.99), seed_states([seed(5)])[0])
same = all(np.array_equal(p, f) for p, f in zip(plain, fast))
SETTINGS = flag_maze.SETTINGS  # name: (α, ε): a small and a large ε, a small and a large α
MAZE_SEEDS = seeds(MAZE_RUNS)
late_swing, step_swing = {}, {}  # per seed: the std of the last 300 episodes' returns, and of their steps
for name, (alpha, eps) in tqdm(SETTINGS.items(), desc=f"{MAZE_RUNS} seeds a setting", leave=False):
    late_swing[name], step_swing[name] = flag_maze.late_spreads(maze, MAZE_SEEDS, alpha=alpha, epsilon=eps)
display(Markdown(f"Plain Python and jitted, 60 episodes from the same seed: "
                 f"{'the same returns and steps' if same else 'DIFFERENT returns'}. Standard deviation over the last 300 "
                 f"episodes (median of {MAZE_RUNS} seeds), of the return: "
                 + ", ".join(f"{name}: **{np.median(v):.2f}**" for name, v in late_swing.items())
                 + "; of the number of steps: " + ", ".join(f"{name}: **{np.median(v):.1f}**" for name, v in step_swing.items())
                 + "."))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"A slip makes each pair a distribution over two outcomes; planning averages over them, and at p = 0 relative value "
    f"iteration gives Karp's v* = {v_star:.4f} exactly.",
    f"The best velocity falls from {gains[0.0].gain:.3f} to {gains[0.2].gain:.3f} at p = 0.2: a slippery floor costs the "
    "optimum itself, before any learning.",
    f"R-MAX with m = 1 falls from {np.median(score['R-MAX m = 1'][0.0]):.0f} % to {np.median(score['R-MAX m = 1'][0.2]):.0f} % "
    "of the optimum: a model that trusts one visit is wrong on a stochastic floor.",
    f"In the maze, γ = 0.99 collects {outcome[0.99][:, 0].mean():.2f} flags on average against {outcome[0.9][:, 0].mean():.2f} "
    f"for γ = 0.9. Late in training the steps to the goal swing with a spread of "
    f"{np.median(step_swing['ε 0.5, α 0.1']):.1f} at ε = 0.5, {np.median(step_swing['ε 0.05, α 0.1']):.1f} at ε = 0.05 and "
    f"{np.median(step_swing['ε 0.05, α 0.6']):.1f} at α = 0.6; the returns with {np.median(late_swing['ε 0.5, α 0.1']):.2f}, "
    f"{np.median(late_swing['ε 0.05, α 0.1']):.2f} and {np.median(late_swing['ε 0.05, α 0.6']):.2f}.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check
#
# The claims of the source's maze, on the course's layout, and the course's own about the crawler.

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act="A1", title="A slippery floor")
MAZE_SETUP = ("the course's 4 × 5 layout and rewards (+1 a flag, +10 the goal; the source gives neither), slip 0.1 "
              "clockwise")
flag_gap = stats.bootstrap_groups([outcome[0.99][:, 0], outcome[0.9][:, 0]], lambda a, b: a.mean() - b.mean())
check.add("A1.1", "a γ of 0.9 collects fewer flags than 0.99 (2 against 3)", "2 vs 3 flags",
          claims.at_least("flags at γ = 0.99 − at γ = 0.9 (mean of 2,000 episodes each)", flag_gap, 0.5, "≥ 0.5"),
          setup=MAZE_SETUP + "; the γ-optimal policies by value iteration in expectation",
          measured=f"{outcome[0.9][:, 0].mean():.2f} vs {outcome[0.99][:, 0].mean():.2f} flags",
          quote="we used γ = 0.9, and the corresponding trajectory captured 2 flags … choosing a less aggressive discount "
                "γ = 0.99 will yield a trajectory that captures all 3 flags")
maze_more = evidence.load("a1_maze_spreads")  # the same settings on seeds after the page's, computed in the build
late_all = {k: np.concatenate([v, maze_more["returns"][k]]) for k, v in late_swing.items()}
step_all = {k: np.concatenate([v, maze_more["steps"][k]]) for k, v in step_swing.items()}
maze_runs = MAZE_RUNS + maze_more["seeds"]
swing_gap = lambda a, b: np.median(a) - np.median(b)  # noqa: E731
swing_setup = (f"; {flag_maze.EPISODES:,} episodes, γ = {flag_maze.GAMMA}, {maze_runs:,} seeds a setting (this page's "
               f"{MAZE_RUNS} and {maze_more['seeds']:,} more from the build); spread = std over the last {flag_maze.LAST} "
               "episodes")
return_swing = claims.at_least("late-return spread, ε 0.5 − ε 0.05",
                               stats.bootstrap_groups([late_all["ε 0.5, α 0.1"], late_all["ε 0.05, α 0.1"]], swing_gap),
                               0.1, "≥ 0.1 (a tenth of a flag's reward)")
# what deciding the return part would take, if its estimate stayed put and its interval narrowed as 1/√seeds
return_seeds = return_swing.samples_to_decide(maze_runs)
steps_swing = claims.at_least("late spread of the steps to the goal, ε 0.5 − ε 0.05",
                              stats.bootstrap_groups([step_all["ε 0.5, α 0.1"], step_all["ε 0.05, α 0.1"]], swing_gap),
                              1.0, "≥ 1 step")
check.add("A1.2", "a large ε makes Q-learning oscillate, in its return and in its steps to the goal", "large oscillation",
          [return_swing, steps_swing],
          setup=MAZE_SETUP + swing_setup + "; α = 0.1",
          measured=", ".join(f"{k}: {np.median(v):.2f} (return), {np.median(step_all[k]):.1f} (steps)"
                             for k, v in late_all.items() if "α 0.1" in k),
          quote="When ε is set too large, Q-learning has difficulty reaching convergence and there is a large oscillation "
                "in average reward, and number of steps taken to reach the goal.",
          settle=(f"the return part's estimate, {return_swing.estimate:.3f}, is near its band's edge at "
                  f"{return_swing.nearest_edge:g} (a tenth of a flag's "
                  f"reward): margin {return_swing.margin_text()}, where a part decides at {claims.MARGIN:g} w; "
                  + (f"about {return_seeds:,} seeds a setting in place of {maze_runs:,} would decide it, if the estimate "
                     "stayed where it is" if return_seeds else "it sits on the edge, so no number of seeds decides it")
                  + f"; the steps part {steps_swing.verdict} ({steps_swing.margin_text()})")
          if return_seeds != maze_runs else "")  # (a part that decides needs nothing more)
check.add("A1.3", "a large learning rate makes the number of steps to the goal vary more", "larger variance in the number of steps",
          claims.at_least("late spread of the steps to the goal, α 0.6 − α 0.1",
                          stats.bootstrap_groups([step_all["ε 0.05, α 0.6"], step_all["ε 0.05, α 0.1"]], swing_gap),
                          0.0, "≥ 0 (larger, by any amount: the study gives none)"),
          setup=MAZE_SETUP + swing_setup + "; ε = 0.05",
          measured=", ".join(f"{k}: {np.median(v):.1f}" for k, v in step_all.items() if "ε 0.05" in k),
          quote="In general, when learning rate increases, there is a larger variance in the number of steps taken to reach "
                "the goal.")
check.add("A1.3c", "a large learning rate makes the return oscillate", "—",
          claims.at_least("late-return spread, α 0.6 − α 0.1",
                          stats.bootstrap_groups([late_all["ε 0.05, α 0.6"], late_all["ε 0.05, α 0.1"]], swing_gap),
                          0.1, "≥ 0.1 (a tenth of a flag's reward)"),
          setup=MAZE_SETUP + swing_setup + "; ε = 0.05",
          measured=", ".join(f"{k}: {np.median(v):.2f}" for k, v in late_all.items() if "ε 0.05" in k),
          course_reading=True)
one_visit = evidence.load("a1_one_visit_drop")  # 1,600 seeds a learner and a slip, computed in the build
drop_groups = [np.array(one_visit["scores"][f"{name}|{p}"]) for name in ("R-MAX m = 1", "Q-learning") for p in (0.0, 0.2)]
mean_drop = {name: np.mean(drop_groups[2 * k]) - np.mean(drop_groups[2 * k + 1]) for k, name in enumerate(("R-MAX m = 1", "Q-learning"))}
check.add("A1.4", "a one-visit model breaks on a slippery floor: R-MAX m = 1 loses more than Q-learning",
          "— (not in the sources)",
          claims.at_least("mean drop from p = 0 to 0.2, R-MAX m = 1 − Q-learning (points of the optimum)",
                          stats.bootstrap_groups(drop_groups, lambda a, b, c, d: (a.mean() - b.mean()) - (c.mean() - d.mean())),
                          10.0, "≥ 10 points"),
          setup=f"the crawler with slip 0 and 0.2; R-MAX 30,000 steps, Q-learning 100,000; {one_visit['runs']} seeds each; "
                "means, not medians: Q-learning's scores have two modes (about half of the optimum, or nearly nothing), "
                "and a median jumps between them",
          measured=f"R-MAX m = 1 {-mean_drop['R-MAX m = 1']:+.0f}, Q-learning {-mean_drop['Q-learning']:+.0f} points",
          course_reading=True,
          settle=f"more seeds than the build's {one_visit['runs']:,}: the extra loss, "
                 f"{mean_drop['R-MAX m = 1'] - mean_drop['Q-learning']:.1f} points, is near the band's edge at 10")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"A1.1": "holds", "A1.2": "holds", "A1.3": "holds", "A1.3c": "does not hold", "A1.4": "holds"})
assert same and rvi_agrees  # the jitted maze learner is the plain one
assert (flag_maze.EPISODES, flag_maze.GAMMA, flag_maze.LAST, MAZE_RUNS) == (1500, 0.99, 300, 400)  # section 4's prose names them
assert stochastic_rows and karp_agrees
assert all(gains[a].gain > gains[b].gain for a, b in zip(SLIPS, SLIPS[1:]))   # the optimum falls with the slip
assert probes[0.0].deterministic_fraction == 1.0 and probes[0.1].deterministic_fraction < 0.5

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Give R-MAX with m = 3 a budget of 100,000 steps at p = 0.1. Does averaging three outcomes make its
# model good enough to beat Dyna-Q? How many of the 7,488 pairs does it get to know?
