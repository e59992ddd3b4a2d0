"""Which checkout a command runs in, and whether the library it imported is that checkout's.

With the README's editable install in one clone, ``python -m vivnes`` run in a second clone
imports the first clone's library: its results belong to the other code.  ``python -m
vivnes`` warns in one line when that happens (:func:`checkout_warning`), and ``--version``
names the library it loaded.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from vivnes.io.logs import PACKAGE

_NAME = re.compile(r'^\s*name\s*=\s*"vivnes"\s*$', re.M)


def checkout_library(start: str | os.PathLike | None = None) -> str | None:
    """The library (``src/vivnes``) of the vivnes checkout holding ``start`` (default: the
    current directory): the nearest directory upward with a ``pyproject.toml`` naming the
    project vivnes and a ``src/vivnes/__init__.py``; None outside any checkout."""
    here = Path(start if start is not None else os.getcwd()).resolve()
    for d in (here, *here.parents):
        project, init = d / "pyproject.toml", d / "src" / "vivnes" / "__init__.py"
        try:
            if init.is_file() and _NAME.search(project.read_text(errors="replace")):
                return str(init.parent)
        except OSError:
            continue
    return None


def checkout_warning(start: str | os.PathLike | None = None, package: str = PACKAGE) -> str | None:
    """One line if the imported library ``package`` is not that of the checkout holding
    ``start`` (:func:`checkout_library`), else None."""
    lib = checkout_library(start)
    if lib is None or os.path.realpath(lib) == os.path.realpath(package):
        return None
    return (f"vivnes: warning: this runs the library in {package}, not this checkout's {lib} "
            f"(PYTHONPATH={os.path.dirname(lib)} runs this checkout's)")
