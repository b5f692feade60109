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
# # Act 15 · Synthesis
#
# What did fifteen acts of experiments establish? This notebook draws the course's ladder, act 14's
# line-up of learners against the optimum (the tuning methods of acts 4 to 8 and the DQN of act 10
# are measured in their acts). It then gathers every claim check of every act into one table,
# regenerated each time the course is built.
#
# **New words in this act.**
# * *the ladder*: the line-up of act 14 ordered by % of v*, model-free at the bottom, model-based at the top.
# * *failure rate*: the share of seeds on which an agent falls short; a few seeds bound it only loosely (exercise 15.2).
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * to read a comparison of methods against a *known* ceiling, and what "% of optimal" means;
# * which of the study's lessons survived re-measurement, and which changed shape.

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
# ## 1. The ladder: `ladder.png`
#
# The same line-up as act 14, with the same seeds, so the numbers are the same: every agent is
# a deterministic function of its seed.

# %% slideshow={"slide_type": "subslide"}
methods = experiments.FULL_ARC + (experiments.LONG_EPSILON_GREEDY,)
# act 14 trains this line-up and stores its summaries; they are read back only if the crawler, methods, seeds and
# the package's code are the same (otherwise, or when act 14 has not run, the line-up is trained here)
results = experiments.load_summaries("full_arc", experiments.fingerprint(mdp, methods, SEEDS))
if results is None:
    results = experiments.summarize_methods(mdp, methods, experiments.run_methods(mdp, methods, SEEDS, progress=True), v_star)
pi_star_window = metrics.max_velocity(planning.rollout(mdp, planning.value_iteration(mdp).policy, steps=2000))

order = sorted(results, key=lambda s: np.median(s.percent))
fig, ax = plt.subplots(figsize=(11, 5.5))
for k, s in enumerate(order):
    pct = np.median(s.percent)
    ax.barh(k, pct, color="#d62728" if s.family == "model-based" else "#1f77b4", alpha=0.8)
    ax.plot(s.percent, k + np.linspace(-0.25, 0.25, len(s.percent)), "k.", ms=3)
    text = f"{pct:.0f} %  ({s.budget:,} steps)"
    if pct > 30:
        ax.text(2, k, text, va="center", fontsize=9, color="white", fontweight="bold")
    else:
        ax.text(s.percent.max() + 2, k, text, va="center", fontsize=9)
ax.axvline(100, color=plotting.OPTIMUM_COLOR, ls="--", lw=2, label=f"v* = {v_star:.4f} (Karp): 100 %")
ax.axvline(100 * pi_star_window / v_star, color=plotting.OPTIMUM_COLOR, ls=":", lw=1.5,
           label=f"π*'s best 1000-step window: {100 * pi_star_window / v_star:.1f} %")
ax.set_yticks(range(len(order)), [s.label for s in order])
ax.set(xlabel="max_v as % of v* (bars: median of 10 seeds; dots: seeds)", xlim=(0, 125),
       title="The ladder: act 14's line-up against the optimum")
ax.legend(loc="lower right")
fig.tight_layout()
plotting.save(fig, "ladder.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **What the 100 % is.** The dashed line is v\*, the best long-run velocity of any policy, computed
# exactly by Karp's algorithm. max_v is the best 1000-step stretch of a run, and a 1000-step window
# can hold a little more than its share of the optimal cycle's paying steps. The optimal policy
# itself scores just above 100 % by this measure (the dotted line), and so does R-MAX. Nothing beats
# the optimum; the window is generous to whoever runs the optimal gait.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. The lessons, re-measured
#
# The study drew six lessons. Here is what the course's experiments say about each.

# %% slideshow={"slide_type": "subslide"}
by_label = {s.label: s for s in results}
eps, count, dyna, rmax = (by_label[m.label] for m in (experiments.FULL_ARC[0], experiments.FULL_ARC[1],
                                                       experiments.FULL_ARC[3], experiments.FULL_ARC[6]))
long_eps = by_label[experiments.LONG_EPSILON_GREEDY.label]
display(Markdown(f"""
1. **Model-free against model-based is the axis that matters, at a fixed budget of experience.** At 30k real steps Dyna-Q's
   median is {np.median(dyna.percent):.0f} % of v\\*; ε-greedy at 100k is {np.median(eps.percent):.0f} %. But model-free is not
   *capped*: ε-greedy with a million steps and a schedule to match reaches {np.median(long_eps.percent):.0f} %. The gap
   the study found is a gap in **sample efficiency**: R-MAX gets to 85 % of v\\* after a median of {rmax.t85_median:,} steps,
   ε-greedy after {long_eps.t85_median:,}, {long_eps.t85_median / rmax.t85_median:.0f}× more.
2. **Optimism under uncertainty is a principled way to explore**, and it works here: R-MAX finds the optimal gait on
   {np.sum(rmax.max_v > 0.99 * v_star)} of {len(SEEDS)} seeds. It is not free of tuning, though: act 14 shows R_max and the
   planning effort K deciding between success and failure.
3. **Tuning within the wrong algorithm class is wasted work.** The course's evidence is more nuanced. Acts 3 and 12 show
   the model-free plateau moving with the length of the exploration schedule, so tuning *can* matter enormously for a
   model-free agent. What tuning did not do is close the gap in sample efficiency.
4. **When you can learn the model, learn the model.** R-MAX's learned model matches the true tables exactly (act 14), and
   planning on it is what makes it fast.
5. **Reproducibility comes from the right inductive bias, not from luck.** The study saw all three of its R-MAX seeds
   reach 0.901 and all three Dyna-Q+ seeds reach 0.87. Re-measured on more seeds: R-MAX peaks at or above 0.897 on
   {np.sum(rmax.max_v >= 0.995 * 0.901)} of {len(SEEDS)} seeds (act 14 finds the rare miss over 60), while Dyna-Q+ reaches
   0.87 (a peak of at least 0.865) on only {np.sum(by_label[experiments.FULL_ARC[4].label].max_v >= 0.865)} of {len(SEEDS)} (C15.4 counts 60): the model-based agents
   are *bimodal*, which three seeds could not show. The right algorithm makes success likely; only many seeds show how likely.
6. **Old papers still solve problems.** Karp (1978), Sutton (1990), Moore & Atkeson (1993), Brafman & Tennenholtz (2002):
   every exact answer and every efficient agent in this course comes from them.
"""))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The ladder holds in shape: ε-greedy {np.median(eps.percent):.0f} %, count bonus {np.median(count.percent):.0f} %, "
    f"Dyna-Q {np.median(dyna.percent):.0f} %, R-MAX {np.median(rmax.percent):.0f} % of v* (medians of 10 seeds).",
    f"The gap is sample efficiency, not a wall: ε-greedy reaches 85 % of v* too, {long_eps.t85_median / rmax.t85_median:.0f}× "
    "later than R-MAX.",
    "R-MAX is not free of tuning: R_max and the planning effort K decide between success and failure (act 14).",
    "Every number here is re-measured when the notebook runs, and every verdict follows one rule (act 15's table).",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=15, title="Synthesis")
# the count bonus at 100k has a long upper tail: 30 more seeds for the rows that read its median (C15.1, C15.3)
count_more = experiments.FULL_ARC[1].run(mdp, seeds(30, start=100))
count_pct = np.concatenate([count.percent, metrics.percent_of_optimum(metrics.max_velocity(count_more.rewards), v_star)])
# ε-greedy stalls on about one seed in five (act 10): the same 30 seeds more, from the build (evidence "eps_greedy_more_seeds")
eps_pct = np.concatenate([eps.percent, metrics.percent_of_optimum(np.array(evidence.load("eps_greedy_more_seeds")["max_v_100k"]), v_star)])
percents = {eps.label: eps_pct, count.label: count_pct, dyna.label: dyna.percent, rmax.label: rmax.percent}
reported = [46, 53, 97, 101]
check.add("C15.1", "the ladder 46 % → 53 % → 97 % → 101 %", "46 / 53 / 97 / 101 %",
          [claims.near(f"{s.label}: % of v*", percents[s.label], r, tol=3) for s, r in zip((eps, count, dyna, rmax), reported)],
          setup="act 14's line-up (crawlerlib.experiments), 10 seeds (ε-greedy 40, 30 more from the build; the count bonus "
                "40, 30 more run here), median max_v "
                "as % of v* with a 90 % bootstrap interval; the study's rungs read as within ±3 points",
          measured=" / ".join(f"{np.median(percents[s.label]):.0f}" for s in (eps, count, dyna, rmax)) + " %",
          note="Dyna-Q is bimodal over 10 seeds",
          quote="the bar chart for max_v looks like a ladder. ε-greedy at 46 %. Count-based at 53 %. … Then a "
                "30-percentage-point cliff up to Dyna-Q at 97 %. Dyna-Q+ at 97 %. R-MAX at 101 %.")
sensitive = agents.r_max(mdp, 10_000, seeds=seeds(5), optimistic_reward=4.0)
sensitive_v = metrics.max_velocity(sensitive.rewards)
rmax_high = np.median(sensitive_v)
import inspect  # noqa: E402  (what R-MAX's interface asks for)

rmax_knobs = set(inspect.signature(agents.r_max).parameters)
check.by_construction("C15.2", "R-MAX has no ε, no exploration schedule, no UCB constant", "none",
                      "agents.r_max takes " + ", ".join(sorted(rmax_knobs - {"mdp", "budget", "seeds", "progress"})),
                      holds=not rmax_knobs & {"epsilon", "eps_start", "eps_end", "eps_decay", "c", "beta"},
                      setup="the parameters of agents.r_max: optimism (R_max, m) and planning (K sweeps, γ), nothing "
                            "that sets an ε, a schedule or a bonus constant",
                      quote="That's the entire algorithm. There's no ε. There's no exploration schedule. There's no UCB "
                            "constant.")
check.add("C15.2c", "(the course's) R-MAX needs no exploration hyperparameter: R_max does not matter", "none",
          claims.between("median max_v with R_max = 4 / with R_max = 1",
                         stats.bootstrap_groups([sensitive_v, rmax.max_v], lambda a, b: np.median(a) / np.median(b)),
                         0.95, 1.05, "in [0.95, 1.05] (R_max does not matter)"),
          setup="R-MAX m = 1, K = 20, 10,000 steps; R_max = 1 on 10 seeds (act 14), R_max = 4 on 5",
          measured=f"R_max = 1: median {np.median(rmax.max_v):.3f}; R_max = 4: median {rmax_high:.3f}",
          note="no ε and no schedule, but R_max (with the planning effort K) is an exploration knob (act 14)",
          course_reading=True)
ucb_s = by_label[experiments.FULL_ARC[2].label]
percents[ucb_s.label] = ucb_s.percent
model_free_100k = [eps, count, ucb_s]  # ε-greedy, count bonus, UCB1 at 100k
best_tuned = max(model_free_100k, key=lambda s: np.median(percents[s.label]))
check.add("C15.3", "tuning within the model-free class does not close the gap", "wasted work",
          claims.at_most("best exploration variant − ε-greedy at 100k, median % of v*",
                         stats.bootstrap_groups([percents[best_tuned.label], eps_pct], lambda a, b: np.median(a) - np.median(b)),
                         5.0, "≤ 5 points (the tuning gains nothing that matters)"),
          setup="act 14's line-up at 100k steps, 10 seeds (ε-greedy and the count bonus 40): ε-greedy, the count bonus and UCB1 (the study's exploration "
                "tuning within model-free Q-learning)",
          measured=f"best: {best_tuned.label}, {np.median(percents[best_tuned.label]):.0f} % against ε-greedy's "
                   f"{np.median(eps_pct):.0f} %",
          quote="**3. Hyperparameter optimization within the wrong algorithm class is wasted work.**")
check.add("C15.3c", "(the course's) one model-free knob, the exploration schedule's length, does close the gap", "—",
          claims.at_least("ε-greedy, 1M steps, decay scaled: median % of v*", long_eps.percent, 85.0, "≥ 85 %"),
          setup="act 14's line-up: ε-greedy with ε decaying over 60 % of a 1M-step run, 10 seeds",
          measured=f"{np.median(long_eps.percent):.0f} % of v*, t85 {long_eps.t85_median:,}", course_reading=True)
plus = by_label[experiments.FULL_ARC[4].label]
plus_v = np.concatenate([plus.max_v, evidence.load("dyna_more_seeds")["dyna_q_plus"]["max_v"]])  # and act 14's more seeds
FAIL_RATE = 1 - 0.5 ** (1 / 3)  # 3 of 3 seeds succeeding is the likely outcome (chance ≥ 1/2) only below this failure rate
check.add("C15.4", "all three Dyna-Q+ seeds reach 0.87", "3 of 3 seeds",
          claims.at_most(f"share of {len(plus_v)} Dyna-Q+ seeds whose max_v < 0.865", stats.proportion(plus_v < 0.865),
                         FAIL_RATE, f"≤ {FAIL_RATE:.2f} (3 of 3 seeds the likely outcome)"),
          setup=f"Dyna-Q+ n = 50, κ = 1e-3, 30k steps; the line-up's {len(plus.max_v)} seeds and act 14's "
                f"{len(plus_v) - len(plus.max_v)} more (from the build); "
                "'reach 0.87' read as a max_v that rounds to 0.87 (≥ 0.865); R-MAX's sentence before it is C14.3",
          measured=f"{np.sum(plus_v >= 0.865)} of {len(plus_v)} seeds reach 0.865",
          quote="All three Dyna-Q+ seeds reach 0.87.")
EDGES = mdp.n_states * mdp.n_actions
dp_seconds = 0.87 * (1 + mdp.n_states / 833)  # value iteration's 833 sweeps in 0.87 s, and Karp's n sweeps at that rate
check.add("C15.5", "DP solves the crawler in three seconds", "3 s",
          claims.near("value iteration + Karp, timed at the study's own rate (s)", dp_seconds, 3.0, rel=1 / 3),
          setup=f"operation counts, not this machine's clock: 833 sweeps of {EDGES:,} edges took the study 0.87 s, and "
                f"Karp makes {mdp.n_states:,} more at that rate (act 11's C11.8)",
          measured=f"{dp_seconds:.2f} s at the study's rate", note="about three seconds read as 2–4 s",
          quote="It's a 1,872-state deterministic MDP that DP can solve in three seconds.")
check.add("C15.6", "0.901 is the physical maximum velocity", "0.901",
          claims.near("the largest long-run velocity of any policy, v* (Karp, exact)", v_star, 0.901, rel=0.005),
          setup="Karp's maximum mean cycle of the crawler's 1,872 states (act 11); 0.901 is π*'s best 1000-step window",
          measured=f"v* = {v_star:.4f}; π*'s best window {pi_star_window:.4f}",
          note="0.901 is a 1000-step window's excess over the maximum, which is v* = 0.8935",
          quote="It crawls fast — 0.901 distance units per step, the physical maximum we can prove")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C15.1": "partly holds", "C15.2": BY_CONSTRUCTION, "C15.2c": "does not hold", "C15.3": "holds", "C15.3c": "holds", "C15.4": "does not hold", "C15.5": "holds", "C15.6": "does not hold"})
assert np.median(rmax.percent) > 100 and pi_star_window > v_star           # the ">100 %" is the window's generosity
assert abs(np.median(eps.percent) - 46) < 2
assert long_eps.t85_median > 20 * rmax.t85_median                           # the gap is sample efficiency
assert rmax_high < 0.5 * v_star                                             # R_max is a knob

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Every claim of the course
#
# Each act records its claim checks when it runs; this table is rebuilt from that registry
# (`build/claims/registry.json`) every time the course is built.

# %% slideshow={"slide_type": "subslide"}
display(Markdown(claims.registry_table()))
counts = claims.verdict_counts()
display(Markdown(
    "**Tally:** " + ", ".join(f"{n} {verdict}" for verdict, n in sorted(counts.items(), key=lambda kv: -kv[1]))
    + f" ({sum(counts.values())} claims recorded)."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# **Exercise 15.1: the ladder.** `percents` maps each method to its median % of v\*. Return the
# method names ranked best first, the order of this act's ladder.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def ranked(percents):
    """Method names, highest % of v* first."""
    # BEGIN SOLUTION
    return sorted(percents, key=percents.get, reverse=True)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("15.1", ranked)
# exercises.hint("15.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("15.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 15.2: design the experiment.** The study saw "all three seeds" succeed; act 14 turns that
# into a failure rate and bounds it with an exact binomial interval. Before you run anything: if
# *none* of n seeds fails, the interval of the failure rate is [0, u]. How many seeds n are needed
# for u to fall to `rate` at the course's `confidence` (0.9, a two-sided interval)? Write
# `seeds_needed(rate, confidence)`; it returns the fewest such seeds, an int.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def seeds_needed(rate, confidence):
    """The fewest failure-free seeds whose exact interval bounds the failure rate by ``rate``."""
    # BEGIN SOLUTION
    import math
    return math.ceil(math.log((1 - confidence) / 2) / math.log(1 - rate))
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("15.2", seeds_needed)
# exercises.hint("15.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("15.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# Compare your number with the evidence of act 14: 60 seeds for R-MAX, of which a few fall short, and
# ten seeds for most rows of the course. What does a single failure among your n seeds do to u?

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Closing

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    "The robot arm crawls at v\\*, and we can prove nothing crawls faster. The course found the same broad arc as the "
    f"study: a model-based agent closes, with ten thousand steps, a gap that model-free learning needed "
    f"{long_eps.t85_median / rmax.t85_median:.0f} times more experience to close (t85: {rmax.t85_median:,} against "
    f"{long_eps.t85_median:,} steps). The course also found that the gap was never a wall, that a few of the study's "
    "numbers belong to budgets it did not state, and that \"no hyperparameters\" is too strong a word for R-MAX. Each of "
    "these findings is a cell you can re-run."
))
