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
# # Act 1 · Cold open
#
# A small robot lies on a flat floor: a box with a two-joint arm. It can do four things: raise or
# lower its arm, raise or lower its hand. Pressed in the right order, those four buttons make it
# **crawl**. This course asks how an agent can discover that order from nothing but a reward
# signal, and checks every claim a study of this problem made along the way.
#
# > **New words in this act:**
# > * **crawler**: the robot of this course: a box with a two-joint arm, four actions, rewarded by how far its body moves;
# > * **policy**: a rule that picks an action in every state;
# > * **velocity**: how far a policy moves the body per step, in the long run;
# > * **v\***: the largest velocity any policy can sustain, computed exactly;
# > * **% of v\***: a learner's best 1,000-step speed as a share of v\*;
# > * **plateau**: a level a learner stops improving at, however long it trains.
#
# **You will learn**
#
# * what the crawler is, what its four actions do, and what its reward is;
# * what the *best possible* crawl looks like (computed exactly, as act 11 explains);
# * the course's promise: every number in it is measured by the notebook you are reading.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import numpy as np
from IPython.display import Image, Markdown, display

from crawlerlib import CrawlerMDP, agents, drawing, metrics, physics, planning, plotting, seeds
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import FAILS, HOLDS, ClaimCheck, settled_in

plotting.use_course_style()
mdp = CrawlerMDP()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The four buttons
#
# The robot's state is the pair (arm bucket, hand bucket). Each action moves one joint by one bucket.
# The reward of a step is **Δx**, how far the body moved forward: positive when the hand, pressed
# on the ground, drags the body forward; zero when the hand moves through the air; negative if it
# pushes the body back.

# %% slideshow={"slide_type": "subslide"}
state, x = mdp.start, 0.0
rows = ["| step | button | state (arm, hand) | Δx | position x |", "| ---: | --- | --- | ---: | ---: |"]
for k, action in enumerate([3, 3, 3, 3, 3, 3, 1, 3, 3, 3, 2, 2], start=1):
    state, reward = mdp.step(state, action)
    x += reward
    rows.append(f"| {k} | {physics.ACTION_NAMES[action]} | {mdp.decode(state)} | {reward:+.3f} | {x:.3f} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# Lowering the hand through the air earns nothing until the tip meets the ground; after that
# each further "hand down" drags the body forward. Lifting it back would slide the body back by
# exactly as much: every move is reversible, and the only way forward is a *cycle* that pushes on
# the ground and recovers through the air.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The best possible crawl
#
# Dynamic programming (act 11) computes the optimal policy π\* exactly. Here it is at work: from
# the start state it settles within a few steps into a short repeating gait.
#
# Two words the whole course uses. A policy's **velocity** is how far it moves the body per step in
# the long run. **v\*** is the largest velocity *any* policy can sustain: a number about the robot,
# not about a learner, computed exactly from the rules of the world. A learner is then scored by the
# best speed it ever reached over 1,000 consecutive steps, as a **percentage of v\***: 100 % means it
# crawled as fast as anything can. (Act 2's glossary defines these and the course's other numbers.)

# %% slideshow={"slide_type": "subslide"}
vi = planning.value_iteration(mdp, gamma=0.99)
cycle = planning.limit_cycle(mdp, vi.policy)
v_star = planning.max_mean_cycle(mdp)
n_frames = len(cycle.transient) + 4 * len(cycle)
states = [mdp.start]
for _ in range(n_frames - 1):
    states.append(int(mdp.T[states[-1], vi.policy[states[-1]]]))
rewards = planning.rollout(mdp, vi.policy, steps=n_frames)
positions = np.r_[0.0, np.cumsum(rewards)[:-1]]
fig, show_frame = drawing.gait_scene(mdp, states, positions, title=f"The optimal policy π*: a {len(cycle)}-step rowing gait")
path = plotting.save_frames(fig, show_frame, len(states), "crawler_optimal.gif", fps=10)  # only what moves is redrawn
display(Image(filename=str(path)))

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"The optimal gait moves the body **{v_star:.4f} units per step** on average, the most any policy can "
    f"sustain (Karp's maximum mean cycle, act 11). Its cycle has {len(cycle)} steps: "
    f"{int(np.sum(cycle.rewards > 1e-9))} that pull along the ground and {int(np.sum(cycle.rewards <= 1e-9))} that recover."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The story the study tells, and what we will check
#
# The study behind this course throws ever cleverer *model-free* methods at the crawler
# (tuned Q-learning schedules, Bayesian optimization, population-based training, a deep Q-network,
# exploration bonuses) and reports that all of them plateau far below the optimum, until
# *model-based* agents close the gap. Two of its opening claims can be measured right now with the
# plainest learner, tabular Q-learning (act 3), on the recipe the study ends up preferring
# (α = 0.5, γ = 0.99, ε from 1 to 0.05 over 60 % of the run), with 10 seeds.

# %% slideshow={"slide_type": "subslide"}
SEEDS = seeds(10)
runs_100k = agents.q_learning(mdp, budget=100_000, seeds=SEEDS, alpha=0.5, gamma=0.99)
pct_100k = metrics.percent_of_optimum(metrics.max_velocity(runs_100k.rewards), v_star)
moving = metrics.steps_to_fraction(runs_100k.rewards, v_star, fraction=0.10)
moving = metrics.steps_or_never(moving, 100_000)
display(Markdown(
    f"* After **100,000 steps**, Q-learning peaks at a median **{np.median(pct_100k):.0f} %** of v\\* "
    f"(range {pct_100k.min():.0f}–{pct_100k.max():.0f} %): the study's plateau.\n"
    f"* Q-learning first moves at 10 % of v\\* (trailing 1000-step mean) after a median of "
    f"**{int(np.median(moving)):,} steps**."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 1.2: predict, then run.** The study's next experiment gives the same learner ten times the
# experience, 1,000,000 steps, with the *same* ε schedule: ε still falls from 1 to 0.05 over the first
# 60,000 steps, and stays at 0.05 for the remaining 940,000. Before you run the next cell, predict the
# median peak as a percentage of v\* (a number from 0 to 100), and return it from `predicted_percent()`.
# The check runs the experiment and tells you how far off you were, and why.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_percent():
    """Your prediction: the median peak, in % of v*, of Q-learning after 1,000,000 steps with ε decaying over 60,000."""
    # BEGIN SOLUTION
    return 47.0  # after 60k steps the agent is greedy 95 % of the time: it keeps polishing the gait it found
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("1.2", predicted_percent)
# exercises.hint("1.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("1.2").passed  # the instructor edition's prediction is within the check's tolerance

# %% slideshow={"slide_type": "subslide"}
runs_1m = agents.q_learning(mdp, budget=1_000_000, seeds=SEEDS, alpha=0.5, gamma=0.99)  # ε decays over 600k
runs_1m_fixed = agents.q_learning(mdp, budget=1_000_000, seeds=SEEDS, alpha=0.5, gamma=0.99, eps_decay=60_000)
pct_1m = metrics.percent_of_optimum(metrics.max_velocity(runs_1m.rewards), v_star)
pct_1m_fixed = metrics.percent_of_optimum(metrics.max_velocity(runs_1m_fixed.rewards), v_star)
gain_fixed = np.median(pct_1m_fixed) - np.median(pct_100k)
display(Markdown(
    f"* After **1,000,000 steps** with the study's setup (the same ε schedule, decaying over the first 60,000 steps), "
    f"the median peak is **{np.median(pct_1m_fixed):.0f} %** of v\\* (range {pct_1m_fixed.min():.0f}–{pct_1m_fixed.max():.0f} %): "
    + (f"ten times the experience, spent greedily, barely moves it ({gain_fixed:+.1f} points).\n" if abs(gain_fixed) < 5 else
       f"ten times the experience moves it by {gain_fixed:+.0f} points.\n")
    + f"* After **1,000,000 steps** with the ε schedule scaled to the longer run (decaying over 600,000 steps), the median "
    f"peak is **{np.median(pct_1m):.0f} %** of v\\* (range {pct_1m.min():.0f}–{pct_1m.max():.0f} %)."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# So the plateau is real at the study's budgets, and more steps alone do not lift it; but it is not a
# wall: plain ε-greedy Q-learning with ten times the experience *and* an exploration schedule stretched
# to match nearly reaches the optimum. That changes the shape of the story. The question is not whether model-free learning
# *can* find the gait, but **how much experience it needs**. Act 12 measures this carefully, and act 14 compares
# it with the model-based agents, which need far less.

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The crawler's best possible gait moves the body **{v_star:.4f}** units per step, a {len(cycle)}-step cycle: "
    "this optimum, v*, is computed exactly (act 11) and every learner is measured against it.",
    f"Plain Q-learning after 100,000 steps peaks at **{np.median(pct_100k):.0f} %** of v* (median of 10 seeds): "
    "the plateau the study reports.",
    f"With ten times the experience and its exploration stretched to match, it reaches **{np.median(pct_1m):.0f} %**: "
    "the plateau is a matter of experience, which acts 12 and 14 measure.",
    f"It first moves at a tenth of v* after a median of {int(np.median(moving)):,} steps, the yardstick for "
    "the model-based agents of act 14.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# **Exercise 1.1: how long to get somewhere.** The body's position after t steps is the sum of the
# first t rewards. Write `steps_to(rewards, distance)`: the number of steps after which the body
# first reaches `distance`, or `None` if it never does. (Act 11 uses this to compare the optimal
# gait with the learners.)

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def steps_to(rewards, distance):
    """Steps (counting from 1) until the running sum of ``rewards`` first reaches ``distance``, or None."""
    # BEGIN SOLUTION
    reached = np.flatnonzero(np.cumsum(rewards) >= distance)
    return int(reached[0]) + 1 if reached.size else None
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("1.1", steps_to)
# exercises.hint("1.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("1.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=1, title="Cold open")
# about one seed in five stalls near 8 % of v* (act 10), so ten seeds can hold three or four: the claims read the
# medians of 40, this page's 10 and 30 more the build trains with the same recipe (evidence "eps_greedy_more_seeds")
more = evidence.load("eps_greedy_more_seeds")
pct = {name: np.concatenate([mine, metrics.percent_of_optimum(np.array(more[f"max_v_{name}"]), v_star)])
       for name, mine in (("100k", pct_100k), ("1m_fixed", pct_1m_fixed), ("1m_scaled", pct_1m))}
n_claim = len(pct["100k"])
SETUP = ("tabular Q-learning, α = 0.5, γ = 0.99, ε 1 → 0.05 over 60 % of the budget (the recipe of act 9; the "
         f"study names no budget for this headline, so 100k steps is the course's choice), {n_claim} seeds ({len(SEEDS)} on "
         "this page, the rest from the build), median with a 90 % bootstrap interval")
QUOTE_C11 = ("every single one of the increasingly clever model-free RL techniques we throw at it — Q-learning, schedule "
             "annealing, Bayesian optimization, population-based training, deep Q-networks, reward shaping — converges to "
             "a policy that is about 42 % as good as the policy we can compute exactly")
check.add("C1.1", "every model-free method plateaus at ≈42 % of DP", "≈42 %",
          [claims.near("% of v* at 100k", pct["100k"], 42, tol=5),
           claims.at_most("gain from 10× the budget (1M, the same ε decay: the study's setup)", pct["1m_fixed"] - pct["100k"],
                          10, "≤ 10 points, for a plateau")],
          setup=SETUP + "; 1M steps with ε decaying over the same 60k steps (the study's 1M run, its 0.418: act 12)",
          measured=f"Q-learning: {np.median(pct['100k']):.0f} % at 100k steps, {np.median(pct['1m_fixed']):.0f} % at 1M with "
                   f"the same decay (medians of {n_claim})",
          quote=QUOTE_C11,
          note="Q-learning alone is measured here (this act has no other learner); schedule annealing, BO, PBT, the DQN "
               "and exploration bonuses are checked in acts 4 to 12")
check.add("C1.1c", "10× the budget with the ε decay scaled to it still plateaus", "—",
          claims.at_most("gain from 10× the budget (1M, ε decaying over 600k)", pct["1m_scaled"] - pct["100k"], 10,
                         "≤ 10 points, for a plateau"),
          setup=SETUP + "; 1M steps with ε decaying over 600k (the course's reading: a plateau that more steps cannot lift, "
                        "whatever the schedule)",
          measured=f"{np.median(pct['100k']):.0f} % at 100k, {np.median(pct['1m_scaled']):.0f} % at 1M with the decay scaled "
                   f"(medians of {n_claim})",
          course_reading=True)
check.settled("C1.2", "R-MAX reaches 100 % in fewer steps than Q-learning needs to start moving", "R-MAX < Q-learning's start", 14,
              measured=f"Q-learning first reaches 10 % of v* after {int(np.median(moving)):,} steps (median)",
              quote="close the gap to 100 % in fewer environment steps than vanilla Q-learning needed to start moving")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C1.1": HOLDS, "C1.1c": FAILS, "C1.2": settled_in(14)})  # the plateau holds at the study's setup
assert abs(v_star - 0.8935) < 5e-4 and len(cycle) == 16
assert 40 < np.median(pct_100k) < 50                  # the study's plateau, at its budget
assert np.median(pct_1m_fixed) - np.median(pct_100k) < 10  # ... which 10× the steps, spent greedily, do not lift
assert np.median(pct_1m) > 90                         # ... but is not a wall for tabular Q-learning
assert 10_000 < np.median(moving) < 40_000
assert x > 0                                          # the button demo ends ahead of where it started

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Try it
#
# Drive the crawler yourself: call `mdp.step(state, action)` with actions 0 to 3 and keep a running
# sum of the rewards. Can you find a gait that beats 0.5 units per step? (The *be the crawler* widget
# in act 2 does this with buttons.)
