"""Small hand-made models shared by the tests."""

import numpy as np


class TinyMDP:
    """A hand-made deterministic MDP given by its tables."""

    def __init__(self, T, R, start=0):
        self.T = np.asarray(T, dtype=np.int64)
        self.R = np.asarray(R, dtype=np.float64)
        self.start = start
        self.n_states, self.n_actions = self.T.shape
