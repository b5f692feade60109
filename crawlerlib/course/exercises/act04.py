"""Act 4, The hyperparameter hunt: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, call, exercise, real, show, whole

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


# ---------------------------------------------------------------- 4.2: predict, then look

RATIO_TOLERANCE = 0.25


def _measured_ratios():
    """decay*/B at 50k and at 120k steps from the act's scaling sweeps (the evidence the page reads), and the
    range of the 120k ratio over resamples of the seeds (5th to 95th percentile of 500 bootstrap winners): on
    a grid of fractions of the budget, the winner at 120k moves by a grid step from one seed set to another."""
    from ...hpo import SweepResult, bootstrap_winners
    from ..evidence import load

    data = load("act4_scaling")
    fractions = np.asarray(data["fractions"], dtype=float)
    ratios = {}
    for B in (50_000, 120_000):
        means = np.mean(np.array(data[str(B)]["mean_v"]), axis=1)
        ratios[B] = float(fractions[int(np.argmax(means))])
    v = np.array(data["120000"]["mean_v"])  # (fractions, seeds)
    no_value = np.full(v.shape, np.nan)
    sweep = SweepResult([dict(eps_decay=f) for f in fractions], np.arange(v.shape[1]), np.array(data["120000"]["max_v"]),
                        v, no_value, no_value)
    winners = fractions[bootstrap_winners(sweep, "mean_v", n_boot=500, seed=0)]
    return ratios[50_000], ratios[120_000], tuple(float(q) for q in np.quantile(winners, [0.05, 0.95]))


@exercise("4.2", "predict the optimal decay at 120,000 steps", signature="predicted_ratio()",
          hint="Look at where the 50,000-step optimum sits, and ask what it is for: a number of exploration steps the "
               "task needs, or a share of the run? If the first, what share of 120,000 steps is it?")
def predicted_ratio(answer):
    got = real(call(answer), "decay*/B, a ratio (e.g. 0.5 for half the budget)")
    if got <= 0:
        return False, f"decay*/B is a positive ratio (the optimal decay over the budget); you returned {got:g}"
    if got > 1_000:
        return False, f"you returned {got:,.0f}, a decay in steps: return it as a share of the budget (divide by 120,000)"
    at_50k, at_120k, (low, high) = _measured_ratios()
    seed_range = f", {low:.2f}–{high:.2f} over resamples of the seeds" if high > low else ""
    off_measured = max(low - got, 0.0, got - high)  # distance from the 120k optimum's seed range
    # the proportional law is the mistake to name whenever the seeds tell it apart (the 50k ratio lies outside the
    # 120k range) and the prediction sits nearer the 50k ratio than the 120k range: a tolerance wide enough to reach
    # from the range to the 50k ratio must not let that mistake pass
    proportional = not low <= at_50k <= high and abs(got - at_50k) < off_measured
    if off_measured <= RATIO_TOLERANCE and not proportional:
        return True, (f"you predicted {got:.2f}, measured {at_120k:.2f}{seed_range} (at 50,000 steps: {at_50k:.2f}): the "
                      "optimal decay barely moves with the budget, so its share of the budget falls")
    if abs(got - at_50k) <= RATIO_TOLERANCE:
        return False, (f"you predicted {got:.2f}, about the 50,000-step ratio ({at_50k:.2f}): that is the proportional law "
                       f"decay* = k·B. Measured at 120,000: {at_120k:.2f}. The optimum is a number of exploration steps "
                       "that barely changes with the budget, so as the budget grows its share falls")
    return False, f"you predicted {got:.2f}, measured {at_120k:.2f} (at 50,000 steps {at_50k:.2f})"


EXERCISES = (best_decay, predicted_ratio)
