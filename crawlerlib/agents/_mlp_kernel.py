"""A multilayer perceptron as jitted loops on one flat parameter vector: the pieces the DQN kernel
(:mod:`._dqn_kernel`) and the world model (:mod:`.world_model`) train with.

* the parameters θ of one network are one flat vector, layer by layer ``W1, b1, W2, b2, …``
  (``w_at[k]``, ``b_at[k]`` say where layer k starts, :func:`.deep_q._flat_layout`), so Adam is one
  loop over one vector;
* the forward pass is z_{k+1} = relu(z_k) W_k + b_k (:func:`forward_batch`); the backward pass is the
  chain rule, dL/dW_k = relu(z_k)ᵀ δ, dL/db_k = Σ_j δ_j, δ ← (δ W_kᵀ) ⊙ [z_k > 0] (:func:`backward`);
* every matrix product is :mod:`crawlerlib.products`' textbook sum in a fixed order, not BLAS, whose
  kernels differ from one CPU to the next, so a network trained here is the same, bit for bit, on any
  machine; at these sizes (minibatches of 32 to 128, layers of 64) the loops are as fast;
* on one-hot inputs the first layer is a row lookup, and its gradient touches only the batch's rows.
"""

from __future__ import annotations

import numba
import numpy as np

from .._numba import CACHE
from ..elementary import power
from ..products import matmul_into, matmul_nt_into, matmul_tn_into

# NumPy's error model: a division by zero gives inf instead of raising, so numba need not test every
# divisor, and Adam's loop over the parameters vectorises (4x faster). No divisor here can be zero.
jit = numba.njit(cache=CACHE, nogil=True, error_model="numpy")


@jit
def weights(theta, sizes, w_at, k):
    """Layer k's weight matrix W_k (fan_in, fan_out), a view into θ."""
    return theta[w_at[k]:w_at[k] + sizes[k] * sizes[k + 1]].reshape((sizes[k], sizes[k + 1]))


@jit
def block(buffer, at, rows, cols):
    """The (rows, cols) matrix stored from ``buffer[at]`` on, a C-ordered view."""
    return buffer[at:at + rows * cols].reshape((rows, cols))


@jit
def layer_offsets(sizes, rows):
    """Where layer k's (rows, sizes[k]) block starts in a workspace buffer, k = 1 … L; the last entry is the size."""
    at = np.zeros(sizes.shape[0] + 1, dtype=np.int64)
    for k in range(1, sizes.shape[0]):
        at[k + 1] = at[k] + rows * sizes[k]
    return at


@jit
def new_workspace(sizes, rows, one_hot, dtype_of):
    """Buffers for a batch of ``rows`` states: the inputs φ(s) (none on one-hot states), every layer's
    pre-activations z_k and activations relu(z_k), and two back-propagated errors δ (ping and pong).

    The products of the forward and backward passes write into these (:func:`crawlerlib.products.matmul_into`
    and its transposes): a fresh array per product cost more than the product at this size.
    """
    at = layer_offsets(sizes, rows)
    inputs = np.empty(0 if one_hot else rows * sizes[0], dtype=dtype_of.dtype)
    pre, act = np.empty(at[-1], dtype=dtype_of.dtype), np.empty(at[-1], dtype=dtype_of.dtype)
    ping, pong = np.empty(rows * sizes.max(), dtype=dtype_of.dtype), np.empty(rows * sizes.max(), dtype=dtype_of.dtype)
    return at, inputs, pre, act, ping, pong


@jit
def relu_into(z, out):
    """out = relu(z), as NumPy's maximum(z, 0): a NaN stays NaN (so that a diverged network shows)."""
    for j in range(z.shape[0]):
        for i in range(z.shape[1]):
            out[j, i] = 0 if z[j, i] <= 0 else z[j, i]


@jit
def add_bias(z, b):
    """z + b on every row, in place (a loop: NumPy's broadcasting is slow inside numba at this size)."""
    for j in range(z.shape[0]):
        for o in range(z.shape[1]):
            z[j, o] += b[o]


@jit
def forward_batch(theta, sizes, w_at, b_at, phi, one_hot, states, at, inputs, pre, act):
    """Pre-activations z_1 … z_L of every layer for a batch of states, in the workspace (see :func:`_workspace`):
    z_k is ``block(pre, at[k], …)``, relu(z_k) ``block(act, at[k], …)``; returns z_L, the Q-values."""
    n_layers, rows = sizes.shape[0] - 1, states.shape[0]
    z = block(pre, at[1], rows, sizes[1])
    if one_hot:  # one_hot(s) W1 is row s of W1
        for j in range(rows):
            first = w_at[0] + states[j] * sizes[1]
            for o in range(sizes[1]):
                z[j, o] = theta[first + o]
    else:
        x = block(inputs, 0, rows, sizes[0])
        for j in range(rows):
            for i in range(sizes[0]):
                x[j, i] = phi[states[j], i]
        matmul_into(x, weights(theta, sizes, w_at, 0), z)
    add_bias(z, theta[b_at[0]:b_at[0] + sizes[1]])
    for k in range(1, n_layers):
        h = block(act, at[k], rows, sizes[k])
        relu_into(z, h)
        z = block(pre, at[k + 1], rows, sizes[k + 1])
        matmul_into(h, weights(theta, sizes, w_at, k), z)
        add_bias(z, theta[b_at[k]:b_at[k] + sizes[k + 1]])
    return z


@jit
def adam_update(theta, grad, m, v, lo, hi, beta1, beta2, step, eps_t):
    """Adam on θ[lo:hi]: m ← β1 m + (1 − β1) g;  v ← β2 v + (1 − β2) g²;  θ ← θ − step · m / (√v + ε).

    A parameter without gradient (a dead ReLU's weights) sees m shrink by β1 per step until it falls
    below the smallest normal number of m's dtype; from there on every load and store of that m
    takes a microcode assist, about a hundred times a normal one, and a few dozen such parameters
    made a training step a third slower. Such an m is set to 0 instead: its step, at most
    lr · 1e-38 / ε, is below half a unit in the last place of any parameter not itself within
    1e-23 of zero, so the parameters come out the same (``tests/test_dqn.py`` checks it).
    """
    tiny = np.finfo(m.dtype).tiny
    # views from lo on: an index from 0 cannot be negative, so numba drops its wrap-around test, which
    # kept the loop from being vectorised (five times slower)
    theta, grad, m, v = theta[lo:hi], grad[lo:hi], m[lo:hi], v[lo:hi]
    for p in range(theta.shape[0]):
        m_p = beta1 * m[p] + (1 - beta1) * grad[p]
        m[p] = m_p if abs(m_p) >= tiny else 0.0
        v[p] = beta2 * v[p] + (1 - beta2) * (grad[p] * grad[p])
        theta[p] -= step * m[p] / (np.sqrt(v[p]) + eps_t)


@jit
def backward(theta, grad, sizes, w_at, b_at, one_hot, states, delta, workspace, touched, touched_rows):
    """The chain rule for the minibatch ``states`` whose dL/d(output) is ``delta`` (written over):
    dL/db_k = Σ_j δ_j, dL/dW_k = relu(z_k)ᵀ δ, δ ← (δ W_kᵀ) ⊙ [z_k > 0], layer by layer from the top,
    into ``grad`` (the layout of θ). The forward pass must have filled ``workspace`` for these states.

    On one-hot states dL/dW1 is kept to the rows of the batch's states, listed in ``touched_rows``
    (``touched`` marks them); returns how many there are (0 otherwise).
    """
    n_layers, batch = sizes.shape[0] - 1, states.shape[0]
    at, inputs, pre, act, ping, pong = workspace
    n_touched = 0
    for k in range(n_layers - 1, -1, -1):
        fan_in, fan_out = sizes[k], sizes[k + 1]
        bias_grad = grad[b_at[k]:b_at[k] + fan_out]  # a view, whose loops vectorise (see adam_update)
        bias_grad[:] = 0
        for j in range(batch):  # dL/db_k = Σ_j δ_j
            for o in range(fan_out):
                bias_grad[o] += delta[j, o]
        if k == 0 and one_hot:  # dL/dW1[s] = Σ of δ over the batch entries with state s
            for j in range(batch):
                row = states[j]
                if touched[row] == 0:
                    touched[row] = 1
                    touched_rows[n_touched] = row
                    n_touched += 1
                    grad[w_at[0] + row * fan_out:w_at[0] + (row + 1) * fan_out] = 0
                grad[w_at[0] + row * fan_out:w_at[0] + (row + 1) * fan_out] += delta[j]
            break
        h = block(inputs, 0, batch, fan_in) if k == 0 else block(act, at[k], batch, fan_in)  # the layer's input
        matmul_tn_into(h, delta, block(grad, w_at[k], fan_in, fan_out))  # dL/dW_k = hᵀ δ
        if k > 0:
            below = block(pre, at[k], batch, fan_in)
            ping, pong = pong, ping  # δ is in one buffer (the caller's, at first), the next δ goes in the other
            back = block(ping, 0, batch, fan_in)
            matmul_nt_into(delta, weights(theta, sizes, w_at, k), back)  # back through W_k ...
            for j in range(batch):  # ... and through the relu
                for i in range(fan_in):
                    if below[j, i] <= 0:
                        back[j, i] = 0
            delta = back
    return n_touched


@jit
def adam_step_sizes(adam_t, lr, beta1, beta2, eps):
    """Count one more Adam step; its step size and ε with the bias corrections m̂ = m/(1−β1ᵗ),
    v̂ = v/(1−β2ᵗ) folded in (the course's power: the same bits on every machine)."""
    adam_t[0] += 1
    t = float(adam_t[0])
    correction = np.sqrt(1 - power(beta2, t)) / (1 - power(beta1, t))
    return lr * correction, eps * np.sqrt(1 - power(beta2, t))


@jit
def regression_steps(theta, grad, m, v, adam_t, sizes, w_at, b_at, inputs, rows, targets, picks, lr, beta1, beta2, eps,
                     workspace):
    """Adam steps on the mean squared error of the network's outputs against ``targets``, one per row of
    ``picks``: step i trains on the minibatch ``rows[picks[i]]`` (inputs ``inputs[rows[…]]``, targets
    ``targets[picks[i]]``). Returns the last minibatch's mean loss, before its step (the world model's fit)."""
    batch, n_out = picks.shape[1], sizes[-1]
    at, scratch, pre, act, ping, _ = workspace
    states = np.empty(batch, dtype=np.int64)
    no_rows = np.zeros(1, dtype=np.int64)
    loss = 0.0
    for i in range(picks.shape[0]):
        for j in range(batch):
            states[j] = rows[picks[i, j]]
        out = forward_batch(theta, sizes, w_at, b_at, inputs, False, states, at, scratch, pre, act)
        delta = block(ping, 0, batch, n_out)
        total = 0.0
        for j in range(batch):  # L = mean over the batch and the outputs of (out − y)²; dL/dout = 2 (out − y) / (batch · n_out)
            for o in range(n_out):
                error = out[j, o] - targets[picks[i, j], o]
                total += error * error
                delta[j, o] = error * (2.0 / (batch * n_out))
        loss = total / (batch * n_out)
        backward(theta, grad, sizes, w_at, b_at, False, states, delta, workspace, no_rows, no_rows)
        step, eps_t = adam_step_sizes(adam_t, lr, beta1, beta2, eps)
        adam_update(theta, grad, m, v, 0, theta.shape[0], beta1, beta2, step, eps_t)
    return loss


@jit
def predict_into(theta, sizes, w_at, b_at, inputs, out):
    """out = the network's outputs for every row of ``inputs``."""
    rows = np.arange(inputs.shape[0])
    at, scratch, pre, act, _, _ = new_workspace(sizes, inputs.shape[0], False, theta[:1])
    out[:] = forward_batch(theta, sizes, w_at, b_at, inputs, False, rows, at, scratch, pre, act)
