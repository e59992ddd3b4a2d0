"""A numba cache of its own for jobs that load kernels the paper's jobs never load together.

numba names the compiled closures of a kernel factory (``vivnes.integrate._make_run_block``,
``vivnes.dop853._make_trajectory``) the same in every process, so two cached entry points of
one module compiled in *different* processes (the paper's models by the paper's compile job,
the translational absorbers' later by another) clash when one process loads both: the second
calls the first's closures and integrates the wrong model (docs/model.md §18.6).  Entry points
compiled in one process are consistent.  The absorber jobs therefore use a cache directory of
their own, which their compile jobs empty and fill, every model of one integrator in one
process; the paper's cache is never touched.
"""
from __future__ import annotations

import os
import shutil
import sys

KERNEL_MODULES = ("vivnes.integrate", "vivnes.dop853", "vivnes.lyapunov")


def use_cache_dir(path: str | os.PathLike, empty: bool = False) -> str:
    """Make numba cache the kernels under ``path`` (emptied first if ``empty``); call before
    any kernel module is imported (``RuntimeError`` otherwise: its kernels would already
    be bound to the other cache).  Returns the absolute path."""
    loaded = [m for m in KERNEL_MODULES if m in sys.modules]
    if loaded:
        raise RuntimeError(f"use_cache_dir: {', '.join(loaded)} already imported, with their cache")
    path = os.path.abspath(path)
    if empty:
        shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path, exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = path  # for numba imported later, and for child processes
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = path
    return path
