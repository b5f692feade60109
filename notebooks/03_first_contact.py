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
# # Act 3 · First contact: Q-learning with ε-greedy
#
# The textbook answer to an unknown MDP is tabular Q-learning. The agent keeps a table
# $Q(s, a)$ of how good each action is in each state. After every step it nudges the entry
# it just used towards what it saw:
#
# $$Q(s,a) \leftarrow Q(s,a) + \alpha\,\big[r + \gamma \max_{a'} Q(s',a') - Q(s,a)\big].$$
#
# It explores ε-greedily: with probability ε a random action, otherwise the best one by the table
# (ties broken at random). ε starts at 1 (pure exploration) and decays linearly.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# > **New words in this act:**
# > * **Q-table**: the learner's estimate of Q(s, a), one number per (state, action) pair;
# > * **α (learning rate)**: how far one update moves an entry towards its target;
# > * **ε-greedy**: a random action with probability ε, else the best by the table;
# > * **bootstrapping**: updating an estimate towards a target built from other estimates;
# > * **off-policy**: learning the value of one policy (greedy) while following another (exploring);
# > * **SARSA**: Q-learning's on-policy sibling: its target uses the action actually taken next.
#
# **You will learn**
#
# * how the Q-table fills in as the agent explores, and how to read a learning curve;
# * why one training run is not evidence, and how the course reports seeds (median and spread);
# * how to read the study's first numbers, and the budget they actually belong to.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display

from crawlerlib import CrawlerMDP, agents, metrics, planning, plotting, seeds
from crawlerlib.course import claims, exercises, recap
from crawlerlib.course.claims import FAILS, ClaimCheck, within
from crawlerlib.rng import randint, seed_states, uniform  # the agents' per-run random generator

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The algorithm, on the page
#
# Here is the whole agent in plain Python: the ε schedule, the ε-greedy choice with random
# tie-breaking, the update, and the bookkeeping of rewards. Every term of the update has a job:
# `r` is what the step paid, `γ · max Q[s']` is the table's estimate of everything that follows,
# and α sets how far one surprise moves the entry. The random numbers come from the run's own
# generator (`seed_states`), the same stream the library's agent uses. One piece is left for you,
# the update itself (exercise 3.1); the loop below then runs with your code.

# %% [markdown] slideshow={"slide_type": "fragment"}
# **Exercise 3.1: the update.** Write the Q-learning update of one transition (s, a, r, s′): move
# Q(s, a) a fraction α of the way to the target r + γ max over a′ of Q(s′, a′), and return the table.
# The check tries random tables and recognises the usual slips (a lost γ, the wrong state in the max).

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def q_update(Q, s, a, r, s_next, alpha, gamma):
    """Q after one Q-learning update of the pair (s, a)."""
    # BEGIN SOLUTION
    target = r + gamma * Q[s_next].max()
    Q[s, a] += alpha * (target - Q[s, a])
    return Q
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("3.1", q_update)
# exercises.hint("3.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("3.1").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
def greedy_with_random_ties(q_row, rng):
    """A best action of ``q_row``, every tied best action equally likely (reservoir sampling)."""
    best_action, best, ties = 0, q_row[0], 1
    for a in range(1, len(q_row)):
        if q_row[a] > best:
            best_action, best, ties = a, q_row[a], 1
        elif q_row[a] == best:
            ties += 1
            if randint(rng, ties) == 0:  # the k-th tie replaces the choice with probability 1/k
                best_action = a
    return best_action


def q_learning_by_hand(mdp, budget, seed, alpha, gamma, eps_start=1.0, eps_end=0.05, eps_decay=None):
    """Tabular ε-greedy Q-learning, one run: returns the Q-table and the reward of every step."""
    eps_decay = eps_decay or int(round(0.6 * budget))
    rng = seed_states([seed])[0]
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    rewards = np.zeros(budget)
    s = mdp.start
    for t in range(budget):
        epsilon = eps_start + (eps_end - eps_start) * min(t / eps_decay, 1.0)  # linear, then flat
        if uniform(rng) < epsilon:
            a = randint(rng, mdp.n_actions)              # explore
        else:
            a = greedy_with_random_ties(Q[s], rng)       # exploit
        s_next, r = mdp.T[s, a], mdp.R[s, a]
        Q = q_update(Q, s, a, r, s_next, alpha, gamma)   # exercise 3.1: move Q[s, a] towards r + γ max Q[s']
        rewards[t] = r
        s = s_next
    return Q, rewards


small = CrawlerMDP(9, 13)  # CS188's resolution: plain Python is slow, so a smaller crawler and budget
if exercises.ready("3.1", q_update):  # your q_update as it is now, checked again if it changed since the check cell
    by_hand_Q, by_hand_rewards = q_learning_by_hand(small, budget=20_000, seed=seeds(1)[0], alpha=0.5, gamma=0.95)
    fast = agents.q_learning(small, budget=20_000, seeds=seeds(1), alpha=0.5, gamma=0.95)
    parted = np.flatnonzero(by_hand_rewards != fast.rewards[0])
    q_gap = float(np.abs(by_hand_Q - fast.Q[0]).max())
    same_run = parted.size == 0 and q_gap <= 1e-9  # Q-values compared to rounding: 1e-9, as the check does
    if same_run:
        agreement = ("**the same run, step for step**: every reward identical, and every Q-value "
                     + ("identical" if q_gap == 0 else f"equal to rounding (the largest difference is {q_gap:.0e}: an update "
                        "written in another order, such as (1 − α)Q + α·target, rounds differently, so the course compares "
                        "Q-values within 10⁻⁹)"))
    else:
        agreement = (f"**runs that part at step {int(parted[0]) + 1:,}**" if parted.size else "**different Q-tables**") + (
            f" (largest Q difference {q_gap:.1e}): an update equal to the library's up to rounding can still break an "
            "exact tie between two actions the other way, and from there the runs go different ways")
    display(Markdown(
        f"On `CrawlerMDP(9, 13)`, 20,000 steps: the plain loop, with your `q_update`, and `agents.q_learning` give "
        f"{agreement} (peak velocity {metrics.max_velocity(by_hand_rewards):.3f}, "
        f"{metrics.max_velocity(by_hand_rewards) / planning.max_mean_cycle(small):.0%} of this crawler's own "
        f"v\\* = {planning.max_mean_cycle(small):.3f}: its buckets are {mdp.n_arm // small.n_arm} times coarser, so each step "
        "moves the body further than on the full crawler). The library's version is the same loop "
        "compiled by numba and run on all cores, one seed per thread: fast enough to train 10 seeds of 100,000 steps "
        "on the full crawler in a fraction of a second, which is what lets every act of this course use many seeds."
    ))
else:
    display(Markdown("*Finish exercise 3.1 above (its check says what is still wrong): this loop then runs with your "
                     "`q_update`, and is compared step for step with the library's agent.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert same_run  # the loop on the page, with the solution of 3.1, is the library's agent

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Why this works.** Three ideas carry the update.
#
# * **Bootstrapping.** The target r + γ max Q(s′, ·) uses the table's own estimate of what follows. A reward
#   found once flows back one step to the state before it at the next visit, then one more, without waiting
#   for the run to end: the Bellman equation of act 2, enforced one entry at a time.
# * **The off-policy max.** The target takes the *best* next action, not the one the agent will try next. So
#   the table learns the value of acting greedily even while the agent acts at random: exploring does not
#   spoil what is learned. With every pair tried again and again and α small enough, Q converges to Q\*.
# * **Zeros as optimism.** The table starts at 0. A move that pushed the body back falls below 0, so the
#   greedy choice prefers an untried move (still 0) to one known to be bad: a mild push towards the untried.
#
# **SARSA**, Q-learning's sibling, differs in one term: its target is r + γ Q(s′, a′), with a′ the action the
# agent *actually takes* next (ε-greedy). It learns the value of the exploring policy it follows (on-policy),
# so it is more cautious where a random move is costly; Q-learning learns the greedy policy's value whatever
# it does (off-policy). As ε falls towards 0 the two targets, and the policies they learn, come together.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The study's first run
#
# The study's recipe: α = 0.5, γ = 0.95, ε from 1.0 to 0.05 linearly over the first 60 % of
# training, 30,000 steps. It reports that "after 30,000 environment steps the arm crawls", with a
# mean velocity of about 0.23 and a peak (best trailing 1000-step mean) of about 0.38. We run the
# recipe on 10 seeds.
#
# **Exercise 3.2: before you run it.** How much of the run is exploration? At step t the agent draws
# its move at random with probability ε_t (the schedule above: from 1 to 0.05 over the first 60 % of the
# budget, then 0.05). Write `random_moves(budget)`: the *expected number* of steps at which it moves at
# random, in a run of `budget` steps. Derive it on paper first; then ask yourself what a budget of 30,000
# leaves for the greedy part of the run.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def random_moves(budget):
    """Expected number of ε-draws in a run of ``budget`` steps (ε: 1 → 0.05 over 60 % of it, then 0.05)."""
    # BEGIN SOLUTION
    decay = 0.6 * budget
    return decay * (1 + 0.05) / 2 + (budget - decay) * 0.05
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("3.2", random_moves)
# exercises.hint("3.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("3.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
RECIPE = dict(alpha=0.5, gamma=0.95)  # ε: 1 → 0.05 over 60 % of the budget, the default
SEEDS = seeds(10)
first = agents.q_learning(mdp, budget=30_000, seeds=SEEDS, **RECIPE)
peak, mean = metrics.max_velocity(first.rewards), metrics.mean_velocity(first.rewards)
display(Markdown(
    f"After 30,000 steps: peak velocity median **{np.median(peak):.3f}** (range {peak.min():.3f}–{peak.max():.3f}), "
    f"mean velocity median **{np.median(mean):.4f}**. Reported: peak ≈ 0.38, mean ≈ 0.23."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# The agent **does not crawl** after 30,000 steps: its best 1000-step stretch moves the body
# well under a tenth of what the optimal gait does, and on average it barely moves. Is something
# wrong with our agent, or with the claim? A sanity check first: the same code with a longer budget.
#
# ## 2. Which budget do the reported numbers belong to?
#
# We repeat the recipe (ε always decaying over 60 % of the budget) at six budgets, 10 seeds each.

# %% slideshow={"slide_type": "subslide"}
budgets = [30_000, 40_000, 50_000, 60_000, 80_000, 100_000]
scan = {B: agents.q_learning(mdp, budget=B, seeds=SEEDS, **RECIPE) for B in budgets}
scan_peak = {B: metrics.max_velocity(r.rewards) for B, r in scan.items()}
scan_mean = {B: metrics.mean_velocity(r.rewards) for B, r in scan.items()}
rows = ["| budget | ε decay | peak: median [IQR] | mean: median | seeds crawling (peak > 0.3) |", "| ---: | ---: | --- | ---: | ---: |"]
for B in budgets:
    s = metrics.summarize(scan_peak[B])
    rows.append(f"| {B:,} | {int(0.6 * B):,} | {s.median:.3f} [{s.q25:.3f}–{s.q75:.3f}] | {np.median(scan_mean[B]):.3f} | "
                f"{np.sum(scan_peak[B] > 0.3)} / {len(SEEDS)} |")
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
match = scan_peak[100_000], scan_mean[100_000]
first_crawling = min(B for B in budgets if np.mean(scan_peak[B] > 0.3) > 0.5)
display(Markdown(
    f"At **100,000** steps the recipe gives peak {np.median(match[0]):.3f} and mean {np.median(match[1]):.3f}: "
    f"the study's 0.38 and 0.23. The reported numbers describe a 100k-step run, not a 30k one. Most seeds start "
    f"crawling only from a budget of {first_crawling:,} (ε decaying over {int(0.6 * first_crawling):,} steps). Below that, "
    f"the agent stops exploring before it has found a stroke worth repeating. This is the exploration \"cliff\" "
    f"that act 7 studies. The study places it near a 22,000-step decay; here the decay grows with the budget "
    f"(60 % of it), so budget and decay move together, and act 7 separates them: one budget, fifty decays."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Watching the table fill in
#
# To see what learning looks like, we record $\max_a Q(s,a)$ for every state every 2,000 steps
# of one 100k-step run and play it back. The grid is the state space of act 2, hand bucket
# across and arm bucket up. Early on, only the states the random walk has crossed carry value.
# Later, value concentrates on the stroke the agent has settled into.

# %% slideshow={"slide_type": "subslide"}
movie = agents.q_learning(mdp, budget=100_000, seeds=seeds(1), record_every=2_000, **RECIPE)
frames = movie.values[0]
epsilon = movie.config["schedule"]
fig, ax = plt.subplots(figsize=(6.4, 4.2))
image = plotting.state_heatmap(ax, mdp, frames[-1], cmap="viridis", label="max_a Q(s, a)", vmin=0, vmax=frames.max())
title = ax.set_title("")


def show(k):
    image.set_data(plotting.state_grid(mdp, frames[k]))
    step = (k + 1) * movie.config["record_every"]
    title.set_text(f"Q-learning, step {step:,}   ε = {epsilon(step):.2f}")
    return image, title


fig.tight_layout()
path = plotting.save_frames(fig, show, len(frames), "q_evolution.gif", fps=8)  # only the image and title redrawn
display(Image(filename=str(path)))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Learning curves: `first_contact.png`
#
# A learning curve plots the trailing 1000-step mean reward, the velocity, against training
# steps. We draw the median over seeds with its interquartile band, for the 30k run and for the
# 100k run, with the optimum v\* as a dashed line.

# %% slideshow={"slide_type": "subslide"}
def velocity_band(ax, runs, label, color):
    v = metrics.trailing_mean(runs.rewards, window=1000)
    t = np.arange(1000, runs.rewards.shape[1] + 1)
    q25, q50, q75 = np.quantile(v, [0.25, 0.5, 0.75], axis=0)
    ax.fill_between(t, q25, q75, color=color, alpha=0.25, lw=0)
    ax.plot(t, q50, color=color, label=label)


fig, axes = plt.subplots(1, 2, figsize=(13, 4.2), sharey=True)
for ax, B, color in [(axes[0], 30_000, "#d62728"), (axes[1], 100_000, "#1f77b4")]:
    velocity_band(ax, scan[B], f"Q-learning, {B // 1000}k steps (median, IQR of {len(SEEDS)} seeds)", color)
    plotting.optimum_line(ax, v_star)
    ax.axhline(0.38, color="gray", ls=":", label="study: peak ≈ 0.38")
    ax.axvline(0.6 * B, color="k", lw=0.8, alpha=0.5)
    ax.annotate("ε reaches 0.05", (0.6 * B, 0.55), xytext=(4, 0), textcoords="offset points", fontsize=8)
    ax.set(xlabel="training step", title=f"Budget {B:,}: α = 0.5, γ = 0.95, ε 1 → 0.05 over 60 %")
    ax.legend(loc="center left", bbox_to_anchor=(0.0, 0.72), fontsize=8)  # clear of the v* and study lines
axes[0].set_ylabel("velocity: trailing 1000-step mean Δx")
pct_100k = 100 * np.median(scan_peak[100_000]) / v_star
fig.suptitle(f"First contact: Q-learning does not crawl after 30k steps; after 100k it peaks at {pct_100k:.0f} % of v*", fontweight="bold")
fig.tight_layout()
plotting.save(fig, "first_contact.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
crawling = scan_peak[100_000] > 0.3
display(Markdown(
    f"Two more things to read off the right panel. The curve climbs while ε falls and goes flat once ε "
    f"bottoms out, so part of what looks like learning is the agent simply exploring less. And the seeds that crawl "
    f"({np.sum(crawling)} of {len(SEEDS)}) all flatten at almost the same height, "
    f"{scan_peak[100_000][crawling].min():.3f}–{scan_peak[100_000][crawling].max():.3f}, far below the dashed line: "
    f"they agree on a gait, and it is not the best one. The other {np.sum(~crawling)} never start. Act 11 computes the best "
    f"gait, and acts 4 to 12 try to push this plateau up."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 5. The ε/τ explorer
#
# How an agent turns Q-values into actions is the heart of exploration. ε-greedy puts (1 − ε) on
# the best action and spreads ε evenly. Softmax (Boltzmann) puts mass $\propto e^{Q(a)/\tau}$ on
# every action: a low temperature τ makes it greedy, a high one uniform, and in between it prefers
# good actions *in proportion to how good they are*. The entropy, normalised by ln n, measures how
# random each policy is (0: deterministic, 1: uniform). Pick a state of the trained agent above and
# move the sliders.

# %% slideshow={"slide_type": "subslide"}
from crawlerlib import widgets

explorer = widgets.EpsilonTauExplorer(Q=movie.Q[0], mdp=mdp)
explorer.show()

# %% slideshow={"slide_type": "subslide"}
recap([
    "Q-learning with ε-greedy is a dozen lines of Python; the library runs the same loop compiled, with the same random "
    "stream, so many seeds cost little.",
    f"After the study's 30,000 steps it does not crawl: median peak **{np.median(peak):.3f}**, against the reported 0.38.",
    f"The reported numbers belong to about 100,000 steps: peak {np.median(match[0]):.3f}, mean {np.median(match[1]):.3f}.",
    f"Even then the crawling seeds flatten at {scan_peak[100_000][crawling].min():.3f}–{scan_peak[100_000][crawling].max():.3f}, "
    f"{100 * np.median(scan_peak[100_000]) / v_star:.0f} % of v*: the plateau acts 4 to 12 try to raise.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises
#
# **Exercise 3.3: ε-greedy, as a distribution.** Return the probability of each action under ε-greedy
# for Q-values `q`: every action gets ε/n, and the greedy share 1 − ε is split equally among the
# actions tied for the maximum, because the course's agents break ties at random. (The ε/τ explorer
# above draws exactly this.)

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def epsilon_greedy_probabilities(q, epsilon):
    """P(a) under ε-greedy with uniformly random tie-breaking."""
    # BEGIN SOLUTION
    q = np.asarray(q, dtype=float)
    greedy = q == q.max()
    return epsilon / q.size + (1 - epsilon) * greedy / greedy.sum()
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("3.3", epsilon_greedy_probabilities)
# exercises.hint("3.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("3.3").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=3, title="First contact")
at_100k = within(np.median(match[0]), 0.38, 0.05) and within(np.median(match[1]), 0.23, 0.15)
check.add("C3.1", "after 30,000 steps: mean velocity ≈0.23, peak ≈0.38", "mean 0.23, peak 0.38",
          [claims.near("peak at 30k", peak, 0.38, rel=0.15), claims.near("mean at 30k", mean, 0.23, rel=0.25)],
          setup="α = 0.5, γ = 0.95, ε 1 → 0.05 over 60 % of the budget (the study's first recipe; the ε schedule "
                "is the course's reading of it), 30,000 steps, 10 seeds",
          measured=f"30k: mean {np.median(mean):.4f}, peak {np.median(peak):.3f}; "
                   f"100k: mean {np.median(match[1]):.3f}, peak {np.median(match[0]):.3f} (medians)",
          quote="After 30,000 environment steps the arm crawls. The mean velocity is around 0.23 units per step. The peak — "
                "the rolling thousand-step average — is about 0.38.",
          note="not at 30k (the agent has not started crawling); the reported numbers are what the recipe gives at 100k"
          if at_100k else "")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C3.1": FAILS})
assert np.median(peak) < 0.15 and np.median(mean) < 0.01      # 30k: not crawling, on every count
assert at_100k                                                # 100k: the study's 0.38 / 0.23
assert np.all(scan_peak[100_000] < 0.5 * v_star)              # and far from the optimum
assert movie.values.shape == (1, 50, mdp.n_states)
assert np.isclose(explorer.softmax.sum(), 1.0) and 0 <= explorer.entropy["softmax"] <= 1

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Keep the budget at 30,000 but change the ε decay (the `eps_decay=` argument of `agents.q_learning`).
# Is there a decay length at which the agent crawls within 30,000 steps? Act 4 does this sweep properly.
