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
# # Act 6 · Population-based training
#
# Maybe a single agent is the wrong unit. **Population-based training** (PBT) trains sixteen agents at
# once. Every so often the worst quarter copies the best quarter, then perturbs what it copied; the
# hyperparameters thus evolve *during* training. The study found that the standard recipe, which copies
# the Q-table too, hands the loser a policy tuned for another robot's posture. "PBT-Pure" copies
# only hyperparameters and beats it about 5×. Multi-seed PBT (each member three sub-agents) has the
# tightest spread. And the best any variant reaches is still about 0.38.
#
# > **New words in this act:**
# > * **population**: several agents trained side by side, each a *member* with its own hyperparameters;
# > * **tournament**: the pause between two training segments where the members are ranked by score;
# > * **exploit**: a loser copies a winner (its hyperparameters, and in the standard recipe its Q-table too);
# > * **explore**: the copied hyperparameters are perturbed, nudged up or down, so the search goes on;
# > * **truncation selection**: the bottom quantile of the ranking copies from the top quantile;
# > * **lineage**: the chain of members a final member's hyperparameters were copied from.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * PBT's exploit/explore loop, and what exactly gets copied;
# * why copying a Q-table between members is sound here (Q is indexed by state, and every member faces
#   the same MDP), whatever the study feared;
# * to compare search methods by their distribution over repeated runs, not by one run.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, hpo, metrics, planning, plotting, seeds, stats
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck
from crawlerlib.hpo.pbt import BOUNDS

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
REPEATS = seeds(10)  # ten independent PBT runs per variant
SETTINGS = dict(members=16, budget=100_000, interval=5_000)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: the two pieces of a PBT step
#
# **Exercise 6.1: who copies whom.** After a segment, PBT ranks the members by score; the bottom
# `quantile` of them (the losers) each copy a member of the top `quantile` (the winners). Return the
# two lists of member indices, `(losers, winners)`.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def truncation(scores, quantile):
    """(losers, winners): the bottom and top ``quantile`` of the members by score."""
    # BEGIN SOLUTION
    order = np.argsort(scores)
    k = max(1, int(round(quantile * len(scores))))
    return order[:k].tolist(), order[-k:].tolist()
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("6.1", truncation)
# exercises.hint("6.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("6.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 6.2: perturbing γ.** PBT's explore step multiplies each hyperparameter by 0.8 or 1.25.
# Multiplying γ = 0.95 by 1.25 would give 1.19, not a discount. Write `perturb_gamma(gamma, factor)` the
# way this act's PBT does it: perturb the horizon 1 − γ, then turn it back into a discount.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def perturb_gamma(gamma, factor):
    """γ perturbed by ``factor`` through its horizon."""
    # BEGIN SOLUTION
    return 1 - (1 - gamma) * factor
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("6.2", perturb_gamma)
# exercises.hint("6.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("6.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## One PBT step, on the page
#
# Between two training segments PBT holds a tournament. Here it is in plain Python: rank the
# members by how fast they crawled in the last segment; each of the bottom quarter copies a random
# member of the top quarter (*exploit*), then multiplies each copied hyperparameter by 0.8 or 1.25
# (*explore*). γ is perturbed through its horizon 1 − γ, so that it can never pass 1. The two pieces
# are your functions of exercises 6.1 and 6.2; once they pass, the step is compared with the library's.

# %% slideshow={"slide_type": "subslide"}
def pbt_step_by_hand(scores, hyper, rng, quantile=0.25):
    """[(loser, winner, new hyperparameters)] for one tournament over the members' ``scores``."""
    losers, winners = truncation(scores, quantile)     # exercise 6.1
    losers, winners = (sorted(members, key=lambda m: scores[m]) for members in (losers, winners))  # worst first
    moves = []
    for loser in losers:
        winner = int(rng.choice(winners))              # exploit: a random member of the top quarter
        new = {}
        for name, value in hyper[winner].items():      # explore: perturb every copied value
            factor = 1.25 if rng.random() < 0.5 else 0.8
            low, high = BOUNDS[name]
            perturbed = perturb_gamma(value, factor) if name == "gamma" else value * factor  # exercise 6.2
            new[name] = float(np.clip(perturbed, low, high))
        moves.append((int(loser), winner, new))
    return moves


toy_rng = np.random.default_rng(0)
toy_scores = toy_rng.random(16)
toy_hyper = [dict(alpha=float(a), gamma=float(g), epsilon=float(e)) for a, g, e in toy_rng.uniform([0.05, 0.9, 0.02], [1, 0.998, 1], (16, 3))]
if exercises.ready("6.1", truncation) and exercises.ready("6.2", perturb_gamma):
    by_hand = pbt_step_by_hand(toy_scores, toy_hyper, np.random.default_rng(1))
    library = hpo.exploit_explore(toy_scores, toy_hyper, np.random.default_rng(1))
    same_step = len(by_hand) == len(library) and all(  # the same moves, hyperparameters equal to rounding
        (mine[:2] == theirs[:2]) and all(np.isclose(mine[2][k], theirs[2][k], rtol=0, atol=1e-12) for k in theirs[2])
        for mine, theirs in zip(by_hand, library))
    loser, winner, new = by_hand[0]
    display(Markdown(
        f"On 16 made-up members the plain step, with your two functions, and `hpo.exploit_explore` make "
        f"{'the same' if same_step else 'different'} {len(by_hand)} moves. For instance member {loser} (score "
        f"{toy_scores[loser]:.2f}) copies member {winner} ({toy_scores[winner]:.2f}): γ {toy_hyper[winner]['gamma']:.3f} → "
        f"{new['gamma']:.3f}, α {toy_hyper[winner]['alpha']:.2f} → {new['alpha']:.2f}. `hpo.pbt` runs this between "
        "segments of its numba-compiled Q-learners; the variants differ in what else a loser takes from its winner "
        "(the Q-table, or nothing)."
    ))
else:
    display(Markdown("*Finish exercises 6.1 and 6.2 above (their checks say what is still wrong): this step then runs "
                     "with your functions, and is compared move for move with the library's.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert same_step  # with the solutions of 6.1 and 6.2, the step on the page is the library's

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. Four variants, ten runs each
#
# Each member starts with random α ∈ [0.05, 1], γ ∈ [0.9, 0.998] and a constant ε ∈ [0.02, 1] (log-uniform).
# After every 5,000-step segment the bottom 4 copy a random member of the top 4, and each copied
# hyperparameter is multiplied by 0.8 or 1.25 (γ through 1 − γ). Every member keeps its own robot:
# its own posture in the world, whatever it copies.

# %% slideshow={"slide_type": "-"}
variants = {"baseline": "Baseline (copy Q + hyperparameters)", "pure": "Pure (hyperparameters only)",
            "multi": "Multi-seed (3 sub-agents per member)", "long": "Long (3× the budget)"}
runs = {v: hpo.pbt_runs(mdp, v, REPEATS, progress=True, **SETTINGS) for v in ("baseline", "pure")}  # 10 runs each

# %% slideshow={"slide_type": "-"}
runs["multi"] = hpo.pbt_runs(mdp, "multi", REPEATS, progress=True, **SETTINGS)  # one variant a cell: a few seconds each

# %% slideshow={"slide_type": "subslide"}
runs["long"] = hpo.pbt_runs(mdp, "long", REPEATS, progress=True, **SETTINGS)


def best_max_v(result):
    return metrics.max_velocity(result.rewards.reshape(-1, result.rewards.shape[-1])).max()


def final_best(result):
    return result.velocity[:, -1].max()


best = {v: np.array([best_max_v(r) for r in rs]) for v, rs in runs.items()}
final = {v: np.array([final_best(r) for r in rs]) for v, rs in runs.items()}
rows = ["| variant | best max_v per run: median [min–max] | runs above 0.3 | final best member: median | IQR over runs |",
        "| --- | --- | ---: | ---: | ---: |"]
for v, name in variants.items():
    q25, q75 = np.quantile(final[v], [0.25, 0.75])
    rows.append(f"| {name} | {np.median(best[v]):.3f} [{best[v].min():.3f}–{best[v].max():.3f}] | {np.sum(best[v] > 0.3)} / {len(best[v])} | "
                f"{np.median(final[v]):.3f} | {q75 - q25:.3f} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. The lineage of one run: `pbt_lineage.png`
#
# One line per member; each dot is the velocity it reached in a segment; each arrow is an exploit step, from the
# winner copied to the loser replaced.

# %% slideshow={"slide_type": "subslide"}
example = max(runs["pure"], key=final_best)
fig, axes = plt.subplots(1, 2, figsize=(14, 5), gridspec_kw=dict(width_ratios=[1.4, 1]))
ax = axes[0]
segments = np.arange(1, example.velocity.shape[1] + 1) * example.interval
colors = plt.cm.tab20(np.linspace(0, 1, example.velocity.shape[0]))
for m, color in enumerate(colors):
    ax.plot(segments, example.velocity[m], "o-", ms=3, lw=1, color=color)
for e in example.lineage:
    k = e["step"] // example.interval - 1
    ax.annotate("", (e["step"] + example.interval * 0.95, example.velocity[e["loser"], k + 1]),
                (e["step"], example.velocity[e["winner"], k]), arrowprops=dict(arrowstyle="->", color="gray", lw=0.5, alpha=0.5))
plotting.optimum_line(ax, v_star)
ax.set(xlabel="training step", ylabel="member velocity over the segment", title="PBT-Pure: 16 lineages (arrows: exploit copies)")
ax.legend(loc="upper left", fontsize=8)
ax = axes[1]
for m, color in enumerate(colors):
    ax.plot(segments, [h[m]["gamma"] for h in example.hyper], color=color, lw=1)
ax.set(xlabel="training step", ylabel="γ", title="The discount factor, as the population evolves it")
fig.tight_layout()
plotting.save(fig, "pbt_lineage.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
winners = example.velocity[:, -1] > 0.3
final_gammas = np.array([h["gamma"] for h in example.hyper[-1]])
display(Markdown(
    f"In this run {np.sum(winners)} of 16 members end above 0.3. Their final γ: "
    f"{', '.join(f'{g:.3f}' for g in np.sort(final_gammas[winners]))}"
    + (f"; the others' median γ is {np.median(final_gammas[~winners]):.3f}." if (~winners).any() else ".")
    + f" {np.sum(final_gammas[winners] >= 0.975)} of the {np.sum(winners)} crawling members end with γ ≥ 0.975, where act 9 "
    "finds the γ-optimal policy to be the fast gait; below that the discounted objective itself asks for a slower one, so "
    "a crawling member with a lower γ crawls despite its objective, on what it learned while γ was higher or by luck."
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 6.3: how far can γ climb?** An explore step that raises γ multiplies its horizon 1 − γ by
# 0.8 (exercise 6.2); one that lowers it multiplies the horizon by 1.25. Write
# `perturbations_needed(gamma_from, gamma_to)`: the fewest raising steps that take γ from `gamma_from`
# to at least `gamma_to` (0 if it is there already). Derive the count on paper first, then ask: a run
# of this act holds one tournament between each two of its segments; could a member that starts at
# γ = 0.9 climb to 0.975 within one run?

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def perturbations_needed(gamma_from, gamma_to):
    """The fewest explore steps that raise γ (×0.8 on the horizon 1 − γ) from ``gamma_from`` to ``gamma_to``."""
    # BEGIN SOLUTION
    horizon, steps = 1 - gamma_from, 0
    while 1 - horizon < gamma_to:
        horizon *= 0.8
        steps += 1
    return steps
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("6.3", perturbations_needed)
# exercises.hint("6.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("6.3").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "-"}
tournaments = SETTINGS["budget"] // SETTINGS["interval"] - 1
dealt_high = sum(h["gamma"] >= 0.975 for h in example.hyper[0])
if exercises.ready("6.3", perturbations_needed):
    climb = perturbations_needed(0.9, 0.975)
    display(Markdown(
        f"From the lowest start, γ = 0.9, reaching 0.975 takes **{climb}** raising steps. A run has {tournaments} "
        "tournaments; a member's γ moves only in those it loses (it then copies a winner's γ and perturbs it), and "
        "half of the perturbations lower γ. In the run above, **"
        f"{dealt_high} of the 16 members were dealt γ ≥ 0.975 at the start** (γ is drawn log-uniformly on the horizon, "
        "0.002 to 0.1). Which route to a high final γ do these numbers make likelier: climbing to it, or keeping "
        "what the draw dealt?"
    ))
else:
    display(Markdown(f"*Finish exercise 6.3 above: the count it gives is then set beside the run's {tournaments} "
                     "tournaments and the γ its members were dealt.*"))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The comparison: `pbt_comparison.png`

# %% slideshow={"slide_type": "subslide"}
fig, axes = plt.subplots(1, 4, figsize=(16, 4), sharey=True)
for ax, (v, name) in zip(axes, variants.items()):
    for r in runs[v]:
        steps = np.arange(1, r.velocity.shape[1] + 1) * r.interval
        ax.plot(steps, r.velocity.max(axis=0), lw=1, alpha=0.7)
    plotting.optimum_line(ax, v_star)
    ax.axhline(0.38, color="gray", ls=":", label="study: ≈ 0.38 at best")
    ax.set(title=name, xlabel="training step", ylim=(-0.02, 1.0))
    ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda x, _: f"{x / 1000:.0f}k"))
    ax.text(0.97, 0.05, f"median best max_v {np.median(best[v]):.3f}", transform=ax.transAxes, ha="right", fontsize=8)
axes[0].set_ylabel("best member's segment velocity (one line per PBT run)")
axes[0].legend(loc="upper left", fontsize=7)
fig.suptitle("Four PBT variants, ten runs each", fontweight="bold")
fig.tight_layout()
plotting.save(fig, "pbt_comparison.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
ratio = np.median(best["pure"]) / np.median(best["baseline"])
all_runs_best = np.concatenate([best[v] for v in variants])
iqr = {v: np.subtract(*np.quantile(final[v], [0.75, 0.25])) for v in variants}
tightest = min(iqr, key=iqr.get)
top_median = max(best, key=lambda v: np.median(best[v]))
best_any = max(b.max() for b in best.values())
display(Markdown(
    f"Pure against Baseline, median best max_v: {np.median(best['pure']):.3f} against {np.median(best['baseline']):.3f} "
    f"(ratio {ratio:.1f}"
    + ("; copying the Q-table is no handicap, see below" if ratio < 1.5 else "") + "). Spread of the final best member over runs (IQR): "
    + ", ".join(f"{variants[v].split(' (')[0]} {iqr[v]:.3f}" for v in variants)
    + f". The best any run reached is **{best_any:.3f}**, {100 * best_any / v_star:.0f} % of v\\*, but runs above 0.3 are "
    + ", ".join(f"{variants[v].split(' (')[0]} {int(np.sum(best[v] > 0.3))}/{len(best[v])}" for v in variants)
    + ": whether a run crawls is close to a coin toss; PBT on this problem is a lottery over runs. The smallest spread belongs to "
    f"{variants[tightest].split(' (')[0]}"
    + (", and a small spread of *failures* is nothing to want. " if np.median(best[tightest]) < 0.15 else ". ")
    + "The best median belongs to "
    f"{variants[top_median].split(' (')[0]} ({np.median(best[top_median]):.3f})"
    + (", plausibly because its 48 learners are three times as many chances to stumble on the gait." if top_median == "multi" else ".")
))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Is a copied Q-table meaningless?** The study's premise was that a Q-table copied from another
# member is "tuned for another robot's posture". But Q(s, a) is indexed by the state: it says what
# action a is worth *in posture s*, whatever posture the copying robot happens to be in now. All
# members face the same MDP, so a winner's table is as valid for the loser as for the winner; the
# loser simply continues from its own state with better estimates for every state.

# %% slideshow={"slide_type": "subslide"}
recap([
    "PBT's step is a tournament between segments: the bottom quarter copies the top quarter and perturbs what it copied.",
    f"Pure over Baseline, ratio of medians **{ratio:.2f}**, not the study's 5: copying a Q-table is sound, since Q is "
    "indexed by state and every member faces the same MDP.",
    f"The best run reaches {best_any:.3f} ({100 * best_any / v_star:.0f} % of v*), but only {int(np.sum(all_runs_best > 0.3))} "
    f"of {all_runs_best.size} runs pass 0.3: PBT here is a lottery over runs.",
    "Compare search methods by their distribution over repeated runs: the tightest spread can be a spread of failures.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=6, title="Population-based training")
SETUP = ("16 members, 100,000 steps, a segment of 5,000 steps, bottom 4 copy the top 4, perturbation ×0.8 or ×1.25 "
         "(the course's reading of the study's PBT), 10 independent PBT runs per variant; 90 % bootstrap over runs")


def iqr_of(v):
    return np.subtract(*np.quantile(v, [0.75, 0.25]))


others = [v for v in variants if v != "multi"]
# the ratio of two medians of 10 runs is wide: 30 more runs of each variant, computed in the build (evidence/act06.py)
from crawlerlib.course.evidence import act06 as act06_evidence  # noqa: E402

assert act06_evidence.SETTINGS == SETTINGS
more_pbt = evidence.load("pbt_more_runs")
best40 = {v: np.concatenate([best[v], more_pbt[v]]) for v in ("baseline", "pure")}
ratio40 = np.median(best40["pure"]) / np.median(best40["baseline"])
check.add("C6.1", "Pure beats Baseline ≈5×", "≈5×",
          claims.near(f"ratio of medians Pure / Baseline (best max_v per run, {len(best40['pure'])} runs each)",
                      stats.bootstrap_groups([best40["pure"], best40["baseline"]], lambda a, b: np.median(a) / np.median(b)),
                      5, rel=0.4),
          setup=SETUP.replace("10 independent PBT runs per variant", "10 PBT runs per variant on the page, 30 more of "
                              "Baseline and Pure in the build"),
          measured=f"ratio {ratio40:.2f} over {len(best40['pure'])} runs each (the page's 10: {ratio:.2f})",
          quote="PBT-Pure beats Baseline PBT by about 5×.",
          settle="more PBT runs per variant")
spread_multi = stats.bootstrap_groups([final["multi"]] + [final[v] for v in others],
                                      lambda m, *rest: iqr_of(m) - min(iqr_of(r) for r in rest))
check.add("C6.2", "Multi-seed has the tightest spread", "Multi-seed",
          claims.at_most("IQR of Multi-seed − smallest IQR of the others (final best member)", spread_multi, 0.0,
                         "≤ 0 (Multi-seed the tightest)"),
          setup=SETUP, measured=f"tightest: {variants[tightest]} (IQR {iqr[tightest]:.3f})",
          quote="Multi-seed PBT (each \"agent\" is actually 3 sub-agents averaged together to reduce seed noise) achieves "
                "the tightest outcome spread of any variant",
          settle="several times the runs per variant (40 or more): the spreads of 10 runs differ by less than their "
                 "bootstrap intervals' width",
          note="" if tightest == "multi" else f"{variants[tightest].split(' (')[0]} is tightest by failing consistently"
                                               + ("; Multi-seed has the best median" if top_median == "multi" else ""))
# a maximum has no interval: "the max any method achieved is ≈ 0.38" is read as a share, that of the runs whose best
# max_v passes 0.38 + 20 % (the row's tolerance), with its exact binomial interval over this page's 40 runs and the
# build's 60 more (Baseline and Pure, evidence "pbt_more_runs"): on 40, the share moved from 10 % to 38 % between seed bases
all_best = np.concatenate(list(best.values()) + [more_pbt["baseline"], more_pbt["pure"]])
past = stats.proportion(all_best > 0.38 * 1.2)
check.add("C6.3", "still ≈0.38 at best", "≈0.38",
          [claims.at_most(f"share of the {len(all_best)} runs whose best max_v passes 0.456 (0.38 + 20 %)", past, 0.1,
                          "≤ 10 % (≈ 0.38 is the ceiling of what the runs reach)"),
           claims.near(f"median of the best variant ({variants[top_median].split(' (')[0]})", best[top_median], 0.38, rel=0.2)],
          setup=SETUP + "; the share with its exact (Clopper-Pearson) 90 % interval",
          measured=f"best run {best_any:.3f}; {np.sum(all_best > 0.456)}/{len(all_best)} runs past 0.456; medians "
                   f"{', '.join(f'{np.median(b):.2f}' for b in best.values())}",
          quote="The max velocity any of these methods has ever achieved is still around **0.38**.",
          settle="more PBT runs (the share's exact interval narrows as 1/√runs)",
          note="the lucky runs that evolve γ upward go well past 0.38")
# "junk rewards": after a Baseline exploit step the loser runs the winner's table from its own posture; if the table
# were junk there, the loser would earn much less than the winner earns with the same table in the same segment
def junk_ratio(run):
    """Σ loser's velocity / Σ winner's velocity over the segment after each Q-table copy whose winner crawls."""
    pairs = [(run.velocity[e["loser"], e["step"] // run.interval], run.velocity[e["winner"], e["step"] // run.interval])
             for e in run.lineage if e["copied_q"] and run.velocity[e["winner"], e["step"] // run.interval] >= 0.1]
    return sum(p[0] for p in pairs) / sum(p[1] for p in pairs) if pairs else np.nan


junk = np.array([junk_ratio(r) for r in runs["baseline"]])
junk = junk[np.isfinite(junk)]
check.add("C6.4", "copying the Q-table gives the loser junk rewards", "junk rewards",
          claims.at_most("loser / winner velocity in the segment after a Q-table copy (runs whose winners crawl)",
                         stats.bootstrap_interval(junk, np.median), 0.5, "≤ 0.5 (junk: at most half of what the table earns its winner)"),
          setup=SETUP + f"; Baseline copies whose winner moves ≥ 0.1 in that segment, {len(junk)} runs; ratio of sums per run, "
                        "median over runs",
          measured=f"median ratio {np.median(junk):.2f} over {len(junk)} runs",
          quote="So the loser inherits a policy that was correct in someone else's world, applies it in their own world, "
                "and gets junk rewards.",
          settle="more Baseline runs with crawling winners")
spread_ratio = stats.bootstrap_groups([final["multi"]] + [final[v] for v in others],
                                      lambda m, *rest: iqr_of(m) / max(min(iqr_of(r) for r in rest), 1e-9), n_boot=1000)
check.add("C6.5", "Multi-seed's spread against the next: 260 vs 279 raw (ratio 0.93)", "260 / 279 = 0.93",
          claims.near("IQR of Multi-seed / smallest IQR of the others (final best member)", spread_ratio, 260 / 279,
                      rel=0.2),
          setup=SETUP + "; the study's spreads are in its own raw units, so their ratio is what is compared",
          measured=f"IQR ratio {iqr['multi'] / max(min(iqr[v] for v in others), 1e-9):.2f}",
          quote="achieves the tightest outcome spread of any variant — 260 vs 279 raw",
          settle="several times the runs per variant: a ratio of two IQRs of 10 runs is wide")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C6.1": "does not hold", "C6.2": "inconclusive", "C6.3": "inconclusive", "C6.4": "does not hold",
              "C6.5": "inconclusive"})
assert all(len(r) == 10 for r in runs.values())
assert all(not e["copied_q"] for r in runs["pure"] for e in r.lineage)         # Pure never copies a Q-table
assert all(e["copied_q"] for r in runs["baseline"] for e in r.lineage)         # Baseline always does
assert best_any > 0.38                                                          # some runs beat the study's ceiling
assert np.median(junk) > 0.5                                                    # a copied table is no junk in the loser's body
