"""An evolutionary band loop: sample a band of values, keep the best, contract the band around them.

Each generation samples ``population`` values log-uniformly inside the current band, scores them
(higher is better), keeps the top ``keep`` fraction, and makes the next band span the survivors
(widened by ``margin`` on a log scale so it can still move). The trajectory records every band,
sample, score and survivor.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate, elementary


@dataclass
class BandTrajectory:
    bands: list = field(default_factory=list)      # (low, high) per generation
    samples: list = field(default_factory=list)    # values tried per generation
    scores: list = field(default_factory=list)
    survivors: list = field(default_factory=list)

    @property
    def centre(self) -> np.ndarray:
        """Geometric centre of each generation's band."""
        return np.array([np.sqrt(lo * hi) for lo, hi in self.bands])


def _scores(returned, population: int) -> np.ndarray:
    """``score``'s answer checked: one finite number per value (a NaN would rank as the best)."""
    try:
        scores = np.asarray(returned, dtype=float)
    except (TypeError, ValueError):
        scores = None
    if scores is None or scores.shape != (population,):
        raise ValueError(f"score is invalid: it returned {np.shape(returned) if scores is not None else type(returned)}"
                         f" for {population} values; expected one number per value, shape ({population},)")
    if not np.isfinite(scores).all():
        raise ValueError("score is invalid: it returned NaN or an infinity; expected a finite score for every value")
    return scores


def evolve_band(score, low: float, high: float, population: int = 10, generations: int = 5, keep: float = 0.3,
                margin: float = 0.15, seed: int = 0) -> BandTrajectory:
    """Run the band loop. ``score(values) -> scores`` evaluates an array of values at once."""
    if not callable(score):
        raise ValueError(f"score={score!r} is invalid: expected a function of an array of values")
    low = _validate.real("low", low, low=0.0, low_open=True)
    high = _validate.real("high", high, low=0.0, low_open=True)
    if low >= high:
        raise ValueError(f"low={low!r}, high={high!r} are invalid: expected low < high")
    population = _validate.integer("population", population, low=2, high=100_000)
    generations = _validate.integer("generations", generations, low=1, high=10_000)
    keep = _validate.real("keep", keep, low=0.0, high=1.0, low_open=True)
    margin = _validate.real("margin", margin, low=0.0)
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    out = BandTrajectory()
    for _ in range(generations):
        values = elementary.exp(rng.uniform(elementary.log(low), elementary.log(high), population))
        scores = _scores(score(values), population)
        best = values[np.argsort(scores, kind="stable")[::-1][: max(1, int(round(keep * population)))]]
        out.bands.append((low, high))
        out.samples.append(values)
        out.scores.append(scores)
        out.survivors.append(best)
        span = elementary.log(best.max()) - elementary.log(best.min())
        widen = margin * max(span, elementary.log(high) - elementary.log(low))
        low = float(elementary.exp(elementary.log(best.min()) - widen))
        high = float(elementary.exp(elementary.log(best.max()) + widen))
    return out
