"""The library every job of a workflow imports: this checkout's, whatever else is installed.

The workflow's own process imports vivnes from its checkout's ``src`` (the Snakefile puts it
first on ``sys.path``); :func:`pin_library` makes every job it starts do the same, and names
it in ``$VIVNES_LIBRARY``, which each job checks when it starts
(:func:`vivnes.io.logs.library_problem`).
"""
from __future__ import annotations

import os

from vivnes.io.logs import LIBRARY_VARIABLE, PACKAGE


def pin_library(package: str = PACKAGE) -> None:
    """Make every process this one starts import vivnes from ``package`` (default: the
    one imported here): its parent directory goes first on ``PYTHONPATH``, ahead of any
    installed copy, and ``$VIVNES_LIBRARY`` names it for :func:`library_problem`."""
    parent = os.path.dirname(os.path.abspath(package))
    path = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != parent]
    os.environ["PYTHONPATH"] = os.pathsep.join([parent, *path])
    os.environ[LIBRARY_VARIABLE] = os.path.abspath(package)
