"""Loading a cached kernel without numba's refresh of its registries.

Before numba loads a function from its cache (``numba.core.caching.Cache.load_overload``),
it refreshes its target context. That means importing each of numba's libraries of
implementations (Python's built-in types, the typed containers, ``np.random``, the
polynomials, jitclass and the rest), installing their registries, and refreshing the typing
context the same way. A compile needs all of that, and numba's compiler refreshes both
contexts itself before every compile (``numba.core.compiler.CompilerBase``).

A cached function's machine code needs none of it. To link and run that code, numba needs
two things:

- its code generator, which is built with the target context;
- its runtime (NRT, which allocates the arrays a kernel makes). The refresh starts NRT, and
  the load below starts it instead.

The refresh cost about 0.13 CPU s in every kernel job (docs/performance.md, "Job
start-up"). So :func:`install` changes how the functions of vivnes's own modules are loaded:
they start NRT and load, with no refresh. Every other function is loaded as numba loads it.

A cached function that numba cannot link without the refresh would fail loudly, at its
load: the symbol it lacks is named, and no number is computed. vivnes's kernels are all
nopython code (``njit``), with no object-mode blocks. The tiny and default builds load every
kernel this way, and their result files are byte-identical to those of builds that loaded
with the refresh (``tests/test_kernel_startup.py``, docs/performance.md).
"""
from __future__ import annotations

from numba.core import caching
from numba.core.runtime import nrt

_NUMBAS_LOAD = caching.Cache.load_overload


def is_vivnes_function(py_func) -> bool:
    """Whether ``py_func`` (a cached function's Python function) is defined in vivnes."""
    module = getattr(py_func, "__module__", None) or ""
    return module == "vivnes" or module.startswith("vivnes.")


def load_overload(self, sig, target_context):
    """``Cache.load_overload`` for a function of vivnes: NRT started, and the function loaded
    from the cache (None if it is not there, as numba's load returns), with no refresh.
    Any other function goes to numba's own load."""
    if not is_vivnes_function(getattr(self, "_py_func", None)):
        return _NUMBAS_LOAD(self, sig, target_context)
    nrt.rtsys.initialize(target_context)
    with self._guard_against_spurious_io_errors():
        return self._load_overload(sig, target_context)


def install() -> None:
    """Make every cache load go through :func:`load_overload` (once a process; idempotent)."""
    caching.Cache.load_overload = load_overload


def uninstall() -> None:
    """numba's own load again, for every function (for tests)."""
    caching.Cache.load_overload = _NUMBAS_LOAD


__all__ = ["install", "is_vivnes_function", "load_overload", "uninstall"]
