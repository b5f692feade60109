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

from crawlerlib import CrawlerMDP, claims, drawing, exercises, physics, planning, plotting
from crawlerlib.claims import BY_CONSTRUCTION, FAILS, ClaimCheck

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
# exactly that change. The specification's four cases (tip in the air, coming down, on the ground,
# lifting off) are written out in `crawlerlib.physics.displacement`.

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
       ylabel="arm bucket i  (θ from −π/6 to π/6)", title=f"{mdp.n_arm} × {mdp.n_hand} = {mdp.n_states:,} states, s = i·{mdp.n_hand} + j")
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
# ## 3. Where is the reward?
#
# From each state, what is the best Δx a single move can earn? The map below answers it for all
# 1,872 states. The white path is the optimal gait that act 11 computes exactly.

# %% slideshow={"slide_type": "subslide"}
best_step = mdp.R.max(axis=1)
theta, phi = mdp.angles(np.arange(mdp.n_states))
tip_x, tip_y = physics.tip_position(theta, phi)
on_ground = tip_y < 0
vi = planning.value_iteration(mdp, gamma=0.99)
cycle = planning.limit_cycle(mdp, vi.policy)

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
big_share = np.mean(best_step > 1.0)
ground_share = np.mean(on_ground)
centre = np.array([np.mean(mdp.decode(cycle.states)[0]) / (mdp.n_arm - 1), np.mean(mdp.decode(cycle.states)[1]) / (mdp.n_hand - 1)])
corner_distance = min(np.hypot(*(centre - c)) for c in [(0, 0), (0, 1), (1, 0), (1, 1)])
display(Markdown(
    f"* From **{zero_share:.0%}** of the states no single move earns anything: the tip is in the air, "
    f"and a move at best lowers it. Of the {np.sum(~on_ground):,} states with the tip in the air, only "
    f"{np.sum(best_step[~on_ground] > 0)} have a paying move: a touchdown.\n"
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

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises
#
# **Exercise 2.1: the displacement, from its four cases.** The reward of a move is how far the body
# slides forward. With the tip of the hand at (x0, y0) before and (x1, y1) after, and d = √(x² + y²)
# its distance from the body's ground corner:
#
# | tip | condition | Δ |
# | --- | --- | --- |
# | on the ground throughout | y1 < 0 and y0 ≤ 0 | d0 − d1 |
# | comes down | y1 < 0 and y0 > 0 | x_c − d1, with x_c = x0 − y0 (x1 − x0)/(y1 − y0) |
# | in the air throughout | y1 ≥ 0 and y0 ≥ 0 | 0 |
# | lifts off | y1 ≥ 0 and y0 < 0 | d0 − x_c, with x_c = x1 − y1 (x0 − x1)/(y0 − y1) |
#
# Write `my_displacement` for one move (use `physics.tip_position` for the tips). The check tries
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
                      holds=(mdp.n_states, mdp.n_actions) == (1872, 4), setup="CrawlerMDP() (36 × 52 buckets)")
check.add("C2.2", "reward ≈0 almost everywhere, a thin high-reward path in one corner", "≈0 almost everywhere; thin path, one corner",
          [claims.at_least("share of states where no move pays", zero_share, 0.9, "≥ 90 % (almost everywhere)"),
           claims.at_most("share of states that can earn > 1", big_share, 0.05, "≤ 5 % (a thin path)"),
           claims.at_most("optimal gait's distance from the nearest corner", corner_distance, 0.25,
                          "≤ 0.25 of the grid (in a corner)")],
          setup="every state of CrawlerMDP(), exact; the thresholds for 'almost everywhere', 'thin' and 'corner' are the course's",
          note="mostly flat, yes (two thirds of the states); but the reward fills a broad band and the optimal gait "
               "sits mid-grid near the start")
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C2.1": BY_CONSTRUCTION, "C2.2": FAILS})
assert mdp.n_states == 1872 and mdp.n_actions == 4 and mdp.n_states * mdp.n_actions == 7488
assert CrawlerMDP(9, 13).n_states == 117
assert abs(total - info["x"]) < 1e-12
assert 0.6 < zero_share < 0.7 and 0.25 < big_share < 0.35          # flat for two thirds, a broad band elsewhere
assert np.mean(best_step[~on_ground] > 0) < 0.05                  # tip in the air: almost never a paying move
assert corner_distance > 0.4                                       # the optimal gait is not in a corner

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Draw the same map for `CrawlerMDP(9, 13)`. Is the shape of the reward the same at CS188's resolution?
# How many states does its optimal cycle use?
