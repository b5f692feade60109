"""One BLAS thread for the small matrix products of the course's NumPy loops.

OpenBLAS spreads a product over every core. At the sizes the course multiplies (a Gaussian process
of a few dozen points, MLPs 32 to 64 units wide, batches of 128) its threads spend longer waking up
and waiting for one another than multiplying, and afterwards they spin on the cores that the jitted
runs need. Measured on the course's 2-core machine: act 5's searches 22 % and appendix A3 14 % faster
on one thread. The number of threads changes no number the course computes (the searches' hashes
and every figure are the same).

``threadpoolctl`` is the standard way to set this from inside a program; looking up the loaded
libraries costs milliseconds, so it is done once, on first use.
"""

from __future__ import annotations

from functools import cache


@cache
def _controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def one_blas_thread():
    """A context manager inside which every loaded BLAS library runs on one thread."""
    return _controller().limit(limits=1, user_api="blas")
