"""A max-priority queue of (state, action) pairs for prioritized sweeping, in numba.

Lazy deletion: raising a pair's priority pushes a new entry and records the priority in
``queued[pair]``; a popped entry whose priority no longer matches ``queued`` is stale and
skipped. The heap lives in preallocated arrays; when it fills up it is rebuilt from ``queued``.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit


@jit
def _sift_up(prio, item, i):
    """Move entry ``i`` of the max-heap (``prio`` keys, ``item`` payloads) up until its parent is not smaller."""
    while i > 0:
        parent = (i - 1) // 2
        if prio[parent] >= prio[i]:
            break
        prio[parent], prio[i] = prio[i], prio[parent]
        item[parent], item[i] = item[i], item[parent]
        i = parent


@jit
def _sift_down(prio, item, size, i):
    """Move entry ``i`` of the max-heap of ``size`` entries down until neither child is larger."""
    while True:
        left, right, top = 2 * i + 1, 2 * i + 2, i
        if left < size and prio[left] > prio[top]:
            top = left
        if right < size and prio[right] > prio[top]:
            top = right
        if top == i:
            return
        prio[top], prio[i] = prio[i], prio[top]
        item[top], item[i] = item[i], item[top]
        i = top


@jit
def push(prio, item, size, queued, pair, priority):
    """Queue ``pair`` at ``priority`` if that raises its priority; returns the new size."""
    if priority <= queued[pair]:
        return size
    if size == prio.shape[0]:  # full: keep only the live entries
        size = 0
        for p in range(queued.shape[0]):
            if queued[p] > 0.0:
                prio[size], item[size] = queued[p], p
                size += 1
        for i in range(size // 2 - 1, -1, -1):
            _sift_down(prio, item, size, i)
    queued[pair] = priority
    prio[size], item[size] = priority, pair
    _sift_up(prio, item, size)
    return size + 1


@jit
def pop(prio, item, size, queued):
    """Remove the highest-priority live pair: returns (pair, new size), pair = −1 if empty."""
    while size > 0:
        priority, pair = prio[0], item[0]
        size -= 1
        prio[0], item[0] = prio[size], item[size]
        _sift_down(prio, item, size, 0)
        if queued[pair] == priority:
            queued[pair] = 0.0
            return pair, size
    return -1, 0


def new_heap(n_pairs: int):
    """Arrays (priorities, items, queued) for a heap over ``n_pairs`` pairs."""
    capacity = 4 * n_pairs + 16
    return np.zeros(capacity), np.zeros(capacity, dtype=np.int64), np.zeros(n_pairs)
