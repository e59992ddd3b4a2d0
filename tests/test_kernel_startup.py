"""A job that runs a kernel starts with what that kernel needs: loading one cached kernel
loads only that kernel, and no ``scipy.linalg`` (numba's BLAS check, about 0.2 s of CPU a
job, answered by :func:`vivnes.jit.target.import_array_library_without_scipy`).  The plot,
table and Markdown jobs, which run none, are tests/test_startup.py's."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
COMPILED = [REPO / "src" / "vivnes" / d for d in ("jit", "model", "numerics")]

_RUN = """
import json, sys
import numba
from vivnes.model.params import Parameters
from vivnes.numerics.integrate import simulate

simulate(Parameters(tau_end=2.0, tau_permanent=1.0))
kernels = sorted(
    f"{name}.{attr}" for name, module in list(sys.modules.items()) if name.startswith("vivnes.")
    for attr, obj in vars(module).items()
    if isinstance(obj, numba.core.registry.CPUDispatcher) and obj.signatures)
print(json.dumps({"kernels": kernels, "scipy.linalg": "scipy.linalg" in sys.modules}))
"""


@pytest.mark.slow  # a fresh interpreter, seconds on its own (README: the quick loop)
def test_a_kernel_job_loads_its_own_kernel_and_not_scipy_linalg():
    from vivnes.model.params import Parameters
    from vivnes.numerics.integrate import simulate

    simulate(Parameters(tau_end=2.0, tau_permanent=1.0))  # in this checkout's cache, as after a compile job
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    out = subprocess.run([sys.executable, "-c", _RUN], env=env, capture_output=True, text=True, check=True)
    seen = json.loads(out.stdout.strip().splitlines()[-1])
    # loaded from the cache: the one kernel it ran, none of the functions it calls compiled here
    assert seen["kernels"] == ["vivnes.numerics.integrate._integrate_blocks"]
    assert not seen["scipy.linalg"]


def test_numbas_blas_check_is_answered_without_scipy_and_its_matrix_check_kept():
    import numba.np.arraymath
    import numba.np.linalg

    import vivnes.jit.target  # noqa: F401

    assert numba.np.arraymath._HAVE_BLAS is False  # np.correlate, np.convolve: numba's own loop
    assert numba.np.linalg.ensure_blas.__module__ == "numba.np.linalg"  # np.dot, np.linalg: numba's check


def test_no_kernel_calls_what_runs_without_blas():
    """numba's ``np.correlate`` and ``np.convolve`` run without BLAS in vivnes's processes
    (:func:`vivnes.jit.target.import_array_library_without_scipy`): a kernel that called them
    would sum in another order than in a process where numba had found BLAS."""
    calls = re.compile(r"\b(?:correlate|convolve)\(")
    found = [f"{p.relative_to(REPO)}:{n}" for d in COMPILED for p in sorted(d.glob("*.py"))
             for n, line in enumerate(p.read_text().splitlines(), 1) if calls.search(line)]
    assert found == []
