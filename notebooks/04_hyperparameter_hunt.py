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
# # Act 4 · The hyperparameter hunt
#
# Act 3 showed that the length of the ε schedule decides whether Q-learning crawls at all. The
# study's next move is the obvious one: sweep it. It varies the decay length at a 50,000-step budget
# and reports an inverted U with its optimum near 26,000 steps. It then repeats the sweep at other
# budgets and finds the optimum scaling like decay\* ≈ 0.6·B.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# > **New words in this act:**
# > * **sweep**: the same agent trained on a grid of one setting, every point on the same seeds;
# > * **seed-averaged optimum**: the grid point with the best mean over seeds, not the luckiest run;
# > * **inverted U**: a score that rises and then falls along a setting: an optimum inside the grid;
# > * **decay\***: the ε decay length that maximises the score at a given budget;
# > * **scaling law**: how decay\* changes with the budget B (the study's: decay\* ≈ k·B).
#
# **You will learn**
#
# * how to run a sweep properly: every configuration on the same seeds, the optimum of the
#   *seed-averaged* objective, and a bootstrap for how sure we are of it;
# * why a sweep's grid must reach past its optimum before the optimum means anything;
# * how to read an optimum's scaling with the budget.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, elementary, hpo, planning, plotting, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import FAILS, PARTLY, ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
RECIPE = dict(alpha=0.5, gamma=0.95)  # the study's first recipe, acts 3 to 8
SEEDS = seeds(10)


def stored_sweep(configs, data):
    """A sweep the build computed (crawlerlib.course.evidence.act04), as hpo.sweep would have returned it."""
    nan = np.full(np.shape(data["mean_v"]), np.nan)
    return hpo.SweepResult(configs, np.array(data["seeds"]), np.array(data["max_v"]), np.array(data["mean_v"]), nan, nan)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise, before the sweeps
#
# **Exercise 4.1: an optimum you can trust.** `scores[i, j]` is the max_v of configuration i (ε decay
# `decays[i]`) on seed j. Return the decay with the best *seed-averaged* score, the rule this act's
# sweeps follow. The check's sweep has one lucky seed, to see whether it fools you.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def best_decay(decays, scores):
    """The decay whose mean score over seeds is highest."""
    # BEGIN SOLUTION
    return decays[int(np.argmax(np.asarray(scores).mean(axis=1)))]
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("4.1", best_decay)
# exercises.hint("4.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("4.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The study's sweep at 50,000 steps
#
# The objective is the mean velocity over the whole run (the distance crawled divided by the
# budget, the study's "cumulative reward"); we also keep the peak max_v. The study's grid is
# {500, 2k, 5k, 15k, 30k, 60k}; we add points beyond it, because an optimum at the edge of a grid
# is not an optimum.

# %% slideshow={"slide_type": "subslide"}
study_grid = [500, 2_000, 5_000, 15_000, 30_000, 60_000]
grid = sorted(study_grid + [22_000, 40_000, 50_000, 75_000, 100_000, 150_000])
sweep_50k = hpo.sweep(mdp, [dict(budget=50_000, eps_decay=d, **RECIPE) for d in grid], SEEDS, v_star=v_star)
best_50k = hpo.best_config(sweep_50k, key="eps_decay", metric="mean_v")
study_sweep = hpo.sweep(mdp, [dict(budget=50_000, eps_decay=d, **RECIPE) for d in study_grid], SEEDS, v_star=v_star)
best_study = grid.index(study_grid[hpo.best_config(study_sweep, key="eps_decay", metric="mean_v").index])  # the same runs

rows = ["| ε decay | mean_v (mean of 10) | max_v (median) | seeds crawling (max_v > 0.3) |", "| ---: | ---: | ---: | ---: |"]
for k, d in enumerate(grid):
    mark = " ★" if k == best_50k.index else ""
    rows.append(f"| {d:,}{mark} | {sweep_50k.mean_v[k].mean():.4f} | {np.median(sweep_50k.max_v[k]):.3f} | "
                f"{np.sum(sweep_50k.max_v[k] > 0.3)} / {len(SEEDS)} |")
display(Markdown("\n".join(rows)))
display(Markdown(
    f"On the study's own grid the best decay is **{grid[best_study]:,}**, its largest value. On the wider grid the "
    f"seed-averaged optimum is **{grid[best_50k.index]:,}** steps (90 % bootstrap interval over seeds "
    f"{best_50k.ci[0]:,.0f}–{best_50k.ci[1]:,.0f}), longer than the budget itself: at 50,000 steps this recipe does "
    f"best when ε never reaches its floor."
))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(8, 4.5))
for j in range(len(SEEDS)):
    ax.plot(grid, sweep_50k.mean_v[:, j], ".", color="#1f77b4", alpha=0.35, ms=6)
ax.plot(grid, sweep_50k.mean_v.mean(axis=1), "o-", color="#1f77b4", label="mean over 10 seeds (dots: seeds)")
ax.axvline(grid[best_50k.index], color="#d62728", ls="--", label=f"optimum {grid[best_50k.index]:,}")
ax.axvspan(*best_50k.ci, color="#d62728", alpha=0.1, label="90 % bootstrap interval")
ax.axvline(26_000, color="gray", ls=":", label="study: optimum ≈ 26,000")
ax.axvline(50_000, color="k", lw=0.8, alpha=0.5)
ax.annotate("decay = budget", (50_000, ax.get_ylim()[1] * 0.9), xytext=(4, 0), textcoords="offset points", fontsize=8)
ax.set(xscale="log", xlabel="ε decay length (steps, log scale)", ylabel="mean velocity over the run (distance / step)",
       title="Budget 50,000: α = 0.5, γ = 0.95, ε 1 → 0.05 linearly")
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
plotting.save(fig, "schedule_sweep.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **A finer look at the top.** The best point of a grid only says the optimum lies between its two
# neighbours: here that is a factor of about 2 either way, too coarse to tell 26,000 from the budget. So the
# build sweeps the top of the U again on twelve decays from 20,000 to 120,000, each ×1.18 from the next,
# with twice the seeds (20), and we bootstrap the optimum over them.

# %% slideshow={"slide_type": "subslide"}
fine_data = evidence.load("act4_fine_sweep")  # computed by the build (python scripts/evidence.py), else here
fine_grid = fine_data["grid"]
fine = stored_sweep([dict(budget=50_000, eps_decay=d, **RECIPE) for d in fine_grid], fine_data)
best_fine = hpo.best_config(fine, key="eps_decay", metric="mean_v")
fine_optimum = stats.grid_optimum(fine_grid, best_fine.index, best_fine.ci)
display(Markdown(
    f"On the finer grid the seed-averaged optimum is **{fine_grid[best_fine.index]:,}** steps (mean_v "
    f"{best_fine.value:.4f} over {len(fine.seeds)} seeds); with its bootstrap interval widened to its neighbours it lies between "
    f"**{fine_optimum[1]:,.0f}** and **{fine_optimum[2]:,.0f}**. At 26,000 the mean velocity is "
    f"{np.interp(np.log(26_000), np.log(fine_grid), fine.mean_v.mean(axis=1)):.4f} (interpolated), "
    f"{np.interp(np.log(26_000), np.log(fine_grid), fine.mean_v.mean(axis=1)) / best_fine.value:.0%} of the optimum's."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Does the optimum scale with the budget?
#
# We repeat the sweep at 30k, 60k and 120k steps, on a grid of decays proportional to each budget
# (from 0.1·B to 3·B), and bootstrap the optimum over seeds. Sixty seeds here: with ten, or even twenty, the
# optimum of a budget often moves by a grid step when the seeds are resampled, and the spread of decay\*/B with
# it. The build runs these sweeps (2,400 runs) and the cell reads them back.
#
# **Exercise 4.2: predict, then look.** At 50,000 steps the optimal decay came out longer than the budget
# (section 1). If decay\* were a fixed share of the budget (the study's decay\* ≈ k·B), that share would be
# the same at 120,000 steps. Before you look at the table below, predict decay\*/B at B = 120,000 and return
# it from `predicted_ratio()`. The check compares it with the sweep and explains the gap.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_ratio():
    """Your prediction of decay*/B at a budget of 120,000 steps."""
    # BEGIN SOLUTION
    return 65_000 / 120_000  # the optimum is an amount of exploration (about 60–70k steps here), not a share of the run
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("4.2", predicted_ratio)
# exercises.hint("4.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("4.2").passed  # the instructor edition's prediction is within the check's tolerance

# %% slideshow={"slide_type": "subslide"}
scaling_data = evidence.load("act4_scaling")  # computed by the build, else here
budgets, fractions = scaling_data["budgets"], np.array(scaling_data["fractions"])
scaling = {B: stored_sweep([dict(budget=B, eps_decay=int(f * B), **RECIPE) for f in fractions],
                           scaling_data[str(B)] | {"seeds": scaling_data["seeds"]}) for B in budgets}
optima = {B: hpo.best_config(r, key="eps_decay", metric="mean_v") for B, r in scaling.items()}
decay_star = np.array([fractions[optima[B].index] * B for B in budgets])
replicates = np.array([fractions[hpo.bootstrap_winners(scaling[B], n_boot=500, seed=1)] * B for B in budgets]).T
k_fit = np.sum(np.array(budgets) * decay_star) / np.sum(np.array(budgets) ** 2)  # least squares through the origin
k_boot = (replicates * np.array(budgets)).sum(axis=1) / np.sum(np.array(budgets) ** 2)  # the least-squares k per replicate
k_ci = np.quantile(k_boot, [0.05, 0.95])
rows = ["| budget B | decay* | decay*/B | 90 % interval of decay*/B |", "| ---: | ---: | ---: | --- |"]
for B, d in zip(budgets, decay_star):
    lo, hi = optima[B].ci
    rows.append(f"| {B:,} | {d:,.0f} | {d / B:.2f} | {lo / B:.2f}–{hi / B:.2f} |")
display(Markdown("\n".join(rows) + f"\n\nFit decay* = k·B: **k = {k_fit:.2f}** (90 % bootstrap interval {k_ci[0]:.2f}–{k_ci[1]:.2f})."))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(6.5, 4.5))
lo = [optima[B].ci[0] for B in budgets]
hi = [optima[B].ci[1] for B in budgets]
ax.errorbar(budgets, decay_star, yerr=[decay_star - lo, np.array(hi) - decay_star], fmt="o", capsize=4,
            label="seed-averaged optimum, 90 % bootstrap interval")
Bs = elementary.geomspace(2e4, 2e5, 50)
ax.plot(Bs, k_fit * Bs, color="#d62728", label=f"fit: decay* = {k_fit:.2f}·B")
ax.plot(Bs, 0.6 * Bs, color="gray", ls=":", label="study: decay* ≈ 0.6·B")
ax.plot(Bs, Bs, color="k", lw=0.6, alpha=0.5, label="decay = budget")
ax.set(xscale="log", yscale="log", xlabel="training budget B (steps)", ylabel="optimal ε decay (steps)",
       title="How the optimal decay scales with the budget")
ax.legend(fontsize=8)
fig.tight_layout()
plotting.save(fig, "optimum_scaling.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. What the hunt found

# %% slideshow={"slide_type": "subslide"}
ratios = decay_star / np.array(budgets)
display(Markdown(
    f"There is an inverted U, as the study says: too short a schedule never finds the stroke, too long a one explores "
    f"when it should exploit. But the optimum is not a fixed fraction of the budget. From {budgets[0]:,} to {budgets[-1]:,} "
    rf"steps, decay\* stays between {decay_star.min():,.0f} and {decay_star.max():,.0f} while decay\*/B falls from "
    f"{ratios[0]:.2f} to {ratios[-1]:.2f}. A straight line through the origin still fits a k ({k_fit:.2f}), because the "
    f"largest budget dominates a least-squares fit, but the law it stands for does not describe the data. What the "
    f"data suggest is an optimum that *saturates*: a fixed amount of exploration this recipe needs, whatever the budget. "
    f"Act 8 fits that properly."
))

# %% slideshow={"slide_type": "subslide"}
# one budget, two grids: the optimum at 50,000 steps from section 1 and from section 2
first_grid = stats.grid_optimum(grid, best_50k.index, best_50k.ci)
second_grid = stats.grid_optimum(fractions * 50_000, optima[50_000].index, optima[50_000].ci)
common = (max(first_grid[1], second_grid[1]), min(first_grid[2], second_grid[2]))
display(Markdown(
    f"**One budget, two answers?** At 50,000 steps section 1's grid puts the optimum at {first_grid[0]:,.0f} and "
    f"section 2's proportional grid at {second_grid[0]:,.0f}. Each is the best point *of its grid*, known only to within "
    f"its neighbours and its bootstrap interval: {first_grid[1]:,.0f}–{first_grid[2]:,.0f} and "
    f"{second_grid[1]:,.0f}–{second_grid[2]:,.0f}. "
    + (f"The two intervals overlap on {common[0]:,.0f}–{common[1]:,.0f}: one optimum, measured twice, somewhere in that "
       "range (act 8's 20-point grid gives a third reading of the same quantity)."
       if common[0] <= common[1] else "The two intervals do not overlap: the grids disagree, and the data cannot say which is right.")
))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"At a 50,000-step budget the mean velocity is an inverted U in the ε decay, with its top at **{grid[best_50k.index]:,}** "
    f"(90 % interval {best_50k.ci[0]:,.0f}–{best_50k.ci[1]:,.0f}): near the budget, not at the study's 26,000; a finer grid "
    f"on {len(fine.seeds)} seeds puts it at {fine_grid[best_fine.index]:,} ({fine_optimum[1]:,.0f}–{fine_optimum[2]:,.0f}).",
    f"The study's own grid stopped at its best point, {grid[best_study]:,}: an optimum at the edge of a grid is not an optimum.",
    f"Across budgets from {budgets[0]:,} to {budgets[-1]:,}, decay*/B runs from {ratios[0]:.2f} to {ratios[-1]:.2f}: the "
    "optimal schedule does not scale with the budget (act 8 fits the laws).",
    "A seed-averaged optimum with a bootstrap interval is the only honest way to read a noisy sweep.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=4, title="The hyperparameter hunt")
SETUP = "α = 0.5, γ = 0.95, linear ε 1 → 0.05, objective mean_v"
u_shape = best_50k.index not in (0, len(grid) - 1)
check.add("C4.1", "an inverted U with its optimum ≈26k at a 50k budget", "inverted U, ≈26,000",
          [claims.between("optimum's place in the grid (0 = first)", best_50k.index, 1, len(grid) - 2,
                          "inside the grid, not at an edge (an inverted U)"),
           claims.near("optimal decay (finer grid)", fine_optimum, 26_000, rel=0.3)],
          setup=SETUP + f"; budget 50,000; the U on the study's grid widened by the course ({len(SEEDS)} seeds); the optimum on "
                        f"a finer grid ({len(fine_grid)} decays, ×{fine_grid[1] / fine_grid[0]:.2f} apart, {len(fine.seeds)} "
                        "seeds); interval: 90 % bootstrap over seeds, widened to the neighbouring grid points",
          quote="the optimum sits around decay length = 26 k steps when total training is 50 k. There's a clear "
                "inverted-U; too fast or too slow are both bad.",
          note="the top of the U is near the budget, not at half of it")
ratio_spread = replicates / np.array(budgets)
ratio_spread = ratio_spread.max(axis=1) / ratio_spread.min(axis=1)
check.add("C4.2", "decay* ≈ k·B with k ≈ 0.6", "k ≈ 0.6",
          [claims.at_most("spread of decay*/B over budgets (max / min)",
                          (ratios.max() / ratios.min(), *np.quantile(ratio_spread, [0.05, 0.95])), 1.5,
                          "≤ 1.5 (a proportional law: decay*/B the same at every budget)"),
           claims.near("k of the least-squares fit decay* = k·B", (k_fit, min(k_ci[0], k_fit), max(k_ci[1], k_fit)), 0.6,
                       rel=0.2)],
          setup=SETUP + f"; budgets 30k, 50k, 60k, 120k, {len(scaling_data['seeds'])} seeds; interval: 90 % bootstrap over seeds",
          measured=f"decay*/B runs {ratios[0]:.2f} → {ratios[-1]:.2f}; the fit through the origin gives k = {k_fit:.2f} "
                   f"(90 % CI {k_ci[0]:.2f}–{k_ci[1]:.2f})",
          quote="The best decay scales roughly linearly with budget — decay* ≈ k × B with k ≈ 0.6.",
          settle="the proportional law fails on its own; k's interval reaches the edge of its band: a finer grid of "
                 "decay fractions near 0.6–1.25·B and 40 seeds per budget would pin k",
          note="the proportional law does not describe the optima: decay* barely moves with the budget, it saturates "
               "(act 8); a line through the origin still fits a k, pulled by the largest budget")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C4.1": PARTLY, "C4.2": FAILS})
assert u_shape                                                      # an inverted U, with both sides in the grid
assert grid[best_50k.index] >= 40_000                               # the optimum is near or beyond the budget
assert fine_optimum[1] > 33_800                                      # ... on the finer grid too, clear of 26k ± 30 %
assert sweep_50k.mean_v[grid.index(5_000)].mean() < 0.01            # short schedules never crawl
assert ratios.max() / ratios.min() > 1.5                             # decay*/B is not constant (C4.2's band)...
assert decay_star.max() / decay_star.min() < 0.5 * budgets[-1] / budgets[0]  # ...because decay* grows far less than B

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Repeat the 50k sweep with the objective `metric="max_v"` in `hpo.best_config`. Does the optimal decay move? Which
# objective would you report, and why?
