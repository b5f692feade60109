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
# # Act 10 · The function approximation experiment
#
# A Q-table treats every state as unrelated to every other. A **deep Q-network** replaces the table
# with a neural network $Q(\phi(s), a; \theta)$ of the state's features, here just the two joint
# angles. What the network learns about one posture then carries over to its neighbours. The study
# reports that this *hurts*: tabular Q-learning reaches about 0.41 on every seed, the DQN 0.41 only
# sometimes and about 0.07 mostly. It then tries reward shaping. We re-run both.
#
# > **New words in this act:**
# > * **function approximation**: Q computed by a function of the state's features instead of looked up in a table;
# > * **DQN** (deep Q-network): Q-learning whose Q is a neural network, trained on minibatches;
# > * **MLP**: a multi-layer perceptron, layers of weighted sums each followed by a nonlinearity (ReLU here);
# > * **experience replay**: a buffer of past transitions from which minibatches are drawn at random;
# > * **target network**: a copy of the network, synced every `target_sync` steps, that computes the TD targets;
# > * **TD target**: the value Q(s, a) is moved towards, built from the reward and the next state's best Q
# >   (act 3's update, written for a network); **Huber loss**: a loss that treats large errors gently, so one
# >   large error cannot blow up a step;
# > * **Adam**: a gradient step scaled per weight by running averages of the gradient and its square;
# > * **reward shaping**: changing the reward the agent learns from (here smoothing it), not the one it is scored on.
#
# *Words used below without explanation (MDP, γ, V and Q, Bellman's equation, v\*, max_v, mean_v,
# % of v\*, t85, greedy_v, median and bootstrap interval) are defined in act 2, its glossary last.*
#
# **You will learn**
#
# * the parts of a DQN (an MLP, experience replay, a target network, Adam) and how to check a backward pass;
# * how to compare a tabular and a neural agent fairly: same recipe, same budget, several seeds;
# * what smoothing the reward does to each learner.

# %% slideshow={"slide_type": "skip"}
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from crawlerlib import CrawlerMDP, agents, metrics, planning, plotting, seeds, stats
from crawlerlib.agents.deep_q import MLP, state_features
from crawlerlib.course import claims, evidence, exercises, recap
from crawlerlib.course.claims import ClaimCheck
from crawlerlib.experiments import RECIPE

plotting.use_course_style()
mdp = CrawlerMDP()
v_star = planning.max_mean_cycle(mdp)
BUDGET = 100_000

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 1. The network
#
# `crawlerlib.agents.dqn` comes in two implementations that train the same networks: a readable NumPy
# loop over the whole population of seeds (`implementation="numpy"`), and the default, one jitted loop
# per network (`crawlerlib/agents/_dqn_kernel.py`) that runs the seeds on both cores. The network maps the two normalised angles
# (arm and hand bucket, scaled to [−1, 1]) through two ReLU layers of 32 units to four Q-values.
# Training follows Mnih et al. (2015):
#
# * the agent acts ε-greedily with the same linear schedule as the tabular agent (1 → 0.05 over 60 % of the run);
# * every transition goes into a **replay buffer** (50,000 transitions); every 4 steps a minibatch of 32 is sampled;
# * the regression target is $r + \gamma \max_{a'} Q(\phi(s'), a'; \theta^-)$ with a **target network** θ⁻ copied from θ every 1,000 steps;
# * the loss is the Huber loss on the TD error, minimised with **Adam** (learning rate 10⁻³).
#
# The test suite checks the backward pass against finite differences (relative error below 10⁻⁶ in
# float64), one Adam step against the formula, the buffer's overwriting, the target network's sync
# steps, and that the DQN recovers Q\* on a small MDP.

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercises: two pieces of a training step, and the replay that feeds it
#
# **Exercise 10.1: the targets the DQN regresses on.** For a replayed batch, `rewards[j]` is the reward
# of transition j and `q_next[j]` the target network's Q-values of its next state (one per action).
# Return the TD targets y_j = r_j + γ max_a Q⁻(s′_j, a), one per transition.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def td_targets(rewards, q_next, gamma):
    """The DQN's regression targets for one batch."""
    # BEGIN SOLUTION
    return rewards + gamma * q_next.max(axis=1)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("10.1", td_targets)
# exercises.hint("10.1")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("10.1").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 10.2: why Huber.** The DQN minimises the Huber loss of its TD errors δ: ½δ² for |δ| ≤ 1,
# |δ| − ½ beyond. Write its gradient with respect to δ, elementwise: it is what makes one wild target
# unable to wreck a step.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def huber_grad(delta):
    """d Huber(δ) / dδ, elementwise."""
    # BEGIN SOLUTION
    return np.clip(delta, -1.0, 1.0)
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("10.2", huber_grad)
# exercises.hint("10.2")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("10.2").passed  # the instructor edition's solution passes its check

# %% [markdown] slideshow={"slide_type": "subslide"}
# **Exercise 10.3: how often is a transition replayed?** The buffer is a ring of `capacity` transitions:
# each new one overwrites the oldest. Every `train_every` steps a minibatch of `batch` transitions is drawn
# uniformly from the buffer, with replacement. Write `replays_per_transition(batch, train_every, capacity)`:
# the expected number of times a transition is drawn while it is stored, once the buffer is full (drawn
# twice in one minibatch counts twice). Predict first: does a bigger buffer replay each transition more
# often, or less? Once your function passes, the cell after the check simulates the buffer and counts.

# %% slideshow={"slide_type": "skip"} tags=["exercise", "hide-input"]
def replays_per_transition(batch, train_every, capacity):
    """Expected number of draws of one transition during its stay in a full ring buffer."""
    # BEGIN SOLUTION
    stay = capacity                           # steps until it is overwritten
    draws = (stay / train_every) * batch      # minibatch draws made meanwhile
    return draws / capacity                   # each picks this transition with chance 1/capacity
    # END SOLUTION

# %% slideshow={"slide_type": "subslide"} tags=["check"]
exercises.check("10.3", replays_per_transition)
# exercises.hint("10.3")  # uncomment for a hint

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert exercises.last("10.3").passed  # the instructor edition's solution passes its check

# %% slideshow={"slide_type": "-"}
def count_replays(capacity, batch=32, train_every=4, stays=4, rng_seed=10):
    """Simulate the DQN's ring buffer for ``stays``·capacity steps (store, then every train_every steps draw
    ``batch`` positions uniformly, as agents.dqn does) and count the draws of each transition; returns the
    counts of the transitions that spent their whole stay in a full buffer."""
    rng = np.random.default_rng(rng_seed)
    steps = stays * capacity
    counts = np.zeros(steps, dtype=np.int64)
    for t in range(0, steps, train_every):  # transition t has just been stored at ring position t % capacity
        positions = rng.integers(0, min(t + 1, capacity), batch)
        np.add.at(counts, t - (t - positions) % capacity, 1)  # the transition each position holds at step t
    return counts[capacity:steps - capacity]


if exercises.ready("10.3", replays_per_transition):  # the counts would give the prediction away before it is made
    replay_counts = {c: count_replays(c) for c in (1_000, 10_000)}
    display(Markdown("Simulated ring buffers, minibatches of 32 every 4 steps: " + "; ".join(
        f"capacity {c:,}: a transition is drawn **{n.mean():.2f}** times on average ({np.mean(n == 0):.2%} never), "
        f"your prediction {replays_per_transition(32, 4, c):g}" for c, n in replay_counts.items()) + "."))
else:
    display(Markdown("*Finish exercise 10.3 above: a simulated buffer then counts the draws, beside your prediction.*"))

# %% [markdown] slideshow={"slide_type": "subslide"}
# **One training step, on the page.** For a replayed minibatch of transitions (s_j, a_j, r_j, s′_j):
# the TD target y_j = r_j + γ max_a′ Q(φ(s′_j), a′; θ⁻), the TD error δ_j = Q(φ(s_j), a_j; θ) − y_j,
# the Huber loss L = mean_j h(δ_j) with h(δ) = ½δ² for |δ| ≤ 1 and |δ| − ½ beyond, and its gradient
# by the chain rule, written out layer by layer. Only the chosen action's output receives a gradient. The
# targets and the Huber gradient are your functions of exercises 10.1 and 10.2.

# %% slideshow={"slide_type": "subslide"}
def dqn_gradient_by_hand(W, b, Wt, bt, phi_s, a, r, phi_next, gamma):
    """Huber loss of one minibatch and its gradient for an MLP with weights W[k], biases b[k] (θ), target (Wt, bt)."""
    def forward(Ws, bs, x):
        activations = [x]
        for k, (Wk, bk) in enumerate(zip(Ws, bs)):
            z = activations[-1] @ Wk + bk
            activations.append(np.maximum(z, 0.0) if k < len(Ws) - 1 else z)
        return activations

    y = td_targets(r, forward(Wt, bt, phi_next)[-1], gamma)           # exercise 10.1: from the target network
    acts = forward(W, b, phi_s)
    delta = acts[-1][np.arange(len(a)), a] - y                         # TD errors of the chosen actions
    loss = np.mean(np.where(np.abs(delta) <= 1, 0.5 * delta ** 2, np.abs(delta) - 0.5))
    grad_out = np.zeros_like(acts[-1])
    grad_out[np.arange(len(a)), a] = huber_grad(delta) / len(a)        # dL/dQ: exercise 10.2, averaged
    grads_W, grads_b, g = [None] * len(W), [None] * len(W), grad_out
    for k in reversed(range(len(W))):                                   # chain rule, last layer first
        grads_W[k], grads_b[k] = acts[k].T @ g, g.sum(axis=0)
        if k > 0:
            g = (g @ W[k].T) * (acts[k] > 0)                             # back through W_k and the ReLU
    return loss, grads_W, grads_b


features = state_features(mdp)
toy = np.random.default_rng(3)
net = MLP((2, 32, 32, 4), [toy], dtype=np.float64)
target = MLP((2, 32, 32, 4), [np.random.default_rng(4)], dtype=np.float64)
s_batch, a_batch = toy.integers(0, mdp.n_states, 32), toy.integers(0, 4, 32)
r_batch, next_batch = mdp.R[s_batch, a_batch], mdp.T[s_batch, a_batch]
W, b = [p[0] for p in net.params[::2]], [p[0] for p in net.params[1::2]]
Wt, bt = [p[0] for p in target.params[::2]], [p[0] for p in target.params[1::2]]
if exercises.ready("10.1", td_targets) and exercises.ready("10.2", huber_grad):
    loss, grads_W, grads_b = dqn_gradient_by_hand(W, b, Wt, bt, features[s_batch], a_batch, r_batch, features[next_batch], 0.99)
    # the library's forward and backward passes, fed the same targets and Huber gradient: the chain rule is compared
    q_lib, cache = net.forward(features[s_batch][None])
    errors = q_lib[0, np.arange(32), a_batch] - td_targets(r_batch, target.forward(features[next_batch][None])[0][0], 0.99)
    d_out = np.zeros_like(q_lib)
    d_out[0, np.arange(32), a_batch] = huber_grad(errors) / 32
    lib_grads = net.backward(cache, d_out)
    same_gradient = all(np.allclose(g, lg[0]) for g, lg in zip([x for pair in zip(grads_W, grads_b) for x in pair], lib_grads))
    stepped = [w - 0.01 * g for w, g in zip(W, grads_W)], [c - 0.01 * g for c, g in zip(b, grads_b)]
    loss_after = dqn_gradient_by_hand(*stepped, Wt, bt, features[s_batch], a_batch, r_batch, features[next_batch], 0.99)[0]
    display(Markdown(
        f"On a random minibatch of 32 transitions: Huber loss **{loss:.4f}**; the hand-written gradient and the library's "
        f"`MLP.backward` {'agree on every weight and bias' if same_gradient else 'disagree'}; one plain gradient step "
        f"(learning rate 0.01) lowers the loss to **{loss_after:.4f}**. The library batches this over all seeds at once "
        "(a leading seed axis on every array) and replaces the plain step by Adam."
    ))
else:
    display(Markdown("*Finish exercises 10.1 and 10.2 above (their checks say what is still wrong): this step then runs "
                     "with your targets and Huber gradient, and its chain rule is compared with the library's.*"))

# %% slideshow={"slide_type": "skip"} tags=["remove-input", "instructor"]
assert same_gradient and loss_after < loss  # with the solutions of 10.1 and 10.2

# %% [markdown] slideshow={"slide_type": "subslide"}
# **The NumPy loop beside the jitted one.** The NumPy implementation is the one to read; the jitted one
# is the one that runs. Both draw the same random numbers (ε draws, random actions, tie-breaks and
# minibatches, per seed), so in float64 they must take the same actions at every step and end with the
# same network. Here is that check on 3,000 steps of two seeds.

# %% slideshow={"slide_type": "subslide"}
side_by_side = dict(mdp=mdp, budget=3_000, seeds=seeds(2), hidden=(32, 32), gamma=0.99, warmup=500, target_sync=500,
                    dtype=np.float64)
by_numpy = agents.dqn(**side_by_side, implementation="numpy")
by_numba = agents.dqn(**side_by_side, implementation="numba")
same_actions = np.array_equal(by_numpy.rewards, by_numba.rewards)
q_gap = float(np.abs(by_numpy.Q - by_numba.Q).max())
display(Markdown(
    f"Over {by_numpy.rewards.size:,} steps the two implementations "
    f"{'earn the same reward at every step' if same_actions else 'part ways'}, and their final Q-tables "
    f"{'are identical' if q_gap == 0 else f'differ by up to {q_gap:.1e}'} (Q-values up to {np.abs(by_numpy.Q).max():.1f}): "
    "both sum every matrix product in the same order (`crawlerlib.products`, the textbook loop; BLAS would sum in an "
    "order of its own, one per CPU). The DQNs below train in float32 with the jitted loop."
))

# %% slideshow={"slide_type": "skip"}
assert same_actions and q_gap == 0.0

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2. Tabular against DQN, same recipe
#
# Both at 100,000 steps, γ = 0.99, the same ε schedule: tabular with 10 seeds, the DQN with 7 (its seeds
# train in parallel, one per core). Tabular Q-learning trains here with all four reward windows of
# sections 2 to 4; each DQN trains in the section that uses it.

# %% slideshow={"slide_type": "subslide"}
DQN = dict(mdp=mdp, budget=BUDGET, seeds=seeds(7), hidden=(32, 32), gamma=0.99, progress=True)
tabular = {w: agents.q_learning(mdp, budget=BUDGET, seeds=seeds(10), reward_window=w, **RECIPE) for w in (1, 10, 50, 200)}
deep = {1: agents.dqn(**DQN)}  # reward window → the DQN population trained with it
tab_v = {w: metrics.max_velocity(r.rewards) for w, r in tabular.items()}
dqn_v = {w: metrics.max_velocity(r.rewards) for w, r in deep.items()}
tab_greedy = metrics.greedy_velocity(mdp, tabular[1].Q)
dqn_greedy = metrics.greedy_velocity(mdp, deep[1].Q.astype(float))

rows = ["| agent | max_v per seed | median | greedy_v median |", "| --- | --- | ---: | ---: |"]
rows.append(f"| tabular Q-learning | {', '.join(f'{v:.3f}' for v in tab_v[1])} | {np.median(tab_v[1]):.3f} | {np.median(tab_greedy):.3f} |")
rows.append(f"| DQN (angles, 32-32) | {', '.join(f'{v:.3f}' for v in dqn_v[1])} | {np.median(dqn_v[1]):.3f} | {np.median(dqn_greedy):.3f} |")
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
def curves(ax, runs, color, label):
    v = metrics.trailing_mean(runs.rewards, window=1000)[:, ::200]
    t = np.arange(1000, runs.rewards.shape[1] + 1)[::200]
    for k, row in enumerate(v):
        ax.plot(t, row, color=color, lw=0.8, alpha=0.6, label=label if k == 0 else None)
    plotting.optimum_line(ax, v_star)
    ax.set(xlabel="training step", ylabel="velocity (trailing 1000-step mean)", ylim=(-0.02, 1.0))
    ax.legend(loc="upper left", fontsize=8)


fig, axes = plt.subplots(2, 2, figsize=(13, 8))
curves(axes[0, 0], tabular[1], "#1f77b4", "tabular, one line per seed")
axes[0, 0].set_title("A · Tabular Q-learning")
curves(axes[0, 1], deep[1], "#9467bd", "DQN, one line per seed")
axes[0, 1].set_title("B · DQN on the joint angles")
for ax, values, title in [(axes[1, 0], (tab_v[1], dqn_v[1]), "C · Peak velocity max_v"),
                          (axes[1, 1], (tab_greedy, dqn_greedy), "D · Final greedy policy's exact velocity greedy_v")]:
    ax.boxplot(values, tick_labels=["tabular", "DQN"])
    for k, v in enumerate(values):
        ax.plot(np.full(len(v), k + 1) + np.linspace(-0.1, 0.1, len(v)), v, "k.", ms=5)
    plotting.optimum_line(ax, v_star)
    ax.set(title=title, ylabel="velocity", ylim=(-0.02, 1.0))
    ax.legend(loc="upper right", fontsize=8)
fig.suptitle("Tabular Q-learning against a DQN, same recipe, 100k steps", fontweight="bold")
fig.tight_layout()
plotting.save(fig, "compare_tabular_vs_dqn.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 2b. The control: is it the network, or the replay?
#
# The two agents differ in more than the network. Tabular Q-learning makes **one** update per real
# step, from the transition it just saw. The DQN stores every transition in a replay buffer and, every
# 4 steps, trains on a minibatch of 32 of them: **8 replayed updates per real step**, the very effect
# act 14 credits to Dyna's planning. So before crediting the network, the control: tabular Q-learning
# with the DQN's replay (same buffer, warm-up, minibatch, update period and target-table sync;
# `agents.replay_q_learning`), 30 seeds, same recipe. And the other side of the control: the same
# DQN on **one-hot** states, a network that cannot generalise from one state to another (its
# first layer is a lookup table, one row per state), 7 seeds.

# %% slideshow={"slide_type": "subslide"}
one_hot = agents.dqn(**DQN, features="one_hot")
replayed = agents.replay_q_learning(mdp, budget=BUDGET, seeds=seeds(30), **RECIPE)  # cheap: 30 seeds
replay_v = metrics.max_velocity(replayed.rewards)
replay_greedy = metrics.greedy_velocity(mdp, replayed.Q)
one_hot_v = metrics.max_velocity(one_hot.rewards)
one_hot_greedy = metrics.greedy_velocity(mdp, one_hot.Q.astype(float))
tab_med, replay_med, dqn_med = np.median(tab_v[1]), np.median(replay_v), np.median(dqn_v[1])
replay_share = (replay_med - tab_med) / (dqn_med - tab_med) if dqn_med > tab_med else float("nan")
rows = ["| agent | updates per real step | max_v: median [min–max] | greedy_v: median |", "| --- | ---: | ---: | ---: |",
        f"| tabular Q-learning | 1 | {tab_med:.3f} [{tab_v[1].min():.3f}–{tab_v[1].max():.3f}] | {np.median(tab_greedy):.3f} |",
        f"| tabular + the DQN's replay | {32 / 4:.0f} | {replay_med:.3f} [{replay_v.min():.3f}–{replay_v.max():.3f}] | "
        f"{np.median(replay_greedy):.3f} |",
        f"| DQN on one-hot states (32-32) | {32 / 4:.0f} | {np.median(one_hot_v):.3f} [{one_hot_v.min():.3f}–"
        f"{one_hot_v.max():.3f}] | {np.median(one_hot_greedy):.3f} |",
        f"| DQN (angles, 32-32) | {32 / 4:.0f} | {dqn_med:.3f} [{dqn_v[1].min():.3f}–{dqn_v[1].max():.3f}] | {np.median(dqn_greedy):.3f} |"]
display(Markdown("\n".join(rows)))

# %% slideshow={"slide_type": "subslide"}
fig, ax = plt.subplots(figsize=(7, 4))
groups = {"tabular": tab_v[1], "tabular + replay": replay_v, "DQN, one-hot": one_hot_v, "DQN, angles": dqn_v[1]}
ax.boxplot(list(groups.values()), tick_labels=list(groups))
for k, v in enumerate(groups.values()):
    ax.plot(np.full(len(v), k + 1) + np.linspace(-0.1, 0.1, len(v)), v, "k.", ms=5)
plotting.optimum_line(ax, v_star)
ax.set(ylabel="max_v (peak trailing 1000-step velocity)", ylim=(-0.02, 1.0),
       title="The controls: replay without a network, a network without generalisation")
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
plotting.save(fig, "dqn_replay_control.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    f"Replay alone lifts tabular Q-learning from **{tab_med:.3f}** to **{replay_med:.3f}**"
    + (f", **{replay_share:.0%}** of the DQN's advantage ({dqn_med:.3f})" if np.isfinite(replay_share) else "")
    + f". The DQN on one-hot states reaches **{np.median(one_hot_v):.3f}**: a network that cannot generalise does about "
    "what the replayed table does. "
    + ("What the angle DQN adds at the median would be generalisation: the good stroke is a smooth path in (θ, φ), "
       "so a network that learns it in one region of the angle plane is already partly right next door, while the "
       "table must visit every cell. " if dqn_med > max(replay_med, np.median(one_hot_v))
       else "The angle features add nothing beyond replay here. ")
    + ("The price is variance: " if np.ptp(dqn_v[1]) > np.ptp(replay_v) else "On these seeds the spread is no wider: ")
    + f"the DQN's seeds spread over {dqn_v[1].min():.2f}–{dqn_v[1].max():.2f}, the replayed "
    f"table's over {replay_v.min():.2f}–{replay_v.max():.2f}; whether the edge over the replayed table is more than "
    "seed noise is claim C10.3, decided at the end of the act."
))

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 3. Reward shaping: learning from a rolling mean
#
# The crawler's reward is sparse in time: in the optimal gait (act 11) a run of steps that pay
# nothing is followed by a run of steps that pay well. The study tried training on the *mean* Δx of the last w steps instead, so that
# credit is spread over the steps that set up a stroke. The reported rewards stay the true Δx.

# %% slideshow={"slide_type": "subslide"}
deep[50] = agents.dqn(**DQN, reward_window=50)
dqn_v[50] = metrics.max_velocity(deep[50].rewards)
fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
for ax, (name, values) in zip(axes, [("tabular", tab_v), ("DQN", dqn_v)]):
    ax.boxplot([values[1], values[50]], tick_labels=["raw Δx", "50-step rolling mean"])
    for k, w in enumerate((1, 50)):
        ax.plot(np.full(len(values[w]), k + 1) + np.linspace(-0.1, 0.1, len(values[w])), values[w], "k.", ms=5)
    plotting.optimum_line(ax, v_star)
    ax.set(title=f"{name}: training on raw or smoothed reward", ylabel="max_v (true Δx)", ylim=(-0.02, 1.0))
    ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
plotting.save(fig, "compare_reward_shaping.png")
plt.show()

# %% [markdown] slideshow={"slide_type": "slide"}
# ## 4. The smoothing window, swept
#
# The two windows left, 10 and 200, for the DQN (tabular trained with all four in section 2).

# %% slideshow={"slide_type": "-"}
deep[10] = agents.dqn(**DQN, reward_window=10)

# %% slideshow={"slide_type": "subslide"}
deep[200] = agents.dqn(**DQN, reward_window=200)
dqn_v = {w: metrics.max_velocity(deep[w].rewards) for w in sorted(deep)}
windows = sorted(tab_v)
fig, ax = plt.subplots(figsize=(7, 4))
for name, values, color in [("tabular (10 seeds)", tab_v, "#1f77b4"), ("DQN (7 seeds)", dqn_v, "#9467bd")]:
    q25, q50, q75 = np.array([np.quantile(values[w], [0.25, 0.5, 0.75]) for w in windows]).T
    ax.plot(windows, q50, "o-", color=color, label=name)
    ax.fill_between(windows, q25, q75, color=color, alpha=0.2)
plotting.optimum_line(ax, v_star)
ax.set(xscale="log", xlabel="smoothing window w (steps, log scale)", ylabel="max_v: median and IQR", ylim=(-0.02, 1.0),
       title="Training on the mean Δx of the last w steps")
ax.set_xticks(windows, [str(w) for w in windows])
ax.legend(loc="upper right")
fig.tight_layout()
plotting.save(fig, "smoothing_window_sweep.png")
plt.show()

# %% slideshow={"slide_type": "subslide"}
display(Markdown(
    "Median max_v by window: " + "; ".join(
        f"w = {w}: tabular {np.median(tab_v[w]):.3f}, DQN {np.median(dqn_v[w]):.3f}" for w in windows)
    + ". Smoothing hurts both, and the DQN much more. Our reading: the rolling mean keeps paying for a stroke long "
    "after it happened, so it blurs *which* action earned the reward and credits whatever came next. Discounting "
    "already does the useful part, valuing the unpaid recovery moves for the stroke that follows them."
))

# %% slideshow={"slide_type": "subslide"}
recap([
    "A DQN step is a TD target from a target network, a Huber loss, and the chain rule through two ReLU layers; "
    "the hand-written gradient matches the library's.",
    f"On the angles, the DQN beats tabular Q-learning: median max_v {dqn_med:.3f} against {tab_med:.3f}, its seeds spread "
    f"over {np.ptp(dqn_v[1]):.2f} against {np.ptp(tab_v[1]):.2f}.",
    f"Replay alone lifts the table to {replay_med:.3f}, and a network without generalisation (one-hot) reaches "
    f"{np.median(one_hot_v):.3f}; what the angle DQN adds beyond them at the median is generalisation, if it is "
    "more than seed noise (claim C10.3).",
    f"Training on a 50-step mean of the reward collapses the DQN to {np.median(dqn_v[50]):.3f}: smoothing blurs credit.",
])

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Claim check

# %% slideshow={"slide_type": "subslide"}
check = ClaimCheck(act=10, title="The function approximation experiment")
# the DQN's outcomes are bimodal in the study (0.41 or 0.07): a seed is "stuck" below the midpoint of those two modes,
# 0.24. Seven seeds a cell are too few for a share, so the build trains more of them (evidence "dqn_seeds", and
# "dqn_one_hot_seeds" for C10.3's one-hot control, act 10's evidence module); tabular Q-learning is cheap, and
# "every seed" is read as a failure rate over 40 seeds with its exact interval
from crawlerlib.course.evidence import act10 as act10_evidence  # noqa: E402

assert act10_evidence.SETTINGS == {k: DQN[k] for k in ("budget", "hidden", "gamma")}  # the page's DQN
STUCK = (0.07 + 0.41) / 2
dqn_all = np.concatenate([dqn_v[1], evidence.load("dqn_seeds")["max_v"]])
one_hot_all = np.concatenate([one_hot_v, evidence.load("dqn_one_hot_seeds")["max_v"]])
tab_40 = metrics.max_velocity(agents.q_learning(mdp, budget=BUDGET, seeds=seeds(40), **RECIPE).rewards)
# the medians of tabular Q-learning, raw and smoothed, on this page's 10 seeds and 30 more from the build (evidence
# "eps_greedy_more_seeds"): with one seed in five stalled, ten seeds can hold three or four
more_tab = evidence.load("eps_greedy_more_seeds")
tab_claim = {1: np.concatenate([tab_v[1], more_tab["max_v_100k"]]), 50: np.concatenate([tab_v[50], more_tab["max_v_100k_w50"]])}
SETUP = (f"100,000 steps, α = 0.5 (tabular), γ = 0.99, ε 1 → 0.05 over 60 %; tabular {len(tab_v[1])} seeds on the page "
         f"({len(tab_claim[1])} in the claims), DQN {len(dqn_v[1])} ({len(dqn_all)}); the DQN (angles in [−1, 1], 32-32 ReLU, "
         "Huber, Adam 1e-3, batch 32 every 4 steps, buffer 50k, target sync 1k) is the course's design; 90 % bootstrap "
         "over seeds")
counts, edges = np.histogram(dqn_all, bins=np.linspace(0, 1, 11))
display(Markdown(f"The angle DQN's max_v over {len(dqn_all)} seeds ({len(dqn_v[1])} on this page, {len(dqn_all) - len(dqn_v[1])} "
                 "from the build), by tenths: " + ", ".join(f"{lo:.1f}–{lo + 0.1:.1f}: {c}" for lo, c in zip(edges, counts) if c)
                 + f". A seed counts as stuck below {STUCK:.2f}, midway between the study's two modes."))
REACHES = 0.38  # a tabular seed "hits ≈ 0.41" when its max_v is at least this
check.add("C10.1", "tabular ≈0.41 every seed; DQN ≈0.41 sometimes, ≈0.07 mostly", "0.41 / 0.41 sometimes, 0.07 mostly",
          [claims.near(f"tabular median ({len(tab_claim[1])} seeds)", tab_claim[1], 0.41, rel=0.05),
           claims.at_most(f"share of {len(tab_40)} tabular seeds below {REACHES:.2f}", stats.proportion(tab_40 < REACHES), 0.1,
                          "≤ 10 % (every seed, as a failure rate)"),
           claims.at_least(f"share of DQN seeds stuck (max_v < {STUCK:.2f})", stats.proportion(dqn_all < STUCK), 0.5,
                           "≥ 50 % (mostly)")],
          setup=SETUP + f"; the DQN's share over {len(dqn_all)} seeds, tabular's over {len(tab_40)}, exact (Clopper-Pearson) intervals",
          measured=f"tabular {np.median(tab_claim[1]):.3f} ({np.sum(tab_40 < REACHES)}/{len(tab_40)} seeds below {REACHES:.2f}); DQN median "
                   f"{np.median(dqn_all):.3f}, {np.sum(dqn_all < STUCK)}/{len(dqn_all)} seeds stuck",
          quote="Tabular Q-learning hits max_v ≈ 0.41 every seed. DQN hits 0.41 *occasionally*, 0.07 most of the time.",
          settle="more tabular seeds (the failure rate's exact bound needs ≥ 36 clean seeds)",
          note="this DQN beats tabular at the median")
median_change = lambda a, b: np.median(a) - np.median(b)  # noqa: E731
check.add("C10.2", "50-step smoothing helps tabular a little, hurts DQN a little; all ≈0.4", "tabular ↑, DQN ↓, ≈0.4",
          [claims.at_least("tabular: w = 50 − raw", stats.bootstrap_groups([tab_claim[50], tab_claim[1]], median_change), 0.0,
                           "≥ 0 (helps)"),
           claims.between("DQN: w = 50 / raw", stats.bootstrap_groups([dqn_v[50], dqn_v[1]],
                                                                      lambda a, b: np.median(a) / np.median(b)), 0.8, 1.0,
                          "in [0.8, 1] (hurts a little)")]
          + [claims.near(f"{name} median max_v", values, 0.4, rel=0.25)
             for name, values in [("tabular, raw", tab_claim[1]), ("tabular, w = 50", tab_claim[50]), ("DQN, raw", dqn_all),
                                  ("DQN, w = 50", dqn_v[50])]],
          setup=SETUP + "; trained on the mean Δx of the last 50 steps, scored on the true Δx; \"≈ 0.4\" read as ±25 %",
          measured=f"tabular {np.median(tab_claim[1]):.3f} → {np.median(tab_claim[50]):.3f} ({len(tab_claim[1])} seeds); DQN "
                   f"{np.median(dqn_v[1]):.3f} → "
                   f"{np.median(dqn_v[50]):.3f}",
          quote="Smoothing the reward over 50 steps slightly helps tabular and slightly hurts DQN at the median, but the "
                "picture is the same: every variant peaks around 0.4.",
          settle="more seeds of the smoothed DQN")
# a best-of-7 is one draw of a maximum: its distribution, from the pooled seeds, gives it an interval
best_rng = np.random.default_rng(seeds(1, start=99)[0])
best_of_7 = np.array([dqn_all[best_rng.integers(0, len(dqn_all), 7)].max() for _ in range(2000)])
check.add("C11.3b", "best DQN (any of 7 seeds) 0.340 (from act 11's table)", "0.340",
          claims.near("best of 7 DQN seeds (resampled from the pooled seeds)",
                      (float(np.median(best_of_7)), *np.quantile(best_of_7, [0.05, 0.95])), 0.340, rel=0.1),
          setup=SETUP + f"; the best of 7 seeds drawn 2,000 times from the {len(dqn_all)} seeds; median and 90 % range",
          measured=f"best of this page's 7: {dqn_v[1].max():.3f}",
          quote="| best DQN (any of 7 seeds) | 0.340 | 38 % |",
          settle="more DQN seeds",
          note="this course's DQN does better than the study's")
check.add("C10.3", "(the course's reading) the angle DQN's edge is generalisation, not only replay", "— (not in the study)",
          [claims.at_least("angle DQN − replayed tabular (medians)",
                           stats.bootstrap_groups([dqn_all, replay_v], median_change), 0.0, "≥ 0"),
           claims.at_least("angle DQN − one-hot DQN (medians)",
                           stats.bootstrap_groups([dqn_all, one_hot_all], median_change), 0.0, "≥ 0")],
          setup=SETUP + f"; angle DQN {len(dqn_all)} seeds; controls: tabular Q-learning with the DQN's replay settings "
                        f"({len(replay_v)} seeds), the same DQN on one-hot states ({len(one_hot_all)} seeds: "
                        f"{len(one_hot_v)} here, the rest from the build)",
          measured=f"angle DQN {np.median(dqn_all):.3f}, one-hot DQN {np.median(one_hot_all):.3f}, replayed tabular {replay_med:.3f}, "
                   f"tabular {tab_med:.3f}",
          course_reading=True, settle="more one-hot DQN and replayed-table seeds",
          note=f"{np.sum(dqn_all < replay_med)} of {len(dqn_all)} angle-DQN seeds end below the replayed table's median")
check.save()  # into build/claims/registry.json, which act 15, the README and the site read
check.show()

# %% slideshow={"slide_type": "skip"}
check.expect({"C10.1": "partly holds", "C10.2": "partly holds", "C11.3b": "does not hold", "C10.3": "holds"})
assert replay_med > tab_med                                      # replay alone explains part of the DQN's edge
assert np.median(dqn_v[1]) > np.median(tab_v[1])                # the DQN beats tabular at the median...
assert np.mean(dqn_all < STUCK) < 0.5                           # the DQN is stuck on a minority of seeds, not "mostly"
assert np.median(tab_v[50]) < np.median(tab_v[1])                # smoothing hurts tabular
assert np.median(dqn_v[50]) < 0.5 * np.median(dqn_v[1])          # and collapses the DQN

# %% [markdown] slideshow={"slide_type": "slide"}
# ## Exercise
#
# Give the one-hot DQN of section 2b the angle DQN's budget but half its minibatch (`batch=16`), so that it makes 4
# replayed updates per step. Does it fall back towards plain tabular Q-learning? What does that say about how
# much of a DQN's sample efficiency is its replay?
