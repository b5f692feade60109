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
# # Act 14 · The full arc
#
# Every method of the study in one run, each at the budget the study gave it, 10 seeds each: the
# model-free agents of act 12 at 100,000 real steps, Dyna-Q, Dyna-Q+ and prioritized sweeping at
# 30,000, and R-MAX at 10,000. All the tabular learners share the recipe act 9 finds best (α = 0.5, γ = 0.99,
# ε from 1 to 0.05 over 60 % of the run); R-MAX has no ε.
#
# **New words in this act.**
# * *prioritized sweeping*: Dyna whose planning updates go first to the pairs whose values would change most.
# * *Dyna-Q+*: Dyna-Q with a bonus κ√τ for a pair left untried for τ steps.
# * *bimodal*: seeds that fall into two groups (crawling and stalled), so a median of few seeds lands in either.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * how to compare methods fairly: same seeds, real-step budgets, and the same metrics (max_v, % of v\*, t85);
# * what planning with a learned model buys in sample efficiency;
# * what each model-based knob does: Dyna's n, Dyna-Q+'s κ, R-MAX's R_max.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, experiments, metrics, planning, plotting, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import BY_CONSTRUCTION, ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
SEEDS = seeds(10)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: the yardstick of the line-up, before it runs
#
# **Exercise 14.1: t85.** The full arc ranks methods by t85, the first step t at which the trailing
# 1000-step mean reward reaches 85 % of v*. Write it for one trace: return that step (counting steps
# from 1, so the first window ends at t = 1000), or `None` if the trace never gets there.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def my_t85(rewards, v_star):
    """First step at which the trailing 1000-step mean reaches 0.85 · v*, or None."""
    # BEGIN SOLUTION
    window = 1000
    sums = np.convolve(rewards, np.ones(window), mode="valid")  # sums[c] covers steps c+1 … c+window
    hit = np.flatnonzero(sums / window >= 0.85 * v_star)
    return int(hit[0]) + window if hit.size else None
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("14.1", my_t85)
# exercises.hint("14.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("14.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 14.2: a median with "never".** Some runs never reach 85 % of v\*, and their t85 is `None`.
# Write the median t85 the line-up reports: a "never" counts as infinitely late, and the median is `None`
# when most runs never get there.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def median_t85(values):
    """Median of t85 values (None = never), None if the median run never reaches 85 %."""
    # BEGIN SOLUTION
    steps = np.array([np.inf if v is None else v for v in values], dtype=float)
    median = np.median(steps)
    return float(median) if np.isfinite(median) else None
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("14.2", median_t85)
# exercises.hint("14.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("14.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 14.3: find the planted bug.** Below is Dyna-Q in eleven lines: one real step, one Q-learning
# update from it, the step recorded in the model, then n updates on transitions replayed from the model.
# One line is wrong: the agent still runs, and still improves a little, which is what makes the bug hard
# to see. Return its number.

# %% slideshow={"slide_type": "subslide"}
print(exercises.act14.DYNA_SKETCH)

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def buggy_line():
    """The number of the wrong line of the sketch."""
    # BEGIN SOLUTION
    return 10
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("14.3", buggy_line)
# exercises.hint("14.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("14.3").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
methods = experiments.FULL_ARC + (experiments.LONG_EPSILON_GREEDY,)
runs = experiments.run_methods(mdp, methods, SEEDS, progress=True)
results = {s.label: s for s in experiments.summarize_methods(mdp, methods, runs, v_star)}
experiments.save_summaries("full_arc", experiments.fingerprint(mdp, methods, SEEDS), results.values())  # for act 15


def t85_text(summary):
    reached = [t for t in summary.t85 if t is not None]
    if summary.t85_median is None:
        return f"never ({len(reached)}/{len(summary.t85)} seeds)"
    return f"{summary.t85_median:,} ({len(reached)}/{len(summary.t85)} seeds)"


rows = ["| method | real steps | max_v: median [IQR] | % of v* | t85: median | greedy_v: median |",
        "| --- | ---: | --- | ---: | --- | ---: |"]
for s in results.values():
    q = metrics.summarize(s.max_v)
    rows.append(f"| {s.label} | {s.budget:,} | {q.median:.3f} [{q.q25:.3f}–{q.q75:.3f}] | {np.median(s.percent):.0f} % | "
                f"{t85_text(s)} | {np.median(s.greedy_v):.3f} |")
rows.append(f"| DP optimum (Karp) | — | {v_star:.3f} | 100 % | 559 (π* from the start) | {v_star:.3f} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# t85 is the first step whose trailing 1000-step velocity reaches 85 % of v\*; a median over seeds
# counts a seed that never gets there as infinitely late. greedy_v is the exact long-run velocity
# of each agent's final greedy policy, from the start state.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The headline figure: `full_arc.png`

# %% slideshow={"slide_type": "subslide"}
import textwrap

order = list(results)
colors = {"model-free": "#1f77b4", "model-based": "#d62728"}
line_colors = dict(zip(order, ["#1f77b4", "#ff7f0e", "#8c564b", "#17becf", "#9467bd", "#bcbd22", "#d62728", "#7f7f7f"]))
tick_labels = [textwrap.fill(label, 12) for label in order]
median_curves = {label: metrics.median_over_runs(metrics.trailing_mean(runs[label].rewards, window=1000)) for label in order}
fig, axes = plt.subplots(2, 2, figsize=(15, 10))

ax = axes[0, 0]
for label in order:
    v = median_curves[label]
    t = np.arange(1000, len(v) + 1000)
    stride = max(1, len(v) // 2000)
    ax.plot(t[::stride], v[::stride], lw=1.5, label=label, color=line_colors[label],
            ls="-" if results[label].family == "model-based" else "--")
plotting.optimum_line(ax, v_star)
ax.set(xscale="log", xlabel="real environment steps (log scale)", ylabel="velocity (median trailing 1000-step mean)",
       title="A · Learning curves")
ax.legend(fontsize=7, loc="upper left")

ax = axes[0, 1]
for k, label in enumerate(order):
    s = results[label]
    ax.bar(k, np.median(s.max_v), color=colors[s.family], alpha=0.75)
    ax.plot(k + np.linspace(-0.3, 0.3, len(s.max_v)), s.max_v, "k.", ms=4)
plotting.optimum_line(ax, v_star)
ax.set_xticks(range(len(order)), tick_labels, fontsize=7)
ax.set(ylabel="max_v", ylim=(0, 1.1), title="B · Peak velocity (bars: median; dots: seeds)")
ax.legend(loc="upper left", fontsize=8)

ax = axes[1, 0]
never = 2e6
for k, label in enumerate(order):
    s = results[label]
    ts = metrics.steps_or_never(s.t85, int(never) - 1)  # a run that never got there: a dot at the top
    median = s.t85_median if s.t85_median is not None else never
    ax.bar(k, median, color=colors[s.family], alpha=0.75 if s.t85_median else 0.15)
    ax.plot(k + np.linspace(-0.3, 0.3, len(ts)), ts, "k.", ms=4)
    if s.t85_median is None:
        ax.text(k, never * 1.15, "never", ha="center", fontsize=8)
ax.set_yscale("log")
ax.set_xticks(range(len(order)), tick_labels, fontsize=7)
ax.set(ylabel="t85: real steps to 85 % of v* (log)", ylim=(1e3, 5e6), title="C · Sample efficiency (dots at the top: never)")

ax = axes[1, 1]
for label in order:
    pct = 100 * median_curves[label] / v_star
    best_so_far = np.maximum.accumulate(pct)
    t = np.arange(1000, len(pct) + 1000)
    stride = max(1, len(pct) // 2000)
    ax.plot(t[::stride], best_so_far[::stride], lw=1.5, label=label, color=line_colors[label],
            ls="-" if results[label].family == "model-based" else "--")
ax.axhline(100, color=plotting.OPTIMUM_COLOR, ls="--")
ax.axhline(85, color="gray", ls=":", label="85 % of v*")
ax.set(xscale="log", xlabel="real environment steps (log scale)", ylabel="best % of v* so far (median over seeds)",
       title="D · Percent of optimum against experience")
ax.legend(fontsize=7, loc="upper left")
fig.suptitle("The full arc: model-free against model-based on the crawler", fontsize=14, fontweight="bold")
fig.tight_layout()
plotting.save(fig, "full_arc.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Reading the arc
#
# The model-free agents at 100k steps stay below half of v\*, except for the long ε-greedy run,
# which needs a million steps. The model-based agents get close to v\* with a tenth of the experience.
# But the medians hide something the study's three seeds could not show.

# %% slideshow={"slide_type": "subslide"}
def crawling_share(label, threshold=0.8):
    return np.mean(results[label].max_v > threshold * v_star)


dyna, dyna_plus, ps, rmax = (results[m.label] for m in experiments.FULL_ARC[3:7])
median_steps = lambda t: "never, on most seeds" if t is None else f"{t:,} steps"  # noqa: E731
# which of prioritized sweeping and Dyna-Q reaches 85 % first: the 90 % bootstrap interval of the difference of their
# median t85 (a run that never gets there counted as one step after the budget)
first_gap = stats.bootstrap_groups([metrics.steps_or_never(ps.t85, ps.budget), metrics.steps_or_never(dyna.t85, dyna.budget)],
                                   lambda a, b: np.median(a) - np.median(b))
order = ("prioritized sweeping first" if first_gap[2] < 0 else "Dyna-Q first" if first_gap[1] > 0 else
         "either first: the seeds do not settle which")
display(Markdown(
    f"* **Dyna-Q** reaches 80 % of v\\* on **{crawling_share(dyna.label):.0%}** of seeds; the rest stall at "
    f"{np.sort(dyna.max_v)[:3].round(3).tolist()}. Planning from the model spreads Q-values quickly, but the agent still "
    f"explores ε-greedily, so some seeds commit to a poor stroke before they have seen the good one, just like Q-learning.\n"
    + (f"* **Dyna-Q+** (κ = 1e-3) is *not* better: {crawling_share(dyna_plus.label):.0%} of seeds crawl. Its bonus grows like "
       f"κ√τ for every pair left alone, and after 30,000 steps that is large enough to keep pulling the agent away from the gait.\n"
       if crawling_share(dyna_plus.label) <= crawling_share(dyna.label) else
       f"* **Dyna-Q+** (κ = 1e-3) crawls on {crawling_share(dyna_plus.label):.0%} of seeds, more often than Dyna-Q on "
       f"these seeds; with 10 bimodal seeds the two are hard to tell apart (the intervals of C14.1 and C14.2).\n")
    + f"* **Prioritized sweeping** propagates values along predecessors instead of at random. It reaches 80 % of v\\* "
    f"on {crawling_share(ps.label):.0%} of seeds, and 85 % after a median of {median_steps(ps.t85_median)} (Dyna-Q: "
    f"{median_steps(dyna.t85_median)}); the 90 % interval of the difference, {first_gap[1]:+,.0f} to {first_gap[2]:+,.0f} "
    f"steps on {len(ps.t85)} seeds each, puts {order}.\n"
    f"* **R-MAX** reaches 80 % of v\\* on **{crawling_share(rmax.label):.0%}** of seeds and 85 % after a median of "
    f"{rmax.t85_median:,} steps. Its worst seed peaks at {rmax.max_v.min():.3f}: R_max = 1 makes optimism short-sighted "
    f"(act 13), so a run can settle for a gait that is almost optimal."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. R-MAX's model against the true one
#
# R-MAX with m = 1 records, for every pair it tries, the next state and reward of its first visit.
# Compare that with the tables `CrawlerMDP` was compiled from:

# %% slideshow={"slide_type": "subslide"}
rmax_runs = runs[rmax.label]
mismatches = [agents.model_mismatches(rmax_runs, mdp, k) for k in range(len(SEEDS))]
known_pairs = rmax_runs.model["known"].sum(axis=(1, 2))
display(Markdown(
    f"Across {len(SEEDS)} seeds R-MAX knows between {known_pairs.min():,} and {known_pairs.max():,} of the "
    f"{mdp.n_states * 4:,} pairs after 10,000 steps, and its model disagrees with the true tables on "
    f"**{sum(mismatches)}** of them. It learned exactly the world that act 11's dynamic programming was given."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. What each knob does
#
# **R-MAX's R_max.** Optimism is only as strong as R_max. Below the largest real reward it can be
# fooled into settling early; above it, R-MAX must try everything it can reach before it trusts a
# plan.

# %% slideshow={"slide_type": "subslide"}
optimistic_rewards = [0.25, 0.5, 1.0, 1.5, 2.1, 4.0]
sweep = {r: agents.r_max(mdp, 10_000, seeds=seeds(5), optimistic_reward=r, m=1, sweeps=20, progress=True) for r in optimistic_rewards}
rows = ["| R_max | max_v: median [min–max] | t85 (seeds reaching) | pairs known (median) |", "| ---: | --- | --- | ---: |"]
for r, result in sweep.items():
    mv = metrics.max_velocity(result.rewards)
    t = metrics.steps_to_fraction(result.rewards, v_star)
    reached = [x for x in t if x is not None]
    rows.append(f"| {r:g} | {np.median(mv):.3f} [{mv.min():.3f}–{mv.max():.3f}] | "
                f"{(f'{int(np.median(reached)):,}' if reached else 'never')} ({len(reached)}/5) | {int(np.median(result.model['known'].sum(axis=(1, 2)))):,} |")
display(Markdown("\n".join(rows) + f"\n\nThe largest one-step reward of the crawler is {mdp.R.max():.3f}."))

# %% [markdown] slideshow={"slide_type": "subslide"}
# Two ways to fail, on either side of R_max = 1. Too little optimism (R_max ≤ 0.5): the known
# world soon looks better than any unknown pair, and R-MAX settles on the first decent stroke. Too
# much (R_max ≥ 1.5): R-MAX learns almost every pair, as the theory wants, yet still does not crawl.
# The model is not the problem. The *planning* is. R-MAX starts from V = R_max/(1 − γ) everywhere and
# runs K = 20 sweeps only when a pair becomes known, and each sweep can shrink an over-estimate by at
# most a factor γ = 0.99. Starting from 4/(1 − 0.99) = 400 (R_max = 4), 20 sweeps per discovery do
# not bring the values down to v\*/(1 − γ), what the optimal gait is worth, and after the last discovery no sweeps run at
# all. We check this directly: take each run's final learned model, measure the Bellman residual of
# the values R-MAX acted on, and then solve the same model to convergence.

# %% slideshow={"slide_type": "subslide"}
rows = ["| R_max | Bellman residual of R-MAX's final V | velocity of the converged plan on its model (median) |", "| ---: | ---: | ---: |"]
converged, residual = {}, {}
for r, result in sweep.items():
    residuals, velocities = [], []
    for k in range(5):
        model = agents.optimistic_model(result, k)
        V = np.r_[result.model["V"][k], r / (1 - 0.99)]
        residuals.append(np.abs((model.R + 0.99 * V[model.T]).max(axis=1) - V).max())
        plan = planning.value_iteration(model, gamma=0.99, tol=1e-8).policy
        cycle = planning.limit_cycle(model, plan, start=int(result.model["states"][k][-1]))
        velocities.append(cycle.mean_reward if cycle.states.max() < mdp.n_states else float("nan"))
    converged[r] = np.nanmedian(velocities) if np.isfinite(velocities).any() else float("nan")  # NaN: no run's plan has a gait
    residual[r] = np.median(residuals)
    rows.append(f"| {r:g} | {residual[r]:.3g} | {converged[r]:.3f} |")
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
# a converged plan that heads for a still-unknown pair has no gait on the model (NaN): those R_max are named apart
solved = [r for r in (1.5, 2.1, 4.0) if np.isfinite(converged[r])]
unsolved = [r for r in (1.5, 2.1, 4.0) if not np.isfinite(converged[r])]
display(Markdown(
    f"With R_max ≥ 1.5 the values R-MAX acted on are far from consistent with its own model: median Bellman residuals of "
    f"{min(residual[r] for r in (1.5, 2.1, 4.0)):.1f}–{max(residual[r] for r in (1.5, 2.1, 4.0)):.1f}, against "
    f"{residual[1.0]:.2f} at R_max = 1 and one-step rewards of at most {mdp.R.max():.2f}. "
    "Solved to convergence, the same learned model yields a gait at "
    + ", ".join(f"{converged[r]:.3f} (R_max = {r:g})" for r in solved) + f" against v\\* = {v_star:.3f}"
    + (f"; at R_max = {', '.join(f'{r:g}' for r in unsolved)} the converged optimistic plan of every run heads for a "
       "pair still unknown, so it has no gait on the model" if unsolved else "")
    + ": the agent had learned the world and simply had not finished thinking about it. R_max = 1 works with K = 20 because "
    f"V_max = {1.0 / (1 - 0.99):.0f} is already close to what the optimal gait is worth, {v_star / (1 - 0.99):.1f}. So R-MAX does have exploration hyperparameters: "
    f"R_max, and the planning effort K that must match it."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Dyna's n.** The number of planning updates per real step: n = 0 is Q-learning. And Dyna-Q+'s
# κ, the weight of the staleness bonus.

# %% slideshow={"slide_type": "subslide"}
n_values = [0, 5, 10, 25, 50, 100]
dyna_sweep = {n: metrics.max_velocity(agents.dyna_q(mdp, 30_000, seeds=SEEDS, n_planning=n, **experiments.RECIPE).rewards)
              for n in n_values}
kappa_values = [0.0, 1e-4, 1e-3, 1e-2]
kappa_sweep = {k: metrics.max_velocity(agents.dyna_q(mdp, 30_000, seeds=SEEDS, n_planning=50, kappa=k,
                                                     **experiments.RECIPE).rewards) for k in kappa_values}
fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
for ax, sweep_values, xlabel in [(axes[0], dyna_sweep, "planning updates per real step n"),
                                 (axes[1], kappa_sweep, "Dyna-Q+ bonus κ (n = 50)")]:
    keys = list(sweep_values)
    ax.boxplot([sweep_values[k] for k in keys], tick_labels=[f"{k:g}" for k in keys])
    plotting.optimum_line(ax, v_star)
    ax.set(xlabel=xlabel, ylabel="max_v over 10 seeds (30k real steps)")
    ax.legend(loc="lower right", fontsize=8)
axes[0].set_title("Dyna-Q: more planning per step")
axes[1].set_title("Dyna-Q+: a bigger staleness bonus")
fig.tight_layout()
plt.show()

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"Without planning (n = 0) the median peak after 30k steps is {np.median(dyna_sweep[0]):.3f}; with n = 50 it is "
    f"{np.median(dyna_sweep[50]):.3f}, with n = 100 {np.median(dyna_sweep[100]):.3f}. The staleness bonus hurts as it grows: "
    f"median {np.median(kappa_sweep[0.0]):.3f} at κ = 0, {np.median(kappa_sweep[1e-3]):.3f} at κ = 1e-3, "
    f"{np.median(kappa_sweep[1e-2]):.3f} at κ = 1e-2. The crawler never changes, so a bonus for pairs that *might have* changed "
    f"is pure distraction here. Dyna-Q+ was designed for changing environments (Sutton & Barto's shortcut maze)."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"Model-based agents reach near v* in a tenth of the experience: R-MAX's t85 is {rmax.t85_median:,} steps, "
    f"ε-greedy's, with a million steps, {results[experiments.LONG_EPSILON_GREEDY.label].t85_median:,}.",
    f"Dyna-Q and prioritized sweeping are bimodal over 10 seeds: {crawling_share(dyna.label):.0%} and "
    f"{crawling_share(ps.label):.0%} of seeds reach 80 % of v*.",
    f"R-MAX's model matches the true tables on every pair it knows ({sum(mismatches)} mismatches over {len(SEEDS)} seeds).",
    f"R_max is an exploration knob: at R_max = 4 R-MAX learns almost every pair and peaks at {np.median(metrics.max_velocity(sweep[4.0].rewards)):.3f}.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% [markdown] slideshow={"slide_type": "subslide"}
# "R-MAX reaches the optimum on every seed" is a claim about a failure rate, and ten seeds cannot
# bound a failure rate: 50 more seeds first (R-MAX's 10,000 steps are cheap), then an exact binomial
# interval for the share of seeds that fall short.

# %% slideshow={"slide_type": "-"}
more_rmax = [experiments.FULL_ARC[6].run(mdp, seeds(25, start=100), progress=True)]  # seeds 100–124

# %% slideshow={"slide_type": "-"}
more_rmax.append(experiments.FULL_ARC[6].run(mdp, seeds(25, start=125), progress=True))  # seeds 125–149
rmax_more = np.concatenate([metrics.max_velocity(r.rewards) for r in more_rmax])
fixed_decay_budget = 1_000_000  # the study's 1M run: the 100k run's schedule (ε at 0.05 from step 60,000), run on
fixed_decay = agents.q_learning(mdp, budget=fixed_decay_budget, seeds=SEEDS, eps_decay=60_000, progress=True,
                                **experiments.RECIPE)

# %% slideshow={"slide_type": "subslide"}
SETUP = ("the line-up of crawlerlib.experiments: α = 0.5, γ = 0.99, ε 1 → 0.05 over 60 %; Dyna and prioritized sweeping "
         "30k steps, R-MAX 10k, ε-greedy 100k and 1M; 10 seeds; medians with a 90 % bootstrap interval, a seed that never "
         "reaches 85 % counted as after the budget")
check = ClaimCheck(act=14, title="The full arc")
DYNA_QUOTE = {"C14.1": "Dyna-Q n = 50 | 30 k | 0.865 | 97 % | 23 460",
              "C14.2": "Dyna-Q+ n = 50, κ = 1e-3 | 30 k | 0.868 | 97 % | 23 323"}
from crawlerlib.course.evidence import act14 as act14_evidence  # noqa: E402

more_dyna = evidence.load("dyna_more_seeds")  # more seeds of each Dyna agent, computed in the build (evidence/act14.py)
for key, method in zip(act14_evidence.DYNA_SETTINGS, experiments.FULL_ARC[3:5]):  # the build ran this line-up's agents
    assert act14_evidence.DYNA_SETTINGS[key] == method.kwargs and act14_evidence.BUDGET == method.budget
    more_dyna[method.label] = more_dyna[key]
dyna_v = {s.label: np.concatenate([s.max_v, more_dyna[s.label]["max_v"]]) for s in (dyna, dyna_plus)}
dyna_t85 = {s.label: metrics.steps_or_never(list(s.t85) + more_dyna[s.label]["t85"], s.budget) for s in (dyna, dyna_plus)}
n_dyna = len(dyna_v[dyna.label])
DYNA_SEEDS = f"{n_dyna} seeds (the line-up's {len(dyna.max_v)} and {n_dyna - len(dyna.max_v)} from the build)"


def modes(v):
    """The medians of the crawling mode (seeds at 80 % of v* or more) and of the stalled one."""
    crawls = v >= 0.8 * v_star
    return tuple(float(np.median(v[side])) if side.any() else float("nan") for side in (crawls, ~crawls))


for claim_id, s, reported_v, reported_t in [("C14.1", dyna, 0.865, 23_460), ("C14.2", dyna_plus, 0.868, 23_323)]:
    check.add(claim_id, f"{s.label}: max_v {reported_v}, t85 {reported_t:,}", f"{reported_v} / {reported_t:,}",
              [claims.near(f"max_v ({len(dyna_v[s.label])} seeds)", dyna_v[s.label], reported_v, rel=0.05),
               claims.near("t85", dyna_t85[s.label], reported_t, rel=0.25)],
              setup=SETUP.replace("10 seeds", DYNA_SEEDS),
              measured=f"{np.median(dyna_v[s.label]):.3f} / {int(np.median(dyna_t85[s.label])):,} (medians of {n_dyna})",
              note=f"bimodal: {np.mean(dyna_v[s.label] > 0.8 * v_star):.0%} of {n_dyna} seeds reach 80 % of v*",
              quote=DYNA_QUOTE[claim_id].replace(" | ", ", ") + " (the study's table: budget, max_v, % of DP optimum, t85)",
              settle=f"the agent is bimodal (a share of seeds crawls near {modes(dyna_v[s.label])[0]:.2f}, the rest stall "
                     f"near {modes(dyna_v[s.label])[1]:.2f}), so its median lies in whichever mode holds the majority of "
                     "seeds: deciding it needs the crawling share's interval clear of 50 %, a few hundred seeds")
# and 150 more from the build (seeds 150-299, evidence "rmax_more_seeds"): a failure rate near 0.1 needs about 200
# seeds for its exact interval to clear the bound below with the margin
assert act14_evidence.RMAX_SETTINGS == experiments.FULL_ARC[6].kwargs and act14_evidence.RMAX_BUDGET == rmax.budget
more_rmax_build = evidence.load("rmax_more_seeds")
rmax_all = np.concatenate([rmax.max_v, rmax_more, more_rmax_build["max_v"]])
rmax_t85_all = (list(rmax.t85) + [t for r in more_rmax for t in metrics.steps_to_fraction(r.rewards, v_star)]
                + more_rmax_build["t85"])
# "all three seeds reach 0.901": a failure rate. Three successes in three are the likely outcome (chance ≥ 1/2) only when
# the failure rate is at most 1 − 0.5^(1/3) ≈ 0.21, so that is the band the study's observation supports
FAIL_RATE = 1 - 0.5 ** (1 / 3)
check.add("C14.3", "R-MAX 0.901 on every seed, t85 7,595", "0.901 every seed / 7,595",
          [claims.at_most(f"share of {len(rmax_all)} seeds whose max_v < 0.897", stats.proportion(rmax_all < 0.995 * 0.901),
                          FAIL_RATE, f"≤ {FAIL_RATE:.2f} (3 of 3 seeds the likely outcome)"),
           claims.near(f"t85 ({len(rmax_t85_all)} seeds)", metrics.steps_or_never(rmax_t85_all, rmax.budget), 7_595, rel=0.25)],
          setup=SETUP + "; this is the tuned R-MAX (R_max = 1, below the largest reward: no PAC guarantee, act 13); "
                        f"{len(rmax_all)} seeds (the line-up's {len(rmax.max_v)}, {len(rmax_more)} more on this page and "
                        f"{len(more_rmax_build['max_v'])} from the build)",
          measured=f"median {np.median(rmax.max_v):.3f}, {np.sum(rmax_all > 0.995 * 0.901)}/{len(rmax_all)} seeds ≥ 0.897 / "
                   f"t85 median {int(np.median(metrics.steps_or_never(rmax_t85_all, rmax.budget))):,} over {len(rmax_t85_all)} seeds",
          note="0.901 is the 1000-step window's excess over v* = 0.8935 (act 11), not more than optimal",
          quote="All three seeds reach max_v = 0.901 … R-MAX reaches 85 % of the DP optimum in a median of "
                "**7,595 environment steps**.")
check.by_construction("C14.4", "zero model mismatches", "0", f"{sum(mismatches)} over {len(SEEDS)} seeds",
                      holds=sum(mismatches) == 0,
                      setup="R-MAX with m = 1 records one visit per pair; the crawler's tables are deterministic (act 11)",
                      quote="comparing to the offline DP oracle's `T` on shared (s, a) pairs, the number of mismatches is "
                            "**zero**.")
eps = results[experiments.FULL_ARC[0].label]
# ε-greedy stalls near 0.07 on about one seed in five (act 10): the rows that read its median (C14.6, C1.2) use the
# line-up's 10 seeds and 30 more from the build (evidence "eps_greedy_more_seeds", the line-up's recipe and budget)
from crawlerlib.course.evidence import act12 as act12_evidence  # noqa: E402

assert experiments.FULL_ARC[0].kwargs == act12_evidence.EPS_RECIPE and act12_evidence.EPS_RUNS["100k"] == dict(budget=eps.budget)
more_eps = evidence.load("eps_greedy_more_seeds")
eps_v = np.concatenate([eps.max_v, more_eps["max_v_100k"]])
count_s, ucb_s = (results[m.label] for m in experiments.FULL_ARC[1:3])
long_eps = results[experiments.LONG_EPSILON_GREEDY.label]
fixed_t85 = metrics.steps_to_fraction(fixed_decay.rewards, v_star)
never_part = lambda label, t85, budget: claims.at_least(label, metrics.steps_or_never(t85, budget), budget + 1,  # noqa: E731
                                                          "after the budget (never)")
check.add("C14.5", "ε-greedy (100k and 1M), count bonus and UCB1 never reach 85 %", "never",
          [never_part("ε-greedy t85 at 100k (median; never = after the budget)", eps.t85, eps.budget),
           never_part("ε-greedy t85 at 1M, the 100k run's decay (median)", fixed_t85, fixed_decay_budget),
           never_part("count bonus t85 at 100k (median)", count_s.t85, count_s.budget),
           never_part("UCB1 t85 at 100k (median)", ucb_s.t85, ucb_s.budget)],
          setup=SETUP + "; the study's 1M run is read as its 100k run's schedule (ε reaches 0.05 at step 60,000) run on "
                        "(its 0.418 is that run's, act 12); the scaled schedule is C14.5c",
          measured=f"100k: {t85_text(eps)}; 1M, 100k decay: {sum(t is not None for t in fixed_t85)}/{len(SEEDS)} seeds reach; "
                   f"count: {t85_text(count_s)}; UCB1: {t85_text(ucb_s)}",
          quote="Vanilla Q-learning at 1,000,000 steps — 130× more environment interaction — never gets there. … ε-greedy / "
                "count / UCB at \"never\"")
check.add("C14.5c", "(the course's) with the ε schedule scaled to 1M steps, ε-greedy does reach 85 %", "—",
          claims.at_most("ε-greedy t85 at 1M, decay scaled (median)", metrics.steps_or_never(long_eps.t85, long_eps.budget),
                         long_eps.budget, "within the budget"),
          setup=SETUP + "; ε decays over 60 % of the 1M run", measured=f"1M, decay scaled: {t85_text(long_eps)}",
          course_reading=True)
gap_closed = stats.bootstrap_groups([dyna_v[dyna.label], eps_v],
                                    lambda d, e: (np.median(d) - np.median(e)) / (v_star - np.median(e)))
gap_if = [(m - np.median(eps_v)) / (v_star - np.median(eps_v)) for m in modes(dyna_v[dyna.label])]  # crawl, stall
check.add("C14.6", "Dyna-Q closes 84 % of the gap between ε-greedy and the optimum", "84 %",
          claims.near("(Dyna-Q − ε-greedy) / (v* − ε-greedy), medians", gap_closed, 0.84, tol=0.1),
          setup=SETUP + f"; Dyna-Q on {DYNA_SEEDS} (30k steps), ε-greedy on {len(eps_v)} (100k; {len(eps.max_v)} of the line-up, "
                        "the rest from the build); the study's 84 % read as ±10 points",
          measured=f"{gap_closed[0]:.0%} [{gap_closed[1]:.0%}, {gap_closed[2]:.0%}]",
          quote="**One: Dyna-Q alone — bare model + planning, no exploration trick — closes 84 % of the gap.**",
          settle=f"Dyna-Q's median sits in whichever of its two modes holds most seeds (C14.1): the gap it closes is "
                 f"{gap_if[0]:.0%} if most crawl and {gap_if[1]:.0%} if most stall; deciding it needs the crawling share "
                 "clear of 50 %")
plus_gain = stats.bootstrap_groups([dyna_v[dyna_plus.label], dyna_v[dyna.label]],
                                   lambda p, d: 100 * (np.median(p) - np.median(d)) / v_star)
check.add("C14.7", "the staleness bonus of Dyna-Q+ adds half a percentage point", "+0.5 points",
          claims.near("Dyna-Q+ − Dyna-Q, median % of v*", plus_gain, 0.5, tol=1.0),
          setup=SETUP + f"; both on {DYNA_SEEDS} (30k steps, n = 50; κ = 1e-3); half a point read as −0.5 … +1.5 points",
          measured=f"{plus_gain[0]:+.1f} points [{plus_gain[1]:+.1f}, {plus_gain[2]:+.1f}]",
          quote="The staleness bonus in Dyna-Q+ adds another half a percentage point.",
          settle="both agents are bimodal (C14.1, C14.2): the difference of their medians swings by tens of points with the "
                 "seeds; a difference of crawling peaks (seeds above 80 % of v*) on a few hundred seeds would decide it")
rmax_full = metrics.steps_to_fraction(runs[rmax.label].rewards, v_star, fraction=0.99)
q_moving = metrics.steps_to_fraction(runs[eps.label].rewards, v_star, fraction=0.10) + more_eps["t10"]  # 40 seeds
check.add("C1.2", "R-MAX reaches 100 % in fewer steps than Q-learning needs to start moving (from act 1)",
          "R-MAX < Q-learning's start",
          claims.at_least("Q-learning's first step at 10 % of v* − R-MAX's first step at 99 % (medians)",
                          stats.bootstrap_groups([metrics.steps_or_never(q_moving, eps.budget), metrics.steps_or_never(rmax_full, rmax.budget)],
                                                  lambda a, b: np.median(a) - np.median(b)), 0.0, "≥ 0"),
          setup=SETUP + f"; 99 % of v* stands for the study's 100 %; the tuned R-MAX; ε-greedy on {len(q_moving)} seeds "
                        "(the line-up's and the build's)",
          measured=f"R-MAX reaches 99 % of v* after {int(np.median(metrics.steps_or_never(rmax_full, rmax.budget))):,} steps "
                   f"({sum(t is not None for t in rmax_full)}/{len(SEEDS)} seeds); ε-greedy first reaches 10 % of v* after "
                   f"{int(np.median(metrics.steps_or_never(q_moving, eps.budget))):,} (medians)",
          quote="close the gap to **100 %** in fewer environment steps than vanilla Q-learning needed to start moving.")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C14.1": "inconclusive", "C14.2": "inconclusive", "C14.3": "holds", "C14.4": BY_CONSTRUCTION, "C14.5": "holds", "C14.5c": "holds", "C14.6": "inconclusive", "C14.7": "inconclusive", "C1.2": "holds"})
assert np.median(rmax.max_v) > v_star and rmax.t85_median < 10_000                  # R-MAX: optimal and fast
assert np.sum(rmax.max_v > 0.99 * v_star) >= 8
assert eps.t85_median is None and long_eps.t85_median is not None                    # ε-greedy: only with 1M steps
assert long_eps.t85_median > 20 * rmax.t85_median                                    # ... and at 20× R-MAX's cost
assert np.sum(dyna.max_v > 1.5 * eps.max_v.max()) >= 4                               # planning beats Q-learning...
assert np.median(dyna_sweep[50]) > 2 * np.median(dyna_sweep[0])                      # ... because of the planning
assert np.median(kappa_sweep[1e-2]) < np.median(kappa_sweep[0.0])                    # the staleness bonus hurts here
assert ps.t85_median is not None                                                      # prioritized sweeping gets there
r_low, r_high = (np.median(metrics.max_velocity(sweep[r].rewards)) for r in (0.25, 4.0))
assert r_low < 0.9 * v_star                                                          # too little optimism settles early
assert r_high < 0.5 * v_star and solved and min(converged[r] for r in solved) > 0.99 * v_star  # too much: right model,
#                                                                                    unfinished plan
assert residual[4.0] > 10 * residual[1.0]

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Prioritized sweeping has a threshold θ below which Bellman errors are not queued (`theta=`). Try
# θ = 0.1 and θ = 1e-6 with n = 10. Which one spends its planning budget better?
