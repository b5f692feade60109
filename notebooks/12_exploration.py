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
# # Act 12 · Closing the gap, or trying to
#
# Act 11 computed the best gait's velocity v\* exactly, and Q-learning after 100,000 steps sits
# below half of it. The study's diagnosis: ε-greedy exploration is too undirected to find
# the optimal cycle, and smarter exploration only partly helps. It tries three things: more time,
# a count bonus, and UCB1.
#
# **New words in this act.**
# * *count bonus*: an extra reward β/√N(s, a) for a pair tried N times, so rarely tried pairs look better than they are.
# * *UCB1*: choose the action with the best estimate plus an uncertainty term c·√(ln t / N(s, a)); untried actions first.
# * *regret*: what the actions chosen cost against always taking the best one, summed over time (section 4).
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * three ways to explore: ε-greedy, a count bonus β/√N(s,a) added to the reward, and UCB1;
# * how to test "more time does not help" properly: change the budget *and* the schedule;
# * why `greedy_v`, the exact velocity of the final greedy policy, separates what an agent
#   *learned* from what it *did while exploring*.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, metrics, planning, plotting, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck
from crawlerlib.experiments import RECIPE
from crawlerlib.rng import randint, seed_states, uniform  # the agents' per-run random generator

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
SEEDS = seeds(10)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Three exploration strategies
#
# All three use the same Q-learning update and the recipe act 9 finds best (α = 0.5, γ = 0.99);
# they differ in how actions are chosen or rewarded.
#
# * **ε-greedy**: with probability ε a random action, else the greedy one; ε falls linearly from
#   1 to 0.05 over 60 % of the run unless said otherwise.
# * **Count bonus** (β = 0.5): ε-greedy as above, and the update learns from $r + \beta/\sqrt{N(s,a)}$,
#   where $N(s,a)$ counts the tries of the pair: rarely tried pairs look better than they are
#   ("optimism under uncertainty").
# * **UCB1** (c = 1): always pick $\arg\max_a Q(s,a) + c\sqrt{\ln t / N(s,a)}$, trying every
#   untried action of a state first. No ε. Here t is the run's step count, the same in every state, as in
#   the bandit UCB1 comes from (a per-state variant would use the state's own visits, Σ_a N(s, a)). So in a
#   state the agent rarely visits, ln t is large against that state's counts, and its bonuses stay high.
#
# The study ran each at 100k steps and then with much more time: 1M steps for ε-greedy, 500k for the
# others. It did not say whether the ε schedule was stretched with the budget. That turns out to be
# the whole story, so we run both.

# %% slideshow={"slide_type": "subslide"}
conditions = {
    "ε-greedy 100k": dict(budget=100_000),
    "ε-greedy 1M, decay of the 100k run": dict(budget=1_000_000, eps_decay=60_000),
    "ε-greedy 1M, decay scaled": dict(budget=1_000_000),
    "ε-greedy 500k, decay scaled": dict(budget=500_000),  # the count bonus's and UCB1's budget: their control
    "count 100k": dict(budget=100_000, exploration="count", beta=0.5),
    "count 500k, decay of the 100k run": dict(budget=500_000, eps_decay=60_000, exploration="count", beta=0.5),
    "count 500k, decay scaled": dict(budget=500_000, exploration="count", beta=0.5),
    "UCB1 100k": dict(budget=100_000, exploration="ucb", c=1.0),
    "UCB1 500k": dict(budget=500_000, exploration="ucb", c=1.0),
}
runs = {name: agents.q_learning(mdp, seeds=SEEDS, progress=True, **RECIPE, **kw) for name, kw in conditions.items()}
max_v = {name: metrics.max_velocity(r.rewards) for name, r in runs.items()}
greedy_v = {name: metrics.greedy_velocity(mdp, r.Q) for name, r in runs.items()}
t85 = {name: metrics.steps_to_fraction(r.rewards, v_star) for name, r in runs.items()}

rows = ["| condition | max_v: median [min–max] | % of v* | greedy_v: median | t85 (median) |", "| --- | --- | ---: | ---: | ---: |"]
for name in conditions:
    s = metrics.summarize(max_v[name])
    reached = [t for t in t85[name] if t is not None]
    t85_text = f"{int(np.median(reached)):,} ({len(reached)}/{len(SEEDS)})" if len(reached) > len(SEEDS) / 2 else "never"
    rows.append(f"| {name} | {s.median:.3f} [{s.minimum:.3f}–{s.maximum:.3f}] | {100 * s.median / v_star:.0f} % | "
                f"{np.median(greedy_v[name]):.3f} | {t85_text} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: the two new pieces
#
# **Exercise 12.1: UCB1's choice.** Given the value estimates `q`, the visit counts `n` and the step
# `t`, return UCB1's action: any action never tried first, otherwise the argmax of
# q + c·√(ln t / n).

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def ucb1_action(q, n, t, c):
    """UCB1's action for the estimates q and visit counts n of one state, at step t."""
    # BEGIN SOLUTION
    untried = np.flatnonzero(n == 0)
    if untried.size:
        return int(untried[0])
    return int(np.argmax(q + c * np.sqrt(np.log(t) / n)))
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("12.1", ucb1_action)
# exercises.hint("12.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("12.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 12.2: the count bonus.** The count-bonus agent of this act learns from a reward with a
# bonus for rarely tried pairs. Write the target of its update: `r` plus β/√N(s, a) plus γ times the
# best next value.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def count_bonus_target(r, n, beta, gamma, next_best):
    """The count-bonus Q-learning target of one transition."""
    # BEGIN SOLUTION
    return r + beta / np.sqrt(n) + gamma * next_best
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("12.2", count_bonus_target)
# exercises.hint("12.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("12.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 12.3: predict, then observe.** UCB1 tries every untried action of a state before it repeats
# one, and the study says it "keeps re-trying every action everywhere". Before you read on: what share of
# the crawler's 7,488 (state, action) pairs will UCB1 (c = 1) have tried after 100,000 steps? Return your
# prediction, a number between 0 and 1. The check runs UCB1 and explains the gap.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_share():
    """Your prediction: the share of the 7,488 pairs UCB1 tries in 100k steps."""
    # BEGIN SOLUTION
    return 0.3
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("12.3", predicted_share)
# exercises.hint("12.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("12.3").passed  # the instructor edition's prediction is within the check's tolerance

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The three ways to explore, on the page
#
# One loop, three choices. The count bonus changes only the *update* (the reward it learns from);
# UCB1 changes only the *choice*. Both are your functions of exercises 12.1 and 12.2. Random numbers
# come from the run's own generator, as in act 3, so the count bonus can be checked step for step
# against `agents.q_learning`; UCB1 can only be compared run against run, because your function breaks
# exact ties its own way, while the library's agent breaks them at random.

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


def explore_by_hand(mdp, budget, seed, strategy, alpha=0.5, gamma=0.99, beta=0.5, c=1.0):
    """Q-learning with 'epsilon', 'count' (ε-greedy, the target of exercise 12.2) or 'ucb' (the choice of 12.1)."""
    rng = seed_states([seed])[0]
    Q, N = np.zeros((mdp.n_states, mdp.n_actions)), np.zeros((mdp.n_states, mdp.n_actions), dtype=np.int64)
    rewards, s, decay = np.zeros(budget), mdp.start, int(round(0.6 * budget))
    for t in range(budget):
        if strategy == "ucb":
            a = ucb1_action(Q[s], N[s], t + 1, c)                          # exercise 12.1
        else:
            epsilon = 1.0 + (0.05 - 1.0) * min(t / decay, 1.0)
            a = randint(rng, mdp.n_actions) if uniform(rng) < epsilon else greedy_with_random_ties(Q[s], rng)
        s_next, r = mdp.T[s, a], mdp.R[s, a]
        N[s, a] += 1
        if strategy == "count":                                             # exercise 12.2: optimism for rare pairs
            target = count_bonus_target(r, N[s, a], beta, gamma, Q[s_next].max())
        else:
            target = r + gamma * Q[s_next].max()
        Q[s, a] += alpha * (target - Q[s, a])
        rewards[t] = r
        s = s_next
    return Q, rewards, N


small = CrawlerMDP(9, 13)
if exercises.ready("12.1", ucb1_action) and exercises.ready("12.2", count_bonus_target):
    by_hand, fast = {}, {}
    for strategy, kwargs in [("count", dict(exploration="count", beta=0.5)), ("ucb", dict(exploration="ucb", c=1.0))]:
        by_hand[strategy] = explore_by_hand(small, 10_000, seeds(1)[0], strategy)
        fast[strategy] = agents.q_learning(small, budget=10_000, seeds=seeds(1), alpha=0.5, gamma=0.99, **kwargs)
    Q_hand, r_hand, _ = by_hand["count"]
    count_agrees = np.array_equal(r_hand, fast["count"].rewards[0]) and np.allclose(Q_hand, fast["count"].Q[0], rtol=0, atol=1e-9)
    _, r_ucb, N_ucb = by_hand["ucb"]
    parted = np.flatnonzero(r_ucb != fast["ucb"].rewards[0])
    display(Markdown(
        f"On `CrawlerMDP(9, 13)`, 10,000 steps: the plain loop with your count bonus and `agents.q_learning` give "
        f"{'the same run (every reward identical, every Q-value equal to rounding)' if count_agrees else 'different runs'}. "
        f"With your UCB1 choice the run {f'parts from the library’s at step {int(parted[0]) + 1:,}' if parted.size else 'is the library’s'}"
        f" (tie-breaking); both stay close to the start: they try {(N_ucb > 0).mean():.0%} and "
        f"{(fast['ucb'].visits[0] > 0).mean():.0%} of the pairs, and peak at {metrics.max_velocity(r_ucb):.3f} and "
        f"{metrics.max_velocity(fast['ucb'].rewards[0]):.3f}."
    ))
else:
    display(Markdown("*Finish exercises 12.1 and 12.2 above (their checks say what is still wrong): these loops then run "
                     "with your functions, and are compared with the library's agents.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert count_agrees  # with the solution of 12.2, the count-bonus loop on the page is the library's agent

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. What the table says
#
# **More time, same schedule.** With the decay of the 100k run, ten times the budget changes almost
# nothing. This reproduces the study's "more time does not help": after step 60,000, ε is 0.05 for
# the remaining 940,000 steps and the agent keeps polishing the gait it has already committed to.
#
# **More time, schedule scaled.** Stretch the same linear schedule over the longer run and plain
# ε-greedy nearly reaches the optimum. Its final greedy policy is the optimal gait *exactly*
# (greedy_v equals v\*). What limited Q-learning at 100k was the amount of exploration, not the
# method.

# %% slideshow={"slide_type": "subslide"}
scaled, fixed = "ε-greedy 1M, decay scaled", "ε-greedy 1M, decay of the 100k run"
display(Markdown(
    f"In numbers: the 1M-step run with the 100k decay peaks at {np.median(max_v[fixed]):.3f}; with the decay scaled "
    f"it peaks at {np.median(max_v[scaled]):.3f} ({100 * np.median(max_v[scaled]) / v_star:.0f} % of v\\*), and "
    f"{np.sum(np.isclose(greedy_v[scaled], v_star))} of {len(SEEDS)} final greedy policies run at exactly v\\* = {v_star:.4f}. "
    f"It pays for that with experience: 85 % of v\\* comes after a median of {int(np.median([t for t in t85[scaled] if t])):,} steps."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **The count bonus** at 100k is about as good as ε-greedy at the median, with a wider spread; it
# does not reproduce the study's 0.475. At 500k the same split appears as for ε-greedy: the bonus
# alone does not unlock the optimum, a long enough exploration schedule does.
#
# **UCB1** never gets going, at either budget. Why? Look at where it spends its steps (after a word on
# the count bonus's greedy_v).

# %% slideshow={"slide_type": "subslide"}
count_loop = planning.limit_cycle(mdp, runs["count 100k"].Q[0].argmax(axis=1))
display(Markdown(
    f"The count bonus's final greedy policies crawl at a median greedy_v of **{np.median(greedy_v['count 100k']):.3f}**, "
    f"though its runs peaked at {np.median(max_v['count 100k']):.3f}. Its Q-table learned the reward *plus* the bonus, "
    f"and the bonus is largest on the pairs tried least. Greedy on that table, with no ε to shake it loose, the first "
    f"seed's policy (ties to the first action) ends in a {len(count_loop)}-step loop that moves the body "
    f"{count_loop.mean_reward:.3f} per step. The bonus was meant for exploring; left in the values, it steers the "
    f"greedy policy. With the schedule scaled to 500k steps the bonus fades as every pair is tried often, and greedy_v "
    f"is {np.median(greedy_v['count 500k, decay scaled']):.3f} (v\\* = {v_star:.3f})."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# Now UCB1: where does it spend its steps?

# %% slideshow={"slide_type": "subslide"}
def visit_profile(name):
    visits = runs[name].visits
    tried = (visits > 0).mean(axis=(1, 2))
    per_state = visits.sum(axis=2)
    top = np.sort(per_state, axis=1)[:, ::-1][:, :100].sum(axis=1) / per_state.sum(axis=1)
    return np.median(tried), np.median(top)


ucb_tried, ucb_top = visit_profile("UCB1 100k")
eps_tried, eps_top = visit_profile("ε-greedy 100k")
display(Markdown(
    f"In 100k steps UCB1 tries **{ucb_tried:.0%}** of all pairs (ε-greedy: {eps_tried:.0%}), and its 100 most visited "
    f"states (5 % of the state space) take **{ucb_top:.0%}** of its steps (ε-greedy: {eps_top:.0%}). UCB1 is trapped near "
    f"the start. In that flat region every Q-value is close to 0, so the bonus $c\\sqrt{{\\ln t / N}}$ decides every action and "
    f"sends the agent back to the least-tried pair nearby. ln t keeps growing, so the bonuses of those nearby pairs never "
    f"fade, and the agent never ventures far enough, or commits long enough, to find a stroke that pays."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The picture: `compare_exploration.png`

# %% slideshow={"slide_type": "subslide"}
fig, axes = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw=dict(width_ratios=[1.5, 1]))
ax = axes[0]
names = list(conditions)
family_color = {"ε-greedy": "#1f77b4", "count": "#ff7f0e", "UCB1": "#8c564b"}
colors = [family_color[name.split()[0]] for name in names]
for k, name in enumerate(names):
    ax.bar(k, np.median(max_v[name]), color=colors[k], alpha=0.8)
    ax.plot(np.full(len(SEEDS), k) + np.linspace(-0.25, 0.25, len(SEEDS)), max_v[name], "k.", ms=4)
plotting.optimum_line(ax, v_star)
short = [n.replace(", decay of the 100k run", "\n100k decay").replace(", decay scaled", "\nscaled decay") for n in names]
ax.set_xticks(range(len(names)), short, fontsize=8)
ax.set(ylabel="max_v (best trailing 1000-step mean)", title="Peak velocity: bars are medians, dots are seeds", ylim=(0, 1.1))
ax.legend(loc="upper right")
ax = axes[1]
for name, color, style in [(fixed, "#1f77b4", "-"), (scaled, "#2ca02c", "-"), ("ε-greedy 100k", "#ff7f0e", ":")]:
    v = np.median(metrics.trailing_mean(runs[name].rewards, window=1000)[:, ::100], axis=0)  # every 100th step
    ax.plot(np.arange(1000, runs[name].rewards.shape[1] + 1)[::100], v, color=color, ls=style, lw=2, label=name)
plotting.optimum_line(ax, v_star)
ax.set_xscale("log")
ax.set(xlabel="training step (log scale)", ylabel="velocity (median over seeds)", title="More time helps if exploration gets it too")
ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
plotting.save(fig, "compare_exploration.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
same_start = np.array_equal(runs["ε-greedy 100k"].rewards, runs[fixed].rewards[:, :100_000])
display(Markdown(
    "In the right panel the dotted 100k curve lies exactly on the first part of the 1M run with the 100k decay: "
    + ("the two are the same runs step for step (same seeds, same schedule up to step 100,000), "
       "which is what reproducible seeding means." if same_start else "they differ.")
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Exploration on a bandit
#
# A multi-armed bandit has one state. It isolates the exploration problem from everything
# else, which makes it the standard place to build intuition for ε-greedy, UCB and Thompson
# sampling. The testbed below has ten arms (the best with mean 1.0, the others uniform in [0, 1),
# Gaussian noise of σ = 1). Regret is what the arms chosen cost against always pulling the best.
# Watch which curves bend (learning) and which stay straight (a fixed fraction of mistakes forever).
# Thompson sampling keeps a belief about each arm's mean, a Gaussian posterior (prior N(0, 1), known noise
# σ = 1): at every pull it draws one plausible mean per arm from its belief and pulls the arm whose draw is
# largest. An arm is then pulled about as often as it is likely to be the best, given the pulls so far: a
# well-known bad arm is almost never drawn highest, an arm tried little often is.

# %% slideshow={"slide_type": "subslide"}
from crawlerlib import widgets

bandit = widgets.BanditExplorer(seed=0, horizon=1000, runs=100)
bandit.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# On this arm set the best arms are close (look at the testbed panel), so after 1,000 pulls the
# three strategies are still similar. The difference appears later. Here is the same testbed over
# 5,000 pulls, with the slope of each regret curve over the second half.

# %% slideshow={"slide_type": "subslide"}
from crawlerlib.widgets import bandits

long_regret = {s: bandits.cumulative_regret(bandit.means, s, horizon=5000, runs=100, epsilon=0.1, c=1.0)
               for s in bandits.STRATEGIES}
late_slope = {s: (curve[-1] - curve[2500]) / 2500 for s, curve in long_regret.items()}
display(Markdown(
    "Regret per pull over pulls 2,500–5,000: " + ", ".join(f"{n} **{v:.3f}**" for n, v in late_slope.items())
    + ". ε-greedy keeps paying for its fixed ε = 0.1 on every pull; UCB (c = 1) and Thompson sampling have "
    "largely stopped exploring the bad arms."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    "The count bonus changes the update, UCB1 the choice; both are a few lines added to act 3's loop, checked step for "
    "step against the library.",
    f"More time alone does not help ε-greedy ({np.median(max_v[fixed]):.3f} at 1M with the 100k schedule); more time "
    f"with the schedule stretched does: **{np.median(max_v[scaled]):.3f}**, {100 * np.median(max_v[scaled]) / v_star:.0f} % "
    "of v*.",
    f"The count bonus does no better than ε-greedy ({np.median(max_v['count 100k']):.3f} at 100k).",
    f"UCB1 spends {ucb_top:.0%} of its steps in 100 states: an untried action is tried first everywhere, and it never gets "
    "going.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=12, title="Closing the gap, or trying to")
SETUP = "α = 0.5, γ = 0.99, ε 1 → 0.05 linearly, 10 seeds, median max_v with a 90 % bootstrap interval"
# ε-greedy stalls near 0.07 on about one seed in five (act 10): its rows read this page's 10 seeds and the build's 30 more
# (evidence "eps_greedy_more_seeds", seeds 100-129 as the count bonus's below), so that a median is not a coin toss
from crawlerlib.course.evidence import act12 as act12_evidence  # noqa: E402

assert act12_evidence.EPS_RECIPE == RECIPE and all(act12_evidence.EPS_RUNS[k] == conditions[n] for k, n in
                                                   (("100k", "ε-greedy 100k"), ("1m_fixed", fixed), ("1m_scaled", scaled)))
more_eps = evidence.load("eps_greedy_more_seeds")
eps_v = {n: np.concatenate([max_v[n], more_eps[f"max_v_{k}"]])
         for k, n in (("100k", "ε-greedy 100k"), ("1m_fixed", fixed), ("1m_scaled", scaled))}
EPS_SETUP = SETUP.replace("10 seeds", f"{len(eps_v[fixed])} seeds ({len(max_v[fixed])} here, the rest from the build)")
eps_100k, eps_1m_fixed, eps_1m_scaled = (np.median(eps_v[n]) for n in ("ε-greedy 100k", fixed, scaled))
check.add("C12.1", "ε-greedy 0.411 at 100k, 0.418 at 1M: more time does not help", "0.411 / 0.418",
          [claims.near("100k", eps_v["ε-greedy 100k"], 0.411, rel=0.05),
           claims.near("1M with the 100k run's decay", eps_v[fixed], 0.418, rel=0.05),
           claims.at_most("gain of the 1M run (the 100k run's decay) over 100k",
                          stats.bootstrap_groups([eps_v[fixed], eps_v["ε-greedy 100k"]],
                                                  lambda a, b: np.median(a) - np.median(b)), 0.05,
                          "≤ 0.05 (more time does not help)")],
          setup=EPS_SETUP + "; the study's 1M run is read as the 100k run's schedule run for longer (its 0.418 is that "
                            "run's); the scaled schedule is C12.1c",
          measured=f"{eps_100k:.3f} / {eps_1m_fixed:.3f} (100k decay)",
          quote="**Just more time doesn't help.** Ten times the budget gets ε-greedy from 46 % to 47 %. The basin is *locked*.")
check.add("C12.1c", "(the course's) more time with the ε schedule stretched to it does help", "—",
          claims.at_least("gain of the 1M run (decay scaled) over 100k",
                          stats.bootstrap_groups([eps_v[scaled], eps_v["ε-greedy 100k"]],
                                                  lambda a, b: np.median(a) - np.median(b)), 0.05,
                          "≥ 0.05 (more time helps)"),
          setup=EPS_SETUP + "; ε decays over 60 % of each run's own budget",
          measured=f"{eps_100k:.3f} (100k) / {eps_1m_scaled:.3f} (1M, decay scaled)",
          note="with the schedule scaled to the budget, 1M steps reach " + f"{100 * eps_1m_scaled / v_star:.0f} % of v*",
          course_reading=True)
# the count bonus at 100k has a long upper tail (one seed in ten near 0.47): 30 more seeds for the rows that read its median
count_more = agents.q_learning(mdp, seeds=seeds(30, start=100), **RECIPE, **conditions["count 100k"])
count_v = np.concatenate([max_v["count 100k"], metrics.max_velocity(count_more.rewards)])
count_100k_fixed10 = np.median(max_v["count 100k"])
count_500k_fixed, count_500k = (np.median(max_v[n]) for n in ("count 500k, decay of the 100k run", "count 500k, decay scaled"))
count_100k = np.median(count_v)
check.add("C12.2", "count bonus 0.475 at 100k, 0.486 at 500k", "0.475 / 0.486",
          [claims.near(f"100k ({len(count_v)} seeds)", count_v, 0.475, rel=0.05),
           claims.near("500k with the 100k run's decay", max_v["count 500k, decay of the 100k run"], 0.486, rel=0.05)],
          setup=SETUP + "; bonus β/√N(s, a) with β = 0.5; at 100k on 40 seeds (the 10 above and 30 more)",
          measured=f"{count_100k:.3f} / {count_500k_fixed:.3f} (100k decay) / {count_500k:.3f} (decay scaled)",
          note=f"no better than ε-greedy (best seed {max_v['count 100k'].max():.3f}); what helps at 500k is the longer "
               f"schedule: with it the count bonus peaks at {count_500k:.3f}, ε-greedy on the same schedule at "
               f"{np.median(max_v['ε-greedy 500k, decay scaled']):.3f}",
          quote="count-based β = 0.5 @ 100 k: 0.475, 53 % … count-based β = 0.5 @ 500 k: 0.486, 54 % (the study's table)")
assert act12_evidence.UCB_SETTINGS == {**RECIPE, **{k: v for k, v in conditions["UCB1 500k"].items() if k != "budget"}}
more_ucb = evidence.load("ucb1_more_seeds")  # 30 more seeds of UCB1, computed in the build (evidence/act12.py)
ucb_max_v = {budget: np.concatenate([max_v[f"UCB1 {budget}"], more_ucb[f"max_v_{budget}"]]) for budget in ("100k", "500k")}
ucb = [np.median(ucb_max_v[b]) for b in ("100k", "500k")]
check.add("C12.3", "UCB1 0.050 at 100k and at 500k", "0.050 / 0.050",
          [claims.near(f"100k ({len(ucb_max_v['100k'])} seeds)", ucb_max_v["100k"], 0.050, rel=0.3),
           claims.near(f"500k ({len(ucb_max_v['500k'])} seeds)", ucb_max_v["500k"], 0.050, rel=0.3)],
          setup=SETUP.replace("10 seeds", "40 seeds (10 here, 30 from the build)") + "; UCB1 with c = 1, no ε",
          measured=f"{ucb[0]:.3f} / {ucb[1]:.3f}",
          quote="UCB1 c = 1.0 @ 100 k: 0.050, 6 %; UCB1 c = 1.0 @ 500 k: 0.050, 6 % (the study's table)")
check.add("C12.4", "the count bonus beats ε-greedy: 46 % → 54 %", "+0.064 (0.411 → 0.475)",
          claims.at_least("count bonus − ε-greedy at 100k (medians)",
                          stats.bootstrap_groups([count_v, eps_v["ε-greedy 100k"]],
                                                  lambda a, b: np.median(a) - np.median(b)), 0.032,
                          "≥ 0.032 (a real improvement: half the study's +0.064)"),
          setup=SETUP + f"; both at 100k steps; β = 0.5; both on {len(count_v)} seeds (the 10 above and 30 more)",
          measured=f"{count_100k:.3f} − {eps_100k:.3f} = {count_100k - eps_100k:+.3f}",
          quote="**Count-based exploration helps.** … Result: 46 % → 54 %. A real improvement.")
tried = {name: (runs[name].visits > 0).mean(axis=(1, 2)) for name in ("UCB1 100k", "ε-greedy 100k")}
check.add("C12.5", "UCB1 keeps re-trying every action everywhere", "every pair",
          claims.at_least("share of the 7,488 pairs UCB1 tries in 100k steps (median)", tried["UCB1 100k"], 0.9,
                          "≥ 90 % (every action, everywhere)"),
          setup=SETUP + "; UCB1 with c = 1; a pair counts as tried once visited",
          measured=f"UCB1 tries {np.median(tried['UCB1 100k']):.0%} of the pairs, ε-greedy {np.median(tried['ε-greedy 100k']):.0%}; "
                   f"UCB1's 100 most visited states take {ucb_top:.0%} of its steps",
          note="UCB1 re-tries the actions of the few states near the start, not every action everywhere",
          quote="the agent keeps re-trying every action everywhere.")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
assert abs(eps_100k - 0.411) < 0.01 and abs(eps_1m_fixed - 0.418) < 0.01   # the study's numbers, its schedule
assert eps_1m_scaled > 0.95 * v_star                                        # ... and what the scaled schedule does
assert np.sum(np.isclose(greedy_v[scaled], v_star)) >= 8                    # the learned greedy policy is optimal
assert np.median(greedy_v["ε-greedy 100k"]) < 0.6 * v_star                  # at 100k, the learned gait is a slow one
check.expect({"C12.1": "holds", "C12.1c": "holds", "C12.2": "does not hold", "C12.3": "holds", "C12.4": "does not hold", "C12.5": "does not hold"})
assert abs(count_100k - eps_100k) < 0.05 and abs(count_100k_fixed10 - eps_100k) < 0.05 and count_500k > 0.95 * v_star
assert all(u < 0.1 for u in ucb) and ucb_top > 0.9 and ucb_tried < eps_tried
assert same_start
assert np.array_equal(runs["UCB1 500k"].rewards[:, :100_000], runs["UCB1 100k"].rewards)  # what the evidence relies on
assert late_slope["Thompson"] < late_slope["ε-greedy"] and late_slope["UCB"] < late_slope["ε-greedy"]

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# UCB1's failure depends on c. Rerun it with `c=0.1` and `c=0.01` at 100k steps. Where does it start to
# crawl, and how does it compare with ε-greedy?
