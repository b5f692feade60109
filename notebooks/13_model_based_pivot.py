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
# # Act 13 · The model-based pivot
#
# Everything so far, from ε-greedy to UCB1, has been **model-free**: the agent never writes down
# what its actions do. It turns each observed (s, a, r, s′) into one update of a value table and
# forgets it. The crawler is small and deterministic, so there is an obvious alternative: *remember*
# every transition, and plan with what you remember.
#
# **New words in this act.**
# * *model-based*: an agent that records what each (s, a) did and plans on that record, not only on Q.
# * *Dyna*: Q-learning plus n imagined updates per real step, on transitions replayed from the model.
# * *R-MAX*: plan as if every unknown pair paid R_max forever; a pair is known after m visits.
# * *PAC-MDP*: a guarantee that, with high probability, all but a bounded number of steps are near-optimal.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * **Dyna** (Sutton 1990): learn a model while you learn Q, and replay the model between real steps;
# * **R-MAX** (Brafman & Tennenholtz 2002): plan on an *optimistic* model, in which everything you have
#   not tried is assumed to pay the maximum, so that planning itself drives exploration;
# * how R-MAX's knowledge spreads over the crawler's state space in its first steps;
# * what a PAC bound promises, and what it does not.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import heapq

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from matplotlib.colors import ListedColormap

from crawlerlib import CrawlerMDP, agents, metrics, planning, plotting, seeds, stats
from crawlerlib.course import claims, exercises, recap
from crawlerlib.course.claims import ClaimCheck
from crawlerlib.rng import randint, seed_states, uniform  # the agents' per-run generator

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
GAMMA = 0.99

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Two ideas
#
# **Dyna-Q.** Keep Q-learning exactly as it is. Also store `Model[s, a] = (s′, r)` for every pair you
# have tried. After each real step, pick n remembered pairs at random and apply the Q-learning
# update to them as if they had just happened. With n = 50, each real step is worth 51 updates.
# The agent still explores ε-greedily; the model only makes it learn more from the same
# experience. (`crawlerlib.agents.dyna_q`; with `kappa > 0` it becomes Dyna-Q+, which also rewards
# pairs that have not been tried for a long time.)
#
# **R-MAX.** Keep a model too, but plan on it completely and let the plan choose the actions:
#
# * a pair tried m times is *known*: its model is what was observed (m = 1 suffices when the world is deterministic);
# * every other pair is assumed to lead to a paradise that pays R_max per step forever, worth
#   V_max = R_max / (1 − γ);
# * after each new pair becomes known, a few sweeps of value iteration update the values, and the
#   agent acts greedily on them.
#
# There is no ε and no schedule. An unknown pair looks better than anything known, so the greedy
# plan *heads for* the nearest unknown pairs that are worth the trip. Once nothing worth the trip
# is left, the plan is to exploit. (`crawlerlib.agents.r_max`)
#
# **Prioritized sweeping** (Moore & Atkeson 1993; act 14 races it against the others) is Dyna with
# a better order: instead of replaying remembered pairs at random, it keeps a queue of pairs keyed by
# how much their value would change (their Bellman error), replays the largest first, and after each
# update queues the pairs that the model says *lead into* the updated state, its predecessors. Value
# changes thus flow backwards along the paths that produced them.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: the two updates of this act
#
# **Exercise 13.1: R-MAX's optimism.** Write the value R-MAX plans with for one pair: if it is known,
# its model's reward `r_hat` plus γ times the value `V[s_next]` of the state the model predicts; if it
# is unknown, the value of collecting `r_max` at every step forever.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def optimistic_q(known, r_hat, s_next, V, r_max, gamma):
    """R-MAX's Q̂(s, a): the model's value if (s, a) is known, the optimistic bound if not."""
    # BEGIN SOLUTION
    if known:
        return r_hat + gamma * V[s_next]
    return r_max / (1 - gamma)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("13.1", optimistic_q)
# exercises.hint("13.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("13.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 13.2: one Dyna planning step.** Dyna-Q replays a remembered pair (s, a) from its model:
# `model_next[s, a]` and `model_reward[s, a]` are what it saw there. Apply the Q-learning update to that
# replayed transition and return Q.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def dyna_planning_update(Q, model_next, model_reward, s, a, alpha, gamma):
    """Q after one planning update of (s, a) from the learned model."""
    # BEGIN SOLUTION
    target = model_reward[s, a] + gamma * Q[model_next[s, a]].max()
    Q[s, a] += alpha * (target - Q[s, a])
    return Q
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("13.2", dyna_planning_update)
# exercises.hint("13.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("13.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The three agents, on the page
#
# Each is a few lines on top of act 3's Q-learning loop; their updates are your functions of exercises
# 13.1 and 13.2. They draw from the same per-run generators as the library's agents, so Dyna-Q and
# R-MAX can be compared step for step.
# Prioritized sweeping's queue is Python's `heapq` here (the library has its own heap), which may
# order equal priorities differently, so it is compared by its values, to a stated tolerance.

# %% slideshow={"slide_type": "subslide"}
def greedy_with_random_ties(scores, rng):
    best_action, best, ties = 0, scores[0], 1
    for a in range(1, len(scores)):
        if scores[a] > best:
            best_action, best, ties = a, scores[a], 1
        elif scores[a] == best:
            ties += 1
            if randint(rng, ties) == 0:
                best_action = a
    return best_action


def epsilon_greedy(Q, s, t, decay, rng, fixed=None):
    """act 3's choice: ε from 1 to 0.05 over ``decay`` steps (or a ``fixed`` ε), ties at random."""
    epsilon = fixed if fixed is not None else 1.0 + (0.05 - 1.0) * min(t / decay, 1.0)
    return randint(rng, Q.shape[1]) if uniform(rng) < epsilon else greedy_with_random_ties(Q[s], rng)


def dyna_q_by_hand(mdp, budget, seed, n_planning=50, alpha=0.5, gamma=0.99):
    rng, Q = seed_states([seed])[0], np.zeros((mdp.n_states, mdp.n_actions))
    model_next, model_reward = np.zeros(Q.shape, dtype=np.int64), np.zeros(Q.shape)   # the model of the tried pairs
    tried, seen = np.zeros(Q.shape, dtype=bool), []
    rewards, s, decay = np.zeros(budget), mdp.start, int(round(0.6 * budget))
    for t in range(budget):
        a = epsilon_greedy(Q, s, t, decay, rng)
        s_next, r = mdp.T[s, a], mdp.R[s, a]
        if not tried[s, a]:
            tried[s, a] = True
            seen.append((s, a))
        model_next[s, a], model_reward[s, a] = s_next, r                    # model learning
        Q = dyna_planning_update(Q, model_next, model_reward, s, a, alpha, gamma)  # direct RL: the real step's update
        for _ in range(n_planning):                                         # planning: replay remembered pairs
            ps, pa = seen[randint(rng, len(seen))]
            Q = dyna_planning_update(Q, model_next, model_reward, ps, pa, alpha, gamma)  # exercise 13.2
        rewards[t], s = r, s_next
    return Q, rewards


def prioritized_sweeping_by_hand(mdp, budget, seed, n_planning=50, theta=1e-4, alpha=0.5, gamma=0.99, epsilon=None):
    rng, Q = seed_states([seed])[0], np.zeros((mdp.n_states, mdp.n_actions))
    model_next, model_reward = np.zeros(Q.shape, dtype=np.int64), np.zeros(Q.shape)
    tried, predecessors = np.zeros(Q.shape, dtype=bool), {}
    heap, queued = [], {}                 # a max-queue: heapq keeps the smallest, so priorities go in negated
    rewards, s, decay = np.zeros(budget), mdp.start, int(round(0.6 * budget))

    def bellman_error(x, b):              # |target − Q(x, b)|: the change of a full update (α = 1) of exercise 13.2
        return abs(dyna_planning_update(Q.copy(), model_next, model_reward, x, b, 1.0, gamma)[x, b] - Q[x, b])

    def enqueue(pair, priority):
        if priority > theta and priority > queued.get(pair, 0.0):       # only ever raise a pair's priority
            queued[pair] = priority
            heapq.heappush(heap, (-priority, pair))

    def pop():
        while heap:
            priority, pair = heapq.heappop(heap)
            if queued.get(pair) == -priority:                           # not a stale entry of a raised pair
                del queued[pair]
                return pair
        return None

    for t in range(budget):
        a = epsilon_greedy(Q, s, t, decay, rng, epsilon)
        s_next, r = mdp.T[s, a], mdp.R[s, a]
        if not tried[s, a]:
            tried[s, a] = True
            predecessors.setdefault(s_next, []).append((s, a))           # (s, a) leads into s_next
        model_next[s, a], model_reward[s, a] = s_next, r
        enqueue((s, a), bellman_error(s, a))
        for _ in range(n_planning):
            pair = pop()                                                  # the largest Bellman error first
            if pair is None:
                break
            ps, pa = pair
            Q = dyna_planning_update(Q, model_next, model_reward, ps, pa, alpha, gamma)  # exercise 13.2
            for qs, qa in predecessors.get(ps, []):                       # ps changed: its predecessors may be wrong
                enqueue((qs, qa), bellman_error(qs, qa))
        rewards[t], s = r, s_next
    return Q, rewards


def r_max_by_hand(mdp, budget, r_max=1.0, sweeps=20, gamma=0.99, tol=1e-10, seed=0):
    """R-MAX with m = 1 on a deterministic MDP: a pair is known once tried; plan on the optimistic model."""
    rng = seed_states([seed])[0]
    known = np.zeros((mdp.n_states, mdp.n_actions), dtype=bool)
    next_state, reward = np.zeros_like(known, dtype=np.int64), np.zeros(known.shape)
    V, rewards, s = np.zeros(mdp.n_states), np.zeros(budget), mdp.start

    def q_hat(x, a):                                   # exercise 13.1: the model's value, or R_max forever if unknown
        return optimistic_q(known[x, a], reward[x, a], next_state[x, a], V, r_max, gamma)

    V[:] = q_hat(0, 0)                                 # nothing is known: every state is worth the optimistic bound

    for t in range(budget):
        a = greedy_with_random_ties([q_hat(s, b) for b in range(mdp.n_actions)], rng)
        s_next, r = mdp.T[s, a], mdp.R[s, a]
        if not known[s, a]:                            # the first visit makes the pair known: record, then plan
            known[s, a], next_state[s, a], reward[s, a] = True, s_next, r
            for _ in range(sweeps):                    # K in-place sweeps of value iteration on the model
                residual = 0.0
                for x in range(mdp.n_states):
                    best = max(q_hat(x, b) for b in range(mdp.n_actions))
                    residual, V[x] = max(residual, abs(best - V[x])), best
                if residual < tol:
                    break
        rewards[t], s = r, s_next
    return V, known, rewards


small, tiny = CrawlerMDP(9, 13), CrawlerMDP(5, 7)  # CS188's crawler, and a smaller one for the slowest loop
if exercises.ready("13.1", optimistic_q) and exercises.ready("13.2", dyna_planning_update):
    seed0 = seeds(1)[0]
    Q_dyna, r_dyna = dyna_q_by_hand(small, 3_000, seed0)
    lib_dyna = agents.dyna_q(small, 3_000, seeds=seeds(1), n_planning=50, alpha=0.5, gamma=0.99)
    dyna_same = np.array_equal(r_dyna, lib_dyna.rewards[0]) and np.allclose(Q_dyna, lib_dyna.Q[0], rtol=0, atol=1e-12)
    V_rmax, known_rmax, r_rmax = r_max_by_hand(small, 3_000, seed=seed0)
    lib_rmax = agents.r_max(small, 3_000, seeds=seeds(1), optimistic_reward=1.0, m=1, sweeps=20, gamma=0.99)
    rmax_same = np.array_equal(r_rmax, lib_rmax.rewards[0]) and np.array_equal(known_rmax, lib_rmax.model["known"][0])
    # pure exploration (ε = 1), so that the actions cannot depend on how equal priorities were ordered
    Q_ps, _ = prioritized_sweeping_by_hand(tiny, 4_000, seed0, n_planning=20, epsilon=1.0)
    lib_ps = agents.prioritized_sweeping(tiny, 4_000, seeds=seeds(1), n_planning=20, alpha=0.5, gamma=0.99, epsilon=1.0)
    ps_gap = np.abs(Q_ps - lib_ps.Q[0]).max() / np.abs(lib_ps.Q[0]).max()
    display(Markdown(
        f"* Dyna-Q (n = 50) on `CrawlerMDP(9, 13)`, 3,000 steps: {'identical to' if dyna_same else 'different from'} "
        f"`agents.dyna_q`, reward for reward.\n"
        f"* R-MAX (m = 1, K = 20, R_max = 1), 3,000 steps: {'identical to' if rmax_same else 'different from'} `agents.r_max`, "
        f"with {known_rmax.sum()} of {known_rmax.size} pairs known at the end.\n"
        f"* Prioritized sweeping (n = 20) on `CrawlerMDP(5, 7)`, 4,000 steps of pure exploration: its Q-table is within "
        f"**{ps_gap:.0e}** of `agents.prioritized_sweeping`'s, relative to the largest Q-value (tolerance 10⁻³).\n\n"
        "The library compiles each loop with numba; on the full crawler Dyna-Q's 51 updates per real step would take the "
        "plain loop minutes, the compiled one a fraction of a second per seed. Its R-MAX also leaves out, in each sweep, "
        "the states none of whose successors changed value since they were last computed: they would get the same "
        "value again, so leaving them out changes no number."
    ))
else:
    display(Markdown("*Finish exercises 13.1 and 13.2 above (their checks say what is still wrong): these three loops "
                     "then run with your functions, and are compared with the library's agents.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert dyna_same and rmax_same and ps_gap < 1e-3  # with the solutions of 13.1 and 13.2

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. How far ahead does optimism reach?
#
# An unknown pair is worth V_max = R_max/(1 − γ). The best *known* behaviour, crawling at v\*
# forever, is worth about v\*/(1 − γ). An unknown pair k steps away is worth about γ^k · V_max, so
# once the agent knows the optimal gait, optimism pulls it only towards unknown pairs with
# γ^k · R_max > v\*, that is k < ln(v\*/R_max)/ln γ:

# %% slideshow={"slide_type": "subslide"}
R_MAX, M = 1.0, 1  # the tuned R-MAX of this act and act 14: R_max = 1, a pair known after m = 1 visit
# an unknown pair's value, from your optimistic_q of exercise 13.1 once it passes (its arguments but
# r_max and γ do not matter for an unknown pair), else from R-MAX's own run: the value it gives a pair it has never tried
if exercises.ready("13.1", optimistic_q):
    v_max = optimistic_q(False, 0.0, 0, np.zeros(1), R_MAX, GAMMA)
else:
    v_max = float(agents.r_max(mdp, 1, [0], optimistic_reward=R_MAX, m=M, gamma=GAMMA).Q[0].max())
horizon = np.log(v_star / R_MAX) / np.log(GAMMA)
display(Markdown(
    f"V_max = {v_max:.0f}; the optimal crawl is worth {v_star / (1 - GAMMA):.1f}; optimism pulls the agent towards "
    f"unknown pairs at most **{horizon:.1f} steps** away once it knows how to crawl optimally. With R_max = 1 the agent "
    f"explores its neighbourhood thoroughly, but it will not cross the state space for a pair that is far away. Act 14 varies R_max."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Watching R-MAX's knowledge grow: `rmax_frontier.png`
#
# We run R-MAX (m = 1, K = 20 sweeps) for 10,000 steps and look at the state grid at six moments.
# Each state is coloured by how many of its four actions are known: the **frontier** is made of
# the states where some actions are known and some are not, the edge of what the agent knows.
# The white line is the agent's last 300 steps.

# %% slideshow={"slide_type": "subslide"}
run = agents.r_max(mdp, budget=10_000, seeds=seeds(1), optimistic_reward=1.0, m=1, sweeps=20, gamma=GAMMA)
known_at, trajectory = run.model["known_at"][0], run.model["states"][0]
moments = [50, 250, 1000, 2500, 5000, 10_000]
status_cmap = ListedColormap(["#222222", "#f39c12", "#3498db"])  # unvisited, frontier, fully known

fig, axes = plt.subplots(2, 3, figsize=(14, 8), sharex=True, sharey=True)
frontier_sizes = []
for ax, t in zip(axes.ravel(), moments):
    n_known = ((known_at > 0) & (known_at <= t)).sum(axis=1)
    status = np.where(n_known == 0, 0, np.where(n_known < 4, 1, 2))
    frontier_sizes.append(int((status == 1).sum()))
    ax.imshow(plotting.state_grid(mdp, status), origin="lower", cmap=status_cmap, vmin=0, vmax=2, aspect="auto")
    recent = trajectory[max(0, t - 300):t]
    i, j = np.divmod(recent, mdp.n_hand)
    ax.plot(j, i, color="white", lw=0.8, alpha=0.8)
    velocity = run.rewards[0, max(0, t - 1000):t].mean()
    ax.set_title(f"step {t:,}: {int((n_known > 0).sum())} states visited, velocity {velocity:.2f}", fontsize=10)
    ax.grid(False)
for ax in axes[1]:
    ax.set_xlabel("hand bucket j")
for ax in axes[:, 0]:
    ax.set_ylabel("arm bucket i")
handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in status_cmap.colors]
fig.legend(handles, ["never visited", "frontier: some actions known", "all 4 actions known"], loc="lower center", ncol=3)
fig.suptitle("R-MAX (m = 1, K = 20, R_max = 1): the known set and its optimism frontier", fontweight="bold")
fig.tight_layout(rect=(0, 0.05, 1, 1))
plotting.save(fig, "rmax_frontier.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
known_end = int(run.model["known"][0].sum())
visited_end = int((run.model["known"][0].sum(axis=1) > 0).sum())
t85 = metrics.steps_to_fraction(run.rewards[0], v_star)
idle = np.round(metrics.trailing_mean(run.rewards[0], 1000)[[1500, 4000]], 2) + 0.0  # as printed; + 0.0: no '−0.00'
# how long each visited state stays half-known: from its first known action to its last (or to the end)
first_known = np.where(known_at > 0, known_at, np.inf).min(axis=1)
all_known = np.where((known_at > 0).all(axis=1), known_at.max(axis=1), run.rewards.shape[1])
half_known = (all_known - first_known)[np.isfinite(first_known)]
long_half_known = int(np.sum(half_known >= 1000))
gait_value = v_star / (1 - GAMMA)
display(Markdown(
    f"R-MAX is not a cautious explorer. While nothing it knows pays well, every unknown pair anywhere is worth more than "
    f"anything known, so it roams: its velocity is {idle[0]:.2f} at step 2,500 and {idle[1]:.2f} at step 5,000, and by "
    f"the end it has visited **{visited_end:,}** of {mdp.n_states:,} states. It does not wander at random, though: the "
    f"frontier advances as a front. Nor does it finish each region before leaving it: **{long_half_known:,}** of the "
    f"{half_known.size:,} states it visits stay half-known (some actions known, some not) for 1,000 steps or more, "
    f"{int(np.sum(half_known >= 5000)):,} for 5,000 or more; it comes back for them, or never does. "
    f"Once the pairs of the optimal gait are known, value iteration turns that knowledge into the optimal policy at once, "
    f"and the agent crawls at v\\*: this run reaches 85 % of v\\* at step **{t85:,}**, knowing **{known_end:,} of "
    f"{mdp.n_states * 4:,}** pairs. With the gait worth about {gait_value:.0f} (v\\*/(1 − γ)) and optimism reaching only ~{horizon:.0f} steps, the far "
    f"unknown pairs are no longer worth the trip."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. The PAC claim
#
# R-MAX comes with a guarantee, of the kind called PAC-MDP (*probably approximately correct*: with
# probability at least 1 − δ, the agent is within ε of optimal on all but a bounded number of steps).
# With high probability, all but a polynomial number of its steps are ε-optimal, polynomial in |S|, |A|, 1/ε and 1/(1 − γ). The study turns this into "on our MDP,
# polynomial means fewer than ten thousand real steps". The guarantee says no such thing. Its
# simplest ingredient alone already allows far more: every pair may have to become known (|S|·|A|·m
# discoveries), each within an ε-horizon of $H = \ln\big(R_{max} / (\epsilon(1-\gamma))\big) / (1-\gamma)$ steps,
# with ε the allowed shortfall per step (here 15 % of v\*, the course's t85 criterion). This ε is the
# guarantee's accuracy, not ε-greedy's exploration rate: R-MAX has no exploration rate at all.

# %% slideshow={"slide_type": "subslide"}
epsilon = 0.15 * v_star                      # allowed shortfall per step: "within 85 % of optimal"
H = np.log(R_MAX / (epsilon * (1 - GAMMA))) / (1 - GAMMA)
discovery_bound = mdp.n_states * mdp.n_actions * M * H
population = agents.r_max(mdp, budget=10_000, seeds=seeds(10), optimistic_reward=1.0, m=1, sweeps=20, gamma=GAMMA)
t85_all = metrics.steps_to_fraction(population.rewards, v_star)
reached = [t for t in t85_all if t is not None]
display(Markdown(
    f"|S|·|A|·m × H = {mdp.n_states * 4:,} × {H:.0f} ≈ **{discovery_bound:,.0f} steps** of possible exploration, "
    f"and the published bounds (with their |S|² and 1/(1 − γ)⁶ factors) are larger still. Measured, over 10 seeds: R-MAX reaches "
    f"85 % of v\\* on **{len(reached)} of {len(t85_all)}** seeds within 10,000 steps, after a median of "
    f"**{int(np.median(reached)):,}** steps."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 13.3: predict, then observe.** Before the next cells run R-MAX with a larger R_max: with
# R_max = 4 instead of 1 (same m = 1, K = 20 sweeps, 10,000 steps), will R-MAX know *fewer*, the *same* or
# *more* pairs at the end, and will it reach 85 % of v\* *sooner*, *later* or *never* within the budget?
# Return your two words; the check runs both and explains what happened.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predict_r_max_4():
    """Your prediction for R_max = 4: (pairs known: 'fewer'/'same'/'more', crawling: 'sooner'/'later'/'never')."""
    # BEGIN SOLUTION
    return ("more", "never")
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("13.3", predict_r_max_4)
# exercises.hint("13.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("13.3").passed  # the instructor edition's prediction is what the check observes

# %% [markdown] slideshow={"slide_type": "subslide"}
# **But that is not the R-MAX the guarantee is about.** The bound assumes R_max is at least every
# reward the world can pay, so that an unknown pair is never worth less than it really is. The
# tuned R_max = 1 used so far is *below* the crawler's largest one-step reward: it is a heuristic
# that makes optimism short-sighted (the horizon of section 2). The guaranteed R-MAX sets R_max to the
# largest reward of the MDP; we run it with the same m, K, γ and seeds.

# %% slideshow={"slide_type": "subslide"}
r_top = float(np.max(mdp.R))
H_guaranteed = np.log(r_top / (epsilon * (1 - GAMMA))) / (1 - GAMMA)
bound_guaranteed = mdp.n_states * mdp.n_actions * M * H_guaranteed
guaranteed = agents.r_max(mdp, budget=10_000, seeds=seeds(10), optimistic_reward=r_top, m=1, sweeps=20, gamma=GAMMA)
t85_guaranteed = metrics.steps_to_fraction(guaranteed.rewards, v_star)
reached_guaranteed = [t for t in t85_guaranteed if t is not None]
guaranteed_v = metrics.max_velocity(guaranteed.rewards)
fig, ax = plt.subplots(figsize=(8, 4))
for runs_, color, label in [(population, "#2ca02c", "R_max = 1 (tuned, no guarantee)"),
                            (guaranteed, "#d62728", f"R_max = max R = {r_top:.2f} (the guaranteed R-MAX)")]:
    curve = metrics.trailing_mean(runs_.rewards, 1000)
    steps = np.arange(1000, runs_.rewards.shape[1] + 1)
    ax.plot(steps, np.median(curve, axis=0), color=color, label=label)
    ax.fill_between(steps, *np.quantile(curve, [0.25, 0.75], axis=0), color=color, alpha=0.2)
plotting.optimum_line(ax, v_star)
ax.set(xlabel="real steps", ylabel="velocity (trailing 1000-step mean): median, IQR", ylim=(-0.02, 1.0),
       title="R-MAX with and without its guarantee, 10 seeds")
ax.legend(fontsize=8, loc="center left")  # between the v* line and the curves' start
fig.tight_layout()
plotting.save(fig, "rmax_guarantee.png")
plt.show()
display(Markdown(
    f"With R_max = {r_top:.2f}, R-MAX reaches 85 % of v\\* on **{len(reached_guaranteed)} of {len(t85_guaranteed)}** "
    f"seeds in 10,000 steps (median max_v {np.median(guaranteed_v):.3f}): its optimism now reaches across the whole grid, "
    f"so it keeps leaving the gait to visit far unknown pairs. Its own bound is |S|·|A|·m × H = "
    f"**{bound_guaranteed:,.0f}** steps. The crawler is easy for the *tuned* R-MAX for reasons the bound does not see: a "
    f"deterministic world needs one visit per pair, and a short-sighted optimism never has to learn most pairs."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    "Dyna-Q, prioritized sweeping and R-MAX are act 3's loop plus a model: replayed, replayed in order of surprise, or "
    "planned on with optimism.",
    f"R-MAX with R_max = 1 reaches 85 % of v* on {len(reached)} of 10 seeds within 10,000 steps, knowing "
    f"{known_end:,} of {mdp.n_states * 4:,} pairs in one run.",
    f"It explores as a front, but leaves {long_half_known:,} states half-known for 1,000 steps or more.",
    f"R_max = 1 is a heuristic: the R-MAX with a guarantee (R_max = {r_top:.2f}) reaches 85 % on "
    f"{len(reached_guaranteed)} of 10 seeds, and its bound is {bound_guaranteed:,.0f} steps.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=13, title="The model-based pivot")
check.add("C13.1", "on this MDP, R-MAX's polynomial bound means fewer than 10,000 real steps", "< 10,000 steps",
          [claims.at_most("the bound |S|·|A|·m·H for R_max = max R", bound_guaranteed, 10_000),
           claims.at_least("share of seeds where the guaranteed R-MAX reaches 85 % of v* in 10k",
                           stats.proportion(np.array([t is not None for t in t85_guaranteed])), 0.9,
                           "≥ 90 % (a failure rate of at most 10 %)")],
          setup=f"R-MAX with m = 1, K = 20 sweeps, γ = {GAMMA}, 10,000 steps, 10 seeds; ε = 15 % of v* (the t85 criterion) "
                "in the bound; the guaranteed R-MAX has R_max = the largest reward",
          measured=f"bound {bound_guaranteed:,.0f}; guaranteed R-MAX: {len(reached_guaranteed)}/10 seeds reach 85 %; tuned "
                   f"R_max = 1: t85 median {int(np.median(reached)):,} on {len(reached)}/10",
          note="the tuned R_max = 1 (no guarantee) does crawl within 10,000 steps: the speed is measured, not guaranteed",
          quote="On our deterministic MDP with `|S| × |A| = 7,488`, \"polynomial\" means *fewer than ten thousand* real steps.")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C13.1": "does not hold"})
assert len(reached) > len(t85_all) / 2 and np.median(reached) < 10_000  # the tuned R-MAX crawls within 10k steps
assert bound_guaranteed > discovery_bound > 100_000 and len(reached_guaranteed) < len(reached)
assert long_half_known > 0                      # regions are left half-known
assert discovery_bound > 100_000                 # the guarantee is much weaker than the measurement
assert 10 < horizon < 12                         # optimism with R_max = 1 reaches about 11 steps
assert frontier_sizes[0] > 0 and known_end < mdp.n_states * 4
assert agents.model_mismatches(run, mdp) == 0    # what it knows, it knows exactly

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Change `optimistic_reward=1.0` to `optimistic_reward=3.0` (above the largest one-step reward, which act 14 prints). How many pairs does R-MAX end up
# knowing after 10,000 steps, and how much later does it start crawling? Why?
