"""A job that runs a kernel starts with what that kernel needs: loading one cached kernel
loads only that kernel, without numba's refresh of its registries and its array library
(:mod:`vivnes.jit.startup`); where numba does refresh them (a compile), no ``scipy.linalg``
(numba's BLAS check, answered by :func:`vivnes.jit.startup.import_array_library_without_scipy`).
The plot, table and Markdown jobs, which run none, are tests/test_startup.py's."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
COMPILED = [REPO / "src" / "vivnes" / d for d in ("jit", "model", "numerics")]


def fresh(code: str, *argv: str, **env: str) -> dict:
    """The JSON a fresh interpreter prints last, running ``code`` with ``argv``, this
    checkout's library first on its path and ``env`` added to its environment."""
    out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(REPO / "src"), **env})
    return json.loads(out.stdout.strip().splitlines()[-1])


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
    seen = fresh(_RUN)
    # loaded from the cache: the one kernel it ran, none of the functions it calls compiled here
    assert seen["kernels"] == ["vivnes.numerics.integrate._integrate_blocks"]
    assert not seen["scipy.linalg"]


_COMPILE = """
import json, sys
import vivnes.jit.target
from numba import njit

@njit
def plus_one(x):
    return x + 1.0

plus_one(1.0)  # a compile: numba refreshes its registries, its array library imported
import numba.np.arraymath, numba.np.linalg
print(json.dumps({"blas": numba.np.arraymath._HAVE_BLAS, "scipy.linalg": "scipy.linalg" in sys.modules,
                  "check": numba.np.linalg.ensure_blas.__module__}))
"""


@pytest.mark.slow  # a fresh interpreter and a compile
def test_numbas_blas_check_is_answered_without_scipy_and_its_matrix_check_kept():
    seen = fresh(_COMPILE)
    assert seen["blas"] is False  # np.correlate, np.convolve: numba's own loop
    assert not seen["scipy.linalg"]
    assert seen["check"] == "numba.np.linalg"  # np.dot, np.linalg: numba's check


def test_no_kernel_calls_what_runs_without_blas():
    """numba's ``np.correlate`` and ``np.convolve`` run without BLAS in vivnes's processes
    (:func:`vivnes.jit.startup.import_array_library_without_scipy`): a kernel that called them
    would sum in another order than in a process where numba had found BLAS."""
    calls = re.compile(r"\b(?:correlate|convolve)\(")
    found = [f"{p.relative_to(REPO)}:{n}" for d in COMPILED for p in sorted(d.glob("*.py"))
             for n, line in enumerate(p.read_text().splitlines(), 1) if calls.search(line)]
    assert found == []


#: Counts numba's refreshes of its target context (each also refreshes the typing context).
_COUNT_REFRESHES = """
import json, sys
from numba.core import base
refreshes = []
_refresh = base.BaseContext.refresh
def counted(self):
    refreshes.append(type(self).__name__)
    return _refresh(self)
base.BaseContext.refresh = counted
"""

_LOAD = _COUNT_REFRESHES + """
import vivnes.jit.target  # installs vivnes's load
from vivnes.jit import startup
if sys.argv[1] == "numba":
    startup.uninstall()  # numba's own load, its refresh included
from vivnes.bench import run_peer
from vivnes.model.params import Parameters
from vivnes.numerics.integrate import _integrate_blocks, simulate

p = Parameters(tau_end=20.0, tau_permanent=10.0)
r = simulate([p, p.replace(m_r=0.02)])
peer = run_peer([p, p.replace(m_r=0.02)])  # a parallel=True kernel: numba's threads
print(json.dumps({"refreshes": refreshes, "arraymath": "numba.np.arraymath" in sys.modules,
                  "hits": sum(_integrate_blocks.stats.cache_hits.values()),
                  "misses": sum(_integrate_blocks.stats.cache_misses.values()),
                  "A": r.A.tobytes().hex(), "peaks": r.peaks.tobytes().hex(), "peer": peer.tobytes().hex()}))
"""


@pytest.mark.slow  # fresh interpreters, seconds on their own (README: the quick loop)
def test_a_cached_kernel_loads_without_numbas_refresh_and_gives_the_same_numbers():
    from vivnes.bench import run_peer
    from vivnes.model.params import Parameters
    from vivnes.numerics.integrate import simulate

    p = Parameters(tau_end=20.0, tau_permanent=10.0)
    here = simulate([p, p.replace(m_r=0.02)])  # compiled or loaded in this process
    run_peer([p, p.replace(m_r=0.02)])  # and the peer kernel, in the cache for the children
    ours, numbas = fresh(_LOAD, "vivnes"), fresh(_LOAD, "numba")
    for seen in ours, numbas:
        assert (seen["hits"], seen["misses"]) == (1, 0)  # loaded from the cache, not compiled
    assert ours["refreshes"] == [] and not ours["arraymath"]
    assert numbas["refreshes"] and numbas["arraymath"]  # numba's own load refreshes
    assert (ours["A"], ours["peaks"]) == (here.A.tobytes().hex(), here.peaks.tobytes().hex())
    assert [ours[k] for k in ("A", "peaks", "peer")] == [numbas[k] for k in ("A", "peaks", "peer")]


_OTHERS = _COUNT_REFRESHES + """
sys.path.insert(0, sys.argv[1])
import vivnes.jit.target  # installs vivnes's load
import plus_one

print(json.dumps({"value": plus_one.plus_one(1.0), "refreshes": len(refreshes),
                  "hits": sum(plus_one.plus_one.stats.cache_hits.values())}))
"""


@pytest.mark.slow  # two fresh interpreters and a compile
def test_a_cached_function_of_another_package_is_loaded_as_numba_loads_it(tmp_path):
    (tmp_path / "plus_one.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef plus_one(x):\n    return x + 1.0\n")
    first, second = (fresh(_OTHERS, str(tmp_path), NUMBA_CACHE_DIR=str(tmp_path / "cache")) for _ in range(2))
    assert first["value"] == second["value"] == 2.0
    assert first["hits"] == 0 and second["hits"] == 1
    assert second["refreshes"] >= 1  # numba's own load, its refresh included


def test_the_load_of_vivnes_functions_alone_is_changed():
    from numba.core import caching, cpu

    from vivnes.jit import startup
    from vivnes.numerics import integrate

    # installed by vivnes.jit.target
    assert caching.Cache.load_overload is startup.load_overload
    assert cpu.CPUContext.load_additional_registries is startup.load_additional_registries
    assert startup.is_vivnes_function(integrate._integrate_blocks.py_func)
    assert not startup.is_vivnes_function(json.dumps)
    assert not startup.is_vivnes_function(None)

    def named(module):
        def f():
            pass

        f.__module__ = module
        return f

    assert startup.is_vivnes_function(named("vivnes"))
    assert not startup.is_vivnes_function(named("vivnesx.kernels"))
    assert not startup.is_vivnes_function(named("__main__"))
