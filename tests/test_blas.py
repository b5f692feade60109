"""crawlerlib._blas: the one-thread cap on BLAS around the course's small NumPy products."""


from helpers import blas_threads

from crawlerlib._blas import one_blas_thread


def test_inside_the_cap_every_blas_library_has_one_thread_and_afterwards_its_own_number_again():
    before = blas_threads()
    assert before  # NumPy's BLAS at least
    with one_blas_thread():
        assert set(blas_threads()) == {1}
        with one_blas_thread():  # nesting is harmless
            assert set(blas_threads()) == {1}
    assert blas_threads() == before


