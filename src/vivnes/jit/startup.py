"""What numba does as a kernel job starts, cut to what the job needs.

**Its registries.** Before numba compiles a function, or loads one from its cache
(``numba.core.caching.Cache.load_overload``), it refreshes its target context. That means
importing each of numba's libraries of implementations (Python's built-in types, the typed
containers, the array library, ``np.random``, the polynomials, jitclass and the rest),
installing their registries, and refreshing the typing context the same way. A compile needs
all of that, and numba's compiler refreshes both contexts itself before every compile
(``numba.core.compiler.CompilerBase``).

A cached function's machine code needs little of it. To link and run that code, numba needs:

- its code generator, built with the target context, and the symbols of numba's C helpers,
  added as the context is built (``numba.core.base``);
- its runtime (NRT, which allocates the arrays a kernel makes), which the refresh starts and
  :func:`load_overload` starts instead;
- the symbols of Python's hash secrets, which numba's hashing module adds as it is imported
  (code that hashes a string refers to them); :func:`load_overload` imports that module
  (about 0.02 s): of the modules the refresh imports, the only one that adds symbols as it is
  imported;
- for a ``parallel=True`` kernel, its threading layer, which the cached code's own reload step
  starts (``reload_init``), as in numba's load.

So :func:`install` loads the functions of vivnes's own modules that way, with no refresh;
every other package's functions are loaded as numba loads them. A kernel job that loads its
kernels from the cache thus imports neither numba's libraries of implementations nor its
array library: the tiny build's ``map_chunk`` job takes 0.95 CPU s instead of 1.13
(docs/performance.md, "Job start-up"). Were a load to lack a symbol that a skipped import
adds, LLVM would end the process at the link, naming the symbol, before any number is
computed. vivnes's kernels are all nopython code (``njit``), with no object-mode blocks,
and numba extensions installed as packages are not loaded for them. The default build loads
every kernel this way, and its result files are byte-identical to those of a build that
loaded with the refresh (docs/performance.md).

**Its BLAS check.** When the refresh does run (a compile, or another package's load), numba's
array library is imported through :func:`import_array_library_without_scipy`, which answers
the library's BLAS check without importing scipy.
"""
from __future__ import annotations

import sys

from numba.core import caching, cpu
from numba.core.runtime import nrt

_numba_load_overload = caching.Cache.load_overload
_numba_load_additional_registries = cpu.CPUContext.load_additional_registries


def _no_blas() -> None:
    raise ImportError("vivnes.jit.startup: numba's np.correlate and np.convolve without BLAS")


def import_array_library_without_scipy() -> None:
    """Import numba's array library (``numba.np.arraymath``) with its BLAS check answered
    "no BLAS", so that no kernel job imports ``scipy.linalg``.

    numba imports that library when it refreshes its registries (at a process's first
    compile), and the library checks once, as it is imported, whether BLAS is there, by
    importing ``scipy.linalg.cython_blas``: ``scipy.linalg`` and ``numpy.f2py``, about 0.2 s
    of CPU.  Its answer is used only by numba's ``np.correlate`` and ``np.convolve``, whose
    inner product is then numba's own loop instead of BLAS's dot; vivnes's kernels call
    neither.  ``np.dot``, ``np.vdot``, matrix products and ``np.linalg`` check BLAS
    themselves when a kernel that calls them is typed (importing scipy then), and are not
    changed.  If numba's array library was imported before, its check has run already and
    stands; a numba without ``numba.np.linalg.ensure_blas`` runs its own check
    (``tests/test_kernel_startup.py`` says so)."""
    if "numba.np.arraymath" in sys.modules:
        return
    from numba.np import linalg

    check = getattr(linalg, "ensure_blas", None)
    if check is None:
        return
    linalg.ensure_blas = _no_blas  # what the array library binds and calls as it is imported
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        linalg.ensure_blas = check  # np.dot, np.linalg and the rest keep numba's own check


def is_vivnes_function(py_func) -> bool:
    """Whether ``py_func`` (a cached function's Python function) is defined in vivnes."""
    module = getattr(py_func, "__module__", None) or ""
    return module == "vivnes" or module.startswith("vivnes.")


def load_overload(self, sig, target_context):
    """``Cache.load_overload`` for a function of vivnes: NRT started, the hash secrets'
    symbols added, and the function loaded from the cache (None if it is not there, as
    numba's load returns), with no refresh.  Any other function goes to numba's own load."""
    if not is_vivnes_function(getattr(self, "_py_func", None)):
        return _numba_load_overload(self, sig, target_context)
    nrt.rtsys.initialize(target_context)
    import numba.cpython.hashing  # noqa: F401  (adds the hash secrets' symbols)

    with self._guard_against_spurious_io_errors():
        return self._load_overload(sig, target_context)


def load_additional_registries(self):
    """``CPUContext.load_additional_registries`` (the refresh's import of numba's
    implementations), with numba's array library imported first by
    :func:`import_array_library_without_scipy`."""
    import_array_library_without_scipy()
    return _numba_load_additional_registries(self)


#: The private parts of numba's cache that :func:`load_overload` calls (as in numba 0.68).
_CACHE_PARTS = ("_load_overload", "_guard_against_spurious_io_errors")


def install() -> None:
    """Put :func:`load_overload` and :func:`load_additional_registries` in numba's place
    (``vivnes.jit.target`` calls it as it is imported; calling it again changes nothing).  A
    numba whose cache lacks the parts :func:`load_overload` calls keeps its own load."""
    if all(hasattr(caching.Cache, part) for part in _CACHE_PARTS):
        caching.Cache.load_overload = load_overload
    cpu.CPUContext.load_additional_registries = load_additional_registries


def uninstall() -> None:
    """numba's own load and refresh again (for tests)."""
    caching.Cache.load_overload = _numba_load_overload
    cpu.CPUContext.load_additional_registries = _numba_load_additional_registries


__all__ = ["import_array_library_without_scipy", "install", "is_vivnes_function",
           "load_additional_registries", "load_overload", "uninstall"]
