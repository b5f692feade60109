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
# # Act 11 · The reckoning
#
# The study's ten acts of model-free learning left the crawler, at the budgets it used, far below
# what it could do; acts 9 and 10 of this course found where part of that gap comes from, and act 12
# will measure the rest. In this act we stop
# learning and **compute**. The crawler is a finite, deterministic MDP:
# 1,872 states, four actions, and every (state, action) pair leads to one next state with one
# reward. A problem like that is solved exactly by dynamic programming, and its best possible
# speed is given by a graph algorithm from 1978.
#
# **New words in this act.**
# * *Bellman residual*: the largest change of V in one sweep of value iteration; it stops when this is small.
# * *limit cycle*: the loop of states a fixed policy of a deterministic MDP ends in, and repeats forever.
# * *maximum mean cycle*: the cycle of the transition graph with the best average reward per step, v\*.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * how to check empirically that an environment is deterministic, and rebuild its tables from a
#   random walk;
# * value iteration, and why its iteration count says more about the stopping rule than about the problem;
# * Karp's maximum-mean-cycle algorithm: the exact ceiling v* on long-run velocity, with no discount factor;
# * why, in a deterministic MDP, every fixed policy ends in a cycle, and what the optimal one looks like;
# * what "101 % of optimal" really measures.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import math
import time

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, elementary, metrics, planning, plotting, seeds
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import BY_CONSTRUCTION, ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()  # the study's resolution: 36 arm buckets × 52 hand buckets

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Is the crawler really deterministic?
#
# The study walked at random for 500,000 steps and checked that every (s, a) it saw twice led to
# the same (s′, r). We do the same, with one precaution: our walk **does not read the MDP's
# tables**. It moves the joints by bucket arithmetic and recomputes every reward from the
# continuous physics, so it is an independent witness of what the tables should contain.

# %% slideshow={"slide_type": "subslide"}
probe = planning.determinism_probe(mdp, steps=500_000, seed=11)
display(Markdown(
    f"The walk tried **{probe.pairs_seen:,} of {probe.pairs_total:,}** (state, action) pairs; "
    f"{probe.pairs_repeated:,} of them more than once. Among those, the fraction that always gave "
    f"the same (s′, r) is **{probe.deterministic_fraction:.3f}**, and the rebuilt tables differ from "
    f"`CrawlerMDP`'s on **{probe.table_mismatches}** pairs."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# A fraction of 1.000 is what a pure function of (θ, φ) must give, so the honest reading of
# this check is narrower than "the world is deterministic". It says that the displacement depends only
# on the joint buckets, not on the body's position or on history, and that the compiled tables
# are exactly what the physics says. That is all dynamic programming needs.
#
# ## 2. Value iteration
#
# Value iteration repeats the Bellman optimality backup
# $V(s) \leftarrow \max_a \big[R(s,a) + \gamma\, V(T(s,a))\big]$ until the largest change in a
# sweep (the *Bellman residual*) falls below a tolerance. We run it on the model rebuilt from the
# walk, as the study did, and on the true tables.

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Why it works.** After k sweeps from V = 0, V(s) is the best discounted reward that k steps from s can
# collect: each sweep looks one step further ahead. Steps beyond k are worth at most γ^k of the rest, so
# the values settle, and the residual shrinks by a factor γ per sweep. Nothing here needs samples: the
# tables say where every action leads.
#
# **Value iteration, on the page.** The whole algorithm is a few lines of NumPy: `R + γ V[T]` backs
# up every (state, action) pair at once, and the maximum over actions is the new V. You write it
# (exercise 11.1); it is then run on CS188's `CrawlerMDP(9, 13)` and compared with the library.

# %% [markdown] slideshow={"slide_type": "fragment"}
# **Exercise 11.1: value iteration, in a few lines of NumPy.** Given the tables `T` (next state) and
# `R` (reward), both (n_states, 4), start from V = 0 and repeat V ← max over a of R + γ V[T] until the
# largest change is below `tol`. Return V. The check compares it with the library on the 9 × 13
# crawler at γ = 0.9.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def my_value_iteration(T, R, gamma, tol):
    """The optimal discounted values V* of the deterministic MDP (T, R)."""
    # BEGIN SOLUTION
    V = np.zeros(T.shape[0])
    while True:
        V_new = (R + gamma * V[T]).max(axis=1)
        if np.abs(V_new - V).max() < tol:
            return V_new
        V = V_new
    # END SOLUTION

# %% slideshow={"slide_type": "-"} tags=["check"]
exercises.check("11.1", my_value_iteration)
# exercises.hint("11.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("11.1").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
GAMMA = 0.99
vi_walk = planning.value_iteration(probe.model, gamma=GAMMA, tol=1e-8)
vi = planning.value_iteration(mdp, gamma=GAMMA, tol=1e-8)
same_values = np.allclose(vi_walk.V, vi.V) and (vi_walk.policy == vi.policy).all()
display(Markdown(
    f"Value iteration with γ = {GAMMA} and tolerance 10⁻⁸: **{vi.iterations} sweeps in "
    f"{vi.seconds * 1000:.1f} ms**. The walk's model gives "
    f"{'the same values and the same policy' if same_values else 'different values'}."
))

# %% slideshow={"slide_type": "subslide"}
small = CrawlerMDP(9, 13)
vi_small = planning.value_iteration(small, gamma=GAMMA, tol=1e-8)
if exercises.ready("11.1", my_value_iteration):  # your function as it is now
    V_hand = my_value_iteration(small.T, small.R, GAMMA, 1e-8)
    policy_hand = (small.R + GAMMA * V_hand[small.T]).argmax(axis=1)
    vi_agrees = np.allclose(V_hand, vi_small.V, atol=1e-6) and (policy_hand == vi_small.policy).all()
    display(Markdown(
        f"On CS188's 117 states, your value iteration and the library's ({vi_small.iterations} sweeps) give "
        f"{'the same values and the same greedy policy' if vi_agrees else 'different answers'} (largest difference in V "
        f"{np.abs(V_hand - vi_small.V).max():.1e}). The library's version is the same backup compiled by numba, which "
        "matters when a sweep over tolerances, or act 9's thirty-five values of γ, calls it many times."
    ))
else:
    display(Markdown("*Finish exercise 11.1 above: your value iteration is then compared here with the library's.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert vi_agrees

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 11.3: predict, then observe.** You have just seen how many sweeps value iteration needs at a
# tolerance of 10⁻⁸. How many will it need at 10⁻¹⁰, a hundred times finer? Work it out from "why it
# works" above before running anything, and return the number. The check runs it.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_sweeps_1e10():
    """Your prediction: value iteration's sweeps on the crawler at γ = 0.99 and tolerance 1e-10."""
    # BEGIN SOLUTION
    return 1851 + 2 * 229  # two more factors of 10, each γ^k = 1/10: k = 229 sweeps
    # END SOLUTION

# %% slideshow={"slide_type": "-"} tags=["check"]
exercises.check("11.3", predicted_sweeps_1e10)
# exercises.hint("11.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("11.3").passed  # the instructor edition's prediction is within the check's tolerance

# %% [markdown] slideshow={"slide_type": "subslide"}
# The study reports 833 iterations. The count depends only on γ, on the size of the rewards, and
# on the tolerance. The residual shrinks by a factor γ per sweep, so each factor of 10 in the
# tolerance costs about ln 10 / −ln γ sweeps. The study did not state its tolerance, so we scan it
# and find which one gives 833.

# %% slideshow={"slide_type": "subslide"}
tolerances = elementary.geomspace(1e-1, 1e-10, 19)
sweeps = np.array([planning.value_iteration(mdp, gamma=GAMMA, tol=t).iterations for t in tolerances])
tol_833 = tolerances[np.argmin(np.abs(sweeps - 833))]
fig, ax = plt.subplots(figsize=(6, 3))
ax.semilogx(tolerances, sweeps, "o-")
ax.axhline(833, color="gray", ls=":", label="the study's 833")
ax.invert_xaxis()
ax.set(xlabel="tolerance on the Bellman residual", ylabel="sweeps to converge", title="Value iteration's work is set by the stopping rule")
ax.legend()
plt.show()
per_decade = math.log(10) / -math.log(GAMMA)
decades, counts = [-6 / 12 * k - 4 for k in range(13)], [float(n) for n in sweeps[6:]]  # log10 tol 1e-4 … 1e-10
mean_x, mean_y = sum(decades) / 13, sum(counts) / 13          # least-squares slope, by hand (no BLAS in a verdict)
measured_per_decade = -sum((x - mean_x) * (y - mean_y) for x, y in zip(decades, counts)) / sum((x - mean_x) ** 2 for x in decades)
display(Markdown(f"833 sweeps corresponds to a tolerance near **{tol_833:.0e}**; at 10⁻⁸ it is {vi.iterations}. Each factor "
                 f"of 10 in the tolerance costs ln 10 / −ln γ = **{per_decade:.0f}** sweeps by the argument above; the scan "
                 f"measures {measured_per_decade:.0f}."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The ceiling: Karp's maximum mean cycle
#
# Follow any fixed policy in a deterministic MDP and you must eventually revisit a state; from
# then on you go round the same cycle forever. So the best long-run velocity of *any* policy is the
# largest mean reward of a cycle in the transition graph (one node per state, one edge per
# action). Karp (1978) computes it exactly in O(V·E) time, with no discount factor involved.

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Karp's recurrence, on the page.** Let D_k(v) be the largest total reward of a walk of exactly k
# steps that ends in state v (D_0 = 0 everywhere). Then D_k(v) = max over edges u → v of
# D_{k−1}(u) + r(u → v), and with n states the maximum mean cycle is
#
# $$v^* = \max_v \; \min_{0 \le k < n} \frac{D_n(v) - D_k(v)}{n - k} .$$
#
# **Why it works.** A walk of n steps through n states must visit some state twice, so it is a path with
# at least one cycle in it. D_n(v) − D_k(v) is what the last n − k steps of the best n-step walk into v can
# add beyond the best k-step walk; divided by n − k it is an average reward per step. The minimum over k
# takes the least favourable split, which leaves only the part a cycle can sustain, and the maximum over v
# picks the best cycle. No discount is involved: it is the long-run velocity itself.
#
# You write it (exercise 11.2), and it is checked against the library.

# %% [markdown] slideshow={"slide_type": "fragment"}
# **Exercise 11.2: Karp's recurrence.** v\* is the best mean reward of any cycle of the transition graph.
# Karp computes D_k(v), the largest total reward of a k-step walk ending in v (D_0 = 0), then
# v\* = max over v of min over k < n of (D_n(v) − D_k(v))/(n − k). Write `karp(T, R)` for tables with n
# states; the check compares it with the library's Karp on random graphs.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def karp(T, R):
    """The maximum mean reward of a cycle of the deterministic graph (T, R)."""
    # BEGIN SOLUTION
    n = T.shape[0]
    D = np.full((n + 1, n), -np.inf)
    D[0] = 0.0
    for k in range(1, n + 1):
        for u in range(n):
            for a in range(T.shape[1]):
                D[k, T[u, a]] = max(D[k, T[u, a]], D[k - 1, u] + R[u, a])
    best = -np.inf
    for v in range(n):
        if np.isfinite(D[n, v]):
            best = max(best, min((D[n, v] - D[k, v]) / (n - k) for k in range(n) if np.isfinite(D[k, v])))
    return best
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("11.2", karp)
# exercises.hint("11.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("11.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
if exercises.ready("11.2", karp):
    karp_hand = karp(small.T, small.R)
    karp_agrees = np.isclose(karp_hand, planning.max_mean_cycle(small), atol=1e-12)
    display(Markdown(f"On 117 states: **{karp_hand:.6f}** from your recurrence, {planning.max_mean_cycle(small):.6f} "
                     f"from the library ({'equal' if karp_agrees else 'different'}). The library runs the same recurrence "
                     "compiled, on the full crawler's 1,872 states and 7,488 edges."))
else:
    display(Markdown("*Finish exercise 11.2 above: your recurrence is then compared here with the library's.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert karp_agrees

# %% slideshow={"slide_type": "subslide"}
started = time.perf_counter()
v_star = planning.max_mean_cycle(mdp)
karp_seconds = time.perf_counter() - started
cycle = planning.limit_cycle(mdp, vi.policy)
display(Markdown(
    f"**v\\* = {v_star:.4f}** distance units per step (Karp, {karp_seconds:.2f} s). The greedy policy of value "
    f"iteration enters a **{len(cycle)}-step limit cycle** after {len(cycle.transient)} steps, and that cycle's "
    f"mean reward is **{cycle.mean_reward:.4f}**: γ = {GAMMA} already yields a velocity-optimal gait."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# What does the optimal gait do? Each row below is one step of the cycle.

# %% slideshow={"slide_type": "subslide"}
ACTION_NAMES = ["arm up", "arm down", "hand up", "hand down"]
rows = ["| step | (arm, hand) bucket | action | Δx |", "| ---: | --- | --- | ---: |"]
for k, (s, a, r) in enumerate(zip(cycle.states, cycle.actions, cycle.rewards)):
    rows.append(f"| {k + 1} | {mdp.decode(s)} | {ACTION_NAMES[a]} | {r:+.3f} |")
display(Markdown("\n".join(rows)))
arm_rows = sorted({int(mdp.decode(s)[0]) for s in cycle.states})
hand_span = [int(mdp.decode(s)[1]) for s in cycle.states]
pulls = cycle.rewards[cycle.rewards >= 0.5 * cycle.rewards.max()]  # the strokes along the ground
display(Markdown(
    f"The gait uses arm buckets {arm_rows} and hand buckets {min(hand_span)}–{max(hand_span)}, out of "
    f"0–{mdp.n_arm - 1} and 0–{mdp.n_hand - 1}. It is a rowing stroke: the hand swings up through the air with "
    f"the arm raised (Δx = 0), the arm drops to plant the hand, and the hand pulls down along the ground, "
    f"each of its {len(pulls)} pulling steps paying {pulls.min():.2f}–{pulls.max():.2f} units; the other "
    f"{len(cycle) - len(pulls)} steps move the body by at most {np.abs(cycle.rewards[cycle.rewards < 0.5 * cycle.rewards.max()]).max():.0e}."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Comparing with what learning achieved
#
# The study's table compares π\*, Karp's ceiling, and the best tabular and DQN runs. We measure π\* the way every
# learning agent is measured: `max_v`, the best trailing 1000-step mean of a 2,000-step rollout.
# The tabular rows come from runs this notebook makes: the first recipe (γ = 0.95) and the recipe
# act 9 finds best (γ = 0.99), each with 10 seeds of 100,000 steps and ε decaying linearly over 60 % of the run.

# %% slideshow={"slide_type": "subslide"}
pi_star_rewards = planning.rollout(mdp, vi.policy, steps=2000)
pi_star_max_v = metrics.max_velocity(pi_star_rewards)
SEEDS = seeds(10)
tabular = {g: agents.q_learning(mdp, budget=100_000, seeds=SEEDS, alpha=0.5, gamma=g) for g in (0.95, 0.99)}
tab_max_v = {g: metrics.max_velocity(runs.rewards) for g, runs in tabular.items()}
best_tabular = max(tab_max_v[0.95].max(), tab_max_v[0.99].max())

rows = ["| approach | max_v | % of v* |", "| --- | ---: | ---: |"]
for name, value in [("π* from value iteration (simulated, 1000-step window)", pi_star_max_v),
                    ("Karp's maximum mean cycle v* (exact)", v_star),
                    ("best tabular Q-learning, γ = 0.95 (10 seeds)", tab_max_v[0.95].max()),
                    ("best tabular Q-learning, γ = 0.99 (10 seeds)", tab_max_v[0.99].max())]:
    rows.append(f"| {name} | {value:.3f} | {100 * value / v_star:.1f} % |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Why π\* scores above 100 %.** The study has π\* at 0.901 and Karp at 0.894 and calls π\* the 100 %.
# The exact velocity of π\* *is* Karp's value: its cycle mean equals v\* to machine precision. The excess comes from
# the metric. A 1000-step window does not hold a whole number of cycles, so the best
# window holds every full cycle plus a few extra of the cycle's best steps:

# %% slideshow={"slide_type": "subslide"}
full_cycles, extra = divmod(1000, len(cycle))
best_extra = np.sort(cycle.rewards)[::-1][:extra].sum()
window_bound = (full_cycles * cycle.rewards.sum() + best_extra) / 1000
display(Markdown(
    f"1000 = {full_cycles} × {len(cycle)} + {extra}: the best window holds {full_cycles} full cycles plus "
    f"{extra} more steps, worth at most the cycle's {extra} best rewards, so it averages at most ({full_cycles} × {cycle.rewards.sum():.3f} + {best_extra:.3f}) / 1000 "
    f"= **{window_bound:.4f}**; the simulated best window is **{pi_star_max_v:.4f}**. So \"101 %\" in the "
    f"study's act 14 measures the window's excess over v\\*, not an agent beating the optimum."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 5. Distance: how long to crawl 500 units?

# %% slideshow={"slide_type": "subslide"}
pi_star_steps_500 = planning.steps_to_distance(pi_star_rewards, 500)
train_steps_500 = planning.steps_to_distance(tabular[0.99].rewards, 500)
never_500 = sum(t is None for t in train_steps_500)
train_steps_500 = metrics.steps_or_never(train_steps_500, 100_000)
reached_500 = train_steps_500[train_steps_500 <= 100_000]
greedy_v_99 = metrics.greedy_velocity(mdp, tabular[0.99].Q)  # exact, with the agents' random tie rule
display(Markdown(
    f"π\\* reaches x = 500 in **{pi_star_steps_500} steps**. During training, the γ = 0.99 Q-learners first reach "
    f"x = 500 after a median of **{int(np.median(train_steps_500)):,} steps** (range {reached_500.min():,}–"
    f"{reached_500.max():,}" + (f", {never_500} seeds never within the budget" if never_500 else "") + "), "
    f"{np.median(train_steps_500) / pi_star_steps_500:.0f}× longer. Their final greedy "
    f"policies, with exploration switched off, crawl at a median long-run **{np.median(greedy_v_99):.3f}** per step "
    f"(greedy_v, exact; range {greedy_v_99.min():.3f}–{greedy_v_99.max():.3f}), so once under way they need about "
    f"{500 / np.median(greedy_v_99):,.0f} steps per 500 units, against {500 / v_star:.1f} at the pace of π\\*'s gait "
    f"(v\\*; from the start state, with the steps into the gait, π\\* takes the {pi_star_steps_500} above)."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# greedy_v follows the greedy policy with the agents' own tie rule: where several actions share the
# largest Q-value (in states the agent never tried, all four are still 0) it picks among them at
# random, so the policy is a Markov chain and greedy_v is its exact long-run velocity (act 2's
# glossary). The learners did find a gait, a slower one than π\*'s: what limits them is which
# cycle their table prefers, not a dead end.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 6. The picture: `optimal_policy.png`

# %% slideshow={"slide_type": "subslide"}
fig, axes = plt.subplots(2, 2, figsize=(13, 9))
ax = axes[0, 0]
plotting.state_heatmap(ax, mdp, vi.V, label="V*(s), γ = 0.99")
ax.set_title("Optimal state values V*")
ax = axes[0, 1]
plotting.state_heatmap(ax, mdp, mdp.R.max(axis=1), cmap="Greys", label="best one-step Δx")
plotting.policy_arrows(ax, mdp, vi.policy)
ax.set_title("Optimal action in every state (blue: arm, red: hand)")
ax = axes[1, 0]
plotting.state_heatmap(ax, mdp, vi.V, label="V*(s)")
plotting.path_on_grid(ax, mdp, cycle.states)
i0, j0 = mdp.decode(mdp.start)
ax.plot(j0, i0, "r*", ms=14, label="start state")
ax.set(title=f"The {len(cycle)}-step limit cycle of π*", xlim=(10, 30), ylim=(12, 24))
ax.legend(loc="upper left")
ax = axes[1, 1]
labels = ["π* (1000-step window)", "Karp v*", "best tabular\nγ = 0.95", "best tabular\nγ = 0.99"]
values = [pi_star_max_v, v_star, tab_max_v[0.95].max(), tab_max_v[0.99].max()]
bars = ax.bar(labels, values, color=[plotting.OPTIMUM_COLOR, plotting.OPTIMUM_COLOR, "#1f77b4", "#1f77b4"])
ax.bar_label(bars, fmt="%.3f")
plotting.optimum_line(ax, v_star)
ax.set(ylabel="velocity (distance per step)", title="Ground truth against learning", ylim=(0, 1.15))
ax.legend(loc="upper right")  # above the v* line and the bars' labels
fig.suptitle("Act 11 · The reckoning: the crawler solved exactly", fontsize=14, fontweight="bold")
fig.tight_layout()
plotting.save(fig, "optimal_policy.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The crawler is deterministic ({probe.deterministic_fraction:.3f} of repeated pairs agree), so dynamic programming "
    "on its tables is exact.",
    f"Value iteration converges in {vi.iterations} sweeps at tolerance 10⁻⁸ (833 is a tolerance near {tol_833:.0e}); "
    f"Karp's recurrence gives v* = {v_star:.4f} with no discount at all.",
    f"π* runs a {len(cycle)}-step gait and reaches x = 500 in {pi_star_steps_500} steps; tabular learners needed a median "
    f"of {int(np.median(train_steps_500)):,} steps of training to get that far.",
    f"The study's π* at 0.901 is the 1000-step window's excess over v* (bound {window_bound:.4f}), not more than optimal.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=11, title="The reckoning")
Q_DET = ("across 500,000 random steps, every (state, action) pair we observed transitioned to *exactly* the same next "
         "state every time, with identical reward. Determinism = 1.000.")
check.by_construction("C11.1", "determinism over 500k random steps", "1.000",
                      f"{probe.deterministic_fraction:.3f} ({probe.pairs_repeated:,} repeated pairs, "
                      f"{probe.table_mismatches} table mismatches)",
                      holds=probe.deterministic_fraction == 1.0 and probe.table_mismatches == 0,
                      setup="500,000 uniformly random steps from the start; the crawler's tables are deterministic",
                      quote=Q_DET)
check.add("C11.2", "value iteration: 833 iterations", "833 it.",
          claims.near("sweeps at the stated tolerance 1e-8", vi.iterations, 833, rel=0.1),
          setup=f"γ = {GAMMA}, synchronous sweeps from V = 0, stopped when the Bellman residual falls below 1e-8 (the "
                "course's tolerance; the study states none)",
          measured=f"{vi.iterations} sweeps at tol 1e-8; 833 ⇔ tol ≈ {tol_833:.0e}",
          note="the count is set by the unstated tolerance (C11.2c); the 0.87 s is the implementation's and the machine's",
          quote="Iterate to convergence. Takes 833 iterations and 0.87 seconds.")
check.add("C11.2c", "(the course's) each factor of 10 in the tolerance costs ln 10 / −ln γ sweeps", f"{per_decade:.0f} per decade",
          claims.near("sweeps per decade of tolerance (fit over 1e-4 … 1e-10)", measured_per_decade, per_decade, rel=0.1),
          setup=f"γ = {GAMMA}; value iteration at 19 tolerances from 1e-1 to 1e-10, a straight-line fit over the last 13",
          measured=f"{measured_per_decade:.0f} sweeps per decade against ln 10 / −ln γ = {per_decade:.0f}",
          course_reading=True)
check.add("C11.3", "π* 0.901, Karp 0.894, best tabular 0.379, best DQN 0.340", "0.901 / 0.894 / 0.379 / 0.340",
          [claims.near("π*'s max_v", pi_star_max_v, 0.901, rel=0.005), claims.near("Karp's v*", v_star, 0.894, rel=0.005),
           claims.near("best tabular, γ = 0.95", tab_max_v[0.95].max(), 0.379, rel=0.03)],
          setup="π*: value iteration at γ = 0.99, one 2,000-step rollout; tabular: 100k steps, α = 0.5, 10 seeds, the best "
                "seed (the study's 'best'); the DQN is measured in act 10 (C11.3b)",
          measured=f"{pi_star_max_v:.3f} / {v_star:.4f} / {tab_max_v[0.95].max():.3f} (γ 0.95), "
                   f"{tab_max_v[0.99].max():.3f} (γ 0.99) / act 10",
          note="π*'s 0.901 is the 1000-step window's excess over v*",
          quote="π* via VI (γ=0.99, simulated): 0.901, 100 %; Karp's max-mean-cycle (theoretical): 0.894, 99 %; best tabular "
                "Q-learning (any of 7 seeds): 0.379, 42 %; best DQN (any of 7 seeds): 0.340, 38 % (the study's table)")
# a stalled seed (one in five, act 10) never reaches x = 500: the median reads this page's 10 seeds and 30 more from
# the build (evidence "eps_greedy_more_seeds", the same recipe), a stalled run counted as never (100k)
steps_500_claim = np.concatenate([train_steps_500, metrics.steps_or_never(evidence.load("eps_greedy_more_seeds")["steps_to_500"],
                                                                          100_000)]).astype(float)
check.add("C11.4", "x = 500 in 559 steps, ≈22,000 for tabular", "559 vs ≈22,000",
          [claims.between("π*'s steps to x = 500", pi_star_steps_500, 559, 559, "exactly 559"),
           claims.near(f"tabular (γ = 0.99), training steps to x = 500 ({len(steps_500_claim)} seeds)", steps_500_claim, 22_000,
                       rel=0.5)],
          setup=f"π* from the start state; tabular: γ = 0.99, 100k steps, {len(steps_500_claim)} seeds ({len(SEEDS)} on this "
                "page, the rest from the build), median with a 90 % bootstrap interval",
          measured=f"{pi_star_steps_500} vs median {int(np.median(steps_500_claim)):,} (training)",
          quote="The optimal policy reaches x = 500 in **559 steps**. Tabular Q-learning, after extensive hyperparameter "
                "optimization, takes about 22,000 steps to cover the same distance")
check.add("C11.5", "a 16-step limit cycle", "16 steps", claims.between("cycle length", len(cycle), 16, 16, "exactly 16"),
          setup="π* (value iteration, γ = 0.99) followed from the start state", measured=f"{len(cycle)} steps, mean "
          f"{cycle.mean_reward:.4f}", quote="The optimal 16-step limit cycle lives in *one corner* of state space.")
check.add("C11.6", "π* crawls 2.4× faster than the best RL run", "2.4×",
          claims.near("π*'s max_v / the best tabular run's (γ = 0.95, 10 seeds)", pi_star_max_v / tab_max_v[0.95].max(),
                      2.4, rel=0.05),
          setup="π*: one 2,000-step rollout; RL: the study's best, its first recipe's best tabular run (C11.3's 0.379: "
                "100k steps, α = 0.5, γ = 0.95, the best of 10 seeds); act 10's DQN peaks lower (C11.3b)",
          measured=f"{pi_star_max_v:.3f} / {tab_max_v[0.95].max():.3f} = {pi_star_max_v / tab_max_v[0.95].max():.2f}×",
          note=f"against act 9's recipe (γ = 0.99, best seed {tab_max_v[0.99].max():.3f}) the ratio is "
               f"{pi_star_max_v / tab_max_v[0.99].max():.2f}×; act 12's long runs come within a few % of π*",
          quote="The optimal policy *crawls 2.4× faster* than anything we've ever produced with RL.")
# Wall-clock claims are judged on operation counts, which no machine changes: value iteration's sweep and Karp's pass
# both touch each of the 7,488 edges once; the study's own rate (833 sweeps in 0.87 s) prices them
EDGES = mdp.n_states * mdp.n_actions
study_rate = 833 * EDGES / 0.87                       # edge updates per second on the study's machine
karp_at_study_rate = mdp.n_states * EDGES / study_rate  # Karp's n passes over every edge
check.add("C11.7", "Karp's O(V·E) recurrence runs in under a second", "< 1 s",
          claims.at_most("Karp's n·E edge updates, timed at the study's value-iteration rate (s)", karp_at_study_rate, 1.0,
                         "< 1 s"),
          setup=f"Karp: D_k for k = 1 … n = {mdp.n_states:,}, each over all {EDGES:,} edges; the study's value iteration: "
                f"833 sweeps of {EDGES:,} edges in 0.87 s; the same cost per edge update assumed for both",
          measured=f"{mdp.n_states:,} × {EDGES:,} = {mdp.n_states * EDGES / 1e6:.1f}M updates ≈ {karp_at_study_rate:.2f} s "
                   "at the study's rate",
          note="a wall time is the machine's and the implementation's: the course's compiled Karp times itself above, as "
               "information; the count says the study's Karp, priced like its value iteration, needs about two seconds",
          quote="Cross-check with Karp's max-mean-cycle algorithm … Runs in O(V·E) — under a second.")
dp_at_study_rate = 0.87 + karp_at_study_rate
check.add("C11.8", "the whole pipeline takes about three seconds", "≈ 3 s",
          claims.near("value iteration (833 sweeps) + Karp, timed at the study's rate (s)", dp_at_study_rate, 3.0,
                      rel=1 / 3),
          setup="the study's 0.87 s for value iteration, plus Karp's n·E edge updates at the same rate; the 500k-step "
                "walk (about 500k updates more, 0.07 s at that rate) left out",
          measured=f"0.87 + {karp_at_study_rate:.2f} = {dp_at_study_rate:.2f} s at the study's rate",
          note="about three seconds read as 2–4 s; judged on operation counts, not on this machine's clock",
          quote="Total wall clock: about three seconds.")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
# What this notebook establishes, asserted so that a regression anywhere fails CI.
check.expect({"C11.1": BY_CONSTRUCTION, "C11.2": "does not hold", "C11.2c": "holds", "C11.3": "holds", "C11.4": "holds", "C11.5": "holds", "C11.6": "holds", "C11.7": "does not hold", "C11.8": "holds"})
assert mdp.n_states == 1872 and probe.pairs_seen == probe.pairs_total == 7488
assert probe.deterministic_fraction == 1.0 and probe.table_mismatches == 0
assert same_values
assert abs(v_star - 0.8935) < 5e-4                       # the Karp ceiling
assert abs(cycle.mean_reward - v_star) < 1e-9            # π*'s gait attains it exactly
assert len(cycle) == 16                                  # the limit cycle
assert pi_star_steps_500 == 559                          # x = 500
assert v_star < pi_star_max_v <= window_bound + 1e-12    # the "101 %" is the window's excess
assert sweeps[np.argmin(np.abs(tolerances - 1e-3))] < 833 < sweeps[np.argmin(np.abs(tolerances - 1e-4))]
assert (tab_max_v[0.99] < 0.5 * v_star).all()            # 100k-step tabular runs stay below half of v*
assert abs(tab_max_v[0.95].max() - 0.379) < 0.01

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# 1. Re-run value iteration with γ = 0.9. Is the greedy policy's limit cycle still optimal? (Act 9 draws
#    the whole curve of velocity against γ.)
# 2. Use `planning.max_mean_cycle(CrawlerMDP(9, 13))` to find the ceiling at CS188's own resolution, and
#    compare it with v\* here. Why is a coarser grid *faster* per step?
# 3. Karp's algorithm needs O(V²) memory. How would you find v\* for a 360 × 520 crawler?
