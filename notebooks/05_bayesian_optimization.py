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
# # Act 5 · Bayesian optimization
#
# Instead of a grid, let a model choose where to look. **Bayesian optimization** fits a Gaussian
# process (GP) to the results so far and picks the next configuration by **Expected Improvement**,
# balancing "probably good" (high posterior mean) against "possibly great" (high posterior variance).
# The study runs it over (α, ε decay) and then over seven schedule parameters. It reports that EI homes in
# where the sweep pointed; that the 7-D search prefers a *rising* learning rate; that this mostly washes
# out with more seeds; and that BO's best (≈0.34) is no better than the sweep's (0.38).
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# > **New words in this act:**
# > * **Bayesian optimization**: a search that fits a model of the score and asks it where to look next;
# > * **Gaussian process (GP)**: the model: a mean and an uncertainty for the score at every point;
# > * **marginal likelihood**: how probable the observed scores are under a GP: what fits its kernel;
# > * **Expected Improvement**: how much a point is expected to beat the incumbent, uncertainty included;
# > * **Latin hypercube**: a start that puts one point in every slice of every axis;
# > * **winner's curse**: the best of many noisy evaluations is partly the luckiest;
# > * **Robbins–Monro**: Σα = ∞ and Σα² < ∞: the step sizes that guarantee convergence.
#
# **You will learn**
#
# * a GP surrogate with a Matérn-5/2 kernel whose length scales are fitted by maximum marginal likelihood;
# * Expected Improvement and a Latin-hypercube start;
# * why a noisy objective makes "the best evaluation so far" an optimistic estimate, and how re-evaluation corrects it.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display

from crawlerlib import CrawlerMDP, agents, elementary, hpo, metrics, plotting, seed, seeds, stats
from crawlerlib.agents import schedules
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import BY_CONSTRUCTION, HOLDS, INCONCLUSIVE, ClaimCheck
from crawlerlib.course.evidence import act05

plotting.use_course_style()
mdp = CrawlerMDP()
BUDGET = 50_000
BO_SEEDS = seeds(3)     # each evaluation: the mean max_v of 3 seeds, as noisy as a real search
CHECK_SEEDS = seeds(20, start=100)  # re-evaluation: 20 fresh seeds


def max_v(seeds, budget=BUDGET, **config):
    return metrics.max_velocity(agents.q_learning(mdp, budget=budget, seeds=seeds, **config).rewards)


# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# **Exercise 5.1: Expected Improvement.** At a candidate point the GP's posterior has mean μ and
# standard deviation σ; the incumbent is `best`. Write EI for maximisation,
# (μ − best)·Φ(z) + σ·φ(z) with z = (μ − best)/σ, the quantity this act's BO maximises to pick the
# next point.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def expected_improvement_at(mean, std, best):
    """EI of a Gaussian posterior N(mean, std²) over the incumbent ``best`` (maximisation)."""
    # BEGIN SOLUTION
    from scipy.special import erf

    z = (mean - best) / std
    cdf = 0.5 * (1 + erf(z / np.sqrt(2)))            # Φ(z)
    pdf = np.exp(-z ** 2 / 2) / np.sqrt(2 * np.pi)   # φ(z)
    return (mean - best) * cdf + std * pdf
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("5.1", expected_improvement_at)
# exercises.hint("5.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("5.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Two dimensions: (α, ε decay), γ = 0.95
#
# Both dimensions are scales, so both are searched on a log scale: α ∈ [0.05, 1], decay ∈ [1,000, 200,000].
# Ten Latin-hypercube points, then 30 EI steps.
#
# A **Latin hypercube** is how the search starts before the GP knows anything: with n points, each axis
# is cut into n equal slices and every slice of every axis gets exactly one point (the slices paired at
# random across axes). Ten random points can clump; ten Latin-hypercube points cover every tenth of α and
# every tenth of the decay range once.

# %% slideshow={"slide_type": "subslide"}
bo2 = hpo.bayes_opt(lambda p: max_v(BO_SEEDS, alpha=p["alpha"], gamma=0.95, eps_decay=int(p["decay"])).mean(),
                    {"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}, log=("alpha", "decay"),
                    n_init=10, n_iter=30, seed=seed(5), keep_gps=True, progress=True)
best2 = bo2.best
display(Markdown(f"Best evaluation: α = {best2['alpha']:.2f}, decay = {best2['decay']:,.0f}, mean max_v of 3 seeds "
                 f"**{best2['value']:.3f}** (evaluation {best2['index'] + 1} of {len(bo2.y)})."))

# %% slideshow={"slide_type": "subslide"}
from crawlerlib.hpo.bayesopt import expected_improvement  # the library's EI, after exercise 5.1

grid_u = np.linspace(0, 1, 40)
G0, G1 = np.meshgrid(grid_u, grid_u)
grid = np.column_stack([G0.ravel(), G1.ravel()])
grid_params = bo2.space.to_params(grid)
frames = [0, 5, 10, 15, 20, 25, 29]
fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
extent = (np.log10(0.05), 0, 3, np.log10(2e5))
panels = []  # per map: its image, the evaluations so far, EI's next pick, and its title
for ax, title, cmap in [(axes[0], "GP posterior mean of max_v", "viridis"), (axes[1], "Expected Improvement", "magma")]:
    image = ax.imshow(np.zeros((40, 40)), origin="lower", extent=extent, aspect="auto", cmap=cmap)
    (seen_dots,) = ax.plot([], [], "w.", ms=6)
    (next_star,) = ax.plot([], [], "r*", ms=14)
    ax.set(xlabel="log10 α", ylabel="log10 ε decay", title=f"{title}, after 10 evaluations")
    panels.append((image, seen_dots, next_star, ax.title, title))


def show_frame(i):
    """Frame i: the GP and EI after frames[i] BO steps; returns what changed (the axes stay)."""
    it = frames[i]
    gp = bo2.gps[it]
    n_seen = bo2.n_init + it
    mean, var = gp.predict(grid)
    ei = expected_improvement(mean, var, gp.predict(bo2.U[:n_seen])[0].max())
    seen = np.log10(bo2.params[:n_seen])
    changed = []
    for (image, seen_dots, next_star, title_text, title), values in zip(panels, (mean, ei)):
        image.set_data(values.reshape(40, 40))
        image.set_clim(values.min(), values.max())  # each map on its own colour scale, as imshow picks it
        seen_dots.set_data(seen[:, 0], seen[:, 1])
        next_star.set_data(*np.log10(bo2.params[n_seen])[:, None])
        title_text.set_text(f"{title}, after {n_seen} evaluations")
        changed += [image, seen_dots, next_star, title_text]
    return changed


fig.tight_layout()
path = plotting.save_frames(fig, show_frame, len(frames), "bo_evolution.gif", fps=1)  # only the maps and titles redrawn
display(Image(filename=str(path)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# Red star: the point EI picks next; white dots: evaluations so far. Does EI end up where the sweep points?
# We run the sweep along the decay axis at α = 0.5 (act 4's recipe), with fresh seeds.

# %% slideshow={"slide_type": "subslide"}
sweep_decays = np.unique(elementary.geomspace(5_000, 200_000, 12).astype(int))
sweep = hpo.sweep(mdp, [dict(budget=BUDGET, alpha=0.5, gamma=0.95, eps_decay=int(d)) for d in sweep_decays],
                  CHECK_SEEDS, progress=True)
sweep_best = hpo.best_config(sweep, key="eps_decay", metric="max_v")
sweep_decay = sweep_decays[sweep_best.index]
late = bo2.params[-10:, 1]
near = np.mean((late > sweep_decay / 2) & (late < sweep_decay * 2))
# one search is one draw: two more 2-D searches on independent streams, for the claim check
repeats2 = [hpo.bayes_opt(lambda p, k=k: max_v(seeds(3, start=60 + 3 * k), alpha=p["alpha"], gamma=0.95,
                                               eps_decay=int(p["decay"])).mean(),
                          {"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}, log=("alpha", "decay"), n_init=10, n_iter=30,
                          seed=seed(20 + k), progress=True) for k in range(2)]
late_all = np.concatenate([b.params[-10:, 1] for b in [bo2, *repeats2]])
late_near = (late_all > sweep_decay / 2) & (late_all < sweep_decay * 2)
display(Markdown(
    f"The sweep's best decay is **{sweep_decay:,}** (mean max_v {sweep_best.value:.3f} over 20 seeds). Of EI's last 10 "
    f"choices, **{near:.0%}** lie within a factor 2 of it (their median decay: {np.median(late):,.0f}); over three independent "
    f"searches, **{late_near.mean():.0%}** of their last 10 choices do."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## The surrogate and the acquisition, on the page
#
# What BO computes at every step, in plain NumPy. The GP has observed values y at points X (in the
# unit square; y standardised to mean 0 and spread 1). With the kernel k (Matérn 5/2, one length
# scale per dimension), K = k(X, X) + σ_n² I and k\* = k(X, x), its belief about f at a new point x is
#
# $$\mu(x) = k_*^\top K^{-1} y, \qquad \sigma^2(x) = k(x, x) - k_*^\top K^{-1} k_* ,$$
#
# and Expected Improvement over the incumbent f⁺, with z = (μ − f⁺)/σ, is
# EI(x) = (μ − f⁺) Φ(z) + σ φ(z): large where the mean is high *or* the uncertainty is. The incumbent
# f⁺ is the GP's highest posterior *mean* among the points evaluated so far, not the highest value
# observed: with 3 seeds per evaluation, the best observation is partly the luckiest, and improving on
# luck would send EI chasing noise (the code below takes `gp.predict(X)[0].max()` for this). Φ and φ are the
# standard normal's distribution function and density, Φ(z) = ½(1 + erf(z/√2)) and φ(z) = e^(−z²/2)/√(2π).

# %% slideshow={"slide_type": "subslide"}
def matern52_by_hand(A, B, length_scales, variance):
    r = np.sqrt((((A[:, None, :] - B[None, :, :]) / length_scales) ** 2).sum(axis=2))
    return variance * (1 + np.sqrt(5) * r + 5 * r ** 2 / 3) * np.exp(-np.sqrt(5) * r)


def gp_posterior_by_hand(gp, x):
    """Posterior mean and variance of the fitted GP ``gp`` at points ``x``, in the units of y."""
    K = matern52_by_hand(gp.X, gp.X, gp.length_scales, gp.variance) + (gp.noise + 1e-9) * np.eye(len(gp.X))
    k_star = matern52_by_hand(gp.X, x, gp.length_scales, gp.variance)   # (n_seen, n_points)
    mean = k_star.T @ np.linalg.solve(K, gp.z)                            # k*ᵀ K⁻¹ y
    var = gp.variance - np.sum(k_star * np.linalg.solve(K, k_star), axis=0)  # k(x,x) − k*ᵀ K⁻¹ k*
    return gp.y_mean + gp.y_std * mean, np.maximum(var, 1e-12) * gp.y_std ** 2


last_gp = bo2.gps[-1]
mean_hand, var_hand = gp_posterior_by_hand(last_gp, grid)
mean_lib, var_lib = last_gp.predict(grid)
incumbent = last_gp.predict(last_gp.X)[0].max()
gp_agrees = np.allclose(mean_hand, mean_lib, atol=1e-8) and np.allclose(var_hand, var_lib, rtol=1e-6, atol=1e-12)
if exercises.ready("5.1", expected_improvement_at):  # EI by hand is your function of exercise 5.1, point by point
    ei_hand = np.array([expected_improvement_at(m, s, incumbent) for m, s in zip(mean_hand, np.sqrt(var_hand))])
    ei_agrees = np.allclose(ei_hand, expected_improvement(mean_lib, var_lib, incumbent), atol=1e-8)
    ei_text = f"and so does EI, your `expected_improvement_at` against the library's ({'agrees' if ei_agrees else 'disagrees'})"
else:
    ei_agrees, ei_text = None, "and EI by hand waits for exercise 5.1 above"
display(Markdown(
    f"On the {len(grid):,} grid points of the maps above, after {len(last_gp.X)} evaluations: the plain posterior and "
    f"`GaussianProcess.predict` {'agree' if gp_agrees else 'disagree'} (the means within 10⁻⁸, the variances within "
    f"10⁻⁶ relative), {ei_text}. The library "
    "adds what the page leaves out: the kernel's length scales, variance and noise are fitted by maximising the marginal "
    "likelihood, and K is factored once (Cholesky) instead of solved twice."
))

# %% slideshow={"slide_type": "skip"}
assert gp_agrees

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert ei_agrees  # with the solution of 5.1, EI by hand is the library's

# %% [markdown] slideshow={"slide_type": "subslide"}
# **The marginal likelihood.** The kernel has knobs: a length scale per dimension (how far apart two
# points may be and still have similar values), a variance (how far f strays from its mean) and a noise
# level (how much two evaluations of one point differ). The library sets them by maximising the *marginal
# likelihood*, the probability that a GP with those knobs gives to the values actually observed:
#
# $$\log p(y) = -\tfrac12\, y^\top K^{-1} y \;-\; \tfrac12 \log\det K \;-\; \tfrac n2 \log 2\pi .$$
#
# The first term rewards explaining the data; the second penalises a kernel so flexible that it could explain
# anything. Too short a length scale follows every noisy wiggle and pays in log det K; too long a one smooths
# the landscape away and pays in the first term. The fit trades the two, which is why the same code works on
# the smooth 2-D landscape and the rugged 7-D one.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Seven dimensions: the shape of the schedule
#
# Now the search covers the whole recipe: a linear α schedule (start, end, length), γ, and a linear
# ε schedule (start, end, length). Fifteen Latin-hypercube points, then 45 EI steps. The study compares
# what this search finds with the sweep's 0.38, and 0.38 is what the α = 0.5 recipe reaches at
# **100,000 steps** (act 3), so the 7-D search runs at that budget.

# %% slideshow={"slide_type": "subslide"}
BUDGET7 = 100_000  # the budget of the study's 0.38 (act 3), which the 7-D search is compared with
bounds7 = {"alpha_start": (0.05, 1.0), "alpha_end": (0.05, 1.0), "alpha_decay": (1_000, 100_000), "gamma": (0.8, 0.995),
           "eps_start": (0.5, 1.0), "eps_end": (0.0, 0.2), "eps_decay": (1_000, 200_000)}


def recipe(p):
    return dict(alpha=schedules.linear(p["alpha_start"], p["alpha_end"], int(p["alpha_decay"])), gamma=p["gamma"],
                epsilon=schedules.linear(p["eps_start"], p["eps_end"], int(p["eps_decay"])))


def top10(params, y):
    """The indices of a search's 10 best evaluations (ties in a fixed order)."""
    return np.argsort(y, kind="stable")[::-1][:10]


bo7 = hpo.bayes_opt(lambda p: max_v(BO_SEEDS, BUDGET7, **recipe(p)).mean(), bounds7,
                    log=("alpha_start", "alpha_end", "alpha_decay", "eps_decay"), n_init=15, n_iter=45, seed=seed(11),
                    progress=True)
params7 = bo7.params
top = top10(params7, bo7.y)
rising = np.mean(params7[top, 1] > params7[top, 0])
best7 = bo7.best
display(Markdown(
    f"Best evaluation: {', '.join(f'{k} = {best7[k]:.3g}' for k in bounds7)}; mean max_v of 3 seeds **{best7['value']:.3f}**. "
    f"Among the 10 best evaluations, **{rising:.0%}** have a *rising* α (α_end > α_start)."
))

# %% slideshow={"slide_type": "subslide"}
fig, axes = plt.subplots(2, 4, figsize=(15, 7), layout="constrained")
for ax, (k, name) in zip(axes.ravel(), enumerate(bounds7)):
    sc = ax.scatter(np.arange(len(bo7.y)), params7[:, k], c=bo7.y, cmap="viridis", s=18)
    ax.axvline(bo7.n_init - 0.5, color="gray", ls=":")
    ax.set(title=name, xlabel="evaluation", yscale="log" if name in ("alpha_start", "alpha_end", "alpha_decay", "eps_decay") else "linear")
ax = axes[1, 3]
ax.scatter(params7[:, 0], params7[:, 1], c=bo7.y, cmap="viridis", s=18)
ax.plot([0.05, 1], [0.05, 1], "k--", lw=0.8)
ax.plot(params7[top, 0], params7[top, 1], "o", mfc="none", mec="r", ms=9, label="10 best")
ax.set(xscale="log", yscale="log", xlabel="α start", ylabel="α end", title="above the line: rising α")
ax.legend(fontsize=8)
fig.colorbar(sc, ax=axes, label="mean max_v (3 seeds)", shrink=0.8)
fig.suptitle("7-D Bayesian optimization of the Q-learning recipe, 100,000 steps (dotted line: end of the Latin-hypercube start)",
             fontweight="bold")
plotting.save(fig, "bo_7d.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# One search is one draw: its top 10 are not ten independent votes, they are the neighbourhood one search
# settled into. So the unit of "the BO picks" is the search. We repeat the 7-D search twice more here, on
# independent random streams, and the build runs five more (`crawlerlib.course.evidence.act05`, the same search
# on streams of its own): eight searches, each counted once.

# %% slideshow={"slide_type": "-"}
def repeat_search7(k):
    """The 7-D search again, on the k-th independent stream (its own evaluation seeds and BO seed)."""
    return hpo.bayes_opt(lambda p: max_v(seeds(3, start=50 + 3 * k), BUDGET7, **recipe(p)).mean(), bounds7,
                         log=("alpha_start", "alpha_end", "alpha_decay", "eps_decay"), n_init=15, n_iter=45,
                         seed=seed(12 + k), progress=True)


repeats7 = [repeat_search7(0)]

# %% slideshow={"slide_type": "subslide"}
repeats7.append(repeat_search7(1))
stored7 = evidence.load("act5_searches_7d")  # five more searches, computed by the build (else here, slowly)
assert stored7["names"] == list(bounds7) and act05.BOUNDS7 == bounds7 and act05.BUDGET7 == BUDGET7
searches7 = ([dict(params=b.params, y=b.y, winner={k: float(b.best[k]) for k in bounds7}, value=b.best["value"])
              for b in [bo7, *repeats7]]
             + [dict(params=np.array(s["params"]), y=np.array(s["y"]), winner=s["winner"], value=max(s["y"]),
                     fresh={k: np.array(v) for k, v in s["fresh"].items()}) for s in stored7["searches"]])
rising_each = np.array([np.mean(s["params"][top10(s["params"], s["y"]), 1] > s["params"][top10(s["params"], s["y"]), 0])
                        for s in searches7])
display(Markdown(f"Share of the top 10 with a rising α, search by search ({len(searches7)} searches): "
                 + ", ".join(f"{r:.0%}" for r in rising_each)
                 + f". The searches' winners rise in **{sum(s['winner']['alpha_end'] > s['winner']['alpha_start'] for s in searches7)}** "
                   f"of {len(searches7)}."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Re-evaluating with more seeds
#
# Each BO evaluation averages only 3 seeds, so "the best of 60 evaluations" is partly the luckiest of
# 60. We re-run every search's winner on 20 fresh seeds, and alongside it the same recipe with α held
# *constant* (at its start and at its end value); and the sweep along the decay at α = 0.5 at the same
# budget (the build's), on the same seeds.

# %% slideshow={"slide_type": "subslide"}
for s in searches7[:3]:  # the live searches' winners; the build re-evaluated its own
    s["fresh"] = {k: np.array(v) for k, v in act05.re_evaluate(mdp, s["winner"]).items()}
stored_sweep = evidence.load("act5_sweep_100k")
sweep100 = np.array(stored_sweep["max_v"])
sweep100_index = int(np.argmax(sweep100.mean(axis=1)))
sweep100_runs, sweep100_decay = sweep100[sweep100_index], stored_sweep["decays"][sweep100_index]
fresh_w = np.array([s["fresh"]["winner"].mean() for s in searches7])
fresh_flat = np.array([max(s["fresh"]["flat_start"].mean(), s["fresh"]["flat_end"].mean()) for s in searches7])
rows = ["| search | winner's 3-seed score | α | winner, 20 fresh seeds | α constant at start | α constant at end |",
        "| ---: | ---: | --- | ---: | ---: | ---: |"]
for k, s in enumerate(searches7):
    up = s["winner"]["alpha_end"] > s["winner"]["alpha_start"]
    rows.append(f"| {k + 1} | {s['value']:.3f} | {s['winner']['alpha_start']:.2f} → {s['winner']['alpha_end']:.2f} "
                f"({'rising' if up else 'falling'}) | {fresh_w[k]:.3f} | {s['fresh']['flat_start'].mean():.3f} | "
                f"{s['fresh']['flat_end'].mean():.3f} |")
display(Markdown("\n".join(rows) + f"\n\nThe α = 0.5 sweep's best at {BUDGET7:,} steps (decay {sweep100_decay:,}) scores "
                 f"**{sweep100_runs.mean():.3f}** on the same 20 seeds."))

# %% slideshow={"slide_type": "subslide"}
optimism = np.array([s["value"] for s in searches7]) - fresh_w
# the 2-D search, at its own 50,000 steps, against the 50k sweep of section 1, on the same fresh seeds
two_d_runs = max_v(CHECK_SEEDS, alpha=best2["alpha"], gamma=0.95, eps_decay=int(best2["decay"]))
two_d, sweep_value = two_d_runs.mean(), sweep.max_v[sweep_best.index].mean()
crawls = fresh_w >= 0.3
start_crawls = np.array([np.any(s["y"][:15] >= 0.3) for s in searches7])  # a crawling point among the 15 Latin-hypercube starts
display(Markdown(
    f"On fresh seeds the winners score a median **{np.median(fresh_w):.3f}**, {np.median(optimism):.3f} below their "
    f"3-seed scores (median over the {len(searches7)} searches): the winner's curse of a noisy search. "
    f"{int(crawls.sum())} of the {len(searches7)} winners crawl (max_v ≥ 0.3 on fresh seeds), the others barely move: a "
    f"7-D search finds the crawling recipes or it does not. "
    + ("It finds them mostly when its start does: "
       if (start_crawls & crawls).sum() * (~start_crawls).sum() > (~start_crawls & crawls).sum() * start_crawls.sum()
       else "Its start does not decide which: ")
    + f"{int((start_crawls & crawls).sum())} of the {int(start_crawls.sum())} searches with a crawling point among their 15 "
    f"Latin-hypercube starts have a crawling winner, and {int((~start_crawls & crawls).sum())} of the "
    f"{int((~start_crawls).sum())} without one. A search whose evaluations all lie on the flat plain at max_v ≈ "
    f"{np.median(fresh_w[~crawls]) if np.any(~crawls) else np.nan:.2f} sees a landscape with nothing to climb, and EI "
    "spends its budget on noise. Against the same recipe "
    f"with α held constant (the better of its start and end values), a winner gains a median "
    f"{np.median(fresh_w - fresh_flat):+.3f}. The 100,000-step sweep's best, {sweep100_runs.mean():.3f}, is "
    + ("below" if np.median(fresh_w) > sweep100_runs.mean() else "above")
    + f" the median winner. At 50,000 steps the 2-D winner (α = {best2['alpha']:.2f}) scores {two_d:.3f} and the "
    f"α = 0.5 sweep's best {sweep_value:.3f}: the sweep never varied α, and α = 0.5 is not this recipe's best learning "
    "rate at 50,000 steps."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Robbins–Monro.** The study notes that a rising α contradicts the textbook's conditions for the
# convergence of stochastic approximation: the steps must add up to infinity (Σ α = ∞, so the estimates can
# travel anywhere) but their squares must not (Σ α² < ∞, so the noise dies out). A linear schedule that
# rises from α_start to α_end and then stays there has α_t ≥ α_start > 0 at every step, so both sums grow
# at least like N·α_start²: the second condition fails. So does it for a *constant* α, the course's own
# recipe: Robbins–Monro asks for a step size that tends to zero, and no schedule of this act's does.

# %% slideshow={"slide_type": "subslide"}
import math  # partial sums by hand, exactly in order (no array reductions)

rm = max((s["winner"] for s in searches7 if s["winner"]["alpha_end"] > s["winner"]["alpha_start"]),
         key=lambda w: w["alpha_end"] - w["alpha_start"], default=None)
rm = rm or {"alpha_start": 0.1, "alpha_end": 1.0, "alpha_decay": 10_000}  # no rising winner: a rising schedule anyway


def alpha_at(t, w):
    return w["alpha_start"] + (w["alpha_end"] - w["alpha_start"]) * min(t / int(w["alpha_decay"]), 1.0)


def partial_sums(w, n):
    """Σ α_t and Σ α_t² over the first n steps: the ramp term by term, the constant tail in closed form."""
    ramp = min(n, int(w["alpha_decay"]))
    s1 = math.fsum(alpha_at(t, w) for t in range(ramp)) + (n - ramp) * w["alpha_end"]
    s2 = math.fsum(alpha_at(t, w) ** 2 for t in range(ramp)) + (n - ramp) * w["alpha_end"] ** 2
    return s1, s2


horizons = [10 ** 5, 10 ** 6, 10 ** 7, 10 ** 8]
sums = [partial_sums(rm, n) for n in horizons]
squares_grow = all(b[1] >= 9 * a[1] for a, b in zip(sums, sums[1:]))  # ×10 the steps, ≥ ×9 the sum: no limit
display(Markdown(
    f"For the most steeply rising winner (α {rm['alpha_start']:.2f} → {rm['alpha_end']:.2f} over {int(rm['alpha_decay']):,} "
    "steps), Σ α² over the first 10⁵, 10⁶, 10⁷, 10⁸ steps: " + ", ".join(f"{s2:,.0f}" for _, s2 in sums)
    + f", growing ten-fold with the steps, as N·α_end² = N·{rm['alpha_end'] ** 2:.3f} does: the sum diverges."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 5.2: which step sizes would do?** Consider the family α_t = 1/(t + 1)^p, for p ≥ 0 (p = 0
# is a constant α). Write `satisfies_robbins_monro(p)`: True when both conditions hold, Σ α = ∞ and
# Σ α² < ∞, else False. Derive the range of p first; the partial sums above are one way to test a guess.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def satisfies_robbins_monro(p):
    """Whether α_t = 1/(t + 1)^p has Σ α = ∞ and Σ α² < ∞."""
    # BEGIN SOLUTION
    return p <= 1 and 2 * p > 1
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("5.2", satisfies_robbins_monro)
# exercises.hint("5.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("5.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# BO is also model-free, in a different sense: the GP models the *hyperparameter landscape*, not the
# crawler. We are using a model where one is optional, and not learning one of the world, where it would
# have helped most (acts 13 and 14).

# %% slideshow={"slide_type": "subslide"}
recap([
    "BO models the landscape of hyperparameters with a GP and picks the next point by Expected Improvement; "
    "the posterior and EI are a few lines of linear algebra, checked against the library.",
    f"Over three 2-D searches, {late_near.mean():.0%} of EI's late choices lie within ×2 of the sweep's best decay "
    f"({sweep_decay:,}).",
    f"{len(searches7)} 7-D searches at {BUDGET7:,} steps: their winners score a median {np.median([s['value'] for s in searches7]):.3f} "
    f"on their 3 seeds and {np.median(fresh_w):.3f} on 20 fresh ones: the winner's curse of a noisy search.",
    f"A rising α rises in {np.mean(rising_each):.0%} of a search's top 10 on average (search by search: "
    + ", ".join(f"{r:.0%}" for r in rising_each) + "); it breaks Robbins–Monro, as does any α that does not fall to 0.",
    f"Moving α beats the α = 0.5 sweep at 50,000 steps: the 2-D winner scores {two_d:.3f} against {sweep_value:.3f}. "
    "Tuning helps a model-free agent, but within its plateau.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=5, title="Bayesian optimization")
SETUP = ("each BO evaluation the mean max_v of 3 seeds; re-evaluation on 20 fresh seeds (the course's choices: the study "
         "states none); intervals: 90 % bootstrap")
SETUP7 = (f"{len(searches7)} 7-D searches (α and ε schedules, γ) at {BUDGET7:,} steps, each on its own stream (3 live, "
          f"{len(searches7) - 3} by the build), the search as the unit; " + SETUP)
mean_ci = lambda v: stats.bootstrap_interval(v, np.mean)  # noqa: E731


def relative_gain(a, b):
    """1 − mean(b) / mean(a) for paired per-seed scores, with a bootstrap over the pairs."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    index = np.arange(a.size, dtype=float)
    gain = lambda i, axis=-1: 1 - b[i.astype(int)].mean(axis=axis) / a[i.astype(int)].mean(axis=axis)  # noqa: E731
    return stats.bootstrap_interval(index, gain)


# one search is one draw, so the search is the unit: each search's share of late choices near the sweep's best decay,
# on this page's three searches and the build's (evidence "act5_searches_2d"), averaged with a bootstrap over searches
late_each = [b.params[-10:, 1] for b in [bo2, *repeats2]] + [np.array(d) for d in evidence.load("act5_searches_2d")["late_decays"]]
near_each = np.array([np.mean((d > sweep_decay / 2) & (d < sweep_decay * 2)) for d in late_each])
check.add("C5.1", "EI concentrates where the sweep pointed", "yes",
          claims.at_least(f"share of a search's last 10 choices within ×2 of the sweep's best decay, mean of {len(near_each)} searches",
                          mean_ci(near_each), 0.5, "≥ 50 % (most of them, search after search)"),
          setup="budget 50,000 steps; " + SETUP + f"; 2-D search (α, ε decay), γ = 0.95, run {len(near_each)} times on "
                f"independent streams (3 on this page, {len(near_each) - 3} by the build), the search as the unit; the sweep's "
                f"best decay {sweep_decay:,}",
          measured="search by search: " + ", ".join(f"{r:.0%}" for r in near_each),
          settle="more searches: where EI ends up differs from one search to the next",
          quote="After about 40 iterations the GP has carved out a smooth posterior surface, and the EI is concentrating "
                "right where the prior sweep said.")
check.add("C5.2", "the 7-D BO consistently prefers a rising α", "rising α",
          claims.at_least("share of a search's 10 best evaluations with α_end > α_start, mean over searches",
                          mean_ci(rising_each), 0.6, "≥ 60 % (a clear majority, search after search)"),
          setup=SETUP7, measured="rising α among the top 10: " + ", ".join(f"{r:.0%}" for r in rising_each) + " by search",
          quote="The BO produces an interesting result — it consistently picks α schedules that go up through training, "
                "not down.",
          settle=f"the interval over {len(searches7)} searches is too wide to decide; about four times the searches (30 "
                 "7-D searches, some 60 s of compute) would narrow it by half")
up = np.array([s["winner"]["alpha_end"] > s["winner"]["alpha_start"] for s in searches7])
chosen = up & crawls if np.any(up & crawls) else up
if not np.any(chosen):  # no search's winner rises: the effect to wash out is every winner's schedule
    chosen = np.ones(len(searches7), dtype=bool)
flat_of = lambda s: max((s["fresh"]["flat_start"], s["fresh"]["flat_end"]), key=np.mean)  # noqa: E731
gain = relative_gain(np.concatenate([s["fresh"]["winner"] for s, c in zip(searches7, chosen) if c]),
                     np.concatenate([flat_of(s) for s, c in zip(searches7, chosen) if c]))
check.add("C5.3", "with more seeds the rising-α effect mostly washes out", "washes out",
          claims.at_most("rising α's relative gain over the same recipe with α constant (better end), fresh seeds",
                         gain, 0.1, "≤ 10 % of the winner's score (no material advantage left; the threshold is the course's)"),
          setup=SETUP7 + "; on the winners that rise and crawl (max_v ≥ 0.3 on fresh seeds), "
                         "their 20 fresh seeds pooled",
          measured=f"{int(chosen.sum())} winner(s) " + ("rising and crawling" if np.any(up & crawls) else
                                                        "rising (none crawls)" if np.any(up) else "(none rises)")
                   + f": relative gain {gain[0]:+.1%} [{gain[1]:+.1%}, {gain[2]:+.1%}]",
          quote="With more seeds the rising-α effect mostly washes out.",
          settle="too few winners crawl to decide it: more 7-D searches, until two or three winners crawl")
vs_sweep = np.array([np.mean(s["fresh"]["winner"] - sweep100_runs) for s in searches7])  # the same 20 seeds
check.add("C5.4", "BO's best ≈0.34, not better than the sweep's 0.38; adding dimensions hurt", "0.34 vs 0.38",
          [claims.near("7-D winner on fresh seeds, mean over searches", mean_ci(fresh_w), 0.34, rel=0.2),
           claims.at_most("7-D winner − the sweep's best on the same fresh seeds, mean over searches",
                          mean_ci(vs_sweep), 0.0, "≤ 0 (not better than the sweep)")],
          setup=SETUP7 + f"; the sweep: α = 0.5, γ = 0.95, {len(stored_sweep['decays'])} decays at {BUDGET7:,} steps "
                         f"(its best {sweep100_runs.mean():.3f}, decay {sweep100_decay:,}) on the same fresh seeds",
          measured=f"7-D winners {np.median(fresh_w):.3f} (median; {int(crawls.sum())} of {len(searches7)} crawl) vs the sweep's "
                   f"{sweep100_runs.mean():.3f}",
          quote="with BO-found hyperparameters the agent reaches max_v ≈ 0.34 — not better than the simple swept schedule's "
                "0.38. Adding dimensions hurt us.",
          note="what a 7-D search finds is all or nothing: its winner crawls, at about twice the sweep, or it does not "
               "crawl at all; the mean over searches weighs how often each happens",
          settle=f"the searches split ({int(crawls.sum())} of {len(searches7)} winners crawl): how often a search finds the "
                 "crawling recipe decides both parts; about 30 7-D searches would pin that rate to ±15 %")
rm_sums = "; ".join(f"N = 10^{int(math.log10(n))}: Σα {s1:,.0f}, Σα² {s2:,.0f}" for n, (s1, s2) in zip(horizons, sums))
check.by_construction("C5.5", "a rising α violates Robbins–Monro (Σα = ∞, Σα² < ∞)", "violates Σα² < ∞",
                      f"the most steeply rising winner, α {rm['alpha_start']:.2f} → {rm['alpha_end']:.2f}: {rm_sums}",
                      holds=bool(rm["alpha_end"] > rm["alpha_start"] > 0 and squares_grow),
                      setup="a linear α schedule rising to α_end and then constant: α_t ≥ α_start > 0, so Σα² ≥ N·α_start² → ∞ "
                            "(partial sums by hand, math.fsum)",
                      quote="A rising α violates the second condition.",
                      note="true of any α that does not fall to 0, the constant α = 0.5 of the course's recipe included")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
assert len(bo2.y) == 40 and len(bo7.y) == 60 and len(searches7) >= 5
assert np.median(optimism) > -0.05                       # the searches' best is not an underestimate
assert np.isfinite(fresh_w).all() and fresh_w.min() > 0
check.expect({"C5.1": HOLDS, "C5.2": INCONCLUSIVE, "C5.3": HOLDS, "C5.4": INCONCLUSIVE, "C5.5": BY_CONSTRUCTION})
assert two_d > sweep_value                               # BO in 2-D beats the α = 0.5 sweep at 50k by moving α
