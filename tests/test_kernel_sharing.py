"""The compile jobs compile each shared helper once, in one specialisation.

numba compiles a ``cache=True`` function once per signature and keeps each in its cache's
index; a helper that two kernels call with the same types is compiled by the first job
and loaded by the next (the translational absorbers' compile job runs after the paper's
and loads the block helpers it compiled).  A helper that is numba-inlined
(``inline="always"``) instead is typed again in every kernel that calls it, and one called
with a literal argument in one kernel and an int64 in another is compiled twice.  This
reads the index of the checkout's cache, refreshed at the session's start
(tests/conftest.py) and filled by the compile jobs' calls (:func:`wfhelp.compile_here`).
"""
from __future__ import annotations

import pytest
from wfhelp import compile_here

from vivnes.numerics import integrate, summary

#: the block helpers of the RK4 kernels: rare paths, each its own compiled function, the
#: same types in the paper's kernel and the translational absorbers'
BLOCK_HELPERS = ("_load_block", "_stop_blown", "_record", "_renormalise", "_add_peaks", "_store_block")


def _cached_signatures(dispatcher) -> list:
    """The argument types of every specialisation of ``dispatcher`` in numba's cache."""
    return [key[0] for key in dispatcher._cache._cache_file._load_index()]


@pytest.mark.slow  # from an empty cache, compile_here compiles every kernel (as the quick loop never does)
def test_each_shared_helper_is_compiled_once_for_every_kernel():
    compile_here()  # every kernel of the three compile jobs, compiled or loaded
    for name in BLOCK_HELPERS:
        sigs = _cached_signatures(getattr(integrate, name))
        assert len(sigs) == 1, f"integrate.{name}: {len(sigs)} specialisations in the cache: {sigs}"
    # the RK4 kernels' lanes and DOP853's lane 0 are the same int64, not a literal 0
    sigs = _cached_signatures(summary.add_peak)
    assert len(sigs) == 1, f"summary.add_peak: {len(sigs)} specialisations in the cache: {sigs}"
