"""The DQN of :mod:`.deep_q` as one jitted loop per network: the same algorithm, the same random numbers.

:func:`.deep_q.dqn` trains a population with NumPy's batched products, which is easy to read but
spends most of its time in Python between tiny array operations. This module runs each network's
steps in a numba loop instead, written as the textbook writes the pieces:

* the network is :mod:`._mlp_kernel`'s: one flat parameter vector θ, layer by layer ``W1, b1, W2, b2, …``
  (``w_at[k]``, ``b_at[k]`` say where layer k starts), so Adam is one loop over one vector;
* the forward pass is z_{k+1} = relu(z_k) W_k + b_k: a loop for the one state the agent acts in,
  matrix products for a minibatch; the backward pass is the chain rule, dL/dW_k = relu(z_k)ᵀ δ,
  dL/db_k = Σ_j δ_j, δ ← (δ W_kᵀ) ⊙ [z_k > 0]. Every product is :mod:`crawlerlib.products`'
  textbook sum in a fixed order, not BLAS, whose kernels differ from one CPU to the next: a network
  trained here is the same, bit for bit, on any machine (and as fast: the matrices are 32 × 64);
* on one-hot states the first layer is a row lookup and its gradient touches only the rows of
  the states in the batch; Adam then moves only those rows (the "lazy" Adam of :class:`.deep_q.Adam`);
* the target network θ⁻ is fixed between syncs, so at each sync the kernel tabulates
  max_a Q(s, a; θ⁻) for every state once; the targets y = r + γ max_a Q(s', a; θ⁻) are then
  lookups. This is exact: the target of a transition is that state's value under θ⁻ either way.

The random numbers (ε draws, random actions, tie-break noise, minibatch uniforms) are drawn by
NumPy, per network and per block of steps, exactly as :func:`.deep_q.dqn` draws them, and
passed in; so in float64 the two implementations agree step for step (``tests/test_dqn.py``).
"""

from __future__ import annotations

import numba
import numpy as np

from .._numba import CACHE
from ._mlp_kernel import adam_step_sizes, adam_update, backward, block, forward_batch, new_workspace

# NumPy's error model: a division by zero gives inf instead of raising, so numba need not test every
# divisor, and Adam's loop over the parameters vectorises (4x faster). No divisor here can be zero.
jit = numba.njit(cache=CACHE, nogil=True, error_model="numpy")


@jit
def _forward_one(theta, sizes, w_at, b_at, phi, one_hot, s, z):
    """Pre-activations of every layer for state ``s``: z[k + 1, :sizes[k + 1]] (z[L] are the Q-values)."""
    n_layers = sizes.shape[0] - 1
    for k in range(n_layers):
        fan_in, fan_out = sizes[k], sizes[k + 1]
        out = z[k + 1, :fan_out]
        out[:] = 0
        # the rows of W_k and b_k as views: indices from 0 cannot be negative, so numba need not test
        # them for wrap-around, and the loops over the outputs vectorise
        if k == 0 and one_hot:  # one_hot(s) W1 is row s of W1
            weights = theta[w_at[0] + s * fan_out:w_at[0] + (s + 1) * fan_out]
            for o in range(fan_out):
                out[o] += weights[o]
        else:
            for i in range(fan_in):
                h = phi[s, i] if k == 0 else z[k, i]  # the layer's input: φ(s), or relu of the last layer
                if h == 0 or (k > 0 and h < 0):  # relu: a negative pre-activation adds nothing
                    continue
                weights = theta[w_at[k] + i * fan_out:w_at[k] + (i + 1) * fan_out]
                for o in range(fan_out):
                    out[o] += h * weights[o]
        bias = theta[b_at[k]:b_at[k] + fan_out]
        for o in range(fan_out):
            out[o] += bias[o]


@jit
def _target_table(theta, sizes, w_at, b_at, phi, one_hot, out, states, workspace):
    """The target network's max_a Q(φ(s), a; θ⁻) of every state, into ``out`` (n_states,).

    ``theta`` is the flat parameter vector (layers at ``w_at``/``b_at``, widths ``sizes``), ``phi`` the
    (n_states, d) features (unused when ``one_hot``: the state index is the input), ``states`` the
    (n_states,) indices to evaluate and ``workspace`` the forward pass's scratch arrays.
    """
    at, inputs, pre, act, _, _ = workspace
    q = forward_batch(theta, sizes, w_at, b_at, phi, one_hot, states, at, inputs, pre, act)
    for s in range(out.shape[0]):
        out[s] = q[s].max()


@jit
def target_table(theta, sizes, w_at, b_at, phi, one_hot, out):
    """out[s] = max_a Q(s, a; θ) for every state: the targets' table, made at each sync."""
    _target_table(theta, sizes, w_at, b_at, phi, one_hot, out, np.arange(out.shape[0]),
                  new_workspace(sizes, out.shape[0], one_hot, theta[:1]))


@jit
def _train_step(theta, grad, m, v, adam_t, sizes, w_at, b_at, phi, one_hot, bs, ba, by, touched, touched_rows,
                lr, beta1, beta2, eps, huber, workspace):
    """One Adam step on mean_j loss(Q(s_j, a_j; θ) − y_j) over the minibatch (bs, ba, by)."""
    n_layers, batch = sizes.shape[0] - 1, bs.shape[0]
    at, inputs, pre, act, ping, pong = workspace
    q = forward_batch(theta, sizes, w_at, b_at, phi, one_hot, bs, at, inputs, pre, act)
    delta = block(ping, 0, batch, sizes[n_layers])  # dL/dQ: non-zero only at the action taken
    delta[:] = 0
    for j in range(batch):
        error = q[j, ba[j]] - by[j]
        if huber:
            error = min(max(error, -1.0), 1.0)
        delta[j, ba[j]] = error / batch
    n_touched = backward(theta, grad, sizes, w_at, b_at, one_hot, bs, delta, workspace, touched, touched_rows)
    step, eps_t = adam_step_sizes(adam_t, lr, beta1, beta2, eps)
    dense_from = b_at[0] if one_hot else 0  # on one-hot states W1 moves only in the batch's rows
    adam_update(theta, grad, m, v, dense_from, theta.shape[0], beta1, beta2, step, eps_t)
    for r in range(n_touched):
        row = touched_rows[r]
        touched[row] = 0
        first = w_at[0] + row * sizes[1]
        adam_update(theta, grad, m, v, first, first + sizes[1], beta1, beta2, step, eps_t)


@jit
def dqn_segment(t_from, t_to, world, layout, weights, memory, run, noise, settings, scratch):
    """Steps ``t_from … t_to − 1`` of one network; the random numbers are the block starting at ``t_from``.

    The arguments come in groups (tuples), each unpacked below, so that no two arrays of one dtype
    can be swapped by position unnoticed among forty:

    * ``world`` = (T, R, phi, one_hot): the tables, the features of every state (unused when one-hot);
    * ``layout`` = (sizes, w_at, b_at): the layer sizes and where each layer's weights and biases start in θ;
    * ``weights`` = (θ, θ⁻, gradient, Adam's m, Adam's v, Adam's step count): the flat parameter vectors;
    * ``memory`` = (states, actions, rewards, next states, fill): the replay ring buffer, ``fill`` = (size, position);
    * ``run`` = (target_max, state, recent, rewards, epsilons): the table max_a Q(·, a; θ⁻), ``state[0]`` the
      current state, the recent rewards (the shaping window), every step's reward and ε;
    * ``noise`` = (explore_u, random_a, tie_noise, batch_u): the block's random numbers;
    * ``settings`` = (γ, lr, β1, β2, Adam's ε, huber, batch, train_every, warmup, target_sync);
    * ``scratch`` = (z, touched, touched_rows, bs, ba, by): work arrays.

    Everything is updated in place. Numba passes a tuple as its members, so grouping costs little: on the three
    DQN workloads of ``scripts/bench.py``'s ``NEURAL`` table (best of 3, an AMD EPYC with AVX2), the 45 positional
    arguments took 0.235, 0.104 and 0.123 s and the groups 0.236, 0.103 and 0.129 s, within the run-to-run noise
    of a shared machine but for the last (5 % slower).
    """
    T, R, phi, one_hot = world
    sizes, w_at, b_at = layout
    theta, target, grad, m, v, adam_t = weights
    memory_s, memory_a, memory_r, memory_next, memory_fill = memory
    target_max, state, recent, rewards, epsilons = run
    explore_u, random_a, tie_noise, batch_u = noise
    gamma, lr, beta1, beta2, eps, huber, batch, train_every, warmup, target_sync = settings
    z, touched, touched_rows, bs, ba, by = scratch
    n_layers, n_actions = sizes.shape[0] - 1, sizes[-1]
    window, capacity = recent.shape[0], memory_s.shape[0]
    batch_space = new_workspace(sizes, batch, one_hot, theta[:1])
    table_states = np.arange(target_max.shape[0])
    table_space = new_workspace(sizes, target_max.shape[0], one_hot, theta[:1])
    s = state[0]
    for t in range(t_from, t_to):
        k = t - t_from
        _forward_one(theta, sizes, w_at, b_at, phi, one_hot, s, z)  # Q(s, ·; θ)
        best_q = z[n_layers, 0]
        for a in range(1, n_actions):
            best_q = max(best_q, z[n_layers, a])
        greedy, best_score = 0, -1.0
        for a in range(n_actions):  # argmax with ties broken by the noise
            score = 1.0 + tie_noise[k, a] if z[n_layers, a] == best_q else 0.0
            if score > best_score:
                greedy, best_score = a, score
        action = random_a[k] if explore_u[k] < epsilons[t] else greedy
        s_next, r = T[s, action], R[s, action]
        rewards[t] = r
        recent[t % window] = r
        shaped = 0.0
        for i in range(window):
            shaped += recent[i]
        shaped /= min(t + 1, window)
        position = memory_fill[1]
        memory_s[position], memory_a[position], memory_r[position], memory_next[position] = s, action, shaped, s_next
        memory_fill[1] = (position + 1) % capacity
        memory_fill[0] = min(memory_fill[0] + 1, capacity)
        s = s_next
        if memory_fill[0] >= warmup and t % train_every == 0:
            row = k // train_every
            for j in range(batch):  # a uniform minibatch; targets from the table of θ⁻
                idx = int(batch_u[row, j] * memory_fill[0])
                bs[j], ba[j] = memory_s[idx], memory_a[idx]
                by[j] = memory_r[idx] + gamma * target_max[memory_next[idx]]
            _train_step(theta, grad, m, v, adam_t, sizes, w_at, b_at, phi, one_hot, bs, ba, by, touched, touched_rows,
                        lr, beta1, beta2, eps, huber, batch_space)
        if (t + 1) % target_sync == 0:  # θ⁻ ← θ
            target[:] = theta
            _target_table(target, sizes, w_at, b_at, phi, one_hot, target_max, table_states, table_space)
    state[0] = s
