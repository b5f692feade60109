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
# # Appendix A2 · Policy gradients
#
# Every learner of the acts estimated *values*, Q(s, a), and acted greedily on them. Policy-gradient
# methods skip the values: they write the policy itself as a differentiable function, π_θ(a | s),
# and climb the gradient of the return with respect to θ. This appendix builds the two that matter
# most, REINFORCE (Williams 1992) and PPO (Schulman et al. 2017), puts them on the crawler against
# Q-learning at the same number of real steps, and then on two Gymnasium tasks that one of the
# course's source documents used, Acrobot-v1 and MountainCar-v0, beside that source's discretised
# Q-learning.
#
# *Words used below without explanation (MDP, γ, V and Q, v\*, max_v, mean_v, % of v\*, greedy_v,
# median and bootstrap interval) are defined in act 2, its glossary last.*
#
# > **New words in this appendix**
# > * **policy π_θ(a | s)**: the probability of each move in each state, written as a function of parameters θ.
# > * **softmax policy**: probabilities proportional to exp(score), one score per move.
# > * **score function**: ∇_θ log π_θ(a | s), the direction that makes the move taken more likely.
# > * **policy gradient**: the gradient of the expected return with respect to θ; its estimate from runs moves θ.
# > * **return G_t**: the discounted sum of the rewards from step t on, r_t + γ r_{t+1} + ….
# > * **baseline b(s)**: a number subtracted from G_t that does not depend on the move; it changes no expectation,
# >   only the noise.
# > * **advantage A_t**: how much better the move taken at step t turned out than the state's expected value:
# >   G_t − V(s_t), or its GAE estimate; positive makes the move more likely, negative less.
# > * **critic**: a learned estimate V(s) of a state's value under the current policy (here linear in the features),
# >   used to compute advantages; the policy it serves is the **actor**.
# > * **TD error δ_t**: r_t + γ V(s_{t+1}) − V(s_t), the surprise of one step by the critic's lights.
# > * **GAE(λ)**: the advantage Σ_k (γλ)^k δ_{t+k}; λ = 0 trusts the critic (one step), λ = 1 is G_t − V(s_t).
# > * **PPO's clipped surrogate**: the objective that re-uses a segment for several steps without moving the policy
# >   far from the one that collected it.
#
# **You will learn**
#
# * what a softmax policy is and why ∇ log π is all a policy gradient needs;
# * REINFORCE and its baseline, PPO's clipped surrogate and GAE, each written out and checked;
# * why policy gradients need the random walk to find reward first, on the crawler and on a sparse task;
# * which claims of the source about Q-learning and REINFORCE on the Gym tasks survive a re-run.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import gymnasium
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from tqdm.auto import tqdm

from crawlerlib import CrawlerMDP, agents, classic, metrics, physics, planning, plotting, seed, seeds, stats
from crawlerlib.agents import policy_gradient as pg
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
small = CrawlerMDP(9, 13)  # CS188's resolution: 117 states
v_small = planning.max_mean_cycle(small)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. A policy you can differentiate
#
# Give every state a feature vector φ(s) and every action a column of weights θ_a. The **softmax
# policy** turns the scores φ(s)ᵀθ_a into probabilities:
#
# $$\pi_\theta(a \mid s) = \frac{\exp(\phi(s)^\top \theta_a)}{\sum_b \exp(\phi(s)^\top \theta_b)}.$$
#
# Two feature maps: **one-hot** (one feature per state: a table in disguise, nothing is shared) and
# **angle bumps** (6 × 6 Gaussian bumps over the two joint angles: neighbouring states share what
# they learn). The **policy-gradient theorem** says the gradient of the expected return is
# E[∇_θ log π_θ(a_t | s_t) · (return after t)], so everything rests on ∇ log π, the *score function*.

# %% [markdown] slideshow={"slide_type": "fragment"}
# **Exercise A2.1: the score function of a softmax policy.** Write ∇_θ log π_θ(a | s) for the policy
# above: an array of θ's shape (features × actions). Work it out on paper first: log π(a|s) is the
# score of a minus the log of the sum of all exponentiated scores.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def score_function(theta, phi_s, a):
    """∇_θ log π(a | s) for a softmax over the scores phi_s @ theta; the shape of theta."""
    # BEGIN SOLUTION
    scores = phi_s @ theta
    probabilities = np.exp(scores - scores.max())
    probabilities /= probabilities.sum()
    chosen = np.zeros_like(probabilities)
    chosen[a] = 1.0
    return np.outer(phi_s, chosen - probabilities)
    # END SOLUTION

# %% slideshow={"slide_type": "-"} tags=["check"]
exercises.check("A2.1", score_function)
# exercises.hint("A2.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A2.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. The two algorithms, on the page
#
# **REINFORCE with a baseline.** Run the policy for a segment of H steps, compute each step's
# discounted return G_t = r_t + γ r_{t+1} + …, and move θ along
# mean_t ∇ log π(a_t | s_t) (G_t − b(s_t)). The difference G_t − b(s_t) is the step's **advantage**: how much
# better the move turned out than the state usually goes, so a move is made more likely when it beat that
# and less likely when it fell short. The baseline b, here a linear estimate of the state's value
# learned alongside (a **critic**: it judges states, the policy acts), changes no expectation (it does not
# depend on the action) but removes much of the variance. The crawler never ends, so a segment's returns are cut at its end.
#
# Below, one segment of a random policy on the 9 × 13 crawler, the gradient written with plain
# loops, beside the library's vectorised `policy_gradient.reinforce_gradient`. The loop calls
# `policy_gradient.log_policy_gradient`, the library's answer to exercise A2.1.

# %% slideshow={"slide_type": "subslide"}
rng = np.random.default_rng(7)
phi = pg.policy_features(small, "angles")
theta = 0.3 * rng.normal(size=(phi.shape[1], 4))
states, actions, rewards, s = [], [], [], small.start
for _ in range(200):  # one segment of the policy θ
    p = pg.policy_probabilities(theta, phi[s][None, :])[0]
    a = int(rng.choice(4, p=p))
    states.append(s), actions.append(a), rewards.append(small.R[s, a])
    s = int(small.T[s, a])

gamma, baseline_weights = 0.99, 0.1 * rng.normal(size=phi.shape[1])
G, returns = 0.0, [0.0] * 200
for t in reversed(range(200)):  # G_t = r_t + γ G_{t+1}
    G = rewards[t] + gamma * G
    returns[t] = G
gradient = np.zeros_like(theta)
for t in range(200):
    advantage = returns[t] - phi[states[t]] @ baseline_weights
    gradient += pg.log_policy_gradient(theta, phi[states[t]], actions[t]) * advantage / 200

library = pg.reinforce_gradient(theta, phi[states], np.array(actions), pg.discounted_returns(np.array(rewards), gamma),
                                phi[states] @ baseline_weights)
reinforce_agrees = np.allclose(gradient, library, atol=1e-12)
display(Markdown(f"The loop and the library {'agree to within 10⁻¹²' if reinforce_agrees else 'DISAGREE'}; "
                 f"the gradient's largest entry is "
                 f"{np.abs(gradient).max():.3f}."))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **PPO** re-uses a segment for several gradient steps. After the first, the data come from an older
# policy π_old, so each step is weighted by the ratio ρ_t = π_θ(a_t|s_t) / π_old(a_t|s_t), and the
# objective is *clipped* so that no step can profit from pushing ρ beyond [1 − ε, 1 + ε]:
#
# $$L(\theta) = \operatorname{mean}_t \min\big(\rho_t A_t,\ \operatorname{clip}(\rho_t, 1-\epsilon, 1+\epsilon) A_t\big).$$
#
# Its advantage A_t is **GAE**: A_t = Σ_k (γλ)^k δ_{t+k}, the discounted sum of one-step errors
# δ_t = r_t + γV(s_{t+1}) − V(s_t); λ trades the bias of V for the variance of the returns. Where the
# clipped term is the smaller, it is constant in θ and contributes no gradient. Below, GAE written out as
# the backward recursion A_t = δ_t + γλ A_{t+1} (the sum above, one term at a time, from the segment's end,
# where the critic's value of the next state closes the sum) and compared with `policy_gradient.advantages_gae`;
# then the gradient sample by sample, compared with `policy_gradient.ppo_gradient`.

# %% slideshow={"slide_type": "subslide"}
old_log_prob = np.log(pg.policy_probabilities(theta, phi[states])[np.arange(200), actions])
values = phi[states] @ baseline_weights  # the critic's V(s_t) (here the random baseline of the cell above)
lam, after = 0.95, float(phi[s] @ baseline_weights)  # V of the state the segment ends in
gae, running = np.zeros(200), 0.0
for t in reversed(range(200)):
    next_value = values[t + 1] if t + 1 < 200 else after
    td_error = rewards[t] + gamma * next_value - values[t]  # δ_t: the step's surprise by the critic's lights
    running = td_error + gamma * lam * running  # A_t = δ_t + γλ A_{t+1}
    gae[t] = running
gae_agrees = np.allclose(gae, pg.advantages_gae(np.array(rewards), values, after, gamma, lam), atol=1e-12)
newer = theta + 0.5 * rng.normal(size=theta.shape)  # a policy some steps later: ratios on both sides of the clip
clip, ppo_loop, clipped = 0.2, np.zeros_like(theta), 0
for t in range(200):
    ratio = pg.policy_probabilities(newer, phi[states[t]][None, :])[0, actions[t]] / np.exp(old_log_prob[t])
    if ratio * gae[t] <= np.clip(ratio, 1 - clip, 1 + clip) * gae[t]:  # the unclipped term is the minimum
        ppo_loop += gae[t] * ratio * pg.log_policy_gradient(newer, phi[states[t]], actions[t]) / 200  # ∇ρ = ρ ∇ log π
    else:
        clipped += 1
ppo_library = pg.ppo_gradient(newer, old_log_prob, phi[states], np.array(actions), gae, clip)
ppo_agrees = np.allclose(ppo_loop, ppo_library, atol=1e-12)
display(Markdown(f"GAE by hand and `advantages_gae`: {'the same to within 10⁻¹²' if gae_agrees else 'DIFFERENT'}. "
                 f"{clipped} of the 200 steps are clipped and give no gradient. The loop and the library "
                 f"{'agree to within 10⁻¹²' if ppo_agrees else 'DISAGREE'}."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. On the crawler, against Q-learning
#
# The agents of the library, `agents.reinforce` and `agents.ppo`, learn from consecutive segments of
# 200 and 256 steps; a linear value function on the same features serves as REINFORCE's baseline and
# PPO's critic. First CS188's 9 × 13 crawler, 50,000 steps. Policy gradients have a step size of their
# own and none of the acts tuned it, so each agent gets a sweep over four step sizes on 3 tuning seeds;
# the best is then run on 10 fresh seeds, beside Q-learning with act 9's recipe (α = 0.5, γ = 0.99).

# %% slideshow={"slide_type": "-"}
BUDGET, STEP_SIZES = 50_000, (0.05, 0.2, 0.5, 2.0)
PG_AGENTS = {"REINFORCE, one-hot": (agents.reinforce, "one_hot"), "REINFORCE, angle bumps": (agents.reinforce, "angles"),
             "PPO, one-hot": (agents.ppo, "one_hot"), "PPO, angle bumps": (agents.ppo, "angles")}
tuning, evaluation = seeds(3, start=500), seeds(10)


def sweep_step_sizes(names):
    """Median max_v (fraction of v*) of the tuning seeds at every step size, for the agents ``names``."""
    return {name: [np.median(metrics.max_velocity(PG_AGENTS[name][0](small, BUDGET, tuning, features=PG_AGENTS[name][1],
                                                                     lr=lr).rewards)) / v_small for lr in STEP_SIZES]
            for name in tqdm(names, desc="step-size sweep", leave=False)}


sweep = sweep_step_sizes(list(PG_AGENTS)[:2])  # REINFORCE here, PPO in the next cell: a few seconds each

# %% slideshow={"slide_type": "subslide"}
sweep |= sweep_step_sizes(list(PG_AGENTS)[2:])
best_lr = {name: STEP_SIZES[int(np.argmax(scores))] for name, scores in sweep.items()}
display(Markdown("Median max_v of the 3 tuning seeds, % of v\\*:\n\n| agent | " + " | ".join(f"lr {lr}" for lr in STEP_SIZES)
                 + " |\n| --- |" + " ---: |" * len(STEP_SIZES) + "\n"
                 + "\n".join(f"| {name} | " + " | ".join(f"{100 * v:.0f} %" for v in scores) + " |" for name, scores in sweep.items())))

# %% slideshow={"slide_type": "subslide"}
runs = {name: agent(small, BUDGET, evaluation, features=f, lr=best_lr[name])
        for name, (agent, f) in tqdm(PG_AGENTS.items(), desc="10 seeds each", leave=False)}
runs["Q-learning"] = agents.q_learning(small, BUDGET, evaluation, alpha=0.5, gamma=0.99)
score = {name: 100 * metrics.max_velocity(r.rewards) / v_small for name, r in runs.items()}
late = {name: 100 * metrics.mean_velocity(r.rewards[:, -10_000:]) / v_small for name, r in runs.items()}
rows = ["| agent | step size (sweep: " + ", ".join(map(str, STEP_SIZES)) + ") | max_v, % of v\\* (median, 10 seeds) | "
        "mean_v of the last 10k steps | seeds below 10 % at the end |", "| --- | ---: | ---: | ---: | ---: |"]
for name in runs:
    rows.append(f"| {name} | {best_lr.get(name, '— (act 9)')} | {np.median(score[name]):.0f} % | {np.median(late[name]):.0f} % | "
                f"{int((late[name] < 10).sum())} of 10 |")
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(8, 4.4))
colors = {"Q-learning": "k", "REINFORCE, one-hot": "#1f77b4", "REINFORCE, angle bumps": "#17becf",
          "PPO, one-hot": "#d62728", "PPO, angle bumps": "#ff7f0e"}
for name, r in runs.items():
    trace = 100 * metrics.trailing_mean(r.rewards) / v_small
    steps_axis = np.arange(BUDGET - trace.shape[1] + 1, BUDGET + 1)  # the trailing mean starts at the first full window
    q25, q50, q75 = np.quantile(trace, [0.25, 0.5, 0.75], axis=0)
    ax.plot(steps_axis[::100], q50[::100], color=colors[name], label=name)
    ax.fill_between(steps_axis[::100], q25[::100], q75[::100], color=colors[name], alpha=0.12)
ax.axhline(100, color="gray", ls="--", lw=1, label="v* (Karp)")
ax.set(xlabel="real steps", ylabel="velocity over the last 1,000 steps, % of v*", ylim=(-5, 110),
       title="9 × 13 crawler: policy gradients against Q-learning (median and IQR of 10 seeds)")
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
plotting.save(fig, "pg_crawler.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Where a policy gradient gets stuck.** Some runs end with a velocity near 0. Where does their
# final policy keep the robot? Follow each one for 3,000 steps and count where it spends the last 1,000.

# %% slideshow={"slide_type": "subslide"}
def where_it_stays(mdp, logits, rng, steps=3000, last=1000):
    """(most visited state, its share of the last ``last`` steps) of the softmax policy with these logits."""
    probabilities = np.exp(logits - logits.max(axis=1, keepdims=True))
    probabilities /= probabilities.sum(axis=1, keepdims=True)
    s, counts = mdp.start, np.zeros(mdp.n_states)
    for t in range(steps):
        s = mdp.T[s, rng.choice(4, p=probabilities[s])]
        if t >= steps - last:
            counts[s] += 1
    return mdp.decode(int(counts.argmax())), counts.max() / last


stuck = [(name, k) for name in PG_AGENTS for k in range(10) if late[name][k] < 10]
stays = [where_it_stays(small, runs[name].Q[k], np.random.default_rng(k)) for name, k in stuck]
parked = {state for state, share in stays if share > 0.5}
corner = [(name, k) for (name, k), (state, share) in zip(stuck, stays) if share > 0.5]
at_5000 = [100 * metrics.trailing_mean(runs[name].rewards[k:k + 1])[0, 5000 - 1000] / v_small for name, k in stuck]


def exits(state):
    """The rewards of the moves out of ``state`` (arm, hand) and of the moves that stay, by move name."""
    s = int(np.ravel_multi_index(state, (small.n_arm, small.n_hand)))
    leave = {physics.ACTION_NAMES[a]: small.R[s, a] for a in range(4) if small.T[s, a] != s}
    stay = {physics.ACTION_NAMES[a]: small.R[s, a] for a in range(4) if small.T[s, a] == s}
    return leave, stay


def listed(moves):
    return ", ".join(f"{name} {reward:+.3f}" for name, reward in moves.items())


def why_it_stays(state):
    """What the rewards around ``state`` tell a policy gradient: the sentence is chosen by the printed numbers."""
    leave, stay = exits(state)
    text = f"From {state}, the moves that leave pay {listed(leave)}; the moves that push a joint against its limit " \
           f"({listed(stay)}) stay put. "
    if max(leave.values()) < -5e-4:
        return text + ("Leaving costs at once, staying costs nothing: a policy that climbs the gradient of the return "
                       "learns, correctly for what it has just seen, to stay.")
    if max(abs(r) for r in leave.values()) < 5e-4:
        return text + ("Leaving pays nothing at once, exactly what staying pays: in the corner the returns of the moves "
                       "differ only by what comes later, which a collapsed policy rarely sees, so the gradient has "
                       "almost nothing to push it out with.")
    return text + "One move out pays at once; what holds the policy there is what it learned elsewhere, not this state's reward."


display(Markdown(
    f"{len(stuck)} of the 40 policy-gradient runs end below 10 % of v\\*. "
    + (f"Of these, {len(corner)} park the robot: more than half of their last 1,000 steps are spent in one state ("
       + ", ".join(map(str, sorted(parked))) + " as (arm, hand) buckets). "
       + " ".join(why_it_stays(state) for state in sorted(parked))
       + f" The collapse comes early: at step 5,000 these runs already crawl at a median {np.median(at_5000):.0f} % of v\\* "
       "over their last 1,000 steps. With angle bumps, what the policy learns in the corner spreads to the states around "
       "it, and it leaves less and less often: a local optimum the gradient cannot leave, because near it every direction "
       "looks worse. Q-learning's ε keeps trying every move, and its values, unlike a policy's probabilities, remember "
       "that a move led somewhere better." if corner else "")))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise A2.2: what a median of a few seeds can show.** The step sizes above were chosen on the median of 3
# tuning seeds. Suppose a learner escapes the collapse on a share q of seeds, independently from seed to seed.
# Derive, on paper first, the chance that the median of n seeds (n odd) is an escape, and write it as a function.
# The next cell uses it to read the sweep's choice for PPO with angle bumps.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def median_escapes(q, n):
    """The chance that the median of n independent seeds (n odd) escapes, each escaping with probability q."""
    # BEGIN SOLUTION
    from math import comb

    return sum(comb(n, k) * q ** k * (1 - q) ** (n - k) for k in range((n + 1) // 2, n + 1))
    # END SOLUTION

# %% slideshow={"slide_type": "-"} tags=["check"]
exercises.check("A2.2", median_escapes)
# exercises.hint("A2.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A2.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
tuned_ppo = sweep["PPO, angle bumps"][STEP_SIZES.index(best_lr["PPO, angle bumps"])]
fresh_ppo = score["PPO, angle bumps"] / 100
fresh_ok = float(np.mean(late["PPO, angle bumps"] >= 10))  # the share of fresh seeds that do not collapse
if exercises.ready("A2.2", median_escapes):  # your function of exercise A2.2
    chance = f"a chance of {100 * median_escapes(fresh_ok, 3):.0f} % (your `median_escapes`)"
else:
    chance = "a chance exercise A2.2 computes"
display(Markdown(
    f"**Tuning seeds and fresh ones.** PPO with angle bumps scored a median {100 * tuned_ppo:.0f} % of v\\* on its 3 "
    f"tuning seeds at step size {best_lr['PPO, angle bumps']}, the best of the sweep, and {100 * np.median(fresh_ppo):.0f} % "
    "on the 10 fresh seeds. " + ("The two agree. " if abs(tuned_ppo - np.median(fresh_ppo)) < 0.2 else
    "The sweep did not measure that step size wrongly; it measured it on too few seeds. ") + "At this "
    f"step size {100 * fresh_ok:.0f} % of fresh runs escape the collapse, and a median of 3 seeds shows an escape "
    f"whenever 2 of the 3 escape: {chance}. A choice made on 3 seeds is a choice made on the "
    "luck of those seeds, and picking the best of four such choices picks the luckiest: this is why every score of "
    "the course comes from seeds that did not take part in choosing."))

# %% slideshow={"slide_type": "-"}
big = CrawlerMDP()
v_big = planning.max_mean_cycle(big)
few = seeds(5)
big_runs = {}


def train_big(name):
    """A policy-gradient agent on the acts' crawler (an agent a cell: a few seconds each)."""
    big_runs[name] = PG_AGENTS[name][0](big, 100_000, few, features=PG_AGENTS[name][1], lr=best_lr[name], progress=True)


train_big("REINFORCE, one-hot")

# %% slideshow={"slide_type": "subslide"}
train_big("PPO, one-hot")
big_runs["random moves (ε = 1)"] = agents.q_learning(big, 100_000, few, alpha=0.5, gamma=0.99,
                                                     epsilon=agents.schedules.constant(1.0))
big_runs["Q-learning"] = agents.q_learning(big, 100_000, few, alpha=0.5, gamma=0.99)
big_score = {name: 100 * metrics.max_velocity(r.rewards) / v_big for name, r in big_runs.items()}
display(Markdown("**At the course's resolution.** The acts' crawler has 1,872 states. The same agents at the best step "
                 "sizes above, 5 seeds of 100,000 steps, beside a walk of uniformly random moves (ε = 1). Median max_v: " + ", ".join(
    f"{name} **{np.median(v):.0f} %**" for name, v in big_score.items())
    + " of v\\*. The policy-gradient agents score what random moves score: in 100,000 steps the random "
    "walk of their initial policy never finds the narrow band of states where the tip pushes on the ground "
    "often enough for the gradient to point anywhere. Q-learning's greedy choices and its optimism about "
    "untried pairs (every Q starts at 0, above anything that drags backwards) take it there."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. Two Gymnasium tasks
#
# The source ran Q-learning and REINFORCE on **Acrobot-v1** (two links hanging down; torque on the
# middle joint; swing the tip above a line; −1 a step, at most 500 steps) and **MountainCar-v0** (a car
# in a valley too weak to drive up; build momentum; −1 a step, at most 200 steps; reward only by
# *ending* sooner). Gymnasium steps them in Python, tens of microseconds a step with its wrappers,
# so `crawlerlib.classic` writes their dynamics again as jitted loops. Below, MountainCar's step in
# plain Python, and both tasks checked against Gymnasium's own `step` from the same states.

# %% slideshow={"slide_type": "subslide"}
def mountain_car_step(position, velocity, action):
    """Gymnasium's MountainCar-v0 dynamics: force 0.001 per push, gravity 0.0025 along the slope cos(3x)."""
    velocity = min(max(velocity + (action - 1) * 0.001 - 0.0025 * np.cos(3 * position), -0.07), 0.07)
    position = min(max(position + velocity, -1.2), 0.6)
    if position == -1.2 and velocity < 0:
        velocity = 0.0  # the left wall stops the car
    return position, velocity, position >= 0.5  # the goal flag at x = 0.5


rng = np.random.default_rng(3)
worst = {name: 0.0 for name in classic.TASKS}
for name in classic.TASKS:
    env = gymnasium.make(name).unwrapped
    for _ in range(5):
        env.reset(seed=int(rng.integers(1 << 30)))
        for _ in range(classic.TASKS[name].max_steps):
            before, action = np.array(env.state, dtype=float), int(rng.integers(3))
            ours, reward, done = classic.step(name, before, action)
            _, gym_reward, gym_done, _, _ = env.step(action)
            worst[name] = max(worst[name], float(np.abs(ours - np.array(env.state, dtype=float)).max()))
            worst[name] += 0.0 if (reward, done) == (gym_reward, gym_done) else np.inf
            if name == "MountainCar-v0":
                worst[name] = max(worst[name], float(np.abs(np.array(mountain_car_step(*before, action)[:2]) - ours).max()))
            if gym_done:
                break
dynamics_agree = all(w < 1e-12 for w in worst.values())
display(Markdown("Gymnasium's next state and ours over 5 random episodes (plain Python and jitted for MountainCar): "
                 + ", ".join(f"{k} {'within 10⁻¹²' if v < 1e-12 else f'{v:.1e} apart'}" for k, v in worst.items())
                 + (" — the same dynamics (Gymnasium's cos and sin are the platform's, ours the course's own, so the "
                    "last bits may differ)." if dynamics_agree else " — they DISAGREE.")))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **The source's Q-learning.** Cut each observation dimension into n = 2 equal bins ("the optimal
# force depends only on the sign of position and velocity"), so MountainCar has 2² = 4 cells and
# Acrobot 2⁶ = 64, and run tabular Q-learning on the cells. The source found that decaying the
# learning rate and ε "is helpful for encouraging the policy to converge". The control is the same
# learner with both held at their starting values: α = 0.5 and ε = 0.5, against α decaying ×0.995 per
# episode to 0.01 and ε ×0.995 to 0. 1,000 episodes; afterwards each learned table's greedy policy
# plays 100 fresh episodes. On MountainCar only some runs ever find the flag, so the share that do is
# what moves the mean: it gets 100 seeds (a run takes milliseconds), Acrobot 10. (A time-limit cut is
# not a terminal state: its target still bootstraps.)

# %% slideshow={"slide_type": "subslide"}
EPISODES, GYM_SEEDS = 1000, {"MountainCar-v0": seeds(100), "Acrobot-v1": seeds(10)}
Q_SETTINGS = {"constant α, ε": dict(alpha=0.5, epsilon=0.5),
              "decaying α, ε": dict(alpha=0.5, epsilon=0.5, alpha_decay=0.995, epsilon_decay=0.995, alpha_min=0.01)}
q_runs, greedy = {}, {}


def train_q(name):
    for setting, kwargs in tqdm(Q_SETTINGS.items(), desc=f"Q-learning on {name}", leave=False):
        q_runs[name, setting] = classic.q_learning(name, EPISODES, GYM_SEEDS[name], bins=2, **kwargs)
        greedy[name, setting] = classic.greedy_returns(name, q_runs[name, setting].policy, bins=2, episodes=100,
                                                       seed=seed(3000)).mean(axis=1)


def q_table(name):
    limit = -classic.TASKS[name].max_steps
    rows = [f"{name}, {len(GYM_SEEDS[name])} seeds:\n", "| Q-learning, 2 bins | training return, last 100 episodes (median) | "
            "greedy policy's return (mean of seeds) | seeds whose greedy policy ends episodes early |", "| --- | ---: | ---: | ---: |"]
    for setting in Q_SETTINGS:
        g = greedy[name, setting]
        rows.append(f"| {setting} | {np.median(q_runs[name, setting].returns[:, -100:].mean(axis=1)):.0f} | {g.mean():.0f} | "
                    f"{int((g > limit + 1).sum())} of {g.size} |")
    display(Markdown("\n".join(rows)))


train_q("MountainCar-v0")
q_table("MountainCar-v0")

# %% slideshow={"slide_type": "subslide"}
train_q("Acrobot-v1")
q_table("Acrobot-v1")

# %% slideshow={"slide_type": "subslide"}
tables = np.array([np.eye(3)[list(np.unravel_index(k, (3, 3, 3, 3)))] for k in range(81)])  # Q = one-hot of the action
policy_returns = classic.greedy_returns("MountainCar-v0", tables, bins=2, episodes=100, seed=seed(2000)).mean(axis=1)
best_sign = int(np.argmax(policy_returns))
# the winner of 81 is re-played on 200 fresh episodes: its score on the episodes that chose it is biased upwards
best_sign_returns = classic.greedy_returns("MountainCar-v0", tables[[best_sign]], bins=2, episodes=200, seed=seed(1000))[0]
cells = ["left & slower", "left & faster", "right & slower", "right & faster"]  # position bin × velocity bin
ACTION_WORDS = ["push left", "coast", "push right"]
best_moves = ", ".join(f"{c}: {ACTION_WORDS[a]}" for c, a in zip(["x < −0.3, v < 0", "x < −0.3, v ≥ 0", "x ≥ −0.3, v < 0",
                                                                  "x ≥ −0.3, v ≥ 0"], tables[best_sign].argmax(axis=1)))
threshold = classic.TASKS["MountainCar-v0"].reward_threshold
q_best = np.median(greedy["MountainCar-v0", "decaying α, ε"])
display(Markdown(
    "**Is the sign really enough?** On MountainCar the claim can be checked exhaustively: a 2-bin policy assigns one "
    "of 3 actions to each of the 4 cells, 3⁴ = 81 policies, each played for 100 episodes. "
    f"The best of the 81 policies returns **{policy_returns[best_sign]:.1f}** ({best_moves}), and "
    f"{best_sign_returns.mean():.1f} on 200 fresh episodes; Gymnasium calls "
    f"{threshold:.0f} solved. {int((policy_returns > -200).sum())} of the 81 ever reach the flag. So the sign of the "
    f"velocity *is* enough to drive up the hill. Yet the 2-bin Q-learner's greedy policy returns {q_best:.0f} (the median of "
    f"100 seeds; {int((greedy['MountainCar-v0', 'decaying α, ε'] > -199).sum())} of them ever reach the flag): the table "
    "can hold the right policy, and Q-learning mostly does not find it. A cell lumps together states whose futures differ "
    "(the bottom of the valley and the slope below the flag), so the values it bootstraps from are averages over "
    "situations the learner cannot tell apart, and in a task where every step pays −1 until the flag is reached, "
    "ε-greedy moves almost never reach it."))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **REINFORCE and PPO on the Gym tasks.** The source's REINFORCE: a linear softmax over the observation
# rescaled to [−1, 1], the update θ ← θ + α Σ_t γ^t (G_t − b) ∇ log π(a_t|s_t) with b the mean return
# of the previous 10 episodes, and on MountainCar each chosen action repeated for 5 steps "to improve
# the odds of reaching the top". PPO uses the same features, a linear critic, GAE and batches of 4
# episodes. Each gets a sweep of three step sizes on 3 tuning seeds (300 episodes), then 5 seeds of 1,000
# episodes.

# %% slideshow={"slide_type": "subslide"}
REPEAT = {"Acrobot-v1": 1, "MountainCar-v0": 5}
PG_LEARNERS = {"REINFORCE": (classic.reinforce, (0.01, 0.1, 1.0)), "PPO": (classic.ppo, (0.1, 1.0, 3.0))}
gym_best_lr = {}
for name in tqdm(classic.TASKS, desc="step-size sweeps", leave=False):
    for learner, (train, grid) in PG_LEARNERS.items():
        tuned = [np.median(train(name, 300, seeds(3, start=500), lr=lr, action_repeat=REPEAT[name]).returns[:, -50:].mean(axis=1))
                 for lr in grid]
        gym_best_lr[name, learner] = grid[int(np.argmax(tuned))]
display(Markdown("Step sizes chosen: " + ", ".join(f"{learner} on {name}: {lr}" for (name, learner), lr in gym_best_lr.items())
                 + "."))

# %% slideshow={"slide_type": "-"}
PG_SEEDS = seeds(5)
pg_runs = {}


def train_everywhere(learner):
    """One learner on every task at its chosen step sizes (a learner a cell: a few seconds each)."""
    for name in tqdm(classic.TASKS, desc=f"{learner} on each task", leave=False):
        pg_runs[name, learner] = PG_LEARNERS[learner][0](name, EPISODES, PG_SEEDS, lr=gym_best_lr[name, learner],
                                                         action_repeat=REPEAT[name])


train_everywhere("REINFORCE")

# %% slideshow={"slide_type": "subslide"}
train_everywhere("PPO")
rows = ["| task | learner | return, first 100 episodes | return, last 100 episodes | episodes that ended early (all 1,000) |",
        "| --- | --- | ---: | ---: | ---: |"]
for name, learner in [(name, learner) for name in classic.TASKS for learner in PG_LEARNERS]:
    r, limit = pg_runs[name, learner], -classic.TASKS[name].max_steps
    rows.append(f"| {name} | {learner} | {np.median(r.returns[:, :100].mean(axis=1)):.0f} | "
                f"{np.median(r.returns[:, -100:].mean(axis=1)):.0f} | {100 * (r.returns > limit).mean():.1f} % |")
display(Markdown("Medians of 5 seeds:\n\n" + "\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
curves = {"Q-learning, constant α, ε": ("k", lambda n: q_runs[n, "constant α, ε"]),
          "Q-learning, decaying α, ε": ("#9467bd", lambda n: q_runs[n, "decaying α, ε"]),
          "REINFORCE": ("#1f77b4", lambda n: pg_runs[n, "REINFORCE"]), "PPO": ("#d62728", lambda n: pg_runs[n, "PPO"])}
for ax, name in zip(axes, classic.TASKS):
    for label, (color, get) in curves.items():
        smooth = np.array([np.convolve(row, np.ones(20) / 20, mode="valid") for row in get(name).returns])
        ax.plot(np.arange(20, EPISODES + 1), np.median(smooth, axis=0), color=color, label=label)
    ax.axhline(classic.TASKS[name].reward_threshold, color="gray", ls="--", lw=1, label="Gymnasium's 'solved'")
    if name == "MountainCar-v0":
        ax.axhline(policy_returns[best_sign], color="#2ca02c", ls=":", label="best 2-bin policy (exhaustive)")
    ax.set(xlabel="episode", ylabel="return (median of seeds, 20-episode mean)", title=name,
           ylim=(-classic.TASKS[name].max_steps - 10, 0))
axes[0].legend(fontsize=8, loc="lower right")
fig.tight_layout()
plotting.save(fig, "gym_learners.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
acrobot_pg = {learner: np.median(pg_runs["Acrobot-v1", learner].returns[:, -100:].mean(axis=1)) for learner in PG_LEARNERS}
first_return = lambda steps: pg.discounted_returns(-np.ones(steps), 0.99)[0]  # noqa: E731  (−1 a step until the end)
display(Markdown(
    f"On Acrobot REINFORCE ends at {acrobot_pg['REINFORCE']:.0f} and PPO at {acrobot_pg['PPO']:.0f}. Every step pays −1, so "
    "a REINFORCE episode that hits the time limit has returns G_t that depend only on t, whatever was done, and with "
    f"γ = 0.99 (a horizon of about 100 steps) an episode that ends at step 400 starts with G_0 = {first_return(400):.1f}, "
    f"one that never ends with {first_return(500):.1f}: the Monte-Carlo signal is nearly all noise. PPO's critic learns which *states* are worth more (the tip higher, "
    "the links swinging faster) and its advantages credit each step for moving towards them, the signal REINFORCE's "
    "scalar baseline cannot give. On MountainCar neither policy gradient reaches the flag often enough to learn "
    "anything: the random walk of the initial policy, even holding each action for 5 steps, almost never gets there."))

# %% slideshow={"slide_type": "subslide"}
recap([
    "REINFORCE's and PPO's gradients and GAE's advantages, written as loops on the page, equal the library's to within "
    "10⁻¹².",
    f"On the 9 × 13 crawler at 50,000 steps, the best policy gradient reaches "
    f"{max(np.median(score[n]) for n in PG_AGENTS):.0f} % of v\\* against Q-learning's {np.median(score['Q-learning']):.0f} %; "
    f"{len(corner)} of 40 runs park the robot in a corner, a local optimum of the return.",
    f"On the 1,872-state crawler the policy gradients score what random moves score "
    f"({np.median(big_score['random moves (ε = 1)']):.0f} % of v\\*): they need to find reward before they can follow it.",
    f"On MountainCar a 2-bin policy can drive up the hill ({policy_returns[best_sign]:.0f}), but 2-bin Q-learning "
    f"({q_best:.0f}) and REINFORCE ({np.median(pg_runs['MountainCar-v0', 'REINFORCE'].returns[:, -100:].mean(axis=1)):.0f}) "
    "do not find it.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check
#
# The source's claims about the Gym tasks (its own settings where it gives them, the course's where it does
# not), and the course's claim about the crawler.

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act="A2", title="Policy gradients")
diff_median = lambda a, b: np.median(a) - np.median(b)  # noqa: E731
# the policy gradients' peaks spread from nothing to most of v* from seed to seed, so 10 seeds leave the difference's
# interval too wide to call: the claim reads 40 seeds of every agent, the page's 10 and 30 from the build (evidence/a2.py)
from crawlerlib.course.evidence import a2 as a2_evidence  # noqa: E402

more_a2 = evidence.load("a2_more_seeds")
assert (a2_evidence.BUDGET, a2_evidence.STEP_SIZES, seeds(**a2_evidence.TUNING_SEEDS)) == (BUDGET, STEP_SIZES, tuning)
assert a2_evidence.Q_RECIPE == dict(alpha=0.5, gamma=0.99)  # runs["Q-learning"]'s
assert all(PG_AGENTS[n] == (getattr(agents, a), f) for n, (a, f) in a2_evidence.PG_AGENTS.items()) and len(PG_AGENTS) == 4
assert more_a2["best_lr"] == best_lr  # the build's runs use the step sizes this page's sweep picked
score40 = {name: np.concatenate([score[name], more_a2["max_v"][name]]) for name in score}
best_pg = max(PG_AGENTS, key=lambda n: np.median(score40[n]))
check.add("A2.1", "at equal real steps a policy gradient learns the crawler more slowly than Q-learning",
          "— (not in the sources)",
          claims.at_least(f"max_v, Q-learning − the best policy gradient ({best_pg}), % of v*",
                          stats.bootstrap_groups([score40["Q-learning"], score40[best_pg]], diff_median), 5.0, "≥ 5 points"),
          setup=f"9 × 13 crawler, 50,000 steps, {len(score40[best_pg])} seeds ({len(score[best_pg])} here, the rest from "
                "the build); each policy gradient at the best of 4 step sizes (3 tuning seeds); the best policy gradient "
                "by its median",
          measured=f"Q-learning {np.median(score40['Q-learning']):.0f} %, {best_pg} {np.median(score40[best_pg]):.0f} %",
          course_reading=True)
decay_gain = {name: stats.bootstrap_groups([greedy[name, "decaying α, ε"], greedy[name, "constant α, ε"]],
                                            lambda a, b: a.mean() - b.mean()) for name in classic.TASKS}
check.add("A2.2", "a learning-rate and ε decay schedule helps the discretised Q-learner converge", "helpful",
          [claims.at_least(f"{name}: mean greedy return, decaying − constant", decay_gain[name], 0.0, "≥ 0 (any gain helps)")
           for name in classic.TASKS],
          setup="2 bins per dimension (the source's n); α 0.5 and ε 0.5, constant or ×0.995 per episode (the course's "
                "choice: the source gives no schedule); 1,000 episodes, 100 seeds (MountainCar) and 10 (Acrobot); greedy "
                "policy over 100 episodes",
          measured=", ".join(f"{n}: {greedy[n, 'constant α, ε'].mean():.0f} → {greedy[n, 'decaying α, ε'].mean():.0f}"
                             for n in classic.TASKS),
          quote="I found that a learning rate decay and ε decay schedule is helpful for encouraging the policy to converge")
mc_reinforce = pg_runs["MountainCar-v0", "REINFORCE"].returns[:, -100:].mean(axis=1)
check.add("A2.3", "REINFORCE struggles to converge on MountainCar-v0 (its sparse reward)", "difficult to converge",
          claims.at_most("REINFORCE's return over the last 100 of 1,000 episodes", stats.bootstrap_interval(mc_reinforce),
                         -180.0, "≤ −180 (within 10 % of never reaching the flag)"),
          setup="the source's update, baseline and 5-step action repeat; step size the best of 3; 5 seeds",
          measured=f"{np.median(mc_reinforce):.0f}",
          quote="it was difficult to get MountainCar-v0 to converge to a good policy")
acrobot_reinforce = pg_runs["Acrobot-v1", "REINFORCE"].returns
acrobot_gain = acrobot_reinforce[:, -100:].mean(axis=1) - acrobot_reinforce[:, :100].mean(axis=1)
check.add("A2.4", "REINFORCE converges on Acrobot-v1 (the source's curve, unlike MountainCar's)", "converges",
          claims.at_least("REINFORCE's return, last − first 100 of 1,000 episodes", stats.bootstrap_interval(acrobot_gain),
                          50.0, "≥ 50 (fifty steps sooner)"),
          setup="the source's update and baseline, no action repeat; step size the best of 3; 5 seeds",
          measured=f"{np.median(acrobot_reinforce[:, :100].mean(axis=1)):.0f} → {np.median(acrobot_reinforce[:, -100:].mean(axis=1)):.0f}"
                   f" (PPO: {acrobot_pg['PPO']:.0f})",
          quote="The optimal learning curves for each environment is below. However, it was difficult to get MountainCar-v0 "
                "to converge to a good policy")
mc_q = greedy["MountainCar-v0", "decaying α, ε"]
check.add("A2.5", "n = 2 bins suffice, since the best force depends only on the signs of position and velocity",
          "n = 2 chosen",
          claims.at_least("MountainCar: the best of the 81 two-bin policies, mean return on 200 fresh episodes",
                          stats.bootstrap_interval(best_sign_returns, np.mean),
                          1.1 * threshold, f"≥ {1.1 * threshold:.0f} (within 10 % of Gymnasium's 'solved')"),
          setup="exhaustive search over the 3⁴ policies (100 episodes each), the winner re-played on 200 fresh episodes; "
                "Acrobot's 3⁶⁴ two-bin policies cannot be searched so",
          measured=f"best 2-bin policy {best_sign_returns.mean():.0f}",
          quote="I chose n = 2 for both problems since the the optimal policy for appling force/acceleration is only "
                "dependent on the sign of the position and velocity in each problem")
check.add("A2.5c", "2-bin Q-learning finds a policy that drives up the hill", "—",
          claims.at_least("MountainCar: 2-bin Q-learning's greedy return", stats.bootstrap_interval(mc_q),
                          1.1 * threshold, f"≥ {1.1 * threshold:.0f} (within 10 % of Gymnasium's 'solved')"),
          setup="Q-learning with decay, 100 seeds, greedy policy over 100 episodes",
          measured=f"Q-learning {np.median(mc_q):.0f}", course_reading=True)
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"A2.1": "holds", "A2.2": "holds", "A2.3": "holds", "A2.4": "does not hold", "A2.5": "holds", "A2.5c": "does not hold"})
assert reinforce_agrees and gae_agrees and ppo_agrees and dynamics_agree

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Give REINFORCE on Acrobot the undiscounted return (γ close to 1) and a baseline that depends on
# the state, as PPO's critic does. Which of the two changes lets it learn, and why? Then try an
# entropy bonus on the crawler's PPO: does it keep the robot out of the corner?
