"""Act 4, The hyperparameter hunt: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, call, exercise, show, whole

#: decay × seed scores where the rules a student might use all pick different decays: the seed-averaged
#: best (15,000), the luckiest single run (100,000), the best median (30,000), the best seed column
#: averaged over configurations (5,000) and the worst average (2,000)
SWEEP_DECAYS = [2_000, 5_000, 15_000, 30_000, 60_000, 100_000]
SWEEP_SCORES = np.array([[0.01, 0.02, 0.01, 0.02, 0.00],
                         [0.05, 0.80, 0.02, 0.03, 0.04],
                         [0.30, 0.35, 0.32, 0.36, 0.31],   # the best on average
                         [0.10, 0.36, 0.37, 0.38, 0.05],   # the best median
                         [0.20, 0.25, 0.22, 0.30, 0.28],
                         [0.00, 0.00, 0.00, 0.00, 0.99]])  # one lucky seed


@exercise("4.1", "a seed-averaged optimum", signature="best_decay(decays, scores)", answer_in=("hpo.best_config",),
          forms=("decays[np.argmax(scores.mean(axis=1))]", "decays[np.argmax(np.mean(scores, axis=1))]"),
          hint="Each row of scores is one configuration tried on several seeds. Summarise each row by one number, "
               "its average, before you compare the configurations.")
def best_decay(answer):
    decays, scores = SWEEP_DECAYS, SWEEP_SCORES
    truth = decays[int(np.argmax(scores.mean(axis=1)))]
    got = call(answer, list(decays), scores.copy())
    if isinstance(got, (float, np.floating)) and not float(got).is_integer():
        raise Wrong(f"you returned {show(got)}, a score; return the decay whose average score is best")
    got = whole(got, "a decay (an int)")
    if got == truth:
        return True, f"the seed-averaged optimum is decay {truth:,}: the lucky single run at 100,000 does not fool it"
    named = {decays[int(np.argmax(scores.max(axis=1)))]:
             "you picked the configuration of the single best run: average over seeds first, then take the argmax",
             decays[int(np.argmax(np.median(scores, axis=1)))]:
             "you took the best median; the exercise asks for the best mean over seeds",
             decays[int(np.argmax(scores.mean(axis=0)))]:
             "you averaged over the configurations (axis=0), one mean per seed; average each configuration over its "
             "seeds (axis=1), one mean per decay",
             decays[int(np.argmin(scores.mean(axis=1)))]: "that is the worst average: take the largest mean, not the smallest"}
    if got in named:
        return False, named[got]
    if got in range(len(decays)):
        return False, f"you returned an index ({got}); return the decay itself, decays[{got}] = {decays[got]:,}"
    return False, f"expected decay {truth:,}, got {got!r}"


EXERCISES = (best_decay,)
