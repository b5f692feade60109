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
# # Act 8 · Scaling laws
#
# Act 4 suggested that the optimal ε decay stops growing with the budget. The study runs the decay
# gradient at five budgets from 10k to 250k steps and fits two laws: a power law decay\* ≈ 645·B^0.39,
# and a saturation model with an asymptote T∞ ≈ 42,000, "the most exploration the task will benefit
# from".
#
# > **New words in this act:**
# > * **scaling law**: how an optimum moves with the budget B, written as a formula with fitted parameters;
# > * **power law**: decay\* as a constant times a power of B: it grows without bound;
# > * **saturation law**: an optimum that grows in proportion to B at small budgets and levels off at large ones;
# > * **T∞**: the saturation law's asymptote, the study's "most exploration the task will benefit from";
# > * **residual**: what a fitted law misses at a budget (here on log scale, so a factor, not a difference).
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * how to fit a scaling law to noisy optima, and put honest error bars on its parameters (a bootstrap over seeds);
# * the difference between a power law and a saturating law, and how to tell them apart with data;
# * when an optimum is not defined at all.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, elementary, hpo, plotting, seed, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
RECIPE = dict(alpha=0.5, gamma=0.95)
SEEDS = seeds(10)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The gradient at five budgets
#
# The same 20 decays, from 1,000 to 400,000 steps, at every budget, with 10 seeds: 5 × 20 × 10 = 1,000 training runs.
# Each decay is scored by its **trimmed mean** velocity: the mean over the seeds with the best and the worst seed left
# out. A decay that barely explores now and then lucks into a gait on one seed: a rare run, but a crawling one, and at
# the small budgets, on ten seeds, it alone can lift that decay's plain mean above every decay that explores. The
# trimmed mean is not moved by one run.

# %% slideshow={"slide_type": "subslide"}
budgets = [10_000, 25_000, 50_000, 100_000, 250_000]
decays = np.unique(elementary.geomspace(1_000, 400_000, 20).astype(int))
sweeps = {B: hpo.sweep(mdp, [dict(budget=B, eps_decay=int(d), **RECIPE) for d in decays], SEEDS, progress=True)
          for B in budgets}
TRIM = 0.1  # the share of seeds cut from each end: the best and the worst of 10
best = {B: hpo.best_config(r, key="eps_decay", metric="mean_v", trim=TRIM) for B, r in sweeps.items()}
defined = {B: best[B].value > 0.02 for B in budgets}  # did anything crawl at this budget? (v* ≈ 0.89)

rows = ["| budget | best trimmed mean v | decay* | 90 % interval | decay*/B | optimum defined? |", "| ---: | ---: | ---: | --- | ---: | --- |"]
for B in budgets:
    d = decays[best[B].index]
    rows.append(f"| {B:,} | {best[B].value:.4f} | {d:,} | {best[B].ci[0]:,.0f}–{best[B].ci[1]:,.0f} | {d / B:.2f} | "
                f"{'yes' if defined[B] else 'no: nothing crawls'} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: the two laws, before fitting them
#
# **Exercise 8.1: a power law, by hand.** Fit y = a·B^b to budgets `B` and optimal decays `y` by least
# squares in log-log space, and return `(a, b)`. (The library's fit, below, does this and bootstraps it; here
# the point is to see that a power law is a straight line on log axes.)

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def power_law(B, y):
    """(a, b) of the least-squares fit of log y = log a + b log B."""
    # BEGIN SOLUTION
    b, log_a = np.polyfit(np.log(B), np.log(y), 1)
    return float(np.exp(log_a)), float(b)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("8.1", power_law)
# exercises.hint("8.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("8.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 8.2: the saturation law.** The alternative to a power law is an optimum that saturates:
# decay\*(B) = T∞·B/(B + K). Write it, and look at what it does for B ≪ K and for B ≫ K.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def saturation_law(B, t_inf, k):
    """The saturating optimum decay*(B) of the law above."""
    # BEGIN SOLUTION
    return t_inf * B / (B + k)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("8.2", saturation_law)
# exercises.hint("8.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("8.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Two laws, fitted with a bootstrap
#
# We fit both laws to the budgets where the optimum is defined, and repeat the fits on 500
# bootstrap resamples of the seeds to get 90 % intervals for every parameter.

# %% slideshow={"slide_type": "subslide"}
fit_budgets = np.array([B for B in budgets if defined[B]])
decay_star = np.array([decays[best[B].index] for B in fit_budgets], dtype=float)
replicates = np.array([decays[hpo.bootstrap_winners(sweeps[B], n_boot=500, seed=seed(2), trim=TRIM)] for B in fit_budgets],
                      dtype=float).T
power = hpo.fit_power_law(fit_budgets, decay_star, replicates)
saturation = hpo.fit_saturation(fit_budgets, decay_star, replicates)
display(Markdown(
    f"* power law: decay\\* = **{power.a:,.0f} · B^{power.b:.2f}** (exponent 90 % CI {power.b_ci[0]:.2f}–{power.b_ci[1]:.2f})\n"
    f"* saturation: decay\\* = T∞·B/(B + K) with **T∞ = {saturation.t_inf:,.0f}** (90 % CI "
    f"{saturation.t_inf_ci[0]:,.0f}–{saturation.t_inf_ci[1]:,.0f}), K = {saturation.k:,.0f}"
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 8.3: where does a power law outgrow its budget?** With b < 1, a law decay\*(B) = a·B^b grows
# more slowly than the budget B itself. Write `budget_where_decay_fills_it(a, b)`: the budget at which the
# law's decay equals the budget. Work it out by hand first, and say on which side of that budget the law
# asks for a decay longer than the run.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def budget_where_decay_fills_it(a, b):
    """The budget B at which a·B^b = B, for b < 1."""
    # BEGIN SOLUTION
    return a ** (1 / (1 - b))
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("8.3", budget_where_decay_fills_it)
# exercises.hint("8.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("8.3").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "-"}
if exercises.ready("8.3", budget_where_decay_fills_it) and power.b < 1:
    filled = {"the study's law, 645·B^0.39": budget_where_decay_fills_it(645, 0.39),
              f"this act's fit, {power.a:,.0f}·B^{power.b:.2f}": budget_where_decay_fills_it(power.a, power.b)}
    longer = [f"{B:,}" for B in fit_budgets if decays[best[B].index] > B]
    display(Markdown(
        "The decay fills the budget at " + " and at ".join(f"**B = {B:,.0f}** for {name}" for name, B in filled.items())
        + ". Below such a budget a power law asks for ε to be still decaying when the run ends. The table of section 1 "
        "measured decay\\*/B directly: " + (f"above 1 at budget{'s' if len(longer) > 1 else ''} {', '.join(longer)}"
                                              if longer else "at most 1 at every budget where the optimum is defined")
        + ". Does a law that cannot keep the decay inside the run describe small budgets, or only extrapolate from large ones?"
    ))
elif not exercises.ready("8.3", budget_where_decay_fills_it):
    display(Markdown("*Finish exercise 8.3 above: the budget it gives is then computed for the study's law and for "
                     "this act's fit, and set beside the measured decay\\*/B.*"))
else:
    display(Markdown(f"This act's fit has an exponent of {power.b:.2f}, not below 1: its decay\\* grows at least as fast "
                     "as the budget, and never fills it from below."))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(8, 5))
lo = np.array([best[B].ci[0] for B in fit_budgets])
hi = np.array([best[B].ci[1] for B in fit_budgets])
ax.errorbar(fit_budgets, decay_star, yerr=[decay_star - lo, hi - decay_star], fmt="o", capsize=4, color="k",
            label="optimum by the trimmed mean, 90 % bootstrap interval")
for B in budgets:
    if not defined[B]:
        ax.axvline(B, color="gray", ls=":", lw=1)
        ax.annotate(f"B = {B:,}:\nnothing crawls", (B * 1.08, 1.2e4), fontsize=8, ha="left", va="bottom")
Bs = elementary.geomspace(8e3, 4e5, 100)
ax.plot(Bs, power(Bs), color="#1f77b4", label=f"power law {power.a:,.0f}·B^{power.b:.2f}")
ax.plot(Bs, saturation(Bs), color="#d62728", label=f"saturation, T∞ = {saturation.t_inf:,.0f}")
ax.plot(Bs, 645 * elementary.power(Bs, 0.39), color="#1f77b4", ls=":", label="study: 645·B^0.39")
ax.axhline(42_000, color="#d62728", ls=":", label="study: T∞ ≈ 42,000")
ax.plot(Bs, Bs, color="k", lw=0.6, alpha=0.4, label="decay = budget")
ax.set(xscale="log", yscale="log", xlabel="training budget B (steps)", ylabel="optimal ε decay (steps)",
       title="Scaling of the optimal exploration schedule (α = 0.5, γ = 0.95)")
ax.legend(fontsize=8, loc="lower right")
fig.tight_layout()
plotting.save(fig, "scaling_result.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Reading the fits

# %% slideshow={"slide_type": "subslide"}
ratios = {int(B): d / B for B, d in zip(fit_budgets, decay_star)}


def rms(law):
    return float(np.sqrt(np.mean((np.log(law(fit_budgets)) - np.log(decay_star)) ** 2)))


display(Markdown(
    "decay\\*/B by budget: " + ", ".join(f"{B:,}: **{r:.2f}**" for B, r in ratios.items()) + ". "
    + (f"At {budgets[0]:,} steps nothing crawls, whatever the schedule, so the study's \"decay\\*/B > 1 at 10k\" "
       "is the argmax of noise. " if not defined[budgets[0]] else "")
    + f"Over the budgets where learning happens, the optimum grows much more slowly than the budget. The fits' "
    f"root-mean-square errors in log space are {rms(power):.2f} (power law) and {rms(saturation):.2f} (saturation); "
    f"the bootstrap intervals show how little {len(fit_budgets)} noisy optima pin down a law's parameters."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"Only {len(fit_budgets)} of {len(budgets)} budgets have a defined optimum: at {budgets[0]:,} steps nothing crawls.",
    f"A power law fits decay* ∝ B^{power.b:.2f}, but its exponent's interval {power.b_ci[0]:.2f}–{power.b_ci[1]:.2f} "
    "cannot tell scaling from none.",
    f"A saturating law puts the ceiling at T∞ = {saturation.t_inf:,.0f} (interval {saturation.t_inf_ci[0]:,.0f}–"
    f"{saturation.t_inf_ci[1]:,.0f}), not the study's 42,000.",
    "A handful of noisy optima pins down little: bootstrap intervals on every fitted parameter say how little.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=8, title="Scaling laws")


# An optimum on the coarse grid is known only to a grid step (×1.35 here): too coarse for a ±20 % band, and ten seeds
# cannot tell the flat top of the curve at 250k from noise. The claim check reads the optimum from a finer grid the
# build trains (×1.15 a step, 30k to 200k, evidence "scaling_fine") at seven budgets and on 100 to 300 seeds each,
# between its grid points: the vertex of the parabola through the best decay and its two neighbours (in log
# decay); 90 % bootstrap over seeds.
fine = evidence.load("scaling_fine")
fine_decays = np.array(fine["decays"])
fine_budgets = np.array([int(B) for B in fine["mean_v"]])
fine_v = {int(B): np.array(v) for B, v in fine["mean_v"].items()}  # (fine decays, seeds) by budget
# the fine grid brackets the optimum: the coarse optimum of every budget that crawls, and the fine one, inside it
assert all(fine_decays[0] < decays[best[B].index] < fine_decays[-1] for B in fit_budgets)
assert all(0 < np.argmax(fine_v[B].mean(axis=1)) < len(fine_decays) - 1 for B in fine_budgets)
log_decays = elementary.log(fine_decays.astype(float))
rng = np.random.default_rng(seed(3))
interpolated, interpolated_reps = {}, {}
for B, v in fine_v.items():
    interpolated[B] = float(elementary.exp(stats.parabola_vertex(log_decays, v.mean(axis=1))))
    interpolated_reps[B] = elementary.exp(np.array([stats.parabola_vertex(log_decays, v[:, rng.integers(0, v.shape[1], v.shape[1])].mean(axis=1))
                                                    for _ in range(500)]))
n_seeds = {B: v.shape[1] for B, v in fine_v.items()}
fine_star = np.array([interpolated[B] for B in fine_budgets])
fine_reps = np.array([interpolated_reps[B] for B in fine_budgets]).T
power_fine = hpo.fit_power_law(fine_budgets, fine_star, fine_reps)
saturation_fine = hpo.fit_saturation(fine_budgets, fine_star, fine_reps)
SETUP = (f"α = 0.5, γ = 0.95, {len(fine_decays)} decays from {fine_decays[0]:,} to {fine_decays[-1]:,} (×1.15 a step) × "
         f"{min(n_seeds.values())} seeds ({max(n_seeds.values())} at "
         + ", ".join(f"{B // 1000}k" for B, n in n_seeds.items() if n == max(n_seeds.values())) + "), from the "
         "build, at budgets " + ", ".join(f"{B // 1000}k" for B in fine_budgets)
         + f" ({budgets[0] // 1000}k left out: nothing crawls there); objective mean_v; the optimum interpolated "
         "between grid points (parabola in log decay through the best decay and its neighbours); 90 % bootstrap over seeds")
check.add("C8.1", "decay* ≈ 645·B^0.39", "645·B^0.39",
          claims.near("exponent b", (power_fine.b, *power_fine.b_ci), 0.39, rel=0.25),
          setup=SETUP, measured=f"{power_fine.a:,.0f}·B^{power_fine.b:.2f} (exponent CI {power_fine.b_ci[0]:.2f}–"
                                f"{power_fine.b_ci[1]:.2f})",
          quote="The relationship is *sub-linear*: best fit is `decay* ≈ 645 × B^0.39`.",
          settle="more seeds near the optimum at the smallest and largest budgets, the two that decide the exponent",
          note="the prefactor trades off against the exponent, so the exponent alone is tested")
# T∞ "the most exploration the task will benefit from, regardless of how long you train": a saturating optimum stays
# below its asymptote at every budget, so an optimum above 42,000 (+25 %) at the largest budget refutes it, however
# loosely the fit pins T∞ itself down
check.add("C8.2", "T∞ ≈ 42,000, the most exploration the task will benefit from", "42,000",
          [claims.near("T∞ (the fitted asymptote)", (saturation_fine.t_inf, *saturation_fine.t_inf_ci), 42_000, rel=0.25),
           claims.at_most(f"decay* at the largest budget, {budgets[-1] // 1000}k",
                          (interpolated[budgets[-1]], *np.quantile(interpolated_reps[budgets[-1]], [0.05, 0.95])),
                          42_000 * 1.25, "≤ 52,500 (no budget's optimum above the asymptote, ±25 %)")],
          setup=SETUP, measured=f"T∞ {saturation_fine.t_inf:,.0f} (CI {saturation_fine.t_inf_ci[0]:,.0f}–"
                                f"{saturation_fine.t_inf_ci[1]:,.0f}); decay* at {budgets[-1] // 1000}k "
                                f"{interpolated[budgets[-1]]:,.0f}",
          quote="We fit a saturation model and extract `T_∞ ≈ 42,000`. That's the asymptote — the most exploration the "
                "task will benefit from, regardless of how long you train.",
          settle="more seeds per decay and a budget beyond 250k (T∞ is the fit's asymptote)")
reported = {10_000: "> 1", 50_000: 0.85, 250_000: 0.34}
measured = ", ".join(f"{B // 1000}k: {interpolated[B] / B:.2f}" if B in interpolated else f"{B // 1000}k: undefined" for B in reported)


def ratio_interval(B):
    return (interpolated[B] / B, *(np.quantile(interpolated_reps[B], [0.05, 0.95]) / B))


assert not defined[10_000]  # the fine grid leaves out 10k, where nothing crawls (section 1)
ratio_parts = [claims.near(f"decay*/B at {B // 1000}k", ratio_interval(B), reported[B], rel=0.2)
               for B in reported if B in interpolated]
undefined = [f"{B // 1000}k" for B in reported if B not in interpolated]
open_budgets = [part.label.split(" at ")[-1] for part in ratio_parts if part.verdict == claims.INCONCLUSIVE]
check.add("C8.3", "decay*/B > 1 at 10k, ≈0.85 at 50k, ≈0.34 at 250k", "> 1 / 0.85 / 0.34", ratio_parts,
          setup=SETUP, measured=measured,
          quote="Tiny budget (B = 10 k): optimal decay is *longer* than budget itself. … Medium budget (B = 50 k): optimal "
                "decay ≈ 0.85 × budget. … Large budget (B = 250 k): optimal decay ≈ 0.34 × budget.",
          settle=(f"more seeds near the optimum at {', '.join(open_budgets)} (where the curve is flat at its top, the "
                  "interpolated optimum moves most with the seeds)") if open_budgets else "",
          note=f"at {', '.join(undefined)} nothing crawls, so decay* is undefined there" if undefined else "")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C8.1": "does not hold", "C8.2": "does not hold", "C8.3": "partly holds"})
assert sum(defined.values()) >= 3                                   # enough budgets to fit a law
assert power.b < 0.8                                                 # sub-linear, as the study says
assert decay_star[-1] / fit_budgets[-1] < decay_star[0] / fit_budgets[0]  # decay*/B falls with the budget
assert interpolated[budgets[-1]] > 42_000                            # the largest budget's optimum passes the study's T∞
