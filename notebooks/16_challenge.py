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
# # Act 16 · The class challenge
#
# This course knows something few RL courses do: the exact optimum of its task, v\*, computed by
# Karp's algorithm in act 11. So any learner can be scored on how fast it gets close to the best
# possible gait. This page turns that into a contest, as Berkeley's Pacman contests and Kaggle's
# public and private leaderboards do: **you write an agent, the course grades it against v\*, and
# the class sees a leaderboard.** The target is the study's own best: R-MAX, at a median of 7,595
# steps to 85 % of v\*.
#
# **New words in this act.**
# * *public and held-out split*: the seeds an entry is tuned on, and fresh seeds it is scored on once.
# * *harness*: the code that runs each entry in its own process, with limits, and scores its t85.
#
# *Words used below without explanation (MDP, γ, V and Q, v\*, max_v, % of v\*, t85, greedy_v,
# median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * the challenge's protocol: what an agent file defines, and what it is told;
# * how a run is scored against v\*, and why the ranking uses the *upper* end of an interval;
# * what the course's baselines score, and how an agent that uses the crawler's structure beats them;
# * how low t85 can go, and how to enter.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from tqdm.auto import tqdm

from crawlerlib import challenge, planning, plotting, seeds, stats
from crawlerlib.challenge import harness, leaderboard, scoring
from crawlerlib.course import claims, exercises, recap
from crawlerlib.course.claims import BY_CONSTRUCTION, ClaimCheck

plotting.use_course_style()
SPLIT = challenge.public_split(seeds=seeds(10))  # the published split (another seed set off the main seed base)
STANDARD = SPLIT.variants[0]
STUDY_RMAX_T85 = 7_595  # the study's R-MAX, median steps to 85 % of v* (act 14, C14.3)
GOAL = 5_000  # the course's goal for its reference agent

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The protocol
#
# An agent is **one Python file** defining `make_agent(n_states, n_actions, seed)`, which returns an
# object with `act(state)` and `observe(state, action, reward, next_state)`, and optionally
# `greedy(state)`. The harness owns the loop and counts the steps: from the start state it asks for
# an action, carries out the move, and reports the reward, for the split's budget. The agent never
# sees the tables T and R, nor v\*, nor whether the floor slips; importing `crawlerlib` is refused.
# Here is the complete example, ε-greedy Q-learning with the course's recipe, in plain Python:

# %% slideshow={"slide_type": "subslide"}
example_source = challenge.example_path().read_text()
display(Markdown(f"```python\n{example_source}```"))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **What an agent may be told.** If `make_agent` accepts a keyword `info`, it receives the structure
# a student could read off act 2, and nothing measured: the grid of joint buckets, what each action
# does to it, the edge rule, and the budget. `greedy(state)` answers "what would you do now, without
# exploring?": the harness asks it for every state after the last step and scores that policy
# exactly (greedy_v). A list of actions means "any of these, uniformly", the course's tie rule. An
# agent without `greedy` gets no greedy_v: its `act()` explores, and asking it would change the agent.

# %% slideshow={"slide_type": "subslide"}
info = challenge.agent_info(STANDARD.mdp, STANDARD.budget)
display(Markdown("\n".join(f"* `{key}`: {value}" for key, value in info.items())))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. How a run is scored
#
# Each run, one agent on one seed, is scored by the course's own metrics against the optimum: **t85**,
# the first step at which the trailing 1,000-step mean reaches 85 % of v\* (or never within the
# budget); **max_v** as % of v\*; and **greedy_v** as % of v\*, the exact long-run velocity of the
# policy the agent reports at the end. Per agent, each is a median over the split's seeds with the
# course's 90 % bootstrap interval, a run that never gets there counting as one step after the budget.
#
# **The ranking score is conservative: the upper end of the median t85's interval.** One lucky seed
# moves a median little and its interval's upper end less, so an agent ranks high only if it is
# fast on most seeds; an agent that never gets there on half its seeds scores "never". On the
# held-out split the score is the worst over its variants: an agent must generalise.

# %% slideshow={"slide_type": "subslide"}
example = challenge.grade(challenge.example_path(), SPLIT, progress=True, name="example: Q-learning ε-greedy (Python)")
print(example.report())
example_per_step = np.median([s.loop_seconds for s in example.scores]) / STANDARD.budget

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The harness: a process per run, and limits
#
# Each run starts a Python process of its own, so that no run can leak into another and a crash
# ends one run only. It has a wall-clock limit, a CPU-time limit, a memory limit, a start-up budget
# and a per-call budget (as the contests' start-up and move timeouts), and what it prints is capped.
# An agent that breaks any of these gets a failed row with the reason, and grading goes on.
# **This is not a security sandbox**: an agent runs with the grader's rights; grade code you would
# run yourself. Four faulty agents, one short run each:

# %% slideshow={"slide_type": "subslide"}
FAULTY = {"crashes": "raise RuntimeError('oops')", "answers 7": "return 7", "hangs": "while True: pass",
          "prints a novel": "print('words ' * 100_000)\n        return 0"}
TEMPLATE = """
class Agent:
    def act(self, state):
        {act}

    def observe(self, state, action, reward, next_state):
        pass


def make_agent(n_states, n_actions, seed):
    return Agent()
"""
practice = challenge.public_split(seeds=[0], budget=2000)
faulty = {name: challenge.grade(challenge.AgentFile.from_source(TEMPLATE.format(act=body), name), practice)
          for name, body in tqdm(FAULTY.items(), desc="faulty agents", leave=False)}
display(Markdown("| agent | failure | reason |\n| --- | --- | --- |\n" + "\n".join(
    f"| {name} | `{g.failures[0].kind}` | {g.failures[0].reason.splitlines()[0]} |" for name, g in faulty.items())))

# %% slideshow={"slide_type": "subslide"}
harness_per_step = harness.harness_cost(STANDARD.mdp)
display(Markdown(
    f"The harness's own cost is **{harness_per_step * 1e6:.2f} µs a step** (an agent that does nothing, its two calls "
    f"included). The example agent's loop takes {example_per_step * 1e6:.1f} µs a step in all, so "
    f"{100 * harness_per_step / example_per_step:.0f} % of it is the harness; grading it on the public split took "
    f"{example.wall_seconds:.1f} s ({len(example.scores)} runs of {STANDARD.budget:,} steps, one process each)."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. The baselines
#
# The course's own agents are graded on the same split and seeds and scored by the same code:
# tabular Q-learning and Dyna-Q with the recipe of act 9, R-MAX as act 14 tunes it (R_max = 1), and
# the R-MAX whose guarantee holds (R_max at the largest reward, act 13), which a student's agent is
# not told. They run as the library's jitted agents, the implementations every act measures.

# %% slideshow={"slide_type": "subslide"}
baseline = {name: challenge.grade_baseline(name, SPLIT)
            for name in tqdm(challenge.baselines.BASELINES, desc="baselines", leave=False)}


def median_row(grading):
    s = grading.summaries[0]
    greedy = "—" if s.greedy_pct is None else f"{s.greedy_pct.median:.0f} %"
    return (f"| {grading.name} | {scoring.never_text(s.t85.median, s.budget)} [{scoring.never_text(s.t85.low, s.budget)}, "
            f"{scoring.never_text(s.t85.high, s.budget)}] | {s.max_v_pct.median:.0f} % | {greedy} |")


TABLE_HEAD = "| agent | median t85 [90 % interval] | max_v, % of v* | greedy_v, % of v* |\n| --- | --- | --- | --- |\n"
display(Markdown(TABLE_HEAD + "\n".join(median_row(g) for g in [example, *baseline.values()])))
rmax = baseline["baseline: R-MAX tuned (R_max = 1)"]

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 5. The course's reference agent
#
# What the crawler offers, used on purpose (`crawlerlib/challenge/agents/reference.py`, NumPy only):
#
# * **the joints' structure** (`info`): where every move leads is known before it is tried; only what
#   it pays is not. R-MAX must try a pair to learn where it goes; this agent need not;
# * **determinism**: a move carried out from a state always pays the same, so one try learns it;
# * **a model that generalises the reward**: a move and its inverse pay exactly opposite amounts (the
#   body is dragged back as far as it was pushed), so every step teaches two pairs;
# * **optimism on the reward only**: an untried pair is assumed to pay a quarter of the largest reward
#   seen so far; ten sweeps of value iteration after each new reward (γ = 0.99), as R-MAX's K;
# * **slips learned, not assumed away**: which move was carried out is read off the next state, and
#   the agent plans in expectation over the odds it has counted.

# %% slideshow={"slide_type": "subslide"}
reference = challenge.grade(challenge.bundled("reference"), SPLIT, progress=True)
print(reference.report())
ref = reference.summaries[0]

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(10, 4.2))
rows = [example, *baseline.values(), reference]
never_at = STANDARD.budget * 1.6
for k, g in enumerate(rows):
    t = np.array([never_at if s.t85 is None else s.t85 for s in g.scores], dtype=float)
    ax.plot(t, k + np.linspace(-0.2, 0.2, len(t)), "o", ms=4, color="#d62728" if g is reference else "#1f77b4")
    median = g.summaries[0].t85.median
    ax.plot([never_at if median > STANDARD.budget else median] * 2, [k - 0.3, k + 0.3], "k-", lw=2)
ax.axvline(STUDY_RMAX_T85, color="0.4", ls="--", lw=1.5, label=f"the study's R-MAX: {STUDY_RMAX_T85:,}")
ax.axvline(GOAL, color="0.4", ls=":", lw=1.5, label=f"the goal: {GOAL:,}")
ax.axvline(1000, color=plotting.OPTIMUM_COLOR, lw=1.5, label="the floor: 1,000 (the window)")
ax.set_xscale("log")
ax.set_xticks([1000, 2000, 5000, 10_000, 30_000, never_at], ["1k", "2k", "5k", "10k", "30k", "never"])
ax.set_yticks(range(len(rows)), [g.name.replace("baseline: ", "") for g in rows])
ax.set(xlabel=f"steps to 85 % of v* (dots: {len(STANDARD.seeds)} seeds; bars: medians)",
       title="The public split: t85 of the example, the baselines and the reference agent")
ax.legend(loc="lower right", fontsize=8)
fig.tight_layout()
plotting.save(fig, "challenge_t85.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"The reference agent reaches 85 % of v\\* after a median of **{ref.t85.median:,.0f}** steps (90 % interval "
    f"{ref.t85.low:,.0f} to {ref.t85.high:,.0f}), against the study's R-MAX at {STUDY_RMAX_T85:,} and the course's R-MAX "
    f"at {rmax.summaries[0].t85.median:,.0f} on the same seeds: **{rmax.summaries[0].t85.median / ref.t85.median:.1f}× "
    f"fewer steps**, within the goal of {GOAL:,}. Its final policy is worth {ref.greedy_pct.median:.0f} % of v\\* "
    f"(median greedy_v). Its grading took {reference.wall_seconds:.1f} s."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 6. How low can t85 go?
#
# Not below 1,000: the trailing mean is not defined until its window is full. An agent that knew the
# optimal gait from its first step would score exactly that. Every other agent must first find the
# gait, and what the search costs shows up in t85.
#
# **Exercise 16.1: t85 after exploring** (derive, then check). An agent earns nothing for its first
# `E` steps, then runs the optimal gait, at v\* a step on average, for ever. Write its t85 as a
# function of `E`, before looking at any trace.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def t85_after(explore_steps):
    """t85 of an agent that earns nothing for ``explore_steps`` steps, then runs the optimal gait."""
    # BEGIN SOLUTION
    return max(1000, explore_steps + 850)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("16.1", t85_after)
# exercises.hint("16.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("16.1").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
optimal_gait = planning.rollout(STANDARD.mdp, planning.value_iteration(STANDARD.mdp).policy, steps=STANDARD.budget)
optimal_t85 = scoring.score_run(STANDARD, 0, 0, optimal_gait, None).t85
display(Markdown(
    f"Measured: the optimal policy, run from the start state, scores t85 = **{optimal_t85:,}**, the floor. By the "
    f"exercise's law, the reference agent's median of {ref.t85.median:,.0f} costs as much as about "
    f"{ref.t85.median - 850:,.0f} steps of exploring with nothing to show for them, and the study's R-MAX's "
    f"{STUDY_RMAX_T85:,} about {STUDY_RMAX_T85 - 850:,}. So {ref.t85.median - optimal_t85:,.0f} steps of t85 is all the "
    "room left below the reference agent: no agent, however clever, can gain more."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 7. The held-out split
#
# The public split is for practice: its seeds are published, so an agent can be tuned to them. The
# grading split is held out: its seeds are spawned (`SeedSequence`) from a secret only the instructor
# knows, and it adds variants no agent was tuned on: CS188's own 9 × 13 resolution and the slippery
# floor of appendix A1 (p = 0.1, where v\* is the optimal gain). Without the secret its seeds cannot be
# recomputed; the split's name carries a commitment, a hash of the secret, so that two gradings can be
# seen to use the same one. A secret typed on a public page is no secret, so this demonstration uses a
# small split (one seed a variant; a grading has five) whose seeds anyone can now compute:

# %% slideshow={"slide_type": "subslide"}
demo = challenge.heldout_split("a secret this page has published", seeds_per_variant=1)
held_out = challenge.grade(challenge.bundled("reference"), demo, progress=True)
print(held_out.report())

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 8. Enter the challenge
#
# 1. `crawler challenge example > my_agent.py`: the example agent, a file to change;
# 2. `crawler challenge run my_agent.py`: grade it on the public split (about as long as the example's
#    grading above) and add its row to the board, `build/challenge/leaderboard.jsonl`;
# 3. `crawler challenge board`: the board, each split ranked apart.
#
# In class, the instructor grades everyone's file on the held-out split with the secret in the
# environment (`CRAWLER_CHALLENGE_SECRET=… crawler challenge run my_agent.py --split heldout`), and
# the board shows both. The board is an append-only file: two graders adding rows at once lose none.
# This page's own rows:

# %% slideshow={"slide_type": "subslide"}
board_path = leaderboard.default_path()
for grading in [example, *baseline.values(), reference]:
    leaderboard.append(grading.row(), board_path)
display(Markdown(leaderboard.markdown(leaderboard.read(board_path)[0], SPLIT.name)))

# %% slideshow={"slide_type": "subslide"}
recap([
    f"An agent is one file: make_agent, act, observe (and greedy); graded here in {example.wall_seconds:.1f} s for "
    f"{len(example.scores)} seeds, the harness costing {harness_per_step * 1e6:.2f} µs a step.",
    "Every run is scored against v*: t85, max_v and greedy_v; the ranking takes the upper end of the median t85's "
    "90 % interval, and the weakest variant on the held-out split.",
    f"The course's R-MAX needs a median of {rmax.summaries[0].t85.median:,.0f} steps; the reference agent, which uses the "
    f"joints' structure and the rewards' symmetry, {ref.t85.median:,.0f}.",
    f"No agent can score below {optimal_t85:,}: the window must fill; each step of exploring past the first 150 costs "
    "one step of t85.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=16, title="The class challenge")
SETUP = (f"the public split: the 36 × 52 crawler, {len(STANDARD.seeds)} seeds, {STANDARD.budget:,} steps each, every run "
         "in its own process; median t85 with a 90 % bootstrap interval (a 'never' counts after the budget)")
check.add("C16.1", "(the course's) an agent that uses the crawler's structure reaches 85 % of v* within the goal of "
          "5,000 steps, beating the study's R-MAX (7,595)", "7,595 (the study's R-MAX)",
          claims.at_most("reference agent's median t85", (ref.t85.median, ref.t85.low, ref.t85.high), GOAL),
          setup=SETUP + "; the goal of 5,000 is the course's",
          measured=f"reference agent's median t85 {ref.t85.median:,.0f} [{ref.t85.low:,.0f}, {ref.t85.high:,.0f}]",
          course_reading=True)
ratio = stats.bootstrap_groups(
    [[s.t85 or STANDARD.budget + 1 for s in rmax.scores], [s.t85 or STANDARD.budget + 1 for s in reference.scores]],
    lambda a, b: np.median(a) / np.median(b))
check.add("C16.2", "(the course's) on the same seeds, the reference agent needs at most half the steps of the course's "
          "R-MAX", "—", claims.at_least("R-MAX's median t85 / the reference agent's", ratio, 2.0), setup=SETUP,
          course_reading=True)
all_t85 = [s.t85 for g in [example, *baseline.values(), reference] for s in g.scores if s.t85 is not None]
check.by_construction("C16.3", "no agent scores t85 below 1,000 (the trailing window must fill)", "—",
                      f"smallest t85 of this page: {min(all_t85):,}", holds=min(all_t85) >= 1000, setup=SETUP,
                      course_reading=True)
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C16.1": "holds", "C16.2": "holds", "C16.3": BY_CONSTRUCTION})
assert example.ok and reference.ok and held_out.ok and all(g.ok for g in baseline.values())
assert all(not g.ok for g in faulty.values())
assert reference.score < rmax.score                                   # the ranking agrees with the medians
assert harness_per_step < 0.5 * example_per_step                      # the harness is small against the agent
assert optimal_t85 == 1000
