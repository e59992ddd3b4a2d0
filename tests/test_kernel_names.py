"""Every compiled kernel of the package has a name of its own.

numba names a function's machine code after its ``__qualname__``, with a counter that
restarts in every process.  Kernels built by one factory (one stepper per model) share
the factory's qualname, so two of them compiled in different processes (the paper's
kernels by the compile job, a TMD's by a later run) could carry the same symbol; a
third process that loads both from the cache links one model's stepper into the
other's kernel and silently integrates the wrong equations.  A distinct qualname per
kernel rules that out.
"""
from __future__ import annotations

import importlib

from numba.core.registry import CPUDispatcher

MODULES = ("numerics.integrate", "numerics.dop853", "numerics.lyapunov", "numerics.summary", "jit.trig",
           "model.equations", "bench")


def _dispatchers(obj, seen: dict[int, CPUDispatcher]) -> None:
    """Every dispatcher reachable from ``obj``: itself, the items of a tuple or list,
    and the dispatchers its Python function closes over or names as globals."""
    if isinstance(obj, (tuple, list)):
        for o in obj:
            _dispatchers(o, seen)
        return
    if not isinstance(obj, CPUDispatcher) or id(obj) in seen:
        return
    seen[id(obj)] = obj
    fn = obj.py_func
    for cell in fn.__closure__ or ():
        try:
            _dispatchers(cell.cell_contents, seen)
        except ValueError:  # an empty cell
            pass
    for name in fn.__code__.co_names:
        if name in fn.__globals__:
            _dispatchers(fn.__globals__[name], seen)


def test_every_kernel_has_its_own_qualified_name():
    seen: dict[int, CPUDispatcher] = {}
    for name in MODULES:
        module = importlib.import_module(f"vivnes.{name}")
        for value in vars(module).values():
            _dispatchers(value, seen)
    assert len(seen) > 20  # the walk found the kernels (a broken walk would pass vacuously)
    names: dict[tuple[str, str], list[CPUDispatcher]] = {}
    for d in seen.values():
        names.setdefault((d.py_func.__module__, d.py_func.__qualname__), []).append(d)
    shared = {f"{m}.{q}": len(ds) for (m, q), ds in names.items() if len(ds) > 1}
    assert not shared, f"kernels sharing a qualified name (their cached code would clash): {shared}"
