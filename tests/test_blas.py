"""crawlerlib._blas: the one-thread cap on BLAS around the course's small NumPy products."""

from contextlib import nullcontext

import numpy as np
from helpers import blas_threads

from crawlerlib import CrawlerMDP, seeds
from crawlerlib._blas import one_blas_thread
from crawlerlib.agents import world_model


def test_inside_the_cap_every_blas_library_has_one_thread_and_afterwards_its_own_number_again():
    before = blas_threads()
    assert before  # NumPy's BLAS at least
    with one_blas_thread():
        assert set(blas_threads()) == {1}
        with one_blas_thread():  # nesting is harmless
            assert set(blas_threads()) == {1}
    assert blas_threads() == before


def test_the_world_models_products_run_on_one_thread_and_give_what_they_give_without_the_cap(monkeypatch):
    mdp, pop = CrawlerMDP(6, 7), seeds(2)
    pairs = np.tile(np.arange(mdp.n_states * mdp.n_actions)[None, :40], (2, 1))
    seen = []
    forward = world_model.MLP.forward

    def recording_forward(self, x):
        seen.append(blas_threads())
        return forward(self, x)

    def fitted(cap):
        m = world_model.WorldModel(mdp, pop)
        targets = m.targets(pairs, mdp.T.ravel()[pairs], mdp.R.ravel()[pairs])
        if not cap:
            monkeypatch.setattr(world_model, "one_blas_thread", nullcontext)
        m.fit(pairs, targets, np.array([40, 40]), 5, 8, [np.random.default_rng(k) for k in range(2)])
        monkeypatch.setattr(world_model, "one_blas_thread", one_blas_thread)
        return m.predict()

    monkeypatch.setattr(world_model.MLP, "forward", recording_forward)
    capped = fitted(cap=True)
    assert seen and all(set(threads) == {1} for threads in seen)
    assert np.array_equal(capped, fitted(cap=False))
