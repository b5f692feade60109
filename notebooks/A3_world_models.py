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
# # Appendix A3 · Learned world models
#
# R-MAX won the course with a *table*: an exact record of every pair it tried, and optimism about
# the rest. The model-based agents that lead deep RL today (the Dreamer series, and the contrastive
# world model of one of the course's source documents) instead *learn* a model: a network that
# predicts what happens next, trained on experience, then used to imagine experience or to plan.
# A network generalises: trained on some pairs it predicts all of them. This appendix builds the
# smallest such model for the crawler, measures how good its predictions are as data grows, plans
# with it, and puts it in the learning loop beside R-MAX's exact table and act 10's DQN.
#
# *Words used below without explanation (MDP, γ, V and Q, v\*, max_v, % of v\*, t85, greedy_v,
# median and bootstrap interval) are defined in act 2, its glossary last; the MLP and Adam are
# act 10's.*
#
# > **New words in this appendix**
# > * **world model** (learned dynamics model): a function, here a network, trained to predict a move's next state
# >   and reward from the state and the move.
# > * **seen / unseen pairs**: the (s, a) pairs the training data tried, and the rest, which the model must guess.
# > * **imagined experience**: transitions the model predicts instead of the world, used for learning updates.
# > * **model exploitation**: a planner heading for the pairs whose reward the model overestimates.
# > * **sample efficiency**: how much a learner achieves per *real* step of experience.
# > * **latent model, contrastive learning** (the source's): a model of a learned encoding of the observation, trained
# >   to tell the true next encoding from others rather than to reconstruct the observation.
#
# **You will learn**
#
# * what a learned dynamics model predicts, how it is trained, and how its predictions become tables;
# * how its errors shrink with data, on the pairs it has seen and on those it has not;
# * why a planner *exploits* a model's errors, and why, in the learning loop, that is also exploration;
# * what the source's results at scale (DreamerV3, a contrastive world model) do and do not say about the crawler.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import copy
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from tqdm.auto import tqdm

from crawlerlib import CrawlerMDP, agents, metrics, physics, planning, plotting, seeds, stats
from crawlerlib.agents import world_model as wm
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck

plotting.use_course_style()
crawler = CrawlerMDP()
v_star = planning.max_mean_cycle(crawler)
SEEDS = seeds(5)

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The model
#
# **Inputs**: the two joint angles (as buckets scaled to [−1, 1]) and the action, one-hot: 6 numbers.
# **Outputs**: how many buckets each angle moves (−1, 0 or +1 on the crawler, but the model is not
# told) and the displacement Δx: 3 numbers. **Network**: act 10's MLP, two hidden layers of 64 ReLU
# units, one per seed, trained with Adam on the mean squared error over minibatches of the pairs tried.
# **Tables**: for every pair, round each predicted angle to the nearest bucket in range; that gives
# T̂(s, a), and the predicted Δx gives R̂(s, a): a complete model, for pairs tried or not.
#
# Below, the targets of four transitions, one training step's loss recomputed by hand, and the
# rounding written out, each checked against `agents.world_model`.

# %% slideshow={"slide_type": "subslide"}
walk = agents.q_learning(crawler, 3000, SEEDS, epsilon=agents.schedules.constant(1.0))  # random moves: the data
seen = walk.visits > 0
counts, pairs = wm.training_pairs(seen)  # per seed: how many pairs it tried, and their rows s · 4 + a
model = wm.WorldModel(crawler, SEEDS)
targets = model.targets(pairs, crawler.T.ravel()[pairs], crawler.R.ravel()[pairs])

rows = ["| pair (arm, hand), move | next state | Δarm, Δhand | Δx |", "| --- | --- | --- | ---: |"]
for row, target in zip(pairs[0, :4], targets[0, :4]):
    s, a = divmod(int(row), 4)
    rows.append(f"| {crawler.decode(s)}, {physics.ACTION_NAMES[a]} | "
                f"{crawler.decode(int(crawler.T[s, a]))} | {target[0]:+.0f}, {target[1]:+.0f} | {target[2]:+.3f} |")
display(Markdown("\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise A3.1: a prediction as a table entry.** Given a state index `s` (arm · n_hand + hand), the
# model's predicted changes of the two angles (real numbers) and the grid's size, return the index of
# the predicted next state: each angle rounded to the nearest bucket and kept inside its range.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def predicted_next_state(s, d_arm, d_hand, n_arm, n_hand):
    """The state index the model predicts after s, from its predicted changes of the two angles."""
    # BEGIN SOLUTION
    arm_bucket, hand_bucket = divmod(s, n_hand)
    arm_bucket = min(max(int(np.rint(arm_bucket + d_arm)), 0), n_arm - 1)
    hand_bucket = min(max(int(np.rint(hand_bucket + d_hand)), 0), n_hand - 1)
    return arm_bucket * n_hand + hand_bucket
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("A3.1", predicted_next_state)
# exercises.hint("A3.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A3.1").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
before = copy.deepcopy(model)
loss = model.fit(pairs, targets, counts, steps=1, batch=128, rngs=[np.random.default_rng(k) for k in SEEDS])  # one step
picks = np.stack([np.random.default_rng(k).random(128) for k in SEEDS])  # the same minibatch: model k draws with seed k
picks = (picks * counts[:, None]).astype(np.int64)
x = before.inputs[np.take_along_axis(pairs, picks, axis=1)]
h = x
for layer in range(0, len(before.params) - 2, 2):  # hidden layers: ReLU(h W + b)
    h = np.maximum(h @ before.params[layer] + before.params[layer + 1][:, None, :], 0.0)
prediction = h @ before.params[-2] + before.params[-1][:, None, :]
by_hand = float(np.mean((prediction - np.take_along_axis(targets, picks[:, :, None], axis=1)) ** 2))
loss_agrees = abs(by_hand - loss) < 1e-5 * max(1.0, loss)

T_hat, R_hat = model.tables()
raw = model.predict()[0].astype(np.float64)  # row s · 4 + a: the predicted Δarm, Δhand and Δx (float32), added in double as tables() adds them
if exercises.ready("A3.1", predicted_next_state):  # the rounding by hand is your function of exercise A3.1
    T_by_hand = np.array([[predicted_next_state(s, raw[4 * s + a, 0], raw[4 * s + a, 1], crawler.n_arm, crawler.n_hand)
                           for a in range(4)] for s in range(crawler.n_states)])
    tables_agree = np.array_equal(T_by_hand, T_hat[0])
    rounding = (f"The rounded tables by hand, with your `predicted_next_state`, and from `tables()`: "
                f"{'identical' if tables_agree else 'DIFFERENT'}, for all {T_hat[0].size:,} pairs.")
else:
    tables_agree, rounding = None, "The rounding by hand waits for exercise A3.1 above."
display(Markdown(f"The first minibatch's mean squared error from `fit`: {loss:.4f}; by hand "
                 f"{'the same, to within 10⁻⁵' if loss_agrees else f'DIFFERENT ({by_hand:.4f})'}. {rounding}"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert tables_agree  # with the solution of A3.1, the rounding by hand is the library's

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. How good is the model, as data grows?
#
# Data: a walk of uniformly random moves of N steps, for N = 300 … 10,000, on 5 seeds; the model
# trains for 1,000 Adam steps on the pairs the walk tried. Two errors, each on the pairs *seen* and
# on the pairs *not seen*: the share of pairs whose predicted next state is wrong, and the root-mean-square
# error of the predicted Δx. And, for each model, what planning on it gives: value iteration
# (γ = 0.99) on three tables, the greedy policy's true velocity in the real crawler (greedy_v):
#
# * the **learned model** everywhere;
# * the **learned model where unseen**, the observed outcome where seen (what the agents below use);
# * the **table of what was seen** and nothing else: an unseen pair is assumed to stay put and pay 0.

# %% slideshow={"slide_type": "-"}
SIZES = (300, 1000, 3000, 10_000)
errors, planned, believed, models = {}, {}, {}, {}
for size in tqdm(SIZES, desc="data sizes", leave=False):
    walk = agents.q_learning(crawler, size, SEEDS, epsilon=agents.schedules.constant(1.0))
    seen_n = walk.visits > 0
    counts_n, pairs_n = wm.training_pairs(seen_n)
    m = wm.WorldModel(crawler, SEEDS)
    m.fit(pairs_n, m.targets(pairs_n, crawler.T.ravel()[pairs_n], crawler.R.ravel()[pairs_n]), counts_n, 1000, 128,
          [np.random.default_rng([k, size]) for k in SEEDS])
    models[size] = m.tables() + (seen_n,)
    errors[size] = [wm.model_errors(crawler, models[size][0][k], models[size][1][k], seen_n[k]) for k in range(len(SEEDS))]

# %% slideshow={"slide_type": "subslide"}
stay = np.broadcast_to(np.arange(crawler.n_states)[:, None], crawler.T.shape)  # an unseen pair: assumed to stay put
WORLDS = {"learned model": lambda Th, Rh, seen_k: (Th, Rh),
          "learned where unseen": lambda Th, Rh, seen_k: (np.where(seen_k, crawler.T, Th), np.where(seen_k, crawler.R, Rh)),
          "table of what was seen": lambda Th, Rh, seen_k: (np.where(seen_k, crawler.T, stay), np.where(seen_k, crawler.R, 0.0))}
for size in tqdm(SIZES, desc="planning on the models", leave=False):
    T_models, R_models, seen_n = models[size]
    for name, world in WORLDS.items():
        scores, beliefs = [], []
        for k in range(len(SEEDS)):
            T_k, R_k = world(T_models[k], R_models[k], seen_n[k])
            imagined = SimpleNamespace(T=T_k, R=R_k, start=crawler.start)
            plan = planning.value_iteration(imagined, gamma=0.99, tol=1e-6)
            scores.append(100 * metrics.greedy_velocity(crawler, plan.Q) / v_star)
            if name == "learned model":  # what the model itself believes is the best velocity
                beliefs.append(100 * planning.max_mean_cycle(imagined) / v_star)
        planned[name, size] = np.array(scores)
        if beliefs:
            believed[name, size] = np.array(beliefs)

ERROR_KEYS = {"wrong_next_seen": "wrong next state, seen", "wrong_next_unseen": "wrong next state, unseen",
              "reward_rmse_seen": "Δx RMSE, seen", "reward_rmse_unseen": "Δx RMSE, unseen", "share_seen": "pairs seen"}
med = {(key, size): float(np.median([e[key] for e in errors[size]])) for key in ERROR_KEYS for size in SIZES}
rows = ["| random steps N | " + " | ".join(ERROR_KEYS.values()) + " |", "| ---: |" + " ---: |" * len(ERROR_KEYS)]
for size in SIZES:
    rows.append(f"| {size:,} | " + " | ".join(f"{100 * med[key, size]:.1f} %" if "rmse" not in key else f"{med[key, size]:.3f}"
                                           for key in ERROR_KEYS) + " |")
rows += ["", "| random steps N | " + " | ".join(f"greedy_v planning on the {name}" for name in WORLDS) + " |",
         "| ---: |" + " ---: |" * len(WORLDS)]
for size in SIZES:
    rows.append(f"| {size:,} | " + " | ".join(f"{np.median(planned[name, size]):.0f} %" for name in WORLDS) + " |")
display(Markdown("Medians of 5 seeds (Δx is in the crawler's units; v\\* is " + f"{v_star:.3f}" + " per step):\n\n"
                 + "\n".join(rows)))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise A3.2: predict how much a random walk sees.** The column "pairs seen" above is what the model had to
# learn from. Predict it before looking closely: if every step of the walk tried one of the K = 4 × 1,872 pairs at
# random, each as likely and independently of the other steps, what share of the pairs would N steps try at least
# once? Write it as a function; the cell after the check sets your prediction beside the walks' share and asks
# where the gap comes from.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def expected_share_seen(n_steps, n_pairs):
    """The expected share of n_pairs pairs tried at least once by n_steps independent, uniform draws."""
    # BEGIN SOLUTION
    return 1 - (1 - 1 / n_pairs) ** n_steps
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("A3.2", expected_share_seen)
# exercises.hint("A3.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("A3.2").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "subslide"}
n_pairs = crawler.n_states * 4
if exercises.ready("A3.2", expected_share_seen):  # your function of exercise A3.2
    predicted_seen = {size: expected_share_seen(size, n_pairs) for size in SIZES}
    display(Markdown(
        "| random steps N | pairs seen (median of 5 walks) | your prediction (independent draws) |\n| ---: | ---: | ---: |\n"
        + "\n".join(f"| {size:,} | {100 * med['share_seen', size]:.1f} % | {100 * predicted_seen[size]:.1f} % |" for size in SIZES)
        + "\n\nA walk of random moves is not a sequence of independent draws: each step starts where the last one ended, "
        "so it re-tries the pairs near where it has been. In the long run it does spend as much time in every state (each "
        "move has an opposite move, equally likely, so the walk is as likely to go from s to s′ as back, and the even "
        "spread is its equilibrium), which is why the independent-draws law is the right yardstick"
        + (": the walks see fewer pairs than independent draws would at every N, and the gap between the columns is the "
           "cost of starting in one place and spreading from there."
           if all(med["share_seen", size] < predicted_seen[size] for size in SIZES) else
           "; here the walks do not fall short of it at every N, so the start's cost is not what separates the columns.")))
else:
    predicted_seen = None
    display(Markdown("Exercise A3.2 predicts the column \"pairs seen\" from the number of steps alone."))

# %% slideshow={"slide_type": "subslide"}
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
for key, color, style in [("wrong_next_unseen", "#1f77b4", "-"), ("reward_rmse_seen", "#d62728", "--"),
                          ("reward_rmse_unseen", "#d62728", "-")]:
    values = [[e[key] for e in errors[size]] for size in SIZES]
    ax1.plot(SIZES, np.median(values, axis=1), style, marker="o", color=color, label=ERROR_KEYS[key])
ax1.axhline(v_star, color="gray", ls=":", lw=1, label=f"v* = {v_star:.2f} (for scale)")
ax1.set(xscale="log", xlabel="random steps of data", ylabel="share wrong / RMSE of Δx", title="The model's errors")
ax1.legend(fontsize=8)
for name, color in zip(WORLDS, ["#d62728", "#ff7f0e", "k"]):
    ax2.plot(SIZES, [np.median(planned[name, size]) for size in SIZES], "o-", color=color, label=f"plan on the {name}")
ax2.plot(SIZES, [np.median(believed["learned model", size]) for size in SIZES], "o:", color="#d62728",
         label="what the learned model believes (Karp on its tables)")
ax2.axhline(100, color="gray", ls="--", lw=1, label="v*")
ax2.set(xscale="log", xlabel="random steps of data", ylabel="% of v* (median of 5 seeds)",
        title="Planning on a model: true velocity of the plan")
ax2.legend(fontsize=8)
fig.tight_layout()
plotting.save(fig, "world_model_error.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **What the numbers say.** The model learns the *kinematics* almost at once: with a few thousand random
# steps its next states are right on nearly every pair it never saw, because "arm up moves the arm one
# bucket up" holds everywhere. Δx is another matter. It is zero in the air and a sharp function of the
# geometry on the ground, and the MLP smooths it: its error on unseen pairs shrinks only slowly with
# data (the table above). Planning then does what planning does with any model: it maximises over it, errors included.
# The plan heads for the pairs whose Δx the model *overestimates*, and the model "believes" it can crawl
# far faster than the real crawler can. The table of what was seen cannot be fooled that way: it knows
# nothing about unseen pairs and promises nothing.

# %% slideshow={"slide_type": "subslide"}
size = SIZES[-1]
display(Markdown(
    f"At N = {size:,}: the learned model believes in a velocity of {np.median(believed['learned model', size]):.0f} % of "
    f"v\\*; its plan achieves {np.median(planned['learned model', size]):.0f} %, and planning on the table of what was "
    f"seen achieves {np.median(planned['table of what was seen', size]):.0f} %."))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. The model in the learning loop
#
# Offline, the errors are fatal. Online they are not, because a plan that heads for an overestimated pair
# *tries* it, and the next fit knows better: the model's errors are where the agent goes to learn. The loop,
# in rounds of 3,000 real steps: act ε-greedily (ε = 0.1), refit the model on every pair tried (200 Adam
# steps), then use it, learned where unseen and observed where seen, in one of two ways:
#
# * **as a simulator** (`use="plan"`): value iteration on its tables gives Q, and the next round acts on it;
# * **for imagined experience** (`use="dyna"`): Q-learning on the real steps, plus 10 imagined Q-updates per
#   real step on pairs drawn uniformly from *all* pairs, with the model's outcomes (Dyna, with a model
#   that can imagine pairs never tried).
#
# Beside them, 24,000 real steps each, 5 seeds: R-MAX with its exact table (m = 1, the tuned R_max = 1
# of act 14), act 10's DQN on angle features, and tabular Q-learning.

# %% slideshow={"slide_type": "-"}
BUDGET = 24_000
loop = {"plan": wm.model_based(crawler, BUDGET, SEEDS, use="plan", round_steps=3000, fit_steps=200, trust_seen=True,
                               progress=True)}

# %% slideshow={"slide_type": "-"}
loop["dyna"] = wm.model_based(crawler, BUDGET, SEEDS, use="dyna", round_steps=3000, fit_steps=200, trust_seen=True,
                              progress=True)
baselines = {"R-MAX (exact table)": agents.r_max(crawler, BUDGET, SEEDS, optimistic_reward=1.0, m=1),
             "Q-learning": agents.q_learning(crawler, BUDGET, SEEDS, alpha=0.5, gamma=0.99)}

# %% slideshow={"slide_type": "-"}
baselines["DQN (angles)"] = agents.dqn(crawler, BUDGET, SEEDS, progress=True)

# %% slideshow={"slide_type": "subslide"}
LABELS = {"plan": "learned model, as a simulator", "dyna": "learned model, imagined updates"}
everyone = {LABELS[use]: r for use, r in loop.items()} | baselines
score = {name: 100 * metrics.max_velocity(r.rewards) / v_star for name, r in everyone.items()}
t85 = {name: metrics.steps_or_never(metrics.steps_to_fraction(r.rewards, v_star), BUDGET) for name, r in everyone.items()}
rows = ["| agent | max_v, % of v\\* | seeds reaching 85 % of v\\* | median t85 |", "| --- | ---: | ---: | ---: |"]
for name in everyone:
    reached = np.isfinite(t85[name]) & (t85[name] <= BUDGET)
    median_t85 = np.median(t85[name])
    rows.append(f"| {name} | {np.median(score[name]):.0f} % | {int(reached.sum())} of {len(SEEDS)} | "
                + (f"{median_t85:,.0f}" if median_t85 <= BUDGET else "never") + " |")
display(Markdown(f"Medians of 5 seeds, {BUDGET:,} real steps:\n\n" + "\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(8, 4.4))
colors = dict(zip(everyone, ["#d62728", "#ff7f0e", "#2ca02c", "k", "#1f77b4"]))
for name, r in everyone.items():
    trace = 100 * metrics.trailing_mean(r.rewards) / v_star
    x = np.arange(BUDGET - trace.shape[1] + 1, BUDGET + 1)
    ax.plot(x[::50], np.median(trace, axis=0)[::50], color=colors[name], label=name)
ax.axhline(100, color="gray", ls="--", lw=1, label="v* (Karp)")
ax.axhline(85, color="gray", ls=":", lw=1, label="85 % of v*")
ax.set(xlabel="real steps", ylabel="velocity over the last 1,000 steps, % of v* (median)", ylim=(-5, 110),
       title="Sample efficiency: a learned model, an exact table, and model-free learners")
ax.legend(fontsize=8, loc="center left")
fig.tight_layout()
plotting.save(fig, "world_model_learning.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "subslide"}
# **The immature model.** After each round the simulator agent's model has a belief about the best
# velocity (Karp on its tables) and its plan has a true velocity (greedy_v in the real crawler). Early
# on the two are far apart: the agent is planning in a world that does not exist.

# %% slideshow={"slide_type": "subslide"}
history = loop["plan"].model
believed_v = 100 * np.median(history["believed_v"], axis=1) / v_star
true_v = 100 * np.median(history["true_v"], axis=1) / v_star
display(Markdown("| real steps | " + " | ".join(f"{s:,}" for s in history["steps"]) + " |\n|" + " ---: |" * (len(true_v) + 1)
                 + "\n| the model believes (% of v\\*) | " + " | ".join(f"{b:.0f}" for b in believed_v) + " |"
                 + "\n| its plan achieves (greedy_v) | " + " | ".join(f"{t:.0f}" for t in true_v) + " |"))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. At scale: what the source measured, and what the crawler can test
#
# The source compares, on 18 DeepMind Control tasks from proprioceptive states (5 to 10 numbers,
# continuous actions), Q-learning with linear and SVM value functions (100K steps), PPO, DreamerV3 and its
# own **WM-PPO** (500K steps each). WM-PPO learns a latent world model *contrastively* (the predicted
# next latent must be closer to the true next latent than to the others in the batch, with no
# reconstruction of the observation), then trains PPO on rollouts imagined by that model. Its final scores,
# as the source reports them (means over the 18 tasks): linear Q-learning 53.5, SVM 51.1, PPO 212.3,
# DreamerV3 771.7, WM-PPO 403.7 (medians 19.2, 12.9, 151.7, 847.5, 286.0). Its conclusions:
#
# 1. **A world model buys sample efficiency**: WM-PPO beats PPO by a wide margin at the same steps. *The
#    crawler can test this*: WM-PPO is PPO plus a learned model's imagined rollouts, so its peer here is the same
#    Q-learner with and without the learned model's imagined updates, at equal real steps (section 3): claim A3.1.
#    The course's stronger reading, the model as a simulator against the best model-free learner, is claim A3.1c.
# 2. **An immature model gets exploited**: the imagined rewards are spiky until about 100K steps. *The
#    crawler can test this* through the gap between what the model believes and what its plan achieves
#    (section 3's last table): claim A3.2.
# 3. **Reconstruction-free models learn more slowly than DreamerV3's.** *The crawler cannot test this*: its
#    state is two numbers, fully observed, so there is nothing to encode and nothing to reconstruct; a
#    latent model of the crawler would be a detour.
# 4. **Simple linear value functions fail on continuous control.** *Not on the crawler's terms*: its actions
#    are four buttons, not continuous torques; act 10 and appendix A2 are the crawler's own versions of
#    function approximation.
#
# And one thing the crawler shows that the source could not: the *exact* optimum. With it, "the learned
# model is good" has a number (claims A3.3 and A3.4).

# %% slideshow={"slide_type": "subslide"}
recap([
    f"The MLP learns the crawler's kinematics almost at once: with {SIZES[2]:,} random steps its next state is wrong on "
    f"{100 * med['wrong_next_unseen', SIZES[2]]:.1f} % of the pairs it never saw; its Δx stays rough "
    f"(RMSE {med['reward_rmse_unseen', SIZES[2]]:.2f} on unseen pairs, against v* = {v_star:.2f}).",
    f"Planned on offline, the learned model is exploited: at N = {SIZES[-1]:,} it believes in "
    f"{np.median(believed['learned model', SIZES[-1]]):.0f} % of v\\*, its plan achieves "
    f"{np.median(planned['learned model', SIZES[-1]]):.0f} %, the plain table of what was seen "
    f"{np.median(planned['table of what was seen', SIZES[-1]]):.0f} %.",
    f"In the loop the model's errors become exploration: as a simulator it reaches "
    f"{np.median(score[LABELS['plan']]):.0f} % of v\\* in {BUDGET:,} steps, against "
    f"{np.median(score['DQN (angles)']):.0f} % for the DQN and {np.median(score['Q-learning']):.0f} % for Q-learning.",
    f"R-MAX's exact table still wins: {np.median(score['R-MAX (exact table)']):.0f} % of v\\*, every seed past 85 % "
    f"by step {np.max(t85['R-MAX (exact table)']):,.0f}" if np.all(t85['R-MAX (exact table)'] <= BUDGET)
    else f"R-MAX's exact table: {np.median(score['R-MAX (exact table)']):.0f} % of v\\*.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check
#
# The source's conclusions that transfer to the crawler (its numbers are from DeepMind Control at 500K
# steps; the crawler's are its own), and the course's claims about the learned model.

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act="A3", title="Learned world models")
diff_median = lambda a, b: np.median(a) - np.median(b)  # noqa: E731
# the model-based agents crawl or stall from seed to seed: the peaks the claims compare are on this page's 5 seeds and
# 15 more of each agent from the build (evidence "a3_more_seeds", the page's settings)
from crawlerlib.course.evidence import a3 as a3_evidence  # noqa: E402

assert a3_evidence.BUDGET == BUDGET and a3_evidence.DYNA == dict(use="dyna", round_steps=3000, fit_steps=200, trust_seen=True)
more_a3 = evidence.load("a3_more_seeds")
claim_score = {name: np.concatenate([score[name], 100 * np.array(more_a3["max_v"][key]) / v_star])
               for name, key in ((LABELS["plan"], "plan"), (LABELS["dyna"], "dyna"), ("Q-learning", "q_learning"),
                                 ("DQN (angles)", "dqn"))}
model_free = max(["DQN (angles)", "Q-learning"], key=lambda n: np.median(claim_score[n]))
n_claim = len(claim_score["Q-learning"])


def loop_setup(seeds_used: str) -> str:
    return (f"the crawler (1,872 states), {BUDGET:,} real steps, {seeds_used}; the model learned where unseen, observed "
            "where seen; rounds of 3,000 steps, ε = 0.1")


LOOP_SETUP = loop_setup(f"{n_claim} seeds ({len(SEEDS)} on this page, the rest from the build)")
check.add("A3.1", "a learned world model used for imagined experience beats the same learner without it, at equal real steps",
          "WM-PPO 403.7 vs PPO 212.3 (mean of 18 tasks)",
          claims.at_least("max_v, Q-learning with the learned model's imagined updates − Q-learning alone, % of v*",
                          stats.bootstrap_groups([claim_score[LABELS["dyna"]], claim_score["Q-learning"]], diff_median), 10.0,
                          "≥ 10 points (by a large margin)"),
          setup=LOOP_SETUP + "; the same Q-learner (α = 0.5, γ = 0.99), with 10 imagined updates a real step from the model "
                "or none: WM-PPO is PPO trained on a learned model's rollouts, against PPO alone",
          measured=f"{np.median(claim_score[LABELS['dyna']]):.0f} % vs {np.median(claim_score['Q-learning']):.0f} %",
          quote="WM-PPO does not match the peak performance of DreamerV3, it outperforms the PPO baseline by large margins")
check.add("A3.1c", "the learned model as a simulator beats the better model-free agent at equal real steps", "—",
          claims.at_least(f"max_v, learned model as a simulator − the better model-free agent ({model_free}), % of v*",
                          stats.bootstrap_groups([claim_score[LABELS["plan"]], claim_score[model_free]], diff_median), 10.0,
                          "≥ 10 points"),
          setup=LOOP_SETUP, measured=f"{np.median(claim_score[LABELS['plan']]):.0f} % vs {np.median(claim_score[model_free]):.0f} %",
          course_reading=True)
# the page's 5 seeds and the build's 15 (the same runs as A3.3's, whose history the build keeps)
first_gap = np.concatenate([(history["believed_v"][0] - history["true_v"][0]) / v_star, more_a3["gap"]["first"]])
last_gap = np.concatenate([(history["believed_v"][-1] - history["true_v"][-1]) / v_star, more_a3["gap"]["last"]])
check.add("A3.2", "early in training the agent exploits an immature world model (imagined rewards spiky, settling later)",
          "spiky until ~100K steps",
          [claims.at_least("after the first round: the model's belief − its plan's true velocity (fraction of v*)",
                           stats.bootstrap_interval(first_gap), 0.2, "≥ 0.2"),
           claims.at_least("that gap, first round − last round", stats.bootstrap_interval(first_gap - last_gap), 0.0,
                           "≥ 0 (it shrinks)")],
          setup=loop_setup(f"{len(first_gap)} seeds ({len(SEEDS)} on this page, the rest from the build)")
                + "; belief = Karp on the model's tables, true = greedy_v of the plan",
          measured=f"gap {np.median(first_gap):.2f} → {np.median(last_gap):.2f} of v*",
          quote="a spiky imagined reward values during early stage of training, that gradually converges after 100K "
                "environment steps, suggesting that the PPO agent might be exploiting an immature world model")
# a difference of two medians of 5 seeds is wide: 15 more seeds of each agent, computed in the build (evidence/a3.py)
from crawlerlib.course.evidence import a3 as a3_evidence  # noqa: E402

assert a3_evidence.BUDGET == BUDGET and a3_evidence.PLAN == dict(use="plan", round_steps=3000, fit_steps=200, trust_seen=True)
rmax_t85 = np.concatenate([t85["R-MAX (exact table)"], more_a3["t85"]["rmax"]])
plan_t85 = np.concatenate([t85[LABELS["plan"]], more_a3["t85"]["plan"]])
check.add("A3.3", "on the crawler an exact tabular model beats the learned one: R-MAX reaches 85 % of v* sooner",
          "— (not in the sources)",
          claims.at_most(f"t85, R-MAX − learned model as a simulator (steps; 'never' counts as past the budget; "
                         f"{len(rmax_t85)} seeds each)",
                         stats.bootstrap_groups([rmax_t85, plan_t85], diff_median), 0.0, "≤ 0"),
          setup=loop_setup(f"{len(rmax_t85)} seeds for this row ({len(SEEDS)} on this page, the rest from the build)")
                + "; R-MAX m = 1, R_max = 1 (tuned, act 14)",
          measured=f"R-MAX {np.median(rmax_t85):,.0f}, learned model "
                   + (f"{np.median(plan_t85):,.0f}" if np.median(plan_t85) <= BUDGET else "never"),
          course_reading=True)
size = SIZES[-1]
unseen_wrong = np.array([e["wrong_next_unseen"] for e in errors[size]])
check.add("A3.4", "the model generalises the kinematics but not the reward: planned on offline, it loses to "
          "the table of what was seen", "— (not in the sources)",
          [claims.at_most(f"wrong next state on unseen pairs after {size:,} random steps",
                          stats.bootstrap_interval(unseen_wrong), 0.05, "≤ 5 %"),
           claims.at_least(f"greedy_v after {size:,} random steps: table of what was seen − learned model (% of v*)",
                           stats.bootstrap_groups([planned["table of what was seen", size], planned["learned model", size]],
                                                   diff_median), 10.0, "≥ 10 points")],
          setup="random-walk data, 5 seeds; 1,000 Adam steps on the pairs seen; value iteration (γ = 0.99) on each table",
          measured=f"{100 * np.median(unseen_wrong):.1f} % wrong; {np.median(planned['table of what was seen', size]):.0f} % "
                   f"vs {np.median(planned['learned model', size]):.0f} %",
          course_reading=True)
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"A3.1": "holds", "A3.1c": "holds", "A3.2": "holds", "A3.3": "holds", "A3.4": "holds"})
assert loss_agrees
assert all(med["wrong_next_seen", s] <= 0.01 for s in SIZES)  # on the pairs it trained on, the kinematics are learned

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Make the model better at Δx: more hidden units, more Adam steps per round, or inputs that let it draw
# sharp edges (the angle bumps of appendix A2). Does a better model close the gap to R-MAX, or is the gap
# R-MAX's optimism, which sends it to every untried pair on purpose? Design the experiment that tells the two apart.
