"""Act 4, The hyperparameter hunt: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, exercise

#: decay × seed scores where the luckiest single run and the best average disagree
SWEEP_DECAYS = [5_000, 15_000, 30_000, 60_000]
SWEEP_SCORES = np.array([[0.01, 0.02, 0.01, 0.02, 0.00],
                         [0.05, 0.80, 0.02, 0.03, 0.04],   # one lucky seed
                         [0.30, 0.35, 0.32, 0.36, 0.31],   # the best on average
                         [0.20, 0.25, 0.22, 0.30, 0.28]])


@exercise("4.1", "a seed-averaged optimum",
          hint="Average each row (one configuration) over its seeds, then take the configuration with the best mean.")
def best_decay(answer):
    truth = SWEEP_DECAYS[int(np.argmax(SWEEP_SCORES.mean(axis=1)))]
    got = call(answer, list(SWEEP_DECAYS), SWEEP_SCORES.copy())
    if got == truth:
        return True, f"the seed-averaged optimum is decay {truth:,}: the lucky single run at 15,000 does not fool it"
    if got == SWEEP_DECAYS[int(np.argmax(SWEEP_SCORES.max(axis=1)))]:
        return False, "you picked the configuration of the single best run: average over seeds first, then take the argmax"
    if got in range(len(SWEEP_DECAYS)):
        return False, f"you returned an index ({got}); return the decay itself"
    return False, f"expected decay {truth:,}, got {got!r}"


EXERCISES = (best_decay,)
