"""The vendored DOP853 tableau is scipy's, to the bit (read from scipy's own file)."""
import importlib.util
import os

import numpy as np
import pytest

from vivnes.numerics import dop853_coefficients as ours
TABLES = ("C", "A", "B", "E3", "E5", "D")
SIZES = ("N_STAGES", "N_STAGES_EXTENDED", "INTERPOLATOR_POWER")


def scipy_file_module():
    """scipy's ``integrate/_ivp/dop853_coefficients.py``, executed from its file."""
    root = os.path.dirname(importlib.util.find_spec("scipy").origin)
    path = os.path.join(root, "integrate", "_ivp", "dop853_coefficients.py")
    if not os.path.isfile(path):
        pytest.fail(f"scipy has moved its DOP853 tableau ({path} is gone): find it and compare again")
    spec = importlib.util.spec_from_file_location("_scipy_dop853_coefficients", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", TABLES)
def test_every_table_is_scipys_to_the_bit(name):
    theirs = getattr(scipy_file_module(), name)
    mine = getattr(ours, name)
    assert mine.dtype == theirs.dtype == np.float64 and mine.shape == theirs.shape
    # the bit patterns, not ==: -0.0 against 0.0 would pass ==
    np.testing.assert_array_equal(mine.view(np.uint64), theirs.view(np.uint64))


def test_sizes_are_scipys():
    theirs = scipy_file_module()
    assert [getattr(ours, n) for n in SIZES] == [getattr(theirs, n) for n in SIZES] == [12, 16, 7]


def test_the_integrator_uses_the_vendored_tables():
    from vivnes.numerics import dop853
    assert dop853._dc is ours
    np.testing.assert_array_equal(dop853._A, ours.A)
    np.testing.assert_array_equal(dop853._D, ours.D)


def test_the_check_can_fail():
    """One bit off in one coefficient is seen."""
    theirs = scipy_file_module().A.copy()
    theirs.view(np.uint64)[4, 2] ^= 1
    with pytest.raises(AssertionError):
        np.testing.assert_array_equal(ours.A.view(np.uint64), theirs.view(np.uint64))
