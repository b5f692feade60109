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
# # Act 7 · The schedule cliff
#
# A six-point grid hides the shape of a landscape. The study samples the ε decay densely, 50 agents
# at fixed α and γ, and reports a **cliff**: stuck below a decay of
# about 22,000 (mean velocity ≈ 0.002), crawling above it (≈ 0.08). An evolutionary loop that
# contracts a band of decays around its best survivors then converges near 30,000. The study does not
# say which α, γ or budget; the course uses its first recipe (α = 0.5, γ = 0.95) and a 50,000-step
# budget, the budget of its sweeps in act 4.
#
# > **New words in this act:**
# > * **cliff**: a decay below which (almost) no seed learns to crawl and above which most do: a sharp step
# >   in the landscape, not a slope;
# > * **landscape**: the score as a function of a hyperparameter, here mean_v against the ε decay;
# > * **evolutionary search**: sample candidates, keep the best (the *survivors*), sample again near them;
# > * **band**: the interval of decays the evolutionary loop samples from, contracted around its survivors.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * to locate a sharp transition in a noisy landscape, with seeds;
# * how a simple evolutionary search behaves on such a landscape;
# * to watch the cliff live, with the schedule explorer.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, elementary, hpo, metrics, planning, plotting, seed, seeds, stats, widgets
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
RECIPE = dict(alpha=0.5, gamma=0.95)
BUDGET = 50_000

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise, before the sweep
#
# **Exercise 7.1: where is the cliff?** Given ε decays in increasing order and the median velocity
# each reached, return the first decay whose velocity reaches `threshold`, the edge this act's
# gradient sweep finds, or `None` if none does.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def first_above(decays, velocity, threshold):
    """The first decay (in increasing order) whose velocity reaches ``threshold``, or None."""
    # BEGIN SOLUTION
    above = np.flatnonzero(np.asarray(velocity) >= threshold)
    return int(decays[above[0]]) if above.size else None
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("7.1", first_above)
# exercises.hint("7.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("7.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Fifty decays, five seeds each

# %% slideshow={"slide_type": "subslide"}
decays = np.unique(elementary.geomspace(2_000, 150_000, 50).astype(int))
gradient = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(d), **RECIPE) for d in decays], seeds=seeds(5))
mean_v = gradient.mean_v
crawling = (mean_v > 0.02).mean(axis=1)  # fraction of seeds that moved at all
cliff = stats.first_reaching(decays, crawling, 0.5)  # exercise 7.1's rule: the first decay where half the seeds move
below, above = mean_v[decays < (cliff or np.inf)], mean_v[(decays >= (cliff or np.inf)) & (decays <= 1.5 * (cliff or 0))]

fig, ax = plt.subplots(figsize=(9, 4.5))
n_seeds = mean_v.shape[1]  # seeds a decay
points = ax.scatter(np.repeat(decays, n_seeds), mean_v.ravel(), c=np.log10(np.repeat(decays, n_seeds)), cmap="viridis", s=14, alpha=0.6)
ax.plot(decays, mean_v.mean(axis=1), color="k", lw=1, label=f"mean of {n_seeds} seeds")
if cliff:
    ax.axvline(cliff, color="#d62728", ls="--", label=f"cliff: half the seeds move from decay {cliff:,}")
ax.axvline(22_000, color="gray", ls=":", label="study: cliff ≈ 22,000")
ax.axvline(BUDGET, color="k", lw=0.6, alpha=0.5, label="decay = budget")
fig.colorbar(points, ax=ax, label="log10 ε decay")
ax.set(xscale="log", xlabel="ε decay length (steps, log scale)", ylabel="mean velocity over the run",
       title=f"50 decays × 5 seeds at a {BUDGET:,}-step budget (α = 0.5, γ = 0.95)")
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
plotting.save(fig, "gradient_sweep.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"Below decay {cliff:,} the agents are stuck: mean velocity **{np.mean(below):.4f}** (median {np.median(below):.4f}). "
    f"From there to 1.5× that decay they move: mean velocity **{np.mean(above):.3f}**. The transition is sharp, a cliff "
    f"as the study says, but it sits at **{cliff:,}**, not 22,000, beyond the budget itself: with this recipe, ε must "
    f"still be exploring when training ends."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 7.2: locating the cliff by bisection.** The sweep above spends 5 seeds on each of 50
# decays. A cliff is a single edge, so it can be hunted instead: probe the decay at the geometric
# midpoint of a bracket [low, high] that holds the cliff, and keep the half where the seeds' behaviour
# changes. Write `probes_needed(low, high, ratio)`: the fewest probes that shrink the bracket until
# high/low ≤ `ratio` (0 if it is that narrow already). Design it on paper first; the cell after the
# check prices both experiments.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def probes_needed(low, high, ratio):
    """The fewest probes at the geometric midpoint that shrink [low, high] until high / low ≤ ratio."""
    # BEGIN SOLUTION
    probes = 0
    while high / low > ratio:
        low = (low * high) ** 0.5  # either half: both are the same ratio wide
        probes += 1
    return probes
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("7.2", probes_needed)
# exercises.hint("7.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("7.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "-"}
grid_step = float(decays[-1] / decays[0]) ** (1 / (len(decays) - 1))  # the sweep's ratio between neighbouring decays
near = (decays >= (cliff or np.inf)) & (decays <= 1.5 * (cliff or 0))  # the decays just above the cliff
share_near = float(crawling[near].mean()) if near.any() else float("nan")
if exercises.ready("7.2", probes_needed):
    probes = probes_needed(int(decays[0]), int(decays[-1]), grid_step)
    display(Markdown(
        f"To place the cliff within one grid step (×{grid_step:.3f}) between {decays[0]:,} and {decays[-1]:,}, bisection "
        f"needs **{probes} probes**, {n_seeds * probes} runs at {n_seeds} seeds a probe, against the sweep's {n_seeds * len(decays)}. The "
        "catch is that every probe must decide which half holds the cliff from its seeds alone. Just above the cliff "
        f"(decays {cliff:,} to {int(1.5 * cliff):,}) a share **{share_near:.2f}** of the seeds move, so a probe there "
        "can read 'stuck' by chance and send the search into the wrong half, for good. The sweep's many neighbouring "
        "decays are what let the claim check below resample the seeds and put an interval on the cliff."
    ) if cliff else Markdown(f"Bisection would need {probes} probes; this sweep found no cliff to locate."))
else:
    display(Markdown(f"*Finish exercise 7.2 above: the count it gives is then set beside the sweep's {5 * len(decays)} "
                     "runs.*"))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. The evolutionary band loop
#
# Ten decays are sampled log-uniformly in a band, each scored by its mean velocity over 5 seeds; the best three
# survive, and the next band spans them (widened a little so it can still move). Five generations.

# %% slideshow={"slide_type": "subslide"}
def score(values):
    result = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(v), **RECIPE) for v in values], seeds=seeds(5), progress=False)
    return result.mean_v.mean(axis=1)


trajectory = hpo.evolve_band(score, low=2_000, high=150_000, population=10, generations=5, keep=0.3, seed=seed(7))
fig, ax = plt.subplots(figsize=(8, 4.5))
for g, ((lo, hi), values, scores) in enumerate(zip(trajectory.bands, trajectory.samples, trajectory.scores)):
    ax.plot([g, g], [lo, hi], color="#cccccc", lw=10, solid_capstyle="butt", zorder=1)
    ax.scatter(np.full(len(values), g), values, c=scores, cmap="viridis", vmin=0, vmax=max(map(max, trajectory.scores)),
               s=40, zorder=2, edgecolor="k", lw=0.3)
ax.plot(range(len(trajectory.bands)), trajectory.centre, "r.-", label="band centre (geometric)")
ax.axhline(30_000, color="gray", ls=":", label="study: converges ≈ 30,000")
ax.set(yscale="log", xlabel="generation", ylabel="ε decay (log scale)", xticks=range(len(trajectory.bands)),
       title="Evolutionary band loop: grey = band, dots = samples coloured by mean velocity")
ax.legend(fontsize=8)
fig.tight_layout()
plotting.save(fig, "gradient_sweep_trajectory.png")
plt.show()
final = trajectory.centre[-1]
display(Markdown(f"After five generations the band is {trajectory.bands[-1][0]:,.0f}–{trajectory.bands[-1][1]:,.0f}, "
                 f"centred at **{final:,.0f}**."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Watch the cliff live
#
# The schedule explorer trains five Q-learners with the decay and budget you choose and redraws their median
# learning curve. Move the decay across the cliff and watch the curve fall off it.

# %% slideshow={"slide_type": "subslide"}
explorer = widgets.ScheduleExplorer(mdp, seeds=seeds(5), alpha=0.5, gamma=0.95)
explorer.show()

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The landscape along the ε decay has a cliff: stuck below **{cliff:,}** (mean v {np.mean(below):.4f}), crawling "
    f"above ({np.mean(above):.3f}).",
    f"The cliff sits at {cliff:,}, not 22,000, beyond the {BUDGET:,}-step budget: ε must still be exploring when training ends.",
    f"The evolutionary band loop converges to {final:,.0f}, on the crawling side of the cliff.",
    "The cliff is a property of random-walk exploration on this task; act 13's directed exploration does not need it.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=7, title="The schedule cliff")
SETUP = "α = 0.5, γ = 0.95, budget 50,000, 50 decays × 5 seeds (α, γ and the budget are the course's choices)"


# five seeds a decay decide "half the seeds move" by one seed: the claim reads the cliff on 30 seeds a decay, the
# page's 5 and 25 more computed in the build (evidence/act07.py)
from crawlerlib.course.evidence import act07 as act07_evidence  # noqa: E402

more_cliff = evidence.load("cliff_more_seeds")
assert more_cliff["decays"] == decays.tolist() and act07_evidence.RECIPE == RECIPE and act07_evidence.BUDGET == BUDGET
mean_v30 = np.hstack([mean_v, np.array(more_cliff["mean_v"])])


def cliff_of(columns):
    moving = (mean_v30[:, columns] > 0.02).mean(axis=1) >= 0.5
    return decays[np.argmax(moving)] if moving.any() else decays[-1]


cliff30 = cliff_of(np.arange(mean_v30.shape[1]))
below30 = mean_v30[decays < cliff30]
above30 = mean_v30[(decays >= cliff30) & (decays <= 1.5 * cliff30)]
rng = np.random.default_rng(0)
cliff_boot = [cliff_of(rng.integers(0, mean_v30.shape[1], mean_v30.shape[1])) for _ in range(500)]
check.add("C7.1", "stuck below ≈22k (mean v ≈0.002), crawling above (≈0.08): a cliff", "22,000; 0.002 / 0.08",
          [claims.near("cliff", (cliff30, *np.quantile(cliff_boot, [0.05, 0.95])), 22_000, rel=0.2),
           claims.at_most("mean v below the cliff", stats.bootstrap_interval(below30.ravel(), np.mean), 0.02,
                          "≤ 0.02 (stuck: not moving, by this act's own threshold of motion, a quarter of crawling's 0.08)"),
           claims.near("mean v above (up to 1.5× the cliff)", stats.bootstrap_interval(above30.ravel(), np.mean), 0.08,
                       rel=0.5)],
          setup=SETUP.replace("50 decays × 5 seeds", f"50 decays × {mean_v30.shape[1]} seeds (the page's 5 and "
                              f"{mean_v30.shape[1] - mean_v.shape[1]} more in the build)")
                + "; cliff: the first decay where half the seeds move (mean v > 0.02); 90 % bootstrap over seeds",
          measured=f"cliff at {cliff30:,} (the page's 5 seeds: {cliff:,}); mean v {np.mean(below30):.4f} below, "
                   f"{np.mean(above30):.3f} above",
          quote="Below decay = 22,000 the robot is **completely stuck** — mean velocity ≈ 0.002 … Above decay = 22,000 it "
                "*crawls* — mean velocity ≈ 0.08. The transition is a sharp **cliff**, not a smooth curve.",
          settle="more seeds per decay near the cliff than 30")
# one run of the loop is one draw: the build runs it eight more times, each on its own stream and training seeds
loops = evidence.load("band_loops")
centres = np.array([final] + loops["centres"])
check.add("C7.2", "the evolutionary loop converges to ≈30k", "≈30,000",
          claims.near(f"final band centre, median of {len(centres)} runs of the loop",
                      stats.bootstrap_interval(centres, np.median), 30_000, rel=0.25),
          setup=SETUP + f"; {len(centres)} runs of the loop (this page's and {len(loops['centres'])} from the build, each "
                        "with its own sampling stream and 5 training seeds): 10 decays per generation, keep 3, "
                        "5 generations; 90 % bootstrap over runs",
          measured=f"median centre {np.median(centres) / 1000:.0f}k; the {len(centres)} runs' centres from "
                   f"{centres.min() / 1000:.0f}k to {centres.max() / 1000:.0f}k, the middle half "
                   f"{np.quantile(centres, 0.25) / 1000:.0f}k–{np.quantile(centres, 0.75) / 1000:.0f}k",
          quote="converging in five generations to a soft plateau around decay ≈ 30 k",
          settle="more runs of the loop",
          note=f"it converges on the crawling side of the cliff (at {cliff:,})" if final > 0.8 * cliff else "")
# "a property of random walks": a directed explorer (act 13's R-MAX, no ε at all) should crawl long before the cliff's
# number of steps; crawling as the study measures it above the cliff (a trailing mean velocity of 0.08)
directed = agents.r_max(mdp, budget=10_000, seeds=seeds(10), optimistic_reward=1.0, m=1, sweeps=20, gamma=0.99)
t_crawl = metrics.steps_or_never(metrics.steps_to_fraction(directed.rewards, v_star, fraction=0.08 / v_star), 10_000)
check.add("C7.3", "the cliff is a property of random walks: directed exploration needs no 22k steps", "directed ≪ cliff",
          claims.at_most("R-MAX's steps to crawl (trailing mean v ≥ 0.08) / the cliff",
                         stats.ratio_of(stats.bootstrap_interval(t_crawl, np.median),
                                        (cliff30, *np.quantile(cliff_boot, [0.05, 0.95]))), 0.5,
                         "≤ 0.5 (directed exploration crawls in well under the cliff's steps)"),
          setup=SETUP + "; R-MAX (act 13: R_max = 1, m = 1, 20 sweeps, γ = 0.99), 10 seeds of 10,000 steps; a seed that "
                        "never crawls counts as 10,001; the ratio's interval the widest the two intervals allow",
          measured=f"R-MAX crawls after a median {np.median(t_crawl):,.0f} steps; the cliff at {cliff30:,} ({mean_v30.shape[1]} seeds a decay)",
          quote="The cliff is at 22 k random walks. That's not a property of *the task* — that's a property of *random "
                "walks on this task*. A directed exploration strategy that knew where to look wouldn't need 22 k steps "
                "of coin-flipping to stumble onto the cycle.",
          settle="more R-MAX seeds")
optimum_at_budget = claims.near(f"the loop's final band centre / budget, median of {len(centres)} runs",
                                tuple(x / BUDGET for x in stats.bootstrap_interval(centres, np.median)), 1.0, rel=0.25)
loops_needed = optimum_at_budget.samples_to_decide(len(centres))  # if the median stayed put, its interval narrowing as 1/√runs
check.add("C7.4", "the optimum is at decay ≈ the training budget", "decay* ≈ budget",
          optimum_at_budget,
          setup=SETUP + "; the optimum as the study finds it, by the evolutionary loop (C7.2's runs); 90 % bootstrap "
                        "over runs",
          measured=f"median centre {np.median(centres):,.0f} = {np.median(centres) / BUDGET:.2f} × budget",
          quote="The convergence is clean. The optimum is at decay ≈ training budget.",
          settle=(f"the median centre, {np.median(centres) / BUDGET:.2f} × budget, sits near the band's edge at "
                  f"{optimum_at_budget.nearest_edge:g} (margin "
                  f"{optimum_at_budget.margin_text()}, where a part decides at {claims.MARGIN:g} w): "
                  + (f"about {loops_needed:,} runs of the loop in place of {len(centres)} would decide it if the median stayed "
                     "where it is, or a finer reading of \"≈\"" if loops_needed else "no number of runs decides it there"))
          if loops_needed != len(centres) else "")  # (a part that decides needs nothing more)
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C7.1": "partly holds", "C7.2": "does not hold", "C7.3": "holds", "C7.4": "holds"})
assert cliff30 > 30_000 and cliff is not None                   # a cliff, well above the study's 22k
assert np.mean(below30) < 0.02 and np.mean(above30) > 0.05      # stuck below, crawling above (30 seeds a decay; 0.02: moving)
assert trajectory.bands[-1][1] / trajectory.bands[-1][0] < (150_000 / 2_000) / 3  # the band contracted
assert final > cliff30 * 0.8                                     # ... onto the crawling side
assert np.median(t_crawl) < 0.5 * cliff30                        # directed exploration crawls long before the cliff
