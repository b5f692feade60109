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
# # Act 2 · The setup
#
# Before any learning, we look closely at the problem: the robot's geometry, how its joint
# angles become a finite set of states, and where in that state space reward can be earned at all.
#
# > **New words in this act:**
# > * **MDP**: states, actions, a transition rule and a reward: the crawler's world as a table;
# > * **(state, action) pair**: one entry of that table: 1,872 states × 4 actions;
# > * **γ (discount)**: how much a reward one step later is worth, here 0.95 or 0.99;
# > * **V and Q**: the value of a state, and of an action in a state, under a policy;
# > * **Bellman equation**: Q(s, a) = r + γ max Q(s′, ·): the consistency the optimal values satisfy;
# > * **max_v, mean_v, t85, greedy_v**: the course's scores of a run (the glossary at the end defines each).
#
# **You will learn**
#
# * how a continuous robot becomes a finite MDP (buckets, states, actions, a transition table);
# * the physics that turns a joint move into forward motion, the reward;
# * how reward is spread over the state space, and why that shape makes exploration hard or easy.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, drawing, metrics, physics, planning, plotting, seeds, stats
from crawlerlib.course import claims, exercises, recap
from crawlerlib.course.claims import BY_CONSTRUCTION, FAILS, PARTLY, ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The robot
#
# A rectangular body (80 wide, 40 high) carries a two-joint arm on its front top corner: an *arm*
# of length 60 at angle θ ∈ [−π/6, π/6], and a *hand* of length 40 at angle φ ∈ [−5π/6, 0].
# With the body's rear ground corner as origin, the tip of the hand is at
#
# $$x = 60\cos\theta + 40\cos\varphi + 80, \qquad y = 60\sin\theta + 40\sin\varphi + 40 .$$
#
# When $y < 0$ the tip is pressed into the ground. It then acts as a pivot: moving the joints
# changes the tip's distance $d = \sqrt{x^2 + y^2}$ from the body's corner, and the body slides by
# exactly that change. With the tip at (x0, y0) before a move and (x1, y1) after it, the body's
# displacement Δ (the reward) has four cases:
#
# | tip | condition | Δ |
# | --- | --- | --- |
# | on the ground throughout | y1 < 0 and y0 ≤ 0 | d0 − d1 |
# | comes down | y1 < 0 and y0 > 0 | x_c − d1, with x_c = x0 − y0 (x1 − x0)/(y1 − y0) |
# | in the air throughout | y1 ≥ 0 and y0 ≥ 0 | 0 |
# | lifts off | y1 ≥ 0 and y0 < 0 | d0 − x_c, with x_c = x1 − y1 (x0 − x1)/(y0 − y1) |
#
# x_c is where the straight segment between the two tips crosses the ground line, written from the
# end that is in the air. Exercise 2.1 asks you to write the table for one move, and checks it against
# the library's version.

# %% slideshow={"slide_type": "subslide"}
def labelled_robot(ax, state):
    theta, phi = mdp.angles(state)
    p = drawing.robot_points(theta, phi)
    drawing.draw_crawler(ax, mdp, state, view=(-30, 230, -40, 140))
    sx, sy = p["shoulder"]
    ex, ey = p["elbow"]
    tx, ty = p["tip"]
    ax.annotate("body  80 × 40", (40, 20), ha="center", color="white", fontweight="bold")
    ax.annotate("arm, 60\nangle θ", ((sx + ex) / 2, (sy + ey) / 2 + 8), ha="center", color=drawing.ARM_COLOR)
    ax.annotate("hand, 40\nangle φ", ((ex + tx) / 2 + 12, (ey + ty) / 2 + 12), ha="left", color=drawing.HAND_COLOR)
    ax.plot([sx, sx + 40], [sy, sy], color="gray", ls=":")
    ax.annotate("shoulder (80, 40)", (sx, sy), (sx - 70, sy + 45), arrowprops=dict(arrowstyle="->"))
    ax.annotate(f"tip ({tx:.0f}, {ty:.0f})", (tx, ty), (tx + 12, ty - 28), arrowprops=dict(arrowstyle="->"))
    ax.annotate("rear ground corner = origin", (0, 0), (-25, -30), arrowprops=dict(arrowstyle="->"))
    ax.set(xlabel="x (distance units)", ylabel="y", title=f"The crawler in state {state} = bucket {mdp.decode(state)}")


fig, axes = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw=dict(width_ratios=[1.3, 1]))
labelled_robot(axes[0], mdp.start)
ax = axes[1]
ax.set(xlim=(-1, mdp.n_hand), ylim=(-1, mdp.n_arm), xlabel="hand bucket j  (φ from −5π/6 to 0)",
       ylabel="arm bucket i  (θ from −π/6 to π/6)", title=f"{mdp.n_arm} × {mdp.n_hand} = {mdp.n_states:,} states, numbered row by row")
i0, j0 = mdp.decode(mdp.start)
ax.plot(j0, i0, "r*", ms=16, label=f"start ({i0}, {j0})")
for a, (dj, di) in enumerate(plotting.ACTION_ARROWS):
    ax.annotate("", (j0 + 6 * dj, i0 + 6 * di), (j0, i0), arrowprops=dict(arrowstyle="-|>", color=plotting.ACTION_COLORS[a], lw=2))
    ha = {1: "left", -1: "right"}.get(int(dj), "center")
    ax.annotate(f"{a}: {physics.ACTION_NAMES[a]}", (j0 + 7 * dj, i0 + 7.5 * di), ha=ha, va="center")
ax.add_patch(plt.Rectangle((-0.5, -0.5), mdp.n_hand, mdp.n_arm, fill=False, lw=2))
ax.legend(loc="lower left")
fig.tight_layout()
plotting.save(fig, "env_diagram.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. States, actions, and the table
#
# Each joint range is cut into evenly spaced buckets, both ends included: 36 for the arm and 52 for
# the hand. A state is a pair of buckets; there are four actions (move one joint one bucket up
# or down), and a move past the end of a range leaves the state unchanged with reward 0.
# `CrawlerMDP` compiles all of this into two arrays, `T[s, a]` (next state) and `R[s, a]` (Δx).

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"`CrawlerMDP()` has **{mdp.n_states:,} states** and **{mdp.n_actions} actions**, so "
    f"**{mdp.n_states * mdp.n_actions:,} (state, action) pairs**; `T` and `R` have shape {mdp.T.shape}. "
    f"CS188's own default, `CrawlerMDP(9, 13)`, has {CrawlerMDP(9, 13).n_states} states."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The ideas every act uses
#
# The crawler is a **Markov decision process** (MDP), the object all of reinforcement learning is about:
#
# * a set of **states** S (here 1,872 joint-bucket pairs) and of **actions** A (the four buttons);
# * **transitions**: taking action a in state s leads to a next state s′; here it is one state,
#   `T[s, a]` (the crawler is *deterministic*), in general a probability distribution P(s′ | s, a);
# * a **reward** r = R(s, a) for the step, here the body's displacement Δx.
#
# The **Markov property** is what makes this a good model: what happens next depends only on the
# current state and action, not on how the robot got there. (Act 11 checks it on 500,000 random steps.)
#
# A **policy** π says what to do in each state: a fixed action π(s), or a probability for each action.
# Following it from time t collects rewards r_{t+1}, r_{t+2}, … and the agent scores them with the
# **return**
#
# $$G_t = r_{t+1} + \gamma\, r_{t+2} + \gamma^2 r_{t+3} + \dots = \sum_{k \ge 0} \gamma^k\, r_{t+k+1}, \qquad 0 \le \gamma < 1 .$$
#
# The **discount** γ makes a reward k steps away worth γ^k of one now. Its **effective horizon**
# 1/(1 − γ) is roughly how far ahead the agent looks: after that many steps a reward's weight has
# fallen to about e⁻¹ ≈ 0.37.
#
# The **value** of a state under π is the expected return from it, V^π(s); the value of an action,
# Q^π(s, a), is the expected return of taking a in s and following π after. The best values any
# policy can reach, V\* and Q\*, satisfy the **Bellman optimality equation**
#
# $$Q^*(s, a) = R(s, a) + \gamma \max_{a'} Q^*(T[s, a], a') ,$$
#
# "an action is worth its reward now plus the best you can do from where it leads". Every learner in
# this course estimates Q\* from experience (Q-learning, act 3); every planner solves this equation
# from the tables (value iteration, act 11).
#
# **Why velocity is a different objective.** What we want from the crawler is speed: the long-run
# **average reward** per step, lim (1/n) Σ r_t, not a discounted sum. On a deterministic MDP a fixed
# policy ends in a cycle of states, and its velocity is that cycle's mean reward; the best velocity any
# policy can sustain is the **maximum mean cycle** of the transition graph, which Karp's algorithm
# computes exactly: the course's **v\***. A discounted learner is only a proxy for it: with γ close to 1
# its optimal policy is also the fastest, with a small γ it need not be (act 9 measures where).

# %% slideshow={"slide_type": "subslide"}
v_star = planning.max_mean_cycle(mdp)
vi = planning.value_iteration(mdp, gamma=0.99)
cycle = planning.limit_cycle(mdp, vi.policy)
bellman_residual = np.abs(vi.Q - (mdp.R + 0.99 * vi.Q[mdp.T].max(axis=2))).max()
horizons = {g: 1 / (1 - g) for g in (0.9, 0.95, 0.99)}
display(Markdown(
    "Effective horizons: " + ", ".join(f"γ = {g}: **{h:.0f} steps**" for g, h in horizons.items())
    + f" (the optimal gait's cycle is {len(cycle)} steps long). Value iteration's Q\\* (γ = 0.99) satisfies the Bellman "
    f"equation to within **{bellman_residual:.1e}** on all {mdp.n_states * mdp.n_actions:,} pairs. From the start state "
    f"V\\*(start) = {vi.V[mdp.start]:.1f}, close to v\\*/(1 − γ) = {v_star / (1 - 0.99):.1f}: with γ = 0.99 the discounted "
    f"value of the best policy is, to first order, its velocity v\\* = {v_star:.4f} times the horizon."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Glossary: the numbers every act reports
#
# A training run produces one reward per step, r_1 … r_B (B is the **budget**). From that trace:
#
# | metric | definition | what it tells |
# | --- | --- | --- |
# | **v\*** | Karp's maximum mean cycle of the MDP, exact | the best velocity any policy can sustain |
# | **max_v** | the largest trailing 1,000-step mean reward, over t ≥ 1,000 | the best stretch the agent ever crawled (the study's "peak") |
# | **mean_v** | the mean of the whole trace | distance covered per step, exploring included |
# | **% of v\*** | max_v / v\* × 100 | how close the best stretch came to optimal |
# | **t85** | the first step whose trailing 1,000-step mean reaches 0.85 · v\* ("never" if none) | how much experience "nearly optimal" took |
# | **greedy_v** | the exact long-run velocity from the start of the final greedy policy, ties broken at random as the agents do | what the agent *learned*, exploration switched off |
#
# A learning result is never one run: every act trains several **seeds** (independent runs) and
# reports the **median** with its spread, the interquartile range (**IQR**, the middle half of the
# seeds) or a **bootstrap interval** (resample the seeds with replacement, recompute, and take the
# middle 90 % of the recomputed values). Here they are for one population: tabular Q-learning
# (act 3) with γ = 0.99, 100,000 steps, 10 seeds.

# %% slideshow={"slide_type": "subslide"}
example = agents.q_learning(mdp, budget=100_000, seeds=seeds(10), alpha=0.5, gamma=0.99)
example_max_v = metrics.max_velocity(example.rewards)
example_t85 = metrics.steps_to_fraction(example.rewards, v_star)
example_greedy = metrics.greedy_velocity(mdp, example.Q)
spread = metrics.summarize(example_max_v)
rows = ["| metric | median over 10 seeds | spread |", "| --- | ---: | --- |",
        f"| max_v | {spread.median:.3f} | IQR {spread.q25:.3f}–{spread.q75:.3f}; {stats.CONFIDENCE * 100:g} % bootstrap {spread.ci_low:.3f}–{spread.ci_high:.3f} |",
        f"| mean_v | {np.median(metrics.mean_velocity(example.rewards)):.3f} | |",
        f"| % of v\\* | {np.median(metrics.percent_of_optimum(example_max_v, v_star)):.0f} % | |",
        f"| t85 | {'never' if sum(t is not None for t in example_t85) <= 5 else f'{int(np.median([t for t in example_t85 if t])):,}'} "
        f"| reached on {sum(t is not None for t in example_t85)} of 10 seeds |",
        f"| greedy_v | {np.median(example_greedy):.3f} | {example_greedy.min():.3f}–{example_greedy.max():.3f} |"]
display(Markdown("\n".join(rows) + f"\n\nv\\* = {v_star:.4f}. These names are used unexplained in every later act."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Where is the reward?
#
# From each state, what is the best Δx a single move can earn? The map below answers it for all
# 1,872 states. The white path is the optimal gait that act 11 computes exactly.
#
# **Exercise 2.3: predict, then look.** The study says "most actions, from most states, do nothing
# useful". Before you see the map: of all 7,488 (state, action) pairs, what share earn nothing or slide
# the body back (Δx ≤ 0)? Think about what each move does with the tip in the air and on the ground, and
# return your estimate, a share between 0 and 1, from `predicted_share()`. The check compares it with the
# exact share and says why yours differs.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_share():
    """Your estimate of the share of (state, action) pairs with Δx ≤ 0."""
    # BEGIN SOLUTION
    return 0.85  # tip in the air (most states): nothing pays; on the ground, at most one or two of four moves drag forward
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("2.3", predicted_share)
# exercises.hint("2.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("2.3").passed  # the instructor edition's estimate is within the check's tolerance

# %% slideshow={"slide_type": "subslide"}
best_step = mdp.R.max(axis=1)
theta, phi = mdp.angles(np.arange(mdp.n_states))
tip_x, tip_y = physics.tip_position(theta, phi)
on_ground = tip_y < 0

fig, axes = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw=dict(width_ratios=[1.4, 1]))
ax = axes[0]
plotting.state_heatmap(ax, mdp, best_step, cmap="magma", label="best one-step Δx from the state")
ax.contour(plotting.state_grid(mdp, on_ground), levels=[0.5], colors="cyan", linewidths=1.5)
plotting.path_on_grid(ax, mdp, cycle.states, label="optimal gait (act 11)")
ax.plot(j0, i0, "c*", ms=14, label="start state")
ax.plot([], [], color="cyan", label="edge of 'tip on the ground'")
ax.legend(loc="upper right", fontsize=8, frameon=True, facecolor="white")
ax.set_title("The best single move from every state")
ax = axes[1]
ax.hist(best_step, bins=60, color="#555")
ax.set(xlabel="best one-step Δx", ylabel="number of states", title="Most states cannot move the body at all")
fig.tight_layout()
plotting.save(fig, "state_reward_map.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
zero_share = np.mean(best_step <= 1e-12)
pair_share = np.mean(mdp.R <= 1e-12)  # (state, action) pairs whose move earns nothing or slides the body back
big_share = np.mean(best_step > 1.0)
ground_share = np.mean(on_ground)
centre = np.array([np.mean(mdp.decode(cycle.states)[0]) / (mdp.n_arm - 1), np.mean(mdp.decode(cycle.states)[1]) / (mdp.n_hand - 1)])
corner_distance = min(np.hypot(*(centre - c)) for c in [(0, 0), (0, 1), (1, 0), (1, 1)])
display(Markdown(
    f"* From **{zero_share:.0%}** of the states no single move earns anything: the tip is in the air, "
    f"and a move at best lowers it. Of the {np.sum(~on_ground):,} states with the tip in the air, only "
    f"{np.sum(best_step[~on_ground] > 0)} have a paying move: a touchdown. Counted by (state, action) pair, "
    f"**{pair_share:.0%}** of the {mdp.n_states * mdp.n_actions:,} moves earn nothing or slide the body back.\n"
    f"* The tip is on the ground in **{ground_share:.0%}** of the states, and that region is where reward lives: "
    f"**{big_share:.0%}** of all states have a move worth more than 1 unit. It is a broad dome over the lower "
    f"half of the grid (arm lowered, hand pointing down), not a thin path.\n"
    f"* The optimal gait's centre sits at {centre[0]:.2f} of the arm range and {centre[1]:.2f} of the hand range, "
    f"{corner_distance:.2f} (in units of the grid's side) from the nearest corner, and only "
    f"{abs(j0 - np.mean(mdp.decode(cycle.states)[1])):.0f} hand buckets from the start state. "
    f"It rides along the *top edge* of the dome, planting the hand just where the tip touches down."
))

# %% slideshow={"slide_type": "subslide"}
paying = int(np.sum(cycle.rewards > 1e-9))
display(Markdown(
    f"So where does the difficulty come from, if the good gait is near the start? A random walk finds reward easily. "
    f"The hard part is finding *the particular {len(cycle)}-step rhythm*: {len(cycle) - paying} moves that earn nothing "
    f"(lifting the hand through the air) and {paying} that pay. A learner with γ < 1 has to value those unpaid moves "
    f"for the sake of what follows, and the many locally good strokes inside the dome compete with the best one, at its edge. "
    f"Acts 3 to 12 show how hard that is for model-free learners."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Be the crawler
#
# Before any algorithm, try it yourself. The four buttons move the joints; the readout shows the
# last step's Δx, the position and the average velocity. Can you find a gait that beats 0.5 per
# step? "Play optimal" runs one cycle of the optimal policy from wherever you are.

# %% slideshow={"slide_type": "subslide"}
from crawlerlib import widgets

crawler = widgets.BeTheCrawler(mdp)
crawler.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 5. The crawler in other libraries
#
# `crawlerlib` registers the crawler with Gymnasium, the standard interface of RL libraries, as
# `crawlerlib/Crawler-v0` (36 × 52) and `crawlerlib/CrawlerCS188-v0` (9 × 13): observations are state
# indices, the angles are in `info`, the reward is Δx, and episodes are cut at 1,000 steps. It steps the
# same tables as `CrawlerMDP`, so anything trained with another library is measured on the same problem.
# `import crawlerlib` registers them; `gymnasium.register_envs(crawlerlib)` says so to the reader (and
# to linters), the Gymnasium 1.x idiom for environment packages.

# %% slideshow={"slide_type": "subslide"}
import gymnasium

import crawlerlib

gymnasium.register_envs(crawlerlib)
env = gymnasium.make("crawlerlib/Crawler-v0")
observation, info = env.reset(seed=0)
total = 0.0
for action in [3, 3, 3, 3, 3, 3, 1, 3, 3, 3]:
    observation, reward, terminated, truncated, info = env.step(action)
    total += reward
display(Markdown(f"Ten steps through Gymnasium: state {observation}, joint angles θ = {info['theta']:.3f}, "
                 f"φ = {info['phi']:.3f}, body at x = {info['x']:.3f} (the sum of the rewards, {total:.3f})."))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The crawler is a deterministic MDP of **{mdp.n_states:,} states** and {mdp.n_actions} actions; its reward, Δx, "
    "follows the four cases of the tip's geometry.",
    f"From {zero_share:.0%} of the states no move pays anything; reward lives where the tip touches the ground, and "
    f"the optimal gait sits {corner_distance:.2f} of the grid from the nearest corner, near the start.",
    f"Value iteration's Q* satisfies the Bellman equation to {bellman_residual:.0e}; with γ = 0.99 the agent looks about "
    f"{1 / (1 - 0.99):.0f} steps ahead, and the goal, velocity, is an average reward (v* = {v_star:.4f}).",
    f"The glossary's metrics on one population: max_v {spread.median:.3f} (IQR {spread.q25:.3f}–{spread.q75:.3f}), "
    f"greedy_v {np.median(example_greedy):.3f}. Acts 3 to 15 use these words without explaining them again.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises
#
# **Exercise 2.1: the displacement, from its four cases.** The reward of a move is how far the body
# slides forward, by the table of section 1. Write `my_displacement` for one move (use `physics.tip_position` for the tips). The check tries
# 400 random moves and names the case you got wrong.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def my_displacement(theta0, phi0, theta1, phi1):
    """Δx of the body for one joint move from (θ0, φ0) to (θ1, φ1)."""
    # BEGIN SOLUTION
    x0, y0 = physics.tip_position(theta0, phi0)
    x1, y1 = physics.tip_position(theta1, phi1)
    d0, d1 = float(np.hypot(x0, y0)), float(np.hypot(x1, y1))
    if y1 < 0 and y0 <= 0:  # pushing along the ground
        return d0 - d1
    if y1 < 0:  # the tip comes down: it lands where the segment crosses y = 0
        return float(x0 - y0 * (x1 - x0) / (y1 - y0)) - d1
    if y0 >= 0:  # in the air: nothing moves the body
        return 0.0
    return d0 - float(x1 - y1 * (x0 - x1) / (y0 - y1))  # the tip lifts off
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("2.1", my_displacement)
# exercises.hint("2.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("2.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 2.2: from buckets to a state.** The course numbers the state of arm bucket i and hand
# bucket j as one integer, the row of the tables `T` and `R`. Write `encode(i, j, n_arm, n_hand)` as the
# specification does (section 2 above): the hand bucket runs fastest.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def encode(i, j, n_arm, n_hand):
    """The state index of arm bucket i and hand bucket j."""
    # BEGIN SOLUTION
    return i * n_hand + j
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("2.2", encode)
# exercises.hint("2.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("2.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=2, title="The setup")
check.by_construction("C2.1", "1,872 states, 4 actions, 7,488 pairs", "1,872 / 4 / 7,488",
                      f"{mdp.n_states:,} / {mdp.n_actions} / {mdp.n_states * mdp.n_actions:,}",
                      holds=(mdp.n_states, mdp.n_actions) == (1872, 4), setup="CrawlerMDP() (36 × 52 buckets)",
                      quote="the elbow can be in one of 36 discrete positions, the wrist in one of 52. That's 1,872 "
                            "distinct states. Four actions each. So the agent is choosing among 7,488 (state, action) pairs.")
check.add("C2.2", "most actions do nothing useful; mostly flat, with a thin high-reward path", "most; mostly flat; thin path",
          [claims.at_least("share of (state, action) pairs that earn ≤ 0", pair_share, 0.5, "≥ 50 % (most actions)"),
           claims.at_least("share of states where no move pays", zero_share, 0.5, "≥ 50 % (mostly flat)"),
           claims.at_most("share of states that can earn > 1", big_share, 0.05, "≤ 5 % (a thin path)")],
          setup="every state and action of CrawlerMDP(), exact; 'most' read as a majority; the threshold for 'thin' is "
                "the course's",
          quote="Most actions, from most states, do nothing useful. The space is mostly flat — full of states where reward "
                "is essentially zero — with a thin path through it where reward is large.",
          note=f"{pair_share:.0%} of the moves pay nothing and {zero_share:.0%} of the states are flat, as the study says; "
               f"but {big_share:.0%} of the states can earn more than 1: a broad band over the lower half of the grid, not a thin path")
check.add("C2.3", "the optimal gait: about sixteen actions, in a corner of the state space", "≈16 actions, a corner",
          [claims.near("length of the optimal cycle", len(cycle), 16, tol=2),
           claims.at_most("optimal gait's distance from the nearest corner", corner_distance, 0.25,
                          "≤ 0.25 of the grid (in a corner; the threshold is the course's)")],
          setup="the exact optimal policy's limit cycle (act 11) on CrawlerMDP(); distance from the gait's centre to the "
                "nearest corner, in units of the grid's side",
          quote="the optimal locomotion gait is a specific repeating pattern of about sixteen actions in a particular "
                "corner of state space",
          note=f"a {len(cycle)}-step cycle, as the study says; but it sits {corner_distance:.2f} of the grid from the nearest "
               "corner, near the start, not in a corner")
check.add("C2.2c", "reward ≈ 0 almost everywhere: ≥ 90 % of states with no paying move", "—",
          claims.at_least("share of states where no move pays", zero_share, 0.9, "≥ 90 % (almost everywhere)"),
          setup="every state of CrawlerMDP(), exact (the course's earlier, stronger reading of 'mostly flat')",
          course_reading=True)
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C2.1": BY_CONSTRUCTION, "C2.2": PARTLY, "C2.3": PARTLY, "C2.2c": FAILS})
assert mdp.n_states == 1872 and mdp.n_actions == 4 and mdp.n_states * mdp.n_actions == 7488
assert CrawlerMDP(9, 13).n_states == 117
assert abs(total - info["x"]) < 1e-12
assert 0.6 < zero_share < 0.7 and 0.25 < big_share < 0.35          # flat for two thirds, a broad band elsewhere
assert 0.8 < pair_share < 0.9                                      # most moves pay nothing
assert np.mean(best_step[~on_ground] > 0) < 0.05                  # tip in the air: almost never a paying move
assert corner_distance > 0.4                                       # the optimal gait is not in a corner

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Draw the same map for `CrawlerMDP(9, 13)`. Is the shape of the reward the same at CS188's resolution?
# How many states does its optimal cycle use?
