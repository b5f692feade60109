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

from crawlerlib import CrawlerMDP, agents, hpo, metrics, plotting, seed, seeds, stats
from crawlerlib.agents import schedules
from crawlerlib.course import claims, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
BUDGET = 50_000
BO_SEEDS = seeds(3)     # each evaluation: the mean max_v of 3 seeds, as noisy as a real search
CHECK_SEEDS = seeds(20, start=100)  # re-evaluation: 20 fresh seeds


def max_v(seeds, **config):
    return metrics.max_velocity(agents.q_learning(mdp, budget=BUDGET, seeds=seeds, **config).rewards)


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
sweep_decays = np.unique(np.geomspace(5_000, 200_000, 12).astype(int))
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
# and Expected Improvement over the best value so far f⁺, with z = (μ − f⁺)/σ, is
# EI(x) = (μ − f⁺) Φ(z) + σ φ(z): large where the mean is high *or* the uncertainty is. Φ and φ are the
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

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Seven dimensions: the shape of the schedule
#
# Now the search covers the whole recipe: a linear α schedule (start, end, length), γ, and a linear
# ε schedule (start, end, length). Fifteen Latin-hypercube points, then 45 EI steps.

# %% slideshow={"slide_type": "subslide"}
bounds7 = {"alpha_start": (0.05, 1.0), "alpha_end": (0.05, 1.0), "alpha_decay": (1_000, 100_000), "gamma": (0.8, 0.995),
           "eps_start": (0.5, 1.0), "eps_end": (0.0, 0.2), "eps_decay": (1_000, 200_000)}


def recipe(p):
    return dict(alpha=schedules.linear(p["alpha_start"], p["alpha_end"], int(p["alpha_decay"])), gamma=p["gamma"],
                epsilon=schedules.linear(p["eps_start"], p["eps_end"], int(p["eps_decay"])))


bo7 = hpo.bayes_opt(lambda p: max_v(BO_SEEDS, **recipe(p)).mean(), bounds7,
                    log=("alpha_start", "alpha_end", "alpha_decay", "eps_decay"), n_init=15, n_iter=45, seed=seed(11),
                    progress=True)
params7 = bo7.params
top = np.argsort(bo7.y)[::-1][:10]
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
fig.suptitle("7-D Bayesian optimization of the Q-learning recipe (dotted line: end of the Latin-hypercube start)", fontweight="bold")
plotting.save(fig, "bo_7d.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# One search is one draw: its top 10 are not ten independent votes. So we repeat the 7-D search
# twice more, on independent random streams, and count rising α among the top 10 of all three.

# %% slideshow={"slide_type": "-"}
def repeat_search7(k):
    """The 7-D search again, on the k-th independent stream (its own evaluation seeds and BO seed)."""
    return hpo.bayes_opt(lambda p: max_v(seeds(3, start=50 + 3 * k), **recipe(p)).mean(), bounds7,
                         log=("alpha_start", "alpha_end", "alpha_decay", "eps_decay"), n_init=15, n_iter=45,
                         seed=seed(12 + k), progress=True)


repeats7 = [repeat_search7(0)]

# %% slideshow={"slide_type": "subslide"}
repeats7.append(repeat_search7(1))
rising_each = [np.mean(b.params[np.argsort(b.y)[::-1][:10], 1] > b.params[np.argsort(b.y)[::-1][:10], 0])
               for b in [bo7, *repeats7]]
rising_pooled = np.concatenate([b.params[np.argsort(b.y)[::-1][:10], 1] > b.params[np.argsort(b.y)[::-1][:10], 0]
                                for b in [bo7, *repeats7]])
display(Markdown("Share of the top 10 with a rising α, by search: " + ", ".join(f"{r:.0%}" for r in rising_each)
                 + f"; pooled over the three searches: **{rising_pooled.mean():.0%}**."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Re-evaluating with more seeds
#
# Each BO evaluation averages only 3 seeds, so "the best of 60 evaluations" is partly the luckiest of
# 60. We re-run the 7-D winner on 20 fresh seeds, and alongside it the same recipe with α held
# *constant* (at its start and at its end value), and the sweep's best configuration.

# %% slideshow={"slide_type": "subslide"}
winner = {k: best7[k] for k in bounds7}
flat_start = winner | {"alpha_end": winner["alpha_start"]}
flat_end = winner | {"alpha_start": winner["alpha_end"]}
check_runs = {"7-D BO winner": max_v(CHECK_SEEDS, **recipe(winner)),
              "same, α constant at its start": max_v(CHECK_SEEDS, **recipe(flat_start)),
              "same, α constant at its end": max_v(CHECK_SEEDS, **recipe(flat_end)),
              "2-D BO winner": max_v(CHECK_SEEDS, alpha=best2["alpha"], gamma=0.95, eps_decay=int(best2["decay"])),
              f"sweep's best (α 0.5, decay {sweep_decay:,})": sweep.max_v[sweep_best.index]}
rows = ["| configuration | mean max_v, 20 fresh seeds | ± s.e. |", "| --- | ---: | ---: |"]
for name, v in check_runs.items():
    rows.append(f"| {name} | {v.mean():.3f} | {v.std(ddof=1) / np.sqrt(len(v)):.3f} |")
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
w = check_runs["7-D BO winner"]
flat_best = max(check_runs["same, α constant at its start"].mean(), check_runs["same, α constant at its end"].mean())
se = w.std(ddof=1) / np.sqrt(len(w))
optimism = best7["value"] - w.mean()
sweep_value = check_runs[f"sweep's best (α 0.5, decay {sweep_decay:,})"].mean()
two_d = check_runs["2-D BO winner"].mean()
rising_helps = w.mean() > flat_best + 2 * se
display(Markdown(
    f"The winner's 3-seed score was {best7['value']:.3f}; on 20 fresh seeds it scores **{w.mean():.3f}** "
    f"({abs(optimism):.3f} {'lower' if optimism > 0 else 'higher'}), the winner's curse of a noisy search. The same recipe with α "
    f"held constant at its *end* value scores {check_runs['same, α constant at its end'].mean():.3f}, and at its start value "
    f"{check_runs['same, α constant at its start'].mean():.3f}. "
    + ("The rising schedule is no advantage: what the search was reaching for is a high learning rate, and α "
       "constant at the high end does as well or better. "
       if not rising_helps else
       f"The rising schedule is ahead, but by {w.mean() - flat_best:.3f}, next to nothing: on fresh seeds the effect "
       f"mostly washes out" + (", and the winner itself barely crawls. " if w.mean() < 0.15 else ". "))
    + f"For comparison, the 2-D winner (α = {best2['alpha']:.2f}) scores {two_d:.3f} and the sweep's best (α = 0.5) {sweep_value:.3f}: "
    f"the sweep never varied α, and α = 0.5 is not this recipe's best learning rate at 50,000 steps."
))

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
    f"The 7-D search's winner scores {best7['value']:.3f} on its 3 seeds and {w.mean():.3f} on 20 fresh ones: the "
    "winner's curse of a noisy search.",
    f"Moving α beats the α = 0.5 sweep: the 2-D winner scores {two_d:.3f} against {sweep_value:.3f}. Tuning helps a "
    "model-free agent, but within its plateau.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=5, title="Bayesian optimization")
SETUP = ("budget 50,000 steps; each BO evaluation the mean max_v of 3 seeds; re-evaluation on 20 fresh seeds "
         "(all three the course's choices: the study states none); intervals: 90 % bootstrap")
mean_ci = lambda v: stats.bootstrap_interval(v, np.mean)  # noqa: E731
check.add("C5.1", "EI concentrates where the sweep pointed", "yes",
          claims.at_least("share of EI's last 10 choices within ×2 of the sweep's best decay, three searches pooled",
                          stats.proportion(late_near), 0.5,
                          "≥ 50 % (most of them)"),
          setup=SETUP + f"; 2-D search (α, ε decay), γ = 0.95, run three times on independent streams; the sweep's best "
                        f"decay {sweep_decay:,}")
check.add("C5.2", "the 7-D BO prefers a rising α", "rising α",
          claims.at_least("share of the 10 best evaluations with α_end > α_start, three searches pooled",
                          stats.proportion(rising_pooled), 0.6, "≥ 60 % (a clear majority)"),
          setup=SETUP + "; 7-D search over the α and ε schedules and γ, run three times on independent streams",
          measured="rising α among the top 10: " + ", ".join(f"{r:.0%}" for r in rising_each) + " by search")
flat_runs = max((check_runs["same, α constant at its start"], check_runs["same, α constant at its end"]), key=np.mean)
check.add("C5.3", "with more seeds the rising-α effect mostly washes out", "washes out",
          claims.at_most("winner − the same recipe with α constant (better end), per fresh seed", mean_ci(w - flat_runs), 0.02,
                         "≤ 0.02 (no material advantage left)"),
          setup=SETUP, measured=f"rising α {w.mean():.3f} vs best constant α {flat_best:.3f}, 20 fresh seeds")
sweep_runs = check_runs[f"sweep's best (α 0.5, decay {sweep_decay:,})"]
best_bo = max((w, check_runs["2-D BO winner"]), key=np.mean)
check.add("C5.4", "BO's best ≈0.34, not better than the sweep's 0.38", "0.34 vs 0.38",
          [claims.near("7-D BO winner", mean_ci(w), 0.34, rel=0.2),
           claims.at_most("best BO winner − sweep's best, per fresh seed", mean_ci(best_bo - sweep_runs), 0.0,
                          "≤ 0 (not better than the sweep)")],
          setup=SETUP, measured=f"7-D {w.mean():.3f}, 2-D {two_d:.3f} vs sweep {sweep_value:.3f} (20 fresh seeds each)",
          note="the 2-D search beats the sweep by varying α, which the sweep held at 0.5")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
assert len(bo2.y) == 40 and len(bo7.y) == 60
assert optimism > -0.05                                  # the search's best is not an underestimate
assert np.isfinite(w).all() and w.mean() > 0
# This 7-D search's outcome turns on its random stream (with an earlier stream its winner crawled at
# 0.28 and the rising α was no advantage); the verdicts are pinned so that CI notices when they flip.
check.expect({"C5.1": "holds", "C5.2": "holds", "C5.3": "holds", "C5.4": "does not hold"})
assert two_d > sweep_value                               # BO in 2-D beats the α = 0.5 sweep by moving α
