"""numba's cache of the compiled kernels: compile them once, and keep the cache current.

numba checks a cached kernel against the source file of the module that defines it,
not against the modules it inlines: the RK4 kernels inline ``model.equations.eom_nes``, so
after an edit of ``model/equations.py`` alone they would load stale machine code.  :func:`refresh_cache`
therefore keeps a digest of every source file of the package beside the cache and
clears the cache when the digest changes; the workflow's compile jobs call it before
compiling (they rerun whenever a source they import changes).  Each job refreshes only
its own modules (the RK4 kernels: every module but :data:`REFERENCE_MODULES`; the
reference kernels: those), with a digest stamp of its own, so that the two compile side
by side: neither clears the other's modules (the reference job also writes the cache of
the small :mod:`vivnes.model.equations` and :mod:`vivnes.numerics.summary` functions it calls, which the RK4
kernels call too; if the RK4 job clears those, they are compiled again on first use,
nothing stale is ever loaded).  Code that loads kernels outside the workflow after such an
edit should call it too, or delete ``src/vivnes/__pycache__``.  With ``NUMBA_CACHE_DIR``
set numba keeps the cache there, and the stamps go beside it (a read-only ``src`` then
works); a stamp that cannot be written is one line naming it.

A cache that cannot be loaded (a damaged index or data file: numba raises
``UnpicklingError`` or the like while reading it) heals in the compile jobs:
:func:`compile_healing` clears the cache and compiles again, and says so in the log.
"""
from __future__ import annotations

import glob
import logging
import os
from typing import Callable, Sequence

from vivnes.io.logs import JobError
from vivnes.io.sources import PACKAGE, sources_digest

STAMP = "vivnes-sources.sha256"  # the digest the cache was built from, beside the cache
#: the reference kernels' modules (their own compile job)
REFERENCE_MODULES = ("dop853", "jacobian", "lyapunov")


def _package_dirs() -> list[str]:
    """The package's directory and those of its subpackages."""
    inits = glob.glob(os.path.join(PACKAGE, "*", "__init__.py"))
    return [PACKAGE, *sorted(os.path.dirname(p) for p in inits)]


def _user_cache_dir(directory: str = PACKAGE) -> str | None:
    """Where numba keeps the cache of the modules in ``directory`` (default: the package's
    own) under ``NUMBA_CACHE_DIR`` (its first choice when set), or None when it is not set."""
    import numba
    from numba.core.caching import UserProvidedCacheLocator

    if not numba.config.CACHE_DIR:
        return None
    sub = UserProvidedCacheLocator.get_suitable_cache_subpath(os.path.join(directory, "__init__.py"))
    return os.path.join(numba.config.CACHE_DIR, sub)


def _cache_dirs() -> list[str]:
    """Where numba keeps the package's kernels: each subpackage's ``__pycache__``, or, with
    ``NUMBA_CACHE_DIR``, its mirror of the source tree (the package's directory and those below)."""
    import numba

    dirs = sorted(glob.glob(os.path.join(PACKAGE, "**", "__pycache__"), recursive=True))
    if numba.config.CACHE_DIR:  # NUMBA_CACHE_DIR: numba's own subdirectories, or a mirror of the tree
        dirs += [_user_cache_dir(d) for d in _package_dirs()]
        for top in glob.glob(os.path.join(numba.config.CACHE_DIR, "**", "vivnes"), recursive=True):
            dirs += [top, *sorted(d for d in glob.glob(os.path.join(top, "**"), recursive=True)
                                  if os.path.isdir(d) and d != top + os.sep)]
    return dirs


def clear_cache(modules: Sequence[str] | None = None, exclude: Sequence[str] = ()) -> int:
    """Delete the cached machine code of the package's modules (all, or the named ones,
    e.g. ``["dop853", "lyapunov"]``), but those of ``exclude``; returns the number of
    files removed."""
    removed = 0
    for d in _cache_dirs():
        for name in modules or ["*"]:
            for f in glob.glob(os.path.join(d, f"{name}.*.nb[ic]")):
                if os.path.basename(f).split(".", 1)[0] in exclude:
                    continue
                os.remove(f)
                removed += 1
    return removed


def _stamp(modules: Sequence[str] | None, exclude: Sequence[str]) -> str:
    """The digest stamp of one group of modules (one per compile job)."""
    group = "all" if modules is None else "+".join(sorted(modules))
    if exclude:
        group += "-except-" + "+".join(sorted(exclude))
    name = STAMP if group == "all" else STAMP.replace(".sha256", f".{group}.sha256")
    return os.path.join(_user_cache_dir() or os.path.join(PACKAGE, "__pycache__"), name)


def refresh_cache(modules: Sequence[str] | None = None, exclude: Sequence[str] = ()) -> int:
    """Clear the cache of ``modules`` (all if None) but ``exclude``, unless that group was
    built from the current sources (the digest stored beside it, one stamp per group);
    returns the number of files removed."""
    digest = sources_digest()
    stamp = _stamp(modules, exclude)
    try:
        with open(stamp) as f:
            if f.read().strip() == digest:
                return 0
    except OSError:  # no stamp yet, or none can be there (written below, or refused in one line)
        pass
    removed = clear_cache(modules, exclude)
    try:
        os.makedirs(os.path.dirname(stamp), exist_ok=True)
        with open(stamp, "w") as f:
            f.write(digest + "\n")
    except OSError as exc:
        raise JobError(f"the kernel cache's stamp {stamp} cannot be written ({exc.strerror}); set "
                       "NUMBA_CACHE_DIR to a writable directory (numba then keeps the cache and the "
                       "stamp there)") from None
    return removed


def _from_cache(exc: BaseException) -> bool:
    """Whether ``exc`` was raised while numba read its cache (numba.core.caching)."""
    tb = exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_code.co_filename.endswith(os.path.join("numba", "core", "caching.py")):
            return True
        tb = tb.tb_next
    return False


def compile_healing(compile: Callable[[], object], log: logging.Logger,
                    modules: Sequence[str] | None = None, exclude: Sequence[str] = ()) -> None:
    """Call ``compile`` (calls that load or compile kernels); if numba fails to read its
    cache, clear the cache of ``modules`` (all if None) but ``exclude``, log it, and call
    it again; if the cache fails again (a damaged file of a module outside the group),
    clear every module's cache and call it a last time.  Any other error propagates."""
    for clear in ((modules, exclude), (None, ())):
        try:
            compile()
            return
        except Exception as exc:
            if not _from_cache(exc):
                raise
            removed = clear_cache(*clear)
            log.warning("kernel cache could not be loaded (%s: %s): %d cached files removed, "
                        "compiling again", type(exc).__name__, exc, removed)
    compile()
