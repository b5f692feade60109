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
# # Act 9 · The recipe twist
#
# Is the optimal amount of exploration a property of the *task*, or of the *recipe*? The study moves
# one axis at a time. Lower α needs far more exploration (decay\* from 31k at α = 0.5 to 232k at α = 0.05).
# Below γ = 0.95 "the task cannot be learned", and γ = 0.99 beats γ = 0.95 (0.412 against 0.377) at the
# cost of more exploration. Its conclusion: T∞ belongs to the recipe, not the task.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **New words in this act**
#
# * *decay\** — the ε decay length with the highest seed-averaged mean velocity at a given budget (act 4's optimum).
# * *T∞* — the value decay\* levels off at as the budget grows (act 8's saturation fit).
# * *credit assignment* — carrying a reward back to the earlier actions that set it up; with discount γ, a reward k steps
#   ahead counts γ^k, so the horizon is about 1/(1 − γ) steps.
# * *γ-optimal policy* — the policy with the highest discounted return for that γ; value iteration computes it exactly
#   (act 11 explains how it works; here it is used as a tool).
#
# **You will learn**
#
# * to sweep a schedule along two other axes, at a budget large enough for the slowest setting;
# * what the discount factor does to the *optimal policy itself*, computed exactly by value iteration for every γ;
# * to separate "the learner failed" from "the objective asked for something else".

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from tqdm.auto import tqdm

from crawlerlib import CrawlerMDP, elementary, hpo, planning, plotting, seed, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
BUDGET = 300_000          # long enough for the slowest learner (α = 0.05)
SEEDS = seeds(10)        # the α axis: C9.1 compares five optima with the study's
GAMMA_SEEDS = seeds(6)   # the γ axis: its claims rest on exact values and on act 12's 100k runs
decays = np.unique(elementary.geomspace(5_000, 900_000, 14).astype(int))


def axis_sweep(name, values, base, seeds_=None):
    """For each value of the axis: the sweep over decays, and its seed-averaged optimum."""
    out = {}
    for v in tqdm(values, desc=f"{name} axis", unit="value", leave=False):
        result = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(d), **(base | {name: v})) for d in decays], seeds_ or SEEDS,
                           progress=False)
        out[v] = (result, hpo.best_config(result, key="eps_decay", metric="mean_v"))
    return out


def table(name, results, reported):
    rows = [f"| {name} | decay* | 90 % interval | best mean v | best max_v (median) | study's decay* |", "| ---: | ---: | --- | ---: | ---: | ---: |"]
    for v, (result, best) in results.items():
        at_edge = best.index in (0, len(decays) - 1)  # an optimum at the edge of the grid is not an optimum (act 4)
        decay_text = f"undefined: the grid's edge, {decays[best.index]:,}" if at_edge else f"{decays[best.index]:,}"
        interval = "—" if at_edge else f"{best.ci[0]:,.0f}–{best.ci[1]:,.0f}"
        rows.append(f"| {v} | {decay_text} | {interval} | {best.value:.3f} | "
                    f"{np.median(result.max_v[best.index]):.3f} | {reported.get(v, '—')} |")
    edges = [v for v, (_, best) in results.items() if best.index in (0, len(decays) - 1)]
    note = (f"\n\nFor {name} = {', '.join(map(str, edges))} the best decay is the first or last of the grid: nothing there "
            "crawls enough for the schedule to matter, so no optimum is defined." if edges else "")
    return "\n".join(rows) + note


# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The α axis (γ = 0.95)

# %% slideshow={"slide_type": "subslide"}
alphas = [0.05, 0.15, 0.3, 0.5, 0.8]
alpha_axis = axis_sweep("alpha", alphas, dict(gamma=0.95))
display(Markdown(table("α", alpha_axis, {0.05: "232,000", 0.15: "112,000", 0.3: "77,000", 0.5: "31,000", 0.8: "31,000"})))

# %% slideshow={"slide_type": "subslide"}
def axis_figure(results, label, filename, title):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(results)))
    for (v, (result, best)), color in zip(results.items(), colors):
        ax.plot(decays, result.mean_v.mean(axis=1), "o-", color=color, ms=4, label=f"{label} = {v}")
        ax.plot(decays[best.index], best.value, "*", color=color, ms=14, mec="k")
    ax.axvline(BUDGET, color="k", lw=0.6, alpha=0.5)
    ax.set(xscale="log", xlabel="ε decay length (steps, log scale)", ylabel=f"mean velocity over {BUDGET:,} steps",
           title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    plotting.save(fig, filename)
    plt.show()


axis_figure(alpha_axis, "α", "axis_sweep_alpha.png", "The α axis: stars mark each curve's optimal decay")
beyond = [a for a in alphas if decays[alpha_axis[a][1].index] > BUDGET]
if beyond:
    display(Markdown(
        "For α = " + ", ".join(map(str, beyond)) + " the best decay on the grid ("
        + ", ".join(f"{decays[alpha_axis[a][1].index]:,}" for a in beyond) + f") lies beyond the {BUDGET:,}-step budget: "
        "ε is still above its floor when training ends, so the best schedule there is one that never finishes exploring."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. The γ axis (α = 0.5)

# %% slideshow={"slide_type": "subslide"}
gammas = [0.8, 0.85, 0.9, 0.95, 0.99]
gamma_axis = axis_sweep("gamma", gammas, dict(alpha=0.5), seeds_=GAMMA_SEEDS)
display(Markdown(table("γ", gamma_axis, {0.95: "31,000", 0.99: "77,000"})))
axis_figure(gamma_axis, "γ", "axis_sweep_gamma.png", "The γ axis: stars mark each curve's optimal decay")

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. What does γ ask for? The exact answer
#
# A learner with discount γ is trying to find the *γ-optimal* policy. Whether that policy crawls fast is
# a property of the MDP and γ alone, and value iteration computes it exactly. In one sentence (act 11
# writes it out): start from V = 0 and sweep every state, V(s) ← max_a [R(s, a) + γ V(T(s, a))], until a sweep
# changes nothing; the action achieving each max is the γ-optimal policy. No exploration, no seeds: the
# model is known. For a fine grid of γ we solve the crawler, follow the greedy policy from the start state
# into its limit cycle, and record the cycle's velocity.

# %% slideshow={"slide_type": "subslide"}
gamma_grid = np.r_[np.linspace(0.5, 0.9, 17), np.linspace(0.91, 0.995, 18)]
ceiling = []
for g in gamma_grid:
    policy = planning.value_iteration(mdp, gamma=float(g), tol=1e-9).policy
    ceiling.append(planning.limit_cycle(mdp, policy).mean_reward)
ceiling = np.array(ceiling)
first_optimal = gamma_grid[np.argmax(np.isclose(ceiling, v_star))] if np.isclose(ceiling, v_star).any() else None

fig, ax = plt.subplots(figsize=(8, 4.5))
ax.plot(gamma_grid, ceiling, "o-", ms=3, color="k", label="exact velocity of the γ-optimal policy (value iteration)")
plotting.optimum_line(ax, v_star)
learned = [np.median(gamma_axis[g][0].max_v[gamma_axis[g][1].index]) for g in gammas]
ax.plot(gammas, learned, "s", color="#1f77b4", ms=8, label="Q-learning at its best decay (median max_v)")
ax.set(xlabel="discount factor γ", ylabel="velocity (distance / step)", ylim=(-0.03, 1.0),
       title="How fast is the best policy for each γ?")
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
plotting.save(fig, "gamma_ceiling.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
at = {g: float(np.interp(g, gamma_grid, ceiling)) for g in gammas}
display(Markdown(
    "Velocity of the γ-optimal policy from the start: " + ", ".join(f"γ = {g}: **{at[g]:.3f}**" for g in gammas) + ". "
    + (f"From γ ≈ {first_optimal:.3f} on, the γ-optimal policy is the velocity-optimal gait. " if first_optimal else "")
    + "(The squares at low γ sit a little above the curve because max_v also counts what the agent did while exploring.) "
    "Where the ceiling is low, no learner could do better with that γ, however well it learned: the low score is what the objective "
    "asks for, not a failure of credit assignment. A discounted agent with a short horizon *prefers* a gait that pays soon "
    "to the faster gait, whose recovery moves pay nothing for several steps in a row."
))

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"**The γ = 0.95 plateau, explained.** Acts 3, 4 and 11 saw Q-learning with γ = 0.95 flatten at max_v ≈ "
    f"{learned[3]:.3f}. The γ = 0.95-optimal policy runs at exactly {at[0.95]:.3f}. Those agents did not get stuck: they "
    rf"found the best policy *for the objective they were given*. The gap to v\* = {v_star:.3f} at γ = 0.95 is the "
    f"discount's doing. Only from γ ≈ {first_optimal:.3f} does the objective ask for the optimal gait, and the remaining "
    f"gap at γ = 0.99 ({learned[4]:.3f} against {at[0.99]:.3f}) is what exploration has to close."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    "The optimal decay moves with the recipe: " + " / ".join(f"{decays[alpha_axis[a][1].index] / 1000:.0f}k" for a in alphas)
    + " for α = " + ", ".join(map(str, alphas)) + " at γ = 0.95.",
    f"γ decides what the optimal policy is: the γ-optimal gait reaches v* only from γ ≈ {first_optimal:.3f}; at γ = 0.8 "
    f"it runs at {at[0.8]:.3f}.",
    f"The γ = 0.95 plateau ({learned[3]:.3f}) is the γ = 0.95 optimum ({at[0.95]:.3f}): those agents found what their "
    "objective asked for.",
    f"At γ = 0.99 the gap between the learner ({learned[4]:.3f}) and its objective's optimum ({at[0.99]:.3f}) is what "
    "exploration has to close (acts 12 to 14).",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises
#
# **Exercise 9.1: the value of a gait under discounting.** A gait is a lap of L rewards r_0 … r_{L−1}
# repeated forever. Write `gait_value(rewards, gamma)`, the discounted return of following it from
# the start of a lap, Σ_k γ^k r_(k mod L). (A closed form exists: the laps form a geometric series.)

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def gait_value(rewards, gamma):
    """Discounted return of repeating the lap ``rewards`` forever, from the start of a lap."""
    # BEGIN SOLUTION
    rewards = np.asarray(rewards, dtype=float)
    one_lap = np.sum(gamma ** np.arange(len(rewards)) * rewards)
    return float(one_lap / (1 - gamma ** len(rewards)))
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("9.1", gait_value)
# exercises.hint("9.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("9.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 9.2: which gait does γ prefer?** Gait a pays 1 at once and then nothing, a lap of 2
# steps (0.5 per step); gait b waits 5 steps for a reward of 6, a lap of 6 (1 per step, twice as
# fast). Write `preferred(a, b, gamma)` returning `"a"` or `"b"`, the gait with the higher discounted
# value. The check tries γ from 0.5 to 0.99: this act's story in miniature, γ decides, not speed alone.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def preferred(a, b, gamma):
    """'a' or 'b': the gait the discounted objective prefers at this γ."""
    # BEGIN SOLUTION
    return "a" if gait_value(a, gamma) >= gait_value(b, gamma) else "b"
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("9.2", preferred)
# exercises.hint("9.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("9.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=9, title="The recipe twist")
SETUP = (f"budget {BUDGET:,} (the course's choice, long enough for α = 0.05), 14 decays × {len(SEEDS)} seeds per value, "
         "objective mean_v; 90 % bootstrap over seeds; an optimum interpolated between grid points (parabola in log decay)")
alpha_star = {a: decays[alpha_axis[a][1].index] for a in alphas}
# an optimum on the 14-point grid (×1.5 a step) is known only to a grid step: it is read between grid points, as the
# vertex of the parabola through the best decay and its neighbours in log decay, with a 90 % bootstrap over seeds
def interpolated_optimum(v, rng, n_boot=500):
    """(decay*, low, high): the interpolated optimum of seed-averaged mean_v (decays × seeds), with its bootstrap interval."""
    x = elementary.log(decays.astype(float))
    reps = [stats.parabola_vertex(x, v[:, rng.integers(0, v.shape[1], v.shape[1])].mean(axis=1)) for _ in range(n_boot)]
    low, high = np.quantile(elementary.exp(np.array(reps)), [0.05, 0.95])
    return float(elementary.exp(stats.parabola_vertex(x, v.mean(axis=1)))), float(low), float(high)


boot_rng = np.random.default_rng(seed(3))
# an optimum is a flat top read on a grid: the build trains every α on more seeds than a live cell can (evidence "alpha_seeds")
more = evidence.load("alpha_seeds")
assert more["decays"] == decays.tolist() and set(more["mean_v"]) == {str(a) for a in alphas}  # every α, the page's grid
alpha_values = {a: np.hstack([alpha_axis[a][0].mean_v, np.array(more["mean_v"][str(a)])]) for a in alphas}
alpha_optimum = {a: interpolated_optimum(alpha_values[a], boot_rng) for a in alphas}
reported_alpha = {0.05: 232_000, 0.15: 112_000, 0.3: 77_000, 0.5: 31_000, 0.8: 31_000}
check.add("C9.1", "α → decay*: 0.05→232k, 0.15→112k, 0.3→77k, 0.5→31k, 0.8→31k", "232k / 112k / 77k / 31k / 31k",
          [claims.near(f"decay* at α = {a}", alpha_optimum[a], reported_alpha[a], rel=0.5) for a in alphas],
          setup=SETUP + "; γ = 0.95", measured=" / ".join(f"{alpha_optimum[a][0] / 1000:.0f}k" for a in alphas),
          quote="| α | optimal decay | … | 0.05 | 232,000 | 0.15 | 112,000 | 0.30 | 77,000 | 0.50 | 31,000 | 0.80 | 31,000 |",
          settle="a finer decay grid near each optimum, or more seeds (the 14-point grid is ×1.5 a step)",
          note=f"every α on {alpha_values[0.3].shape[1]} seeds: the page's {len(SEEDS)} and "
               f"{alpha_values[0.3].shape[1] - len(SEEDS)} from the build")
low = max(gammas[:3], key=lambda g: learned[gammas.index(g)])
C92_QUOTE = ("Below γ = 0.95 the agent essentially *can't learn this task* — the credit-assignment horizon is too short for "
             "reward to propagate back to the actions that caused it.")
C92_SETUP = SETUP.replace(f"× {len(SEEDS)} seeds", f"× {len(GAMMA_SEEDS)} seeds") + "; α = 0.5"
C92_MEASURED = (f"Q-learning peaks {', '.join(f'{x:.3f}' for x in learned[:3])} at γ 0.8/0.85/0.9; "
                f"the γ-optimal policies there run at {', '.join(f'{at[g]:.3f}' for g in gammas[:3])}")
# the study's words: with γ < 0.95 the discounted horizon is too short for the reward to reach the actions that set it
# up. If so, the γ-optimal policy itself does not crawl fast: value iteration, exact, decides that part
check.add("C9.2", "below γ = 0.95 the task cannot be learned: the credit-assignment horizon is too short", "cannot be learned",
          [claims.at_most(f"best Q-learning peak below 0.95 (γ = {low})", gamma_axis[low][0].max_v[gamma_axis[low][1].index],
                          0.2, "≤ 0.2 (not learned)"),
           claims.at_most("fastest γ-optimal policy below 0.95 (exact)", max(at[g] for g in gammas[:3]), 0.5 * v_star,
                          "≤ v*/2 (the horizon too short: even the γ-optimal policy does not crawl fast)")],
          setup=C92_SETUP, measured=C92_MEASURED, quote=C92_QUOTE,
          settle="more seeds at the best γ below 0.95")
# the course's own reading of "credit assignment": a learner failing to find the γ-optimal policy (its reading until
# issue 27): it asks the γ-optimal policy to crawl fast, and the exact values say it does not
check.add("C9.2c", "(the course's reading) below γ = 0.95 a credit-assignment failure: the learner misses a fast γ-optimal gait",
          "— (the course's reading)",
          [claims.at_least("fastest γ-optimal policy below 0.95 (exact)", max(at[g] for g in gammas[:3]), 0.5 * v_star,
                           "≥ v*/2 (the objective still asks for a fast gait)")],
          setup=C92_SETUP, measured=C92_MEASURED, course_reading=True,
          note="the low scores are real, but the cause is the objective: even a perfect learner with that γ would not crawl fast")
s95, s99 = gamma_axis[0.95], gamma_axis[0.99]
v95, v99 = np.median(s95[0].max_v[s95[1].index]), np.median(s99[0].max_v[s99[1].index])
d95, d99 = decays[s95[1].index], decays[s99[1].index]
short_decays = decays[decays <= 300_000]
short = {g: hpo.sweep(mdp, [dict(budget=100_000, eps_decay=int(d), alpha=0.5, gamma=g) for d in short_decays],
                      seeds(10), progress=False) for g in (0.95, 0.99)}
short_best = {g: hpo.best_config(r, key="eps_decay", metric="mean_v") for g, r in short.items()}
short_v = {g: r.max_v[short_best[g].index] for g, r in short.items()}
short_d = {g: short_decays[short_best[g].index] for g in short}
check.add("C9.3", "γ = 0.99 beats 0.95 (0.412 vs 0.377) but needs more exploration", "0.412 vs 0.377; more decay",
          [claims.near("max_v at γ = 0.99", short_v[0.99], 0.412, rel=0.1),
           claims.near("max_v at γ = 0.95", short_v[0.95], 0.377, rel=0.1),
           claims.at_least("γ 0.99 − γ 0.95", stats.bootstrap_groups([short_v[0.99], short_v[0.95]],
                                                                      lambda a, b: np.median(a) - np.median(b)), 0.0,
                           "≥ 0 (0.99 beats 0.95)"),
           claims.at_least("decay* at 0.99 / at 0.95",
                           stats.ratio_of(*(stats.grid_optimum(short_decays, short_best[g].index, short_best[g].ci)
                                             for g in (0.99, 0.95))), 1.0,
                           "≥ 1 (needs more exploration)")],
          quote="γ = 0.99 actually beats γ = 0.95: max velocity 0.412 vs 0.377, the best result in the whole study. But it "
                "costs more exploration (decay shifts from 31 k to 77 k).",
          settle="more seeds at 100k for both γ",
          setup="the study's budget, 100,000 steps, α = 0.5, 10 seeds, max_v at each γ's best decay (by mean_v); "
                f"90 % bootstrap over seeds; also measured at {BUDGET:,} with {len(GAMMA_SEEDS)} seeds",
          measured=f"100k: {np.median(short_v[0.99]):.3f} vs {np.median(short_v[0.95]):.3f}, decay* {short_d[0.99]:,} vs "
                   f"{short_d[0.95]:,}; {BUDGET // 1000}k: {v99:.3f} vs {v95:.3f}, decay* {d99:,} vs {d95:,}")
check.add("C9.4", "T∞ belongs to the recipe, not the task", "recipe-bound",
          claims.at_least(f"decay* at α = {alphas[0]} / at α = {alphas[-1]}",
                          stats.ratio_of(alpha_optimum[alphas[0]], alpha_optimum[alphas[-1]]),
                          2.0, "≥ 2 (the optimal schedule moves with the recipe at a fixed budget)"),
          setup=SETUP + "; γ = 0.95", quote="**T_∞ is recipe-bound, not task-bound.**",
          settle="a finer decay grid near the α = 0.05 and α = 0.8 optima")
check.add("C9.5", "T∞ scales roughly as 1/α: 7.5× more exploration at α = 0.05 than at α = 0.5", "7.5×",
          claims.near("decay* at α = 0.05 / at α = 0.5", stats.ratio_of(alpha_optimum[0.05], alpha_optimum[0.5]), 7.5,
                      rel=0.4),
          setup=SETUP + "; γ = 0.95; the ratio's interval the widest the two optima's intervals allow",
          measured=f"{alpha_optimum[0.05][0] / alpha_optimum[0.5][0]:.1f}×",
          quote="T_∞ scales as roughly 1/α. With α = 0.05 the agent needs **7.5× more exploration** than at α = 0.5.",
          settle="a finer decay grid near both optima (each known to a grid step, ×1.5)")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
assert ceiling[-1] == ceiling[-1] and np.isclose(ceiling[-1], v_star)   # high γ: the γ-optimal policy is the optimal gait
assert at[0.8] < 0.5 * v_star                                           # low γ: the objective itself asks for a slow gait
check.expect({"C9.1": "does not hold", "C9.2": "holds", "C9.2c": "does not hold", "C9.3": "inconclusive", "C9.4": "holds",
              "C9.5": "inconclusive"})
assert v99 > v95                                                        # γ = 0.99 beats 0.95
assert abs(learned[3] - at[0.95]) < 0.02                                # the γ = 0.95 plateau is the γ = 0.95 optimum
