"""Logging for batch jobs: one log file per job, the parameters it runs, and its failure.

:func:`job_logger` also routes an uncaught exception, with its traceback, into the
job's log file before the process exits non-zero, so a failed job's log says why, and
spares the job's short-lived process the garbage collector's passes over the objects
its imports made (:func:`_spare_collector`).  A job refuses to start when the library it
imported is not the one its workflow named in ``VIVNES_LIBRARY`` (:func:`library_problem`):
the workflow lists that checkout's files as the job's code inputs, so that checkout's
code must be the code that runs.
"""
from __future__ import annotations

import atexit
import gc
import json
import logging
import os
import sys

#: The environment variable naming the library a job must run (the workflow sets it).
LIBRARY_VARIABLE = "VIVNES_LIBRARY"
#: The directory of the vivnes package this process imported.
PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class JobError(Exception):
    """An error whose message says it all (it names the file): a job that raises it fails
    with that one line in its log and on stderr, no traceback."""


def library_problem(expected: str | None = None) -> str | None:
    """None if this process runs the library ``expected`` (default: the directory in
    ``$VIVNES_LIBRARY``; nothing to check if unset), else one line naming both paths."""
    expected = os.environ.get(LIBRARY_VARIABLE) if expected is None else expected
    if not expected or os.path.realpath(expected) == os.path.realpath(PACKAGE):
        return None
    return (f"vivnes is imported from {PACKAGE}, but the workflow's code inputs are in "
            f"{expected}; run with PYTHONPATH={os.path.dirname(expected)} (the Snakefile sets "
            f"it for its jobs), or uninstall the other checkout")


def job_logger(path: str | None, name: str = "vivnes") -> logging.Logger:
    """A logger writing to ``path`` (and to stderr), with timestamps; with a ``path``, it
    also sets the process up as a short-lived job (the traceback hook, the frozen heap).

    With a ``path``, from here on an uncaught exception is logged (traceback included)
    before Python's own handler runs, so the job still fails with a non-zero exit
    status, and the heap is frozen (:func:`_spare_collector`); and a job that imported
    another checkout's library than its workflow's (:func:`library_problem`) stops here,
    before any work, with that one line in its log and on stderr (exit status 1).
    """
    log = logging.getLogger(name)
    log.setLevel(logging.INFO)
    log.handlers.clear()
    log.propagate = False
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    for h in ([logging.FileHandler(path, mode="w")] if path else []) + [logging.StreamHandler(sys.stderr)]:
        h.setFormatter(fmt)
        log.addHandler(h)
    if path:
        problem = library_problem()
        if problem:
            log.error(problem)
            raise SystemExit(1)
        sys.excepthook = _logging_excepthook(log, sys.__excepthook__)
        _spare_collector()
    return log


def _spare_collector() -> None:
    """Move every object alive now (the imported modules: numba's type registries, pandas,
    matplotlib, about a million objects) out of the garbage collector's reach, and do
    the same again at exit.

    A job is a short process: its imports are alive until it ends, yet each full
    collection walks all of them, and so does the collection Python runs as it shuts
    down, about 0.2 s of each numba job's life.  Frozen objects are never collected,
    which only means cyclic garbage left at exit is not finalised: every output is
    written and closed before a job returns (atomic writes, ``with`` blocks), and
    logging still flushes its handlers at exit.
    """
    gc.freeze()
    atexit.unregister(gc.freeze)  # once, however often a job's logger is made
    atexit.register(gc.freeze)


def _logging_excepthook(log: logging.Logger, previous):
    def hook(kind, value, tb):
        if issubclass(kind, JobError):  # one line; the process still exits with status 1
            log.error("job failed: %s", value)
            return
        if not issubclass(kind, KeyboardInterrupt):
            # to the file handlers only: Python's own handler prints it to stderr next
            for h in log.handlers:
                if isinstance(h, logging.FileHandler):
                    h.handle(log.makeRecord(log.name, logging.ERROR, "", 0, "job failed",
                                            None, (kind, value, tb)))
                    h.flush()
        previous(kind, value, tb)

    return hook


def describe(**params) -> str:
    """The parameters of a job as one JSON line (for its log)."""
    return json.dumps(params, sort_keys=True, default=str)
